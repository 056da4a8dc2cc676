name: demo
description: "Drive off, turn left, cross a bump, stop for the parked van ahead, emergency stop."
duration_s: 25
start: {x_m: 0, y_m: 0, yaw_deg: 0}
obstacles:
  obstacle_1: {shape: segment, from_m: [-5, -2.5], to_m: [12, -2.5]}
  obstacle_2: {shape: segment, from_m: [-5, 2.5], to_m: [4, 2.5]}
  obstacle_3: {shape: circle, center_m: [11, 1], radius_m: 0.15}
  obstacle_4: {shape: segment, from_m: [4.6, 6], to_m: [4.6, 45]}
  obstacle_5: {shape: segment, from_m: [11.6, 6], to_m: [11.6, 45]}
  obstacle_6: {shape: box, center_m: [8.1, 30], half_extents_m: [1.0, 2.5], yaw_deg: 0}
  obstacle_7: {shape: box, center_m: [8, 45], half_extents_m: [6, 0.3], yaw_deg: 0}
bumps:
  bump_1: {from_m: [4.6, 14], to_m: [11.6, 14], length_m: 1.0, height_m: 0.05, side: both}
timeline:
  event_1: {time_s: 0, enable: true, gear: drive, throttle_fraction: 0, brake_fraction: 0.3,
            steering_angle_deg: 0}
  event_2: {time_s: 1, brake_fraction: 0, throttle_fraction: 0.4}
  event_3: {time_s: 4.3, throttle_fraction: 0.12, steering_angle_deg: 20}
  event_4: {time_s: 7.35, steering_angle_deg: 0}
  event_5: {time_s: 7.75, throttle_fraction: 0.3}
  event_6: {time_s: 16, throttle_fraction: 0}
  event_7: {time_s: 18, emergency_stop: true}
  event_8: {time_s: 22, enable: false, gear: park, brake_fraction: 1}

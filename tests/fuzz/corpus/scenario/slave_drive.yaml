name: slave_drive
description: "Accelerate, S-bend, brake to a stop, drive on into an obstacle stop."
duration_s: 24
start: {x_m: 0, y_m: 0, yaw_deg: 0}
obstacles:
  obstacle_1: {shape: box, center_m: [44.3, 0.5], half_extents_m: [0.3, 4.0], yaw_deg: 0}
timeline:
  event_1: {time_s: 0, enable: true, gear: drive, throttle_fraction: 0, brake_fraction: 0.4,
            steering_angle_deg: 0}
  event_2: {time_s: 1, brake_fraction: 0, throttle_fraction: 0.4}
  event_3: {time_s: 4, steering_angle_deg: 6}
  event_4: {time_s: 5.5, steering_angle_deg: -6}
  event_5: {time_s: 7, steering_angle_deg: 0}
  event_6: {time_s: 8, throttle_fraction: 0, brake_fraction: 0.5}
  event_7: {time_s: 12, brake_fraction: 0, throttle_fraction: 0.3}

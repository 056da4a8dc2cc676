# The demo drive (issue 6): drive off, a left turn, a parked van ahead that the safety
# supervisor must stop for (the scripted driver keeps the throttle on), then the operator's
# emergency stop. World frame W: x east, y north, metres; the vehicle starts at the origin
# facing east. Format: common/vehicle/include/teleop/vehicle/scenario.hpp.

name: demo
description: "Drive off, turn left, stop for the parked van ahead, emergency stop."
duration_s: 28

start: {x_m: 0, y_m: 0, yaw_deg: 0}

obstacles:
  # Kerbs of the first straight, east-bound.
  obstacle_1: {shape: segment, from_m: [-5, -2.5], to_m: [12, -2.5]}
  obstacle_2: {shape: segment, from_m: [-5, 2.5], to_m: [4, 2.5]}
  # A lamp post on the outside of the left turn.
  obstacle_3: {shape: circle, center_m: [11, 1], radius_m: 0.15}
  # Kerbs of the road north after the turn.
  obstacle_4: {shape: segment, from_m: [5.5, 6], to_m: [5.5, 45]}
  obstacle_5: {shape: segment, from_m: [10.7, 6], to_m: [10.7, 45]}
  # The van parked in the lane (2 m wide, 5 m long), its rear 27.5 m north.
  obstacle_6: {shape: box, center_m: [8.1, 30], half_extents_m: [1.0, 2.5], yaw_deg: 0}
  # A wall closing the road.
  obstacle_7: {shape: box, center_m: [8, 45], half_extents_m: [6, 0.3], yaw_deg: 0}

timeline:
  # Armed: dead-man held, drive selected, foot on the brake (the supervisor's safe first
  # command), wheels straight.
  event_1: {time_s: 0, enable: true, gear: drive, throttle_fraction: 0, brake_fraction: 0.3,
            steering_angle_deg: 0}
  # Drive off.
  event_2: {time_s: 1, brake_fraction: 0, throttle_fraction: 0.4}
  # Ease off and turn left onto the road north (about 90 deg).
  event_3: {time_s: 4, throttle_fraction: 0.12, steering_angle_deg: 20}
  # Straighten out.
  event_4: {time_s: 7, steering_angle_deg: 0}
  # Accelerate towards the parked van: the driver does not brake, the supervisor must
  # (the vehicle reaches it at about 14 s and 4.5 m/s).
  event_5: {time_s: 8, throttle_fraction: 0.3}
  # The operator lifts off and hits the emergency stop.
  event_6: {time_s: 18, throttle_fraction: 0}
  event_7: {time_s: 20, emergency_stop: true}
  # Parked.
  event_8: {time_s: 25, enable: false, gear: park, brake_fraction: 1}

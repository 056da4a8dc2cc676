# The demo drive: drive off, a left turn of about 90 deg onto the road north, a bump
# across that road, a parked van ahead that the safety supervisor must stop for (the scripted
# driver keeps the throttle on), then the operator's emergency stop. World frame W: x east,
# y north, metres; the vehicle starts at the origin facing east. Format:
# common/vehicle/include/teleop/vehicle/scenario.hpp. Tuned against the slave's real cycle
# (tests/slave/slave_vehicle_test.cpp plays it and checks each step).
# Keys (every one: docs/configuration.md): time_s (s) of an event; throttle_fraction and
# brake_fraction (fractions of full travel, [0, 1]); steering_angle_deg (deg of road-wheel angle,
# positive left); gear (park | reverse | neutral | drive); enable (bool: the dead-man held);
# emergency_stop (bool: the operator's stop held); reset_request (bool: a reset press). What an
# event does not set keeps its earlier value.
# Obstacles: circle {center_m, radius_m}, box {center_m, half_extents_m (m, along and across
# its yaw), yaw_deg (deg from x_W, counter-clockwise)}, segment {from_m, to_m}; points (m) in W.
# Bumps: a (1 - cos) ridge from_m -> to_m (m in W, the lane's right edge to its left as the
# driver sees them), length_m (m, along the road), height_m (m), side (both | left | right).

name: demo                # text: the scenario's name
# text: one line for people
description: "Drive off, turn left, cross a bump, stop for the parked van ahead, emergency stop."
duration_s: 25          # s: how long the scenario runs

# The start pose in W: x_m, y_m (m) and yaw_deg (deg from x_W, counter-clockwise).
start: {x_m: 0, y_m: 0, yaw_deg: 0}

obstacles:
  # Kerbs of the first straight, east-bound.
  obstacle_1: {shape: segment, from_m: [-5, -2.5], to_m: [12, -2.5]}
  obstacle_2: {shape: segment, from_m: [-5, 2.5], to_m: [4, 2.5]}
  # A lamp post on the outside of the left turn.
  obstacle_3: {shape: circle, center_m: [11, 1], radius_m: 0.15}
  # Kerbs of the road north after the turn, 7 m apart: the front ultrasonic sensors' cones
  # reach a kerb 2.6 m to the side of the lane's centre line at about 4.7 m ahead, beyond the
  # stopping distance at the demo's speed (narrower, the supervisor would stop for a kerb).
  obstacle_4: {shape: segment, from_m: [4.6, 6], to_m: [4.6, 45]}
  obstacle_5: {shape: segment, from_m: [11.6, 6], to_m: [11.6, 45]}
  # The van parked in the lane (2 m wide, 5 m long), its rear 27.5 m north.
  obstacle_6: {shape: box, center_m: [8.1, 30], half_extents_m: [1.0, 2.5], yaw_deg: 0}
  # A wall closing the road.
  obstacle_7: {shape: box, center_m: [8, 45], half_extents_m: [6, 0.3], yaw_deg: 0}

bumps:
  # The thesis' bump (1 m long, 5 cm high) across the road north, from its west kerb (a
  # north-bound driver's right) to its east kerb.
  bump_1: {from_m: [4.6, 14], to_m: [11.6, 14], length_m: 1.0, height_m: 0.05, side: both}

timeline:
  # Armed: dead-man held, drive selected, foot on the brake (the supervisor's safe first
  # command), wheels straight.
  event_1: {time_s: 0, enable: true, gear: drive, throttle_fraction: 0, brake_fraction: 0.3,
            steering_angle_deg: 0}
  # Drive off.
  event_2: {time_s: 1, brake_fraction: 0, throttle_fraction: 0.4}
  # Ease off and turn left onto the road north (about 90 deg).
  event_3: {time_s: 4.3, throttle_fraction: 0.12, steering_angle_deg: 20}
  # Straighten out.
  event_4: {time_s: 7.35, steering_angle_deg: 0}
  # Accelerate over the bump (crossed at about 3.7 m/s, 11 s) towards the parked van: the
  # driver does not brake, the supervisor must (it stops at about 12.7 s from 4.2 m/s, 0.8 m
  # short of the van).
  event_5: {time_s: 7.75, throttle_fraction: 0.3}
  # The operator lifts off (the obstacle stop, not latched, ends at standstill once the throttle
  # is released and the stopping distance is clear) and hits the emergency stop (latched: it
  # stays to the end).
  event_6: {time_s: 16, throttle_fraction: 0}
  event_7: {time_s: 18, emergency_stop: true}
  # Parked.
  event_8: {time_s: 22, enable: false, gear: park, brake_fraction: 1}

# One cycle of the soak run (deploy/soak.sh), which repeats its timeline back to back for as
# long as the soak lasts: arm, drive a circle, brake to a standstill, drive on, the operator's
# emergency stop, release, reset, and the re-arm that starts the next cycle. The steering is
# held, so the vehicle circles (a radius of about ten metres) in an empty world and never
# leaves the area, however long the soak.
# Each event is one line `event_N: {time_s: T, ...}` (deploy/soak.sh shifts time_s per cycle);
# duration_s is the cycle's length.
# Format: common/vehicle/include/teleop/vehicle/scenario.hpp.
# Keys (every one: docs/configuration.md): time_s (s) of an event; throttle_fraction and
# brake_fraction (fractions of full travel, [0, 1]); steering_angle_deg (deg of road-wheel angle,
# positive left); gear (park | reverse | neutral | drive); enable (bool: the dead-man held);
# emergency_stop (bool: the operator's stop held); reset_request (bool: a reset press). What an
# event does not set keeps its earlier value.

name: soak_cycle                # text: the scenario's name
# text: one line for people
description: "Drive a circle, stop, drive, emergency stop, release, reset, re-arm."
duration_s: 30          # s: how long the scenario runs

# The start pose in W: x_m, y_m (m) and yaw_deg (deg from x_W, counter-clockwise).
start: {x_m: 0, y_m: 0, yaw_deg: 0}

obstacles: {}

timeline:
  event_1: {time_s: 0, enable: true, gear: drive, throttle_fraction: 0, brake_fraction: 0.3, steering_angle_deg: 12}
  event_2: {time_s: 1, brake_fraction: 0, throttle_fraction: 0.25}
  event_3: {time_s: 9, throttle_fraction: 0, brake_fraction: 0.5}
  event_4: {time_s: 13, brake_fraction: 0, throttle_fraction: 0.25}
  event_5: {time_s: 20, emergency_stop: true}
  event_6: {time_s: 23, emergency_stop: false}
  event_7: {time_s: 24, reset_request: true}

# The slave's acceptance drive: accelerate, an S-bend (steer left, then right), brake
# to a standstill, drive off again towards a wall that the driver ignores: the supervisor
# stops for it. World frame W: x east, y north, metres; start at the origin facing east.
# Run with teleop-slave --link-loss-at S for the link-loss stop. Format:
# common/vehicle/include/teleop/vehicle/scenario.hpp.
# Keys (every one: docs/configuration.md): time_s (s) of an event; throttle_fraction and
# brake_fraction (fractions of full travel, [0, 1]); steering_angle_deg (deg of road-wheel angle,
# positive left); gear (park | reverse | neutral | drive); enable (bool: the dead-man held);
# emergency_stop (bool: the operator's stop held); reset_request (bool: a reset press). What an
# event does not set keeps its earlier value.
# Obstacles: circle {center_m, radius_m}, box {center_m, half_extents_m (m, along and across
# its yaw), yaw_deg (deg from x_W, counter-clockwise)}, segment {from_m, to_m}; points (m) in W.

name: slave_drive                # text: the scenario's name
# text: one line for people
description: "Accelerate, S-bend, brake to a stop, drive on into an obstacle stop."
duration_s: 24          # s: how long the scenario runs

# The start pose in W: x_m, y_m (m) and yaw_deg (deg from x_W, counter-clockwise).
start: {x_m: 0, y_m: 0, yaw_deg: 0}

obstacles:
  # A wall across the road, 8 m wide (wide enough whatever the S-bend leaves of the lateral
  # offset), its face at x = 44 m.
  obstacle_1: {shape: box, center_m: [44.3, 0.5], half_extents_m: [0.3, 4.0], yaw_deg: 0}

timeline:
  # Armed: dead-man held, drive, foot on the brake (the supervisor's safe first command).
  event_1: {time_s: 0, enable: true, gear: drive, throttle_fraction: 0, brake_fraction: 0.4,
            steering_angle_deg: 0}
  # Accelerate.
  event_2: {time_s: 1, brake_fraction: 0, throttle_fraction: 0.4}
  # The S-bend: left, right, straight.
  event_3: {time_s: 4, steering_angle_deg: 6}
  event_4: {time_s: 5.5, steering_angle_deg: -6}
  event_5: {time_s: 7, steering_angle_deg: 0}
  # Brake to a standstill.
  event_6: {time_s: 8, throttle_fraction: 0, brake_fraction: 0.5}
  # Drive off again; the driver keeps the throttle open into the wall.
  event_7: {time_s: 12, brake_fraction: 0, throttle_fraction: 0.3}

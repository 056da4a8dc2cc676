# The system tests' drive (tests/system): arm, drive straight on at a moderate throttle, and
# later re-arm (foot on the brake, throttle closed) and drive on. A test cuts the link or kills
# a process in between; after a link-loss stop the slave must stay stopped through the
# driver's open throttle until the re-arm at 14 s. An open road east.
# Format: common/vehicle/include/teleop/vehicle/scenario.hpp.

name: drive_rearm
description: "Drive straight, re-arm at 14 s, drive on."
duration_s: 60

start: {x_m: 0, y_m: 0, yaw_deg: 0}

obstacles:
  # The road's end, far beyond where a test's minute of driving gets.
  obstacle_1: {shape: box, center_m: [1000, 0], half_extents_m: [0.3, 10], yaw_deg: 0}

timeline:
  event_1: {time_s: 0, enable: true, gear: drive, throttle_fraction: 0, brake_fraction: 0.3,
            steering_angle_deg: 0}
  event_2: {time_s: 1, brake_fraction: 0, throttle_fraction: 0.3}
  # The operator re-arms: throttle closed, foot on the brake.
  event_3: {time_s: 14, throttle_fraction: 0, brake_fraction: 0.3}
  event_4: {time_s: 15, brake_fraction: 0, throttle_fraction: 0.3}

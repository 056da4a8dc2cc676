# The operator's wheel and pedals, read through Linux evdev. Find a device's name,
# axis codes, ranges and button codes with `evtest` (or /proc/bus/input/devices). Codes are
# the numbers of linux/input-event-codes.h: ABS_X = 0, ABS_Y = 1, ABS_Z = 2, ABS_RZ = 5;
# BTN_TRIGGER = 288, BTN_THUMB = 289, BTN_THUMB2 = 290, BTN_TOP = 291, BTN_TOP2 = 292,
# BTN_PINKIE = 293.
# Every key is required unless marked optional; unknown keys are errors. Every key:
# docs/configuration.md.
# A device that is missing or unplugged is not a configuration error: the controls are then
# invalid ("device lost", the vehicle stops) and the device is reopened when it comes back.
# This is the layout of a typical USB wheel with pedals on the same device; adjust per rig.

devices:
  # Numbered from 1; each either `path` (a node, best a stable /dev/input/by-id link) or
  # `name` (as the device reports it, searched among <search_directory>/event*).
  device_1: {name: "Generic USB Steering Wheel"}   # the wheel with its pedals, by name
# Optional, default /dev/input: the folder where devices given by name are searched for.
search_directory: /dev/input

axes:
  # device: the number of the device above. code: the evdev ABS_* code of the axis.
  # raw_min and raw_max (raw counts) are optional (both or neither): without them the device's
  # own range (EVIOCGABS) is used. dead_zone_fraction (fraction of travel): pedals ignore this
  # much travel from released; the wheel this much of each half-travel around the centre.
  # inverted (bool): raw max means released / full left.
  steering: {device: 1, code: 0, dead_zone_fraction: 0.01, inverted: true}   # ABS_X: the wheel
  throttle: {device: 1, code: 2, dead_zone_fraction: 0.03, inverted: true}   # ABS_Z: the throttle
  brake: {device: 1, code: 5, dead_zone_fraction: 0.03, inverted: true}      # ABS_RZ: the brake

# deg: road-wheel angle at full lock either way (positive left); at most 31.51 (0.55 rad, the
# largest a driver-controls sample may carry).
max_road_wheel_angle_deg: 30

buttons:
  # Each {device: the number of the device above, code: its evdev BTN_*/KEY_* code}.
  # The dead-man: the vehicle is enabled only while it is held (and after a replug only once
  # it is pressed again).
  enable: {device: 1, code: 288}
  # Latches on press; cleared only by emergency_stop_clear while the stop is not held.
  emergency_stop: {device: 1, code: 289}
  emergency_stop_clear: {device: 1, code: 290}
  # Optional: asks the vehicle to clear a latched stop (reset_request) while held, at least
  # 0.5 s per press; the vehicle clears only at standstill with every e-stop released, and
  # drives again only after a fresh safe first command (dead-man, throttle 0, brake on).
  reset: {device: 1, code: 293}
  # Gear selection: gear_up and gear_down (park -> reverse -> neutral -> drive, together),
  # and/or any of gear_park, gear_reverse, gear_neutral, gear_drive; at least one way.
  gear_up: {device: 1, code: 291}     # BTN_TOP: one gear towards drive
  gear_down: {device: 1, code: 292}   # BTN_TOP2: one gear towards park

# s: least time between attempts to reopen a lost device.
reopen_interval_s: 0.5

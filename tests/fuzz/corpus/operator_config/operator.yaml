devices:
  device_1: {name: "Generic USB Steering Wheel"}
search_directory: /dev/input
axes:
  steering: {device: 1, code: 0, dead_zone_fraction: 0.01, inverted: true}
  throttle: {device: 1, code: 2, dead_zone_fraction: 0.03, inverted: true}
  brake: {device: 1, code: 5, dead_zone_fraction: 0.03, inverted: true}
max_road_wheel_angle_deg: 30
buttons:
  enable: {device: 1, code: 288}
  emergency_stop: {device: 1, code: 289}
  emergency_stop_clear: {device: 1, code: 290}
  reset: {device: 1, code: 293}
  gear_up: {device: 1, code: 291}
  gear_down: {device: 1, code: 292}
reopen_interval_s: 0.5

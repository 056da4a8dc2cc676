# The world of e2e_latency_bench's simulated vehicle: open ground, nothing for the range
# sensors to stop for. The vehicle stands on its brake (the benchmark's operator holds the
# pedal), so the run is not limited by where it could drive. Format:
# common/vehicle/include/teleop/vehicle/scenario.hpp.

name: e2e_latency
description: "Open ground for the end-to-end latency benchmark."
duration_s: 600

start: {x_m: 0, y_m: 0, yaw_deg: 0}

obstacles: {}

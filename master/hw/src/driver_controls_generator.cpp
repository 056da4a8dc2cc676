#include "teleop/master/hw/driver_controls_generator.hpp"

#include <cmath>

namespace teleop::master::hw {
namespace {

bool InRange(const messages::DriverControls& c) noexcept {
  // The comparisons are false for NaN, so a NaN fails them.
  const auto fraction = [](double v) { return v >= 0.0 && v <= 1.0; };
  return fraction(c.throttle_fraction) && fraction(c.brake_fraction) &&
         std::abs(c.steering_angle_rad) <= 1.0 &&
         static_cast<int>(c.gear) <= static_cast<int>(messages::Gear::kDrive);
}

}  // namespace

DriverControlsGenerator::DriverControlsGenerator(OperatorInput& input,
                                                 std::uint32_t vehicle_id) noexcept
    : input_{&input}, vehicle_id_{vehicle_id} {}

DriverControlsSample DriverControlsGenerator::Step(double now_s,
                                                   std::uint64_t source_stamp_ns) noexcept {
  DriverControlsSample sample;
  const InputResult input = input_->Poll(now_s);
  if (input && InRange(*input)) {
    sample.controls = *input;
    sample.valid = true;
    last_valid_ = *input;
  } else {
    if (input) ++stats_.out_of_range_inputs;
    // A value outside the ranges is a broken input: treat it like a lost one.
    sample.fault = input ? InputFault::kInvalidValue : input.error();
    sample.controls.throttle_fraction = 0.0;
    sample.controls.brake_fraction = 1.0;
    sample.controls.steering_angle_rad = last_valid_.steering_angle_rad;
    sample.controls.gear = last_valid_.gear;
    sample.controls.enable = false;
    sample.controls.emergency_stop = last_valid_.emergency_stop;
    ++stats_.invalid_samples;
  }
  sample.controls.header.key = vehicle_id_;
  sample.controls.header.sequence_number = ++sequence_number_;
  sample.controls.header.source_stamp_ns = source_stamp_ns;
  ++stats_.samples;
  return sample;
}

}  // namespace teleop::master::hw

#pragma once
/// @file
/// The master's 100 Hz driver-controls cycle: the latest operator input, stamped into
/// DriverControls samples for the slave.

#include <chrono>
#include <cstdint>
#include <optional>

#include "teleop/master/hw/operator_input.hpp"
#include "teleop/messages/driver_controls.hpp"

namespace teleop::master::hw {

/// The period at which driver controls are made and published (100 Hz).
inline constexpr std::chrono::milliseconds kDriverControlsPeriod{10};

/// One driver-controls sample and whether the operator's input stands behind it.
struct DriverControlsSample {
  /// Stamped: header.key = vehicle id, sequence number +1 per sample from 1, source time.
  messages::DriverControls controls;
  /// False when the input is lost (or gave values outside the DriverControls ranges): then
  /// `controls` is the safe stop (dead-man released, throttle 0, full brake; steering, gear
  /// and emergency stop as last valid) and `fault` says why.
  bool valid = false;
  std::optional<InputFault> fault;
};

/// Counts for health and logs.
struct DriverControlsStatistics {
  std::uint64_t samples = 0;
  std::uint64_t invalid_samples = 0;
  std::uint64_t out_of_range_inputs = 0;  ///< inputs rejected for NaN or range
};

/// Polls an OperatorInput once per cycle and makes one stamped sample of it.
///
/// Invalid samples are still made and numbered, so that the wiring may publish them (the
/// slave then sees the released dead-man at once, not only after its link-loss timeout) or
/// withhold them (the slave then sees a lost link); either way the vehicle stops.
/// Step is real-time safe: noexcept, no allocation, no blocking beyond the input's Poll.
class DriverControlsGenerator {
 public:
  /// `input` must outlive the generator. `vehicle_id` becomes every sample's header.key.
  DriverControlsGenerator(OperatorInput& input, std::uint32_t vehicle_id) noexcept;

  /// One cycle. `now_s`: monotonic time for the input (s); `source_stamp_ns`: the sample's
  /// source time, ns since the Unix epoch (CLOCK_REALTIME, see messages::SampleHeader). Both
  /// are injected so that tests and simulations control them.
  [[nodiscard]] DriverControlsSample Step(double now_s, std::uint64_t source_stamp_ns) noexcept;

  [[nodiscard]] const DriverControlsStatistics& statistics() const noexcept { return stats_; }

 private:
  OperatorInput* input_;
  std::uint32_t vehicle_id_;
  std::uint64_t sequence_number_ = 0;
  messages::DriverControls last_valid_;
  DriverControlsStatistics stats_;
};

}  // namespace teleop::master::hw

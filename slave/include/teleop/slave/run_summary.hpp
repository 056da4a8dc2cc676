#pragma once
// The run's closing summary (teleop-slave --summary FILE): what the vehicle did and how the
// operator's commands reached it, accumulated by the log thread from every cycle's record (the
// 200 Hz loop thread only pushes the records; it never computes or allocates for this).

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "teleop/can/can_port.hpp"
#include "teleop/slave/slave_controller.hpp"
#include "teleop/slave/vehicle_io.hpp"

namespace teleop::slave {

/// One cycle as the loop thread hands it to the log thread: the cycle's result, and the loop's
/// monotonic clock (s) read just before and just after the controller's step. The step takes
/// the driver-controls sample first and sends the CAN command frames last, so `step_end_s -
/// step_start_s` is how long a command stays in the slave before its frame is on the bus.
struct StepRecord {
  SlaveStepResult result;
  double step_start_s = 0.0;
  double step_end_s = 0.0;
  /// The wall clock at the step (for the CSV's unix_time_s).
  std::chrono::nanoseconds unix_time{0};
};

/// p50 / p99 / max of a set of samples, in ms; all zero (and count 0) without samples.
struct LatencyStats {
  std::uint64_t count = 0;
  double p50_ms = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
};

/// Latencies in constant memory, however long the run: a histogram of 10 us bins up to 1 s
/// (a longer latency counts in the last bin; the maximum is kept exactly). Its percentiles
/// are nearest-rank histogram quantiles (teleop/core/quantile.hpp).
class LatencyHistogram {
 public:
  static constexpr double kBin_s = 10e-6;
  static constexpr std::size_t kBins = 100'000;

  LatencyHistogram() : counts_(kBins, 0U) {}
  /// A latency in s; a negative or non-finite one counts as 0.
  void Add(double latency_s) noexcept;
  [[nodiscard]] LatencyStats Stats() const noexcept;

 private:
  std::vector<std::uint32_t> counts_;
  std::uint64_t count_ = 0;
  double max_s_ = 0.0;
};

/// One entry into a stop: the time since the first cycle, why, and the speed then.
struct StopEvent {
  double t_s = 0.0;
  /// The stop cause's word (messages::ToString): obstacle, emergency_stop, link_loss, ...
  std::string cause;
  /// For emergency_stop and fault: the faults newly latched (FaultNames), else empty.
  std::string detail;
  double speed_mps = 0.0;
};

/// Driver-controls samples that the DDS reader dropped before the supervisor saw them.
struct EdgeDrops {
  std::uint64_t wrong_vehicle = 0;  ///< keyed for another vehicle id
  std::uint64_t queue_full = 0;     ///< more than the loop takes arrived at once
};

/// What the slave's CAN input saw, for the summary's "can_inputs": the CAN layer's counters
/// and the port's (error frames, bus states, frames the kernel dropped).
struct CanInputCounts {
  VehicleIoCounters io;
  can::CanPortCounters port;
};

/// A writer's GUID as text: its 12-byte participant prefix and 4-byte entity id in hex,
/// "0110a2b3c4d5e6f708090a0b.00000103".
[[nodiscard]] std::string WriterIdText(const WriterId& writer);

/// Accumulates the summary; Add from the log thread only.
class RunSummary {
 public:
  void Add(const StepRecord& record);

  /// The summary as JSON text (nlohmann-json), with the records the log ring dropped, the
  /// samples the DDS reader dropped and the CAN input's counts.
  [[nodiscard]] std::string ToJson(std::uint64_t dropped_records, const EdgeDrops& edge = {},
                                   const CanInputCounts& can = {}) const;

  [[nodiscard]] double distance_m() const noexcept { return distance_m_; }
  [[nodiscard]] const std::vector<StopEvent>& stops() const noexcept { return stops_; }

 private:
  bool has_previous_ = false;
  double origin_s_ = 0.0;
  double previous_t_s_ = 0.0;
  double duration_s_ = 0.0;
  std::uint64_t cycles_ = 0;
  double distance_m_ = 0.0;
  double top_speed_mps_ = 0.0;
  messages::SupervisorMode previous_mode_ = messages::SupervisorMode::kStandby;
  messages::StopCause previous_cause_ = messages::StopCause::kNone;
  std::uint32_t previous_faults_ = 0;
  std::uint32_t ever_latched_ = 0;
  std::vector<StopEvent> stops_;
  LatencyHistogram applied_latency_;
  LatencyHistogram frame_latency_;
  LatencyHistogram imu_latency_;
  std::uint64_t commands_accepted_ = 0;
  SlaveStepResult last_;
};

}  // namespace teleop::slave

#pragma once
// The operator's side of `teleop-master drive`: the master's emergency stop shared by the
// threads that decide it, and the 100 Hz driver-controls stream.
//
// The stream runs on a PeriodicLoop (absolute deadlines every hw::kDriverControlsPeriod,
// 10 ms, SCHED_FIFO where permitted). Each cycle samples the input (the scripted driver or the
// evdev wheel and pedals) and publishes that sample at once: the input-to-publish delay is
// the sampling and the write (tens of microseconds), not up to a period. The rate is the
// period's, 100 Hz, whatever the input does: the slave's link-loss bound counts on a steady
// stream, and a sample is at most 10 ms older than the input when it is written.

#include <atomic>
#include <cstdint>
#include <expected>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "teleop/master/control_channel.hpp"
#include "teleop/master/estop_publisher.hpp"
#include "teleop/master/operator_stop.hpp"
#include "teleop/core/latest_value.hpp"
#include "teleop/core/periodic_loop.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/master/hw/driver_controls_generator.hpp"
#include "teleop/master/hw/operator_input.hpp"
#include "teleop/messages/driver_controls.hpp"

namespace teleop::master {

// The master's emergency stop and reset (OperatorStop), shared by the operator's thread, the
// control channel's thread and the vehicle-state callback (none of them the 1 kHz loop), and
// its word on the emergency-stop topic, set under the same lock so that words from two
// threads reach the topic in the order they were decided.
class SharedOperatorStop {
 public:
  explicit SharedOperatorStop(EstopPublisher& publisher) : publisher_{publisher} {}

  OperatorStopOutput Update(double now_s, bool input_estop, bool input_reset);
  /// `teleop-master estop engage|release|status` and the vehicle's part of `reset`.
  std::expected<std::string, std::string> Run(ControlCommand command, double now_s,
                                              bool has_operator);
  [[nodiscard]] bool EngagedWithin(double now_s, double window_s) const;
  [[nodiscard]] bool engaged() const;
  [[nodiscard]] std::uint64_t engagements() const;

 private:
  mutable std::mutex mutex_;
  OperatorStop stop_;
  EstopPublisher& publisher_;
};

// The operator's driver-controls stream: the generator numbers and stamps the samples (so
// Write, not Publish). Samples the input does not stand behind (a lost device) are published
// too: they are the safe stop, which the slave acts on at once rather than after its
// link-loss timeout.
class OperatorPublisher {
 public:
  OperatorPublisher(dds::Participant& participant, std::unique_ptr<hw::OperatorInput> input,
                    std::uint32_t vehicle_id, int fifo_priority, SharedOperatorStop& stop);
  ~OperatorPublisher() { Stop(); }
  OperatorPublisher(const OperatorPublisher&) = delete;
  OperatorPublisher& operator=(const OperatorPublisher&) = delete;

  /// Starts the stream (once; later calls do nothing): returns an empty string, or a warning
  /// that it runs at normal priority and why.
  std::string Start();
  /// Ends the stream after its current sample and joins its thread. Idempotent.
  void Stop() { loop_.Stop(); }

  [[nodiscard]] bool realtime() const noexcept { return realtime_; }
  [[nodiscard]] std::uint64_t published() const noexcept { return published_.load(); }
  [[nodiscard]] std::uint64_t invalid() const noexcept { return invalid_.load(); }
  /// The driver controls last published, for the run folder's CSV (one reader thread).
  [[nodiscard]] std::optional<messages::DriverControls> LastPublished() noexcept;
  /// Why the last sample was the safe stop, or none while the input is valid.
  [[nodiscard]] std::optional<hw::InputFault> fault() const noexcept;

 private:
  void Cycle();

  std::unique_ptr<hw::OperatorInput> input_;
  hw::DriverControlsGenerator generator_;
  dds::Writer<messages::DriverControls> writer_;
  SharedOperatorStop* stop_word_;
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> invalid_{0};
  std::atomic<int> fault_{-1};
  LatestValue<messages::DriverControls> last_published_;
  bool started_ = false;
  bool realtime_ = false;
  PeriodicLoop loop_;  // last: its thread uses everything above, and stops first
};

}  // namespace teleop::master

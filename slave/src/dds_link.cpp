#include "dds_link.hpp"

#include <chrono>

#include "teleop/dds/clock.hpp"

namespace teleop::slave {
namespace {

constexpr auto kVehicleStatePeriod = std::chrono::milliseconds{10};
constexpr int kRangesEvery = 5;  // 20 Hz

dds::ReaderOptions OptionsFor(std::uint32_t vehicle_id) {
  dds::ReaderOptions options;
  options.key = vehicle_id;  // only this vehicle's controls
  return options;
}

dds::HealthPublisherOptions HealthOptionsFor(std::uint32_t vehicle_id) {
  dds::HealthPublisherOptions options;
  options.system_id = vehicle_id;
  options.role = messages::Role::kSlave;
  return options;
}

}  // namespace

DdsDriverControlsSource::DdsDriverControlsSource(dds::Participant& participant,
                                                 std::uint32_t vehicle_id)
    : reader_(participant, OptionsFor(vehicle_id)) {}

std::optional<ReceivedDriverControls> DdsDriverControlsSource::TakeLatest(double now_s) noexcept {
  dds::Received<messages::DriverControls> received;
  if (!reader_.TryTakeLatest(received)) {
    return std::nullopt;
  }
  // The stamps are UTC (CLOCK_REALTIME, as the master made them); the loop runs on
  // CLOCK_MONOTONIC. Both clocks read now give the offset between the two time bases.
  const double realtime_to_loop_s =
      now_s - static_cast<double>(dds::RealtimeNowNs()) * 1e-9;
  ReceivedDriverControls sample;
  sample.controls = received.message;
  sample.source_time_s =
      static_cast<double>(received.message.header.source_stamp_ns) * 1e-9 + realtime_to_loop_s;
  sample.receive_time_s =
      static_cast<double>(received.reception_stamp_ns) * 1e-9 + realtime_to_loop_s;
  return sample;
}

SlavePublisher::SlavePublisher(dds::Participant& participant, std::uint32_t vehicle_id,
                               LatestValue<SlaveOutputs>& outputs)
    : vehicle_id_(vehicle_id),
      outputs_(outputs),
      vehicle_state_writer_(participant),
      ranges_writer_(participant),
      health_(participant, HealthOptionsFor(vehicle_id)),
      thread_([this] { Run(); }) {}

SlavePublisher::~SlavePublisher() {
  stop_.store(true);
  if (thread_.joinable()) {
    thread_.join();
  }
}

void SlavePublisher::Run() {
  SlaveOutputs outputs;
  SupervisorMode reported_mode = SupervisorMode::kStandby;
  std::uint32_t reported_faults = 0;
  bool reported = false;
  int cycle = 0;
  auto next = std::chrono::steady_clock::now();
  while (!stop_.load()) {
    next += kVehicleStatePeriod;
    std::this_thread::sleep_until(next);  // a publisher's own pace, not synchronisation
    if (!outputs_.ReadNew(outputs)) {
      continue;  // the loop has not run since: publish nothing stale
    }
    outputs.vehicle_state.header.key = vehicle_id_;
    (void)vehicle_state_writer_.Publish(outputs.vehicle_state);
    if (++cycle % kRangesEvery == 0) {
      outputs.ranges.header.key = vehicle_id_;
      (void)ranges_writer_.Publish(outputs.ranges);
    }
    if (!reported || outputs.mode != reported_mode || outputs.latched_faults != reported_faults) {
      health_.Update(static_cast<std::uint16_t>(outputs.mode), ToString(outputs.mode),
                     outputs.latched_faults, outputs.latched_faults);
      reported_mode = outputs.mode;
      reported_faults = outputs.latched_faults;
      reported = true;
    }
  }
}

}  // namespace teleop::slave

#include "teleop/slave/dds_link.hpp"

#include <chrono>
#include <cmath>

#include "teleop/core/periodic_loop.hpp"
#include "teleop/core/realtime_priority.hpp"
#include "teleop/dds/clock.hpp"

namespace teleop::slave {
namespace {

// Ranges, health rejections and (when IMU frames stop after the first) the vehicle state: 20 Hz.
constexpr auto kSlowPeriod = std::chrono::milliseconds{50};

dds::ReaderOptions ControlsOptionsFor(std::uint32_t vehicle_id, double max_command_age_s) {
  dds::ReaderOptions options;
  options.key = vehicle_id;  // only this vehicle's controls
  options.max_age = std::chrono::nanoseconds{std::llround(max_command_age_s * 1e9)};
  // The supervisor judges every sample that decodes: it counts each rejection by reason and
  // honours an emergency-stop flag even in an invalid sample.
  options.deliver_invalid = true;
  // Several writers (the commander and whoever else writes) at up to 1 kHz between two 5 ms
  // steps.
  options.queue_capacity = 64;
  return options;
}

dds::ReaderOptions StopOptionsFor(std::uint32_t vehicle_id) {
  dds::ReaderOptions options;
  options.key = vehicle_id;
  return options;
}

dds::HealthPublisherOptions HealthOptionsFor(std::uint32_t vehicle_id) {
  dds::HealthPublisherOptions options;
  options.system_id = vehicle_id;
  options.role = messages::Role::kSlave;
  return options;
}

// Posts `arrival` for every queued sample (the reader calls it after the push); none without.
template <class Msg>
typename dds::Reader<Msg>::Callback ArrivalCallback(Wakeup* arrival) {
  if (arrival == nullptr) return {};
  return [arrival](const dds::Received<Msg>&) { arrival->Post(); };
}

}  // namespace

SlaveOutputs OutputsOf(const SlaveStepResult& result) noexcept {
  return {result.vehicle_state, result.ranges, result.supervisor.mode,
          result.supervisor.latched_faults, result.supervisor.RejectedTotal(),
          static_cast<std::uint32_t>(result.supervisor.foreign_writer_count)};
}

DdsDriverControlsSource::DdsDriverControlsSource(dds::Participant& participant,
                                                 std::uint32_t vehicle_id,
                                                 double max_command_age_s,
                                                 double arming_grace_s, Wakeup* arrival)
    : reader_(participant, ControlsOptionsFor(vehicle_id, max_command_age_s),
              ArrivalCallback<messages::DriverControls>(arrival)),
      stop_reader_(participant, StopOptionsFor(vehicle_id),
                   ArrivalCallback<messages::EmergencyStop>(arrival)),
      arming_grace_s_(arming_grace_s) {}

void DdsDriverControlsSource::Take(double now_s, DriverInputs& inputs) noexcept {
  // The reception stamps are this host's CLOCK_REALTIME; the loop runs on CLOCK_MONOTONIC.
  // Both clocks read now give the offset between the two time bases. The source time is the
  // reception less the sample's transit age, judged by this host's clock alone: the writer's
  // clock may differ from ours by any offset.
  const double realtime_to_loop_s = now_s - static_cast<double>(dds::RealtimeNowNs()) * 1e-9;
  inputs.count = 0;
  dds::Received<messages::DriverControls> received;
  while (inputs.count < inputs.samples.size() && reader_.TryTake(received)) {
    ReceivedDriverControls& sample = inputs.samples[inputs.count++];
    sample.controls = received.message;
    sample.writer = received.writer;
    // Non-finite and out-of-range values stay in the fields for the supervisor to judge,
    // except an unknown gear, which decodes as park: keep the reader's word for that.
    sample.invalid_at_edge = received.verdict == dds::SampleVerdict::kOutOfRange;
    sample.receive_time_s =
        static_cast<double>(received.reception_stamp_ns) * 1e-9 + realtime_to_loop_s;
    sample.source_time_s = sample.receive_time_s - static_cast<double>(received.age_ns) * 1e-9;
  }
  UpdateStations();
  bool engaged = untracked_station_engaged_;
  for (std::size_t i = 0; i < station_count_; ++i) engaged = engaged || stations_[i].engaged;
  inputs.remote_emergency_stop = engaged;
  if (!first_take_s_) first_take_s_ = now_s;
  inputs.arming_inhibited = now_s - *first_take_s_ < arming_grace_s_;
}

void DdsDriverControlsSource::UpdateStations() noexcept {
  dds::Received<messages::EmergencyStop> received;
  while (stop_reader_.TryTake(received)) {
    const messages::EmergencyStop& stop = received.message;
    Station* station = nullptr;
    for (std::size_t i = 0; i < station_count_; ++i) {
      if (stations_[i].name == stop.station) station = &stations_[i];
    }
    if (station == nullptr && station_count_ < stations_.size()) {
      station = &stations_[station_count_++];
      station->name = stop.station;
    }
    if (station == nullptr) {
      untracked_station_engaged_ = untracked_station_engaged_ || stop.engaged;
      continue;
    }
    station->engaged = stop.engaged;
  }
}

EdgeDrops DdsDriverControlsSource::Drops() const noexcept {
  const dds::ReaderStatus status = reader_.Status();
  return EdgeDrops{status.filtered_by_key, status.dropped_queue_full};
}

SlavePublisher::SlavePublisher(dds::Participant& participant, std::uint32_t vehicle_id,
                               const DdsDriverControlsSource* source, int priority)
    : vehicle_id_(vehicle_id),
      source_(source),
      vehicle_state_writer_(participant),
      ranges_writer_(participant),
      health_(participant, HealthOptionsFor(vehicle_id)),
      thread_([this] { Run(); }) {
  if (const std::string refusal = SetFifoPriority(thread_.native_handle(), priority);
      !refusal.empty()) {
    warning_ = "SCHED_FIFO not granted to the slave's publisher (" + refusal +
               "): it runs at normal priority";
  }
}

SlavePublisher::~SlavePublisher() {
  stop_.store(true);
  wakeup_.Post();
  if (thread_.joinable()) {
    thread_.join();
  }
}

void SlavePublisher::Offer(const SlaveStepResult& result) noexcept {
  newest_.Write(OutputsOf(result));
  if (!result.new_imu_frame) return;
  if (states_.TryPush(result.vehicle_state)) {
    wakeup_.Post();
  } else {
    dropped_.fetch_add(1, std::memory_order_relaxed);
  }
}

void SlavePublisher::Run() {
  using Clock = std::chrono::steady_clock;
  SlaveOutputs outputs;
  bool have_outputs = false;
  messages::VehicleState state;
  messages::SupervisorMode reported_mode = messages::SupervisorMode::kStandby;
  std::uint32_t reported_faults = 0;
  bool reported = false;
  // Until the first IMU frame is decoded the state's motion fields hold no measurement (zero
  // specific force reads as free fall to the master's cueing): no vehicle state goes out
  // before it; the mode and faults go out on the health topic meanwhile.
  bool imu_measured = false;
  auto last_state = Clock::now();
  auto next_slow = Clock::now() + kSlowPeriod;
  while (!stop_.load()) {
    // Woken by each new IMU frame; otherwise at the slow pace (a timeout, not a sync point).
    (void)wakeup_.WaitUntil(
        std::chrono::duration_cast<std::chrono::nanoseconds>(next_slow.time_since_epoch())
            .count());
    while (states_.TryPop(state)) {
      state.header.key = vehicle_id_;
      (void)vehicle_state_writer_.Publish(state);
      last_state = Clock::now();
      imu_measured = true;
    }
    if (newest_.ReadNew(outputs)) have_outputs = true;
    if (!have_outputs) continue;  // the loop has not run yet: nothing to publish
    if (!reported || outputs.mode != reported_mode || outputs.latched_faults != reported_faults) {
      health_.Update(static_cast<std::uint16_t>(outputs.mode), ToString(outputs.mode),
                     outputs.latched_faults, outputs.latched_faults);
      reported_mode = outputs.mode;
      reported_faults = outputs.latched_faults;
      reported = true;
    }
    const auto now = Clock::now();
    if (now < next_slow) continue;
    next_slow += kSlowPeriod;
    if (next_slow <= now) next_slow = now + kSlowPeriod;
    if (imu_measured && now - last_state >= kSlowPeriod) {
      // No IMU frame for a while: the newest state (its last measured motion), so that the
      // master still sees the mode.
      outputs.vehicle_state.header.key = vehicle_id_;
      (void)vehicle_state_writer_.Publish(outputs.vehicle_state);
      last_state = now;
    }
    outputs.ranges.header.key = vehicle_id_;
    (void)ranges_writer_.Publish(outputs.ranges);
    const EdgeDrops drops = source_ != nullptr ? source_->Drops() : EdgeDrops{};
    health_.UpdateRejections(outputs.rejected_commands + drops.wrong_vehicle + drops.queue_full,
                             outputs.foreign_writers);
  }
}

}  // namespace teleop::slave

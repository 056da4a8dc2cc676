#include "teleop/master/dds_link.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

namespace teleop::master {
namespace {

using Clock = std::chrono::steady_clock;

std::int64_t MonotonicNowNs() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

double MonotonicNowS() noexcept {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

messages::PoseMessage ToPoseMessage(const Array6& pose) noexcept {
  return {pose[0], pose[1], pose[2], pose[3], pose[4], pose[5]};
}

messages::PlatformMode ToMessageMode(PlatformMode mode, std::uint32_t faults) noexcept {
  switch (mode) {
    case PlatformMode::kOff: return messages::PlatformMode::kInit;
    case PlatformMode::kHoming: return messages::PlatformMode::kHoming;
    case PlatformMode::kParked:
      return faults == kFaultNone ? messages::PlatformMode::kParked
                                  : messages::PlatformMode::kFault;
    case PlatformMode::kEngaged: return messages::PlatformMode::kRunning;
    case PlatformMode::kParking: return messages::PlatformMode::kParking;
  }
  return messages::PlatformMode::kFault;
}

// The master's Health.active_faults: the platform's latched faults (kFault*, bits 0-9) and
// this bit while the operator's input is lost (its samples are the safe stop).
constexpr std::uint32_t kHealthOperatorInputLost = 1u << 31;

messages::PlatformState ToPlatformState(const LoopSnapshot& snapshot, std::uint32_t platform_id,
                                        double period_s, const LoopStatistics& statistics) {
  messages::PlatformState state;
  state.header.key = platform_id;
  state.mode = ToMessageMode(snapshot.mode, snapshot.faults);
  state.X_AB_commanded = ToPoseMessage(snapshot.X_AB_commanded);
  state.X_AB_encoder = ToPoseMessage(snapshot.X_AB_encoder);
  state.X_AB_potentiometer = ToPoseMessage(snapshot.X_AB_potentiometer);
  state.fk_iterations = static_cast<std::uint32_t>(std::max(snapshot.fk_iterations, 0));
  state.fk_residual_m = std::sqrt(std::max(snapshot.fk_residual_m2, 0.0));
  state.leg_length_commanded_m = snapshot.leg_length_commanded_m;
  state.leg_length_encoder_m = snapshot.leg_length_encoder_m;
  // The actuator leg lengths the potentiometer pose implies (IK of it): comparable with the
  // other two leg-length arrays, unlike the raw lengths of the measurement hexapod.
  state.potentiometer_length_m = snapshot.potentiometer_length_m;
  // The force feed-forward the controller commands (inverse dynamics of the setpoint).
  state.actuator_force_n = snapshot.actuator_force_n;
  state.latched_faults = snapshot.faults;
  state.loop_period_s = period_s;
  state.loop_cycle_time_max_s = statistics.cycle_max_s;
  state.loop_overruns = statistics.overruns;
  return state;
}

}  // namespace

dds::ParticipantOptions MasterParticipantOptions(const DriveOptions& options) {
  dds::ParticipantOptions participant_options;
  if (!options.profiles_file.empty()) {
    if (!std::filesystem::exists(options.profiles_file)) {
      throw dds::SetupError("DDS profiles file " + options.profiles_file.string() +
                            " does not exist (--profiles-file)");
    }
    participant_options.profiles_file = options.profiles_file;
  }
  participant_options.profile = options.profile;
  participant_options.domain_id = options.domain_id;
  participant_options.interface_address = options.interface_address;
  participant_options.initial_peers = options.initial_peers;
  participant_options.discovery_server = options.discovery_server;
  participant_options.name = "teleop-master";
  if (!options.security_dir.empty()) participant_options.security_dir = options.security_dir;
  if (options.partition) participant_options.partition = *options.partition;
  // The operator's stream and the vehicle's state must not wait for a busy host's other work.
  participant_options.thread_priority = FeederPriority(options.fifo_priority);
  return participant_options;
}

namespace {

dds::ReaderOptions VehicleReaderOptions(std::uint32_t vehicle_id) {
  dds::ReaderOptions options;
  options.key = vehicle_id;
  options.queue_capacity = 0;  // the callback is the only hand-off
  return options;
}

}  // namespace

VehicleStateLink::VehicleStateLink(dds::Participant& participant, std::uint32_t vehicle_id,
                                   LatestValue<VehicleSample>& vehicle_in,
                                   const SharedOperatorStop& operator_stop,
                                   const std::atomic<bool>& operator_ended,
                                   Clock::time_point drive_start)
    : vehicle_in_(vehicle_in),
      operator_stop_(operator_stop),
      operator_ended_(operator_ended),
      drive_start_(drive_start),
      reader_(participant, VehicleReaderOptions(vehicle_id),
              [this](const dds::Received<messages::VehicleState>& received) {
                const VehicleSample sample{received.message, received.age_ns, MonotonicNowNs()};
                const double t_s =
                    std::chrono::duration<double>(Clock::now() - drive_start_).count();
                const bool operator_estop =
                    operator_stop_.EngagedWithin(MonotonicNowS(), kOperatorStopWindow_s);
                const std::lock_guard lock{mutex_};
                vehicle_in_.Write(sample);
                ++received_;
                if (std::optional<VehicleModeChange> change = stop_log_.Observe(
                        received.message, t_s, operator_estop, operator_ended_.load())) {
                  pending_.push_back(*change);
                }
              }) {}

std::deque<VehicleModeChange> VehicleStateLink::TakeChanges() {
  std::deque<VehicleModeChange> changes;
  const std::lock_guard lock{mutex_};
  changes.swap(pending_);
  return changes;
}

std::uint64_t VehicleStateLink::received() const {
  const std::lock_guard lock{mutex_};
  return received_;
}

VehicleStateLink::Stops VehicleStateLink::StopsSoFar() const {
  const std::lock_guard lock{mutex_};
  return {.stops = stop_log_.stops(),
          .changes = stop_log_.changes(),
          .mode = stop_log_.mode(),
          .first_uncommanded = stop_log_.FirstUncommanded()};
}

PlatformStateLink::PlatformStateLink(dds::Participant& participant, std::uint32_t platform_id,
                                     double period_s)
    : platform_id_(platform_id),
      period_s_(period_s),
      writer_(participant),
      health_(participant, {.system_id = platform_id,
                            .role = messages::Role::kMaster,
                            .period = std::chrono::milliseconds{500}}) {
  health_.Update(static_cast<std::uint16_t>(PlatformMode::kOff),
                 PlatformModeName(PlatformMode::kOff), kFaultNone, kFaultNone);
}

bool PlatformStateLink::Publish(const LoopSnapshot& snapshot, const LoopStatistics& statistics,
                                bool operator_input_lost) {
  messages::PlatformState state = ToPlatformState(snapshot, platform_id_, period_s_, statistics);
  const bool written = writer_.Publish(state);
  const std::uint32_t input_lost = operator_input_lost ? kHealthOperatorInputLost : 0;
  health_.Update(static_cast<std::uint16_t>(snapshot.mode), PlatformModeName(snapshot.mode),
                 snapshot.faults, snapshot.faults | input_lost);
  return written;
}

}  // namespace teleop::master

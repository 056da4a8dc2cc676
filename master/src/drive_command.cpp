#include "drive_command.hpp"

#include <pthread.h>
#include <sched.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "control_channel.hpp"
#include "drive_loop.hpp"
#include "drive_record.hpp"
#include "estop_publisher.hpp"
#include "operator_stop.hpp"
#include "teleop/core/latest_value.hpp"
#include "teleop/core/periodic_loop.hpp"
#include "teleop/dds/clock.hpp"
#include "teleop/dds/health_publisher.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/messages/platform_state.hpp"
#include "teleop/master/hw/driver_controls_generator.hpp"
#include "teleop/master/hw/operator_input.hpp"
#include "teleop/master/hw/scripted_driver.hpp"
#include "teleop/master/platform_rig.hpp"
#include "teleop/messages/driver_controls.hpp"
#include "teleop/messages/vehicle_state.hpp"
#include "teleop/vehicle/scenario.hpp"

namespace teleop::master {

const char* PlatformModeName(PlatformMode mode) noexcept {
  switch (mode) {
    case PlatformMode::kOff: return "off";
    case PlatformMode::kHoming: return "homing";
    case PlatformMode::kParked: return "parked";
    case PlatformMode::kEngaged: return "engaged";
    case PlatformMode::kParking: return "parking";
  }
  return "unknown";
}

const char* EndReasonName(DriveEndReason reason) noexcept {
  switch (reason) {
    case DriveEndReason::kDuration: return "duration";
    case DriveEndReason::kSignal: return "signal";
    case DriveEndReason::kVehicleLost: return "vehicle_lost";
    case DriveEndReason::kFault: return "fault";
    case DriveEndReason::kHomingFailed: return "homing_failed";
  }
  return "unknown";
}

std::optional<DriveEndReason> DriveEndDue(const DriveOptions& options,
                                          const DriveTick& tick) noexcept {
  const bool time_up = options.duration_s > 0.0 && tick.elapsed_s >= options.duration_s;
  if (!tick.driving) {
    if (tick.stop_requested) return DriveEndReason::kSignal;
    if (time_up) return DriveEndReason::kDuration;
    if ((tick.ends_on_fault && tick.faults != kFaultNone) ||
        tick.pending_word_s > kDriveSettleTimeout_s) {
      return DriveEndReason::kHomingFailed;
    }
    return std::nullopt;
  }
  if (tick.ends_on_fault && tick.faults != kFaultNone) return DriveEndReason::kFault;
  // Before any vehicle state the platform waits engaged at home: a slave may start later.
  // A lost vehicle's cue washes out first (the fade takes 2 s by default), so that the
  // platform is at home when parking begins.
  const bool washed_out = tick.cue_engagement <= 1e-9;
  if (tick.vehicle_samples > 0 && tick.vehicle_stale_s > options.park_after_vehicle_loss_s &&
      (washed_out ||
       tick.vehicle_stale_s > options.park_after_vehicle_loss_s + kDriveSettleTimeout_s)) {
    return DriveEndReason::kVehicleLost;
  }
  if (tick.stop_requested) return DriveEndReason::kSignal;
  if (time_up) return DriveEndReason::kDuration;
  return std::nullopt;
}

namespace {

using Clock = std::chrono::steady_clock;

// Loop statistics scan two histograms of 20000 bins: read them at this rate, not every tick.
constexpr int kStatisticsEveryTicks = 25;

std::int64_t MonotonicNowNs() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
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

std::string FaultList(std::uint32_t faults) {
  if (faults == kFaultNone) {
    return "none";
  }
  std::string list;
  for (std::uint32_t bit = 1; bit != 0 && bit <= faults; bit <<= 1) {
    if ((faults & bit) != 0) {
      list += std::string{list.empty() ? "" : ", "} + FaultName(bit);
    }
  }
  return list;
}

// The master's Health.active_faults: the platform's latched faults (kFault*, bits 0-9) and
// this bit while the operator's input is lost (its samples are the safe stop).
constexpr std::uint32_t kHealthOperatorInputLost = 1u << 31;

double MonotonicNowS() noexcept {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// The master's emergency stop and reset (OperatorStop), shared by the operator's thread, the
// control channel's thread and the vehicle-state callback (none of them the 1 kHz loop), and
// its word on the emergency-stop topic, set under the same lock so that words from two
// threads reach the topic in the order they were decided.
class SharedOperatorStop {
 public:
  explicit SharedOperatorStop(EstopPublisher& publisher) : publisher_{publisher} {}

  OperatorStopOutput Update(double now_s, bool input_estop, bool input_reset) {
    const std::lock_guard lock{mutex_};
    const OperatorStopOutput out = stop_.Update(now_s, input_estop, input_reset);
    publisher_.Set(out.engaged, stop_.Describe());
    return out;
  }
  std::expected<std::string, std::string> Run(ControlCommand command, double now_s,
                                              bool has_operator) {
    const std::lock_guard lock{mutex_};
    std::expected<std::string, std::string> result;
    switch (command) {
      case ControlCommand::kEstopEngage: result = stop_.Engage(now_s); break;
      case ControlCommand::kEstopRelease: result = stop_.Release(now_s); break;
      case ControlCommand::kEstopStatus: result = "emergency stop " + stop_.Describe(); break;
      case ControlCommand::kReset:
        result = has_operator
                     ? stop_.Reset(now_s)
                     : std::unexpected{std::string{"this drive has no operator "
                                                   "(--driver-scenario, --operator-input): no "
                                                   "driver controls carry a reset"}};
        break;
      case ControlCommand::kHome:
      case ControlCommand::kEngage:
      case ControlCommand::kPark:
      case ControlCommand::kStatus:
        result = std::unexpected{std::string{"not an emergency-stop command: "} +
                                 ToString(command)};
        break;
    }
    publisher_.Set(stop_.engaged(), stop_.Describe());
    return result;
  }
  [[nodiscard]] bool EngagedWithin(double now_s, double window_s) const {
    const std::lock_guard lock{mutex_};
    return stop_.EngagedWithin(now_s, window_s);
  }
  [[nodiscard]] bool engaged() const {
    const std::lock_guard lock{mutex_};
    return stop_.engaged();
  }
  [[nodiscard]] std::uint64_t engagements() const {
    const std::lock_guard lock{mutex_};
    return stop_.engagements();
  }

 private:
  mutable std::mutex mutex_;
  OperatorStop stop_;
  EstopPublisher& publisher_;
};

std::string Hex(std::uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%x", value);
  return text;
}

// "vehicle 1: mode stopping, stop cause link_loss at 12.34 s, 3.21 m/s, latched faults 0x0"
std::string DescribeChange(std::uint32_t vehicle_id, const VehicleModeChange& change) {
  char text[256];
  std::snprintf(text, sizeof text,
                "vehicle %u: mode %s%s%s, stop cause %s at %.2f s, %.2f m/s, latched faults %s",
                vehicle_id, change.from_mode ? messages::ToString(*change.from_mode) : "",
                change.from_mode ? " -> " : "", messages::ToString(change.mode),
                messages::ToString(change.cause), change.t_s, change.speed_mps,
                Hex(change.latched_faults).c_str());
  std::string line = text;
  if (change.stop) {
    line += std::string{"; a stop ("} + ToString(change.stop->owner) +
            (change.stop->after_operator ? ", after the operator's end)" : ")");
  }
  return line;
}

// The operator's 100 Hz driver-controls stream: polls the operator input (the scripted
// driver of a scenario, or the evdev wheel and pedals) from its own thread and writes the
// stamped driver controls (the generator numbers and stamps them, so Write, not Publish).
// Samples the input does not stand behind (a lost device) are published too: they are the
// safe stop, which the slave acts on at once rather than after its link-loss timeout.
class DriverPublisher {
 public:
  DriverPublisher(dds::Participant& participant, std::unique_ptr<hw::OperatorInput> input,
                  std::uint32_t vehicle_id, int fifo_priority, SharedOperatorStop& stop)
      : input_(std::move(input)),
        generator_(*input_, vehicle_id),
        writer_(participant),
        stop_word_(&stop),
        fifo_priority_(fifo_priority) {}
  ~DriverPublisher() { Stop(); }
  DriverPublisher(const DriverPublisher&) = delete;
  DriverPublisher& operator=(const DriverPublisher&) = delete;

  // Starts the thread and asks SCHED_FIFO for it, as PeriodicLoop does for the loop: returns
  // an empty string, or a warning that it runs at normal priority and why.
  std::string Start() {
    if (thread_.joinable()) {
      return {};
    }
    thread_ = std::thread([this] { Run(); });
    if (fifo_priority_ <= 0) {
      return {};
    }
    sched_param parameters{};
    parameters.sched_priority = fifo_priority_;
    const int error = ::pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &parameters);
    if (error != 0) {
      return std::string{"SCHED_FIFO not granted to the driver-controls publisher ("} +
             std::strerror(error) + "): it runs at normal priority";
    }
    realtime_ = true;
    return {};
  }
  [[nodiscard]] bool realtime() const noexcept { return realtime_; }
  void Stop() {
    stop_.store(true);
    if (thread_.joinable()) {
      thread_.join();
    }
  }
  [[nodiscard]] std::uint64_t published() const noexcept { return published_.load(); }
  [[nodiscard]] std::uint64_t invalid() const noexcept { return invalid_.load(); }
  /// The driver controls last published, for the run folder's CSV (one reader thread).
  [[nodiscard]] std::optional<messages::DriverControls> LastPublished() noexcept {
    messages::DriverControls controls;
    return last_published_.Read(controls) ? std::optional{controls} : std::nullopt;
  }
  /// Why the last sample was the safe stop, or none while the input is valid.
  [[nodiscard]] std::optional<hw::InputFault> fault() const noexcept {
    const int fault = fault_.load();
    return fault < 0 ? std::nullopt : std::optional{static_cast<hw::InputFault>(fault)};
  }

 private:
  void Run() {
    auto next = Clock::now();
    while (!stop_.load()) {
      next += hw::kDriverControlsPeriod;
      std::this_thread::sleep_until(next);  // the publisher's own pace
      const double now_s = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
      hw::DriverControlsSample sample = generator_.Step(now_s, dds::RealtimeNowNs());
      // The input's e-stop and reset become the master's (with the terminal's): the flag in
      // every sample while engaged, a reset press held long enough not to be lost.
      const OperatorStopOutput word = stop_word_->Update(now_s, sample.controls.emergency_stop,
                                                         sample.controls.reset_request);
      sample.controls.emergency_stop = word.engaged;
      sample.controls.reset_request = word.reset_request;
      if (!sample.valid) {
        invalid_.fetch_add(1);
      }
      fault_.store(sample.fault ? static_cast<int>(*sample.fault) : -1);
      if (writer_.Write(sample.controls)) {
        published_.fetch_add(1);
        last_published_.Write(sample.controls);
      }
    }
  }

  std::unique_ptr<hw::OperatorInput> input_;
  hw::DriverControlsGenerator generator_;
  dds::Writer<messages::DriverControls> writer_;
  SharedOperatorStop* stop_word_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> invalid_{0};
  std::atomic<int> fault_{-1};
  LatestValue<messages::DriverControls> last_published_;
  int fifo_priority_;
  bool realtime_ = false;
  std::thread thread_;
};

// The operator's word on the platform: `teleop-master home|engage|park|status` from the
// control channel's thread and --engage at start. Each word is judged on the supervisor's
// last snapshot and passed to the controller (whose requests are atomic); an engage before
// homing is done waits here, and the supervisor carries it out once the platform is parked at
// home. The lock keeps a word and the state it was judged on together; the loop never takes it.
class PlatformWord {
 public:
  explicit PlatformWord(PlatformController& controller) : controller_(controller) {}

  // Supervisor: the newest snapshot, and whether the drive is ending (every word refused).
  void Observe(const LoopSnapshot& snapshot, bool ending, double now_s) {
    const std::lock_guard lock{mutex_};
    mode_ = snapshot.mode;
    faults_ = snapshot.faults;
    ending_ = ending;
    const bool homed = mode_ != PlatformMode::kOff && mode_ != PlatformMode::kHoming;
    if (faults_ != kFaultNone || mode_ == PlatformMode::kEngaged || ending) {
      engage_pending_ = false;
    }
    if (engage_pending_ && mode_ == PlatformMode::kParked && snapshot.cycle > 1) {
      controller_.RequestEngage();
    }
    const bool waiting = engage_pending_ || (homing_asked_ && !homed && faults_ == kFaultNone);
    if (!waiting) {
      word_since_s_.reset();
    }
    now_s_ = now_s;
  }
  // Seconds since a word to home or engage that is not done yet; negative when none waits.
  [[nodiscard]] double PendingSeconds() const {
    const std::lock_guard lock{mutex_};
    return word_since_s_ ? now_s_ - *word_since_s_ : -1.0;
  }
  [[nodiscard]] bool home_asked() const {
    const std::lock_guard lock{mutex_};
    return homing_asked_;
  }

  std::expected<std::string, std::string> Run(ControlCommand command, double now_s) {
    const std::lock_guard lock{mutex_};
    if (command == ControlCommand::kStatus) {
      return "platform " + DescribeLocked();
    }
    if (ending_) {
      return std::unexpected{std::string{"refused: the drive is stopping: the platform parks "
                                         "before the process exits"}};
    }
    const bool latched = faults_ != kFaultNone;
    const std::string fault_refusal = "refused: a fault is latched: " + FaultList(faults_) +
                                      " (`teleop-master reset` clears it once parked)";
    switch (command) {
      case ControlCommand::kHome:
        if (latched) return std::unexpected{fault_refusal};
        if (mode_ == PlatformMode::kOff) {
          HomeLocked(now_s);
          return std::string{"homing: the potentiometers give the leg lengths, then the "
                             "platform parks at home"};
        }
        if (mode_ == PlatformMode::kHoming) return std::string{"already homing"};
        return "already homed: platform " + DescribeLocked();
      case ControlCommand::kEngage:
        if (latched) return std::unexpected{fault_refusal};
        switch (mode_) {
          case PlatformMode::kEngaged: return std::string{"already engaged"};
          case PlatformMode::kParking:
            return std::unexpected{std::string{"refused: the platform is parking to home; "
                                               "engage once it is parked"}};
          case PlatformMode::kOff:
            HomeLocked(now_s);
            AskEngageLocked(now_s);
            return std::string{"homing, then engaging at home"};
          case PlatformMode::kHoming:
            AskEngageLocked(now_s);
            return std::string{"engaging once homed"};
          case PlatformMode::kParked:
            AskEngageLocked(now_s);
            controller_.RequestEngage();
            return std::string{"engaging"};
        }
        break;
      case ControlCommand::kPark:
        engage_pending_ = false;
        switch (mode_) {
          case PlatformMode::kEngaged:
            controller_.RequestPark();
            return std::string{"parking to home"};
          case PlatformMode::kParking: return std::string{"already parking to home"};
          case PlatformMode::kHoming:
            return std::string{"homing: the platform parks at home and stays parked"};
          case PlatformMode::kParked: return std::string{"already parked"};
          case PlatformMode::kOff:
            return std::string{"already parked (not homed: the legs rest on their brakes)"};
        }
        break;
      case ControlCommand::kStatus:
      case ControlCommand::kReset:
      case ControlCommand::kEstopEngage:
      case ControlCommand::kEstopRelease:
      case ControlCommand::kEstopStatus: break;
    }
    return std::unexpected{std::string{"not a platform command: "} + ToString(command)};
  }

  // `reset`: asks the controller to clear latched faults (it does once parked). Returns what
  // it did, or nullopt when no fault is latched.
  std::optional<std::string> Reset() {
    const std::lock_guard lock{mutex_};
    if (faults_ == kFaultNone || ending_) return std::nullopt;
    controller_.RequestReset();
    return "platform faults (" + FaultList(faults_) + ") cleared once parked";
  }

  // --engage: the operator's word at start.
  void EngageAtStart(double now_s) {
    const std::lock_guard lock{mutex_};
    HomeLocked(now_s);
    AskEngageLocked(now_s);
  }

 private:
  void HomeLocked(double now_s) {
    controller_.RequestStart();
    homing_asked_ = true;
    word_since_s_ = now_s;
  }
  void AskEngageLocked(double now_s) {
    engage_pending_ = true;
    if (!word_since_s_) word_since_s_ = now_s;
  }
  std::string DescribeLocked() const {
    std::string text = PlatformModeName(mode_);
    if (mode_ == PlatformMode::kOff) text += " (not homed)";
    text += ", faults: " + FaultList(faults_);
    if (engage_pending_) text += ", engaging once parked at home";
    if (ending_) text += ", the drive is stopping";
    return text;
  }

  mutable std::mutex mutex_;
  PlatformController& controller_;
  PlatformMode mode_ = PlatformMode::kOff;
  std::uint32_t faults_ = kFaultNone;
  bool ending_ = false;
  bool engage_pending_ = false;
  bool homing_asked_ = false;
  std::optional<double> word_since_s_;
  double now_s_ = 0.0;
};

void CheckOptions(const DriveOptions& options) {
  if (!options.driver_scenario.empty() && !options.operator_config.empty()) {
    throw std::invalid_argument(
        "--driver-scenario and --operator-input both name the operator: give one");
  }
  if (!(options.duration_s >= 0.0) || options.duration_s > 86400.0) {
    throw std::invalid_argument("--duration must be in [0, 86400] s (0: until stopped)");
  }
  if (!(options.vehicle_state_timeout_s > 0.0) || options.vehicle_state_timeout_s > 10.0) {
    throw std::invalid_argument("the vehicle-state timeout must be in (0, 10] s");
  }
  if (!(options.platform_state_rate_hz >= 10.0) || options.platform_state_rate_hz > 200.0) {
    throw std::invalid_argument("the platform-state rate must be in [10, 200] Hz");
  }
  if (options.fifo_priority < 0 || options.fifo_priority > 99) {
    throw std::invalid_argument("the SCHED_FIFO priority must be in [0, 99]");
  }
  if (!(options.park_after_vehicle_loss_s >= 0.1) || options.park_after_vehicle_loss_s > 600.0) {
    throw std::invalid_argument("--park-after-vehicle-loss must be in [0.1, 600] s");
  }
  if (options.ideal_sensors &&
      options.hardware.potentiometers != PotentiometersKind::kSimulated) {
    throw std::invalid_argument(
        "--ideal-sensors is a setting of the simulated potentiometers; hardware.yaml chooses "
        "real ones");
  }
}

messages::PlatformState ToPlatformState(const LoopSnapshot& snapshot, std::uint32_t platform_id,
                                        double period_s, const LoopStatistics& statistics) {
  messages::PlatformState state;
  state.header.key = platform_id;
  state.mode = ToMessageMode(snapshot.mode, snapshot.faults);
  state.X_AB_commanded = ToPoseMessage(snapshot.commanded_pose);
  state.X_AB_encoder = ToPoseMessage(snapshot.encoder_pose);
  state.X_AB_potentiometer = ToPoseMessage(snapshot.potentiometer_pose);
  state.fk_iterations = static_cast<std::uint32_t>(std::max(snapshot.fk_iterations, 0));
  state.fk_residual_m = std::sqrt(std::max(snapshot.fk_residual_m2, 0.0));
  state.leg_length_commanded_m = snapshot.commanded_legs_m;
  state.leg_length_encoder_m = snapshot.encoder_legs_m;
  // The actuator leg lengths the potentiometer pose implies (IK of it): comparable with the
  // other two leg-length arrays, unlike the raw lengths of the measurement hexapod.
  state.potentiometer_length_m = snapshot.potentiometer_legs_m;
  // The force feed-forward the controller commands (inverse dynamics of the setpoint).
  state.actuator_force_n = snapshot.feedforward_forces_N;
  state.latched_faults = snapshot.faults;
  state.loop_period_s = period_s;
  state.loop_cycle_time_max_s = statistics.cycle_max_s;
  state.loop_overruns = statistics.overruns;
  return state;
}

}  // namespace

DriveSummary RunDrive(const PlatformConfig& base_config, const DriveOptions& options,
                      const std::atomic<bool>& stop, std::ostream& log) {
  CheckOptions(options);
  const PlatformConfig config = ConfigForHardware(base_config, options.hardware);
  const double period_s = config.controller.period_s;

  // The run folder is checked before anything else: an unwritable folder fails now, not after
  // a drive whose record is lost (a missing gnuplot only skips the plots).
  std::optional<DriveRecord> record;
  if (!options.out_dir.empty()) {
    record.emplace(FreshRunFolder(options.out_dir, log), options.gnuplot, config, log);
  }

  // DDS first: a missing profiles file or an unknown profile fails before anything moves.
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
  dds::Participant participant{participant_options};
  const auto drive_start = Clock::now();
  if (record) record->SetDriveStart(drive_start);

  // The master's emergency stop, station "master" on the topic: released until the operator
  // engages it; written on change and every 0.5 s by its own thread.
  EstopPublisher estop_publisher{participant, options.vehicle_id, "master", false, "released"};
  SharedOperatorStop operator_stop{estop_publisher};
  // Set when the drive ends its operator's stream: the slave then rightly stops for the
  // silence, which is no stop of the drive's.
  std::atomic<bool> operator_ended{false};

  LatestValue<VehicleSample> vehicle_in;
  LatestValue<LoopSnapshot> snapshots;
  // Fast DDS may call the reader back from more than one thread (UDP and shared memory);
  // LatestValue wants one writer, so they take turns here. The loop never takes this lock.
  std::mutex vehicle_writer_mutex;
  std::uint64_t vehicle_states_received = 0;  // guarded by vehicle_writer_mutex
  VehicleStopLog stop_log;                    // guarded by vehicle_writer_mutex
  std::deque<VehicleModeChange> pending_changes;  // guarded by vehicle_writer_mutex; logged by
                                                  // the supervisor, never on a DDS thread
  dds::ReaderOptions reader_options;
  reader_options.key = options.vehicle_id;
  reader_options.queue_capacity = 0;  // the callback below is the only hand-off
  dds::Reader<messages::VehicleState> vehicle_reader{
      participant, reader_options, [&](const dds::Received<messages::VehicleState>& received) {
        const VehicleSample sample{received.message, received.age_ns, MonotonicNowNs()};
        const double t_s = std::chrono::duration<double>(Clock::now() - drive_start).count();
        const bool operator_estop =
            operator_stop.EngagedWithin(MonotonicNowS(), kOperatorStopWindow_s);
        const std::lock_guard lock{vehicle_writer_mutex};
        vehicle_in.Write(sample);
        ++vehicle_states_received;
        if (std::optional<VehicleModeChange> change = stop_log.Observe(
                received.message, t_s, operator_estop, operator_ended.load())) {
          pending_changes.push_back(*change);
        }
      }};
  dds::Writer<messages::PlatformState> platform_writer{participant};
  dds::HealthPublisher health{participant, {.system_id = options.platform_id,
                                            .role = messages::Role::kMaster,
                                            .period = std::chrono::milliseconds{500}}};
  health.Update(static_cast<std::uint16_t>(PlatformMode::kOff),
                PlatformModeName(PlatformMode::kOff),
                kFaultNone, kFaultNone);

  std::optional<DriverPublisher> driver;
  if (!options.driver_scenario.empty()) {
    driver.emplace(participant,
                   std::make_unique<hw::ScriptedDriver>(
                       vehicle::LoadScenario(options.driver_scenario).timeline,
                       hw::ScriptInterpolation::kStep),
                   options.vehicle_id, FeederPriority(options.fifo_priority), operator_stop);
  } else if (!options.operator_config.empty()) {
    // The devices are opened now; one that is missing is "lost" until it appears.
    const double now_s = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
    auto input = std::make_unique<hw::EvdevOperatorInput>(
        hw::LoadOperatorInputConfig(options.operator_config), now_s);
    log << "teleop-master drive: operator input: " << input->Describe() << std::endl;
    driver.emplace(participant, std::move(input), options.vehicle_id,
                   FeederPriority(options.fifo_priority), operator_stop);
  }
  std::optional<hw::InputFault> last_input_fault;

  // The platform's hardware: opened and, on CANopen, brought to operational before the loop
  // starts (bad setup throws here, before anything moves). It powers up resting 50 mm below
  // home (legs shortened), as the simulated platform sits when off.
  kinematics::PoseVector rest_pose = config.home;
  rest_pose[2] -= 0.05;
  PlatformRig rig{config, options.hardware, rest_pose, options.ideal_sensors};
  rig.Start(log);
  auto drive_loop = std::make_unique<DriveLoop>(config, options, rig.drives(),
                                                rig.potentiometers(), rig.enable_grace_cycles(),
                                                vehicle_in, snapshots);
  PlatformWord word{drive_loop->controller()};

  // The terminal's way in: `teleop-master home|engage|park|status`,
  // `teleop-master estop engage|release|status`, `teleop-master reset`.
  std::optional<ControlServer> control;
  const std::filesystem::path control_path =
      options.control_socket.value_or(DefaultControlSocketPath());
  if (control_path != "none") {
    const bool has_operator = driver.has_value();
    try {
      control.emplace(control_path, [&operator_stop, &word, has_operator](
                                        ControlCommand command)
                                        -> std::expected<std::string, std::string> {
        const double now_s = MonotonicNowS();
        switch (command) {
          case ControlCommand::kHome:
          case ControlCommand::kEngage:
          case ControlCommand::kPark:
          case ControlCommand::kStatus: return word.Run(command, now_s);
          case ControlCommand::kReset: {
            // The platform's latched faults and the vehicle's latched stop, each if there.
            const std::optional<std::string> platform = word.Reset();
            auto vehicle = operator_stop.Run(command, now_s, has_operator);
            if (!platform) return vehicle;
            if (vehicle) return *platform + "; " + *vehicle;
            return has_operator ? *platform + "; the vehicle's reset refused: " + vehicle.error()
                                : *platform;
          }
          case ControlCommand::kEstopEngage:
          case ControlCommand::kEstopRelease:
          case ControlCommand::kEstopStatus: break;
        }
        return operator_stop.Run(command, now_s, has_operator);
      });
      log << "teleop-master drive: control socket " << control_path.string() << std::endl;
    } catch (const std::runtime_error& error) {
      if (options.control_socket) throw;  // asked for by name: bad setup
      log << "teleop-master drive: warning: no control socket (" << error.what()
          << "); give --control-socket PATH" << std::endl;
    }
  }
  VehicleStateGapWatch gap_watch{options.vehicle_state_timeout_s};
  const auto log_changes = [&] {
    std::deque<VehicleModeChange> changes;
    {
      const std::lock_guard lock{vehicle_writer_mutex};
      changes.swap(pending_changes);
    }
    for (const VehicleModeChange& change : changes) {
      log << "teleop-master drive: " << DescribeChange(options.vehicle_id, change) << std::endl;
    }
  };

  // The rig ends each cycle: the simulated plant steps by one period on the loop's time base
  // whatever its jitter, or the CANopen drives get their RPDOs and the SYNC.
  PeriodicLoop loop{std::chrono::nanoseconds{std::llround(period_s * 1e9)},
                    [&drive_loop, &rig](double now_s) {
                      drive_loop->Cycle(now_s);
                      rig.FinishCycle();
                    },
                    options.fifo_priority, options.lock_memory};

  DriveSummary summary;
  if (options.engage_at_start) {
    word.EngageAtStart(MonotonicNowS());
    log << "teleop-master drive: --engage: homing, then engaging" << std::endl;
  } else {
    log << "teleop-master drive: parked until the operator's word (teleop-master home|engage)"
        << std::endl;
  }
  const LoopSetup setup = loop.Start();
  summary.realtime_priority = setup.realtime_priority;
  summary.memory_locked = setup.memory_locked;
  summary.setup_warning = setup.warning;
  if (!setup.warning.empty()) {
    log << "teleop-master drive: warning: " << setup.warning << std::endl;
  }

  // The supervisor: fixed ticks on the monotonic clock.
  enum class Phase { kRunning, kParking, kDone };
  Phase phase = Phase::kRunning;
  const auto start = Clock::now();
  const auto tick = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / options.platform_state_rate_hz));
  auto next_tick = start;
  auto park_started = start;
  std::uint64_t park_request_cycle = 0;
  LoopSnapshot snapshot;
  LoopStatistics statistics;
  PlatformMode last_mode = PlatformMode::kOff;
  std::uint32_t last_faults = kFaultNone;
  std::uint64_t last_vehicle_samples = 0;
  int tick_count = 0;

  const auto publish = [&](const LoopSnapshot& s) {
    messages::PlatformState state = ToPlatformState(s, options.platform_id, period_s, statistics);
    if (platform_writer.Publish(state)) {
      ++summary.platform_states_published;
    }
    if (s.mode != last_mode || s.faults != last_faults) {
      log << "teleop-master drive: " << PlatformModeName(s.mode)
          << ", faults: " << FaultList(s.faults)
          << std::endl;  // flushed: whoever watches the log sees the mode change now
      last_mode = s.mode;
      last_faults = s.faults;
    }
    const std::uint32_t input_lost = driver && driver->fault() ? kHealthOperatorInputLost : 0;
    health.Update(static_cast<std::uint16_t>(s.mode), PlatformModeName(s.mode), s.faults,
                  s.faults | input_lost);
  };

  while (phase != Phase::kDone) {
    next_tick += tick;
    std::this_thread::sleep_until(next_tick);
    if (tick_count++ % kStatisticsEveryTicks == 0) {
      statistics = loop.Statistics();
    }
    if (!snapshots.Read(snapshot)) {
      continue;  // the loop has not run a cycle yet
    }
    publish(snapshot);
    if (record) {
      record->Append(snapshot, driver ? driver->LastPublished() : std::nullopt);
    }
    // The operator's input lost or back (a wheel unplugged and replugged): said once each way.
    if (driver && driver->published() > 0 && driver->fault() != last_input_fault) {
      last_input_fault = driver->fault();
      log << "teleop-master drive: operator input "
          << (last_input_fault ? std::string{"lost ("} +
                                     std::string{hw::ToString(*last_input_fault)} +
                                     "): publishing the safe stop"
                               : std::string{"valid"})
          << std::endl;
    }
    log_changes();
    const double tick_t_s = std::chrono::duration<double>(Clock::now() - drive_start).count();
    if (const std::optional<VehicleStateGap> gap =
            gap_watch.Tick(tick_t_s, snapshot.vehicle_samples > 0, snapshot.vehicle_stale_s)) {
      char text[200];
      if (gap->open) {
        std::snprintf(text, sizeof text,
                      "vehicle %u: vehicle state missing: none fresh for %.3f s (--stale-after "
                      "%.3f s): the cue washes out",
                      options.vehicle_id, gap->duration_s, options.vehicle_state_timeout_s);
      } else {
        std::snprintf(text, sizeof text, "vehicle %u: vehicle state back after %.3f s",
                      options.vehicle_id, gap->duration_s);
      }
      log << "teleop-master drive: " << text << std::endl;
    }
    if (last_vehicle_samples == 0 && snapshot.vehicle_samples > 0) {
      log << "teleop-master drive: vehicle " << options.vehicle_id << ": first vehicle state"
          << std::endl;
    }
    last_vehicle_samples = snapshot.vehicle_samples;
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    const bool stop_requested = stop.load();

    word.Observe(snapshot, phase != Phase::kRunning, MonotonicNowS());
    if (snapshot.cycle > 1 && snapshot.faults == kFaultNone &&
        snapshot.mode != PlatformMode::kOff && snapshot.mode != PlatformMode::kHoming) {
      summary.homed = true;
    }
    if (phase == Phase::kRunning) {
      if (snapshot.mode == PlatformMode::kEngaged && !summary.engaged) {
        summary.engaged = true;
        if (driver) {
          // The operator drives once the platform follows.
          if (const std::string warning = driver->Start(); !warning.empty()) {
            log << "teleop-master drive: warning: " << warning << std::endl;
          }
        }
      }
      const std::optional<DriveEndReason> end = DriveEndDue(
          options, {.driving = summary.engaged,
                    .elapsed_s = elapsed_s,
                    .stop_requested = stop_requested,
                    .faults = snapshot.faults,
                    .vehicle_samples = snapshot.vehicle_samples,
                    .vehicle_stale_s = snapshot.vehicle_stale_s,
                    .cue_engagement = snapshot.cue_engagement,
                    .pending_word_s = word.PendingSeconds(),
                    .ends_on_fault = options.engage_at_start});
      if (end) {
        summary.end_reason = *end;
        phase = Phase::kParking;
        if (*end == DriveEndReason::kVehicleLost) {
          log << "teleop-master drive: vehicle lost: no fresh state from vehicle "
              << options.vehicle_id << " for " << snapshot.vehicle_stale_s
              << " s (--park-after-vehicle-loss " << options.park_after_vehicle_loss_s
              << "): stopping the operator and parking" << std::endl;
        } else if (*end == DriveEndReason::kSignal) {
          log << "teleop-master drive: stop requested: the platform is "
              << PlatformModeName(snapshot.mode)
              << (snapshot.mode == PlatformMode::kEngaged || snapshot.mode == PlatformMode::kParking
                      ? "; parking to home under the parking limits before exiting"
                      : "; nothing moves, exiting")
              << std::endl;
        }
      }
    }
    if (phase == Phase::kParking && park_request_cycle == 0) {
      operator_ended.store(true);
      if (driver) {
        driver->Stop();  // the operator leaves: the vehicle sees its controls end
      }
      summary.stopped_by_request = summary.end_reason == DriveEndReason::kSignal;
      drive_loop->controller().RequestPark();
      park_request_cycle = snapshot.cycle + 1;
      park_started = Clock::now();
      continue;
    }
    if (phase == Phase::kParking) {
      // Only a snapshot taken after the controller saw the request counts as parked.
      const bool seen = snapshot.cycle > park_request_cycle + 1;
      const bool at_rest =
          snapshot.mode == PlatformMode::kParked || snapshot.mode == PlatformMode::kOff;
      const double parking_s = std::chrono::duration<double>(Clock::now() - park_started).count();
      if ((seen && at_rest) || parking_s > kDriveSettleTimeout_s) {
        phase = Phase::kDone;
        char text[200];
        std::snprintf(text, sizeof text, "%s after %.2f s of parking (mode %s, faults: %s)",
                      seen && at_rest ? "at rest" : "parking did not finish", parking_s,
                      PlatformModeName(snapshot.mode), FaultList(snapshot.faults).c_str());
        log << "teleop-master drive: " << text << std::endl;
      }
    }
  }
  loop.Stop();

  snapshots.Read(snapshot);
  statistics = loop.Statistics();
  publish(snapshot);
  if (record) {
    record->Append(snapshot, driver ? driver->LastPublished() : std::nullopt);
  }
  summary.parked_at_end = snapshot.mode == PlatformMode::kParked;
  summary.faults = snapshot.faults;
  summary.cycles = statistics.cycles;
  summary.overruns = statistics.overruns;
  summary.cycle_median_s = statistics.cycle_median_s;
  summary.cycle_max_s = statistics.cycle_max_s;
  summary.start_lateness_p99_s = statistics.start_lateness_p99_s;
  {
    // Every valid state the reader delivered; the loop takes only the newest of those that
    // arrive within one of its cycles (snapshot.vehicle_samples).
    const std::lock_guard lock{vehicle_writer_mutex};
    summary.vehicle_samples = vehicle_states_received;
  }
  summary.cue_active_s = snapshot.cue_active_s;
  summary.driver_controls_published = driver ? driver->published() : 0;
  summary.driver_realtime_priority = driver && driver->realtime();
  summary.operator_input_invalid_samples = driver ? driver->invalid() : 0;
  // The loop thread has been joined: its totals are this thread's to read now.
  const DriveTotals& totals = drive_loop->totals();
  summary.tracking_error_rms_m = TranslationErrorRms_m(totals);
  summary.tracking_error_max_m = totals.translation_error_max_m;
  summary.tracking_error_rms_rad = RotationErrorRms_rad(totals);
  summary.tracking_error_max_rad = totals.rotation_error_max_rad;
  summary.cue_age_p50_s = CueAgeQuantile_s(totals, 0.5);
  summary.cue_age_p99_s = CueAgeQuantile_s(totals, 0.99);
  summary.cue_age_max_s = totals.cue_age_max_s;
  log_changes();
  std::optional<VehicleStop> first_uncommanded;
  {
    const std::lock_guard lock{vehicle_writer_mutex};
    summary.vehicle_stops = stop_log.stops();
    summary.vehicle_mode_changes = stop_log.changes();
    summary.vehicle_final_mode = stop_log.mode();
    first_uncommanded = stop_log.FirstUncommanded();
  }
  summary.vehicle_state_gaps = gap_watch.gaps();
  summary.had_operator = driver.has_value();
  summary.estop_engagements = operator_stop.engagements();
  summary.estop_samples_written = estop_publisher.written();
  summary.estop_engaged_at_end = operator_stop.engaged();
  // With --engage the drive was to home, engage and park; on the operator's word it was to
  // end at rest without a fault, parked at home once homing was asked for.
  const bool at_rest_at_end =
      snapshot.mode == PlatformMode::kParked || snapshot.mode == PlatformMode::kOff;
  const bool platform_ok =
      summary.faults == kFaultNone &&
      (options.engage_at_start
           ? summary.homed && summary.engaged && summary.parked_at_end
           : at_rest_at_end && (!word.home_asked() || summary.parked_at_end));
  summary.verdict = DecideDriveExit(
      {.platform_ok = platform_ok,
       .vehicle_lost = summary.end_reason == DriveEndReason::kVehicleLost,
       .had_operator = summary.had_operator,
       .vehicle_states = summary.vehicle_samples,
       .first_uncommanded = first_uncommanded});
  if (record) {
    summary.run_folder = record->dir();
    summary.plots_skipped = record->plots_skipped();
    summary.plot_error = record->Finish(summary);
    if (record->output_failed()) {
      summary.verdict = {kExitOutputFailed,
                         "the run folder could not be written in full: " + summary.plot_error};
    } else if (!summary.plot_error.empty()) {
      summary.verdict = {kDriveExitFailed, "the run folder's plots failed"};
    }
  }
  return summary;
}

namespace {

// The one place a global is unavoidable: a signal handler can only reach static storage.
// A lock-free atomic is async-signal-safe to store to.
std::atomic<bool> g_stop_signalled{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void OnStopSignal(int) { g_stop_signalled.store(true); }

// Installs the handler for SIGINT and SIGTERM for its lifetime, restoring the old ones.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signalled.store(false);
    struct sigaction action{};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &old_int_);
    ::sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_{};
  struct sigaction old_term_{};
};

}  // namespace

int RunDriveCommand(const PlatformConfig& config, const DriveOptions& options, std::ostream& out) {
  DriveSummary summary;
  {
    const StopSignals signals;
    summary = RunDrive(config, options, g_stop_signalled, out);
  }
  const char* ended = "duration over";
  switch (summary.end_reason) {
    case DriveEndReason::kDuration: ended = "duration over"; break;
    case DriveEndReason::kSignal: ended = "stopped by signal"; break;
    case DriveEndReason::kVehicleLost: ended = "vehicle lost"; break;
    case DriveEndReason::kFault: ended = "platform fault"; break;
    case DriveEndReason::kHomingFailed: ended = "homing failed"; break;
  }
  out << "drive: vehicle " << options.vehicle_id << " on DDS domain " << options.domain_id
      << " (profile " << options.profile << "), " << ended << " (end reason "
      << EndReasonName(summary.end_reason) << ")\n";
  out << "  homed: " << (summary.homed ? "yes" : "no")
      << ", engaged: " << (summary.engaged ? "yes" : "no")
      << ", parked at the end: " << (summary.parked_at_end ? "yes" : "no")
      << ", latched faults: " << FaultList(summary.faults) << "\n";
  out << "  vehicle states received: " << summary.vehicle_samples << ", cue active for "
      << summary.cue_active_s << " s; platform states published: "
      << summary.platform_states_published << "; driver controls published: "
      << summary.driver_controls_published << " (SCHED_FIFO "
      << (summary.driver_realtime_priority ? "yes" : "no") << "), "
      << summary.operator_input_invalid_samples << " of them the safe stop for a lost input\n";
  out << "  cue age (vehicle -> platform, over the cycles with a fresh cue): p50 "
      << summary.cue_age_p50_s * 1e3 << " ms, p99 " << summary.cue_age_p99_s * 1e3
      << " ms, max " << summary.cue_age_max_s * 1e3 << " ms\n";
  out << "  tracking error (commanded vs encoder pose, engaged): translation RMS "
      << summary.tracking_error_rms_m * 1e3 << " mm, max " << summary.tracking_error_max_m * 1e3
      << " mm; rotation RMS " << summary.tracking_error_rms_rad * 1e3 << " mrad, max "
      << summary.tracking_error_max_rad * 1e3 << " mrad\n";
  out << "  loop: " << summary.cycles << " cycles, " << summary.overruns
      << " overruns, cycle time median " << summary.cycle_median_s * 1e6 << " us, max "
      << summary.cycle_max_s * 1e6 << " us, start lateness p99 "
      << summary.start_lateness_p99_s * 1e6 << " us; SCHED_FIFO "
      << (summary.realtime_priority ? "yes" : "no") << ", memory locked "
      << (summary.memory_locked ? "yes" : "no") << "\n";
  if (!options.out_dir.empty()) {
    out << "  run folder: " << summary.run_folder.string() << " (platform.csv, master_summary.json"
        << (!summary.plot_error.empty()      ? "; plots failed: " + summary.plot_error + ")"
            : !summary.plots_skipped.empty() ? "; plots skipped: " + summary.plots_skipped + ")"
                                             : std::string{", cue_and_pose.png, leg_lengths.png, "
                                                           "tracking_error.png)"})
        << "\n";
  }
  out << "  vehicle stops: " << summary.vehicle_stops.size();
  for (const VehicleStop& stop : summary.vehicle_stops) {
    char text[200];
    std::snprintf(text, sizeof text, "\n    at %.2f s: %s (%s) at %.2f m/s, %s%s", stop.t_s,
                  messages::ToString(stop.cause), messages::ToString(stop.mode), stop.speed_mps,
                  ToString(stop.owner), stop.after_operator ? ", after the operator's end" : "");
    out << text;
  }
  out << "\n  vehicle state gaps (none fresh for longer than --stale-after): "
      << summary.vehicle_state_gaps.size() << "; the master's emergency stop engaged "
      << summary.estop_engagements << " times, "
      << (summary.estop_engaged_at_end ? "engaged" : "released") << " at the end\n";
  // The last line says how the drive ended, for the person and for scripts.
  out << "drive: exit " << summary.verdict.status << ": " << summary.verdict.reason << "\n";
  out.flush();
  return summary.verdict.status;
}

}  // namespace teleop::master

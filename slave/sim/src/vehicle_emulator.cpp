#include "teleop/slave/sim/vehicle_emulator.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "teleop/core/demand.hpp"
#include "teleop/core/setup_error.hpp"

namespace teleop::slave::sim {
namespace {

namespace id = can::message_id;

constexpr double kDueTolerance_s = 1e-6;
constexpr std::size_t kSteering = 0;
constexpr std::size_t kBrake = 1;
constexpr std::size_t kDrive = 2;

double Seconds(std::chrono::milliseconds value) noexcept {
  return std::chrono::duration<double>(value).count();
}

// The encodable range of each signal; a reading beyond it is sent at the limit (as a real
// sensor saturates), never dropped by the codec.
double Fit(double value, double lo, double hi) noexcept {
  if (std::isnan(value)) return lo;
  return std::clamp(value, lo, hi);
}

RangeReading ToCan(const RangeReading& reading, double max_m) noexcept {
  if (!reading.valid) return {};
  return RangeReading{true, Fit(reading.range_m, 0.0, max_m)};
}

// The emulated ECU that owns each fault-report slot.
constexpr std::array<can::Ecu, 5> kReportingEcus{can::Ecu::kSteering, can::Ecu::kBrake,
                                                 can::Ecu::kDrive, can::Ecu::kSensor,
                                                 can::Ecu::kImu};

std::expected<std::uint32_t, std::string> ParseId(std::string_view text) {
  int base = 10;
  if (text.starts_with("0x") || text.starts_with("0X")) {
    text.remove_prefix(2);
    base = 16;
  }
  std::uint32_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, base);
  if (ec != std::errc{} || end != text.data() + text.size() || text.empty()) {
    return std::unexpected("'" + std::string(text) + "' is not a message id");
  }
  return value;
}

}  // namespace

std::expected<InjectedFault, std::string> ParseFault(std::string_view text) {
  InjectedFault fault;
  const std::string original(text);
  if (const std::size_t at = text.find('@'); at != std::string_view::npos) {
    const std::string time(text.substr(at + 1));
    const char* const last = time.data() + time.size();
    const auto [end, error] = std::from_chars(time.data(), last, fault.from_s);
    if (time.empty() || error != std::errc{} || end != last || !std::isfinite(fault.from_s) ||
        fault.from_s < 0.0) {
      return std::unexpected("fault '" + original + "': '" + time +
                             "' is not a time in seconds >= 0");
    }
    text = text.substr(0, at);
  }
  const std::size_t colon = text.find(':');
  const std::string_view kind = text.substr(0, colon);
  const std::string_view arg =
      colon == std::string_view::npos ? std::string_view{} : text.substr(colon + 1);
  if (kind == "stall" && arg.empty()) {
    fault.kind = FaultKind::kStallSteering;
    return fault;
  }
  if (kind == "garbage") {
    fault.kind = FaultKind::kGarbageSensor;
    if (arg == "laser") fault.sensor = GarbageSensor::kLaser;
    else if (arg == "ultrasonic") fault.sensor = GarbageSensor::kUltrasonic;
    else if (arg == "imu") fault.sensor = GarbageSensor::kImu;
    else if (arg == "wheels") fault.sensor = GarbageSensor::kWheelSpeeds;
    else return std::unexpected("fault '" + original + "': garbage needs laser, ultrasonic, imu or wheels");
    return fault;
  }
  if (kind == "stop" || kind == "crc" || kind == "counter") {
    fault.kind = kind == "stop"  ? FaultKind::kStopFrame
                 : kind == "crc" ? FaultKind::kCorruptCrc
                                 : FaultKind::kStuckCounter;
    const std::expected<std::uint32_t, std::string> message = ParseId(arg);
    if (!message) return std::unexpected("fault '" + original + "': " + message.error());
    const can::MessageSpec* spec = can::FindMessage(*message);
    if (spec == nullptr || spec->sender == can::Ecu::kSlave) {
      return std::unexpected("fault '" + original + "': the emulator sends no message " +
                             std::string(arg));
    }
    fault.message_id = *message;
    return fault;
  }
  return std::unexpected("fault '" + original +
                         "': expected stop:ID, crc:ID, counter:ID, stall or garbage:SENSOR, "
                         "each optionally @TIME_S");
}

std::vector<InjectedFault> ParseFaults(const std::vector<std::string>& texts) {
  std::vector<InjectedFault> faults;
  for (const std::string& text : texts) {
    const auto fault = ParseFault(text);
    if (!fault) throw SetupError(fault.error());
    faults.push_back(*fault);
  }
  return faults;
}

VehicleEmulator::VehicleEmulator(const EmulatorOptions& options, const vehicle::Scenario& scenario,
                                 can::CanPort& port)
    : options_(options),
      scenario_(scenario),
      port_(port),
      state_(vehicle::RestState(options.vehicle.model, scenario.start_x_W_m, scenario.start_y_W_m,
                                scenario.start_yaw_WV_rad)),
      command_e2e_{can::MakeE2eReceiver(id::kSteeringCommand),
                   can::MakeE2eReceiver(id::kBrakeCommand),
                   can::MakeE2eReceiver(id::kDriveCommand)},
      freshness_{can::FreshnessSender(0), can::FreshnessSender(0),
                 can::FreshnessSender(can::RandomFirstEpoch()),
                 can::FreshnessSender(can::RandomFirstEpoch()),
                 can::FreshnessSender(can::RandomFirstEpoch()),
                 can::FreshnessSender(can::RandomFirstEpoch()),
                 can::FreshnessSender(can::RandomFirstEpoch())},
      imu_noise_(options.seed * 3 + 1),
      wheel_noise_(options.seed * 3 + 2),
      range_noise_(options.seed * 3 + 3) {
  TELEOP_DEMAND(std::isfinite(options.physics_step_s) && options.physics_step_s > 0.0,
                "EmulatorOptions::physics_step_s must be > 0");
  TELEOP_DEMAND(options.timeout_scale >= 1.0, "EmulatorOptions::timeout_scale must be >= 1");
  const std::array<std::uint32_t, kActuators> command_ids{id::kSteeringCommand, id::kBrakeCommand,
                                                          id::kDriveCommand};
  for (std::size_t i = 0; i < kActuators; ++i) {
    command_timeout_s_[i] =
        Seconds(can::FindMessage(command_ids[i])->timeout) * options.timeout_scale;
  }
  const std::array<std::uint32_t, kTxCount> tx_ids{
      id::kSteeringFeedback, id::kBrakeFeedback, id::kDriveFeedback, id::kBatteryStatus,
      id::kWheelSpeeds, id::kImuSpecificForce, id::kImuAngularRate, id::kLaserRange,
      id::kUltrasonicRanges, id::Heartbeat(can::Ecu::kSteering), id::Heartbeat(can::Ecu::kBrake),
      id::Heartbeat(can::Ecu::kDrive), id::Heartbeat(can::Ecu::kSensor),
      id::Heartbeat(can::Ecu::kImu)};
  // Each node numbers its messages for its FreshnessSender in the order they are set up here.
  std::array<std::size_t, 7> next_freshness_slot{};
  const auto assign_freshness_slot = [&next_freshness_slot](Tx& tx) {
    tx.ecu = can::FindMessage(tx.id)->sender;
    tx.freshness_slot = next_freshness_slot[static_cast<std::size_t>(tx.ecu)]++;
    TELEOP_DEMAND(tx.freshness_slot < can::FreshnessSender::kMaxMessages,
                  "VehicleEmulator: a node sends more messages than its FreshnessSender numbers");
  };
  for (std::size_t i = 0; i < kTxCount; ++i) {
    const can::MessageSpec* spec = can::FindMessage(tx_ids[i]);
    TELEOP_DEMAND(spec != nullptr, "VehicleEmulator: a sent id is not in the protocol table");
    tx_[i].id = tx_ids[i];
    tx_[i].cycle_s = Seconds(spec->cycle);
    assign_freshness_slot(tx_[i]);
  }
  for (std::size_t i = 0; i < fault_reports_.size(); ++i) {
    fault_reports_[i].tx.id = id::Fault(kReportingEcus[i]);
    fault_reports_[i].tx.cycle_s = Seconds(can::FindMessage(fault_reports_[i].tx.id)->cycle);
    assign_freshness_slot(fault_reports_[i].tx);
  }
  const std::array<can::CanFilter, 5> filters{
      can::CanFilter::Standard(id::kSteeringCommand), can::CanFilter::Standard(id::kBrakeCommand),
      can::CanFilter::Standard(id::kDriveCommand),
      can::CanFilter::Standard(id::Heartbeat(can::Ecu::kSlave)),
      can::CanFilter::Standard(id::Fault(can::Ecu::kSlave))};
  const can::CanStatus status = port_.SetReceiveFilters(filters);
  if (status != can::CanStatus::kOk) {
    throw can::CanSetupError("cannot set the emulator's receive filters on " +
                             std::string(port_.name()));
  }
}

void VehicleEmulator::AddFault(const InjectedFault& fault) {
  TELEOP_DEMAND(fault_count_ < kMaxFaults, "VehicleEmulator: too many injected faults");
  faults_[fault_count_++] = fault;
}

bool VehicleEmulator::Active(FaultKind kind, std::uint32_t message_id, double t_s) const noexcept {
  const bool per_message = kind == FaultKind::kStopFrame || kind == FaultKind::kCorruptCrc ||
                           kind == FaultKind::kStuckCounter;
  for (std::size_t i = 0; i < fault_count_; ++i) {
    const InjectedFault& f = faults_[i];
    if (f.kind != kind || t_s < f.from_s) continue;
    if (!per_message || f.message_id == message_id) return true;
  }
  return false;
}

void VehicleEmulator::ReadCommands(double now_s) noexcept {
  can::CanFrame frame;
  for (int n = 0; n < 256; ++n) {
    const can::CanStatus status = port_.Receive(frame, std::chrono::nanoseconds{0});
    if (status == can::CanStatus::kTimeout || status == can::CanStatus::kErrorPassive ||
        status == can::CanStatus::kBusOff) {
      continue;
    }
    if (status != can::CanStatus::kOk) break;
    std::size_t actuator = kActuators;
    bool usable = false;
    // The first frame after a start only sets the counter's reference, and the frames that
    // find the slave's epoch only find it: neither used nor an error.
    bool initial = false;
    const auto note = [&initial](const auto& checked) {
      initial = !checked.error && (checked.e2e == can::E2eStatus::kInitial ||
                                   checked.e2e == can::E2eStatus::kSynchronising);
      return checked.usable();
    };
    switch (frame.id) {
      case id::kSteeringCommand: {
        actuator = kSteering;
        const auto checked = can::DecodeChecked<can::SteeringCommand>(frame, command_e2e_[kSteering],
                                                                        slave_freshness_);
        if ((usable = note(checked))) steering_command_ = checked.message;
        break;
      }
      case id::kBrakeCommand: {
        actuator = kBrake;
        const auto checked = can::DecodeChecked<can::BrakeCommand>(frame, command_e2e_[kBrake],
                                                                     slave_freshness_);
        if ((usable = note(checked))) brake_command_ = checked.message;
        break;
      }
      case id::kDriveCommand: {
        actuator = kDrive;
        const auto checked = can::DecodeChecked<can::DriveCommand>(frame, command_e2e_[kDrive],
                                                                     slave_freshness_);
        if ((usable = note(checked))) drive_command_ = checked.message;
        break;
      }
      default:
        ++counters_.frames_ignored;  // the slave's heartbeat and faults: nothing to act on
        break;
    }
    if (actuator == kActuators || initial) continue;
    EcuCommandState& ecu = commands_[actuator];
    if (usable) {
      ++counters_.commands_usable;
      ecu.ever_usable = true;
      ecu.last_usable_s = now_s;
      ecu.e2e_errors.Good();
    } else {
      ++counters_.command_errors;
      ecu.e2e_errors.Bad();
      // A commander whose frames keep failing their check cannot be trusted any more: the
      // ECU latches a fatal fault and stays in its safe state until it is powered up again.
      if (ecu.e2e_errors.errors() >= options_.max_consecutive_command_errors) ecu.e2e_fault = true;
    }
  }
}

void VehicleEmulator::UpdateCommandHealth(double now_s) noexcept {
  for (std::size_t i = 0; i < kActuators; ++i) {
    EcuCommandState& ecu = commands_[i];
    const bool was_timed_out = ecu.timed_out;
    ecu.timed_out = ecu.ever_usable && now_s - ecu.last_usable_s > command_timeout_s_[i];
    if (ecu.timed_out && !was_timed_out) {
      // The slave went quiet: it may come back restarted, in another epoch.
      slave_freshness_.Resynchronise();
      for (can::E2eReceiver& receiver : command_e2e_) receiver.Reset();
    }
    FaultReportState& report = fault_reports_[i];
    std::uint32_t active = 0;
    if (ecu.timed_out) active |= can::fault_bit::kCommandTimeout;
    if (ecu.e2e_fault) active |= can::fault_bit::kCommandE2e;
    const can::FaultSeverity severity = ecu.e2e_fault   ? can::FaultSeverity::kFatal
                                        : ecu.timed_out ? can::FaultSeverity::kDegraded
                                                        : can::FaultSeverity::kNone;
    if (active != report.active || severity != report.severity) {
      report.active = active;
      report.severity = severity;
      report.changed = true;
    }
  }
}

vehicle::ActuatorInputs VehicleEmulator::Inputs(const vehicle::ScriptState& script) const noexcept {
  vehicle::ActuatorInputs in;
  in.faults = script.actuator_faults;
  if (Active(FaultKind::kStallSteering, 0, scenario_time_s_)) in.faults.steering_motor_stalled = true;
  const vehicle::BrakeModel& brake = options_.vehicle.model.brake;

  const EcuCommandState& steering = commands_[kSteering];
  const bool steering_safe = steering.timed_out || steering.e2e_fault;
  if (steering.ever_usable && !steering_safe && steering_command_.enable) {
    in.road_wheel_angle_setpoint_rad =
        steering_command_.road_wheel_angle_rad + options_.steering_zero_offset_rad;
    in.steering_max_rate_radps = steering_command_.max_rate_radps;
  } else {
    in.road_wheel_angle_setpoint_rad = state_.road_wheel_angle_rad;  // hold where it is
  }

  const EcuCommandState& brake_ecu = commands_[kBrake];
  if (brake_ecu.timed_out || brake_ecu.e2e_fault ||
      (brake_ecu.ever_usable && brake_command_.emergency_brake)) {
    in.brake_cable_setpoint_m = brake.cable_full_travel_m;
  } else if (brake_ecu.ever_usable && brake_command_.enable &&
             brake_command_.cable_position_m > 0.0) {
    in.brake_cable_setpoint_m = brake_command_.cable_position_m + options_.brake_cable_offset_m;
  } else {
    in.brake_cable_setpoint_m = 0.0;
  }

  const EcuCommandState& drive = commands_[kDrive];
  if (drive.ever_usable && !drive.timed_out && !drive.e2e_fault && drive_command_.enable) {
    in.throttle = drive_command_.accelerator;
    in.direction = drive_command_.direction;
    in.speed_limit_mps = drive_command_.speed_limit_mps;
  } else {
    in.throttle = 0.0;
    in.direction = DriveDirection::kNeutral;
  }
  return in;
}

template <class Message>
void VehicleEmulator::Send(Tx& tx, const Message& message, double t_s) noexcept {
  if (Active(FaultKind::kStopFrame, tx.id, t_s)) return;
  const bool stuck = tx.sent_once && Active(FaultKind::kStuckCounter, tx.id, t_s);
  const can::FreshnessSender::Stamp stamp =
      stuck ? tx.last_stamp : freshness_[static_cast<std::size_t>(tx.ecu)].Next(tx.freshness_slot);
  std::expected<can::CanFrame, can::CodecError> frame =
      can::Encode(message, stamp.counter, stamp.epoch);
  if (!frame) {
    ++counters_.send_failures;
    return;
  }
  tx.last_stamp = stamp;
  tx.sent_once = true;
  if (Active(FaultKind::kCorruptCrc, tx.id, t_s)) frame->data[0] ^= 0x5AU;
  if (port_.Send(*frame) == can::CanStatus::kOk) {
    ++counters_.frames_sent;
  } else {
    ++counters_.send_failures;
  }
}

can::EcuState VehicleEmulator::HeartbeatState(can::Ecu ecu) const noexcept {
  std::size_t actuator = kActuators;
  if (ecu == can::Ecu::kSteering) actuator = kSteering;
  if (ecu == can::Ecu::kBrake) actuator = kBrake;
  if (ecu == can::Ecu::kDrive) actuator = kDrive;
  if (actuator == kActuators) return can::EcuState::kOperational;
  const EcuCommandState& c = commands_[actuator];
  if (c.e2e_fault) return can::EcuState::kFault;
  if (c.timed_out) return can::EcuState::kSafeStop;
  return c.ever_usable ? can::EcuState::kOperational : can::EcuState::kInit;
}

void VehicleEmulator::SendDue(double now_s, const vehicle::SensorFaults& sensor_faults) noexcept {
  const vehicle::VehicleModel& model = options_.vehicle.model;
  const double t_s = scenario_time_s_;
  for (std::size_t i = 0; i < kTxCount; ++i) {
    Tx& tx = tx_[i];
    if (now_s + kDueTolerance_s < tx.next_due_s) continue;
    tx.next_due_s += tx.cycle_s;
    if (tx.next_due_s <= now_s) tx.next_due_s = now_s + tx.cycle_s;
    switch (tx.id) {
      case id::kSteeringFeedback: {
        can::SteeringFeedback m;
        m.enabled = commands_[kSteering].ever_usable && steering_command_.enable;
        m.fault = commands_[kSteering].e2e_fault || commands_[kSteering].timed_out;
        m.road_wheel_angle_rad = Fit(state_.road_wheel_angle_rad, -0.6, 0.6);
        m.motor_current_a = Fit(state_.steering_motor_current_A, -50.0, 50.0);
        Send(tx, m, t_s);
        break;
      }
      case id::kBrakeFeedback: {
        can::BrakeFeedback m;
        m.enabled = commands_[kBrake].ever_usable && brake_command_.enable;
        m.fault = commands_[kBrake].e2e_fault || commands_[kBrake].timed_out;
        m.cable_position_m = Fit(state_.brake_cable_position_m, 0.0, 0.06);
        m.motor_current_a = Fit(state_.brake_motor_current_A, -50.0, 50.0);
        Send(tx, m, t_s);
        break;
      }
      case id::kDriveFeedback: {
        can::DriveFeedback m;
        m.enabled = commands_[kDrive].ever_usable && drive_command_.enable;
        m.fault = commands_[kDrive].e2e_fault || commands_[kDrive].timed_out;
        m.direction = m.enabled ? drive_command_.direction : DriveDirection::kNeutral;
        m.motor_speed_radps = Fit(state_.motor_speed_radps, -400.0, 400.0);
        m.motor_current_a = Fit(state_.motor_current_A, -300.0, 300.0);
        Send(tx, m, t_s);
        break;
      }
      case id::kBatteryStatus: {
        can::BatteryStatus m;
        m.voltage_v = Fit(state_.battery_voltage_V, 0.0, 70.0);
        m.current_a = Fit(state_.battery_current_A, -300.0, 300.0);
        m.state_of_charge = Fit(state_.battery_state_of_charge, 0.0, 1.0);
        Send(tx, m, t_s);
        break;
      }
      case id::kWheelSpeeds: {
        const WheelSpeeds w = vehicle::MeasureWheelSpeeds(
            options_.vehicle.wheel_speeds, model, state_, sensor_faults.wheel_speeds, wheel_noise_);
        WheelSpeeds m;
        m.front_left_mps = Fit(w.front_left_mps, -8.0, 8.0);
        m.front_right_mps = Fit(w.front_right_mps, -8.0, 8.0);
        m.rear_left_mps = Fit(w.rear_left_mps, -8.0, 8.0);
        m.rear_right_mps = Fit(w.rear_right_mps, -8.0, 8.0);
        Send(tx, m, t_s);
        break;
      }
      case id::kImuSpecificForce: {
        // One IMU sample feeds both IMU frames, which are due in the same step.
        const vehicle::ImuReading r =
            vehicle::MeasureImu(options_.vehicle.imu, state_,
                                vehicle::RideMotionNow(options_.vehicle.ride, ride_),
                                sensor_faults.imu, imu_noise_);
        can::ImuSpecificForce f;
        f.valid = r.valid;
        f.f_x_mps2 = Fit(r.specific_force_V_mps2.x(), -30.0, 30.0);
        f.f_y_mps2 = Fit(r.specific_force_V_mps2.y(), -30.0, 30.0);
        f.f_z_mps2 = Fit(r.specific_force_V_mps2.z(), -30.0, 30.0);
        Send(tx, f, t_s);
        imu_rate_.valid = r.valid;
        imu_rate_.w_x_radps = Fit(r.w_WV_V_radps.x(), -6.5, 6.5);
        imu_rate_.w_y_radps = Fit(r.w_WV_V_radps.y(), -6.5, 6.5);
        imu_rate_.w_z_radps = Fit(r.w_WV_V_radps.z(), -6.5, 6.5);
        break;
      }
      case id::kImuAngularRate:
        Send(tx, imu_rate_, t_s);
        break;
      case id::kLaserRange: {
        const RangeReading r =
            vehicle::MeasureLaser(options_.vehicle.ranges.laser, scenario_.world, state_,
                                  sensor_faults.laser, range_noise_);
        can::LaserRange m;
        m.forward = ToCan(r, 60.0);
        Send(tx, m, t_s);
        break;
      }
      case id::kUltrasonicRanges: {
        const vehicle::RangeSensorsModel& ranges = options_.vehicle.ranges;
        std::array<RangeReading, kUltrasonicCount> us{};
        for (std::size_t k = 0; k < kUltrasonicCount; ++k) {
          us[k] = ToCan(vehicle::MeasureUltrasonic(ranges.ultrasonic, ranges.ultrasonic_mounts[k],
                                                   scenario_.world, state_,
                                                   sensor_faults.ultrasonic[k], range_noise_),
                        5.0);
        }
        can::UltrasonicRanges m;
        m.front_left = us[0];
        m.front_right = us[1];
        m.rear_left = us[2];
        m.rear_right = us[3];
        Send(tx, m, t_s);
        break;
      }
      default: {
        can::Heartbeat m;
        m.ecu = static_cast<can::Ecu>(tx.id - id::kHeartbeatBase);
        m.state = HeartbeatState(m.ecu);
        m.uptime_s = Fit(std::floor(t_s), 0.0, 65535.0);
        Send(tx, m, t_s);
        break;
      }
    }
  }
}

void VehicleEmulator::SendFaultReports(double now_s) noexcept {
  for (std::size_t i = 0; i < fault_reports_.size(); ++i) {
    FaultReportState& report = fault_reports_[i];
    const bool periodic = report.active != 0 && now_s + kDueTolerance_s >= report.next_due_s;
    if (!report.changed && !periodic) continue;
    report.changed = false;
    report.next_due_s = now_s + report.tx.cycle_s;
    can::FaultReport m;
    m.ecu = kReportingEcus[i];
    m.severity = report.severity;
    m.active_faults = report.active;
    m.fault_code = static_cast<std::uint16_t>(report.active & 0xFFFFU);
    Send(report.tx, m, scenario_time_s_);
  }
}

void VehicleEmulator::Step(double now_s) noexcept {
  if (!started_) {
    started_ = true;
    start_s_ = now_s;
    last_s_ = now_s;
    for (Tx& tx : tx_) tx.next_due_s = now_s;
  }
  scenario_time_s_ = now_s - start_s_;
  ReadCommands(now_s);
  UpdateCommandHealth(now_s);

  const vehicle::ScriptState script = vehicle::ScriptAt(scenario_, scenario_time_s_);
  vehicle::SensorFaults sensor_faults = script.sensor_faults;
  for (std::size_t i = 0; i < fault_count_; ++i) {
    const InjectedFault& f = faults_[i];
    if (f.kind != FaultKind::kGarbageSensor || scenario_time_s_ < f.from_s) continue;
    switch (f.sensor) {
      case GarbageSensor::kLaser: sensor_faults.laser = vehicle::SensorFault::kGarbage; break;
      case GarbageSensor::kUltrasonic:
        sensor_faults.ultrasonic.fill(vehicle::SensorFault::kGarbage);
        break;
      case GarbageSensor::kImu: sensor_faults.imu = vehicle::SensorFault::kGarbage; break;
      case GarbageSensor::kWheelSpeeds:
        sensor_faults.wheel_speeds = vehicle::SensorFault::kGarbage;
        break;
    }
  }

  inputs_ = Inputs(script);
  const vehicle::ActuatorInputs& inputs = inputs_;
  double remaining_s = now_s - last_s_;
  last_s_ = now_s;
  // A bounded number of sub-steps: a stalled host must not make one Step take forever.
  for (int n = 0; n < 1000 && remaining_s > 1e-9; ++n) {
    const double dt_s = std::min(remaining_s, options_.physics_step_s);
    vehicle::StepVehicle(options_.vehicle.model, inputs, dt_s, state_);
    vehicle::StepRide(options_.vehicle.ride, scenario_.world.bumps, state_, dt_s, ride_);
    remaining_s -= dt_s;
  }

  SendDue(now_s, sensor_faults);
  SendFaultReports(now_s);
}

}  // namespace teleop::slave::sim

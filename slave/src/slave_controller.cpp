#include "teleop/slave/slave_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "teleop/core/demand.hpp"

namespace teleop::slave {
namespace {

using messages::Gear;
using messages::SupervisorMode;

DriverCommand ToCommand(const ReceivedDriverControls& sample) noexcept {
  DriverCommand command;
  command.writer = sample.writer;
  command.sequence_number = sample.controls.header.sequence_number;
  command.source_time_s = sample.source_time_s;
  command.throttle_fraction = sample.controls.throttle_fraction;
  command.brake_fraction = sample.controls.brake_fraction;
  command.steering_angle_rad = sample.controls.steering_angle_rad;
  // Both enums list park, reverse, neutral, drive in the IDL's order; an out-of-range value
  // passes through unchanged so that the supervisor rejects it.
  command.gear = static_cast<Gear>(static_cast<std::uint8_t>(sample.controls.gear));
  command.enable = sample.controls.enable;
  command.emergency_stop = sample.controls.emergency_stop;
  command.reset_request = sample.controls.reset_request;
  command.invalid_at_edge = sample.invalid_at_edge;
  return command;
}

can::EcuState HeartbeatState(SupervisorMode mode) noexcept {
  switch (mode) {
    case SupervisorMode::kStandby:
    case SupervisorMode::kDriving:
      return can::EcuState::kOperational;
    case SupervisorMode::kStopping:
    case SupervisorMode::kObstacleStop:
    case SupervisorMode::kEmergencyStop:
      return can::EcuState::kSafeStop;
    case SupervisorMode::kFaultStop:
      return can::EcuState::kFault;
  }
  return can::EcuState::kFault;
}

constexpr double kMaxStepPeriods = 4.0;

}  // namespace

void SlaveController::Tracking::Update(bool over, double dt_s, double limit_s) noexcept {
  over_s = over ? over_s + dt_s : 0.0;
  error = over_s > limit_s;
}

SlaveController::SlaveController(const SlaveConfig& config, can::CanPort& port,
                                 DriverControlsSource& driver)
    : config_(config),
      io_(port, config.can),
      driver_(driver),
      supervisor_(config.supervisor),
      period_s_(1.0 / config.loop_rate_hz) {
  TELEOP_DEMAND(std::isfinite(period_s_) && period_s_ > 0.0, "loop_rate_hz must be positive");
}

double SlaveController::SpeedEstimate() const noexcept {
  const MeasuredVehicle& m = io_.measured();
  if (!m.has_wheel_speeds) return 0.0;
  const WheelSpeeds& w = m.wheel_speeds;
  return 0.25 * (w.front_left_mps + w.front_right_mps + w.rear_left_mps + w.rear_right_mps);
}

void SlaveController::UpdateThrottle(const SupervisorOutput& out, double dt_s) noexcept {
  if (out.mode != SupervisorMode::kDriving) {
    throttle_fraction_ = 0.0;  // every stop closes the throttle at once, not at the rate limit
  } else {
    const double target = std::clamp(out.demand.throttle_fraction, 0.0, 1.0);
    const double up = config_.throttle.rise_rate_per_s * dt_s;
    const double down = config_.throttle.fall_rate_per_s * dt_s;
    throttle_fraction_ += std::clamp(target - throttle_fraction_, -down, up);
  }
  can::DriveCommand& drive = result_.commands.drive;
  const Gear gear = out.demand.gear;
  drive.direction = gear == Gear::kDrive     ? DriveDirection::kForward
                    : gear == Gear::kReverse ? DriveDirection::kReverse
                                             : DriveDirection::kNeutral;
  drive.enable =
      out.mode == SupervisorMode::kDriving && drive.direction != DriveDirection::kNeutral;
  drive.accelerator = drive.enable ? throttle_fraction_ : 0.0;
  drive.speed_limit_mps = config_.throttle.speed_limit_mps;
}

void SlaveController::UpdateBrake(const SupervisorOutput& out, double dt_s) noexcept {
  const BrakeConfig& brake = config_.brake;
  const MeasuredVehicle& m = io_.measured();
  const double deceleration_mps2 = m.has_imu ? -m.imu_specific_force.f_x_mps2 : 0.0;
  result_.deceleration_mps2 = deceleration_mps2;

  double fraction = 0.0;
  if (out.demand.brake.mode == BrakeMode::kDeceleration) {
    const double target_mps2 = out.demand.brake.deceleration_mps2;
    const double feed_forward = target_mps2 / brake.max_deceleration_mps2;
    if (!deceleration_pid_.enabled) {
      // Start from the feed-forward, not bumplessly from the brake as it was: a controlled
      // stop begins from driving (brake released), and a bumpless start would first have to
      // integrate the whole feed-forward back up.
      control::PidEnable(brake.deceleration_pid, deceleration_pid_, target_mps2,
                         deceleration_mps2, std::max(brake_fraction_, feed_forward),
                         feed_forward);
    }
    fraction = control::PidUpdate(brake.deceleration_pid, deceleration_pid_, target_mps2,
                                  deceleration_mps2, dt_s, feed_forward)
                   .output;
  } else {
    control::PidDisable(deceleration_pid_);
    fraction = std::clamp(out.demand.brake.fraction, 0.0, 1.0);
  }
  brake_fraction_ = fraction;
  const double setpoint_m =
      fraction > 0.0 ? brake.cable_slack_m + fraction * (brake.full_stroke_m - brake.cable_slack_m)
                     : 0.0;

  double command_m = setpoint_m;
  if (m.has_brake) {
    const double measured_m = m.brake.cable_position_m;
    if (!cable_pid_.enabled) {
      control::PidEnable(brake.cable_pid, cable_pid_, setpoint_m, measured_m, setpoint_m,
                         setpoint_m);
    }
    command_m =
        control::PidUpdate(brake.cable_pid, cable_pid_, setpoint_m, measured_m, dt_s, setpoint_m)
            .output;
    // A stale measurement says nothing about tracking: the timeout reports that case.
    if (!io_.health().of(can::Ecu::kBrake).feedback_timeout) {
      brake_tracking_.Update(std::abs(setpoint_m - measured_m) > brake.tracking_error_m, dt_s,
                             brake.tracking_time_s);
    }
  }
  can::BrakeCommand& command = result_.commands.brake;
  command.enable = true;  // the brake is the safe actuator: it is always held
  command.emergency_brake =
      out.mode == SupervisorMode::kEmergencyStop || out.mode == SupervisorMode::kFaultStop;
  command.cable_position_m = std::clamp(command_m, 0.0, brake.full_stroke_m);
  result_.brake_fraction = fraction;
  result_.brake_cable_setpoint_m = setpoint_m;
}

void SlaveController::UpdateSteering(const SupervisorOutput& out, double dt_s) noexcept {
  const SteeringConfig& steering = config_.steering;
  const MeasuredVehicle& m = io_.measured();
  can::SteeringCommand& command = result_.commands.steering;
  command.max_rate_radps = steering.max_rate_radps;
  if (!m.has_steering) {
    // Nothing measured yet: leave the motor off rather than drive it blind.
    command.enable = false;
    command.road_wheel_angle_rad = 0.0;
    result_.steering_setpoint_rad = 0.0;
    return;
  }
  const double measured_rad = m.steering.road_wheel_angle_rad;
  if (!steering_initialised_) {
    // Hold where the wheels are until the first command is applied (Drake's latch).
    steering_initialised_ = true;
    steering_setpoint_rad_ = measured_rad;
    control::PidEnable(steering.pid, steering_pid_, measured_rad, measured_rad, measured_rad,
                       measured_rad);
  }
  if (out.demand.steering_active) {
    const double step = steering.max_rate_radps * dt_s;
    steering_setpoint_rad_ +=
        std::clamp(out.demand.steering_angle_rad - steering_setpoint_rad_, -step, step);
  }
  const double command_rad = control::PidUpdate(steering.pid, steering_pid_,
                                                steering_setpoint_rad_, measured_rad, dt_s,
                                                steering_setpoint_rad_)
                                 .output;
  if (!io_.health().of(can::Ecu::kSteering).feedback_timeout) {
    steering_tracking_.Update(
        std::abs(steering_setpoint_rad_ - measured_rad) > steering.tracking_error_rad, dt_s,
        steering.tracking_time_s);
  }
  command.enable = true;
  command.road_wheel_angle_rad = command_rad;
  result_.steering_setpoint_rad = steering_setpoint_rad_;
}

double SlaveController::StepTime(double now_s) noexcept {
  // After an overrun the step is longer than a period; the loops use at most a few periods
  // of it, so that a stalled loop neither jumps the steering setpoint nor counts the stall
  // as time an actuator had to follow (a false tracking fault). Between cycles (OnInput) the
  // step is the time since the one before.
  double dt_s = period_s_;
  if (has_last_now_ && std::isfinite(now_s) && now_s > last_now_s_) {
    dt_s = std::min(now_s - last_now_s_, kMaxStepPeriods * period_s_);
  }
  has_last_now_ = true;
  last_now_s_ = now_s;
  return dt_s;
}

const SlaveStepResult& SlaveController::Step(double now_s) noexcept {
  const double dt_s = StepTime(now_s);
  const SupervisorMode mode_before = result_.supervisor.mode;
  io_.Read(now_s);
  driver_.Take(now_s, inputs_);
  Decide(now_s, dt_s);
  result_.on_input = false;
  io_.Write(now_s, result_.commands, Fresh(mode_before));
  FillOutputs(now_s, dt_s);
  ++steps_;
  return result_;
}

const SlaveStepResult* SlaveController::OnInput(double now_s) noexcept {
  driver_.Take(now_s, inputs_);
  if (inputs_.count == 0 && inputs_.remote_emergency_stop == remote_stop_seen_) {
    io_.WriteCommands(now_s, result_.commands, /*fresh=*/false);
    return nullptr;
  }
  const double dt_s = StepTime(now_s);
  const SupervisorMode mode_before = result_.supervisor.mode;
  // The bus is read by the cycles only: between them the CAN values and their timeouts are
  // the last cycle's, so that a loop resumed after a stall judges the stall (the supervisor's
  // loop-stall rule) before it judges the ECUs' frames, which the next cycle reads.
  Decide(now_s, dt_s);
  result_.on_input = true;
  io_.WriteCommands(now_s, result_.commands, Fresh(mode_before));
  FillOutputs(now_s, dt_s);
  return &result_;
}

bool SlaveController::Fresh(SupervisorMode mode_before) const noexcept {
  // A command accepted or a mode changed: the ECUs hear of it now, not at their next refresh.
  return result_.supervisor.accepted_command.has_value() || result_.supervisor.mode != mode_before;
}

void SlaveController::Decide(double now_s, double dt_s) noexcept {
  remote_stop_seen_ = inputs_.remote_emergency_stop;
  for (std::size_t i = 0; i < inputs_.count; ++i) commands_[i] = ToCommand(inputs_.samples[i]);

  SupervisorInput input;
  input.now_s = now_s;
  input.commands = std::span<const DriverCommand>{commands_.data(), inputs_.count};
  input.remote_emergency_stop = inputs_.remote_emergency_stop;
  input.arming_inhibited = inputs_.arming_inhibited;
  input.speed_mps = SpeedEstimate();
  const MeasuredVehicle& m = io_.measured();
  input.ranges.laser = m.laser.forward;
  input.ranges.ultrasonic = {m.ultrasonic.front_left, m.ultrasonic.front_right,
                             m.ultrasonic.rear_left, m.ultrasonic.rear_right};
  input.can = io_.health();
  // The actuator loops' verdicts of the previous step (this step's come after the demand).
  input.can.of(can::Ecu::kSteering).tracking_error =
      steering_tracking_.error;
  input.can.of(can::Ecu::kBrake).tracking_error = brake_tracking_.error;

  result_.now_s = now_s;
  result_.supervisor = supervisor_.Step(input);
  result_.speed_mps = input.speed_mps;
  result_.can_health = input.can;
  result_.measured = m;
  result_.new_imu_frame = m.imu_frames != imu_frames_seen_;
  imu_frames_seen_ = m.imu_frames;
  const SupervisorOutput& out = result_.supervisor;

  UpdateThrottle(out, dt_s);
  UpdateBrake(out, dt_s);
  UpdateSteering(out, dt_s);
  result_.commands.slave_state = HeartbeatState(out.mode);
  result_.applied_throttle_fraction = result_.commands.drive.accelerator;
  if (out.accepted_command) {
    last_command_sequence_ = out.accepted_command->sequence_number;
    last_command_source_time_s_ = out.accepted_command->source_time_s;
  }
}

void SlaveController::FillOutputs(double now_s, double dt_s) noexcept {
  const MeasuredVehicle& m = io_.measured();
  if (m.has_imu) {
    yaw_rad_ = std::remainder(yaw_rad_ + m.imu_angular_rate.w_z_radps * dt_s,
                              2.0 * std::numbers::pi);
    attitude_.Update(m.imu_specific_force, m.imu_angular_rate, result_.speed_mps, dt_s);
  }
  messages::VehicleState& state = result_.vehicle_state;
  state.header.sequence_number = steps_ + 1;
  state.speed_mps = result_.speed_mps;
  state.specific_force_V_mps2 = {m.imu_specific_force.f_x_mps2, m.imu_specific_force.f_y_mps2,
                                 m.imu_specific_force.f_z_mps2};
  state.angular_rate_V_radps = {m.imu_angular_rate.w_x_radps, m.imu_angular_rate.w_y_radps,
                                m.imu_angular_rate.w_z_radps};
  state.roll_rad = attitude_.roll_rad();
  state.pitch_rad = attitude_.pitch_rad();
  state.yaw_rad = yaw_rad_;
  state.steering_angle_rad = m.steering.road_wheel_angle_rad;
  state.brake_position_fraction =
      std::clamp(m.brake.cable_position_m / config_.brake.full_stroke_m, 0.0, 1.0);
  state.applied_throttle_fraction = result_.applied_throttle_fraction;
  state.motor_speed_radps = m.drive.motor_speed_radps;
  state.motor_current_a = m.drive.motor_current_a;
  state.battery_voltage_v = m.battery.voltage_v;
  state.battery_current_a = m.battery.current_a;
  state.battery_charge_fraction = m.battery.state_of_charge;
  state.supervisor_mode = result_.supervisor.mode;
  state.stop_cause = result_.supervisor.stop_cause;
  state.latched_faults = result_.supervisor.latched_faults;
  state.last_command_sequence = last_command_sequence_;
  state.last_command_age_s = last_command_sequence_ == 0 ? 0.0 : now_s - last_command_source_time_s_;

  messages::Ranges& ranges = result_.ranges;
  ranges.header.sequence_number = steps_ + 1;
  ranges.laser_valid = m.laser.forward.valid;
  ranges.laser_range_m = m.laser.forward.range_m;
  const std::array<const RangeReading*, kUltrasonicCount> us{
      &m.ultrasonic.front_left, &m.ultrasonic.front_right, &m.ultrasonic.rear_left,
      &m.ultrasonic.rear_right};
  for (std::size_t i = 0; i < kUltrasonicCount; ++i) {
    ranges.ultrasonic_valid[i] = us[i]->valid;
    ranges.ultrasonic_range_m[i] = us[i]->range_m;
  }
}

}  // namespace teleop::slave

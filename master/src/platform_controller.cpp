#include "teleop/master/platform_controller.hpp"

#include <algorithm>
#include <cmath>

#include "teleop/dynamics/pose_rates.hpp"

namespace teleop::master {
namespace {

using kinematics::PoseVector;

PlatformSafetyConfig MakeSafetyConfig(const PlatformControllerConfig& config) noexcept {
  PlatformSafetyConfig safety = config.safety;
  safety.min_length_m = config.actuators.min_length_m;
  safety.max_length_m = config.actuators.max_length_m;
  return safety;
}

// The tracked solve (extrapolated start, then the last pose), and should both fail for a
// reason that depends on the start, one more from home. The tracker restarts at a pose found
// from home; otherwise its failure stands, with the status of its last attempt.
kinematics::FkResult SolveTracked(kinematics::ForwardKinematicsTracker& tracker,
                                  const kinematics::Hexapod& hexapod,
                                  const kinematics::LegLengths& lengths_m,
                                  const PoseVector& home) noexcept {
  const kinematics::FkResult tracked = tracker.Solve(hexapod, lengths_m);
  const bool start_dependent = tracked.status == kinematics::FkStatus::kIterationLimit ||
                               tracked.status == kinematics::FkStatus::kSingularJacobian ||
                               tracked.status == kinematics::FkStatus::kInconsistentLengths;
  if (tracked.converged() || !start_dependent || tracker.last_pose() == home) {
    return tracked;
  }
  kinematics::FkResult from_home = kinematics::SolveForwardKinematics(hexapod, lengths_m, home);
  from_home.iterations += tracked.iterations;
  if (from_home.converged()) {
    tracker.Restart(from_home.pose);
    return from_home;
  }
  return tracked;
}

}  // namespace

PlatformController::PlatformController(const PlatformControllerConfig& config,
                                       hw::LegDrives& drives, hw::Potentiometers& potentiometers)
    : config_(config),
      drives_(drives),
      potentiometers_(potentiometers),
      encoder_tracker_(config.home),
      pot_tracker_(config.home),
      safety_(MakeSafetyConfig(config)) {
  status_.feedback = config_.feedback;
  status_.X_AB_encoder = config_.home;
  status_.X_AB_potentiometer = config_.home;
  status_.X_AB_commanded = config_.home;
  limiter_ = control::MotionLimiterStartAt(config_.limits, config_.home);
}

void PlatformController::RequestStart() noexcept { start_requested_.store(true); }
void PlatformController::RequestEngage() noexcept { engage_requested_.store(true); }
void PlatformController::RequestPark() noexcept { park_requested_.store(true); }
void PlatformController::RequestReset() noexcept { reset_requested_.store(true); }

void PlatformController::SetPoseRequest(const PoseVector& X_AB, double source_time_s) noexcept {
  request_ = X_AB;
  request_time_s_ = source_time_s;
  have_request_ = true;
}

void PlatformController::ReportOverrunStreak(int consecutive_overruns, int limit) noexcept {
  if (consecutive_overruns >= limit) {
    overrun_latched_request_ = true;
  }
}

void PlatformController::MeasureEncoders() noexcept {
  for (int i = 0; i < kLegCount; ++i) {
    status_.leg_length_encoder_m[i] =
        feedback_[static_cast<std::size_t>(i)].encoder_travel_m + encoder_offset_m_[i];
  }
  const kinematics::FkResult encoder_fk =
      SolveTracked(encoder_tracker_, config_.actuators, status_.leg_length_encoder_m, config_.home);
  encoder_fk_ok_ = encoder_fk.converged();
  if (encoder_fk_ok_) {
    status_.X_AB_encoder = encoder_fk.pose;
  }
}

void PlatformController::MeasurePotentiometers() noexcept {
  pots_valid_ = std::all_of(pot_reading_.valid.begin(), pot_reading_.valid.end(),
                            [](bool valid) { return valid; });
  pot_fk_ok_ = false;
  if (pots_valid_) {
    const kinematics::FkResult pot_fk =
        SolveTracked(pot_tracker_, config_.potentiometers, pot_reading_.lengths_m, config_.home);
    status_.potentiometer_fk_iterations = pot_fk.iterations;
    status_.potentiometer_fk_residual_m2 = pot_fk.residual_m2;
    pot_fk_ok_ = pot_fk.converged();
    if (pot_fk_ok_) {
      status_.X_AB_potentiometer = pot_fk.pose;
      kinematics::SolveInverseKinematics(config_.actuators, pot_fk.pose, pot_legs_);
      status_.potentiometer_length_m = pot_legs_.lengths_m;
    }
  }
}

void PlatformController::RestartTrackers() noexcept {
  encoder_tracker_.Restart(status_.X_AB_encoder);
  pot_tracker_.Restart(status_.X_AB_potentiometer);
}

void PlatformController::HoldDrives() noexcept {
  if (!quick_stopped_) {
    drive_power_ = DrivePower::kOff;
  }
  commands_.fill(hw::LegDriveCommand{});
  for (control::PidState& pid : pids_) {
    control::PidDisable(pid);
  }
  status_.velocity_commands_mps.setZero();
  status_.actuator_force_n.setZero();
}

void PlatformController::EnableDrives() noexcept {
  quick_stopped_ = false;
  drive_power_ = DrivePower::kOn;
  cycles_since_enable_ = 0;
  // The platform starts from rest under the drives: the motion before says nothing of it.
  RestartTrackers();
}

void PlatformController::StartLimiterAt(const PoseVector& pose) noexcept {
  limiter_ = control::MotionLimiterStartAt(config_.limits, pose);
  previous_velocity_.setZero();
  kinematics::SolveInverseKinematics(config_.actuators, limiter_.pose, setpoint_legs_);
  previous_leg_setpoints_m_ = setpoint_legs_.lengths_m;
}

void PlatformController::EnableLegPids() noexcept {
  const kinematics::LegLengths& measured = status_.feedback == FeedbackSource::kEncoder
                                               ? status_.leg_length_encoder_m
                                               : status_.potentiometer_length_m;
  for (int i = 0; i < kLegCount; ++i) {
    // Bumpless: the drives start from rest, so the first command is the feed-forward alone.
    control::PidEnable(config_.leg_pid, pids_[static_cast<std::size_t>(i)],
                       setpoint_legs_.lengths_m[i], measured[i], 0.0);
  }
}

bool PlatformController::AtHome() const noexcept {
  return PosesAgree(status_.X_AB_encoder, config_.home, config_.home_tolerance_m,
                    config_.home_tolerance_rad);
}

void PlatformController::Latch(std::uint32_t faults, bool hold_in_place) noexcept {
  status_.faults |= faults;
  // A drive that tripped or went silent: the others stop on their own ramps rather than drop
  // onto their brakes at speed, and stay there (HoldDrives leaves them so).
  if ((faults & kFaultDrive) != 0 && !quick_stopped_) {
    drive_power_ = DrivePower::kQuickStop;
    quick_stopped_ = true;
  }
  if (hold_in_place) {
    // The drives brake: the motion the trackers extrapolate ends here. (Parking keeps the
    // platform moving smoothly, so the trackers keep their history then.)
    RestartTrackers();
    HoldDrives();
    status_.mode = PlatformMode::kParked;
  } else if (status_.mode == PlatformMode::kEngaged) {
    status_.mode = PlatformMode::kParking;
  }
}

void PlatformController::RunHoming() noexcept {
  // The drives stay off: the platform rests on its brakes while the potentiometers, read
  // through forward kinematics, tell the leg lengths that the encoders only count from.
  if (!pots_valid_ || !pot_fk_ok_) {
    Latch(kFaultHoming | kFaultPotentiometer, true);
    return;
  }
  for (int i = 0; i < kLegCount; ++i) {
    homing_sum_m_[i] += status_.potentiometer_length_m[i];
    homing_travel_sum_m_[i] += feedback_[static_cast<std::size_t>(i)].encoder_travel_m;
  }
  if (++homing_count_ < config_.homing_cycles) {
    return;
  }
  encoder_offset_m_ = (homing_sum_m_ - homing_travel_sum_m_) / homing_count_;
  // The encoder pose with the offsets just found, solved from the potentiometer pose: the
  // encoder lengths have just jumped from bare travel to leg lengths.
  encoder_tracker_.Restart(status_.X_AB_potentiometer);
  MeasureEncoders();
  if (!encoder_fk_ok_) {
    Latch(kFaultHoming | kFaultEncoderKinematics, true);
    return;
  }
  EnableDrives();
  homed_ = true;
  StartLimiterAt(status_.X_AB_encoder);
  EnableLegPids();
  status_.mode = PlatformMode::kParking;
}

void PlatformController::Track(const PoseVector& request,
                               const control::MotionLimiterConfig& limits) noexcept {
  (void)control::LimitMotion(limits, limiter_, request);
  const double dt_s = config_.period_s;
  status_.X_AB_commanded = limiter_.pose;
  kinematics::SolveInverseKinematics(config_.actuators, limiter_.pose, setpoint_legs_);
  status_.leg_length_commanded_m = setpoint_legs_.lengths_m;

  status_.actuator_force_n.setZero();
  if (config_.dynamics_feedforward) {
    const kinematics::Vector6d pose_acceleration = (limiter_.velocity - previous_velocity_) / dt_s;
    kinematics::Vector6d V_AB_A;
    kinematics::Vector6d A_AB_A;
    dynamics::PoseRatesToMotion(limiter_.pose, limiter_.velocity, pose_acceleration, V_AB_A,
                                A_AB_A);
    if (dynamics::SolveInverseDynamics(config_.dynamics_model, limiter_.pose, V_AB_A, A_AB_A,
                                       dynamics_workspace_, dynamics_result_) ==
        dynamics::DynamicsStatus::kOk) {
      status_.actuator_force_n = dynamics_result_.actuator_force_n;
    }
  }
  previous_velocity_ = limiter_.velocity;

  const kinematics::LegLengths& measured = status_.feedback == FeedbackSource::kEncoder
                                               ? status_.leg_length_encoder_m
                                               : status_.potentiometer_length_m;
  for (int i = 0; i < kLegCount; ++i) {
    const auto leg = static_cast<std::size_t>(i);
    const double rate_feedforward_mps =
        (setpoint_legs_.lengths_m[i] - previous_leg_setpoints_m_[i]) / dt_s;
    const control::PidOutput pid = control::PidUpdate(
        config_.leg_pid, pids_[leg], setpoint_legs_.lengths_m[i], measured[i], dt_s,
        rate_feedforward_mps);
    commands_[leg].velocity_mps = pid.output;
    commands_[leg].force_feedforward_n = status_.actuator_force_n[i];
    status_.velocity_commands_mps[i] = pid.output;
  }
  previous_leg_setpoints_m_ = setpoint_legs_.lengths_m;
}

void PlatformController::CheckSafety(double now_s) noexcept {
  PlatformSafetyTick tick;
  tick.drives = feedback_;
  tick.cycles_since_enable = cycles_since_enable_;
  tick.leg_length_encoder_m = status_.leg_length_encoder_m;
  tick.feedback_legs_m = status_.feedback == FeedbackSource::kEncoder
                             ? status_.leg_length_encoder_m
                             : status_.potentiometer_length_m;
  tick.setpoint_legs_m = setpoint_legs_.lengths_m;
  tick.X_AB_encoder = status_.X_AB_encoder;
  tick.X_AB_potentiometer = status_.X_AB_potentiometer;
  tick.encoder_fk_ok = encoder_fk_ok_;
  tick.potentiometers_ok = pots_valid_ && pot_fk_ok_;
  tick.engaged = status_.mode == PlatformMode::kEngaged;
  tick.have_setpoint = have_request_;
  tick.setpoint_age_s = now_s - request_time_s_;
  tick.overrun_streak = overrun_latched_request_;
  const PlatformSafetyVerdict verdict = safety_.Check(tick);
  if (verdict.hold != kFaultNone) {
    Latch(verdict.hold, true);
    return;
  }
  if ((verdict.park & kFaultPotentiometer) != 0 && status_.feedback != FeedbackSource::kEncoder) {
    // Whichever measurement is still trusted: the encoders, switched to once (re-enabling the
    // PIDs every cycle would reset them every cycle).
    status_.feedback = FeedbackSource::kEncoder;
    EnableLegPids();
  }
  if ((verdict.park & kFaultOverrun) != 0) {
    overrun_latched_request_ = false;
  }
  if (verdict.park != kFaultNone) {
    Latch(verdict.park, false);
  }
}

void PlatformController::WriteDrives() noexcept {
  switch (drive_power_) {
    case DrivePower::kKeep:
      break;
    case DrivePower::kOn:
      drives_.Enable(true);
      break;
    case DrivePower::kOff:
      drives_.Enable(false);
      break;
    case DrivePower::kQuickStop:
      drives_.QuickStop();
      break;
  }
  drive_power_ = DrivePower::kKeep;
  drives_.Write(commands_);
}

void PlatformController::Step(double now_s) noexcept {
  ++status_.cycle;
  ++cycles_since_enable_;
  drives_.Read(feedback_);
  // What the potentiometers should read, which tells a frozen channel from a platform at rest
  // (hw::Potentiometers::SetCommandedLengths): while the limiter drives the platform, the
  // lengths of its pose; while the drives hold, the lengths last read, as nothing is commanded
  // to move (the limiter's pose then is stale, and restarts at the measured pose). Before the
  // first reading there is nothing to give.
  if (status_.mode == PlatformMode::kEngaged || status_.mode == PlatformMode::kParking) {
    kinematics::SolveInverseKinematics(config_.potentiometers, limiter_.pose,
                                       commanded_pot_legs_);
    potentiometers_.SetCommandedLengths(commanded_pot_legs_.lengths_m);
  } else if (status_.cycle > 1) {
    potentiometers_.SetCommandedLengths(pot_reading_.lengths_m);
  }
  potentiometers_.Read(pot_reading_);
  MeasureEncoders();
  MeasurePotentiometers();

  if (start_requested_.exchange(false) && status_.mode == PlatformMode::kOff) {
    status_.mode = PlatformMode::kHoming;
    homing_count_ = 0;
    homing_sum_m_.setZero();
    homing_travel_sum_m_.setZero();
    RestartTrackers();
  }
  if (reset_requested_.exchange(false) && status_.mode == PlatformMode::kParked &&
      status_.faults != kFaultNone) {
    status_.faults = kFaultNone;
    status_.feedback = config_.feedback;
    safety_.Reset();
    // A homing that failed leaves the leg lengths unknown: back to off, to home again.
    if (!homed_) {
      status_.mode = PlatformMode::kOff;
    }
  }
  if (engage_requested_.exchange(false) && status_.mode == PlatformMode::kParked &&
      status_.faults == kFaultNone && homed_ && AtHome()) {
    EnableDrives();
    StartLimiterAt(status_.X_AB_encoder);
    EnableLegPids();
    status_.mode = PlatformMode::kEngaged;
    // A source that has not spoken yet gets one timeout from now before it counts as stale.
    request_ = status_.X_AB_encoder;
    request_time_s_ = now_s;
    have_request_ = true;
  }
  if (park_requested_.exchange(false) && status_.mode == PlatformMode::kEngaged) {
    status_.mode = PlatformMode::kParking;
  }
  // Parked after a reset but away from home (held in place by a fault): go home.
  if (status_.mode == PlatformMode::kParked && status_.faults == kFaultNone && !AtHome() &&
      homed_) {
    EnableDrives();
    StartLimiterAt(status_.X_AB_encoder);
    EnableLegPids();
    status_.mode = PlatformMode::kParking;
  }

  if (status_.mode == PlatformMode::kEngaged || status_.mode == PlatformMode::kParking) {
    CheckSafety(now_s);
  }

  switch (status_.mode) {
    case PlatformMode::kOff:
    case PlatformMode::kParked:
      HoldDrives();
      break;
    case PlatformMode::kHoming:
      HoldDrives();
      RunHoming();
      break;
    case PlatformMode::kEngaged:
      Track(request_, config_.limits);
      break;
    case PlatformMode::kParking:
      Track(config_.home, config_.parking_limits);
      if (limiter_.pose == config_.home && limiter_.velocity.isZero() && AtHome()) {
        HoldDrives();
        status_.mode = PlatformMode::kParked;
      }
      break;
  }
  WriteDrives();
}

}  // namespace teleop::master

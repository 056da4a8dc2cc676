#include "teleop/master/hw/simulated_platform.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "teleop/core/setup_error.hpp"
#include "teleop/kinematics/forward_kinematics.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"

namespace teleop::master::hw {
namespace {

constexpr double kMaxSubstep_s = 0.00025;

}  // namespace

SimulatedPlatform::SimulatedPlatform(const SimulatedPlatformConfig& config)
    : config_(config),
      pose_(config.initial_pose),
      random_(config.seed) {
  kinematics::LegSolution legs;
  kinematics::SolveInverseKinematics(config_.model.hexapod, pose_, legs);
  if (!legs.reachable) {
    throw SetupError("simulated platform: the initial pose is not reachable");
  }
  lengths_m_ = legs.lengths_m;
  power_up_lengths_m_ = lengths_m_;
  const kinematics::LegLengths pot_lengths = TruePotentiometerLengths();
  pot_backlash_m_ = pot_lengths;
  pot_reported_m_ = pot_lengths;
}

void SimulatedPlatform::Enable(bool on) noexcept {
  enabled_ = on;
  if (on) {
    tripped_.fill(false);
  }
  twist_.setZero();  // switching on or off starts from the held brake
  rates_mps_.setZero();
}

void SimulatedPlatform::Read(LegDriveFeedbacks& out) noexcept {
  const kinematics::Hexapod& hexapod = config_.model.hexapod;
  for (int i = 0; i < kLegCount; ++i) {
    const auto leg = static_cast<std::size_t>(i);
    double travel_m = lengths_m_[i] - power_up_lengths_m_[i];
    if (faults_[leg].encoder_stopped) {
      travel_m = frozen_travel_m_[i];
    } else {
      frozen_travel_m_[i] = travel_m;
    }
    const double counts = std::floor(travel_m / config_.encoder_resolution_m + 0.5);
    const double counted_travel_m = counts * config_.encoder_resolution_m;
    LegDriveFeedback& feedback = out[leg];
    feedback.encoder_velocity_mps =
        last_read_dt_s_ > 0.0 ? (counted_travel_m - last_travel_m_[i]) / last_read_dt_s_ : 0.0;
    feedback.encoder_travel_m = counted_travel_m;
    last_travel_m_[i] = counted_travel_m;
    feedback.enabled = enabled_ && !tripped_[leg];
    feedback.fault = tripped_[leg];
    feedback.at_min_switch = lengths_m_[i] <= hexapod.min_length_m + config_.limit_switch_zone_m;
    feedback.at_max_switch = lengths_m_[i] >= hexapod.max_length_m - config_.limit_switch_zone_m;
  }
  last_read_dt_s_ = 0.0;
}

void SimulatedPlatform::Write(const LegDriveCommands& commands) noexcept {
  for (std::size_t leg = 0; leg < commands.size(); ++leg) {
    // A drive ignores a command it cannot act on rather than letting it poison the state.
    const bool finite = std::isfinite(commands[leg].velocity_mps) &&
                        std::isfinite(commands[leg].force_feedforward_n);
    commands_[leg] = finite ? commands[leg] : LegDriveCommand{};
  }
}

void SimulatedPlatform::Advance(double dt_s) noexcept {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return;
  }
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt_s / kMaxSubstep_s)));
  const double substep_s = dt_s / substeps;
  for (int k = 0; k < substeps; ++k) {
    Substep(substep_s);
  }
  last_read_dt_s_ += dt_s;
}

void SimulatedPlatform::Substep(double dt_s) noexcept {
  const dynamics::PlatformModel& model = config_.model;
  const kinematics::Hexapod& hexapod = model.hexapod;
  kinematics::LegSolution legs;
  kinematics::SolveInverseKinematics(hexapod, pose_, legs);
  kinematics::Matrix6d J;
  kinematics::LegJacobian(legs, J);
  rates_mps_ = J * twist_;

  // Legs whose drive is off, tripped or jammed are held by their brake or the jam.
  std::array<bool, kLegCount> held{};
  int held_count = 0;
  for (std::size_t leg = 0; leg < held.size(); ++leg) {
    held[leg] = !enabled_ || tripped_[leg] || faults_[leg].stuck;
    held_count += held[leg] ? 1 : 0;
  }
  if (held_count == kLegCount) {
    twist_.setZero();
    rates_mps_.setZero();
    return;
  }

  // Forward dynamics through inverse dynamics: the leg forces are affine in the platform's
  // acceleration, tau = M A + h, so h is inverse dynamics with A = 0 and column j of M is
  // inverse dynamics with A = e_j, minus h.
  const kinematics::Vector6d zero = kinematics::Vector6d::Zero();
  if (dynamics::SolveInverseDynamics(model, pose_, twist_, zero, dynamics_workspace_,
                                     dynamics_result_) != dynamics::DynamicsStatus::kOk) {
    twist_.setZero();  // a singular pose: nothing sensible moves; hold still
    return;
  }
  const kinematics::Vector6d bias_n = dynamics_result_.actuator_force_n;
  kinematics::Matrix6d mass;
  for (int j = 0; j < kLegCount; ++j) {
    kinematics::Vector6d unit = kinematics::Vector6d::Zero();
    unit[j] = 1.0;
    (void)dynamics::SolveInverseDynamics(model, pose_, twist_, unit, dynamics_workspace_,
                                         dynamics_result_);
    mass.col(j) = dynamics_result_.actuator_force_n - bias_n;
  }

  // The drives' velocity loops, each tuned to the load it moves: together they ask for the
  // leg accelerations (v_cmd - l_dot) / tau through the mass matrix in leg space
  // (M J^-1, with J's rate term neglected), plus the force feed-forward.
  kinematics::Vector6d velocity_error_mps;
  for (int i = 0; i < kLegCount; ++i) {
    const auto leg = static_cast<std::size_t>(i);
    const double command_mps = std::clamp(commands_[leg].velocity_mps,
                                          -config_.top_leg_speed_mps, config_.top_leg_speed_mps);
    velocity_error_mps[i] = held[leg] ? 0.0 : command_mps - rates_mps_[i];
  }
  const Eigen::PartialPivLU<kinematics::Matrix6d> jacobian_lu(J);
  const kinematics::Vector6d loop_force_n =
      mass * jacobian_lu.solve(velocity_error_mps / config_.velocity_loop_time_constant_s);
  for (int i = 0; i < kLegCount; ++i) {
    const auto leg = static_cast<std::size_t>(i);
    forces_n_[i] = held[leg] ? bias_n[i]
                             : std::clamp(loop_force_n[i] + commands_[leg].force_feedforward_n,
                                          -config_.peak_thrust_n, config_.peak_thrust_n);
  }
  const Eigen::PartialPivLU<kinematics::Matrix6d> mass_lu(mass);
  const kinematics::Vector6d acceleration = mass_lu.solve(forces_n_ - bias_n);
  kinematics::Vector6d twist = twist_ + acceleration * dt_s;

  // Held legs do not change length: remove the twist's component along their rows of J.
  if (held_count > 0) {
    for (int i = 0; i < kLegCount; ++i) {
      if (held[static_cast<std::size_t>(i)]) {
        const kinematics::Vector6d row = J.row(i).transpose();
        twist -= row * (row.dot(twist) / row.squaredNorm());
      }
    }
  }

  // Integrate the pose: translation directly, rotation on the rotation matrix (the angular
  // velocity is in A, so R' = exp(w dt) R), back to ZYX angles.
  kinematics::PoseVector next = pose_;
  next.head<3>() += twist.head<3>() * dt_s;
  const Eigen::Vector3d rotation_vector = twist.tail<3>() * dt_s;
  const double angle = rotation_vector.norm();
  Eigen::Matrix3d R_AB = kinematics::RotationAB(pose_);
  if (angle > 0.0) {
    R_AB = Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix() * R_AB;
  }
  next[3] = std::atan2(R_AB(2, 1), R_AB(2, 2));
  next[4] = std::asin(std::clamp(-R_AB(2, 0), -1.0, 1.0));
  next[5] = std::atan2(R_AB(1, 0), R_AB(0, 0));

  // The hard stops at the ends of the stroke stop the whole platform.
  const kinematics::LegLengths next_lengths = kinematics::LegLengthsAt(hexapod, next);
  if (next_lengths.minCoeff() < hexapod.min_length_m ||
      next_lengths.maxCoeff() > hexapod.max_length_m) {
    twist_.setZero();
    rates_mps_.setZero();
    return;
  }
  pose_ = next;
  twist_ = twist;
  lengths_m_ = next_lengths;
}

kinematics::LegLengths SimulatedPlatform::TruePotentiometerLengths() const noexcept {
  return kinematics::LegLengthsAt(config_.potentiometers.hexapod, pose_);
}

double SimulatedPlatform::ReadPotentiometerChannel(int channel, double true_length_m) noexcept {
  const SimulatedPotentiometerConfig& pot = config_.potentiometers;
  const auto c = static_cast<std::size_t>(channel);
  double value_m = true_length_m;
  if (pot.hysteresis_enabled) {
    // Backlash: the wiper follows only once the input has taken up the play.
    const double half_play_m = 0.5 * pot.hysteresis_m;
    pot_backlash_m_[channel] =
        std::clamp(pot_backlash_m_[channel], value_m - half_play_m, value_m + half_play_m);
    value_m = pot_backlash_m_[channel];
  }
  if (pot.dead_band_enabled) {
    if (std::abs(value_m - pot_reported_m_[channel]) > pot.dead_band_m) {
      pot_reported_m_[channel] = value_m;
    }
    value_m = pot_reported_m_[channel];
  }
  if (pot.noise_enabled) {
    value_m += pot.noise_sigma_m * unit_noise_(random_);
  }
  value_m += faults_[c].pot_jump_m;
  if (!pot.quantisation_enabled && !faults_[c].pot_dropout) {
    return value_m;
  }
  const double range_m = pot.hexapod.max_length_m - pot.hexapod.min_length_m;
  const double full_scale = std::ldexp(1.0, pot.adc_bits) - 1.0;
  double code = std::floor((value_m - pot.hexapod.min_length_m) / range_m * full_scale + 0.5);
  code = std::clamp(code, 0.0, full_scale);
  if (faults_[c].pot_dropout) {
    code = 0.0;  // an open wiper wire pulls the input to the low rail
  }
  return pot.hexapod.min_length_m + code / full_scale * range_m;
}

void SimulatedPlatform::Read(PotentiometerReading& out) noexcept {
  const SimulatedPotentiometerConfig& pot = config_.potentiometers;
  const kinematics::LegLengths true_lengths = TruePotentiometerLengths();
  const double range_m = pot.hexapod.max_length_m - pot.hexapod.min_length_m;
  const double lsb_m = range_m / (std::ldexp(1.0, pot.adc_bits) - 1.0);
  for (int i = 0; i < kLegCount; ++i) {
    const double length_m = ReadPotentiometerChannel(i, true_lengths[i]);
    out.lengths_m[i] = length_m;
    // A reading at either rail cannot be told from a broken wire.
    out.valid[static_cast<std::size_t>(i)] =
        length_m > pot.hexapod.min_length_m + 0.5 * lsb_m &&
        length_m < pot.hexapod.max_length_m - 0.5 * lsb_m;
  }
}

void SimulatedPlatform::InjectFault(SimulatedFault fault, int leg, double value) noexcept {
  if (leg < 0 || leg >= kLegCount) {
    return;
  }
  const auto i = static_cast<std::size_t>(leg);
  switch (fault) {
    case SimulatedFault::kStuckLeg:
      faults_[i].stuck = true;
      break;
    case SimulatedFault::kEncoderStopped:
      faults_[i].encoder_stopped = true;
      break;
    case SimulatedFault::kPotentiometerDropout:
      faults_[i].pot_dropout = true;
      break;
    case SimulatedFault::kPotentiometerJump:
      faults_[i].pot_jump_m = value;
      break;
    case SimulatedFault::kDriveFault:
      tripped_[i] = true;
      break;
  }
}

void SimulatedPlatform::ClearFaults() noexcept {
  faults_.fill(LegFaults{});
  tripped_.fill(false);
}

}  // namespace teleop::master::hw

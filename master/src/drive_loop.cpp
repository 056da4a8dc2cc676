#include "teleop/master/drive_loop.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "teleop/core/quantile.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/cueing/cue_sources.hpp"
#include "teleop/kinematics/hexapod.hpp"
#include "teleop/master/platform_setup.hpp"

namespace teleop::master {
namespace {

Array6 ToArray(const kinematics::Vector6d& vector) noexcept {
  Array6 out{};
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = vector[static_cast<Eigen::Index>(i)];
  }
  return out;
}

// The washout's defaults, at the loop's period, inside the platform's own Table 2 about its
// home (the controller limits the same envelope again).
cueing::WashoutConfig WashoutConfigOf(const PlatformConfig& config) {
  cueing::WashoutConfig washout;
  washout.period_s = config.controller.period_s;
  washout.limits = MakeControllerConfig(config).limits;
  return washout;
}

Array3 ToArray3(const Eigen::Vector3d& vector) noexcept {
  return {vector.x(), vector.y(), vector.z()};
}

// A vehicle state is fresh for at most timeout / period cycles (plus the one it arrives in).
std::size_t PendingAgesCapacity(double vehicle_timeout_s, double period_s) {
  if (!(vehicle_timeout_s > 0.0) || vehicle_timeout_s > 10.0 || !(period_s > 0.0)) {
    throw SetupError("the vehicle-state timeout must be in (0, 10] s");
  }
  return static_cast<std::size_t>(std::ceil(vehicle_timeout_s / period_s)) + 2;
}

}  // namespace

double TranslationErrorRms_m(const DriveTotals& totals) noexcept {
  return totals.engaged_cycles == 0
             ? 0.0
             : std::sqrt(totals.translation_error_sq_sum_m2 /
                         static_cast<double>(totals.engaged_cycles));
}

double RotationErrorRms_rad(const DriveTotals& totals) noexcept {
  return totals.engaged_cycles == 0
             ? 0.0
             : std::sqrt(totals.rotation_error_sq_sum_rad2 /
                         static_cast<double>(totals.engaged_cycles));
}

double CueAgeQuantile_s(const DriveTotals& totals, double q) noexcept {
  return HistogramQuantile(totals.cue_age_histogram, kCueAgeBin_s, totals.cue_age_max_s, q);
}

namespace {

PlatformControllerConfig ControllerConfigOf(const PlatformConfig& config,
                                            int enable_grace_cycles) {
  PlatformControllerConfig controller = MakeControllerConfig(config);
  controller.safety.enable_grace_cycles = enable_grace_cycles;
  return controller;
}

}  // namespace

DriveLoop::DriveLoop(const PlatformConfig& config, const DriveOptions& options,
                     hw::LegDrives& drives, hw::Potentiometers& potentiometers,
                     int enable_grace_cycles, LatestValue<VehicleSample>& vehicle_in,
                     LatestValue<LoopSnapshot>& snapshot_out)
    : controller_(ControllerConfigOf(config, enable_grace_cycles), drives, potentiometers),
      washout_(cueing::MakeWashout(WashoutConfigOf(config))),
      washout_state_(cueing::WashoutStart(washout_)),
      period_s_(config.controller.period_s),
      vehicle_timeout_s_(options.vehicle_state_timeout_s),
      overrun_streak_limit_(config.controller.overrun_streak_limit),
      vehicle_in_(vehicle_in),
      snapshot_out_(snapshot_out),
      pending_ages_s_(PendingAgesCapacity(options.vehicle_state_timeout_s, period_s_)) {}

void DriveLoop::Cycle(double now_s) noexcept {
  // The loop skips the deadlines an overrun missed, so a gap of more than one period
  // between deadlines means the previous cycle overran.
  if (cycles_ > 0 && now_s - last_now_s_ > 1.5 * period_s_) {
    ++overrun_streak_;
  } else {
    overrun_streak_ = 0;
  }
  last_now_s_ = now_s;
  ++cycles_;
  controller_.ReportOverrunStreak(overrun_streak_, overrun_streak_limit_);

  if (vehicle_in_.ReadNew(vehicle_)) {
    if (!have_vehicle_) {
      fresh_last_s_ = now_s;  // staleness counts from the first vehicle state if never fresh
    }
    have_vehicle_ = true;
    ++vehicle_samples_;
    CommitCueAges();
  }
  double age_s = std::numeric_limits<double>::infinity();
  if (have_vehicle_) {
    // Age: on arrival (beyond the fastest recent transit) plus since arrival (CLOCK_MONOTONIC,
    // the loop's clock).
    const double transit_s = 1e-9 * static_cast<double>(vehicle_.age_on_arrival_ns);
    const double since_arrival_s =
        now_s - 1e-9 * static_cast<double>(vehicle_.received_monotonic_ns);
    age_s = std::max(transit_s, 0.0) + std::max(since_arrival_s, 0.0);
  }
  const bool engaged = controller_.status().mode == PlatformMode::kEngaged;
  const bool vehicle_fresh = age_s <= vehicle_timeout_s_;
  if (vehicle_fresh) {
    fresh_last_s_ = now_s;
  }
  const bool cue_fresh = engaged && vehicle_fresh;
  const cueing::VehicleCue cue = cueing::CueFromImu(vehicle_.state.specific_force_V_mps2,
                                                    vehicle_.state.angular_rate_V_radps);
  const cueing::WashoutOutput cue_out =
      cueing::WashoutStep(washout_, washout_state_, cue, cue_fresh);
  if (cue_out.cue_used) {
    cue_active_s_ += period_s_;
  }
  controller_.SetPoseRequest(cue_out.pose_AB, now_s);
  controller_.Step(now_s);

  const PlatformStatus& status = controller_.status();
  snapshot_.mode = status.mode;
  snapshot_.faults = status.faults;
  snapshot_.cycle = status.cycle;
  snapshot_.now_s = now_s;
  snapshot_.X_AB_commanded = ToArray(status.X_AB_commanded);
  snapshot_.X_AB_encoder = ToArray(status.X_AB_encoder);
  snapshot_.X_AB_potentiometer = ToArray(status.X_AB_potentiometer);
  snapshot_.leg_length_commanded_m = ToArray(status.leg_length_commanded_m);
  snapshot_.leg_length_encoder_m = ToArray(status.leg_length_encoder_m);
  snapshot_.potentiometer_length_m = ToArray(status.potentiometer_length_m);
  snapshot_.actuator_force_n = ToArray(status.actuator_force_n);
  snapshot_.fk_iterations = status.potentiometer_fk_iterations;
  snapshot_.fk_residual_m2 = status.potentiometer_fk_residual_m2;
  snapshot_.cue_fresh = cue_out.cue_used;
  snapshot_.cue_engagement = cue_out.engagement;
  snapshot_.cue_specific_force_V_mps2 = ToArray3(cue.specific_force_V_mps2);
  snapshot_.cue_angular_rate_V_radps = ToArray3(cue.angular_rate_V_radps);
  snapshot_.vehicle_age_s = age_s;
  snapshot_.vehicle_stale_s = have_vehicle_ ? now_s - fresh_last_s_ : 0.0;
  snapshot_.vehicle_samples = vehicle_samples_;
  snapshot_.cue_active_s = cue_active_s_;
  snapshot_out_.Write(snapshot_);
  Accumulate(status, cue_out.cue_used, age_s);
}

void DriveLoop::Accumulate(const PlatformStatus& status, bool cue_used, double age_s) noexcept {
  if (status.mode == PlatformMode::kEngaged) {
    const double translation_m =
        (status.X_AB_commanded.head<3>() - status.X_AB_encoder.head<3>()).norm();
    // The angle of the rotation from the commanded to the measured orientation (through a
    // quaternion: accurate for the small angles this is about, unlike acos of the trace).
    const Eigen::Matrix3d R_AC = kinematics::RotationAB(status.X_AB_commanded);
    const Eigen::Matrix3d R_AE = kinematics::RotationAB(status.X_AB_encoder);
    const double rotation_rad = Eigen::AngleAxisd(R_AC.transpose() * R_AE).angle();
    ++totals_.engaged_cycles;
    totals_.translation_error_sq_sum_m2 += translation_m * translation_m;
    totals_.translation_error_max_m = std::max(totals_.translation_error_max_m, translation_m);
    totals_.rotation_error_sq_sum_rad2 += rotation_rad * rotation_rad;
    totals_.rotation_error_max_rad = std::max(totals_.rotation_error_max_rad, rotation_rad);
  }
  if (cue_used && pending_count_ < pending_ages_s_.size()) {
    pending_ages_s_[pending_count_++] = age_s;
  }
}

void DriveLoop::CommitCueAges() noexcept {
  for (std::size_t i = 0; i < pending_count_; ++i) {
    const double age_s = pending_ages_s_[i];
    ++totals_.cue_cycles;
    totals_.cue_age_max_s = std::max(totals_.cue_age_max_s, age_s);
    ++totals_.cue_age_histogram[HistogramBin(age_s, kCueAgeBin_s, kCueAgeBins)];
  }
  pending_count_ = 0;
}

}  // namespace teleop::master

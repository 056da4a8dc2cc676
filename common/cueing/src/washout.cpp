#include "teleop/cueing/washout.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "teleop/core/setup_error.hpp"

namespace teleop::cueing {
namespace {

bool IsFinitePositive(double value) noexcept { return std::isfinite(value) && value > 0.0; }
bool IsFiniteNonNegative(double value) noexcept { return std::isfinite(value) && value >= 0.0; }

const char* const kTranslationNames[3] = {"x", "y", "z"};
const char* const kRotationNames[3] = {"roll", "pitch", "yaw"};

std::string FrequencyError(const std::string& what, double frequency_radps, double period_s) {
  if (!IsFinitePositive(frequency_radps)) return what + " must be finite and > 0";
  if (!FrequencyFitsPeriod(frequency_radps, period_s)) {
    return what + " must be at most a quarter of the sample rate (w T <= pi / 2)";
  }
  return {};
}

// Tracks `target` with at most `rate` and `acceleration`, braking so as to stop on a target
// that stands still (control::BrakingSpeed is the exact discrete braking curve).
void TrackTilt(double target, double rate, double acceleration, double period, double& angle,
               double& velocity) noexcept {
  const double gap = target - angle;
  double v = std::copysign(control::BrakingSpeed(std::abs(gap), acceleration, period), gap);
  v = std::clamp(v, -rate, rate);
  v = std::clamp(v, velocity - acceleration * period, velocity + acceleration * period);
  velocity = v;
  angle += v * period;
}

}  // namespace

control::MotionLimiterConfig Table2MotionLimits(double period_s,
                                                const kinematics::PoseVector& home) noexcept {
  control::MotionLimiterConfig limits;
  const double g = kStandardGravity_mps2;
  limits.axes[0] = {0.125, 0.300, 0.3 * g};
  limits.axes[1] = {0.125, 0.300, 0.3 * g};
  limits.axes[2] = {0.125, 0.300, 0.5 * g};
  for (std::size_t i = 3; i < 6; ++i) {
    limits.axes[i] = {DegToRad(25.0), DegToRad(20.0), DegToRad(60.0)};
  }
  limits.home = home;
  limits.period_s = period_s;
  return limits;
}

kinematics::PoseVector ReferenceHomePose() noexcept {
  kinematics::PoseVector home = kinematics::PoseVector::Zero();
  home[2] = 0.811586;
  return home;
}

std::string WashoutConfigError(const WashoutConfig& config) {
  const double period = config.period_s;
  if (!IsFinitePositive(period)) return "period_s must be finite and > 0";
  if (config.limits.period_s != period) return "limits.period_s must equal period_s";
  if (std::string e = control::MotionLimiterConfigError(config.limits); !e.empty()) {
    return "limits: " + e;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const TranslationAxisConfig& axis = config.translation[i];
    const std::string name = std::string("translation ") + kTranslationNames[i] + ": ";
    if (!IsFiniteNonNegative(axis.gain)) return name + "gain must be finite and >= 0";
    if (!IsFinitePositive(axis.input_limit_mps2)) {
      return name + "input_limit_mps2 must be finite and > 0";
    }
    if (axis.high_pass_order != 2 && axis.high_pass_order != 3) {
      return name + "high_pass_order must be 2 or 3";
    }
    if (std::string e = FrequencyError(name + "natural_frequency_radps",
                                       axis.natural_frequency_radps, period);
        !e.empty()) {
      return e;
    }
    if (!IsFinitePositive(axis.damping_ratio)) return name + "damping_ratio must be finite and > 0";
    if (axis.high_pass_order == 3) {
      if (std::string e = FrequencyError(name + "break_frequency_radps",
                                         axis.break_frequency_radps, period);
          !e.empty()) {
        return e;
      }
    }
  }
  const TiltConfig& tilt = config.tilt;
  if (!IsFiniteNonNegative(tilt.gain)) return "tilt: gain must be finite and >= 0";
  if (std::string e =
          FrequencyError("tilt: natural_frequency_radps", tilt.natural_frequency_radps, period);
      !e.empty()) {
    return e;
  }
  if (!IsFinitePositive(tilt.damping_ratio)) return "tilt: damping_ratio must be finite and > 0";
  if (!IsFinitePositive(tilt.rate_limit_radps)) {
    return "tilt: rate_limit_radps must be finite and > 0";
  }
  if (!IsFinitePositive(tilt.acceleration_limit_radps2)) {
    return "tilt: acceleration_limit_radps2 must be finite and > 0";
  }
  if (!IsFinitePositive(tilt.max_tilt_rad) || tilt.max_tilt_rad >= std::numbers::pi / 2.0) {
    return "tilt: max_tilt_rad must be > 0 and below 90 deg";
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const RotationAxisConfig& axis = config.rotation[i];
    const std::string name = std::string("rotation ") + kRotationNames[i] + ": ";
    if (!IsFiniteNonNegative(axis.gain)) return name + "gain must be finite and >= 0";
    if (!IsFinitePositive(axis.input_limit_radps)) {
      return name + "input_limit_radps must be finite and > 0";
    }
    if (axis.high_pass_order != 1 && axis.high_pass_order != 2) {
      return name + "high_pass_order must be 1 or 2";
    }
    if (std::string e = FrequencyError(name + "natural_frequency_radps",
                                       axis.natural_frequency_radps, period);
        !e.empty()) {
      return e;
    }
    if (!IsFinitePositive(axis.damping_ratio)) return name + "damping_ratio must be finite and > 0";
  }
  if (!IsFinitePositive(config.fade_time_s)) return "fade_time_s must be finite and > 0";
  return {};
}

Washout MakeWashout(const WashoutConfig& config) {
  if (std::string e = WashoutConfigError(config); !e.empty()) {
    throw SetupError("washout config: " + e);
  }
  Washout washout;
  washout.config = config;
  const double period = config.period_s;
  for (std::size_t i = 0; i < 3; ++i) {
    const TranslationAxisConfig& t = config.translation[i];
    washout.translation_high_pass[i][0] =
        SecondOrderHighPass(t.natural_frequency_radps, t.damping_ratio, period);
    washout.translation_high_pass[i][1] =
        t.high_pass_order == 3 ? FirstOrderHighPass(t.break_frequency_radps, period)
                               : FilterSection{};
    const RotationAxisConfig& r = config.rotation[i];
    washout.rotation_high_pass[i][0] =
        r.high_pass_order == 2
            ? SecondOrderHighPass(r.natural_frequency_radps, r.damping_ratio, period)
            : FirstOrderHighPass(r.natural_frequency_radps, period);
    washout.rotation_high_pass[i][1] = FilterSection{};
  }
  washout.tilt_low_pass = SecondOrderLowPass(config.tilt.natural_frequency_radps,
                                             config.tilt.damping_ratio, period);
  return washout;
}

WashoutState WashoutStart(const Washout& washout) noexcept {
  WashoutState state;
  state.fade_phase = 1.0;
  state.held_cue.specific_force_V_mps2 = Eigen::Vector3d(0.0, 0.0, kStandardGravity_mps2);
  state.limiter = control::MotionLimiterStartAt(washout.config.limits, washout.config.limits.home);
  return state;
}

WashoutOutput WashoutStep(const Washout& washout, WashoutState& state, const VehicleCue& cue,
                          bool cue_fresh) noexcept {
  const WashoutConfig& config = washout.config;
  const double period = config.period_s;
  const double g = kStandardGravity_mps2;
  WashoutOutput out;
  out.cue_used = cue_fresh && IsFinite(cue);

  // Without a cue the translational and rotational channels keep the last cue they used
  // (a held input washes out through the high-passes, where a jump to neutral would be a
  // step: a jolt) while they fade; the tilt is fed a level vehicle and goes back to level.
  if (out.cue_used) {
    state.held_cue = cue;
  }
  const Eigen::Vector3d& force = state.held_cue.specific_force_V_mps2;
  const Eigen::Vector3d& rate = state.held_cue.angular_rate_V_radps;
  const Eigen::Vector3d tilt_force =
      out.cue_used ? cue.specific_force_V_mps2 : Eigen::Vector3d(0.0, 0.0, g);

  // Fully faded out (at start-up, or after a loss): the channels are restarted at rest on
  // this cycle's input, so a cue that returns mid-manoeuvre gives no onset of its own.
  const bool restart = state.fade_phase >= 1.0;
  // Engagement: the phase walks towards 0 with a cue and towards 1 without, in fade_time_s.
  const double phase_step = period / config.fade_time_s;
  state.fade_phase = std::clamp(state.fade_phase + (out.cue_used ? -phase_step : phase_step),
                                0.0, 1.0);
  const double engagement = 0.5 * (1.0 + std::cos(std::numbers::pi * state.fade_phase));
  out.engagement = engagement;

  // Translational channel.
  Eigen::Vector3d translation_m;
  for (std::size_t i = 0; i < 3; ++i) {
    const TranslationAxisConfig& axis = config.translation[i];
    TranslationAxisState& s = state.translation[i];
    const auto& sections = washout.translation_high_pass[i];
    const double gravity = i == 2 ? g : 0.0;
    const double limit = axis.input_limit_mps2;
    const double input = std::clamp(axis.gain * (force[static_cast<Eigen::Index>(i)] - gravity),
                                    -limit, limit);
    if (restart) {
      s = TranslationAxisState{};
      s.high_pass[0] = FilterRestingState(sections[0], input);
      s.high_pass[1] = FilterRestingState(sections[1], 0.0);
    }
    double a = FilterStep(sections[0], s.high_pass[0], input);
    a = FilterStep(sections[1], s.high_pass[1], a);
    const double v = s.velocity_mps + 0.5 * period * (a + s.acceleration_mps2);
    s.position_m += 0.5 * period * (v + s.velocity_mps);
    s.velocity_mps = v;
    s.acceleration_mps2 = a;
    translation_m[static_cast<Eigen::Index>(i)] = s.position_m;
  }

  // Tilt coordination: the tilt whose gravity component reads as the low-passed force.
  const TiltConfig& tilt = config.tilt;
  const double fx = FilterStep(washout.tilt_low_pass, state.tilt_low_pass[0],
                               std::clamp(tilt.gain * tilt_force.x(), -g, g));
  const double fy = FilterStep(washout.tilt_low_pass, state.tilt_low_pass[1],
                               std::clamp(tilt.gain * tilt_force.y(), -g, g));
  const double sin_max = std::sin(tilt.max_tilt_rad);
  const double pitch_target = -std::asin(std::clamp(fx / g, -sin_max, sin_max));
  const double roll_target =
      std::asin(std::clamp(fy / (g * std::cos(pitch_target)), -sin_max, sin_max));
  TrackTilt(roll_target, tilt.rate_limit_radps, tilt.acceleration_limit_radps2, period,
            state.tilt_rad[0], state.tilt_rate_radps[0]);
  TrackTilt(pitch_target, tilt.rate_limit_radps, tilt.acceleration_limit_radps2, period,
            state.tilt_rad[1], state.tilt_rate_radps[1]);
  out.tilt_rad = state.tilt_rad;

  // Rotational channel.
  Eigen::Vector3d rotation_rad;
  for (std::size_t i = 0; i < 3; ++i) {
    const RotationAxisConfig& axis = config.rotation[i];
    RotationAxisState& s = state.rotation[i];
    const double limit = axis.input_limit_radps;
    const auto& sections = washout.rotation_high_pass[i];
    const double input =
        std::clamp(axis.gain * rate[static_cast<Eigen::Index>(i)], -limit, limit);
    if (restart) {
      s = RotationAxisState{};
      s.high_pass[0] = FilterRestingState(sections[0], input);
      s.high_pass[1] = FilterRestingState(sections[1], 0.0);
    }
    double w = FilterStep(sections[0], s.high_pass[0], input);
    w = FilterStep(sections[1], s.high_pass[1], w);
    s.angle_rad += 0.5 * period * (w + s.rate_radps);
    s.rate_radps = w;
    rotation_rad[static_cast<Eigen::Index>(i)] = s.angle_rad;
  }

  out.request_offset.head<3>() = engagement * translation_m;
  out.request_offset.tail<3>() = engagement * rotation_rad;
  out.request_offset[3] += state.tilt_rad[0];
  out.request_offset[4] += state.tilt_rad[1];
  out.limiter = control::LimitMotion(config.limits, state.limiter,
                                     config.limits.home + out.request_offset);
  out.pose_AB = state.limiter.pose;
  return out;
}

}  // namespace teleop::cueing

#pragma once
/// @file
/// The classical washout of Reid and Nahon: vehicle motion (a VehicleCue, frame V) in, a
/// platform pose setpoint (pose of B in A, [x, y, z, roll, pitch, yaw]) out, always inside the
/// platform's motion limits (thesis Table 2: displacement, velocity, acceleration).
///
/// Channels, per cycle of the fixed period T:
/// - Translational (x, y, z): specific force minus gravity (f_V - (0, 0, g)), times a gain,
///   clamped to an input limit, high-pass filtered (second or third order), then integrated
///   twice (trapezoidal) into a translation. With a third-order high-pass a sustained
///   acceleration ends as zero translation (final value of s / (D2(s) (s + w_b)) * 1/s is 0);
///   a second-order one leaves a / w_n^2 behind.
/// - Tilt coordination (roll, pitch): the scaled specific force f_x, f_y low-pass filtered
///   (second order), turned into the platform tilt whose gravity component the driver feels
///   as that specific force, and tracked at no more than a tilt-rate limit (3 deg/s default,
///   below the rotation perception threshold) and a tilt-acceleration limit.
/// - Rotational (roll, pitch, yaw): the angular rate times a gain, clamped, high-pass filtered
///   (first or second order), integrated (trapezoidal) into an angle. With the second order a
///   sustained rate ends as zero angle and zero rate.
/// The sum (translation; tilt + rotation) is added to the home pose and passed through
/// control::LimitMotion, so the output never leaves the displacement, velocity and
/// acceleration limits, whatever the input (NaN, inf and huge values included).
///
/// Sign conventions, derived from R_AB = Rz(yaw) Ry(pitch) Rx(roll) and B's x forward, y left,
/// z up (the driver faces +x):
/// - Positive pitch turns B's x axis to (cos, 0, -sin): positive pitch is nose DOWN. At rest,
///   a platform pitched by theta and rolled by phi puts the specific force
///   f_B = R_AB^T (0, 0, g) = g (-sin theta, cos theta sin phi, cos theta cos phi) on the
///   driver. Hence a forward specific force f_x > 0 (accelerating: pushed back into the seat)
///   is tilt-coordinated by theta = -asin(f_x / g) < 0, nose UP; braking pitches nose down.
/// - Positive roll turns B's y axis (left) to (0, cos, sin): the left side rises. A specific
///   force to the left, f_y > 0 (turning left; the driver is pushed to the right), is
///   phi = asin(f_y / (g cos theta)) > 0: left side up, the driver leans to the right.
/// - Angular rates map to Euler-angle rates one to one (small-angle reading, as Table 2 and
///   control::LimitMotion do): the vehicle's nose-down pitch rate pitches the platform nose
///   down, its left yaw rate yaws the platform left.
/// The translational channel treats frame V as the platform frame B (small tilt angles; the
/// classical algorithm's rotation of the scaled force into A is neglected, an error of under
/// 1 - cos(25 deg) = 10 % at the tilt limit).
///
/// A cue that is not fresh (the caller says so: a stale or missing source) or not finite is
/// "no cue": the translational and rotational channels hold the last cue they used (so that
/// their high-passes wash it out smoothly; a jump to a neutral input would be a step, i.e. a
/// jolt) and are faded out by a raised-cosine engagement factor over `fade_time_s`; the tilt
/// is fed a level vehicle and returns to level at its own rate and acceleration limits. Once
/// fully faded, translation and rotation are exactly home, and the channels are restarted at
/// rest on each cycle's input, so a cue that returns mid-manoeuvre (or is already sustained
/// at start-up) gives no onset cue of its own; the channels then fade back in the same way.
/// The washout starts faded out.

#include <array>
#include <string>

#include <Eigen/Core>

#include "teleop/control/motion_limiter.hpp"
#include "teleop/core/units.hpp"
#include "teleop/cueing/filters.hpp"
#include "teleop/cueing/vehicle_cue.hpp"

namespace teleop::cueing {

/// One translational axis (x, y or z of B).
///
/// Default choices: gain 0.5 (half the vehicle's acceleration, a common classical-washout
/// scale for a small platform); a third order so that sustained accelerations end at home;
/// w_n = 2.5 rad/s, zeta = 1, w_b = 0.5 rad/s: a step of 1 m/s^2 (after the gain) peaks at
/// 0.096 m, so the input limit of 1.25 m/s^2 keeps a single step within Table 2's 0.125 m
/// (longer sequences are the limiter's job). Heave (z) gets an input limit of 3 m/s^2 in
/// WashoutConfig instead: its cues are short road knocks, which travel far less.
struct TranslationAxisConfig {
  double gain = 0.5;                     ///< on the specific force (dimensionless)
  double input_limit_mps2 = 1.25;        ///< clamp on |gain * (f - g)| before the high-pass
  int high_pass_order = 3;               ///< 2 or 3
  double natural_frequency_radps = 2.5;  ///< of the second-order section
  double damping_ratio = 1.0;
  double break_frequency_radps = 0.5;    ///< of the first-order section (order 3 only)
};

/// Tilt coordination (roll and pitch of B from f_y and f_x).
///
/// Default choices: gain 1 (a sustained acceleration is felt at its full size, up to
/// g sin(20 deg) = 3.4 m/s^2: the 20 deg cap leaves 5 deg of Table 2's 25 deg to the
/// rotational channel); a second-order low-pass at 5 rad/s, zeta 1 (it
/// only needs to keep the onset's high frequencies out, the rate limit does the rest);
/// 3 deg/s, the usual rotation perception threshold; 10 deg/s^2, well inside Table 2's
/// 60 deg/s^2 so that the limiter follows the tilt exactly.
struct TiltConfig {
  double gain = 1.0;                     ///< on the specific force (dimensionless)
  double natural_frequency_radps = 5.0;  ///< of the second-order low-pass
  double damping_ratio = 1.0;
  double rate_limit_radps = DegToRad(3.0);
  double acceleration_limit_radps2 = DegToRad(10.0);
  double max_tilt_rad = DegToRad(20.0);  ///< |roll|, |pitch| of the tilt alone
};

/// One rotational axis (roll, pitch or yaw of B).
///
/// Default choices: gain 1; second order (a sustained rate ends as zero angle: a step of
/// rate r gives r t e^{-t} with w_n = 1 rad/s, zeta = 1, peak r / e after 1 s); input limit
/// 1 rad/s (a 25 deg angle peak at most).
struct RotationAxisConfig {
  double gain = 1.0;                     ///< on the angular rate (dimensionless)
  double input_limit_radps = 1.0;        ///< clamp on |gain * omega| before the high-pass
  int high_pass_order = 2;               ///< 1 or 2
  double natural_frequency_radps = 1.0;  ///< corner of the first order, w_n of the second
  double damping_ratio = 1.0;            ///< second order only
};

/// Thesis Table 2 as a control::MotionLimiterConfig about `home` (m, rad): ±125 mm,
/// 300 mm/s in x, y, z; 0.3 g in x, y and 0.5 g in z; ±25 deg, 20 deg/s, 60 deg/s^2 in roll,
/// pitch, yaw. Real-time safe (but meant for configuration time).
[[nodiscard]] control::MotionLimiterConfig Table2MotionLimits(
    double period_s, const kinematics::PoseVector& home) noexcept;

/// The reference home pose [0, 0, 0.811586, 0, 0, 0] (m, rad): every leg at mid-stroke.
[[nodiscard]] kinematics::PoseVector ReferenceHomePose() noexcept;

struct WashoutConfig {
  double period_s = 0.001;  ///< the fixed cycle period T (s); equal to limits.period_s
  /// x, y, z of B; z with a larger input limit (see TranslationAxisConfig).
  std::array<TranslationAxisConfig, 3> translation{
      TranslationAxisConfig{}, TranslationAxisConfig{},
      TranslationAxisConfig{.input_limit_mps2 = 3.0}};
  TiltConfig tilt{};
  std::array<RotationAxisConfig, 3> rotation{};  ///< roll, pitch, yaw of B
  double fade_time_s = 2.0;  ///< fade out (no cue) and back in (cue again) of the channels
  /// The envelope and home of the output pose; default Table 2 about the reference home.
  control::MotionLimiterConfig limits = Table2MotionLimits(0.001, ReferenceHomePose());
};

/// An empty string when `config` is valid, else one sentence naming the first bad value:
/// period finite and > 0 and equal to limits.period_s; limits valid
/// (control::MotionLimiterConfigError); gains finite and >= 0; input limits, frequencies,
/// damping ratios, tilt limits and fade time finite and > 0; every filter frequency at most a
/// quarter of the sample rate (FrequencyFitsPeriod); orders 2 or 3 (translation), 1 or 2
/// (rotation); max tilt below 90 deg. Not real-time safe.
[[nodiscard]] std::string WashoutConfigError(const WashoutConfig& config);

/// The washout's constant part: the config and its discrete filters. Build with MakeWashout.
struct Washout {
  WashoutConfig config;
  std::array<std::array<FilterSection, 2>, 3> translation_high_pass{};  ///< cascades per axis
  std::array<std::array<FilterSection, 2>, 3> rotation_high_pass{};
  FilterSection tilt_low_pass{};
};

/// Designs the filters. Throws SetupError with WashoutConfigError's message when `config`
/// is invalid. Not real-time safe.
[[nodiscard]] Washout MakeWashout(const WashoutConfig& config);

struct TranslationAxisState {
  std::array<FilterSectionState, 2> high_pass{};
  double acceleration_mps2 = 0.0;  ///< high-passed, last cycle
  double velocity_mps = 0.0;
  double position_m = 0.0;
};

struct RotationAxisState {
  std::array<FilterSectionState, 2> high_pass{};
  double rate_radps = 0.0;  ///< high-passed, last cycle
  double angle_rad = 0.0;
};

struct WashoutState {
  std::array<TranslationAxisState, 3> translation{};
  std::array<RotationAxisState, 3> rotation{};
  std::array<FilterSectionState, 2> tilt_low_pass{};  ///< f_x, f_y
  Eigen::Vector2d tilt_rad = Eigen::Vector2d::Zero();          ///< roll, pitch
  Eigen::Vector2d tilt_rate_radps = Eigen::Vector2d::Zero();   ///< roll, pitch
  double fade_phase = 1.0;  ///< 0 engaged .. 1 faded out
  VehicleCue held_cue{};    ///< the last cue used (a level vehicle at rest before the first)
  control::MotionLimiterState limiter{};
};

/// A state at rest at home, faded out (the first cues fade in). Real-time safe.
[[nodiscard]] WashoutState WashoutStart(const Washout& washout) noexcept;

struct WashoutOutput {
  /// The limited setpoint (m, rad), absolute.
  kinematics::PoseVector pose_AB = kinematics::PoseVector::Zero();
  /// Before the limiter, about home.
  kinematics::PoseVector request_offset = kinematics::PoseVector::Zero();
  Eigen::Vector2d tilt_rad = Eigen::Vector2d::Zero();  ///< roll, pitch of the tilt alone
  double engagement = 0.0;   ///< 1 engaged, 0 faded out (raised cosine of the fade phase)
  bool cue_used = false;     ///< the cue was fresh and finite this cycle
  control::MotionLimiterStatus limiter{};
};

/// One cycle. `cue_fresh` false (stale or missing source) or a non-finite component of `cue`
/// means no cue (see the file comment). Preconditions: `washout` from MakeWashout, `state`
/// from WashoutStart with it, stepped once per period. Real-time safe: no allocation.
WashoutOutput WashoutStep(const Washout& washout, WashoutState& state, const VehicleCue& cue,
                          bool cue_fresh) noexcept;

}  // namespace teleop::cueing

#pragma once
/// @file
/// The hard bounds of the slave's safety-relevant settings: the one place that says how far
/// configuration may go. A value beyond its bound is refused at load (teleop::ConfigError
/// naming the file, the line and the key) and, for the supervisor's settings, by
/// SafetySupervisorConfigError(), the SafetySupervisor constructor's precondition. Each bound
/// says why it is where it is. Limits that a CAN command carries are read from the vehicle
/// protocol's table (its signals' [min, max]), never typed here again.
///
/// Not real-time safe (the look-ups into the protocol table are cheap, but these are meant for
/// configuration time).

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "teleop/core/config_reader.hpp"
#include "teleop/slave/safety_supervisor.hpp"

namespace teleop::slave::bounds {

// ---- times ----------------------------------------------------------------------------------

/// Longest time without a valid command before the supervisor stops the vehicle: at the
/// vehicle's top speed (about 5.5 m/s) the vehicle covers 2.75 m before its stop begins.
inline constexpr double kMaxLinkLossTimeout_s = 0.5;
/// Longest step-to-step gap that is not yet a stalled loop: after 0.5 s unsupervised at top
/// speed the vehicle has driven 2.75 m, as with the longest link-loss time. The loader
/// multiplies the setting by can.timeout_scale (1 on a vehicle), so the supervisor accepts
/// up to this times kMaxCanTimeoutScale.
inline constexpr double kMaxLoopStallTimeout_s = 0.5;
/// Oldest command the supervisor acts on: the same 0.5 s, for the same reason; a command
/// older than that describes a road the operator no longer sees.
inline constexpr double kMaxCommandAge_s = 0.5;
/// How far a command's stamp may lie ahead of the slave's clock. A larger tolerance lets a
/// command stamped in the future stay "fresh" for that much longer; clocks further apart
/// than this must be synchronised (chrony or PTP keep hosts within a millisecond).
inline constexpr double kMaxCommandLead_s = 0.1;
/// Least time from a range reading to the brake biting, used for the obstacle stopping
/// distance: the slowest range frame (ultrasonic, 50 ms cycle), one slave cycle (5 ms), the
/// brake command cycle (10 ms) and the cable taking up its slack (5 mm at 0.1 m/s: 50 ms)
/// add up to about 0.115 s; assuming less underestimates the stopping distance.
inline constexpr double kMinObstacleReactionTime_s = 0.1;
/// Longest time an actuator may fail to follow its setpoint before it is a fault: a brake or
/// steering that does not answer for 1 s at top speed has driven 5.5 m on a wrong belief.
inline constexpr double kMaxTrackingTime_s = 1.0;
/// Longest time after start during which a silent ECU is not yet a timeout: ECUs boot in well
/// under a second; a longer grace would let a vehicle with a dead brake ECU arm and drive.
inline constexpr double kMaxStartupGrace_s = 5.0;
/// Largest stretch of the protocol's timeouts: user-mode Linux, the slowest host the tests run
/// on, needs 20 (a 50 ms feedback timeout becomes 1 s); beyond it a silent ECU goes unnoticed
/// for more than twice the longest link-loss time.
inline constexpr double kMaxCanTimeoutScale = 20.0;
/// The actuator command frames' least spacing: at most their 10 ms cycle, or a fresh command
/// could wait longer than the refresh.
inline constexpr double kMaxCommandMinSpacing_s = 0.010;

// ---- decelerations --------------------------------------------------------------------------

/// What the thesis vehicle's cable-pulled drum brakes reach at full travel: 280 N m over the
/// 0.229 m rolling radius on 350 kg is 3.49 m/s^2 (3.64 with rolling resistance; vehicle.yaml).
/// A supervisor that assumes more underestimates its stopping distance.
inline constexpr double kMaxBrakeDeceleration_mps2 = 3.5;
/// The gentlest controlled stop: from top speed (5.5 m/s) within 15 m and 5.5 s. A link-loss
/// stop that is gentler than this is no stop.
inline constexpr double kMinControlledStopDeceleration_mps2 = 1.0;

// ---- distances, speeds, fractions -----------------------------------------------------------

/// The obstacle margin must cover the ultrasonic sensors' blind zone (a target inside 0.2 m
/// reads 0.2 m): planning to stop nearer than the sensors can see is planning to touch.
inline constexpr double kMinObstacleMargin_m = 0.2;
/// Highest speed that counts as standing still: standstill permits a reset of latched stops
/// and turns a deceleration demand into the hold; 0.1 m/s (0.36 km/h) is a creep that the
/// hold brake stops within a centimetre.
inline constexpr double kMaxStandstillSpeed_mps = 0.1;
/// Largest throttle of a safe first command: a pedal's rest position and noise, not a push.
inline constexpr double kMaxArmThrottleFraction = 0.05;
/// Least brake of a safe first command: a deliberate press, not a resting foot.
inline constexpr double kMinArmBrakeFraction = 0.1;
/// Least brake that holds the vehicle at standstill: on a 10 % grade the vehicle needs
/// 0.98 m/s^2 of the 3.49 that full braking gives, so 0.3 of full braking.
inline constexpr double kMinHoldBrakeFraction = 0.3;
/// Most counter or CRC errors in a row before a fault: at the feedback frames' 10 ms cycle
/// their 50 ms timeout fires after 5 missing frames, and a corrupted frame is no better than a
/// missing one.
inline constexpr long long kMaxConsecutiveE2eErrors = 5;
/// Largest brake tracking error tolerated: 0.02 m is 40 % of the cable's full travel, about
/// half of full braking force lost before it counts.
inline constexpr double kMaxBrakeTrackingError_m = 0.02;
/// Largest steering tracking error tolerated: 0.2 rad of road-wheel angle is a yaw rate error
/// of 0.7 rad/s at top speed on the 1.605 m wheelbase.
inline constexpr double kMaxSteeringTrackingError_rad = 0.2;

// ---- rates ------------------------------------------------------------------------------------

/// Fastest throttle opening (fraction per second): full throttle no sooner than in 0.5 s, so
/// that no step of the pedal, and no bad command, jerks the vehicle forward.
inline constexpr double kMaxThrottleRiseRate_per_s = 2.0;
/// Slowest throttle closing: a released pedal closes the throttle within 1 s. (Any stop of the
/// supervisor closes it at once.) The upper end is only a sanity bound.
inline constexpr double kMinThrottleFallRate_per_s = 1.0;
inline constexpr double kMaxThrottleFallRate_per_s = 1000.0;

// ---- PID gains --------------------------------------------------------------------------------

/// The gains' keys of one of the slave's PID loops (each with the unit the loop's error and
/// output give it) and their largest values, each > 0 (the lower bounds are zero, the
/// back-calculation gain's exclusive).
struct PidBounds {
  std::string_view kp_key;
  std::string_view ki_key;
  std::string_view kd_key;
  double kp_max;
  double ki_max;
  double kd_max;
  double derivative_filter_time_constant_max_s;
  double back_calculation_gain_max_per_s;
};
/// The cable and steering loops output a position in the unit of their error, with the
/// setpoint fed forward. A proportional correction of more than twice the error overshoots by
/// more than the error was and rings through the ECU's own position loop; an integral above
/// 50 /s integrates a quarter of the error per 5 ms cycle, and a back-calculation gain above
/// 100 /s unwinds half the excess per cycle: beyond these the 200 Hz loop oscillates. Keys:
/// kp dimensionless (output per unit of error), ki in 1/s, kd in s.
inline constexpr PidBounds kPositionPidBounds{"kp", "ki_per_s", "kd_s", 2.0, 50.0, 0.05, 0.5,
                                              100.0};
/// The deceleration loop turns m/s^2 of error into a brake fraction: 1 per m/s^2 already asks
/// for full braking at 1 m/s^2 of error (bang-bang on the brake beyond it). Keys: brake
/// fraction per m/s^2 of error (kp, s^2/m), per m/s^2 s (ki, s/m), per m/s^3 (kd, s^3/m).
inline constexpr PidBounds kDecelerationPidBounds{"kp_s2pm", "ki_spm", "kd_s3pm", 1.0, 20.0,
                                                  0.05, 0.5, 100.0};

// ---- the limits the CAN protocol carries (read from its table) -------------------------------

/// The SteeringCommand's largest road-wheel angle (rad).
[[nodiscard]] double MaxSteeringAngle_rad() noexcept;
/// The SteeringCommand's largest rate (rad/s).
[[nodiscard]] double MaxSteeringRate_radps() noexcept;
/// The BrakeCommand's largest cable position (m).
[[nodiscard]] double MaxBrakeStroke_m() noexcept;
/// The DriveCommand's largest speed limit (m/s).
[[nodiscard]] double MaxSpeedLimit_mps() noexcept;

// ---- the supervisor's settings ----------------------------------------------------------------

/// One setting of SafetySupervisorConfig: its key (the field's name in slave.yaml's
/// `supervisor` mapping) and its admissible range.
struct SupervisorSetting {
  std::string_view key;
  double SafetySupervisorConfig::*field;
  NumberRange range;
};

/// Every number of SafetySupervisorConfig with its bound, in the order of the file. The
/// loader reads each with its range; SafetySupervisorConfigError() checks the same ranges.
[[nodiscard]] std::span<const SupervisorSetting> SupervisorSettings();

/// The admissible range of max_consecutive_e2e_errors.
inline constexpr long long kMinConsecutiveE2eErrors = 1;

/// A setting that is wrong, and why.
struct SettingError {
  std::string key;
  std::string message;
};

/// The first wrong setting of `config`: a value outside its bound, or a broken rule
/// (FindSupervisorRuleError). std::nullopt when `config` is usable.
[[nodiscard]] std::optional<SettingError> FindSupervisorSettingError(
    const SafetySupervisorConfig& config);

/// The rules between settings that are each within their bounds: a controlled stop no harder
/// than what maximum braking is assumed to reach. The loader, which has checked each value's
/// bound as it read it, checks only these.
[[nodiscard]] std::optional<SettingError> FindSupervisorRuleError(
    const SafetySupervisorConfig& config);

}  // namespace teleop::slave::bounds

#pragma once
/// @file
/// A discrete PID controller with anti-windup (thesis section 4.4, Fig. 4.8), derivative on
/// the measurement through a first-order filter, output limits and bumpless enable.
///
/// The gains are a constant value type, the state lives outside (Drake's `const` systems):
/// one `PidGains` may serve six legs, each with its own `PidState`. Every per-cycle function
/// is pure, `noexcept`, allocation-free and real-time safe.
///
/// Control law, per cycle of length dt (s), with error e = setpoint - measurement:
///
///     u_raw = kp * e + I - kd * D + feed_forward      (D: filtered d(measurement)/dt)
///     u     = clamp(u_raw, output_min, output_max)
///
/// - Derivative on the measurement, not on the error, so a setpoint step gives no derivative
///   kick. D is the backward-Euler discretisation of D(s) = s / (Tf s + 1) applied to the
///   measurement: D_k = (Tf D_{k-1} + m_k - m_{k-1}) / (Tf + dt), stable for every dt > 0.
/// - The integral term I is kept in output units, so bumpless enable can set it directly and
///   limits on it are limits on the output.
/// - Anti-windup (selectable, so that a test can show what it buys):
///   - `kNone`: I += ki e dt always. The integral winds up while the output saturates and the
///     loop overshoots on recovery.
///   - `kClamping` (conditional integration): the integral is frozen during a cycle where the
///     output is saturated and the error would drive it further into the limit.
///   - `kBackCalculation` (Astrom & Hagglund): I += (ki e + Kt (u - u_raw)) dt, which bleeds
///     the integral back at rate Kt (1/s) while saturated. A common choice is Kt = 1/Tt with
///     Tt between sqrt(Ti Td) and Ti, where Ti = kp/ki and Td = kd/kp.

#include <cstdint>
#include <limits>
#include <string>

namespace teleop::control {

/// How the integral is kept from winding up while the output saturates.
enum class AntiWindup : std::uint8_t { kNone, kClamping, kBackCalculation };

/// PID gains and limits. Validate once with PidGainsError() (config loaders do).
/// The units of the output and the measurement are those of the loop (e.g. a leg loop maps
/// metres of leg error to a normalised drive command); gains convert between them.
struct PidGains {
  double kp = 0.0;  ///< output per unit error
  double ki = 0.0;  ///< output per unit error per second
  double kd = 0.0;  ///< output per unit measurement rate (unit s)
  /// Time constant Tf of the derivative's first-order filter (s). 0 leaves it unfiltered,
  /// which amplifies measurement noise by 1/dt; a few cycles is the usual choice.
  double derivative_filter_time_constant_s = 0.0;
  double output_min = -std::numeric_limits<double>::infinity();
  double output_max = std::numeric_limits<double>::infinity();
  AntiWindup anti_windup = AntiWindup::kBackCalculation;
  /// Kt of back-calculation (1/s); used only with AntiWindup::kBackCalculation. Keep
  /// Kt * dt well below 1: the bleed is integrated by forward Euler and over-corrects beyond.
  double back_calculation_gain_per_s = 0.0;
};

/// Why a configuration is not usable: an empty string when `gains` is valid, otherwise one
/// sentence naming the first bad field. Requires finite, non-negative kp, ki, kd and Tf;
/// output_min < output_max (either may be infinite, neither NaN); with back-calculation, a
/// finite Kt > 0. Not real-time safe (may allocate the message).
[[nodiscard]] std::string PidGainsError(const PidGains& gains);

/// The state of one controller. Start from a default-constructed state (disabled) and call
/// PidEnable() before the first PidUpdate().
struct PidState {
  double integral = 0.0;               ///< the integral term I, in output units
  double filtered_derivative = 0.0;    ///< D, measurement units per second
  double previous_measurement = 0.0;   ///< m_{k-1}
  double last_output = 0.0;            ///< u of the last accepted cycle (held on bad input)
  bool enabled = false;
};

/// What PidUpdate() did this cycle.
enum class PidStatus : std::uint8_t {
  kOk,              ///< normal cycle
  kDisabled,        ///< the state is not enabled: output 0, state untouched
  kRejectedInput,   ///< a non-finite input or dt <= 0: last output held, state untouched
};

struct PidOutput {
  double output = 0.0;     ///< always finite and within [output_min, output_max]
  bool saturated = false;  ///< the unclamped output was beyond a limit
  PidStatus status = PidStatus::kOk;
};

/// Enables a controller bumplessly: the integral is set so that, with the plant currently
/// held at `current_output`, the first PidUpdate() with the same setpoint, measurement and
/// feed-forward returns `current_output` (clamped to the limits). The derivative starts at
/// zero from `measurement`. Non-finite arguments are treated as zero, so the state stays
/// finite. Real-time safe.
void PidEnable(const PidGains& gains, PidState& state, double setpoint, double measurement,
               double current_output, double feed_forward = 0.0) noexcept;

/// Disables the controller; PidUpdate() then returns 0 with PidStatus::kDisabled until the
/// next PidEnable(). Real-time safe.
void PidDisable(PidState& state) noexcept;

/// One control cycle of length `dt_s` (s). Preconditions: `gains` passed PidGainsError().
/// A non-finite setpoint, measurement or feed-forward, or a dt that is not finite and
/// positive, is rejected: the last output is held (0 before any accepted cycle) and the
/// state is left as it was, so one bad sample neither kicks nor poisons the loop. The output
/// is never NaN. Real-time safe.
[[nodiscard]] PidOutput PidUpdate(const PidGains& gains, PidState& state, double setpoint,
                                  double measurement, double dt_s,
                                  double feed_forward = 0.0) noexcept;

}  // namespace teleop::control

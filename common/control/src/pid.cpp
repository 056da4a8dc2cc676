#include "teleop/control/pid.hpp"

#include <algorithm>
#include <cmath>

namespace teleop::control {
namespace {

bool IsFiniteNonNegative(double value) noexcept { return std::isfinite(value) && value >= 0.0; }

double FiniteOrZero(double value) noexcept { return std::isfinite(value) ? value : 0.0; }

}  // namespace

std::string PidGainsError(const PidGains& gains) {
  if (!IsFiniteNonNegative(gains.kp)) return "kp must be finite and >= 0";
  if (!IsFiniteNonNegative(gains.ki)) return "ki must be finite and >= 0";
  if (!IsFiniteNonNegative(gains.kd)) return "kd must be finite and >= 0";
  if (!IsFiniteNonNegative(gains.derivative_filter_time_constant_s)) {
    return "derivative_filter_time_constant_s must be finite and >= 0";
  }
  if (std::isnan(gains.output_min) || std::isnan(gains.output_max)) {
    return "output_min and output_max must not be NaN";
  }
  if (!(gains.output_min < gains.output_max)) return "output_min must be below output_max";
  // Infinite limits are allowed (no limit on that side), but not a pair such as
  // [+inf, +inf] or [-inf, -inf] that no finite output satisfies.
  if (gains.output_min == std::numeric_limits<double>::infinity() ||
      gains.output_max == -std::numeric_limits<double>::infinity()) {
    return "output limits must admit finite outputs";
  }
  switch (gains.anti_windup) {
    case AntiWindup::kNone:
    case AntiWindup::kClamping:
      break;
    case AntiWindup::kBackCalculation:
      if (!std::isfinite(gains.back_calculation_gain_per_s) ||
          gains.back_calculation_gain_per_s <= 0.0) {
        return "back_calculation_gain_per_s must be finite and > 0 with back-calculation";
      }
      break;
    default:
      return "anti_windup is not a known mode";
  }
  return {};
}

void PidEnable(const PidGains& gains, PidState& state, double setpoint, double measurement,
               double current_output, double feed_forward) noexcept {
  const double m = FiniteOrZero(measurement);
  const double e = FiniteOrZero(setpoint) - m;
  const double u = std::clamp(FiniteOrZero(current_output), gains.output_min, gains.output_max);
  // The derivative starts at zero, so the integral alone makes up what the proportional and
  // feed-forward terms do not.
  const double integral = u - gains.kp * e - FiniteOrZero(feed_forward);
  state.integral = std::isfinite(integral) ? integral : 0.0;
  state.filtered_derivative = 0.0;
  state.previous_measurement = m;
  state.last_output = u;
  state.enabled = true;
}

void PidDisable(PidState& state) noexcept {
  state.enabled = false;
  state.last_output = 0.0;
}

PidOutput PidUpdate(const PidGains& gains, PidState& state, double setpoint, double measurement,
                    double dt_s, double feed_forward) noexcept {
  if (!state.enabled) return PidOutput{0.0, false, PidStatus::kDisabled};
  if (!std::isfinite(setpoint) || !std::isfinite(measurement) || !std::isfinite(feed_forward) ||
      !std::isfinite(dt_s) || dt_s <= 0.0) {
    return PidOutput{state.last_output, false, PidStatus::kRejectedInput};
  }

  const double error = setpoint - measurement;
  const double tf = gains.derivative_filter_time_constant_s;
  const double derivative =
      (tf * state.filtered_derivative + (measurement - state.previous_measurement)) / (tf + dt_s);

  const double unclamped =
      gains.kp * error + state.integral - gains.kd * derivative + feed_forward;
  // Huge but finite inputs can overflow to +-inf or (inf - inf) NaN; never let that out.
  if (!std::isfinite(unclamped)) {
    return PidOutput{state.last_output, false, PidStatus::kRejectedInput};
  }
  const double output = std::clamp(unclamped, gains.output_min, gains.output_max);
  const bool saturated = output != unclamped;

  double integral = state.integral;
  switch (gains.anti_windup) {
    case AntiWindup::kNone:
      integral += gains.ki * error * dt_s;
      break;
    case AntiWindup::kClamping: {
      // Integrate unless that would push further into the active limit.
      const bool pushing_up = unclamped > gains.output_max && error > 0.0;
      const bool pushing_down = unclamped < gains.output_min && error < 0.0;
      if (!pushing_up && !pushing_down) integral += gains.ki * error * dt_s;
      break;
    }
    case AntiWindup::kBackCalculation:
      integral += (gains.ki * error + gains.back_calculation_gain_per_s * (output - unclamped)) *
                  dt_s;
      break;
  }
  if (!std::isfinite(integral)) integral = state.integral;

  state.integral = integral;
  state.filtered_derivative = derivative;
  state.previous_measurement = measurement;
  state.last_output = output;
  return PidOutput{output, saturated, PidStatus::kOk};
}

}  // namespace teleop::control

#include "teleop/control/motion_limiter.hpp"

#include <algorithm>
#include <cmath>

namespace teleop::control {
namespace {

bool IsFinitePositive(double value) noexcept { return std::isfinite(value) && value > 0.0; }

const char* const kAxisNames[kPoseAxisCount] = {"x", "y", "z", "roll", "pitch", "yaw"};

// Agreement within rounding of a pose component computed two ways.
bool SameWithinRounding(double a, double b) noexcept {
  return std::abs(a - b) <= 1.0e-12 * std::max(1.0, std::abs(b));
}

}  // namespace

std::string MotionLimiterConfigError(const MotionLimiterConfig& config) {
  if (!IsFinitePositive(config.period_s)) return "period_s must be finite and > 0";
  for (std::size_t i = 0; i < kPoseAxisCount; ++i) {
    const AxisLimits& axis = config.axes[i];
    const std::string name = kAxisNames[i];
    if (!IsFinitePositive(axis.displacement)) {
      return "axis " + name + ": displacement must be finite and > 0";
    }
    if (!IsFinitePositive(axis.velocity)) {
      return "axis " + name + ": velocity must be finite and > 0";
    }
    if (!IsFinitePositive(axis.acceleration)) {
      return "axis " + name + ": acceleration must be finite and > 0";
    }
    if (!std::isfinite(config.home[static_cast<Eigen::Index>(i)])) {
      return "axis " + name + ": home must be finite";
    }
  }
  return {};
}

double BrakingSpeed(double distance, double acceleration, double period_s) noexcept {
  if (!(distance > 0.0)) return 0.0;
  // With v = (n + f) a T (n whole, 0 <= f < 1), moving at v and then braking by a T per
  // period covers T (v + (v - aT) + ... + f aT) = h ((n + 1) f + n (n + 1) / 2), h = a T^2.
  // Invert that piecewise-linear, increasing function at `distance`.
  const double step_speed = acceleration * period_s;
  const double x = distance / (step_speed * period_s);
  double n = std::floor((std::sqrt(1.0 + 8.0 * x) - 1.0) / 2.0);
  // The square root may round either way; settle n as the largest whole n with
  // n (n + 1) / 2 <= x.
  while (n > 0.0 && n * (n + 1.0) / 2.0 > x) n -= 1.0;
  while ((n + 1.0) * (n + 2.0) / 2.0 <= x) n += 1.0;
  const double f = std::clamp((x - n * (n + 1.0) / 2.0) / (n + 1.0), 0.0, 1.0);
  return (n + f) * step_speed;
}

MotionLimiterState MotionLimiterStartAt(const MotionLimiterConfig& config,
                                        const kinematics::PoseVector& pose) noexcept {
  MotionLimiterState state;
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(kPoseAxisCount); ++i) {
    const double home = config.home[i];
    const double reach = config.axes[static_cast<std::size_t>(i)].displacement;
    const double p = std::isfinite(pose[i]) ? pose[i] : home;
    state.pose[i] = std::clamp(p, home - reach, home + reach);
  }
  state.velocity.setZero();
  state.last_request = state.pose;
  return state;
}

MotionLimiterStatus LimitMotion(const MotionLimiterConfig& config, MotionLimiterState& state,
                                const kinematics::PoseVector& request) noexcept {
  MotionLimiterStatus status;
  status.request_rejected = !request.allFinite();
  status.on_request = !status.request_rejected;
  const double period = config.period_s;

  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(kPoseAxisCount); ++i) {
    const AxisLimits& limits = config.axes[static_cast<std::size_t>(i)];
    const double low = config.home[i] - limits.displacement;
    const double high = config.home[i] + limits.displacement;
    const double p = state.pose[i];
    const double v_previous = state.velocity[i];
    const double speed_step = limits.acceleration * period;

    double target = p;
    double v_wanted = 0.0;  // a rejected request: brake to a stop and hold
    if (!status.request_rejected) {
      target = std::clamp(request[i], low, high);
      if (target != request[i]) status.request_clamped = true;
      // Follow the request: its own velocity as feed-forward, plus the speed that closes the
      // gap left from the previous cycle without overshooting it (braking curve on the gap,
      // in the frame moving with the request). On an exactly followed request the gap is
      // zero and the output moves with the request.
      const double request_velocity = (target - state.last_request[i]) / period;
      const double gap = state.last_request[i] - p;
      const double closing = BrakingSpeed(std::abs(gap), limits.acceleration, period);
      v_wanted = request_velocity + std::copysign(closing, gap);
    }

    double v = std::clamp(v_wanted, -limits.velocity, limits.velocity);
    v = std::clamp(v, v_previous - speed_step, v_previous + speed_step);
    // The displacement limits win: never faster towards a limit than the speed from which
    // braking at the acceleration limit still stops on it. Once inside these curves the
    // state stays inside with at most the acceleration limit (the curve one cycle later is
    // exactly one speed step lower), so this clamp never breaks the two above.
    v = std::min(v, BrakingSpeed(high - p, limits.acceleration, period));
    v = std::max(v, -BrakingSpeed(p - low, limits.acceleration, period));

    const double p_next = std::clamp(p + v * period, low, high);
    state.pose[i] = p_next;
    state.velocity[i] = v;
    state.last_request[i] = status.request_rejected ? p_next : target;
    if (status.request_rejected || !SameWithinRounding(p_next, target)) status.on_request = false;
  }
  return status;
}

}  // namespace teleop::control

#pragma once
/// @file
/// Motion limits on the platform's pose setpoint (thesis Table 2): per axis, a displacement
/// about the home pose, a velocity and an acceleration, so that no setpoint asks for more
/// than the platform can do.
///
/// The limiter is a discrete double integrator per axis, stepped at a fixed period T:
///
///     v_k = v_{k-1} + a_k T,   p_k = p_{k-1} + v_k T
///
/// so the finite differences of the output pose, (p_k - p_{k-1}) / T and
/// (v_k - v_{k-1}) / T, are exactly the limited velocity and acceleration. Each cycle the
/// velocity is chosen as the one that follows the request (its finite-difference velocity as
/// feed-forward plus a braking curve on the remaining error), then clamped to the velocity
/// limit, to the acceleration limit, and to the braking curves of both displacement limits.
/// The braking curve is the exact discrete counterpart of v = sqrt(2 a_max d): the largest
/// speed from which braking at a_max every cycle stops within distance d. Keeping the
/// velocity under it is what stops the axis at the displacement limit instead of running
/// past it, which a limiter that clamps only the acceleration would do.
///
/// Consequences, each tested: a request that itself stays within the limits is followed
/// exactly; a step arrives with a trapezoidal velocity profile and without overshoot; for
/// any request sequence, the output never leaves the displacement, velocity or acceleration
/// limits (up to rounding, ~1e-12 relative). A request faster than the limits is not followed
/// in shape: the output lags it and, like any rate limiter, need not stay centred on it (a
/// fast sine gives a triangle with whatever offset the start left); re-centring is the motion
/// cueing's washout, not the limiter's job.
///
/// Rotation axes are limited on the Euler angles (roll, pitch, yaw) and their rates, which
/// equal the angular velocity's components only near level; Table 2 is read that way.
/// Every per-cycle function is pure, `noexcept`, allocation-free and real-time safe.

#include <array>
#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "teleop/kinematics/hexapod.hpp"

namespace teleop::control {

/// Poses are kinematics::PoseVector: [x, y, z, roll, pitch, yaw] (m, m, m, rad, rad, rad).
inline constexpr std::size_t kPoseAxisCount = 6;

/// Limits of one pose axis, symmetric about home. Field names match the master's
/// platform-config envelope, which converts to this type.
struct AxisLimits {
  double displacement = 0.0;  ///< m or rad, either side of home
  double velocity = 0.0;      ///< m/s or rad/s
  double acceleration = 0.0;  ///< m/s^2 or rad/s^2
};

struct MotionLimiterConfig {
  std::array<AxisLimits, kPoseAxisCount> axes{};
  /// The centre of the displacement limits (m, rad), e.g. the platform's home pose.
  kinematics::PoseVector home = kinematics::PoseVector::Zero();
  /// The fixed cycle period T (s); the limiter must be stepped exactly once per period.
  double period_s = 0.0;
};

/// An empty string when `config` is valid, otherwise one sentence naming the first bad
/// value: every limit finite and > 0, home finite, period finite and > 0. Not real-time safe.
[[nodiscard]] std::string MotionLimiterConfigError(const MotionLimiterConfig& config);

/// The limiter's state: the last output pose and its velocity, and the last accepted request
/// (clamped into the envelope), whose difference gives the request's velocity.
struct MotionLimiterState {
  kinematics::PoseVector pose = kinematics::PoseVector::Zero();  ///< m, rad
  /// m/s, rad/s (Euler-angle rates).
  kinematics::PoseVector velocity = kinematics::PoseVector::Zero();
  kinematics::PoseVector last_request = kinematics::PoseVector::Zero();
};

/// A state at rest at `pose`, each axis clamped into the displacement limits (a measured pose
/// outside them is a fault the caller should have caught; clamping keeps the invariant that
/// the limiter's output is always inside). Non-finite components start at home. Real-time
/// safe.
[[nodiscard]] MotionLimiterState MotionLimiterStartAt(const MotionLimiterConfig& config,
                                                      const kinematics::PoseVector& pose) noexcept;

/// What one cycle did.
struct MotionLimiterStatus {
  /// The request had a non-finite component: every axis brakes to a stop at its acceleration
  /// limit and holds there until a finite request arrives.
  bool request_rejected = false;
  /// Some axis of the request lay outside its displacement limit and was clamped to it.
  bool request_clamped = false;
  /// The output equals the (clamped) request on every axis this cycle.
  bool on_request = false;
};

/// One cycle: moves `state` towards `request` (m, rad) within the limits; the limited pose
/// setpoint is `state.pose` afterwards. Preconditions: `config` passed
/// MotionLimiterConfigError() and `state` came from MotionLimiterStartAt() with the same
/// config (later cycles keep it inside the limits). Real-time safe.
MotionLimiterStatus LimitMotion(const MotionLimiterConfig& config, MotionLimiterState& state,
                                const kinematics::PoseVector& request) noexcept;

/// The braking curve: the largest speed v (>= 0) such that moving at v for one period and then
/// braking by `acceleration * period_s` every period covers at most `distance` (>= 0). About
/// sqrt(2 a d) - a T / 2 for d >> a T^2. Exposed for tests. Real-time safe.
[[nodiscard]] double BrakingSpeed(double distance, double acceleration, double period_s) noexcept;

}  // namespace teleop::control

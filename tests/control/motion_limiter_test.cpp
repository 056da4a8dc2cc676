#include "teleop/control/motion_limiter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace teleop::control {
namespace {

constexpr double kG_mps2 = 9.80665;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Tolerances for finite differences of the output (rounding of positions near 0.8 m,
// divided by T and T^2).
constexpr double kDisplacementTolerance = 1e-12;
constexpr double kVelocityTolerance = 1e-9;
constexpr double kAccelerationTolerance = 1e-6;

// The thesis' Table 2 envelope about the home pose, at the master's 1 kHz.
MotionLimiterConfig ThesisEnvelope(double period_s = 0.001) {
  MotionLimiterConfig config;
  config.axes[0] = {0.125, 0.3, 0.3 * kG_mps2};
  config.axes[1] = {0.125, 0.3, 0.3 * kG_mps2};
  config.axes[2] = {0.125, 0.3, 0.5 * kG_mps2};
  for (std::size_t i = 3; i < 6; ++i) config.axes[i] = {25.0 * kDeg, 20.0 * kDeg, 60.0 * kDeg};
  config.home << 0.0, 0.0, 0.811586, 0.0, 0.0, 0.0;
  config.period_s = period_s;
  return config;
}

// Checks one output against the limits, from the output poses alone.
class EnvelopeChecker {
 public:
  explicit EnvelopeChecker(const MotionLimiterConfig& config, const kinematics::PoseVector& start)
      : config_(config), previous_pose_(start) {}

  void Check(const kinematics::PoseVector& pose, int cycle) {
    const double period = config_.period_s;
    for (Eigen::Index i = 0; i < 6; ++i) {
      const AxisLimits& limits = config_.axes[static_cast<std::size_t>(i)];
      const double velocity = (pose[i] - previous_pose_[i]) / period;
      const double acceleration = (velocity - previous_velocity_[i]) / period;
      ASSERT_LE(std::abs(pose[i] - config_.home[i]), limits.displacement + kDisplacementTolerance)
          << "axis " << i << " cycle " << cycle;
      ASSERT_LE(std::abs(velocity), limits.velocity + kVelocityTolerance)
          << "axis " << i << " cycle " << cycle;
      ASSERT_LE(std::abs(acceleration), limits.acceleration + kAccelerationTolerance)
          << "axis " << i << " cycle " << cycle;
      previous_velocity_[i] = velocity;
    }
    previous_pose_ = pose;
  }

 private:
  MotionLimiterConfig config_;
  kinematics::PoseVector previous_pose_;
  kinematics::PoseVector previous_velocity_ = kinematics::PoseVector::Zero();
};

TEST(MotionLimiter, ThesisEnvelopeIsValid) {
  EXPECT_EQ(MotionLimiterConfigError(ThesisEnvelope()), "");
}

TEST(MotionLimiter, ConfigErrorNamesTheBadValue) {
  MotionLimiterConfig config = ThesisEnvelope();
  config.axes[4].velocity = 0.0;
  EXPECT_NE(MotionLimiterConfigError(config).find("pitch"), std::string::npos);
  config = ThesisEnvelope();
  config.axes[0].acceleration = kNaN;
  EXPECT_NE(MotionLimiterConfigError(config).find("x: acceleration"), std::string::npos);
  config = ThesisEnvelope();
  config.period_s = -1.0;
  EXPECT_NE(MotionLimiterConfigError(config).find("period_s"), std::string::npos);
  config = ThesisEnvelope();
  config.home[2] = kNaN;
  EXPECT_NE(MotionLimiterConfigError(config).find("home"), std::string::npos);
}

TEST(MotionLimiter, BrakingSpeedIsTheDiscreteStoppingCurve) {
  const double a = 2.94;
  const double period = 0.001;
  // Braking by a T per cycle from BrakingSpeed(d), starting with one cycle at that speed,
  // covers d exactly (it is the largest such speed), and about sqrt(2 a d) for large d.
  for (double d : {0.0, 1e-9, 2.94e-6, 1e-4, 0.01, 0.125, 0.25}) {
    const double v0 = BrakingSpeed(d, a, period);
    double covered = 0.0;
    for (double v = v0; v > 0.0; v -= a * period) covered += v * period;
    EXPECT_NEAR(covered, d, 1e-12 + 1e-12 * d) << d;
    if (d > 0.01) {
      EXPECT_NEAR(v0, std::sqrt(2.0 * a * d), a * period) << d;
    }
  }
  EXPECT_EQ(BrakingSpeed(-1.0, a, period), 0.0);
}

TEST(MotionLimiter, SlowReachableRequestIsFollowedExactly) {
  const MotionLimiterConfig config = ThesisEnvelope();
  MotionLimiterState state = MotionLimiterStartAt(config, config.home);
  // Within every limit: 60 mm and 10 deg amplitudes at 0.3 Hz (at most 0.11 m/s, 0.21 m/s^2,
  // 19 deg/s and 36 deg/s^2), each starting at rest.
  const double w = 2.0 * std::numbers::pi * 0.3;
  kinematics::PoseVector amplitude;
  amplitude << 0.06, -0.06, 0.06, 10.0 * kDeg, -10.0 * kDeg, 10.0 * kDeg;
  for (int k = 1; k <= 10000; ++k) {
    const double t = k * config.period_s;
    const kinematics::PoseVector request = config.home + amplitude * (1.0 - std::cos(w * t)) / 2.0;
    const MotionLimiterStatus status = LimitMotion(config, state, request);
    ASSERT_TRUE(status.on_request) << "cycle " << k;
    ASSERT_FALSE(status.request_clamped);
    ASSERT_LE((state.pose - request).cwiseAbs().maxCoeff(), 1e-12) << "cycle " << k;
  }
}

TEST(MotionLimiter, StepArrivesWithTrapezoidalProfileAndNoOvershoot) {
  const MotionLimiterConfig config = ThesisEnvelope();
  MotionLimiterState state = MotionLimiterStartAt(config, config.home);
  kinematics::PoseVector request = config.home;
  request[0] += 0.1;
  const double a = config.axes[0].acceleration;
  const double v_max = config.axes[0].velocity;
  EnvelopeChecker checker(config, state.pose);
  int arrival = -1;
  double peak_speed = 0.0;
  int cruise_cycles = 0;
  for (int k = 1; k <= 2000; ++k) {
    const MotionLimiterStatus status = LimitMotion(config, state, request);
    checker.Check(state.pose, k);
    ASSERT_LE(state.pose[0], request[0] + 1e-12) << "overshoot at cycle " << k;
    peak_speed = std::max(peak_speed, state.velocity[0]);
    if (state.velocity[0] == v_max) ++cruise_cycles;
    if (status.on_request && arrival < 0) arrival = k;
    if (arrival > 0 && k > arrival) {
      ASSERT_TRUE(status.on_request) << "left the target at cycle " << k;
      ASSERT_NEAR(state.velocity[0], 0.0, kVelocityTolerance);
    }
    // The other axes never move.
    ASSERT_EQ(state.pose.tail<5>(), config.home.tail<5>());
  }
  ASSERT_GT(arrival, 0) << "never arrived";
  EXPECT_EQ(peak_speed, v_max);
  EXPECT_GT(cruise_cycles, 200);
  // The ideal trapezoid takes d / v + v / a; the discrete one within a few cycles of it.
  const double ideal_s = 0.1 / v_max + v_max / a;
  EXPECT_NEAR(arrival * config.period_s, ideal_s, 0.005);
}

TEST(MotionLimiter, RequestBeyondTheLimitStopsOnTheLimitWithoutRunningPast) {
  const MotionLimiterConfig config = ThesisEnvelope();
  for (Eigen::Index axis = 0; axis < 6; ++axis) {
    MotionLimiterState state = MotionLimiterStartAt(config, config.home);
    const double limit = config.home[axis] + config.axes[static_cast<std::size_t>(axis)].displacement;
    kinematics::PoseVector request = config.home;
    request[axis] += 10.0;  // far outside
    EnvelopeChecker checker(config, state.pose);
    bool clamped = false;
    for (int k = 1; k <= 5000; ++k) {
      clamped = LimitMotion(config, state, request).request_clamped;
      checker.Check(state.pose, k);
      ASSERT_LE(state.pose[axis], limit + kDisplacementTolerance);
    }
    EXPECT_TRUE(clamped);
    EXPECT_NEAR(state.pose[axis], limit, 1e-12) << axis;
    EXPECT_NEAR(state.velocity[axis], 0.0, kVelocityTolerance);
  }
}

TEST(MotionLimiter, SineBeyondTheEnvelopeBrakesAheadOfEachLimit) {
  // A 0.4 m, 0.25 Hz sine on z: over three times the displacement and twice the velocity
  // limit, slow enough that the output can cross the whole stroke in each half period. It has
  // to turn round at each limit, which it can only do by braking before it.
  const MotionLimiterConfig config = ThesisEnvelope();
  MotionLimiterState state = MotionLimiterStartAt(config, config.home);
  EnvelopeChecker checker(config, state.pose);
  const double high = config.home[2] + config.axes[2].displacement;
  const double low = config.home[2] - config.axes[2].displacement;
  double highest = config.home[2];
  double lowest = config.home[2];
  for (int k = 1; k <= 10000; ++k) {
    kinematics::PoseVector request = config.home;
    request[2] += 0.4 * std::sin(2.0 * std::numbers::pi * 0.25 * k * config.period_s);
    (void)LimitMotion(config, state, request);
    checker.Check(state.pose, k);
    ASSERT_FALSE(testing::Test::HasFatalFailure());
    highest = std::max(highest, state.pose[2]);
    lowest = std::min(lowest, state.pose[2]);
  }
  // It uses the envelope (comes within 2 mm of each limit) without leaving it.
  EXPECT_LE(highest, high + kDisplacementTolerance);
  EXPECT_GE(lowest, low - kDisplacementTolerance);
  EXPECT_GT(highest, high - 0.002);
  EXPECT_LT(lowest, low + 0.002);
}

TEST(MotionLimiter, RandomRequestsNeverLeaveTheEnvelope) {
  const MotionLimiterConfig config = ThesisEnvelope();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> kind_of(0, 4);
  for (int run = 0; run < 20; ++run) {
    MotionLimiterState state = MotionLimiterStartAt(config, config.home);
    EnvelopeChecker checker(config, state.pose);
    kinematics::PoseVector step_target = config.home;
    kinematics::PoseVector amplitude;
    kinematics::PoseVector frequency_hz;
    for (Eigen::Index i = 0; i < 6; ++i) {
      const double reach = config.axes[static_cast<std::size_t>(i)].displacement;
      amplitude[i] = 2.0 * reach * unit(rng);  // up to twice the envelope
      frequency_hz[i] = 0.1 + 3.0 * std::abs(unit(rng));
    }
    int kind = kind_of(rng);
    for (int k = 1; k <= 5000; ++k) {
      if (k % 500 == 0) kind = kind_of(rng);
      const double t = k * config.period_s;
      kinematics::PoseVector request = config.home;
      for (Eigen::Index i = 0; i < 6; ++i) {
        const double reach = config.axes[static_cast<std::size_t>(i)].displacement;
        switch (kind) {
          case 0:  // steps to new random targets, some outside
            if (k % 137 == 0) step_target[i] = config.home[i] + 1.5 * reach * unit(rng);
            request[i] = step_target[i];
            break;
          case 1:  // white noise across more than the envelope
            request[i] = config.home[i] + 1.5 * reach * unit(rng);
            break;
          case 2:  // sines beyond the envelope and its rates
            request[i] = config.home[i] + amplitude[i] * std::sin(2.0 * std::numbers::pi *
                                                                  frequency_hz[i] * t);
            break;
          case 3:  // a sine plus noise
            request[i] = config.home[i] + amplitude[i] * std::sin(2.0 * std::numbers::pi * t) +
                         0.1 * reach * unit(rng);
            break;
          default:  // bursts of non-finite samples among steps
            request[i] = (k % 50 < 5) ? kNaN : step_target[i];
            break;
        }
      }
      (void)LimitMotion(config, state, request);
      checker.Check(state.pose, k);
      if (testing::Test::HasFatalFailure()) {
        FAIL() << "run " << run << " kind " << kind;
      }
    }
  }
}

TEST(MotionLimiter, NonFiniteRequestBrakesToAStopAndHolds) {
  const MotionLimiterConfig config = ThesisEnvelope();
  MotionLimiterState state = MotionLimiterStartAt(config, config.home);
  kinematics::PoseVector request = config.home;
  request[1] = 0.1;
  for (int k = 0; k < 150; ++k) (void)LimitMotion(config, state, request);
  ASSERT_GT(state.velocity[1], 0.2);  // moving fast
  kinematics::PoseVector bad = request;
  bad[4] = kNaN;
  double previous_y = state.pose[1];
  double previous_speed = state.velocity[1];
  for (int k = 1; k <= 400; ++k) {
    const MotionLimiterStatus status = LimitMotion(config, state, bad);
    EXPECT_TRUE(status.request_rejected);
    EXPECT_FALSE(status.on_request);
    // Speed only falls, by at most the acceleration limit.
    const double speed = (state.pose[1] - previous_y) / config.period_s;
    ASSERT_LE(speed, previous_speed + kVelocityTolerance);
    ASSERT_GE(speed, previous_speed - config.axes[1].acceleration * config.period_s -
                         kVelocityTolerance);
    ASSERT_GE(speed, 0.0);
    previous_y = state.pose[1];
    previous_speed = speed;
  }
  EXPECT_EQ(state.velocity[1], 0.0);
  const kinematics::PoseVector held = state.pose;
  (void)LimitMotion(config, state, bad);
  EXPECT_EQ(state.pose, held);
  // A finite request afterwards is followed again.
  for (int k = 0; k < 2000; ++k) (void)LimitMotion(config, state, request);
  EXPECT_NEAR(state.pose[1], 0.1, 1e-12);
}

TEST(MotionLimiter, StartClampsIntoTheEnvelopeAndReplacesNonFinite) {
  const MotionLimiterConfig config = ThesisEnvelope();
  kinematics::PoseVector pose = config.home;
  pose[0] = 1.0;
  pose[3] = kNaN;
  const MotionLimiterState state = MotionLimiterStartAt(config, pose);
  EXPECT_EQ(state.pose[0], config.home[0] + config.axes[0].displacement);
  EXPECT_EQ(state.pose[3], config.home[3]);
  EXPECT_EQ(state.velocity, kinematics::PoseVector::Zero());
}

TEST(MotionLimiter, WorksAtOtherPeriods) {
  // The slave's 200 Hz and a coarse 50 Hz: the same guarantees.
  for (double period : {0.005, 0.02}) {
    const MotionLimiterConfig config = ThesisEnvelope(period);
    MotionLimiterState state = MotionLimiterStartAt(config, config.home);
    EnvelopeChecker checker(config, state.pose);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> unit(-1.5, 1.5);
    kinematics::PoseVector target = config.home;
    for (int k = 1; k <= 3000; ++k) {
      if (k % 97 == 0) {
        for (Eigen::Index i = 0; i < 6; ++i) {
          target[i] = config.home[i] + config.axes[static_cast<std::size_t>(i)].displacement *
                                           unit(rng);
        }
      }
      (void)LimitMotion(config, state, target);
      checker.Check(state.pose, k);
      ASSERT_FALSE(testing::Test::HasFatalFailure()) << "period " << period;
    }
  }
}

}  // namespace
}  // namespace teleop::control

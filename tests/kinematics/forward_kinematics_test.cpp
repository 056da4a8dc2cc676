#include "teleop/kinematics/forward_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "teleop/kinematics/inverse_kinematics.hpp"
#include "thesis_platform.hpp"

namespace teleop::kinematics {
namespace {

using testing::Thesis;

constexpr int kRoundTrips = 10000;

struct PoseError {
  double position_m = 0.0;
  double angle_rad = 0.0;
};

PoseError ErrorBetween(const PoseVector& a, const PoseVector& b) {
  return {(a.head<3>() - b.head<3>()).cwiseAbs().maxCoeff(),
          (a.tail<3>() - b.tail<3>()).cwiseAbs().maxCoeff()};
}

// IK then FK over seeded random Table 2 poses that `hexapod` can reach, each FK warm-started
// from a guess 5 mm and 1 deg per axis away (several cycles of the 1 kHz loop at Table 2
// speeds).
void ExpectRoundTrips(const Hexapod& hexapod, const std::string& name) {
  const PoseVector& home = Thesis().home;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int solved = 0;
  int unreachable = 0;
  int worst_iterations = 0;
  PoseError worst;
  while (solved < kRoundTrips) {
    const PoseVector X_AB = testing::RandomTable2Pose(rng, home);
    LegSolution legs;
    SolveInverseKinematics(hexapod, X_AB, legs);
    if (!legs.reachable) {
      ++unreachable;
      continue;
    }
    PoseVector guess = X_AB;
    for (int axis = 0; axis < 6; ++axis) {
      guess[axis] += unit(rng) * (axis < 3 ? 0.005 : testing::kDeg);
    }
    const FkResult fk = SolveForwardKinematics(hexapod, legs.lengths_m, guess);
    ASSERT_TRUE(fk.converged()) << ToString(fk.status) << " at " << X_AB.transpose();
    const PoseError error = ErrorBetween(fk.pose, X_AB);
    ASSERT_LT(error.position_m, 1e-9) << X_AB.transpose();
    ASSERT_LT(error.angle_rad, 1e-9) << X_AB.transpose();
    ASSERT_LT(fk.residual_m2, FkOptions{}.residual_tolerance_m2);
    worst.position_m = std::max(worst.position_m, error.position_m);
    worst.angle_rad = std::max(worst.angle_rad, error.angle_rad);
    worst_iterations = std::max(worst_iterations, fk.iterations);
    ++solved;
  }
  std::cout << name << ": " << solved << " round trips, " << unreachable
            << " unreachable poses redrawn, worst error " << worst.position_m << " m "
            << worst.angle_rad << " rad, worst iterations " << worst_iterations << "\n";
  ::testing::Test::RecordProperty(name + "_unreachable_redrawn", unreachable);
  ::testing::Test::RecordProperty(name + "_worst_iterations", worst_iterations);
  // Quadratic convergence from a near guess takes a handful of steps; a wrong derivative in
  // the Newton matrix would make it linear and blow this.
  EXPECT_LE(worst_iterations, 5);
}

TEST(ForwardKinematics, RoundTripsTheActuatorLegsOverTable2) {
  ExpectRoundTrips(Thesis().actuators, "actuators");
}

TEST(ForwardKinematics, RoundTripsThePotentiometersOverTable2) {
  ExpectRoundTrips(Thesis().potentiometers, "potentiometers");
}

TEST(ForwardKinematics, AtTheSolutionItStopsAtOnce) {
  const auto& config = Thesis();
  const FkResult fk = SolveForwardKinematics(
      config.actuators, LegLengthsAt(config.actuators, config.home), config.home);
  EXPECT_EQ(fk.status, FkStatus::kConverged);
  EXPECT_EQ(fk.iterations, 0);
  EXPECT_EQ(fk.pose, config.home);
}

TEST(ForwardKinematics, ConvergesFromHomeForEveryReachableTable2Pose) {
  const auto& config = Thesis();
  const Hexapod& hexapod = config.actuators;
  std::mt19937_64 rng(1234);
  int solved = 0;
  int unreachable = 0;
  int worst_iterations = 0;
  PoseVector worst_pose = config.home;
  auto solve = [&](const PoseVector& X_AB) {
    LegSolution legs;
    SolveInverseKinematics(hexapod, X_AB, legs);
    if (!legs.reachable) {
      ++unreachable;
      return;
    }
    const FkResult fk = SolveForwardKinematics(hexapod, legs.lengths_m, config.home);
    ASSERT_TRUE(fk.converged()) << ToString(fk.status) << " at " << X_AB.transpose();
    const PoseError error = ErrorBetween(fk.pose, X_AB);
    ASSERT_LT(error.position_m, 1e-9) << X_AB.transpose();
    ASSERT_LT(error.angle_rad, 1e-9) << X_AB.transpose();
    if (fk.iterations > worst_iterations) {
      worst_iterations = fk.iterations;
      worst_pose = X_AB;
    }
    ++solved;
  };
  int extremes_solved = 0;
  for (const PoseVector& X_AB : testing::Table2ExtremePoses(config.home)) {
    solve(X_AB);
    extremes_solved = solved;
  }
  // The 12 single-axis extremes are inside the workspace (see the workspace test); most of
  // the 64 corners are not.
  EXPECT_GE(extremes_solved, 12);
  while (solved < extremes_solved + kRoundTrips) {
    solve(testing::RandomTable2Pose(rng, config.home));
    if (HasFatalFailure()) {
      return;
    }
  }
  std::cout << "FK from home: " << solved << " poses (" << extremes_solved
            << " extremes and corners), " << unreachable
            << " unreachable skipped, worst iterations " << worst_iterations << " at "
            << worst_pose.transpose() << "\n";
  RecordProperty("worst_iterations_from_home", worst_iterations);
  RecordProperty("unreachable_skipped", unreachable);
  EXPECT_LE(worst_iterations, FkOptions{}.max_iterations);
}

TEST(ForwardKinematics, ConvergesFromHomeForThePotentiometersToo) {
  const auto& config = Thesis();
  const Hexapod& hexapod = config.potentiometers;
  std::mt19937_64 rng(99);
  int solved = 0;
  int worst_iterations = 0;
  while (solved < 2000) {
    const PoseVector X_AB = testing::RandomTable2Pose(rng, config.home);
    LegSolution legs;
    SolveInverseKinematics(hexapod, X_AB, legs);
    if (!legs.reachable) {
      continue;
    }
    const FkResult fk = SolveForwardKinematics(hexapod, legs.lengths_m, config.home);
    ASSERT_TRUE(fk.converged()) << ToString(fk.status) << " at " << X_AB.transpose();
    ASSERT_LT(ErrorBetween(fk.pose, X_AB).position_m, 1e-9);
    ASSERT_LT(ErrorBetween(fk.pose, X_AB).angle_rad, 1e-9);
    worst_iterations = std::max(worst_iterations, fk.iterations);
    ++solved;
  }
  RecordProperty("worst_iterations_from_home", worst_iterations);
  std::cout << "potentiometers from home: worst iterations " << worst_iterations << "\n";
}

TEST(ForwardKinematics, ReportsTheIterationLimit) {
  const auto& config = Thesis();
  PoseVector X_AB = config.home;
  X_AB << 0.1, -0.1, config.home[2] + 0.05, 0.2, -0.2, 0.3;
  FkOptions options;
  options.max_iterations = 1;
  const FkResult fk = SolveForwardKinematics(config.actuators,
                                             LegLengthsAt(config.actuators, X_AB), config.home,
                                             options);
  EXPECT_EQ(fk.status, FkStatus::kIterationLimit);
  EXPECT_FALSE(fk.converged());
  EXPECT_EQ(fk.iterations, 1);
  EXPECT_TRUE(fk.pose.allFinite());
  EXPECT_GT(fk.residual_m2, options.residual_tolerance_m2);
}

// A motion at the Table 2 speeds sampled at 1 kHz, every axis a sine whose peak speed is the
// Table 2 velocity (300 mm/s, 20 deg/s), the axes out of phase.
PoseVector Table2MotionAt(const PoseVector& home, int sample) {
  const double t = sample * 0.001;
  PoseVector X_AB = home;
  for (int axis = 0; axis < 6; ++axis) {
    X_AB[axis] += (axis < 3 ? 0.05 : 10 * testing::kDeg) *
                  std::sin((axis < 3 ? 6.0 : 2.0) * t + 0.7 * axis);
  }
  return X_AB;
}

// Along the motion, the extrapolated start converges in one Newton step on (nearly) every
// sample, where the last pose needs two, to the same accuracy.
TEST(ForwardKinematicsTracker, ConvergesInOneStepAlongATable2Motion) {
  const auto& config = Thesis();
  ForwardKinematicsTracker tracker{Table2MotionAt(config.home, 0)};
  int one_step = 0;
  int last_pose_iterations = 0;
  int tracked_iterations = 0;
  PoseError worst;
  constexpr int kSamples = 3000;
  for (int k = 1; k <= kSamples; ++k) {
    const PoseVector truth = Table2MotionAt(config.home, k);
    const LegLengths lengths = LegLengthsAt(config.actuators, truth);
    const FkResult plain =
        SolveForwardKinematics(config.actuators, lengths, Table2MotionAt(config.home, k - 1));
    const FkResult tracked = tracker.Solve(config.actuators, lengths);
    ASSERT_TRUE(tracked.converged()) << "sample " << k << ": " << ToString(tracked.status);
    ASSERT_TRUE(plain.converged());
    one_step += tracked.iterations == 1 ? 1 : 0;
    last_pose_iterations += plain.iterations;
    tracked_iterations += tracked.iterations;
    const PoseError error = ErrorBetween(tracked.pose, truth);
    worst.position_m = std::max(worst.position_m, error.position_m);
    worst.angle_rad = std::max(worst.angle_rad, error.angle_rad);
    EXPECT_EQ(tracker.last_pose(), tracked.pose);
  }
  std::cout << "one-step solves: " << one_step << " of " << kSamples << "; Newton steps "
            << tracked_iterations << " tracked, " << last_pose_iterations
            << " from the last pose; worst error " << worst.position_m * 1e9 << " nm, "
            << worst.angle_rad * 1e9 << " nrad\n";
  EXPECT_GE(one_step, kSamples * 95 / 100);
  EXPECT_LT(tracked_iterations, last_pose_iterations);
  EXPECT_LT(worst.position_m, 1e-9);
  EXPECT_LT(worst.angle_rad, 1e-9);
}

// A reading that jumps (the legs put elsewhere between two samples) still converges: from the
// last pose when the extrapolated start fails. A failure keeps the last pose, and lengths
// that no start can solve fail with the solver's own reason.
TEST(ForwardKinematicsTracker, AJumpOrAFailureFallsBackToTheLastPose) {
  const auto& config = Thesis();
  ForwardKinematicsTracker tracker{config.home};
  for (int k = 1; k <= 3; ++k) {
    ASSERT_TRUE(tracker.Solve(config.actuators,
                              LegLengthsAt(config.actuators, Table2MotionAt(config.home, k)))
                    .converged());
  }
  PoseVector far = config.home;
  far << 0.08, -0.08, config.home[2] - 0.05, 0.15, -0.15, 0.2;
  const FkResult jumped = tracker.Solve(config.actuators, LegLengthsAt(config.actuators, far));
  ASSERT_TRUE(jumped.converged()) << ToString(jumped.status);
  EXPECT_LT(ErrorBetween(jumped.pose, far).position_m, 1e-9);

  LegLengths invalid = LegLengthsAt(config.actuators, far);
  invalid[2] = std::nan("");
  const FkResult failed = tracker.Solve(config.actuators, invalid);
  EXPECT_EQ(failed.status, FkStatus::kInvalidInput);
  EXPECT_EQ(tracker.last_pose(), jumped.pose);
  LegLengths too_long = LegLengthsAt(config.actuators, far);
  too_long[0] = config.actuators.max_length_m + 0.01;
  EXPECT_EQ(tracker.Solve(config.actuators, too_long).status, FkStatus::kLengthOutOfRange);
  EXPECT_EQ(tracker.last_pose(), jumped.pose);
  // After a failure the next solve starts from the last pose (no velocity from the gap).
  const FkResult again = tracker.Solve(config.actuators, LegLengthsAt(config.actuators, far));
  EXPECT_TRUE(again.converged());
  EXPECT_EQ(again.iterations, 0);  // already there: the residual test passes at once
}

TEST(ForwardKinematics, StatusNamesAreDistinct) {
  const FkStatus statuses[] = {FkStatus::kConverged,           FkStatus::kIterationLimit,
                               FkStatus::kSingularJacobian,    FkStatus::kInconsistentLengths,
                               FkStatus::kLengthOutOfRange,    FkStatus::kInvalidInput};
  for (const FkStatus a : statuses) {
    EXPECT_FALSE(ToString(a).empty());
    for (const FkStatus b : statuses) {
      EXPECT_EQ(a == b, ToString(a) == ToString(b));
    }
  }
  EXPECT_EQ(ToString(FkStatus::kConverged), "converged");
}

}  // namespace
}  // namespace teleop::kinematics

// Forward kinematics on lengths that no pose has, or that are not lengths at all: it must say
// so with the right status, and never hand back NaN or a pose it did not solve.

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "teleop/kinematics/forward_kinematics.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"
#include "thesis_platform.hpp"

namespace teleop::kinematics {
namespace {

using testing::Thesis;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void ExpectFailedCleanly(const FkResult& fk, FkStatus expected) {
  EXPECT_EQ(fk.status, expected) << ToString(fk.status);
  EXPECT_FALSE(fk.converged());
  EXPECT_TRUE(fk.pose.allFinite()) << fk.pose.transpose();
  EXPECT_FALSE(std::isnan(fk.residual_m2));
}

// The thesis geometry with a stroke so long that the range check lets anything through, so
// that only the geometry can rule a leg set out.
Hexapod LongStrokeActuators() {
  Hexapod hexapod = Thesis().actuators;
  hexapod.min_length_m = 0.05;
  hexapod.max_length_m = 5.0;
  return hexapod;
}

LegLengths HomeLengths() {
  return LegLengthsAt(Thesis().actuators, Thesis().home);
}

TEST(ForwardKinematicsFailure, NonFiniteZeroOrNegativeLengthsAreInvalidInput) {
  const auto& config = Thesis();
  for (const double bad : {kNaN, kInf, -kInf, 0.0, -0.823}) {
    for (int leg = 0; leg < kLegCount; ++leg) {
      LegLengths lengths = HomeLengths();
      lengths[leg] = bad;
      ExpectFailedCleanly(SolveForwardKinematics(config.actuators, lengths, config.home),
                          FkStatus::kInvalidInput);
    }
  }
}

TEST(ForwardKinematicsFailure, NonFiniteGuessIsInvalidInput) {
  const auto& config = Thesis();
  for (const double bad : {kNaN, kInf, -kInf}) {
    for (int axis = 0; axis < 6; ++axis) {
      PoseVector guess = config.home;
      guess[axis] = bad;
      const FkResult fk = SolveForwardKinematics(config.actuators, HomeLengths(), guess);
      ExpectFailedCleanly(fk, FkStatus::kInvalidInput);
      EXPECT_EQ(fk.iterations, 0);
    }
  }
}

TEST(ForwardKinematicsFailure, LengthsOutsideTheStrokeAreOutOfRange) {
  const auto& config = Thesis();
  const Hexapod& hexapod = config.actuators;
  for (int leg = 0; leg < kLegCount; ++leg) {
    for (const double bad : {hexapod.min_length_m - 2e-6, hexapod.max_length_m + 2e-6, 0.3, 1.5}) {
      LegLengths lengths = HomeLengths();
      lengths[leg] = bad;
      ExpectFailedCleanly(SolveForwardKinematics(hexapod, lengths, config.home),
                          FkStatus::kLengthOutOfRange);
    }
  }
}

TEST(ForwardKinematicsFailure, LengthsJustInsideTheRangeToleranceAreAccepted) {
  // The whole platform lifted until every leg is at max + 0.5 um: outside the stroke by less
  // than range_tolerance_m, so solved (the pose is real, the legs are just past the limit).
  const auto& config = Thesis();
  const Hexapod& hexapod = config.actuators;
  LegLengths lengths = LegLengths::Constant(hexapod.max_length_m + 0.5e-6);
  const FkResult fk = SolveForwardKinematics(hexapod, lengths, config.home);
  EXPECT_EQ(fk.status, FkStatus::kConverged) << ToString(fk.status);
  EXPECT_NEAR(LegLengthsAt(hexapod, fk.pose)[0], hexapod.max_length_m + 0.5e-6, 1e-12);
}

TEST(ForwardKinematicsFailure, OneLegMuchLongerThanItsNeighboursAllowIsInconsistent) {
  // Legs 1 and 2 share a platform joint pair 0.056 m apart and have base joints 0.326 m apart,
  // so by the triangle inequality their lengths differ by at most 0.382 m.
  const Hexapod hexapod = LongStrokeActuators();
  for (const double leg1 : {1.5, 2.0, 0.3}) {
    LegLengths lengths = HomeLengths();
    lengths[0] = leg1;
    ExpectFailedCleanly(SolveForwardKinematics(hexapod, lengths, Thesis().home),
                        FkStatus::kInconsistentLengths);
  }
}

TEST(ForwardKinematicsFailure, RandomInconsistentLegSetsAreNeverReportedAsConverged) {
  // A reachable pose's lengths with one leg pushed 0.4 to 1 m past what its neighbour allows.
  const auto& config = Thesis();
  const Hexapod hexapod = LongStrokeActuators();
  std::mt19937_64 rng(31337);
  std::uniform_int_distribution<int> pick_leg(0, kLegCount - 1);
  std::uniform_real_distribution<double> push_m(0.4, 1.0);
  int inconsistent = 0;
  constexpr int kCases = 1000;
  for (int n = 0; n < kCases; ++n) {
    LegLengths lengths = LegLengthsAt(hexapod, testing::RandomTable2Pose(rng, config.home));
    lengths[pick_leg(rng)] += push_m(rng);
    const FkResult fk = SolveForwardKinematics(hexapod, lengths, config.home);
    ASSERT_FALSE(fk.converged()) << lengths.transpose();
    ASSERT_TRUE(fk.pose.allFinite());
    ASSERT_FALSE(std::isnan(fk.residual_m2));
    ASSERT_GT(fk.residual_m2, FkOptions{}.residual_tolerance_m2);
    inconsistent += fk.status == FkStatus::kInconsistentLengths ? 1 : 0;
  }
  RecordProperty("inconsistent_of_1000", inconsistent);
  EXPECT_EQ(inconsistent, kCases);
}

TEST(ForwardKinematicsFailure, DegenerateHexapodIsSingular) {
  // Every joint at one point: all six legs are the same vector, the Newton matrix has six
  // equal rows.
  Hexapod degenerate = LongStrokeActuators();
  for (std::size_t i = 0; i < kLegCount; ++i) {
    degenerate.p_AoAi_A[i] = Eigen::Vector3d::Zero();
    degenerate.p_BoBi_B[i] = Eigen::Vector3d::Zero();
  }
  const LegLengths lengths = LegLengths::Constant(0.9);
  ExpectFailedCleanly(SolveForwardKinematics(degenerate, lengths, Thesis().home),
                      FkStatus::kSingularJacobian);
}

TEST(ForwardKinematicsFailure, LengthsOfASingularPoseAreNeverReportedAsAPose) {
  // Yaw 90 deg at home height is a singularity of the thesis layout (see jacobian_test): the
  // lengths do not pin the pose down, so no guess nearby may come back "converged".
  const auto& config = Thesis();
  const Hexapod hexapod = LongStrokeActuators();
  PoseVector X_AB = config.home;
  X_AB[5] = std::numbers::pi / 2;
  const LegLengths lengths = LegLengthsAt(hexapod, X_AB);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int singular = 0;
  constexpr int kGuesses = 200;
  for (int n = 0; n < kGuesses; ++n) {
    PoseVector guess = X_AB;
    for (int axis = 0; axis < 6; ++axis) {
      guess[axis] += unit(rng) * (axis < 3 ? 0.005 : 0.02);
    }
    const FkResult fk = SolveForwardKinematics(hexapod, lengths, guess);
    ASSERT_FALSE(fk.converged()) << guess.transpose();
    ASSERT_TRUE(fk.status == FkStatus::kSingularJacobian ||
                fk.status == FkStatus::kInconsistentLengths)
        << ToString(fk.status);
    ASSERT_TRUE(fk.pose.allFinite());
    singular += fk.status == FkStatus::kSingularJacobian ? 1 : 0;
  }
  RecordProperty("singular_of_200", singular);
  EXPECT_GE(singular, kGuesses * 9 / 10);
}

TEST(ForwardKinematicsFailure, AGuessAtAGimbalLockIsSingular) {
  // Pitch 90 deg: roll and yaw turn about the same axis, so two columns of A coincide.
  const auto& config = Thesis();
  PoseVector guess = config.home;
  guess[4] = std::numbers::pi / 2;
  PoseVector X_AB = config.home;
  X_AB[0] = 0.01;
  const FkResult fk = SolveForwardKinematics(
      LongStrokeActuators(), LegLengthsAt(config.actuators, X_AB), guess);
  ExpectFailedCleanly(fk, FkStatus::kSingularJacobian);
  EXPECT_EQ(fk.pose, guess);
}

}  // namespace
}  // namespace teleop::kinematics

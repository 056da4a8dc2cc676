#include <cmath>
#include <iostream>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "teleop/kinematics/inverse_kinematics.hpp"
#include "thesis_platform.hpp"

namespace teleop::kinematics {
namespace {

using testing::Thesis;

// Leg lengths for a position and rotation given directly (not as Euler angles).
LegLengths LengthsAt(const Hexapod& hexapod, const Eigen::Vector3d& p_AoBo_A,
                     const Eigen::Matrix3d& R_AB) {
  LegLengths lengths;
  for (int i = 0; i < kLegCount; ++i) {
    const auto leg = static_cast<std::size_t>(i);
    lengths[i] = (p_AoBo_A + R_AB * hexapod.p_BoBi_B[leg] - hexapod.p_AoAi_A[leg]).norm();
  }
  return lengths;
}

// Central differences along each twist direction: v of B's origin in A, then omega in A,
// applied as R' = exp(omega dt) R.
Matrix6d FiniteDifferenceJacobian(const Hexapod& hexapod, const PoseVector& X_AB, double dt) {
  const Eigen::Vector3d p = X_AB.head<3>();
  const Eigen::Matrix3d R = RotationAB(X_AB);
  Matrix6d J;
  for (int k = 0; k < 6; ++k) {
    Eigen::Vector3d dp = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R_plus = R;
    Eigen::Matrix3d R_minus = R;
    if (k < 3) {
      dp[k] = dt;
    } else {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(k - 3);
      R_plus = Eigen::AngleAxisd(dt, axis).toRotationMatrix() * R;
      R_minus = Eigen::AngleAxisd(-dt, axis).toRotationMatrix() * R;
    }
    J.col(k) = (LengthsAt(hexapod, p + dp, R_plus) - LengthsAt(hexapod, p - dp, R_minus)) /
               (2.0 * dt);
  }
  return J;
}

void ExpectJacobianMatchesFiniteDifferences(const Hexapod& hexapod, const PoseVector& home) {
  std::mt19937_64 rng(20261214);
  int checked = 0;
  double worst = 0.0;
  for (int n = 0; n < 500; ++n) {
    const PoseVector X_AB = testing::RandomTable2Pose(rng, home);
    LegSolution legs;
    SolveInverseKinematics(hexapod, X_AB, legs);
    Matrix6d J;
    LegJacobian(legs, J);
    const Matrix6d J_fd = FiniteDifferenceJacobian(hexapod, X_AB, 1e-6);
    const double error = (J - J_fd).cwiseAbs().maxCoeff();
    worst = std::max(worst, error);
    ASSERT_LT(error, 1e-8) << "pose " << X_AB.transpose() << "\nJ\n" << J << "\nJ_fd\n" << J_fd;
    ++checked;
  }
  EXPECT_EQ(checked, 500);
  std::cout << "worst |J - J_fd| = " << worst << "\n";
}

TEST(LegJacobian, MatchesCentralFiniteDifferencesOfTheActuatorLegs) {
  ExpectJacobianMatchesFiniteDifferences(Thesis().actuators, Thesis().home);
}

TEST(LegJacobian, MatchesCentralFiniteDifferencesOfThePotentiometers) {
  ExpectJacobianMatchesFiniteDifferences(Thesis().potentiometers, Thesis().home);
}

TEST(LegJacobian, ConditionNumberAtHomeIsFiniteAndSmall) {
  const auto& config = Thesis();
  for (const Hexapod* hexapod : {&config.actuators, &config.potentiometers}) {
    LegSolution legs;
    SolveInverseKinematics(*hexapod, config.home, legs);
    Matrix6d J;
    LegJacobian(legs, J);
    const double condition = ConditionNumber(J);
    std::cout << "condition number at home: " << condition << "\n";
    EXPECT_TRUE(std::isfinite(condition));
    EXPECT_GE(condition, 1.0);
    EXPECT_LT(condition, 50.0);
    EXPECT_FALSE(IsSingular(J));
  }
}

TEST(LegJacobian, ConditionNumberStaysNearFiftyInsideTable2) {
  // The figure inverse_kinematics.hpp states for the thesis platform (about 50).
  const auto& config = Thesis();
  std::mt19937_64 rng(7);
  double worst = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const PoseVector X_AB = testing::RandomTable2Pose(rng, config.home);
    LegSolution legs;
    SolveInverseKinematics(config.actuators, X_AB, legs);
    if (!legs.reachable) {
      continue;
    }
    Matrix6d J;
    LegJacobian(legs, J);
    worst = std::max(worst, ConditionNumber(J));
  }
  RecordProperty("worst_condition_number_table2", std::to_string(worst));
  std::cout << "worst condition number of reachable Table 2 poses: " << worst << "\n";
  EXPECT_LT(worst, 60.0);
}

TEST(LegJacobian, DegenerateHexapodWithAllJointsAtOnePointIsSingular) {
  Hexapod degenerate = Thesis().actuators;
  for (std::size_t i = 0; i < kLegCount; ++i) {
    degenerate.p_AoAi_A[i] = Eigen::Vector3d::Zero();
    degenerate.p_BoBi_B[i] = Eigen::Vector3d::Zero();
  }
  LegSolution legs;
  SolveInverseKinematics(degenerate, Thesis().home, legs);
  Matrix6d J;
  LegJacobian(legs, J);
  EXPECT_TRUE(IsSingular(J));
  EXPECT_FALSE(ConditionNumber(J) < kSingularConditionNumber);
}

TEST(LegJacobian, PlatformTurnedUntilLegsAlignIsSingular) {
  // Turning the platform about z at home height the condition number climbs to a peak
  // (the classic rotational singularity of this 6-6 layout); find it by golden-section search on
  // 1/condition over yaw in [0, 180] deg and check it is flagged.
  const auto& config = Thesis();
  auto inverse_condition = [&](double yaw_rad) {
    PoseVector X_AB = config.home;
    X_AB[5] = yaw_rad;
    LegSolution legs;
    SolveInverseKinematics(config.actuators, X_AB, legs);
    Matrix6d J;
    LegJacobian(legs, J);
    return 1.0 / ConditionNumber(J);
  };
  double best_yaw = 0.0;
  double best = 1.0;
  for (int k = 1; k < 1800; ++k) {
    const double yaw = k * 0.1 * testing::kDeg;
    if (inverse_condition(yaw) < best) {
      best = inverse_condition(yaw);
      best_yaw = yaw;
    }
  }
  double lo = best_yaw - 0.1 * testing::kDeg;
  double hi = best_yaw + 0.1 * testing::kDeg;
  for (int k = 0; k < 200; ++k) {
    const double m1 = lo + (hi - lo) * 0.382;
    const double m2 = lo + (hi - lo) * 0.618;
    if (inverse_condition(m1) < inverse_condition(m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  const double yaw = 0.5 * (lo + hi);
  PoseVector X_AB = config.home;
  X_AB[5] = yaw;
  LegSolution legs;
  SolveInverseKinematics(config.actuators, X_AB, legs);
  Matrix6d J;
  LegJacobian(legs, J);
  std::cout << "singular yaw " << yaw / testing::kDeg << " deg, condition "
            << ConditionNumber(J) << "\n";
  RecordProperty("singular_yaw_deg", std::to_string(yaw / testing::kDeg));
  EXPECT_TRUE(IsSingular(J));
}

}  // namespace
}  // namespace teleop::kinematics

#include "teleop/kinematics/inverse_kinematics.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "thesis_platform.hpp"

namespace teleop::kinematics {
namespace {

using testing::Thesis;
using testing::kReferenceHomeHeight_m;

TEST(InverseKinematics, EveryActuatorLegIsAtMidStrokeAtTheThesisHome) {
  const auto& config = Thesis();
  EXPECT_NEAR(config.home[2], kReferenceHomeHeight_m, 1e-6);
  LegSolution legs;
  SolveInverseKinematics(config.actuators, config.home, legs);
  for (int i = 0; i < kLegCount; ++i) {
    EXPECT_NEAR(legs.lengths_m[i], 0.823, 1e-6) << "leg " << i + 1;
  }
  EXPECT_TRUE(legs.reachable);
}

TEST(InverseKinematics, ReferenceHexapodAtTheReferenceHomeHasMidStrokeLegs) {
  const PoseVector home{0, 0, kReferenceHomeHeight_m, 0, 0, 0};
  const LegLengths lengths = LegLengthsAt(testing::ReferenceActuators(), home);
  for (int i = 0; i < kLegCount; ++i) {
    EXPECT_NEAR(lengths[i], 0.823, 1e-6) << "leg " << i + 1;
  }
}

TEST(InverseKinematics, HandComputedLegForAForwardOffset) {
  // Platform 0.1 m forward of the reference home. Leg 1 runs from
  // a_1 = 0.2125 (cos 10, sin 10, 0) = (0.2092716475, 0.0369002378, 0) to
  // p + b_1 = (0.1, 0, 0.811586) + 0.1625 (cos 50, sin 50, 0) = (0.2044529866, 0.1244822220, z0),
  // so d_1 = (-0.0048186609, 0.0875819843, 0.811586) and |d_1| = 0.8163122312.
  const PoseVector X_AB{0.1, 0, kReferenceHomeHeight_m, 0, 0, 0};
  const Hexapod hexapod = testing::ReferenceActuators();
  LegSolution legs;
  SolveInverseKinematics(hexapod, X_AB, legs);
  EXPECT_NEAR(legs.lengths_m[0], 0.8163122312, 1e-9);
  EXPECT_NEAR(legs.d_AiBi_A[0].x(), -0.0048186609, 1e-9);
  EXPECT_NEAR(legs.d_AiBi_A[0].y(), 0.0875819843, 1e-9);
  EXPECT_NEAR(legs.s_i_A[0].norm(), 1.0, 1e-12);
  EXPECT_NEAR(LegLengthsAt(hexapod, X_AB)[0], legs.lengths_m[0], 1e-15);
}

TEST(InverseKinematics, YawOfNinetyDegreesMovesEachPlatformJointAQuarterTurn) {
  // R b_i for yaw 90 deg is b_i turned by 90 deg about z: (x, y) -> (-y, x).
  const Hexapod hexapod = testing::ReferenceActuators();
  const PoseVector X_AB{0, 0, kReferenceHomeHeight_m, 0, 0, std::numbers::pi / 2};
  LegSolution legs;
  SolveInverseKinematics(hexapod, X_AB, legs);
  for (std::size_t i = 0; i < kLegCount; ++i) {
    const Eigen::Vector3d& b = hexapod.p_BoBi_B[i];
    EXPECT_NEAR((legs.p_BoBi_A[i] - Eigen::Vector3d{-b.y(), b.x(), 0}).norm(), 0, 1e-15);
  }
}

TEST(InverseKinematics, LegsOutsideTheirStrokeAreFlagged) {
  const auto& config = Thesis();
  PoseVector X_AB = config.home;
  X_AB[2] += 0.2;  // 200 mm up: every leg past 0.948 m.
  LegSolution legs;
  SolveInverseKinematics(config.actuators, X_AB, legs);
  EXPECT_FALSE(legs.reachable);
  for (std::size_t i = 0; i < kLegCount; ++i) {
    EXPECT_FALSE(legs.within_limits[i]);
    EXPECT_GT(legs.lengths_m[static_cast<int>(i)], config.actuators.max_length_m);
  }
}

}  // namespace
}  // namespace teleop::kinematics

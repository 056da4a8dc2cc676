// AddRigidPayload: mass, centre of mass and inertia of two bodies combined.

#include <gtest/gtest.h>

#include "dynamics_test_support.hpp"
#include "teleop/dynamics/platform_model.hpp"

namespace teleop::dynamics {
namespace {

TEST(PlatformModel, TwoPointMassesCombineAboutTheirCommonCentre) {
  PlatformModel model;
  model.platform_mass_kg = 1.0;
  model.p_BoBcm_B = {0.0, 0.0, 0.0};
  AddRigidPayload(model, 3.0, {0.0, 0.0, 0.4}, Eigen::Matrix3d::Zero());
  EXPECT_DOUBLE_EQ(model.platform_mass_kg, 4.0);
  EXPECT_NEAR(model.p_BoBcm_B.z(), 0.3, 1e-15);
  // Two masses on the z axis: 1 kg at 0.3 m and 3 kg at 0.1 m from the common centre.
  EXPECT_NEAR(model.I_BBcm_B(0, 0), 1.0 * 0.09 + 3.0 * 0.01, 1e-15);
  EXPECT_NEAR(model.I_BBcm_B(1, 1), 1.0 * 0.09 + 3.0 * 0.01, 1e-15);
  EXPECT_NEAR(model.I_BBcm_B(2, 2), 0.0, 1e-15);
}

TEST(PlatformModel, PayloadInertiaAddsAndZeroMassChangesNothing) {
  PlatformModel model = testing::ThesisModel();
  const PlatformModel before = model;
  AddRigidPayload(model, 0.0, {1.0, 2.0, 3.0}, Eigen::Matrix3d::Identity());
  EXPECT_EQ(model.platform_mass_kg, before.platform_mass_kg);
  EXPECT_TRUE(model.I_BBcm_B.isApprox(before.I_BBcm_B));
  const Eigen::Matrix3d I_seat = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
  AddRigidPayload(model, 10.0, Eigen::Vector3d::Zero(), I_seat);
  EXPECT_TRUE(model.I_BBcm_B.isApprox(before.I_BBcm_B + I_seat, 1e-15));
}

}  // namespace
}  // namespace teleop::dynamics

// PoseRatesToMotion against finite differences of R_AB(t): [w]x = R' R^T, alpha = w'.

#include <random>

#include <gtest/gtest.h>

#include "dynamics_test_support.hpp"
#include "teleop/dynamics/pose_rates.hpp"

namespace teleop::dynamics {
namespace {

using kinematics::Vector6d;

TEST(PoseRates, AngularVelocityAndAccelerationMatchDifferencedRotations) {
  std::mt19937_64 rng(123);
  for (int trial = 0; trial < 5; ++trial) {
    // Large angles so that every coupling term matters.
    const testing::SmoothTrajectory trajectory(rng, 0.1, 40.0 * testing::kDeg);
    auto omega = [&](double t) {
      auto R = [&](double time) { return testing::Rotation(trajectory.Pose(time)); };
      const Eigen::Matrix3d R_dot = testing::CentralDifference(R, t, 1e-3);
      return Eigen::Vector3d(testing::Vee(R_dot * R(t).transpose()));
    };
    for (int k = 0; k < 20; ++k) {
      const double t = 0.1 * k;
      Vector6d V;
      Vector6d A;
      PoseRatesToMotion(trajectory.Pose(t), trajectory.Rate(t), trajectory.Acceleration(t), V,
                        A);
      EXPECT_LT((V.tail<3>() - omega(t)).norm(), 1e-10);
      const Eigen::Vector3d alpha = testing::CentralDifference(omega, t, 1e-3);
      EXPECT_LT((A.tail<3>() - alpha).norm(), 1e-8);
      EXPECT_EQ(V.head<3>(), trajectory.Rate(t).head<3>());
      EXPECT_EQ(A.head<3>(), trajectory.Acceleration(t).head<3>());
    }
  }
}

}  // namespace
}  // namespace teleop::dynamics

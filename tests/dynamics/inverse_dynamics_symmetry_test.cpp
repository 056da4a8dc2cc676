// Symmetry of the thesis layout: it maps onto itself under a 120 deg turn about z (leg i ->
// leg i + 2) and under the mirror y -> -y (legs 1<->6, 2<->5, 3<->4). At home, motions that
// share a symmetry must load the legs accordingly.

#include <cmath>

#include <gtest/gtest.h>

#include "dynamics_test_support.hpp"
#include "teleop/dynamics/inverse_dynamics.hpp"

namespace teleop::dynamics {
namespace {

using testing::Home;
using testing::ThesisModel;

Vector6d Forces(const PlatformModel& model, const Vector6d& V, const Vector6d& A) {
  InverseDynamicsWorkspace workspace;
  InverseDynamicsResult result;
  EXPECT_EQ(SolveInverseDynamics(model, Home(), V, A, workspace, result), DynamicsStatus::kOk);
  return result.actuator_force_n;
}

Vector6d Axis(int axis, double value) {
  Vector6d v = Vector6d::Zero();
  v[axis] = value;
  return v;
}

constexpr std::array<int, 6> kMirror{5, 4, 3, 2, 1, 0};

TEST(InverseDynamicsSymmetry, VerticalAccelerationLoadsAllLegsEqually) {
  const PlatformModel model = ThesisModel();
  for (const double a_z : {-0.5 * 9.80665, 0.0, 2.0, 0.5 * 9.80665}) {
    const Vector6d tau = Forces(model, Vector6d::Zero(), Axis(2, a_z));
    for (int i = 1; i < kLegCount; ++i) {
      EXPECT_NEAR(tau[i], tau[0], 1e-12 * std::abs(tau[0])) << "a_z " << a_z;
    }
  }
  // Free fall: a platform on massless legs needs no force at all.
  const Vector6d tau_fall =
      Forces(testing::MasslessLegs(model), Vector6d::Zero(), Axis(2, -9.80665));
  EXPECT_LT(tau_fall.cwiseAbs().maxCoeff(), 1e-12);
}

TEST(InverseDynamicsSymmetry, VerticalVelocityLoadsAllLegsEqually) {
  const PlatformModel model = ThesisModel();
  const Vector6d tau = Forces(model, Axis(2, 0.3), Vector6d::Zero());
  for (int i = 1; i < kLegCount; ++i) {
    EXPECT_NEAR(tau[i], tau[0], 1e-12 * std::abs(tau[0]));
  }
}

TEST(InverseDynamicsSymmetry, MirrorPairsAgreeUnderSurgeAndSwapUnderSway) {
  PlatformModel model = ThesisModel();
  const Vector6d static_tau = Forces(model, Vector6d::Zero(), Vector6d::Zero());
  // Surge (x) is its own mirror image: mirrored legs carry the same force.
  const Vector6d surge = Forces(model, Axis(0, 0.2), Axis(0, 2.9));
  // Sway (y), roll and yaw change sign in the mirror: leg i under +motion equals its mirror
  // leg under -motion.
  for (const int axis : {1, 3, 5}) {
    const double rate = axis == 1 ? 0.3 : 0.35;
    const double accel = axis == 1 ? 2.9 : 1.05;
    const Vector6d plus = Forces(model, Axis(axis, rate), Axis(axis, accel));
    const Vector6d minus = Forces(model, Axis(axis, -rate), Axis(axis, -accel));
    for (int i = 0; i < kLegCount; ++i) {
      EXPECT_NEAR(plus[i], minus[kMirror[static_cast<std::size_t>(i)]], 1e-11)
          << "axis " << axis << " leg " << i + 1;
    }
    // And the motion does load the legs unequally (the check is not vacuous).
    EXPECT_GT((plus - static_tau).cwiseAbs().maxCoeff(), 0.1) << "axis " << axis;
  }
  for (int i = 0; i < kLegCount; ++i) {
    EXPECT_NEAR(surge[i], surge[kMirror[static_cast<std::size_t>(i)]], 1e-11) << "leg " << i + 1;
  }
}

TEST(InverseDynamicsSymmetry, YawAccelerationLoadsAlternateLegsOppositely) {
  // Pure yaw at home: the 120 deg symmetry makes legs 1, 3, 5 equal and 2, 4, 6 equal; the
  // mirror makes the change from the static forces opposite in the two groups.
  const PlatformModel model = ThesisModel();
  const Vector6d static_tau = Forces(model, Vector6d::Zero(), Vector6d::Zero());
  const Vector6d delta = Forces(model, Vector6d::Zero(), Axis(5, 1.05)) - static_tau;
  EXPECT_NEAR(delta[2], delta[0], 1e-12);
  EXPECT_NEAR(delta[4], delta[0], 1e-12);
  EXPECT_NEAR(delta[3], delta[1], 1e-12);
  EXPECT_NEAR(delta[5], delta[1], 1e-12);
  EXPECT_NEAR(delta[1], -delta[0], 1e-12);
  EXPECT_GT(std::abs(delta[0]), 0.01);
}

TEST(InverseDynamicsSymmetry, TurningTheWholeMotionBy120DegreesPermutesTheLegs) {
  // With an inertia that is itself symmetric about z, any motion turned by 120 deg about z
  // gives the same forces, shifted by two legs.
  PlatformModel model = ThesisModel();
  model.I_BBcm_B = Eigen::Vector3d(0.053, 0.053, 0.1046).asDiagonal();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(2.0 * std::numbers::pi / 3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int trial = 0; trial < 20; ++trial) {
    const PoseVector pose = testing::RandomPose(rng);
    Vector6d V;
    Vector6d A;
    for (int j = 0; j < 6; ++j) {
      V[j] = 0.3 * unit(rng);
      A[j] = 3.0 * unit(rng);
    }
    InverseDynamicsWorkspace workspace;
    InverseDynamicsResult original;
    ASSERT_EQ(SolveInverseDynamics(model, pose, V, A, workspace, original), DynamicsStatus::kOk);
    // Turned pose: p' = T p, R' = T R T^T (B's joints map onto each other under T too).
    const Eigen::Matrix3d R_turned = turn * testing::Rotation(pose) * turn.transpose();
    PoseVector turned_pose;
    turned_pose.head<3>() = turn * pose.head<3>();
    const Eigen::Vector3d euler = R_turned.eulerAngles(2, 1, 0);  // yaw, pitch, roll
    turned_pose.tail<3>() << euler[2], euler[1], euler[0];
    Vector6d V_turned;
    Vector6d A_turned;
    V_turned << turn * V.head<3>(), turn * V.tail<3>();
    A_turned << turn * A.head<3>(), turn * A.tail<3>();
    InverseDynamicsResult turned;
    ASSERT_EQ(SolveInverseDynamics(model, turned_pose, V_turned, A_turned, workspace, turned),
              DynamicsStatus::kOk);
    for (int i = 0; i < kLegCount; ++i) {
      EXPECT_NEAR(turned.actuator_force_n[(i + 2) % kLegCount], original.actuator_force_n[i],
                  1e-10)
          << "trial " << trial << " leg " << i + 1;
    }
  }
}

}  // namespace
}  // namespace teleop::dynamics

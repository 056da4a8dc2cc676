// Static checks: with massless legs the six leg forces balance the platform's weight (and an
// external wrench) exactly, force and moment; with the full model the actuator forces satisfy
// the virtual-work identity tau . delta_d = delta(potential energy) for every virtual motion.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dynamics_test_support.hpp"
#include "teleop/dynamics/inverse_dynamics.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"

namespace teleop::dynamics {
namespace {

using testing::Home;
using testing::MasslessLegs;
using testing::RandomPose;
using testing::ThesisModel;

struct Residual {
  double force_n = 0.0;
  double moment_Nm = 0.0;
};

// The net force and the net moment about Bo on the platform: six leg forces tau_i s_i at B_i,
// gravity at the CoM, and the external wrench. Zero when statics holds.
Residual PlatformBalance(const PlatformModel& model, const PoseVector& X_AB, const Vector6d& tau,
                         const Vector6d& F_Bo_A) {
  const Eigen::Matrix3d R_AB = testing::Rotation(X_AB);
  Eigen::Vector3d force = model.platform_mass_kg * model.g_A + F_Bo_A.head<3>();
  Eigen::Vector3d moment =
      (R_AB * model.p_BoBcm_B).cross(model.platform_mass_kg * model.g_A) + F_Bo_A.tail<3>();
  for (std::size_t i = 0; i < kLegCount; ++i) {
    const Eigen::Vector3d p_BoBi_A = R_AB * model.hexapod.p_BoBi_B[i];
    const Eigen::Vector3d s =
        (X_AB.head<3>() + p_BoBi_A - model.hexapod.p_AoAi_A[i]).normalized();
    const Eigen::Vector3d f = tau[static_cast<int>(i)] * s;
    force += f;
    moment += p_BoBi_A.cross(f);
  }
  return {force.norm(), moment.norm()};
}

Vector6d StaticForces(const PlatformModel& model, const PoseVector& X_AB,
                      const Vector6d& F_Bo_A = Vector6d::Zero()) {
  InverseDynamicsWorkspace workspace;
  InverseDynamicsResult result;
  EXPECT_EQ(SolveInverseDynamics(model, X_AB, Vector6d::Zero(), Vector6d::Zero(), F_Bo_A,
                                 workspace, result),
            DynamicsStatus::kOk);
  return result.actuator_force_n;
}

TEST(InverseDynamicsStatic, MasslessLegsAtHomeCarryOneSixthOfTheWeightEach) {
  const PlatformModel model = MasslessLegs(ThesisModel());
  const Vector6d tau = StaticForces(model, Home());
  // Each leg is tilted from vertical; its vertical component carries m g / 6.
  kinematics::LegSolution legs;
  kinematics::SolveInverseKinematics(model.hexapod, Home(), legs);
  for (int i = 0; i < kLegCount; ++i) {
    const double s_z = legs.s_i_A[static_cast<std::size_t>(i)].z();
    EXPECT_NEAR(tau[i], 5.0 * 9.80665 / (6.0 * s_z), 1e-12) << "leg " << i + 1;
  }
  const Residual residual = PlatformBalance(model, Home(), tau, Vector6d::Zero());
  EXPECT_LT(residual.force_n, 1e-12);
  EXPECT_LT(residual.moment_Nm, 1e-12);
}

TEST(InverseDynamicsStatic, MasslessLegsBalanceWeightAndWrenchAtRandomPoses) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst_force = 0.0;
  double worst_moment = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    PlatformModel model = MasslessLegs(ThesisModel());
    model.p_BoBcm_B = {0.05 * unit(rng), 0.05 * unit(rng), 0.1 * unit(rng)};
    const PoseVector pose = RandomPose(rng);
    Vector6d wrench = Vector6d::Zero();
    if (trial % 2 == 1) {
      // A seated operator: 700 N down, off-centre, with a moment of its own.
      const Eigen::Vector3d f{20.0 * unit(rng), 20.0 * unit(rng), -700.0};
      const Eigen::Vector3d p_BoQ_A{0.05 * unit(rng), 0.05 * unit(rng), 0.3};
      wrench << f, p_BoQ_A.cross(f) + Eigen::Vector3d(5.0 * unit(rng), 5.0 * unit(rng), 0.0);
    }
    const Vector6d tau = StaticForces(model, pose, wrench);
    const Residual residual = PlatformBalance(model, pose, tau, wrench);
    worst_force = std::max(worst_force, residual.force_n);
    worst_moment = std::max(worst_moment, residual.moment_Nm);
  }
  RecordProperty("worst_force_residual_n", std::to_string(worst_force));
  RecordProperty("worst_moment_residual_Nm", std::to_string(worst_moment));
  std::printf("static balance, massless legs: worst |sum F| = %.3e N, |sum M| = %.3e N m\n",
              worst_force, worst_moment);
  EXPECT_LT(worst_force, 1e-10);
  EXPECT_LT(worst_moment, 1e-10);
}

TEST(InverseDynamicsStatic, MasslessLegsEqualTheJacobianTransposeSolution) {
  // Virtual work with massless legs: J^T tau + W_gravity + W_ext = 0, J from kinematics.
  std::mt19937_64 rng(7);
  const PlatformModel model = MasslessLegs(ThesisModel());
  for (int trial = 0; trial < 50; ++trial) {
    const PoseVector pose = RandomPose(rng);
    kinematics::LegSolution legs;
    kinematics::SolveInverseKinematics(model.hexapod, pose, legs);
    Matrix6d J;
    kinematics::LegJacobian(legs, J);
    Vector6d gravity_wrench;
    gravity_wrench << model.platform_mass_kg * model.g_A, Eigen::Vector3d::Zero();
    const Vector6d expected = J.transpose().fullPivLu().solve(-gravity_wrench);
    const Vector6d tau = StaticForces(model, pose);
    EXPECT_LT((tau - expected).norm(), 1e-10 * expected.norm()) << "trial " << trial;
  }
}

TEST(InverseDynamicsStatic, FullModelSatisfiesVirtualWork) {
  // For a virtual twist delta = [dv; dw], the legs change by J delta and the potential
  // energy by grad(V) . delta; statics means tau . (J delta) = dV for every delta.
  std::mt19937_64 rng(11);
  double worst_relative = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    PlatformModel model = trial % 2 == 0 ? ThesisModel() : testing::GenericModel(rng);
    const PoseVector pose = RandomPose(rng);
    const Vector6d tau = StaticForces(model, pose);
    kinematics::LegSolution legs;
    kinematics::SolveInverseKinematics(model.hexapod, pose, legs);
    Matrix6d J;
    kinematics::LegJacobian(legs, J);
    const Vector6d virtual_work = J.transpose() * tau;

    const Eigen::Matrix3d R_AB = testing::Rotation(pose);
    for (int axis = 0; axis < 6; ++axis) {
      // Potential energy along the motion exp(eps delta) applied to the pose, as positions.
      auto potential = [&](double eps) {
        PlatformModel moved = model;
        Eigen::Vector3d dp = Eigen::Vector3d::Zero();
        Eigen::Matrix3d dR = Eigen::Matrix3d::Identity();
        if (axis < 3) {
          dp[axis] = eps;
        } else {
          dR = Eigen::AngleAxisd(eps, Eigen::Vector3d::Unit(axis - 3)).toRotationMatrix();
        }
        // Express the moved pose through its joint positions: B_i = p + dR R b_i.
        const Eigen::Matrix3d R_new = dR * R_AB;
        for (std::size_t i = 0; i < kLegCount; ++i) {
          moved.hexapod.p_BoBi_B[i] = R_new * model.hexapod.p_BoBi_B[i];
        }
        moved.p_BoBcm_B = R_new * model.p_BoBcm_B;
        PoseVector identity_pose = PoseVector::Zero();
        identity_pose.head<3>() = pose.head<3>() + dp;
        return testing::PotentialEnergy(moved, identity_pose);
      };
      const double dV = testing::CentralDifference(potential, 0.0, 1e-4);
      const double relative = std::abs(virtual_work[axis] - dV) / std::max(1.0, std::abs(dV));
      worst_relative = std::max(worst_relative, relative);
      EXPECT_NEAR(virtual_work[axis], dV, 1e-8 * std::max(1.0, std::abs(dV)))
          << "trial " << trial << " axis " << axis;
    }
  }
  std::printf("virtual work, full model: worst |J^T tau - grad V| / max(1, |grad V|) = %.3e\n",
              worst_relative);
}

TEST(InverseDynamicsStatic, SingularGeometryIsReported) {
  // All platform joints at B's origin: the legs cannot resist a moment about it.
  PlatformModel model = ThesisModel();
  for (auto& b : model.hexapod.p_BoBi_B) {
    b.setZero();
  }
  InverseDynamicsWorkspace workspace;
  InverseDynamicsResult result;
  EXPECT_EQ(SolveInverseDynamics(model, Home(), Vector6d::Zero(), Vector6d::Zero(), workspace,
                                 result),
            DynamicsStatus::kSingular);
}

}  // namespace
}  // namespace teleop::dynamics

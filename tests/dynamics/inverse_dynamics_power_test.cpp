// Power balance along seeded random smooth trajectories: the actuators' power sum_i tau_i d_i'
// plus the external wrench's power equals d/dt of the kinetic plus potential energy of the
// platform and all twelve limb bodies, computed independently from positions (see
// dynamics_test_support.hpp); the work over a trajectory equals the change of energy; the
// joint reactions satisfy Newton's law for the platform and for each leg, with accelerations
// from finite differences of positions.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics_test_support.hpp"
#include "teleop/dynamics/inverse_dynamics.hpp"
#include "teleop/dynamics/pose_rates.hpp"

namespace teleop::dynamics {
namespace {

using testing::AttachedPointMass;
using testing::SmoothTrajectory;

struct Sample {
  double actuator_power_W = 0.0;
  double gross_power_W = 0.0;  // sum_i |tau_i d_i'| + |external power|
  double external_power_W = 0.0;
  InverseDynamicsResult result;
};

Sample Evaluate(const PlatformModel& model, const SmoothTrajectory& trajectory, double t,
                const Vector6d& F_Bo_A) {
  Vector6d V;
  Vector6d A;
  PoseRatesToMotion(trajectory.Pose(t), trajectory.Rate(t), trajectory.Acceleration(t), V, A);
  InverseDynamicsWorkspace workspace;
  Sample sample;
  EXPECT_EQ(SolveInverseDynamics(model, trajectory.Pose(t), V, A, F_Bo_A, workspace,
                                 sample.result),
            DynamicsStatus::kOk);
  const Vector6d leg_power =
      sample.result.actuator_force_n.cwiseProduct(sample.result.leg_rates_mps);
  sample.actuator_power_W = leg_power.sum();
  sample.external_power_W = F_Bo_A.dot(V);
  sample.gross_power_W = leg_power.cwiseAbs().sum() + std::abs(sample.external_power_W);
  return sample;
}

// The energy rate by an 8th-order central difference of the independent energy function.
double EnergyRate(const PlatformModel& model, const SmoothTrajectory& trajectory, double t,
                  const std::vector<AttachedPointMass>& extra = {}) {
  auto pose = [&](double time) { return trajectory.Pose(time); };
  auto energy = [&](double time) { return testing::MechanicalEnergy(model, pose, time, extra); };
  return testing::CentralDifference(energy, t, 1e-3);
}

Vector6d RandomWrench(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Vector6d wrench;
  wrench << 50.0 * unit(rng), 50.0 * unit(rng), -400.0 + 50.0 * unit(rng), 10.0 * unit(rng),
      10.0 * unit(rng), 5.0 * unit(rng);
  return wrench;
}

TEST(InverseDynamicsPower, ActuatorPowerEqualsEnergyRate) {
  std::mt19937_64 rng(314159);
  double worst_relative = 0.0;
  double worst_absolute_W = 0.0;
  for (int trajectory_index = 0; trajectory_index < 12; ++trajectory_index) {
    const PlatformModel model =
        trajectory_index < 4 ? testing::ThesisModel() : testing::GenericModel(rng);
    const SmoothTrajectory trajectory(rng, 0.04, 8.0 * testing::kDeg);
    const Vector6d wrench = trajectory_index % 3 == 2 ? RandomWrench(rng) : Vector6d::Zero();
    for (int k = 0; k < 40; ++k) {
      const double t = 0.05 * k;
      const Sample sample = Evaluate(model, trajectory, t, wrench);
      const double energy_rate = EnergyRate(model, trajectory, t);
      const double error = std::abs(sample.actuator_power_W + sample.external_power_W - energy_rate);
      const double relative = error / sample.gross_power_W;
      worst_relative = std::max(worst_relative, relative);
      worst_absolute_W = std::max(worst_absolute_W, error);
      EXPECT_LT(relative, 1e-6) << "trajectory " << trajectory_index << " t " << t
                                << " power " << sample.actuator_power_W << " dE/dt "
                                << energy_rate;
    }
  }
  std::printf("power balance: worst |P - dE/dt| / gross power = %.3e, worst |P - dE/dt| = %.3e W\n",
              worst_relative, worst_absolute_W);
}

TEST(InverseDynamicsPower, ThesisModelAtTable2RatesBalancesPower) {
  // Faster, larger motions near the Table 2 limits (velocity terms dominate).
  std::mt19937_64 rng(2718);
  double worst_relative = 0.0;
  for (int trajectory_index = 0; trajectory_index < 4; ++trajectory_index) {
    const PlatformModel model = testing::ThesisModel();
    const SmoothTrajectory trajectory(rng, 0.08, 15.0 * testing::kDeg);
    for (int k = 0; k < 25; ++k) {
      const double t = 0.0731 * k;
      const Sample sample = Evaluate(model, trajectory, t, Vector6d::Zero());
      const double energy_rate = EnergyRate(model, trajectory, t);
      const double relative =
          std::abs(sample.actuator_power_W - energy_rate) / sample.gross_power_W;
      worst_relative = std::max(worst_relative, relative);
      EXPECT_LT(relative, 1e-6) << "trajectory " << trajectory_index << " t " << t;
    }
  }
  std::printf("power balance, large motions: worst relative error = %.3e\n", worst_relative);
}

TEST(InverseDynamicsPower, WorkOverATrajectoryEqualsEnergyChange) {
  std::mt19937_64 rng(1618);
  for (int trajectory_index = 0; trajectory_index < 3; ++trajectory_index) {
    const PlatformModel model = testing::GenericModel(rng);
    const SmoothTrajectory trajectory(rng, 0.05, 10.0 * testing::kDeg);
    const Vector6d wrench = trajectory_index == 2 ? RandomWrench(rng) : Vector6d::Zero();
    // Composite Simpson's rule over [0, T].
    const double duration_s = 2.0;
    const int intervals = 4000;
    const double h = duration_s / intervals;
    double work_J = 0.0;
    double gross_work_J = 0.0;
    for (int k = 0; k <= intervals; ++k) {
      const double weight = (k == 0 || k == intervals) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
      const Sample sample = Evaluate(model, trajectory, k * h, wrench);
      work_J += weight * (sample.actuator_power_W + sample.external_power_W);
      gross_work_J += weight * sample.gross_power_W;
    }
    work_J *= h / 3.0;
    gross_work_J *= h / 3.0;
    auto pose = [&](double time) { return trajectory.Pose(time); };
    const double energy_change_J = testing::MechanicalEnergy(model, pose, duration_s) -
                                   testing::MechanicalEnergy(model, pose, 0.0);
    const double relative = std::abs(work_J - energy_change_J) / gross_work_J;
    std::printf("work %.9f J, energy change %.9f J, relative to gross work %.3e\n", work_J,
                energy_change_J, relative);
    EXPECT_LT(relative, 1e-7) << "trajectory " << trajectory_index;
  }
}

TEST(InverseDynamicsPower, RigidPayloadMatchesAnAttachedPointMass) {
  // The payload folded into the platform body by AddRigidPayload must carry exactly the
  // energy of a separate point mass riding on the platform.
  std::mt19937_64 rng(99);
  const PlatformModel bare = testing::ThesisModel();
  const std::vector<AttachedPointMass> payload{{70.0, {0.04, -0.02, 0.35}}};
  PlatformModel loaded = bare;
  AddRigidPayload(loaded, payload[0].mass_kg, payload[0].p_BoQ_B, Eigen::Matrix3d::Zero());
  const SmoothTrajectory trajectory(rng, 0.04, 8.0 * testing::kDeg);
  for (int k = 0; k < 20; ++k) {
    const double t = 0.1 * k;
    const Sample sample = Evaluate(loaded, trajectory, t, Vector6d::Zero());
    const double energy_rate = EnergyRate(bare, trajectory, t, payload);
    EXPECT_LT(std::abs(sample.actuator_power_W - energy_rate) / sample.gross_power_W, 1e-6)
        << "t " << t;
  }
}

TEST(InverseDynamicsPower, JointReactionsObeyNewtonAndEuler) {
  // Power balance cannot see forces that do no work (the platform's gyroscopic moment
  // w x I w, for one), so the joint reactions are checked against the momentum balances of
  // every body, with momenta from positions and their rates by finite differences:
  // - platform: -sum f_Bi + m g + f_ext = m a_cm, and about its CoM
  //   sum (B_i - cm) x (-f_Bi) + m_ext - (cm - Bo) x f_ext = dH_cm/dt, H_cm = I_A w;
  // - leg i: f_Ai + f_Bi + (m1 + m2) g = m1 a_cyl + m2 a_pis, and about the fixed A_i
  //   (B_i - A_i) x f_Bi + moments of gravity = dH_Ai/dt;
  // - piston i along the leg: tau_i + s.f_Bi + m2 s.g = m2 s.a_pis.
  std::mt19937_64 rng(4242);
  const PlatformModel model = testing::GenericModel(rng);
  const SmoothTrajectory trajectory(rng, 0.05, 10.0 * testing::kDeg);
  const Vector6d wrench = RandomWrench(rng);
  const LegModel& leg = model.leg;
  const double transverse =
      leg.cylinder_transverse_inertia_kgm2 + leg.piston_transverse_inertia_kgm2;
  auto positions = [&](double time) { return testing::Positions(model, trajectory.Pose(time)); };
  auto rate = [](const auto& f, double time) { return testing::CentralDifference(f, time, 1e-3); };
  double worst_n = 0.0;
  double worst_Nm = 0.0;
  for (int k = 0; k < 10; ++k) {
    const double t = 0.13 * k;
    const Sample sample = Evaluate(model, trajectory, t, wrench);
    const testing::BodyPositions now = positions(t);
    auto acceleration = [&](auto select) {
      auto velocity = [&](double time) {
        return rate([&](double tau) { return Eigen::Vector3d(select(positions(tau))); }, time);
      };
      return Eigen::Vector3d(rate(velocity, t));
    };
    // Platform.
    const Eigen::Vector3d a_cm =
        acceleration([](const testing::BodyPositions& b) { return b.p_cm_A; });
    auto H_cm = [&](double time) {
      const testing::BodyPositions b = positions(time);
      const Eigen::Matrix3d R_dot =
          rate([&](double tau) { return Eigen::Matrix3d(positions(tau).R_AB); }, time);
      const Eigen::Vector3d w = testing::Vee(R_dot * b.R_AB.transpose());
      return Eigen::Vector3d(b.R_AB * model.I_BBcm_B * b.R_AB.transpose() * w);
    };
    const Eigen::Vector3d H_cm_dot = rate(H_cm, t);
    const Eigen::Vector3d p_Bo_A = trajectory.Pose(t).head<3>();
    Eigen::Vector3d platform_force = model.platform_mass_kg * model.g_A + wrench.head<3>();
    Eigen::Vector3d platform_moment =
        wrench.tail<3>() - (now.p_cm_A - p_Bo_A).cross(wrench.head<3>());
    for (std::size_t i = 0; i < kLegCount; ++i) {
      const Eigen::Vector3d& f_Bi = sample.result.f_BiLeg_A[i];
      const Eigen::Vector3d p_Ai = model.hexapod.p_AoAi_A[i];
      const Eigen::Vector3d p_Bi = p_Bo_A + now.R_AB * model.hexapod.p_BoBi_B[i];
      platform_force -= f_Bi;
      platform_moment += (p_Bi - now.p_cm_A).cross(-f_Bi);
      // Leg, Newton.
      const Eigen::Vector3d a_cyl =
          acceleration([i](const testing::BodyPositions& b) { return b.p_cyl_A[i]; });
      const Eigen::Vector3d a_pis =
          acceleration([i](const testing::BodyPositions& b) { return b.p_pis_A[i]; });
      const Eigen::Vector3d leg_force = sample.result.f_AiLeg_A[i] + f_Bi +
                                        (leg.cylinder_mass_kg + leg.piston_mass_kg) * model.g_A -
                                        leg.cylinder_mass_kg * a_cyl - leg.piston_mass_kg * a_pis;
      worst_n = std::max(worst_n, leg_force.norm());
      EXPECT_LT(leg_force.norm(), 1e-6) << "leg " << i + 1 << " t " << t;
      // Leg, Euler about A_i.
      auto H_Ai = [&](double time) {
        const testing::BodyPositions b = positions(time);
        const Eigen::Vector3d v_cyl =
            rate([&](double tau) { return Eigen::Vector3d(positions(tau).p_cyl_A[i]); }, time);
        const Eigen::Vector3d v_pis =
            rate([&](double tau) { return Eigen::Vector3d(positions(tau).p_pis_A[i]); }, time);
        const Eigen::Vector3d s_dot =
            rate([&](double tau) { return Eigen::Vector3d(positions(tau).s_A[i]); }, time);
        return Eigen::Vector3d(
            leg.cylinder_mass_kg * (b.p_cyl_A[i] - p_Ai).cross(v_cyl) +
            leg.piston_mass_kg * (b.p_pis_A[i] - p_Ai).cross(v_pis) +
            transverse * b.s_A[i].cross(s_dot));
      };
      const Eigen::Vector3d leg_moment =
          (p_Bi - p_Ai).cross(f_Bi) +
          (now.p_cyl_A[i] - p_Ai).cross(leg.cylinder_mass_kg * model.g_A) +
          (now.p_pis_A[i] - p_Ai).cross(leg.piston_mass_kg * model.g_A) - rate(H_Ai, t);
      worst_Nm = std::max(worst_Nm, leg_moment.norm());
      EXPECT_LT(leg_moment.norm(), 1e-6) << "leg " << i + 1 << " t " << t;
      // Piston, along the leg.
      const Eigen::Vector3d& s = now.s_A[i];
      const double piston_axial = sample.result.actuator_force_n[static_cast<int>(i)] +
                                  s.dot(f_Bi) + leg.piston_mass_kg * s.dot(model.g_A) -
                                  leg.piston_mass_kg * s.dot(a_pis);
      worst_n = std::max(worst_n, std::abs(piston_axial));
      EXPECT_LT(std::abs(piston_axial), 1e-6) << "leg " << i + 1 << " t " << t;
    }
    worst_n = std::max(worst_n, (platform_force - model.platform_mass_kg * a_cm).norm());
    worst_Nm = std::max(worst_Nm, (platform_moment - H_cm_dot).norm());
    EXPECT_LT((platform_force - model.platform_mass_kg * a_cm).norm(), 1e-6) << "t " << t;
    EXPECT_LT((platform_moment - H_cm_dot).norm(), 1e-6) << "t " << t;
  }
  std::printf("momentum balances: worst force residual %.3e N, moment residual %.3e N m\n",
              worst_n, worst_Nm);
}

}  // namespace
}  // namespace teleop::dynamics

#pragma once
// Test helpers for the inverse dynamics: the thesis platform typed in from the reference
// numbers, seeded random smooth trajectories with analytic derivatives, and an energy function
// of the platform and its twelve limb bodies computed from positions alone (velocities by
// finite differences), independent of the Newton-Euler code under test.

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "teleop/dynamics/platform_model.hpp"
#include "teleop/kinematics/hexapod.hpp"
#include "thesis_platform.hpp"

namespace teleop::dynamics::testing {

using kinematics::PoseVector;
using kinematics::Vector6d;

using kinematics::testing::kDeg;
using kinematics::testing::Radians;
inline constexpr double kHomeHeight_m = kinematics::testing::kReferenceHomeHeight_m;

// Table 1 and the stated assumptions of platform-and-vehicle.md.
inline PlatformModel ThesisModel() {
  PlatformModel model;
  model.hexapod = kinematics::testing::ReferenceActuators();
  model.platform_mass_kg = 5.0;
  model.I_BBcm_B = Eigen::Vector3d(0.05127, 0.05466, 0.1046).asDiagonal();
  model.p_BoBcm_B.setZero();
  model.leg.cylinder_mass_kg = 1.0;
  model.leg.piston_mass_kg = 1.0;
  model.leg.cylinder_com_from_base_m = 0.25;
  model.leg.piston_com_from_platform_m = 0.25;
  model.leg.cylinder_transverse_inertia_kgm2 = 0.01;
  model.leg.piston_transverse_inertia_kgm2 = 0.01;
  model.g_A = {0.0, 0.0, -9.80665};
  return model;
}

inline PlatformModel MasslessLegs(PlatformModel model) {
  model.leg = LegModel{};
  return model;
}

inline PoseVector Home() {
  PoseVector home = PoseVector::Zero();
  home[2] = kHomeHeight_m;
  return home;
}

// A model with every term switched on and away from its symmetric values: a CoM offset, a
// full inertia matrix, unequal leg masses and inertias.
inline PlatformModel GenericModel(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  PlatformModel model = ThesisModel();
  model.p_BoBcm_B = {0.03 * unit(rng), 0.03 * unit(rng), 0.05 + 0.03 * unit(rng)};
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(3.0 * unit(rng), Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(1.5 * unit(rng), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(3.0 * unit(rng), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector3d moments{0.05 + 0.02 * unit(rng), 0.06 + 0.02 * unit(rng),
                                0.1 + 0.02 * unit(rng)};
  model.I_BBcm_B = rotation * moments.asDiagonal() * rotation.transpose();
  model.platform_mass_kg = 5.0 + 2.0 * unit(rng);
  model.leg.cylinder_mass_kg = 1.2 + 0.5 * unit(rng);
  model.leg.piston_mass_kg = 0.8 + 0.5 * unit(rng);
  model.leg.cylinder_com_from_base_m = 0.25 + 0.1 * unit(rng);
  model.leg.piston_com_from_platform_m = 0.2 + 0.1 * unit(rng);
  model.leg.cylinder_transverse_inertia_kgm2 = 0.012 + 0.005 * unit(rng);
  model.leg.piston_transverse_inertia_kgm2 = 0.008 + 0.005 * unit(rng);
  return model;
}

// R_AB = Rz(yaw) Ry(pitch) Rx(roll), built from angle-axis factors (not kinematics::RotationAB).
inline Eigen::Matrix3d Rotation(const PoseVector& X_AB) {
  return (Eigen::AngleAxisd(X_AB[5], Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(X_AB[4], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(X_AB[3], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A smooth trajectory: per pose axis a sum of three sines about the home pose.
class SmoothTrajectory {
 public:
  SmoothTrajectory(std::mt19937_64& rng, double translation_m, double rotation_rad)
      : centre_(Home()) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int axis = 0; axis < 6; ++axis) {
      const double scale = axis < 3 ? translation_m : rotation_rad;
      for (int k = 0; k < 3; ++k) {
        terms_[static_cast<std::size_t>(3 * axis + k)] = {
            scale * (0.2 + 0.2 * unit(rng)), 2.0 * std::numbers::pi * (0.2 + 2.0 * unit(rng)),
            2.0 * std::numbers::pi * unit(rng)};
      }
    }
  }

  PoseVector Pose(double t) const { return centre_ + Derivative(t, 0); }
  Vector6d Rate(double t) const { return Derivative(t, 1); }
  Vector6d Acceleration(double t) const { return Derivative(t, 2); }

 private:
  struct Term {
    double amplitude;
    double omega_rps;
    double phase_rad;
  };

  Vector6d Derivative(double t, int order) const {
    Vector6d value = Vector6d::Zero();
    for (int axis = 0; axis < 6; ++axis) {
      for (int k = 0; k < 3; ++k) {
        const Term& term = terms_[static_cast<std::size_t>(3 * axis + k)];
        const double angle = term.omega_rps * t + term.phase_rad;
        const double factor = term.amplitude * std::pow(term.omega_rps, order);
        // d^n/dt^n sin(x) = sin(x + n pi / 2).
        value[axis] += factor * std::sin(angle + order * 0.5 * std::numbers::pi);
      }
    }
    return value;
  }

  PoseVector centre_;
  std::array<Term, 18> terms_{};
};

// A point mass rigidly attached to the platform (for payload checks), at p_BoQ_B.
struct AttachedPointMass {
  double mass_kg = 0.0;
  Eigen::Vector3d p_BoQ_B = Eigen::Vector3d::Zero();
};

// The positions of every body, from the pose alone.
struct BodyPositions {
  Eigen::Vector3d p_cm_A;  // platform CoM
  Eigen::Matrix3d R_AB;
  std::array<Eigen::Vector3d, kLegCount> p_cyl_A;
  std::array<Eigen::Vector3d, kLegCount> p_pis_A;
  std::array<Eigen::Vector3d, kLegCount> s_A;
  std::vector<Eigen::Vector3d> p_extra_A;
};

inline BodyPositions Positions(const PlatformModel& model, const PoseVector& X_AB,
                               const std::vector<AttachedPointMass>& extra = {}) {
  BodyPositions bodies;
  bodies.R_AB = Rotation(X_AB);
  const Eigen::Vector3d p = X_AB.head<3>();
  bodies.p_cm_A = p + bodies.R_AB * model.p_BoBcm_B;
  for (std::size_t i = 0; i < kLegCount; ++i) {
    const Eigen::Vector3d a = model.hexapod.p_AoAi_A[i];
    const Eigen::Vector3d b = p + bodies.R_AB * model.hexapod.p_BoBi_B[i];
    const Eigen::Vector3d s = (b - a).normalized();
    bodies.s_A[i] = s;
    bodies.p_cyl_A[i] = a + model.leg.cylinder_com_from_base_m * s;
    bodies.p_pis_A[i] = b - model.leg.piston_com_from_platform_m * s;
  }
  for (const AttachedPointMass& mass : extra) {
    bodies.p_extra_A.push_back(p + bodies.R_AB * mass.p_BoQ_B);
  }
  return bodies;
}

// 8th-order central difference of f at t with step h: f may return any Eigen object or double.
template <typename F>
auto CentralDifference(const F& f, double t, double h) {
  using Value = std::decay_t<decltype(f(t))>;
  static constexpr std::array<double, 4> kWeights{4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0,
                                                  -1.0 / 280.0};
  Value sum = Value((f(t + h) - f(t - h)) * kWeights[0]);
  for (std::size_t k = 1; k < kWeights.size(); ++k) {
    const double offset = static_cast<double>(k + 1) * h;
    sum = Value(sum + (f(t + offset) - f(t - offset)) * kWeights[k]);
  }
  return Value(sum / h);
}

// The skew-symmetric part of M, as the vector w with [w]x = (M - M^T) / 2.
inline Eigen::Vector3d Vee(const Eigen::Matrix3d& M) {
  return 0.5 * Eigen::Vector3d(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
}

// Kinetic plus potential energy (J) of the platform, the twelve limb bodies and any extra
// point masses, at time t of a pose trajectory. Velocities come from finite differences of the
// positions; the limb angular speed is |s x s_dot| (no spin about the leg axis).
template <typename PoseOfTime>
double MechanicalEnergy(const PlatformModel& model, const PoseOfTime& pose_of_time, double t,
                        const std::vector<AttachedPointMass>& extra = {}, double h = 1e-3) {
  auto positions = [&](double time) { return Positions(model, pose_of_time(time), extra); };
  const BodyPositions now = positions(t);
  const Eigen::Vector3d& g = model.g_A;

  const Eigen::Vector3d v_cm =
      CentralDifference([&](double time) { return Eigen::Vector3d(positions(time).p_cm_A); },
                        t, h);
  const Eigen::Matrix3d R_dot = CentralDifference(
      [&](double time) { return Eigen::Matrix3d(positions(time).R_AB); }, t, h);
  const Eigen::Vector3d w = Vee(R_dot * now.R_AB.transpose());
  const Eigen::Matrix3d I_A = now.R_AB * model.I_BBcm_B * now.R_AB.transpose();
  double kinetic = 0.5 * model.platform_mass_kg * v_cm.squaredNorm() + 0.5 * w.dot(I_A * w);
  double potential = -model.platform_mass_kg * g.dot(now.p_cm_A);

  const LegModel& leg = model.leg;
  const double transverse =
      leg.cylinder_transverse_inertia_kgm2 + leg.piston_transverse_inertia_kgm2;
  for (std::size_t i = 0; i < kLegCount; ++i) {
    const Eigen::Vector3d v_cyl = CentralDifference(
        [&](double time) { return Eigen::Vector3d(positions(time).p_cyl_A[i]); }, t, h);
    const Eigen::Vector3d v_pis = CentralDifference(
        [&](double time) { return Eigen::Vector3d(positions(time).p_pis_A[i]); }, t, h);
    const Eigen::Vector3d s_dot = CentralDifference(
        [&](double time) { return Eigen::Vector3d(positions(time).s_A[i]); }, t, h);
    const Eigen::Vector3d w_leg = now.s_A[i].cross(s_dot);
    kinetic += 0.5 * leg.cylinder_mass_kg * v_cyl.squaredNorm() +
               0.5 * leg.piston_mass_kg * v_pis.squaredNorm() + 0.5 * transverse * w_leg.squaredNorm();
    potential -= leg.cylinder_mass_kg * g.dot(now.p_cyl_A[i]) +
                 leg.piston_mass_kg * g.dot(now.p_pis_A[i]);
  }
  for (std::size_t j = 0; j < extra.size(); ++j) {
    const Eigen::Vector3d v = CentralDifference(
        [&](double time) { return Eigen::Vector3d(positions(time).p_extra_A[j]); }, t, h);
    kinetic += 0.5 * extra[j].mass_kg * v.squaredNorm();
    potential -= extra[j].mass_kg * g.dot(now.p_extra_A[j]);
  }
  return kinetic + potential;
}

// Potential energy (J) at a pose: the static part of MechanicalEnergy.
inline double PotentialEnergy(const PlatformModel& model, const PoseVector& X_AB) {
  const BodyPositions bodies = Positions(model, X_AB);
  double potential = -model.platform_mass_kg * model.g_A.dot(bodies.p_cm_A);
  for (std::size_t i = 0; i < kLegCount; ++i) {
    potential -= model.leg.cylinder_mass_kg * model.g_A.dot(bodies.p_cyl_A[i]) +
                 model.leg.piston_mass_kg * model.g_A.dot(bodies.p_pis_A[i]);
  }
  return potential;
}

// Random static poses in a fraction of the Table 2 envelope.
inline PoseVector RandomPose(std::mt19937_64& rng, double translation_m = 0.08,
                             double rotation_rad = 15.0 * kDeg) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  PoseVector pose = Home();
  for (int axis = 0; axis < 3; ++axis) {
    pose[axis] += translation_m * unit(rng);
    pose[axis + 3] += rotation_rad * unit(rng);
  }
  return pose;
}

}  // namespace teleop::dynamics::testing

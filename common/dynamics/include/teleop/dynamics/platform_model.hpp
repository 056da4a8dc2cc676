#pragma once
/// @file
/// Mass properties of a Stewart platform for its rigid-body dynamics (thesis section 3.3):
/// the moving platform and six identical legs, each a cylinder on a universal joint at the
/// base and a piston on a spherical joint at the platform (after Tsai).
///
/// Frames as in teleop/kinematics/hexapod.hpp: base frame A (inertial, z up), platform frame B.
/// Units: SI (m, kg, kg m^2, m/s^2).

#include <Eigen/Core>

#include "teleop/core/units.hpp"
#include "teleop/kinematics/hexapod.hpp"

namespace teleop::dynamics {

/// One leg (all six are alike). Each body is axisymmetric about the leg axis with no inertia
/// about it, so the leg's spin about its own axis carries no energy and needs no torque; the
/// model takes the leg's angular velocity as omega_i = s_i x v_Bi / d_i (thesis eq. (18)).
struct LegModel {
  double cylinder_mass_kg = 0.0;             ///< m1
  double piston_mass_kg = 0.0;               ///< m2
  double cylinder_com_from_base_m = 0.0;     ///< e1: cylinder CoM from A_i, along the leg
  double piston_com_from_platform_m = 0.0;   ///< e2: piston CoM from B_i, back along the leg
  double cylinder_transverse_inertia_kgm2 = 0.0;  ///< about an axis across the leg through its CoM
  double piston_transverse_inertia_kgm2 = 0.0;    ///< likewise for the piston
};

/// Everything inverse dynamics needs. Plain data; validated where it is built (the config
/// loader), trusted here.
struct PlatformModel {
  /// Joint layout of the actuated legs: A_i in A, B_i in B.
  kinematics::Hexapod hexapod;
  /// Mass of the moving platform (with anything rigidly attached to it) (kg).
  double platform_mass_kg = 0.0;
  /// Inertia of the platform about its centre of mass Bcm, expressed in B (kg m^2).
  Eigen::Matrix3d I_BBcm_B = Eigen::Matrix3d::Zero();
  /// The platform's centre of mass Bcm, measured from B's origin, expressed in B (m).
  Eigen::Vector3d p_BoBcm_B = Eigen::Vector3d::Zero();
  LegModel leg;
  /// Gravitational acceleration, expressed in A (m/s^2).
  Eigen::Vector3d g_A{0.0, 0.0, -kStandardGravity_mps2};
};

/// Adds a rigid payload (a seated operator, a seat, a load) to the platform body: mass,
/// centre of mass and inertia combine by the parallel-axis theorem.
/// @param mass_kg payload mass, >= 0 (0 leaves the model unchanged).
/// @param p_BoPcm_B the payload's centre of mass from B's origin, in B (m).
/// @param I_PPcm_B the payload's inertia about its own centre of mass, in B (kg m^2).
/// Real-time safe.
void AddRigidPayload(PlatformModel& model, double mass_kg, const Eigen::Vector3d& p_BoPcm_B,
                     const Eigen::Matrix3d& I_PPcm_B) noexcept;

}  // namespace teleop::dynamics

#pragma once
/// @file
/// Inverse dynamics of a Stewart platform by the Newton-Euler method of the thesis' section
/// 3.3 (after Tsai and Do & Yang): from the platform's pose, twist and acceleration to the six
/// actuator forces. Pure: no IO, no allocation, constant cost; real-time safe (it is the
/// feed-forward of the 1 kHz leg PID).
///
/// Frames: A is the base frame (inertial, z up), B the platform frame (teleop/kinematics).
/// Conventions of the inputs, all expressed in A:
/// - twist `V_AB_A = [v_ABo_A; w_AB_A]`: velocity of B's origin Bo and angular velocity of B;
/// - acceleration `A_AB_A = [a_ABo_A; alpha_AB_A]`: acceleration of Bo (not of the centre of
///   mass: the model's CoM offset is handled inside) and angular acceleration of B;
/// - external wrench `F_Bo_A = [f_A; m_Bo_A]`: the resultant force that the surroundings (a
///   seated operator, a payload not in the model, a test rig) apply to the platform, and
///   their resultant moment about Bo; a force f applied at a platform point Q contributes
///   f to f_A and p_BoQ_A x f to m_Bo_A.
/// Units: SI (m, rad, s, kg, N, N m).

#include <array>

#include <Eigen/Core>
#include <Eigen/LU>

#include "teleop/dynamics/platform_model.hpp"
#include "teleop/kinematics/hexapod.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"

namespace teleop::dynamics {

using kinematics::Matrix6d;
using kinematics::PoseVector;
using kinematics::Vector6d;

/// How an inverse-dynamics evaluation ended.
enum class DynamicsStatus {
  kOk,        ///< forces computed
  kSingular,  ///< the leg Jacobian is singular at this pose: no finite forces hold it
};

/// Scratch storage, owned by the caller and reused from call to call (no allocation).
struct InverseDynamicsWorkspace {
  kinematics::LegSolution legs;
  /// J^T: column i is `[s_i; p_BoBi_A x s_i]`, the unit wrench of leg i at Bo.
  Matrix6d J_transpose = Matrix6d::Zero();
  Eigen::PartialPivLU<Matrix6d> lu{6};
};

/// The results of one evaluation.
struct InverseDynamicsResult {
  /// tau_i: the force each actuator exerts along its leg (N), positive pushing the legs
  /// apart (pushing the platform away from the base).
  Vector6d actuator_force_n = Vector6d::Zero();
  /// d_i, d_i_dot, d_i_ddot: leg lengths (m) and their rates (m/s, m/s^2).
  Vector6d leg_lengths_m = Vector6d::Zero();
  Vector6d leg_rates_mps = Vector6d::Zero();
  Vector6d leg_accelerations_mps2 = Vector6d::Zero();
  /// Joint reactions, expressed in A (N): the force the platform exerts on leg i's piston at
  /// the spherical joint B_i, and the force the base exerts on leg i's cylinder at the
  /// universal joint A_i. (The universal joint carries no moment in this model: the legs
  /// have no inertia about their axes.)
  std::array<Eigen::Vector3d, kLegCount> f_BiLeg_A{};
  std::array<Eigen::Vector3d, kLegCount> f_AiLeg_A{};
};

/// Solves the inverse dynamics at one instant.
/// @param model platform, legs and gravity.
/// @param X_AB pose `[x, y, z, roll, pitch, yaw]` (m, rad).
/// @param V_AB_A twist, @param A_AB_A acceleration, @param F_Bo_A external wrench on the
///        platform: see the file comment for their frames.
/// @param workspace scratch storage.
/// @param out the actuator forces and the rest; on kSingular its contents are unspecified.
/// Real-time safe.
[[nodiscard]] DynamicsStatus SolveInverseDynamics(const PlatformModel& model,
                                                  const PoseVector& X_AB, const Vector6d& V_AB_A,
                                                  const Vector6d& A_AB_A, const Vector6d& F_Bo_A,
                                                  InverseDynamicsWorkspace& workspace,
                                                  InverseDynamicsResult& out) noexcept;

/// The same without external wrench.
[[nodiscard]] DynamicsStatus SolveInverseDynamics(const PlatformModel& model,
                                                  const PoseVector& X_AB, const Vector6d& V_AB_A,
                                                  const Vector6d& A_AB_A,
                                                  InverseDynamicsWorkspace& workspace,
                                                  InverseDynamicsResult& out) noexcept;

/// SolveInverseDynamics reports kSingular when the smallest pivot of the LU factors of J^T
/// (partial pivoting) is below this fraction of the largest. The thesis platform stays above
/// about 0.1 inside its Table 2 envelope.
inline constexpr double kSingularPivotRatio = 1.0e-9;

}  // namespace teleop::dynamics

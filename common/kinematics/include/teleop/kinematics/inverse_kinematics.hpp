#pragma once
/// @file
/// Inverse kinematics of a hexapod (thesis section 3.1, eq. (1)-(3)) and its Jacobian.
/// Pure functions: no IO, no allocation, real-time safe.

#include <array>

#include <Eigen/Core>

#include "teleop/kinematics/hexapod.hpp"

namespace teleop::kinematics {

/// Everything inverse kinematics finds for one pose.
struct LegSolution {
  /// Leg vectors d_i = p + R_AB b_i - a_i, from A_i to B_i, expressed in A (m).
  std::array<Eigen::Vector3d, kLegCount> d_AiBi_A;
  /// Unit vectors s_i = d_i / |d_i| along each leg, expressed in A.
  std::array<Eigen::Vector3d, kLegCount> s_i_A;
  /// Platform joint positions relative to B's origin, R_AB b_i, expressed in A (m).
  std::array<Eigen::Vector3d, kLegCount> p_BoBi_A;
  /// Leg lengths |d_i| (m).
  LegLengths lengths_m;
  /// Whether each leg lies within [min_length_m, max_length_m].
  std::array<bool, kLegCount> within_limits;
  /// All legs within their limits.
  bool reachable = false;
};

/// Inverse kinematics for one pose. Real-time safe.
void SolveInverseKinematics(const Hexapod& hexapod, const PoseVector& X_AB, LegSolution& out) noexcept;

/// Leg lengths only (the cheap path). Real-time safe.
[[nodiscard]] LegLengths LegLengthsAt(const Hexapod& hexapod, const PoseVector& X_AB) noexcept;

/// The 6x6 Jacobian J with `leg_rates = J * [v_ABo_A; w_AB_A]`: the platform twist is the
/// linear velocity of B's origin and the angular velocity of B, both expressed in A.
/// Row i is `[s_i^T, (R_AB b_i x s_i)^T]`. Analytic. Real-time safe.
void LegJacobian(const LegSolution& legs, Matrix6d& J_out) noexcept;

/// Condition number (largest / smallest singular value) of a Jacobian; +infinity when the
/// smallest singular value is zero. Real-time safe (fixed-size SVD).
[[nodiscard]] double ConditionNumber(const Matrix6d& J) noexcept;

/// Above this condition number the pose is treated as singular: the leg rates no longer
/// determine the twist to better than about 1e-6 relative accuracy in double precision with
/// 1e-10 of noise. The thesis platform (J mixing m and rad) is at about 37 at home and stays
/// below about 50 at the poses of its Table 2 envelope that it can reach; its potentiometer
/// hexapod is at about 44 at home.
inline constexpr double kSingularConditionNumber = 1.0e6;

/// Whether a Jacobian is singular by kSingularConditionNumber.
[[nodiscard]] bool IsSingular(const Matrix6d& J) noexcept;

}  // namespace teleop::kinematics

#pragma once
/// @file
/// From the rates of a pose vector `[x, y, z, roll, pitch, yaw]` (ZYX Euler angles, see
/// teleop/kinematics/hexapod.hpp) to the twist and spatial acceleration that inverse dynamics
/// takes. Pure, real-time safe.

#include "teleop/kinematics/hexapod.hpp"

namespace teleop::dynamics {

/// Converts pose rates to the platform's motion in A.
/// @param X_AB pose `[x, y, z, roll, pitch, yaw]` (m, rad).
/// @param X_AB_dot its time derivative (m/s, rad/s).
/// @param X_AB_ddot its second time derivative (m/s^2, rad/s^2).
/// @param V_AB_A out: `[v_ABo_A; w_AB_A]`, the velocity of B's origin and the angular velocity
///        of B, both expressed in A (m/s, rad/s).
/// @param A_AB_A out: `[a_ABo_A; alpha_AB_A]`, their time derivatives in A (m/s^2, rad/s^2).
void PoseRatesToMotion(const kinematics::PoseVector& X_AB, const kinematics::Vector6d& X_AB_dot,
                       const kinematics::Vector6d& X_AB_ddot, kinematics::Vector6d& V_AB_A,
                       kinematics::Vector6d& A_AB_A) noexcept;

}  // namespace teleop::dynamics

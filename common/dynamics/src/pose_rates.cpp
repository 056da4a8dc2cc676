#include "teleop/dynamics/pose_rates.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace teleop::dynamics {

void PoseRatesToMotion(const kinematics::PoseVector& X_AB, const kinematics::Vector6d& X_AB_dot,
                       const kinematics::Vector6d& X_AB_ddot, kinematics::Vector6d& V_AB_A,
                       kinematics::Vector6d& A_AB_A) noexcept {
  // R_AB = Rz(yaw) Ry(pitch) Rx(roll): the yaw rate turns about z of A, the pitch rate about
  // the once-yawed y axis, the roll rate about the twice-turned x axis (B's x axis).
  const double pitch = X_AB[4];
  const double yaw = X_AB[5];
  const Eigen::Vector3d u_z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d u_y{-std::sin(yaw), std::cos(yaw), 0.0};
  const Eigen::Vector3d u_x{std::cos(yaw) * std::cos(pitch), std::sin(yaw) * std::cos(pitch),
                            -std::sin(pitch)};
  const double roll_dot = X_AB_dot[3];
  const double pitch_dot = X_AB_dot[4];
  const double yaw_dot = X_AB_dot[5];
  const Eigen::Vector3d w_zy = yaw_dot * u_z + pitch_dot * u_y;
  const Eigen::Vector3d w_AB_A = w_zy + roll_dot * u_x;
  // Each axis turns with the rotations before it: du_y/dt = (yaw_dot z) x u_y and
  // du_x/dt = w_zy x u_x.
  const Eigen::Vector3d alpha_AB_A =
      X_AB_ddot[5] * u_z + X_AB_ddot[4] * u_y + pitch_dot * (yaw_dot * u_z).cross(u_y) +
      X_AB_ddot[3] * u_x + roll_dot * w_zy.cross(u_x);
  V_AB_A << X_AB_dot.head<3>(), w_AB_A;
  A_AB_A << X_AB_ddot.head<3>(), alpha_AB_A;
}

}  // namespace teleop::dynamics

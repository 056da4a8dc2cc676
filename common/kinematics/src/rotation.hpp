#pragma once
// R_AB = Rz(yaw) * Ry(pitch) * Rx(roll) (thesis eq. 3.3.2-(1)), inline for the library's own
// hot paths: on inverse kinematics the call would cost a tenth of the work. RotationAB is
// this function for everyone else.

#include <cmath>

#include <Eigen/Core>

#include "teleop/kinematics/hexapod.hpp"

namespace teleop::kinematics::detail {

[[gnu::always_inline]] inline Eigen::Matrix3d Rotation(const PoseVector& X_AB) noexcept {
  const double cr = std::cos(X_AB[3]);
  const double sr = std::sin(X_AB[3]);
  const double cp = std::cos(X_AB[4]);
  const double sp = std::sin(X_AB[4]);
  const double cy = std::cos(X_AB[5]);
  const double sy = std::sin(X_AB[5]);
  Eigen::Matrix3d R_AB;
  R_AB << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,      //
      -sp, cp * sr, cp * cr;
  return R_AB;
}

}  // namespace teleop::kinematics::detail

#pragma once
// R_AB = Rz(yaw) * Ry(pitch) * Rx(roll) (thesis eq. 3.3.2-(1)), inline for the library's own
// hot paths: on inverse kinematics the call would cost a tenth of the work. RotationAB is
// this function for everyone else.

#include <cmath>

#include <Eigen/Core>

#include "teleop/kinematics/hexapod.hpp"

namespace teleop::kinematics::detail {

// The sines and cosines of a pose's roll, pitch and yaw.
struct EulerSines {
  double cr, sr, cp, sp, cy, sy;
};

[[gnu::always_inline]] inline EulerSines SinesOf(const PoseVector& X_AB) noexcept {
  return {std::cos(X_AB[3]), std::sin(X_AB[3]), std::cos(X_AB[4]),
          std::sin(X_AB[4]), std::cos(X_AB[5]), std::sin(X_AB[5])};
}

[[gnu::always_inline]] inline Eigen::Matrix3d Rotation(const EulerSines& t) noexcept {
  Eigen::Matrix3d R_AB;
  R_AB << t.cy * t.cp, t.cy * t.sp * t.sr - t.sy * t.cr, t.cy * t.sp * t.cr + t.sy * t.sr,  //
      t.sy * t.cp, t.sy * t.sp * t.sr + t.cy * t.cr, t.sy * t.sp * t.cr - t.cy * t.sr,      //
      -t.sp, t.cp * t.sr, t.cp * t.cr;
  return R_AB;
}

[[gnu::always_inline]] inline Eigen::Matrix3d Rotation(const PoseVector& X_AB) noexcept {
  return Rotation(SinesOf(X_AB));
}

}  // namespace teleop::kinematics::detail

#include "teleop/kinematics/home_pose.hpp"

#include <cmath>
#include <limits>

namespace teleop::kinematics {

double MidStrokeHeight(const Hexapod& hexapod) noexcept {
  const double mid_length_m = 0.5 * (hexapod.min_length_m + hexapod.max_length_m);
  double mean_span_squared = 0.0;
  for (std::size_t i = 0; i < kLegCount; ++i) {
    mean_span_squared += (hexapod.p_BoBi_B[i] - hexapod.p_AoAi_A[i]).head<2>().squaredNorm();
  }
  mean_span_squared /= kLegCount;
  const double height_squared = mid_length_m * mid_length_m - mean_span_squared;
  if (!(height_squared > 0.0)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return std::sqrt(height_squared);
}

PoseVector MidStrokeHome(const Hexapod& hexapod) noexcept {
  PoseVector home = PoseVector::Zero();
  home[2] = MidStrokeHeight(hexapod);
  return home;
}

}  // namespace teleop::kinematics

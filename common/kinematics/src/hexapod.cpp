#include "teleop/kinematics/hexapod.hpp"

#include <cmath>

#include "rotation.hpp"

namespace teleop::kinematics {

Hexapod MakeCircularHexapod(double base_radius_m,
                            const std::array<double, kLegCount>& base_angles_rad,
                            double platform_radius_m,
                            const std::array<double, kLegCount>& platform_angles_rad,
                            double min_length_m, double max_length_m) noexcept {
  Hexapod hexapod;
  for (int i = 0; i < kLegCount; ++i) {
    const auto leg = static_cast<std::size_t>(i);
    hexapod.p_AoAi_A[leg] = {base_radius_m * std::cos(base_angles_rad[leg]),
                             base_radius_m * std::sin(base_angles_rad[leg]), 0.0};
    hexapod.p_BoBi_B[leg] = {platform_radius_m * std::cos(platform_angles_rad[leg]),
                             platform_radius_m * std::sin(platform_angles_rad[leg]), 0.0};
  }
  hexapod.min_length_m = min_length_m;
  hexapod.max_length_m = max_length_m;
  return hexapod;
}

Eigen::Matrix3d RotationAB(const PoseVector& X_AB) noexcept { return detail::Rotation(X_AB); }

}  // namespace teleop::kinematics

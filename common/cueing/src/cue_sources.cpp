#include "teleop/cueing/cue_sources.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "teleop/core/setup_error.hpp"

namespace teleop::cueing {

VehicleCue CueFromImu(const std::array<double, 3>& specific_force_V_mps2,
                      const std::array<double, 3>& angular_rate_V_radps) noexcept {
  VehicleCue cue;
  for (Eigen::Index i = 0; i < 3; ++i) {
    cue.specific_force_V_mps2[i] = specific_force_V_mps2[static_cast<std::size_t>(i)];
    cue.angular_rate_V_radps[i] = angular_rate_V_radps[static_cast<std::size_t>(i)];
  }
  return cue;
}

std::string KinematicVehicleConfigError(const KinematicVehicleConfig& config) {
  const auto finite_positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!finite_positive(config.wheelbase_m)) return "wheelbase_m must be finite and > 0";
  if (!finite_positive(config.period_s)) return "period_s must be finite and > 0";
  if (!finite_positive(config.max_road_wheel_angle_rad) ||
      config.max_road_wheel_angle_rad >= std::numbers::pi / 2.0) {
    return "max_road_wheel_angle_rad must be > 0 and below 90 deg";
  }
  if (!FrequencyFitsPeriod(config.acceleration_corner_radps, config.period_s)) {
    return "acceleration_corner_radps must be finite, > 0 and at most a quarter of the sample "
           "rate";
  }
  return {};
}

KinematicVehicle MakeKinematicVehicle(const KinematicVehicleConfig& config) {
  if (std::string e = KinematicVehicleConfigError(config); !e.empty()) {
    throw SetupError("kinematic vehicle config: " + e);
  }
  KinematicVehicle model;
  model.config = config;
  model.derivative = FilteredDerivative(config.acceleration_corner_radps, config.period_s);
  return model;
}

KinematicCue KinematicVehicleStep(const KinematicVehicle& model, KinematicVehicleState& state,
                                  double speed_mps, double road_wheel_angle_rad) noexcept {
  KinematicCue out;
  out.cue.specific_force_V_mps2 = Eigen::Vector3d(0.0, 0.0, kStandardGravity_mps2);
  if (!std::isfinite(speed_mps) || !std::isfinite(road_wheel_angle_rad)) return out;
  if (!state.primed) {
    state.derivative = FilterRestingState(model.derivative, speed_mps);
    state.primed = true;
  }
  const double max_angle = model.config.max_road_wheel_angle_rad;
  const double curvature_pm =
      std::tan(std::clamp(road_wheel_angle_rad, -max_angle, max_angle)) / model.config.wheelbase_m;
  const double yaw_rate = speed_mps * curvature_pm;
  out.cue.specific_force_V_mps2.x() = FilterStep(model.derivative, state.derivative, speed_mps);
  out.cue.specific_force_V_mps2.y() = speed_mps * yaw_rate;
  out.cue.angular_rate_V_radps.z() = yaw_rate;
  out.valid = true;
  return out;
}

}  // namespace teleop::cueing

#pragma once
/// @file
/// Cue sources that need no road model: the vehicle's own IMU, and a kinematic vehicle
/// driven by the reported speed and road-wheel angle. Both give a VehicleCue in frame V
/// (x forward, y left, z up; see vehicle_cue.hpp). The third source, the half-car bump of the
/// thesis' section 4.5, is in half_car.hpp.

#include <array>
#include <string>

#include "teleop/core/units.hpp"
#include "teleop/cueing/filters.hpp"
#include "teleop/cueing/vehicle_cue.hpp"

namespace teleop::cueing {

/// (a) The measured motion: the vehicle state's IMU readings, already in V (accelerometer
/// specific force in m/s^2, gyro rate in rad/s), copied as they are. Whether they are usable
/// (finite, fresh) is for the washout to judge from IsFinite() and the caller's age check.
/// Real-time safe.
[[nodiscard]] VehicleCue CueFromImu(const std::array<double, 3>& specific_force_V_mps2,
                                    const std::array<double, 3>& angular_rate_V_radps) noexcept;

/// (b) A kinematic (bicycle) vehicle: no slip, reference point on the rear axle, level road.
/// Longitudinal acceleration is the speed's derivative, low-passed at
/// `acceleration_corner_radps` (a raw difference of a quantised speed is noise); lateral
/// acceleration is v^2 tan(delta) / L (positive left for a left turn, either direction of
/// travel); yaw rate is v tan(delta) / L (positive left). Specific force is then
/// (a_x, a_y, g); roll and pitch rates are zero.
struct KinematicVehicleConfig {
  double wheelbase_m = 1.605;  ///< Table 5
  /// Road-wheel angles beyond this are clamped: tan() must stay finite. The Table 5 turning
  /// radius gives about 30.7 deg; the default leaves a margin above it.
  double max_road_wheel_angle_rad = DegToRad(35.0);
  double acceleration_corner_radps = 10.0;
  /// The period at which speed and angle samples arrive (the vehicle state rate).
  double period_s = 0.01;
};

/// An empty string when valid, else one sentence naming the first bad value: wheelbase,
/// period and corner finite and > 0, the corner at most a quarter of the sample rate, the
/// angle limit in (0, 90 deg). Not real-time safe.
[[nodiscard]] std::string KinematicVehicleConfigError(const KinematicVehicleConfig& config);

struct KinematicVehicle {
  KinematicVehicleConfig config;
  FilterSection derivative{};
};

/// Throws SetupError on an invalid config. Not real-time safe.
[[nodiscard]] KinematicVehicle MakeKinematicVehicle(const KinematicVehicleConfig& config);

struct KinematicVehicleState {
  FilterSectionState derivative{};
  bool primed = false;  ///< the derivative filter has been started at rest on a first speed
};

struct KinematicCue {
  VehicleCue cue;
  /// False when an input was not finite: `cue` is then neutral (level, at rest) and the
  /// derivative filter is left untouched, so that it resumes on the next finite sample.
  bool valid = false;
};

/// One sample (call once per config.period_s): speed (m/s, positive forward) and road-wheel
/// angle (rad, positive left). The first finite sample starts the derivative at rest, so a
/// vehicle already moving at start-up gives no acceleration spike. Real-time safe.
[[nodiscard]] KinematicCue KinematicVehicleStep(const KinematicVehicle& model,
                                                KinematicVehicleState& state, double speed_mps,
                                                double road_wheel_angle_rad) noexcept;

}  // namespace teleop::cueing

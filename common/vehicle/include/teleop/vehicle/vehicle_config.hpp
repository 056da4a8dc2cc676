#pragma once
/// @file
/// The vehicle's configuration file (deploy/config/vehicle.yaml): Table 5 of the thesis and
/// the stated assumptions, loaded once into typed structs (error tier 2: a bad file throws
/// teleop::ConfigError naming the file, the line and the key; unknown and missing keys are
/// errors). Not real-time safe.

#include <filesystem>
#include <string>
#include <string_view>

#include "teleop/vehicle/motion_sensors.hpp"
#include "teleop/vehicle/range_sensors.hpp"
#include "teleop/vehicle/vehicle_model.hpp"

namespace teleop::vehicle {

/// Table 5 values that the physics does not use but the file records (for the footprint,
/// the documentation and comparisons).
struct VehicleBody {
  double length_m = 2.30;
  double width_m = 1.195;
  double height_m = 1.14;
  double ground_clearance_m = 0.10;
  double dry_mass_kg = 250.0;       ///< without batteries
  double turning_radius_m = 2.7;    ///< gives SteeringModel::max_road_wheel_angle_rad
};

/// Everything in vehicle.yaml. The defaults equal the shipped file.
struct VehicleConfig {
  VehicleModel model;
  VehicleBody body;
  ImuModel imu;
  WheelSpeedModel wheel_speeds;
  RangeSensorsModel ranges;
};

/// Loads and validates a vehicle configuration file. Throws teleop::ConfigError.
[[nodiscard]] VehicleConfig LoadVehicleConfig(const std::filesystem::path& path);

/// The same for text in memory; `source_name` stands for the file name in errors.
[[nodiscard]] VehicleConfig ParseVehicleConfig(std::string_view yaml_text,
                                               std::string source_name);

}  // namespace teleop::vehicle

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

/// Everything in vehicle.yaml. The defaults equal the shipped file.
struct VehicleConfig {
  VehicleModel model;
  VehicleBody body;
  ImuModel imu;
  WheelSpeedModel wheel_speeds;
  RangeSensorsModel ranges;
  /// The body's ride over bumps (road.hpp). Not in vehicle.yaml: the ride model's defaults,
  /// the thesis vehicle's (ride_model.hpp).
  RideModelConfig ride;
};

/// Loads and validates a vehicle configuration file. Throws teleop::ConfigError.
[[nodiscard]] VehicleConfig LoadVehicleConfig(const std::filesystem::path& path);

/// The same for text in memory; `source_name` stands for the file name in errors.
[[nodiscard]] VehicleConfig ParseVehicleConfig(std::string_view yaml_text,
                                               std::string source_name);

}  // namespace teleop::vehicle

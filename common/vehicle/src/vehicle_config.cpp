#include "teleop/vehicle/vehicle_config.hpp"

#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "teleop/core/config_reader.hpp"
#include "teleop/core/units.hpp"

namespace teleop::vehicle {
namespace {

NumberRange Positive() { return NumberRange::Positive(); }
NumberRange NonNegative() { return NumberRange::NonNegative(); }
// An efficiency or a similar fraction: (0, 1].
NumberRange Fraction() { return {0.0, 1.0, true, false}; }

Eigen::Vector2d ReadVector2(ConfigMap& map, std::string_view key,
                            NumberRange range = NumberRange::Any()) {
  const std::vector<double> values = map.Numbers(key, 2, range);
  return {values[0], values[1]};
}

Eigen::Vector3d ReadVector3(ConfigMap& map, std::string_view key) {
  const std::vector<double> values = map.Numbers(key, 3);
  return {values[0], values[1], values[2]};
}

void ReadBody(ConfigMap map, VehicleConfig& config) {
  VehicleBody& body = config.body;
  VehicleModel& model = config.model;
  body.length_m = map.Number("length_m", Positive());
  body.width_m = map.Number("width_m", Positive());
  body.height_m = map.Number("height_m", Positive());
  body.ground_clearance_m = map.Number("ground_clearance_m", NonNegative());
  body.dry_mass_kg = map.Number("dry_mass_kg", Positive());
  model.mass_kg = map.Number("mass_kg", Positive());
  if (model.mass_kg < body.dry_mass_kg) {
    map.Fail("mass_kg", "must be at least dry_mass_kg");
  }
  model.wheelbase_m = map.Number("wheelbase_m", Positive());
  if (model.wheelbase_m >= body.length_m) {
    map.Fail("wheelbase_m", "must be shorter than length_m");
  }
  model.track_front_m = map.Number("track_front_m", Positive());
  model.track_rear_m = map.Number("track_rear_m", Positive());
  body.rear_overhang_m = map.Number("rear_overhang_m", NonNegative());
  if (body.rear_overhang_m + model.wheelbase_m > body.length_m) {
    map.Fail("rear_overhang_m", "with wheelbase_m must fit within length_m");
  }
  map.Finish();
}

void ReadMotor(ConfigMap map, MotorModel& motor) {
  motor.rated_power_W = map.Number("rated_power_W", Positive());
  motor.rated_voltage_V = map.Number("rated_voltage_V", Positive());
  motor.rated_speed_radps = RpmToRadps(map.Number("rated_speed_rpm", Positive()));
  motor.peak_torque_Nm = map.Number("peak_torque_Nm", Positive());
  // The constant-torque segment must end at or before the rated speed.
  if (motor.peak_torque_Nm * motor.rated_speed_radps < motor.rated_power_W) {
    map.Fail("peak_torque_Nm", "must be at least the rated torque (rated power / rated speed)");
  }
  motor.no_load_speed_radps = RpmToRadps(map.Number("no_load_speed_rpm", Positive()));
  if (motor.no_load_speed_radps <= motor.rated_speed_radps) {
    map.Fail("no_load_speed_rpm", "must be above rated_speed_rpm");
  }
  motor.efficiency = map.Number("efficiency", Fraction());
  motor.speed_limit_taper_mps = map.Number("speed_limit_taper_mps", NonNegative());
  map.Finish();
}

void ReadBrake(ConfigMap map, BrakeModel& brake) {
  brake.cable_slack_m = map.Number("cable_slack_m", NonNegative());
  brake.cable_full_travel_m = map.Number("cable_full_travel_m", Positive());
  if (brake.cable_full_travel_m <= brake.cable_slack_m) {
    map.Fail("cable_full_travel_m", "must be longer than cable_slack_m");
  }
  brake.max_torque_Nm = map.Number("max_torque_Nm", Positive());
  brake.cable_max_rate_mps = map.Number("cable_max_rate_mps", Positive());
  brake.cable_time_constant_s = map.Number("cable_time_constant_s", NonNegative());
  brake.max_motor_current_A = map.Number("max_motor_current_A", NonNegative());
  map.Finish();
}

void ReadSteering(ConfigMap map, VehicleConfig& config) {
  SteeringModel& steering = config.model.steering;
  config.body.turning_radius_m = map.Number("turning_radius_m", Positive());
  // The kinematic bicycle's radius at the rear-axle centre: R = L / tan(delta).
  steering.max_road_wheel_angle_rad =
      std::atan(config.model.wheelbase_m / config.body.turning_radius_m);
  steering.max_rate_radps = map.Number("max_rate_radps", Positive());
  steering.time_constant_s = map.Number("time_constant_s", NonNegative());
  steering.motor_current_per_rad_A = map.Number("motor_current_per_rad_A", NonNegative());
  steering.max_motor_current_A = map.Number("max_motor_current_A", NonNegative());
  map.Finish();
}

void ReadImu(ConfigMap map, ImuModel& imu) {
  imu.p_VoI_V_m = ReadVector2(map, "position_m");
  imu.accel_bias_mps2 = ReadVector3(map, "accel_bias_mps2");
  imu.gyro_bias_radps = ReadVector3(map, "gyro_bias_radps");
  imu.accel_noise_sigma_mps2 = map.Number("accel_noise_sigma_mps2", NonNegative());
  imu.gyro_noise_sigma_radps = map.Number("gyro_noise_sigma_radps", NonNegative());
  imu.accel_full_scale_mps2 = map.Number("accel_full_scale_mps2", Positive());
  imu.gyro_full_scale_radps = map.Number("gyro_full_scale_radps", Positive());
  map.Finish();
}

SensorMount ReadMount(ConfigMap& map) {
  SensorMount mount;
  mount.p_VoS_V_m = ReadVector2(map, "position_m");
  mount.yaw_VS_rad = DegToRad(map.Number("yaw_deg", NumberRange::Closed(-180.0, 180.0)));
  return mount;
}

void ReadRangeLimits(ConfigMap& map, double& min_range_m, double& max_range_m) {
  min_range_m = map.Number("min_range_m", NonNegative());
  max_range_m = map.Number("max_range_m", Positive());
  if (max_range_m <= min_range_m) {
    map.Fail("max_range_m", "must be above min_range_m");
  }
}

void ReadLaser(ConfigMap map, LaserModel& laser) {
  laser.mount = ReadMount(map);
  ReadRangeLimits(map, laser.min_range_m, laser.max_range_m);
  laser.noise_sigma_m = map.Number("noise_sigma_m", NonNegative());
  map.Finish();
}

void ReadUltrasonic(ConfigMap map, RangeSensorsModel& ranges) {
  UltrasonicModel& ultrasonic = ranges.ultrasonic;
  ReadRangeLimits(map, ultrasonic.min_range_m, ultrasonic.max_range_m);
  ultrasonic.cone_half_angle_rad = DegToRad(
      map.Number("cone_half_angle_deg", NumberRange{0.0, 90.0, false, true}));
  ultrasonic.cone_rays = static_cast<int>(map.Integer("cone_rays", 1, 64));
  ultrasonic.noise_sigma_m = map.Number("noise_sigma_m", NonNegative());
  constexpr std::array<std::string_view, kUltrasonicCount> kNames{"front_left", "front_right",
                                                                  "rear_left", "rear_right"};
  for (std::size_t i = 0; i < kUltrasonicCount; ++i) {
    ConfigMap mount_map = map.Map(kNames[i]);
    ranges.ultrasonic_mounts[i] = ReadMount(mount_map);
    mount_map.Finish();
  }
  map.Finish();
}

VehicleConfig ReadConfig(ConfigMap root) {
  VehicleConfig config;
  VehicleModel& model = config.model;
  ReadBody(root.Map("body"), config);
  {
    ConfigMap tyres = root.Map("tyres");
    model.wheel_rolling_radius_m = tyres.Number("rolling_radius_m", Positive());
    model.rolling_resistance_coefficient =
        tyres.Number("rolling_resistance_coefficient", NonNegative());
    tyres.Finish();
  }
  {
    ConfigMap aero = root.Map("aero");
    model.drag_area_m2 = aero.Number("drag_area_m2", NonNegative());
    model.air_density_kgpm3 = aero.Number("air_density_kgpm3", NonNegative());
    aero.Finish();
  }
  {
    ConfigMap battery = root.Map("battery");
    model.battery.open_circuit_voltage_V = battery.Number("voltage_V", Positive());
    model.battery.capacity_Ah = battery.Number("capacity_Ah", Positive());
    model.battery.internal_resistance_ohm = battery.Number("internal_resistance_ohm", NonNegative());
    battery.Finish();
  }
  ReadMotor(root.Map("motor"), model.motor);
  {
    ConfigMap transmission = root.Map("transmission");
    model.transmission.gear_ratio = transmission.Number("gear_ratio", Positive());
    model.transmission.efficiency = transmission.Number("efficiency", Fraction());
    transmission.Finish();
  }
  ReadBrake(root.Map("brake"), model.brake);
  ReadSteering(root.Map("steering"), config);
  ReadImu(root.Map("imu"), config.imu);
  {
    ConfigMap wheel_speeds = root.Map("wheel_speeds");
    config.wheel_speeds.noise_sigma_mps = wheel_speeds.Number("noise_sigma_mps", NonNegative());
    config.wheel_speeds.full_scale_mps = wheel_speeds.Number("full_scale_mps", Positive());
    wheel_speeds.Finish();
  }
  ReadLaser(root.Map("laser"), config.ranges.laser);
  ReadUltrasonic(root.Map("ultrasonic"), config.ranges);
  root.Finish();
  return config;
}

}  // namespace

VehicleConfig ParseVehicleConfig(std::string_view yaml_text, std::string source_name) {
  return ReadConfig(ConfigMap::LoadString(yaml_text, std::move(source_name)));
}

VehicleConfig LoadVehicleConfig(const std::filesystem::path& path) {
  return ReadConfig(ConfigMap::LoadFile(path));
}

}  // namespace teleop::vehicle

// The vehicle configuration file: the shipped file holds Table 5 and equals the defaults;
// bad files are rejected with file, line and key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "config_error.hpp"
#include "teleop/core/config_reader.hpp"
#include "teleop/vehicle/vehicle_config.hpp"

namespace teleop::vehicle {
namespace {

const std::string kConfigPath = std::string{TELEOP_SOURCE_DIR} + "/deploy/config/vehicle.yaml";

std::string ShippedText() {
  std::ifstream file(kConfigPath);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// The 1-based line of the first occurrence of `needle` in the shipped file.
int LineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

void ExpectError(const std::string& text, int line, const std::string& key) {
  SCOPED_TRACE(key);
  test::ExpectConfigError([&] { (void)ParseVehicleConfig(text, "vehicle.yaml"); }, "vehicle.yaml",
                          line, key);
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(VehicleConfigTest, ShippedFileHoldsTable5AndTheAssumptions) {
  const VehicleConfig c = LoadVehicleConfig(kConfigPath);
  EXPECT_EQ(c.body.length_m, 2.30);
  EXPECT_EQ(c.body.width_m, 1.195);
  EXPECT_EQ(c.body.height_m, 1.14);
  EXPECT_EQ(c.body.ground_clearance_m, 0.10);
  EXPECT_EQ(c.body.dry_mass_kg, 250.0);
  EXPECT_EQ(c.body.turning_radius_m, 2.7);
  EXPECT_EQ(c.model.mass_kg, 350.0);
  EXPECT_EQ(c.model.wheelbase_m, 1.605);
  EXPECT_EQ(c.model.track_front_m, 0.925);
  EXPECT_EQ(c.model.track_rear_m, 0.985);
  EXPECT_EQ(c.model.wheel_rolling_radius_m, 0.229);
  EXPECT_EQ(c.model.transmission.gear_ratio, 12.3);
  EXPECT_EQ(c.model.battery.open_circuit_voltage_V, 48.0);
  EXPECT_EQ(c.model.battery.capacity_Ah, 21.0);
  EXPECT_EQ(c.model.motor.rated_power_W, 2200.0);
  EXPECT_EQ(c.model.motor.rated_voltage_V, 48.0);
  EXPECT_NEAR(c.model.motor.rated_speed_radps, 2800.0 * 2.0 * std::numbers::pi / 60.0, 1e-12);
  EXPECT_NEAR(c.model.steering.max_road_wheel_angle_rad, std::atan(1.605 / 2.7), 1e-15);
  EXPECT_EQ(c.ranges.ultrasonic.min_range_m, 0.2);
  EXPECT_EQ(c.ranges.ultrasonic.max_range_m, 5.0);
}

TEST(VehicleConfigTest, ShippedFileEqualsTheDefaults) {
  const VehicleConfig c = LoadVehicleConfig(kConfigPath);
  const VehicleConfig d;
  constexpr double kTol = 1e-12;  // degrees and rpm convert with rounding
  const VehicleModel& a = c.model;
  const VehicleModel& b = d.model;
  EXPECT_EQ(c.body.rear_overhang_m, d.body.rear_overhang_m);
  EXPECT_EQ(a.rolling_resistance_coefficient, b.rolling_resistance_coefficient);
  EXPECT_EQ(a.drag_area_m2, b.drag_area_m2);
  EXPECT_EQ(a.air_density_kgpm3, b.air_density_kgpm3);
  EXPECT_EQ(a.gravity_mps2, b.gravity_mps2);
  EXPECT_NEAR(a.motor.no_load_speed_radps, b.motor.no_load_speed_radps, kTol);
  EXPECT_NEAR(a.motor.rated_speed_radps, b.motor.rated_speed_radps, kTol);
  EXPECT_EQ(a.motor.peak_torque_Nm, b.motor.peak_torque_Nm);
  EXPECT_EQ(a.motor.efficiency, b.motor.efficiency);
  EXPECT_EQ(a.motor.speed_limit_taper_mps, b.motor.speed_limit_taper_mps);
  EXPECT_EQ(a.transmission.efficiency, b.transmission.efficiency);
  EXPECT_EQ(a.brake.cable_slack_m, b.brake.cable_slack_m);
  EXPECT_EQ(a.brake.cable_full_travel_m, b.brake.cable_full_travel_m);
  EXPECT_EQ(a.brake.max_torque_Nm, b.brake.max_torque_Nm);
  EXPECT_EQ(a.brake.cable_max_rate_mps, b.brake.cable_max_rate_mps);
  EXPECT_EQ(a.brake.cable_time_constant_s, b.brake.cable_time_constant_s);
  EXPECT_EQ(a.brake.max_motor_current_A, b.brake.max_motor_current_A);
  EXPECT_NEAR(a.steering.max_road_wheel_angle_rad, b.steering.max_road_wheel_angle_rad, kTol);
  EXPECT_EQ(a.steering.max_rate_radps, b.steering.max_rate_radps);
  EXPECT_EQ(a.steering.time_constant_s, b.steering.time_constant_s);
  EXPECT_EQ(a.steering.motor_current_per_rad_A, b.steering.motor_current_per_rad_A);
  EXPECT_EQ(a.steering.max_motor_current_A, b.steering.max_motor_current_A);
  EXPECT_EQ(a.battery.internal_resistance_ohm, b.battery.internal_resistance_ohm);
  EXPECT_EQ(c.imu.p_VoI_V_m, d.imu.p_VoI_V_m);
  EXPECT_EQ(c.imu.accel_bias_mps2, d.imu.accel_bias_mps2);
  EXPECT_EQ(c.imu.gyro_bias_radps, d.imu.gyro_bias_radps);
  EXPECT_EQ(c.imu.accel_noise_sigma_mps2, d.imu.accel_noise_sigma_mps2);
  EXPECT_EQ(c.imu.gyro_noise_sigma_radps, d.imu.gyro_noise_sigma_radps);
  EXPECT_EQ(c.imu.accel_full_scale_mps2, d.imu.accel_full_scale_mps2);
  EXPECT_EQ(c.imu.gyro_full_scale_radps, d.imu.gyro_full_scale_radps);
  EXPECT_EQ(c.wheel_speeds.noise_sigma_mps, d.wheel_speeds.noise_sigma_mps);
  EXPECT_EQ(c.wheel_speeds.full_scale_mps, d.wheel_speeds.full_scale_mps);
  EXPECT_EQ(c.ranges.laser.mount.p_VoS_V_m, d.ranges.laser.mount.p_VoS_V_m);
  EXPECT_NEAR(c.ranges.laser.mount.yaw_VS_rad, d.ranges.laser.mount.yaw_VS_rad, kTol);
  EXPECT_EQ(c.ranges.laser.min_range_m, d.ranges.laser.min_range_m);
  EXPECT_EQ(c.ranges.laser.max_range_m, d.ranges.laser.max_range_m);
  EXPECT_EQ(c.ranges.laser.noise_sigma_m, d.ranges.laser.noise_sigma_m);
  EXPECT_NEAR(c.ranges.ultrasonic.cone_half_angle_rad, d.ranges.ultrasonic.cone_half_angle_rad,
              kTol);
  EXPECT_EQ(c.ranges.ultrasonic.cone_rays, d.ranges.ultrasonic.cone_rays);
  EXPECT_EQ(c.ranges.ultrasonic.noise_sigma_m, d.ranges.ultrasonic.noise_sigma_m);
  for (std::size_t i = 0; i < kUltrasonicCount; ++i) {
    EXPECT_EQ(c.ranges.ultrasonic_mounts[i].p_VoS_V_m, d.ranges.ultrasonic_mounts[i].p_VoS_V_m);
    EXPECT_NEAR(c.ranges.ultrasonic_mounts[i].yaw_VS_rad, d.ranges.ultrasonic_mounts[i].yaw_VS_rad,
                kTol);
  }
}

TEST(VehicleConfigTest, RejectsBadFilesNamingLineAndKey) {
  const std::string good = ShippedText();
  ASSERT_FALSE(good.empty());
  const int mass_line = LineOf(good, "  mass_kg: 350");
  ExpectError(Replace(good, "  mass_kg: 350", "  mass_kg: -350"), mass_line, "body.mass_kg");
  ExpectError(Replace(good, "  mass_kg: 350", "  mass_kg: 200"), mass_line, "body.mass_kg");
  ExpectError(Replace(good, "  mass_kg: 350", "  mass_kg: heavy"), mass_line, "body.mass_kg");
  // A misspelt key is named as the unknown key it is, at its own line.
  ExpectError(Replace(good, "  mass_kg: 350", "  mass_kgs: 350"), mass_line, "body.mass_kgs");
  ExpectError(Replace(good, "  mass_kg: 350", "  mass_kg: 350\n  colour: red"), mass_line + 1,
              "body.colour");
  const int peak_line = LineOf(good, "  peak_torque_Nm: 15");
  ExpectError(Replace(good, "  peak_torque_Nm: 15", "  peak_torque_Nm: 5"), peak_line,
              "motor.peak_torque_Nm");
  const int no_load_line = LineOf(good, "  no_load_speed_rpm: 2850");
  ExpectError(Replace(good, "  no_load_speed_rpm: 2850", "  no_load_speed_rpm: 2700"),
              no_load_line, "motor.no_load_speed_rpm");
  const int slack_line = LineOf(good, "  cable_full_travel_m: 0.05");
  ExpectError(Replace(good, "  cable_full_travel_m: 0.05", "  cable_full_travel_m: 0.004"),
              slack_line, "brake.cable_full_travel_m");
  const int rays_line = LineOf(good, "  cone_rays: 5");
  ExpectError(Replace(good, "  cone_rays: 5", "  cone_rays: 0"), rays_line,
              "ultrasonic.cone_rays");
  const int bias_line = LineOf(good, "  accel_bias_mps2: [");
  ExpectError(Replace(good, "[0.02, -0.015, 0.03]", "[0.02, -0.015]"), bias_line,
              "imu.accel_bias_mps2");
  const int mount_line = LineOf(good, "  rear_left: {");
  ExpectError(Replace(good, "rear_left: {position_m: [-0.35, 0.45], yaw_deg: 170}",
                      "rear_left: {position_m: [-0.35, 0.45], yaw_deg: 170, pitch_deg: 0}"),
              mount_line, "ultrasonic.rear_left.pitch_deg");
  const int efficiency_line = LineOf(good, "  efficiency: 0.95");
  ExpectError(Replace(good, "  efficiency: 0.95", "  efficiency: 1.5"), efficiency_line,
              "transmission.efficiency");
  // A missing key: the error points at its mapping (whose line is that of its first key).
  const int tyres_line = LineOf(good, "tyres:");
  ExpectError(Replace(good, "  rolling_radius_m: 0.229 ", "  # "), tyres_line + 2,
              "tyres.rolling_radius_m");
}

TEST(VehicleConfigTest, MissingFileIsAnErrorNamingIt) {
  try {
    (void)LoadVehicleConfig("/nonexistent/vehicle.yaml");
    ADD_FAILURE();
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.file(), "/nonexistent/vehicle.yaml");
  }
}

}  // namespace
}  // namespace teleop::vehicle

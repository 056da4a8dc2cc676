// The IMU and the wheel-speed sensors: known values, noise statistics, garbage.
#include <gtest/gtest.h>

#include <cmath>

#include "teleop/core/units.hpp"
#include "teleop/vehicle/motion_sensors.hpp"
#include "teleop/vehicle/vehicle_model.hpp"

namespace teleop::vehicle {
namespace {

ImuModel NoiselessImu() {
  ImuModel imu;
  imu.accel_noise_sigma_mps2 = 0.0;
  imu.gyro_noise_sigma_radps = 0.0;
  return imu;
}

// A state in a steady turn at full lock, reached by driving the model (the controller's speed
// limit holds the speed steady).
VehicleState SteadyTurn(const VehicleModel& m) {
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  ActuatorInputs in;
  in.direction = DriveDirection::kForward;
  in.throttle = 1.0;
  in.speed_limit_mps = 2.0;
  in.road_wheel_angle_setpoint_rad = m.steering.max_road_wheel_angle_rad;
  for (int i = 0; i < 4000; ++i) {
    StepVehicle(m, in, 0.005, state);
  }
  return state;
}

TEST(ImuTest, AtRestReadsPlusGOnZPlusBias) {
  const VehicleModel m;
  const ImuModel imu = NoiselessImu();
  NoiseSource noise(1);
  const ImuReading reading = MeasureImu(imu, RestState(m, 3.0, 4.0, 1.0), SensorFault::kNone, noise);
  ASSERT_TRUE(reading.valid);
  EXPECT_DOUBLE_EQ(reading.specific_force_V_mps2.x(), imu.accel_bias_mps2.x());
  EXPECT_DOUBLE_EQ(reading.specific_force_V_mps2.y(), imu.accel_bias_mps2.y());
  EXPECT_DOUBLE_EQ(reading.specific_force_V_mps2.z(), 9.80665 + imu.accel_bias_mps2.z());
  EXPECT_EQ(reading.w_WV_V_radps, imu.gyro_bias_radps);
}

TEST(ImuTest, NoiseHasItsSigmaAndTheBiasAsMean) {
  const VehicleModel m;
  const ImuModel imu;  // the defaults: noise on
  NoiseSource noise(42);
  const VehicleState rest = RestState(m, 0.0, 0.0, 0.0);
  constexpr int kSamples = 40000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Vector3d f = MeasureImu(imu, rest, SensorFault::kNone, noise).specific_force_V_mps2;
    sum += f;
    sum_sq += f.cwiseProduct(f);
  }
  const Eigen::Vector3d mean = sum / kSamples;
  const Eigen::Vector3d expected_mean = imu.accel_bias_mps2 + Eigen::Vector3d{0, 0, 9.80665};
  for (int axis = 0; axis < 3; ++axis) {
    // 5 standard errors of the mean.
    EXPECT_NEAR(mean[axis], expected_mean[axis], 5.0 * 0.02 / std::sqrt(kSamples));
    const double variance = sum_sq[axis] / kSamples - mean[axis] * mean[axis];
    EXPECT_NEAR(std::sqrt(variance), 0.02, 0.02 * 0.02);
  }
  // Seeded: the same seed gives the same readings.
  NoiseSource a(9);
  NoiseSource b(9);
  EXPECT_EQ(MeasureImu(imu, rest, SensorFault::kNone, a).specific_force_V_mps2,
            MeasureImu(imu, rest, SensorFault::kNone, b).specific_force_V_mps2);
}

TEST(ImuTest, SteadyTurnReadsCentripetalAcceleration) {
  const VehicleModel m;
  const VehicleState state = SteadyTurn(m);
  ASSERT_NEAR(state.yaw_accel_radps2, 0.0, 1e-9);
  ASSERT_NEAR(state.longitudinal_accel_mps2, 0.0, 1e-9);
  const double v = state.speed_mps;
  const double radius = 2.7;
  ImuModel imu = NoiselessImu();
  imu.accel_bias_mps2.setZero();
  imu.gyro_bias_radps.setZero();
  imu.p_VoI_V_m = {0.0, 0.0};
  NoiseSource noise(1);
  ImuReading reading = MeasureImu(imu, state, SensorFault::kNone, noise);
  EXPECT_NEAR(reading.specific_force_V_mps2.y(), v * v / radius, 1e-9);
  EXPECT_NEAR(reading.specific_force_V_mps2.x(), 0.0, 1e-9);
  EXPECT_NEAR(reading.w_WV_V_radps.z(), v / radius, 1e-9);

  // Mounted 0.8 m ahead of the rear axle: the centripetal acceleration points at the turn's
  // centre (0, R) in V, so x reads -r^2 p_x and y still reads v^2/R.
  imu.p_VoI_V_m = {0.8, 0.0};
  reading = MeasureImu(imu, state, SensorFault::kNone, noise);
  const double r = v / radius;
  EXPECT_NEAR(reading.specific_force_V_mps2.x(), -r * r * 0.8, 1e-9);
  EXPECT_NEAR(reading.specific_force_V_mps2.y(), v * v / radius, 1e-9);
  const double point_radius = std::hypot(radius, 0.8);
  EXPECT_NEAR(reading.specific_force_V_mps2.head<2>().norm(), r * r * point_radius, 1e-9);
}

TEST(ImuTest, SaturatesAtFullScale) {
  const VehicleModel m;
  ImuModel imu = NoiselessImu();
  imu.accel_full_scale_mps2 = 5.0;
  NoiseSource noise(1);
  const ImuReading reading = MeasureImu(imu, RestState(m, 0, 0, 0), SensorFault::kNone, noise);
  EXPECT_EQ(reading.specific_force_V_mps2.z(), 5.0);
}

TEST(ImuTest, GarbageFaultReadsRandomValuesWithinFullScale) {
  const VehicleModel m;
  const ImuModel imu;
  NoiseSource noise(3);
  const VehicleState rest = RestState(m, 0, 0, 0);
  double max_abs_difference = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const ImuReading reading = MeasureImu(imu, rest, SensorFault::kGarbage, noise);
    ASSERT_TRUE(reading.valid) << "garbage looks valid: that is what makes it garbage";
    for (int axis = 0; axis < 3; ++axis) {
      ASSERT_LE(std::abs(reading.specific_force_V_mps2[axis]), imu.accel_full_scale_mps2);
      ASSERT_LE(std::abs(reading.w_WV_V_radps[axis]), imu.gyro_full_scale_radps);
    }
    max_abs_difference =
        std::max(max_abs_difference, std::abs(reading.specific_force_V_mps2.z() - 9.80665));
  }
  EXPECT_GT(max_abs_difference, 20.0) << "far from the truth, not noise";
}

TEST(WheelSpeedTest, StraightAllWheelsReadTheSpeed) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0, 0, 0);
  state.speed_mps = 3.0;
  const WheelSpeeds speeds = ComputeWheelSpeeds(m, state);
  EXPECT_EQ(speeds.front_left_mps, 3.0);
  EXPECT_EQ(speeds.front_right_mps, 3.0);
  EXPECT_EQ(speeds.rear_left_mps, 3.0);
  EXPECT_EQ(speeds.rear_right_mps, 3.0);
}

TEST(WheelSpeedTest, InATurnEachWheelMovesAsItsDistanceFromTheTurnCentre) {
  const VehicleModel m;
  const VehicleState state = SteadyTurn(m);
  const double r = state.yaw_rate_radps;
  // The instantaneous centre of rotation is at (0, R) in V.
  const Eigen::Vector2d centre{0.0, state.speed_mps / r};
  auto expected = [&](double x, double y) { return r * (Eigen::Vector2d{x, y} - centre).norm(); };
  const WheelSpeeds speeds = ComputeWheelSpeeds(m, state);
  EXPECT_NEAR(speeds.front_left_mps, expected(1.605, 0.4625), 1e-9);
  EXPECT_NEAR(speeds.front_right_mps, expected(1.605, -0.4625), 1e-9);
  EXPECT_NEAR(speeds.rear_left_mps, expected(0.0, 0.4925), 1e-9);
  EXPECT_NEAR(speeds.rear_right_mps, expected(0.0, -0.4925), 1e-9);
  EXPECT_LT(speeds.rear_left_mps, speeds.rear_right_mps) << "left turn: inner wheel slower";
  EXPECT_GT(speeds.front_left_mps, speeds.rear_left_mps) << "front wheels run wider";

  VehicleState reverse = state;
  reverse.speed_mps = -state.speed_mps;
  reverse.yaw_rate_radps = -r;
  EXPECT_NEAR(ComputeWheelSpeeds(m, reverse).front_left_mps, -speeds.front_left_mps, 1e-12);
}

TEST(WheelSpeedTest, MeasuredSpeedsAddNoiseOrGarbage) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0, 0, 0);
  state.speed_mps = 2.0;
  const WheelSpeedModel sensor;
  NoiseSource noise(5);
  const WheelSpeeds measured = MeasureWheelSpeeds(sensor, m, state, SensorFault::kNone, noise);
  EXPECT_NEAR(measured.rear_left_mps, 2.0, 5.0 * sensor.noise_sigma_mps);
  EXPECT_NE(measured.rear_left_mps, 2.0);
  double spread = 0.0;
  for (int i = 0; i < 200; ++i) {
    const WheelSpeeds garbage = MeasureWheelSpeeds(sensor, m, state, SensorFault::kGarbage, noise);
    ASSERT_LE(std::abs(garbage.front_right_mps), sensor.full_scale_mps);
    spread = std::max(spread, std::abs(garbage.front_right_mps - 2.0));
  }
  EXPECT_GT(spread, 4.0);
}

TEST(NoiseSourceTest, UniformAndGaussianAreSane) {
  NoiseSource noise(123);
  double sum = 0.0;
  double sum_sq = 0.0;
  constexpr int kSamples = 100000;
  for (int i = 0; i < kSamples; ++i) {
    const double u = noise.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double g = noise.Gaussian();
    sum += g;
    sum_sq += g * g;
  }
  EXPECT_NEAR(sum / kSamples, 0.0, 5.0 / std::sqrt(kSamples));
  EXPECT_NEAR(sum_sq / kSamples, 1.0, 0.02);
}

}  // namespace
}  // namespace teleop::vehicle

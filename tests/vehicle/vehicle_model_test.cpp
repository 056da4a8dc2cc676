// Physics of the simulated vehicle: top speed, coast-down, brakes, steering, the bicycle's
// turning radius, the electrical side, and safe handling of not-finite inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "teleop/vehicle/noise_source.hpp"
#include "teleop/vehicle/vehicle_model.hpp"

namespace teleop::vehicle {
namespace {

constexpr double kDt_s = 0.005;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void RunFor(const VehicleModel& model, const ActuatorInputs& inputs, double duration_s,
         VehicleState& state) {
  const int steps = static_cast<int>(std::lround(duration_s / kDt_s));
  for (int i = 0; i < steps; ++i) {
    StepVehicle(model, inputs, kDt_s, state);
  }
}

// Resistive force (rolling + drag) at a forward speed, written out from the model's numbers.
double Resistance_n(const VehicleModel& m, double v) {
  return m.rolling_resistance_coefficient * m.mass_kg * m.gravity_mps2 +
         0.5 * m.air_density_kgpm3 * m.drag_area_m2 * v * v;
}

TEST(VehicleModelTest, DefaultsHoldTable5) {
  const VehicleModel m;
  EXPECT_EQ(m.mass_kg, 350.0);
  EXPECT_EQ(m.wheelbase_m, 1.605);
  EXPECT_EQ(m.track_front_m, 0.925);
  EXPECT_EQ(m.track_rear_m, 0.985);
  EXPECT_EQ(m.wheel_rolling_radius_m, 0.229);
  EXPECT_EQ(m.transmission.gear_ratio, 12.3);
  EXPECT_EQ(m.motor.rated_power_W, 2200.0);
  EXPECT_EQ(m.motor.rated_voltage_V, 48.0);
  EXPECT_NEAR(m.motor.rated_speed_radps * 60.0 / (2.0 * std::numbers::pi), 2800.0, 1e-9);
  EXPECT_NEAR(m.steering.max_road_wheel_angle_rad, std::atan(1.605 / 2.7), 1e-15);
  EXPECT_NEAR(m.steering.max_road_wheel_angle_rad * 180.0 / std::numbers::pi, 30.7, 0.05);
}

TEST(VehicleModelTest, MotorEnvelopeHasItsThreeSegments) {
  const MotorModel motor;
  const double base = motor.rated_power_W / motor.peak_torque_Nm;
  EXPECT_NEAR(base * 60.0 / (2.0 * std::numbers::pi), 1400.5, 0.5);  // 2200 / 15 rad/s
  EXPECT_EQ(MotorTorqueLimit(motor, 0.0), 15.0);
  EXPECT_EQ(MotorTorqueLimit(motor, 0.99 * base), 15.0);
  EXPECT_NEAR(MotorTorqueLimit(motor, 200.0) * 200.0, 2200.0, 1e-9);  // constant power
  const double rated_torque = 2200.0 / motor.rated_speed_radps;
  EXPECT_NEAR(MotorTorqueLimit(motor, motor.rated_speed_radps), rated_torque, 1e-12);
  const double mid = 0.5 * (motor.rated_speed_radps + motor.no_load_speed_radps);
  EXPECT_NEAR(MotorTorqueLimit(motor, mid), 0.5 * rated_torque, 1e-12);
  EXPECT_EQ(MotorTorqueLimit(motor, motor.no_load_speed_radps), 0.0);
  EXPECT_EQ(MotorTorqueLimit(motor, 1000.0), 0.0);
}

TEST(VehicleModelTest, TopSpeedAtFullThrottleIsWhereDriveMeetsResistance) {
  const VehicleModel m;
  // Independently: in the envelope's last segment the wheel force is
  // T_r (w0 - w) / (w0 - w_r) * G eta / r with w = v G / r; bisect drive = resistance.
  const double g = m.transmission.gear_ratio;
  const double r = m.wheel_rolling_radius_m;
  const double w_r = 2800.0 * 2.0 * std::numbers::pi / 60.0;
  const double w_0 = 2850.0 * 2.0 * std::numbers::pi / 60.0;
  const double t_r = 2200.0 / w_r;
  auto net = [&](double v) {
    const double w = v * g / r;
    const double torque = w <= w_r ? 2200.0 / w : t_r * (w_0 - w) / (w_0 - w_r);
    return torque * g * m.transmission.efficiency / r - Resistance_n(m, v);
  };
  double lo = w_r * r / g;  // net > 0 at the rated speed
  double hi = w_0 * r / g;  // net < 0 at the no-load speed
  ASSERT_GT(net(lo), 0.0);
  ASSERT_LT(net(hi), 0.0);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (net(mid) > 0.0 ? lo : hi) = mid;
  }
  const double predicted = 0.5 * (lo + hi);
  EXPECT_NEAR(predicted, 5.539, 0.001);  // the number the config file's comments quote

  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  ActuatorInputs in;
  in.throttle = 1.0;
  in.direction = DriveDirection::kForward;
  RunFor(m, in, 60.0, state);
  EXPECT_NEAR(state.speed_mps, predicted, 1e-6);
  const double before = state.speed_mps;
  RunFor(m, in, 1.0, state);
  EXPECT_NEAR(state.speed_mps, before, 1e-9) << "settled, no oscillation";
  EXPECT_NEAR(state.y_W_m, 0.0, 1e-12);
}

TEST(VehicleModelTest, AccelerationFromRestUsesThePeakTorque) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  ActuatorInputs in;
  in.throttle = 1.0;
  in.direction = DriveDirection::kForward;
  StepVehicle(m, in, kDt_s, state);
  const double drive = 15.0 * 12.3 * 0.95 / 0.229;
  const double expected = (drive - Resistance_n(m, 0.0)) / m.mass_kg;
  EXPECT_NEAR(state.longitudinal_accel_mps2, expected, 1e-9);
  EXPECT_NEAR(state.speed_mps, expected * kDt_s, 1e-12);
  EXPECT_NEAR(state.x_W_m, expected * kDt_s * kDt_s, 1e-15) << "semi-implicit: new speed";
}

TEST(VehicleModelTest, CoastDownFollowsRollingResistanceAndDrag) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  const double v0 = 5.0;
  state.speed_mps = v0;
  const ActuatorInputs coast;  // neutral, no throttle, brake released
  StepVehicle(m, coast, kDt_s, state);
  EXPECT_NEAR(state.longitudinal_accel_mps2, -Resistance_n(m, v0) / m.mass_kg, 1e-9);

  // dv/dt = -a - k v^2 has v(t) = sqrt(a/k) tan(atan(v0 sqrt(k/a)) - sqrt(a k) t).
  state = RestState(m, 0.0, 0.0, 0.0);
  state.speed_mps = v0;
  const double a = m.rolling_resistance_coefficient * m.gravity_mps2;
  const double k = 0.5 * m.air_density_kgpm3 * m.drag_area_m2 / m.mass_kg;
  const double t = 10.0;
  RunFor(m, coast, t, state);
  const double expected =
      std::sqrt(a / k) * std::tan(std::atan(v0 * std::sqrt(k / a)) - std::sqrt(a * k) * t);
  EXPECT_NEAR(state.speed_mps, expected, 2e-4);
  EXPECT_LT(state.speed_mps, v0 - a * t) << "drag adds to rolling resistance";
}

TEST(VehicleModelTest, FullBrakeDeceleratesAsConfiguredAndStopsAtZero) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  state.speed_mps = 5.0;
  state.brake_cable_position_m = m.brake.cable_full_travel_m;
  ActuatorInputs in;
  in.brake_cable_setpoint_m = m.brake.cable_full_travel_m;
  StepVehicle(m, in, kDt_s, state);
  EXPECT_EQ(state.brake_torque_Nm, 280.0);
  const double brakes_only = 280.0 / 0.229 / 350.0;
  EXPECT_NEAR(brakes_only, 3.493, 0.001);
  EXPECT_NEAR(-state.longitudinal_accel_mps2, brakes_only + Resistance_n(m, 5.0) / m.mass_kg,
              1e-9);
  RunFor(m, in, 3.0, state);
  EXPECT_EQ(state.speed_mps, 0.0) << "stopped, not reversed";
  const double x_stop = state.x_W_m;
  RunFor(m, in, 2.0, state);
  EXPECT_EQ(state.speed_mps, 0.0);
  EXPECT_EQ(state.x_W_m, x_stop);
  // Stopping distance between the bounds of the constant decelerations at 5 m/s and at 0.
  const double d_max = 25.0 / (2.0 * (brakes_only + Resistance_n(m, 0.0) / m.mass_kg));
  const double d_min = 25.0 / (2.0 * (brakes_only + Resistance_n(m, 5.0) / m.mass_kg));
  EXPECT_LT(x_stop, d_max + 0.03);
  EXPECT_GT(x_stop, d_min - 0.03);
}

TEST(VehicleModelTest, BrakeHasADeadZoneThenIsLinear) {
  const BrakeModel brake;
  EXPECT_EQ(BrakeTorque(brake, 0.0), 0.0);
  EXPECT_EQ(BrakeTorque(brake, brake.cable_slack_m), 0.0);
  EXPECT_NEAR(BrakeTorque(brake, 0.5 * (brake.cable_slack_m + brake.cable_full_travel_m)),
              140.0, 1e-9);
  EXPECT_EQ(BrakeTorque(brake, 1.0), 280.0);
  EXPECT_EQ(BrakeTorque(brake, -1.0), 0.0);
}

TEST(VehicleModelTest, BrakeCableFollowsItsCommandAtTheRateLimit) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  ActuatorInputs in;
  in.brake_cable_setpoint_m = 0.05;
  RunFor(m, in, 0.1, state);
  EXPECT_NEAR(state.brake_cable_position_m, 0.1 * 0.1, 1e-12) << "rate-limited";
  RunFor(m, in, 1.0, state);
  EXPECT_NEAR(state.brake_cable_position_m, 0.05, 1e-6);
  EXPECT_NEAR(state.brake_motor_current_A, 10.0, 1e-3);
  in.brake_cable_setpoint_m = 1.0;  // beyond the stroke: clamped
  RunFor(m, in, 1.0, state);
  EXPECT_LE(state.brake_cable_position_m, 0.05);
}

TEST(VehicleModelTest, HoldsAtRestWhenDriveIsBelowRollingResistance) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  ActuatorInputs in;
  in.direction = DriveDirection::kForward;
  // 0.3 x peak torque: 230 N at the wheels, less than rolling resistance and full brakes.
  in.throttle = 0.3;
  state.brake_cable_position_m = 0.05;
  in.brake_cable_setpoint_m = 0.05;
  RunFor(m, in, 2.0, state);
  EXPECT_EQ(state.speed_mps, 0.0);
  EXPECT_EQ(state.x_W_m, 0.0);
  in.brake_cable_setpoint_m = 0.0;
  RunFor(m, in, 2.0, state);
  EXPECT_GT(state.speed_mps, 0.5) << "released, it drives off";
}

TEST(VehicleModelTest, ReversesAndBrakingFromReverseStopsAtZero) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  ActuatorInputs in;
  in.direction = DriveDirection::kReverse;
  in.throttle = 0.2;
  RunFor(m, in, 3.0, state);
  EXPECT_LT(state.speed_mps, -0.5);
  EXPECT_LT(state.x_W_m, 0.0);
  EXPECT_LT(state.motor_speed_radps, 0.0);
  EXPECT_GT(state.motor_current_A, 0.0) << "motoring in reverse";
  in.throttle = 0.0;
  in.brake_cable_setpoint_m = 0.05;
  RunFor(m, in, 5.0, state);
  EXPECT_EQ(state.speed_mps, 0.0);
}

TEST(VehicleModelTest, SpeedLimitCutsThrottle) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  ActuatorInputs in;
  in.direction = DriveDirection::kForward;
  in.throttle = 1.0;
  in.speed_limit_mps = 3.0;
  RunFor(m, in, 30.0, state);
  EXPECT_LE(state.speed_mps, 3.0);
  EXPECT_GT(state.speed_mps, 3.0 - m.motor.speed_limit_taper_mps);
}

TEST(VehicleModelTest, SteadyTurnAtFullLockHasTheTurningRadius) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  ActuatorInputs in;
  in.direction = DriveDirection::kForward;
  in.throttle = 0.1;
  in.road_wheel_angle_setpoint_rad = 1.0;  // beyond the lock: clamped
  RunFor(m, in, 20.0, state);
  EXPECT_NEAR(state.road_wheel_angle_rad, m.steering.max_road_wheel_angle_rad, 1e-12);
  ASSERT_GT(state.speed_mps, 0.5);
  EXPECT_NEAR(state.speed_mps / state.yaw_rate_radps, 2.7, 1e-9);

  // The path itself: three points of the steady circle give its radius.
  auto point = [&] { return Eigen::Vector2d{state.x_W_m, state.y_W_m}; };
  const Eigen::Vector2d a = point();
  RunFor(m, in, 1.0, state);
  const Eigen::Vector2d b = point();
  RunFor(m, in, 1.0, state);
  const Eigen::Vector2d c = point();
  const double ab = (b - a).norm();
  const double bc = (c - b).norm();
  const double ca = (a - c).norm();
  const double area2 = std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
  EXPECT_NEAR(ab * bc * ca / (2.0 * area2), 2.7, 1e-4);
  EXPECT_GT(state.yaw_rate_radps, 0.0) << "positive angle turns left";
}

TEST(VehicleModelTest, SteeringIsRateLimitedThenFirstOrder) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  ActuatorInputs in;
  in.road_wheel_angle_setpoint_rad = 0.4;
  RunFor(m, in, 0.1, state);
  EXPECT_NEAR(state.road_wheel_angle_rad, 0.6 * 0.1, 1e-12) << "slewing at 0.6 rad/s";
  EXPECT_NEAR(state.steering_motor_current_A, 40.0 * (0.4 - 0.06), 1e-9);
  RunFor(m, in, 2.0, state);
  EXPECT_NEAR(state.road_wheel_angle_rad, 0.4, 1e-6);
  // The command's own rate limit, when lower, wins.
  in.road_wheel_angle_setpoint_rad = 0.0;
  in.steering_max_rate_radps = 0.1;
  RunFor(m, in, 0.5, state);
  EXPECT_NEAR(state.road_wheel_angle_rad, 0.4 - 0.05, 1e-7);  // from 0.4 to within 1e-7
}

TEST(VehicleModelTest, StalledSteeringMotorStopsFollowing) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  ActuatorInputs in;
  in.road_wheel_angle_setpoint_rad = 0.2;
  RunFor(m, in, 2.0, state);
  ASSERT_NEAR(state.road_wheel_angle_rad, 0.2, 1e-6);
  in.faults.steering_motor_stalled = true;
  in.road_wheel_angle_setpoint_rad = -0.4;
  RunFor(m, in, 2.0, state);
  EXPECT_NEAR(state.road_wheel_angle_rad, 0.2, 1e-6);
  EXPECT_EQ(state.steering_motor_current_A, -20.0) << "a stalled motor draws its maximum";
  in.faults.steering_motor_stalled = false;
  RunFor(m, in, 3.0, state);
  EXPECT_NEAR(state.road_wheel_angle_rad, -0.4, 1e-6);
}

TEST(VehicleModelTest, BatterySagsUnderLoadAndDischarges) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  EXPECT_EQ(state.battery_voltage_V, 48.0);
  ActuatorInputs in;
  in.direction = DriveDirection::kForward;
  in.throttle = 1.0;
  RunFor(m, in, 0.5, state);  // still below the base speed: peak torque
  const double p_elec = state.motor_torque_Nm * state.motor_speed_radps / m.motor.efficiency;
  EXPECT_NEAR(state.battery_current_A * state.battery_voltage_V, p_elec, 1e-6);
  EXPECT_NEAR(state.battery_voltage_V, 48.0 - 0.05 * state.battery_current_A, 1e-9);
  EXPECT_LT(state.battery_voltage_V, 48.0);
  EXPECT_LT(state.battery_state_of_charge, 1.0);
  EXPECT_NEAR(state.motor_current_A, 15.0 / m.motor.TorqueConstant_NmpA(), 1e-9);
  EXPECT_NEAR(state.motor_speed_radps, state.speed_mps * 12.3 / 0.229, 1e-9);
}

TEST(VehicleModelTest, NotFiniteInputsAreHandledSafely) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 0.0);
  ActuatorInputs in;
  in.direction = DriveDirection::kForward;
  in.throttle = 0.5;
  in.road_wheel_angle_setpoint_rad = 0.2;
  in.brake_cable_setpoint_m = 0.002;
  RunFor(m, in, 2.0, state);
  const VehicleState before = state;

  ActuatorInputs bad = in;
  bad.throttle = kNaN;
  bad.road_wheel_angle_setpoint_rad = kNaN;
  bad.brake_cable_setpoint_m = kNaN;
  StepVehicle(m, bad, kDt_s, state);
  EXPECT_EQ(state.motor_torque_Nm, 0.0) << "NaN throttle: no throttle";
  EXPECT_NEAR(state.road_wheel_angle_rad, before.road_wheel_angle_rad, 1e-9) << "held";
  EXPECT_NEAR(state.brake_cable_position_m, before.brake_cable_position_m, 1e-12) << "held";

  state = before;
  StepVehicle(m, in, kNaN, state);
  EXPECT_EQ(state.x_W_m, before.x_W_m) << "NaN dt: no step";
  StepVehicle(m, in, -1.0, state);
  StepVehicle(m, in, kInf, state);
  EXPECT_EQ(state.speed_mps, before.speed_mps);

  bad = in;
  bad.speed_limit_mps = kNaN;
  StepVehicle(m, bad, kDt_s, state);
  EXPECT_EQ(state.motor_torque_Nm, 0.0) << "NaN speed limit: no throttle";
  bad = in;
  bad.road_wheel_angle_setpoint_rad = -0.2;
  bad.steering_max_rate_radps = kNaN;
  const double angle = state.road_wheel_angle_rad;
  StepVehicle(m, bad, kDt_s, state);
  EXPECT_EQ(state.road_wheel_angle_rad, angle) << "NaN rate: rack held";

  // A seeded storm of NaN, infinite, huge and corrupt values never makes the state not finite.
  NoiseSource noise(7);
  const double specials[] = {kNaN, kInf, -kInf, 1e300, -1e300, 0.0, 0.5, -0.5};
  auto pick = [&] { return specials[noise.NextBits() % 8U]; };
  for (int i = 0; i < 20000; ++i) {
    ActuatorInputs storm;
    storm.throttle = pick();
    storm.speed_limit_mps = pick();
    storm.road_wheel_angle_setpoint_rad = pick();
    storm.steering_max_rate_radps = pick();
    storm.brake_cable_setpoint_m = pick();
    storm.direction = static_cast<DriveDirection>(noise.NextBits() % 4U);
    StepVehicle(m, storm, kDt_s, state);
    const double fields[] = {state.x_W_m, state.y_W_m, state.yaw_WV_rad, state.speed_mps,
                             state.longitudinal_accel_mps2, state.yaw_rate_radps,
                             state.yaw_accel_radps2, state.road_wheel_angle_rad,
                             state.brake_cable_position_m, state.brake_torque_Nm,
                             state.motor_speed_radps, state.motor_torque_Nm,
                             state.motor_current_A, state.steering_motor_current_A,
                             state.brake_motor_current_A, state.battery_voltage_V,
                             state.battery_current_A, state.battery_state_of_charge};
    for (const double value : fields) {
      ASSERT_TRUE(std::isfinite(value)) << "step " << i;
    }
    ASSERT_LE(std::abs(state.road_wheel_angle_rad), m.steering.max_road_wheel_angle_rad);
    ASSERT_LE(std::abs(state.speed_mps), 6.0);
  }
}

TEST(VehicleModelTest, YawStaysWrapped) {
  const VehicleModel m;
  VehicleState state = RestState(m, 0.0, 0.0, 3.0 * std::numbers::pi);
  EXPECT_NEAR(state.yaw_WV_rad, std::numbers::pi, 1e-12);
  ActuatorInputs in;
  in.direction = DriveDirection::kForward;
  in.throttle = 0.1;
  in.road_wheel_angle_setpoint_rad = -0.5;
  RunFor(m, in, 60.0, state);
  EXPECT_GT(state.yaw_WV_rad, -std::numbers::pi);
  EXPECT_LE(state.yaw_WV_rad, std::numbers::pi);
}

}  // namespace
}  // namespace teleop::vehicle

#include "teleop/vehicle/vehicle_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace teleop::vehicle {
namespace {

// Sign of a value, 0 at 0.
double Sign(double value) noexcept {
  return value > 0.0 ? 1.0 : (value < 0.0 ? -1.0 : 0.0);
}

// One step of a first-order lag with time constant `tau_s` towards `target`, its change
// limited to `max_step`. The exact exponential factor keeps it stable for any dt.
double LagAndRateLimit(double value, double target, double tau_s, double max_step,
                       double dt_s) noexcept {
  const double factor = tau_s > 0.0 ? 1.0 - std::exp(-dt_s / tau_s) : 1.0;
  const double step = std::clamp((target - value) * factor, -max_step, max_step);
  return value + step;
}

double WrapAngle(double angle_rad) noexcept {
  // Keeps (-pi, pi]; the loop runs at most once for any sane step.
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  while (angle_rad > std::numbers::pi) {
    angle_rad -= kTwoPi;
  }
  while (angle_rad <= -std::numbers::pi) {
    angle_rad += kTwoPi;
  }
  return angle_rad;
}

double DirectionSign(DriveDirection direction) noexcept {
  switch (direction) {
    case DriveDirection::kForward:
      return 1.0;
    case DriveDirection::kReverse:
      return -1.0;
    case DriveDirection::kNeutral:
      return 0.0;
  }
  // A value outside the enum (a corrupted input) selects neutral.
  return 0.0;
}

void UpdateSteering(const SteeringModel& steering, const ActuatorInputs& inputs, double dt_s,
                    VehicleState& state) noexcept {
  const double limit = steering.max_road_wheel_angle_rad;
  const double setpoint = std::isfinite(inputs.road_wheel_angle_setpoint_rad)
                              ? std::clamp(inputs.road_wheel_angle_setpoint_rad, -limit, limit)
                              : state.road_wheel_angle_rad;
  // NaN fails `>= 0` and holds the rack (rate 0); infinity means the model's own limit.
  const double rate = inputs.steering_max_rate_radps >= 0.0
                          ? std::min(inputs.steering_max_rate_radps, steering.max_rate_radps)
                          : 0.0;
  if (!inputs.faults.steering_motor_stalled) {
    state.road_wheel_angle_rad = LagAndRateLimit(state.road_wheel_angle_rad, setpoint,
                                                 steering.time_constant_s, rate * dt_s, dt_s);
  }
  state.steering_motor_current_A =
      std::clamp(steering.motor_current_per_rad_A * (setpoint - state.road_wheel_angle_rad),
                 -steering.max_motor_current_A, steering.max_motor_current_A);
}

void UpdateBrake(const BrakeModel& brake, const ActuatorInputs& inputs, double dt_s,
                 VehicleState& state) noexcept {
  const double setpoint = std::isfinite(inputs.brake_cable_setpoint_m)
                              ? std::clamp(inputs.brake_cable_setpoint_m, 0.0,
                                           brake.cable_full_travel_m)
                              : state.brake_cable_position_m;
  state.brake_cable_position_m =
      LagAndRateLimit(state.brake_cable_position_m, setpoint, brake.cable_time_constant_s,
                      brake.cable_max_rate_mps * dt_s, dt_s);
  state.brake_torque_Nm = BrakeTorque(brake, state.brake_cable_position_m);
  state.brake_motor_current_A =
      brake.max_torque_Nm > 0.0
          ? brake.max_motor_current_A * state.brake_torque_Nm / brake.max_torque_Nm
          : 0.0;
}

// The motor torque the controller applies, N m, positive driving forward.
double MotorTorque(const VehicleModel& model, const ActuatorInputs& inputs,
                   double speed_mps) noexcept {
  const double throttle = std::isfinite(inputs.throttle) ? std::clamp(inputs.throttle, 0.0, 1.0)
                                                         : 0.0;
  // NaN limit -> 0 (no throttle); an infinite limit leaves the throttle whole.
  const double limit_mps = std::isnan(inputs.speed_limit_mps) ? 0.0 : inputs.speed_limit_mps;
  const double taper = model.motor.speed_limit_taper_mps > 0.0
                           ? std::clamp((limit_mps - std::abs(speed_mps)) /
                                            model.motor.speed_limit_taper_mps,
                                        0.0, 1.0)
                           : (std::abs(speed_mps) < limit_mps ? 1.0 : 0.0);
  const double motor_speed_radps =
      speed_mps * model.transmission.gear_ratio / model.wheel_rolling_radius_m;
  return DirectionSign(inputs.direction) * throttle * taper *
         MotorTorqueLimit(model.motor, std::abs(motor_speed_radps));
}

void UpdateElectrical(const VehicleModel& model, VehicleState& state, double dt_s) noexcept {
  const MotorModel& motor = model.motor;
  const double torque = state.motor_torque_Nm;
  const double omega = state.motor_speed_radps;
  // Motoring when torque and speed agree (or at standstill): current is positive.
  const bool motoring = torque * omega >= 0.0;
  state.motor_current_A =
      (motoring ? 1.0 : -1.0) * std::abs(torque) / motor.TorqueConstant_NmpA();
  const double mechanical_power_W = torque * omega;
  const double electrical_power_W = mechanical_power_W >= 0.0
                                        ? mechanical_power_W / motor.efficiency
                                        : mechanical_power_W * motor.efficiency;
  // Terminal voltage V with V (V_oc - V) / R = P: the larger root of V^2 - V_oc V + R P = 0.
  const BatteryModel& battery = model.battery;
  const double v_oc = battery.open_circuit_voltage_V;
  const double r = battery.internal_resistance_ohm;
  const double discriminant = std::max(v_oc * v_oc - 4.0 * r * electrical_power_W, 0.0);
  state.battery_voltage_V = 0.5 * (v_oc + std::sqrt(discriminant));
  state.battery_current_A =
      state.battery_voltage_V > 0.0 ? electrical_power_W / state.battery_voltage_V : 0.0;
  const double capacity_C = battery.capacity_Ah * 3600.0;
  state.battery_state_of_charge = std::clamp(
      state.battery_state_of_charge - state.battery_current_A * dt_s / capacity_C, 0.0, 1.0);
}

}  // namespace

VehicleState RestState(const VehicleModel& model, double x_W_m, double y_W_m,
                       double yaw_WV_rad) noexcept {
  VehicleState state;
  state.x_W_m = x_W_m;
  state.y_W_m = y_W_m;
  state.yaw_WV_rad = WrapAngle(yaw_WV_rad);
  state.battery_voltage_V = model.battery.open_circuit_voltage_V;
  state.battery_state_of_charge = 1.0;
  return state;
}

double MotorTorqueLimit(const MotorModel& motor, double speed_radps) noexcept {
  const double omega = std::abs(speed_radps);
  const double base_radps = motor.rated_power_W / motor.peak_torque_Nm;
  if (omega <= base_radps) {
    return motor.peak_torque_Nm;
  }
  if (omega <= motor.rated_speed_radps) {
    return motor.rated_power_W / omega;
  }
  if (omega >= motor.no_load_speed_radps) {
    return 0.0;
  }
  const double rated_torque_Nm = motor.rated_power_W / motor.rated_speed_radps;
  return rated_torque_Nm * (motor.no_load_speed_radps - omega) /
         (motor.no_load_speed_radps - motor.rated_speed_radps);
}

double BrakeTorque(const BrakeModel& brake, double cable_position_m) noexcept {
  const double travel_m = brake.cable_full_travel_m - brake.cable_slack_m;
  if (!(travel_m > 0.0)) {
    return 0.0;
  }
  const double fraction = std::clamp((cable_position_m - brake.cable_slack_m) / travel_m, 0.0, 1.0);
  return fraction * brake.max_torque_Nm;
}

void StepVehicle(const VehicleModel& model, const ActuatorInputs& inputs, double dt_s,
                 VehicleState& state) noexcept {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    return;
  }
  UpdateSteering(model.steering, inputs, dt_s, state);
  UpdateBrake(model.brake, inputs, dt_s, state);

  // Longitudinal: drive force against forces that only oppose motion.
  const double v0 = state.speed_mps;
  const double radius = model.wheel_rolling_radius_m;
  const double gear = model.transmission.gear_ratio;
  state.motor_torque_Nm = MotorTorque(model, inputs, v0);
  const double drive_n = state.motor_torque_Nm * gear * model.transmission.efficiency / radius;
  const double resist_n = model.rolling_resistance_coefficient * model.mass_kg *
                              model.gravity_mps2 +
                          state.brake_torque_Nm / radius;
  double v1 = 0.0;
  if (v0 != 0.0) {
    const double drag_n = 0.5 * model.air_density_kgpm3 * model.drag_area_m2 * v0 * v0;
    v1 = v0 + (drive_n - Sign(v0) * (resist_n + drag_n)) / model.mass_kg * dt_s;
    // Crossing zero within a step stops at zero: the next step starts from rest, where
    // rolling resistance and brakes hold the vehicle unless the drive overcomes them.
    if (v1 * v0 < 0.0) {
      v1 = 0.0;
    }
  } else if (std::abs(drive_n) > resist_n) {
    v1 = (drive_n - Sign(drive_n) * resist_n) / model.mass_kg * dt_s;
  }
  state.longitudinal_accel_mps2 = (v1 - v0) / dt_s;
  state.speed_mps = v1;
  state.motor_speed_radps = v1 * gear / radius;

  // Kinematic bicycle about the rear-axle centre, with the new speed and angle.
  const double yaw_rate0 = state.yaw_rate_radps;
  state.yaw_rate_radps = v1 * std::tan(state.road_wheel_angle_rad) / model.wheelbase_m;
  state.yaw_accel_radps2 = (state.yaw_rate_radps - yaw_rate0) / dt_s;
  // The chord of an arc at constant rates points along the mid-step heading, so the positions
  // stay on the exact circle of a steady turn (to the chord's length).
  const double heading_mid = state.yaw_WV_rad + 0.5 * state.yaw_rate_radps * dt_s;
  state.x_W_m += v1 * std::cos(heading_mid) * dt_s;
  state.y_W_m += v1 * std::sin(heading_mid) * dt_s;
  state.yaw_WV_rad = WrapAngle(state.yaw_WV_rad + state.yaw_rate_radps * dt_s);

  UpdateElectrical(model, state, dt_s);
}

}  // namespace teleop::vehicle

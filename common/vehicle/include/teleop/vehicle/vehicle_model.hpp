#pragma once
/// @file
/// The simulated electric vehicle's physics: the thesis vehicle of Table 5 (a
/// 350 kg cart with a 2.2 kW 48 V traction motor, cable-pulled drum brakes and a motor on its
/// rack-and-pinion steering) as a kinematic bicycle with longitudinal dynamics.
///
/// Frames: W is the world (x, y on flat ground, z up). V is the vehicle: origin at the centre
/// of the rear axle on the ground, x forward, y left, z up. The kinematic bicycle's reference
/// point is V's origin, so a road-wheel angle delta gives the turning radius
/// R = wheelbase / tan(delta) at the rear-axle centre, and the vehicle's velocity is along x_V.
///
/// Everything is SI. The defaults are the thesis vehicle with the assumptions of
/// shared/reference/platform-and-vehicle.md and of deploy/config/vehicle.yaml, which holds
/// the same values (a test checks they agree).

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "teleop/core/vehicle_signals.hpp"

namespace teleop::vehicle {

/// rpm -> rad/s, for the defaults below (the config file says _rpm).
[[nodiscard]] constexpr double RpmToRadps(double rpm) noexcept {
  return rpm * (2.0 * std::numbers::pi / 60.0);
}

/// The traction motor and its controller: a torque-speed envelope of constant torque up to
/// the base speed (rated power / peak torque), constant power up to the rated speed, then a
/// linear fall to zero at the no-load speed, where the back EMF reaches the battery voltage.
/// The last segment is what sets the top speed: with the defaults the vehicle tops out at
/// about 5.54 m/s on flat ground (5.46 m/s is the rated speed at the wheels).
struct MotorModel {
  double rated_power_W = 2200.0;     ///< Table 5: 2.2 kW / 3 hp
  double rated_voltage_V = 48.0;     ///< Table 5
  double rated_speed_radps = RpmToRadps(2800.0);  ///< Table 5: 2800 rpm
  /// Assumption: twice the rated torque (2200 W / 293.2 rad/s = 7.50 N m), a usual short-time
  /// rating of a traction motor and controller; base speed 146.7 rad/s (1400 rpm).
  double peak_torque_Nm = 15.0;
  /// Assumption: 50 rpm above rated (a shunt motor's speed drops a few percent under load).
  double no_load_speed_radps = RpmToRadps(2850.0);
  /// Assumption: mechanical power out / electrical power in, motoring (regenerating: the
  /// inverse).
  double efficiency = 0.85;
  /// The controller's speed limit cuts throttle linearly over this band below the limit.
  double speed_limit_taper_mps = 0.2;

  /// Back-EMF (= torque) constant, N m/A: rated voltage at the no-load speed.
  [[nodiscard]] double TorqueConstant_NmpA() const noexcept {
    return rated_voltage_V / no_load_speed_radps;
  }
};

/// Double-reduction helical gear between motor and rear wheels.
struct TransmissionModel {
  double gear_ratio = 12.3;  ///< motor speed / wheel speed (Table 5 assumption)
  double efficiency = 0.95;  ///< assumption, applied to the wheel force in both directions
};

/// Drum brakes pulled by a cable that a motor winds in. Torque is zero over the cable's slack,
/// then linear in the cable position up to the full travel.
struct BrakeModel {
  double cable_slack_m = 0.005;        ///< assumption: travel before the shoes touch
  double cable_full_travel_m = 0.05;   ///< the CAN command's full stroke
  /// Assumption: the sum over the drums at full travel. 280 N m / 0.229 m = 1223 N, 3.49 m/s^2
  /// on 350 kg from the brakes alone (3.64 m/s^2 with rolling resistance), above the 3.0 m/s^2
  /// the safety supervisor counts on and far from the tyres' grip limit (about 8 m/s^2).
  double max_torque_Nm = 280.0;
  double cable_max_rate_mps = 0.1;        ///< assumption: full travel in 0.5 s
  double cable_time_constant_s = 0.02;    ///< assumption: the cable motor's position loop
  /// Assumption: current of the cable motor when holding full travel (proportional below).
  double max_motor_current_A = 10.0;
};

/// The steering motor on the rack: the road-wheel angle follows its setpoint as a first-order
/// lag with a rate limit (the steering ECU's position loop).
struct SteeringModel {
  /// atan(wheelbase / turning radius) = atan(1.605 / 2.7) = 0.5363 rad = 30.73 deg (Table 5: 2.7 m).
  double max_road_wheel_angle_rad = 0.5363245190651376;
  double max_rate_radps = 0.6;     ///< assumption: lock to lock (1.07 rad) in 1.8 s
  double time_constant_s = 0.1;    ///< assumption
  /// Assumption: the motor current is proportional to the angle error, up to a maximum (a
  /// stalled motor draws that maximum).
  double motor_current_per_rad_A = 40.0;
  double max_motor_current_A = 20.0;
};

/// The traction battery: a constant open-circuit voltage behind an internal resistance.
struct BatteryModel {
  double open_circuit_voltage_V = 48.0;  ///< Table 5
  /// Table 5 says "21 A"; read as the capacity, 21 A h.
  double capacity_Ah = 21.0;
  double internal_resistance_ohm = 0.05;  ///< assumption: four 12 V blocks of 12.5 mOhm
};

/// The whole vehicle. Construct once (from LoadVehicleConfig or the defaults) and pass by
/// const reference; nothing here changes while the vehicle runs.
struct VehicleModel {
  double mass_kg = 350.0;          ///< Table 5: 250 kg dry + batteries and payload (assumption)
  double wheelbase_m = 1.605;      ///< Table 5
  double track_front_m = 0.925;    ///< Table 5
  double track_rear_m = 0.985;     ///< Table 5
  double wheel_rolling_radius_m = 0.229;  ///< Table 5 assumption (18x8.5-8 tyres)
  double rolling_resistance_coefficient = 0.015;  ///< assumption: small pneumatic tyres, paved
  double drag_area_m2 = 0.9;        ///< assumption: C_d * A of an open cart, 1.195 x 1.14 m
  double air_density_kgpm3 = 1.225;
  double gravity_mps2 = 9.80665;
  MotorModel motor;
  TransmissionModel transmission;
  BrakeModel brake;
  SteeringModel steering;
  BatteryModel battery;
};

/// The body's outline and the Table 5 values the dynamics does not use. The footprint is the
/// rectangle from `rear_overhang_m` behind the rear axle to `length_m - rear_overhang_m` ahead
/// of it, `width_m` wide, centred on x_V.
struct VehicleBody {
  double length_m = 2.30;           ///< Table 5
  double width_m = 1.195;           ///< Table 5
  double height_m = 1.14;           ///< Table 5
  double ground_clearance_m = 0.10; ///< Table 5
  double dry_mass_kg = 250.0;       ///< Table 5, without batteries
  double turning_radius_m = 2.7;    ///< Table 5; gives SteeringModel::max_road_wheel_angle_rad
  /// Assumption: equal overhangs, (2.30 - 1.605) / 2.
  double rear_overhang_m = 0.3475;
};

/// Faults injected into the actuators.
struct ActuatorFaults {
  /// The steering motor is stalled: the road-wheel angle stops following its setpoint and
  /// the motor current saturates as the error grows.
  bool steering_motor_stalled = false;
};

/// What the actuator ECUs are told, plus injected faults. Not-finite values are handled
/// safely by StepVehicle (see there), never trusted.
struct ActuatorInputs {
  double throttle = 0.0;  ///< accelerator fraction, [0, 1]
  DriveDirection direction = DriveDirection::kNeutral;
  /// The motor controller cuts throttle above this speed magnitude (infinite: no limit).
  double speed_limit_mps = std::numeric_limits<double>::infinity();
  double road_wheel_angle_setpoint_rad = 0.0;  ///< positive turns left
  /// The command's rate limit; the model's own limit caps it (infinite: the model's).
  double steering_max_rate_radps = std::numeric_limits<double>::infinity();
  double brake_cable_setpoint_m = 0.0;  ///< 0 = released
  ActuatorFaults faults;
};

/// The vehicle's state. Positions in W, velocities and accelerations along V's axes.
struct VehicleState {
  double x_W_m = 0.0;     ///< position of V's origin in W
  double y_W_m = 0.0;
  double yaw_WV_rad = 0.0;  ///< heading of x_V from x_W, counter-clockwise, (-pi, pi]
  double speed_mps = 0.0;   ///< along x_V, positive forward
  /// d(speed)/dt over the last step (what an accelerometer at V's origin reads along x_V).
  double longitudinal_accel_mps2 = 0.0;
  double yaw_rate_radps = 0.0;
  double yaw_accel_radps2 = 0.0;
  double road_wheel_angle_rad = 0.0;  ///< positive left
  double brake_cable_position_m = 0.0;
  double brake_torque_Nm = 0.0;       ///< sum over the drums
  double motor_speed_radps = 0.0;     ///< positive drives forward
  double motor_torque_Nm = 0.0;       ///< positive drives forward
  double motor_current_A = 0.0;       ///< armature; negative when regenerating
  double steering_motor_current_A = 0.0;
  double brake_motor_current_A = 0.0;
  double battery_voltage_V = 48.0;    ///< at the terminals
  double battery_current_A = 0.0;     ///< positive discharging
  double battery_state_of_charge = 1.0;  ///< fraction of capacity, [0, 1]
};

/// The vehicle at rest at a pose, with the battery full and at its open-circuit voltage.
[[nodiscard]] VehicleState RestState(const VehicleModel& model, double x_W_m, double y_W_m,
                                     double yaw_WV_rad) noexcept;

/// The largest motor torque the envelope allows at a motor speed magnitude `speed_radps`
/// (>= 0), N m. Real-time safe.
[[nodiscard]] double MotorTorqueLimit(const MotorModel& motor, double speed_radps) noexcept;

/// Brake torque (sum over the drums, N m, >= 0) at a cable position. Real-time safe.
[[nodiscard]] double BrakeTorque(const BrakeModel& brake, double cable_position_m) noexcept;

/// Advances `state` by `dt_s` (semi-implicit Euler: actuators, then speed, then yaw rate,
/// then the pose with the new rates; stable and accurate at dt = 5 ms).
///
/// - Longitudinal: m dv/dt = drive - rolling resistance - drag - brakes. Rolling resistance
///   and brakes only oppose motion: braking or coasting stops the vehicle at zero and holds
///   it there while the drive force does not exceed them; speed never crosses zero in one
///   step (it stops at zero first), so braking never reverses the vehicle.
/// - Lateral: a kinematic bicycle about the rear-axle centre, yaw rate = v tan(delta) / L.
/// - Electrical: motor current from the torque constant, battery current from the electrical
///   power through the internal resistance, state of charge integrated.
///
/// Not-finite inputs: throttle or speed limit -> no throttle; steering or brake setpoint ->
/// hold the current position; steering rate -> hold. `dt_s` not finite or <= 0 -> no change.
/// Out-of-range values are clamped (throttle to [0, 1], angles to the steering's limit, the
/// cable to [0, full travel]). The state stays finite for finite model values.
/// Real-time safe: no allocation, no exceptions.
void StepVehicle(const VehicleModel& model, const ActuatorInputs& inputs, double dt_s,
                 VehicleState& state) noexcept;

}  // namespace teleop::vehicle

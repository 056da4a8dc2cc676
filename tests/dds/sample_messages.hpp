#pragma once
// One fully populated, valid message of each type: every field differs from its default and
// from the other fields, so a round trip that drops or swaps a field fails the comparison.

#include "teleop/messages/driver_controls.hpp"
#include "teleop/messages/health.hpp"
#include "teleop/messages/platform_state.hpp"
#include "teleop/messages/ranges.hpp"
#include "teleop/messages/vehicle_state.hpp"

namespace teleop::test {

template <class Msg>
Msg SampleMessage();

template <>
inline messages::DriverControls SampleMessage() {
  messages::DriverControls m;
  m.header = {7, 11, 1'700'000'000'123'456'789ULL};
  m.throttle_fraction = 0.25;
  m.brake_fraction = 0.125;
  m.steering_angle_rad = -0.3;
  m.gear = messages::Gear::kDrive;
  m.enable = true;
  m.emergency_stop = true;
  return m;
}

template <>
inline messages::EmergencyStop SampleMessage() {
  messages::EmergencyStop m;
  m.header = {7, 12, 1'700'000'000'223'456'789ULL};
  m.engaged = true;
  m.reason.Assign("operator pressed the mushroom button");
  return m;
}

template <>
inline messages::VehicleState SampleMessage() {
  messages::VehicleState m;
  m.header = {7, 13, 1'700'000'000'323'456'789ULL};
  m.speed_mps = 3.5;
  m.specific_force_V_mps2 = {0.1, -0.2, 9.81};
  m.angular_rate_V_radps = {0.01, 0.02, -0.03};
  m.roll_rad = 0.04;
  m.pitch_rad = -0.05;
  m.yaw_rad = 1.5;
  m.steering_angle_rad = 0.2;
  m.brake_position_fraction = 0.3;
  m.applied_throttle_fraction = 0.4;
  m.motor_speed_radps = 250.0;
  m.motor_current_a = 35.0;
  m.battery_voltage_v = 48.2;
  m.battery_current_a = 21.0;
  m.battery_charge_fraction = 0.87;
  m.supervisor_mode = messages::SupervisorMode::kStopping;
  m.stop_cause = messages::StopCause::kLinkLoss;
  m.latched_faults = 0x5u;
  m.last_command_sequence = 987654321ULL;
  m.last_command_age_s = 0.012;
  return m;
}

template <>
inline messages::Ranges SampleMessage() {
  messages::Ranges m;
  m.header = {7, 14, 1'700'000'000'423'456'789ULL};
  m.laser_range_m = 12.5;
  m.laser_valid = true;
  m.ultrasonic_range_m = {0.5, 1.5, 2.5, 3.5};
  m.ultrasonic_valid = {true, false, true, false};
  return m;
}

template <>
inline messages::PlatformState SampleMessage() {
  messages::PlatformState m;
  m.header = {3, 15, 1'700'000'000'523'456'789ULL};
  m.mode = messages::PlatformMode::kRunning;
  m.X_AB_commanded = {0.01, 0.02, 0.81, 0.03, 0.04, 0.05};
  m.X_AB_encoder = {0.011, 0.021, 0.811, 0.031, 0.041, 0.051};
  m.X_AB_potentiometer = {0.012, 0.022, 0.812, 0.032, 0.042, 0.052};
  m.fk_iterations = 4;
  m.fk_residual_m = 1e-10;
  m.leg_length_commanded_m = {0.80, 0.81, 0.82, 0.83, 0.84, 0.85};
  m.leg_length_encoder_m = {0.801, 0.811, 0.821, 0.831, 0.841, 0.851};
  m.potentiometer_length_m = {0.802, 0.812, 0.822, 0.832, 0.842, 0.852};
  m.actuator_force_n = {10.0, -20.0, 30.0, -40.0, 50.0, -60.0};
  m.latched_faults = 0x9u;
  m.loop_period_s = 0.001;
  m.loop_cycle_time_max_s = 0.00042;
  m.loop_overruns = 17;
  return m;
}

template <>
inline messages::Health SampleMessage() {
  messages::Health m;
  m.header = {7, 16, 1'700'000'000'623'456'789ULL};
  m.role = messages::Role::kSlave;
  m.mode_code = 3;
  m.mode_name.Assign("SAFE_STOP");
  m.latched_faults = 0x11u;
  m.active_faults = 0x10u;
  m.version.Assign("0.1.0-test");
  m.uptime_s = 123.25;
  return m;
}

}  // namespace teleop::test

#include "teleop/spy/message_json.hpp"

#include <sstream>

namespace teleop::spy {

namespace {

using nlohmann::json;

json Header(const messages::SampleHeader& h, const char* key_name) {
  return {{key_name, h.key},
          {"sequence_number", h.sequence_number},
          {"source_stamp_ns", h.source_stamp_ns}};
}

json Pose(const messages::PoseMessage& p) {
  return {{"x_m", p.x_m},           {"y_m", p.y_m},         {"z_m", p.z_m},
          {"roll_rad", p.roll_rad}, {"pitch_rad", p.pitch_rad}, {"yaw_rad", p.yaw_rad}};
}

const char* GearName(messages::Gear g) {
  switch (g) {
    case messages::Gear::kPark: return "GEAR_PARK";
    case messages::Gear::kReverse: return "GEAR_REVERSE";
    case messages::Gear::kNeutral: return "GEAR_NEUTRAL";
    case messages::Gear::kDrive: return "GEAR_DRIVE";
  }
  return "?";
}
const char* ModeName(messages::PlatformMode m) {
  switch (m) {
    case messages::PlatformMode::kInit: return "PLATFORM_MODE_INIT";
    case messages::PlatformMode::kParked: return "PLATFORM_MODE_PARKED";
    case messages::PlatformMode::kHoming: return "PLATFORM_MODE_HOMING";
    case messages::PlatformMode::kRunning: return "PLATFORM_MODE_RUNNING";
    case messages::PlatformMode::kParking: return "PLATFORM_MODE_PARKING";
    case messages::PlatformMode::kFault: return "PLATFORM_MODE_FAULT";
  }
  return "?";
}
const char* RoleName(messages::Role r) {
  switch (r) {
    case messages::Role::kUnknown: return "ROLE_UNKNOWN";
    case messages::Role::kMaster: return "ROLE_MASTER";
    case messages::Role::kSlave: return "ROLE_SLAVE";
    case messages::Role::kPlant: return "ROLE_PLANT";
    case messages::Role::kSpy: return "ROLE_SPY";
    case messages::Role::kTool: return "ROLE_TOOL";
  }
  return "?";
}

void Flatten(const json& value, const std::string& prefix, std::ostringstream& out) {
  if (value.is_object()) {
    for (const auto& [k, v] : value.items()) {
      Flatten(v, prefix.empty() ? k : prefix + "." + k, out);
    }
  } else if (value.is_array() && !value.empty() && value.front().is_structured()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      Flatten(value[i], prefix + "[" + std::to_string(i) + "]", out);
    }
  } else {
    out << prefix << ": " << value.dump() << '\n';
  }
}

}  // namespace

json ToJson(const messages::DriverControls& m) {
  json j = Header(m.header, "vehicle_id");
  j["throttle_fraction"] = m.throttle_fraction;
  j["brake_fraction"] = m.brake_fraction;
  j["steering_angle_rad"] = m.steering_angle_rad;
  j["gear"] = GearName(m.gear);
  j["enable"] = m.enable;
  j["emergency_stop"] = m.emergency_stop;
  j["reset_request"] = m.reset_request;
  return j;
}

json ToJson(const messages::EmergencyStop& m) {
  json j = Header(m.header, "vehicle_id");
  j["station"] = std::string{m.station.View()};
  j["engaged"] = m.engaged;
  j["reason"] = std::string{m.reason.View()};
  return j;
}

json ToJson(const messages::VehicleState& m) {
  json j = Header(m.header, "vehicle_id");
  j["speed_mps"] = m.speed_mps;
  j["specific_force_V_mps2"] = m.specific_force_V_mps2;
  j["angular_rate_V_radps"] = m.angular_rate_V_radps;
  j["roll_rad"] = m.roll_rad;
  j["pitch_rad"] = m.pitch_rad;
  j["yaw_rad"] = m.yaw_rad;
  j["steering_angle_rad"] = m.steering_angle_rad;
  j["brake_position_fraction"] = m.brake_position_fraction;
  j["applied_throttle_fraction"] = m.applied_throttle_fraction;
  j["motor_speed_radps"] = m.motor_speed_radps;
  j["motor_current_a"] = m.motor_current_a;
  j["battery_voltage_v"] = m.battery_voltage_v;
  j["battery_current_a"] = m.battery_current_a;
  j["battery_charge_fraction"] = m.battery_charge_fraction;
  // The slave's own words for its mode and stop cause, as its log and summary write them.
  j["supervisor_mode"] = messages::ToString(m.supervisor_mode);
  j["stop_cause"] = messages::ToString(m.stop_cause);
  j["latched_faults"] = m.latched_faults;
  j["last_command_sequence"] = m.last_command_sequence;
  j["last_command_age_s"] = m.last_command_age_s;
  return j;
}

json ToJson(const messages::Ranges& m) {
  json j = Header(m.header, "vehicle_id");
  j["laser_range_m"] = m.laser_range_m;
  j["laser_valid"] = m.laser_valid;
  j["ultrasonic_range_m"] = m.ultrasonic_range_m;
  j["ultrasonic_valid"] = m.ultrasonic_valid;
  return j;
}

json ToJson(const messages::PlatformState& m) {
  json j = Header(m.header, "platform_id");
  j["mode"] = ModeName(m.mode);
  j["X_AB_commanded"] = Pose(m.X_AB_commanded);
  j["X_AB_encoder"] = Pose(m.X_AB_encoder);
  j["X_AB_potentiometer"] = Pose(m.X_AB_potentiometer);
  j["fk_iterations"] = m.fk_iterations;
  j["fk_residual_m"] = m.fk_residual_m;
  j["leg_length_commanded_m"] = m.leg_length_commanded_m;
  j["leg_length_encoder_m"] = m.leg_length_encoder_m;
  j["potentiometer_length_m"] = m.potentiometer_length_m;
  j["actuator_force_n"] = m.actuator_force_n;
  j["latched_faults"] = m.latched_faults;
  j["loop_period_s"] = m.loop_period_s;
  j["loop_cycle_time_max_s"] = m.loop_cycle_time_max_s;
  j["loop_overruns"] = m.loop_overruns;
  return j;
}

json ToJson(const messages::Health& m) {
  json j = Header(m.header, "system_id");
  j["role"] = RoleName(m.role);
  j["mode_code"] = m.mode_code;
  j["mode_name"] = std::string{m.mode_name.View()};
  j["latched_faults"] = m.latched_faults;
  j["active_faults"] = m.active_faults;
  j["version"] = std::string{m.version.View()};
  j["uptime_s"] = m.uptime_s;
  j["rejected_samples"] = m.rejected_samples;
  j["foreign_writers"] = m.foreign_writers;
  return j;
}

std::string ToText(const json& value) {
  std::ostringstream out;
  Flatten(value, "", out);
  return out.str();
}

}  // namespace teleop::spy

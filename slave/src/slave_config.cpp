#include "teleop/slave/slave_config.hpp"

#include <sstream>
#include <string>

#include "teleop/core/config_reader.hpp"
#include "teleop/core/demand.hpp"
#include "teleop/slave/config_bounds.hpp"

namespace teleop::slave {
namespace {

// Each gain within the loop's bounds (config_bounds.hpp), so that an error names the gain.
control::PidGains ReadPid(ConfigMap map, const bounds::PidBounds& limits, double output_min,
                          double output_max) {
  control::PidGains gains;
  gains.kp = map.Number(limits.kp_key, NumberRange::Closed(0.0, limits.kp_max));
  gains.ki = map.Number(limits.ki_key, NumberRange::Closed(0.0, limits.ki_max));
  gains.kd = map.Number(limits.kd_key, NumberRange::Closed(0.0, limits.kd_max));
  gains.derivative_filter_time_constant_s =
      map.Number("derivative_filter_time_constant_s",
                 NumberRange::Closed(0.0, limits.derivative_filter_time_constant_max_s));
  gains.back_calculation_gain_per_s =
      map.Number("back_calculation_gain_per_s",
                 {0.0, limits.back_calculation_gain_max_per_s, true, false});
  gains.anti_windup = control::AntiWindup::kBackCalculation;
  gains.output_min = output_min;
  gains.output_max = output_max;
  // The gains were checked above and the limits come from checked settings: an error here is
  // a bug of this loader.
  TELEOP_DEMAND(control::PidGainsError(gains).empty(),
                "ReadPid: gains within their bounds but unusable");
  map.Finish();
  return gains;
}

// `full_braking_mps2`: the brake section's deceleration of full braking.
SafetySupervisorConfig ReadSupervisor(ConfigMap map, double full_braking_mps2) {
  SafetySupervisorConfig c;
  for (const bounds::SupervisorSetting& setting : bounds::SupervisorSettings()) {
    c.*setting.field = map.Number(setting.key, setting.range);
  }
  // Read here, not from the table: the loader scales it by can.timeout_scale afterwards.
  c.loop_stall_timeout_s =
      map.Number("loop_stall_timeout_s", {0.0, bounds::kMaxLoopStallTimeout_s, true, false});
  c.max_consecutive_e2e_errors = static_cast<std::uint32_t>(
      map.Integer("max_consecutive_e2e_errors", bounds::kMinConsecutiveE2eErrors,
                  bounds::kMaxConsecutiveE2eErrors));
  // Each value is within its bound now; what remains are the rules between them.
  if (const auto error = bounds::FindSupervisorRuleError(c)) {
    map.Fail(error->key, error->message);
  }
  // The stopping distance assumes that maximum braking reaches at least this; the brake loop's
  // model of full braking must not promise less.
  if (c.max_brake_deceleration_mps2 > full_braking_mps2) {
    std::ostringstream message;
    message << "must not exceed brake.max_deceleration_mps2 (" << full_braking_mps2 << ")";
    map.Fail("max_brake_deceleration_mps2", message.str());
  }
  map.Finish();
  return c;
}

SlaveConfig Read(ConfigMap root) {
  SlaveConfig config;
  {
    ConfigMap loop = root.Map("loop");
    config.loop_rate_hz = loop.Number("rate_hz", NumberRange::Closed(10.0, 2000.0));
    loop.Finish();
  }
  {
    ConfigMap can = root.Map("can");
    config.can_interface = can.String("interface");
    if (config.can_interface.empty() || config.can_interface.size() >= 16) {
      can.Fail("interface", "must be a network interface name of 1 to 15 characters");
    }
    config.can.startup_grace_s =
        can.Number("startup_grace_s", NumberRange::Closed(0.0, bounds::kMaxStartupGrace_s));
    config.can.timeout_scale =
        can.Number("timeout_scale", NumberRange::Closed(1.0, bounds::kMaxCanTimeoutScale));
    config.can.command_min_spacing_s = can.Number(
        "command_min_spacing_s", NumberRange::Closed(0.0, bounds::kMaxCommandMinSpacing_s));
    can.Finish();
  }
  {
    ConfigMap throttle = root.Map("throttle");
    config.throttle.rise_rate_per_s = throttle.Number(
        "rise_rate_per_s", {0.0, bounds::kMaxThrottleRiseRate_per_s, true, false});
    config.throttle.fall_rate_per_s = throttle.Number(
        "fall_rate_per_s", NumberRange::Closed(bounds::kMinThrottleFallRate_per_s,
                                               bounds::kMaxThrottleFallRate_per_s));
    config.throttle.speed_limit_mps = throttle.Number(
        "speed_limit_mps", NumberRange::Closed(0.0, bounds::MaxSpeedLimit_mps()));
    throttle.Finish();
  }
  {
    ConfigMap brake = root.Map("brake");
    config.brake.full_stroke_m =
        brake.Number("full_stroke_m", {0.0, bounds::MaxBrakeStroke_m(), true, false});
    config.brake.cable_slack_m = brake.Number("cable_slack_m", NumberRange::NonNegative());
    if (config.brake.cable_slack_m >= config.brake.full_stroke_m) {
      brake.Fail("cable_slack_m", "must be less than full_stroke_m");
    }
    config.brake.max_deceleration_mps2 = brake.Number(
        "max_deceleration_mps2", {0.0, bounds::kMaxBrakeDeceleration_mps2, true, false});
    config.brake.deceleration_pid =
        ReadPid(brake.Map("deceleration_pid"), bounds::kDecelerationPidBounds, 0.0, 1.0);
    config.brake.cable_pid = ReadPid(brake.Map("cable_pid"), bounds::kPositionPidBounds, 0.0,
                                     config.brake.full_stroke_m);
    config.brake.tracking_error_m = brake.Number(
        "tracking_error_m", {0.0, bounds::kMaxBrakeTrackingError_m, true, false});
    config.brake.tracking_time_s =
        brake.Number("tracking_time_s", {0.0, bounds::kMaxTrackingTime_s, true, false});
    brake.Finish();
  }
  // The supervisor first: the steering loop's limits are its largest accepted angle.
  config.supervisor =
      ReadSupervisor(root.Map("supervisor"), config.brake.max_deceleration_mps2);
  // A slow test host's processes stall as its CAN frames are late: the same scale gives them
  // room.
  config.supervisor.loop_stall_timeout_s *= config.can.timeout_scale;
  {
    ConfigMap steering = root.Map("steering");
    config.steering.max_rate_radps =
        steering.Number("max_rate_radps", {0.0, bounds::MaxSteeringRate_radps(), true, false});
    const double max_angle_rad = config.supervisor.max_steering_angle_rad;
    config.steering.pid =
        ReadPid(steering.Map("pid"), bounds::kPositionPidBounds, -max_angle_rad, max_angle_rad);
    config.steering.tracking_error_rad = steering.Number(
        "tracking_error_rad", {0.0, bounds::kMaxSteeringTrackingError_rad, true, false});
    config.steering.tracking_time_s =
        steering.Number("tracking_time_s", {0.0, bounds::kMaxTrackingTime_s, true, false});
    steering.Finish();
  }
  root.Finish();
  return config;
}

}  // namespace

SlaveConfig LoadSlaveConfig(const std::filesystem::path& path) {
  return Read(ConfigMap::LoadFile(path));
}

SlaveConfig ParseSlaveConfig(std::string_view yaml_text, std::string source_name) {
  return Read(ConfigMap::LoadString(yaml_text, std::move(source_name)));
}

}  // namespace teleop::slave

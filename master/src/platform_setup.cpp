#include "teleop/master/platform_setup.hpp"

#include "teleop/core/setup_error.hpp"
#include "teleop/master/dynamics_model.hpp"

namespace teleop::master {
namespace {

control::MotionLimiterConfig LimiterConfig(const PlatformConfig& config, double fraction) {
  control::MotionLimiterConfig limiter;
  for (std::size_t axis = 0; axis < limiter.axes.size(); ++axis) {
    const control::AxisLimits& table2 = config.envelope.axes[axis];
    limiter.axes[axis] = {table2.displacement, fraction * table2.velocity,
                          fraction * table2.acceleration};
  }
  limiter.home = config.home;
  limiter.period_s = config.controller.period_s;
  if (const std::string error = control::MotionLimiterConfigError(limiter); !error.empty()) {
    throw SetupError("motion limits: " + error);
  }
  return limiter;
}

control::AntiWindup AntiWindupOf(const std::string& name) {
  if (name == "none") {
    return control::AntiWindup::kNone;
  }
  if (name == "clamping") {
    return control::AntiWindup::kClamping;
  }
  return control::AntiWindup::kBackCalculation;
}

}  // namespace

PlatformControllerConfig MakeControllerConfig(const PlatformConfig& config) {
  const ControllerSettings& settings = config.controller;
  PlatformControllerConfig controller;
  controller.actuators = config.actuators;
  controller.potentiometers = config.potentiometers;
  controller.dynamics_model = MakeDynamicsModel(config);
  controller.home = config.home;
  controller.period_s = settings.period_s;
  controller.leg_pid.kp = settings.kp_per_s;
  controller.leg_pid.ki = settings.ki_per_s2;
  controller.leg_pid.kd = settings.kd_s;
  controller.leg_pid.derivative_filter_time_constant_s = settings.derivative_filter_s;
  controller.leg_pid.output_min = -settings.output_limit_mps;
  controller.leg_pid.output_max = settings.output_limit_mps;
  controller.leg_pid.anti_windup = AntiWindupOf(settings.anti_windup);
  controller.leg_pid.back_calculation_gain_per_s = settings.back_calculation_gain_per_s;
  if (const std::string error = control::PidGainsError(controller.leg_pid); !error.empty()) {
    throw SetupError("controller.leg_pid: " + error);
  }
  controller.dynamics_feedforward = settings.dynamics_feedforward;
  controller.feedback =
      settings.potentiometer_feedback ? FeedbackSource::kPotentiometer : FeedbackSource::kEncoder;
  controller.limits = LimiterConfig(config, 1.0);
  controller.parking_limits = LimiterConfig(config, settings.parking_fraction);
  controller.safety.soft_limit_margin_m = settings.soft_limit_margin_m;
  controller.safety.max_following_error_m = settings.max_following_error_m;
  controller.safety.max_disagreement_m = settings.max_disagreement_m;
  controller.safety.max_disagreement_rad = settings.max_disagreement_rad;
  controller.safety.fault_debounce_cycles = settings.fault_debounce_cycles;
  controller.safety.setpoint_timeout_s = settings.setpoint_timeout_s;
  controller.homing_cycles = settings.homing_cycles;
  return controller;
}

hw::SimulatedPlatformConfig MakeSimulatedPlatformConfig(const PlatformConfig& config,
                                                        const kinematics::PoseVector& initial_pose,
                                                        bool ideal_sensors) {
  hw::SimulatedPlatformConfig sim;
  sim.model = MakeDynamicsModel(config);
  const PotentiometerSensing& sensing = config.potentiometer_sensing;
  sim.potentiometers.hexapod = config.potentiometers;
  sim.potentiometers.adc_bits = sensing.adc_bits;
  sim.potentiometers.noise_sigma_m = sensing.noise_sigma_m;
  sim.potentiometers.hysteresis_m = sensing.hysteresis_m;
  sim.potentiometers.dead_band_m = sensing.dead_band_m;
  sim.potentiometers.noise_enabled = sensing.noise_enabled && !ideal_sensors;
  sim.potentiometers.hysteresis_enabled = sensing.hysteresis_enabled && !ideal_sensors;
  sim.potentiometers.dead_band_enabled = sensing.dead_band_enabled && !ideal_sensors;
  sim.potentiometers.quantisation_enabled = !ideal_sensors;
  sim.peak_thrust_n = config.drive.PeakThrust_n();
  sim.top_leg_speed_mps = config.drive.top_leg_speed_mps;
  sim.velocity_loop_time_constant_s = config.simulation.velocity_loop_time_constant_s;
  sim.encoder_resolution_m = config.encoder.LegResolution_m(config.drive);
  sim.limit_switch_zone_m = config.simulation.limit_switch_zone_m;
  sim.initial_pose = initial_pose;
  sim.seed = config.simulation.seed;
  return sim;
}

}  // namespace teleop::master

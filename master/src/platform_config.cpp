#include "teleop/master/platform_config.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "teleop/core/config_reader.hpp"
#include "teleop/core/units.hpp"
#include "teleop/kinematics/home_pose.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"
#include "teleop/master/platform_bounds.hpp"

namespace teleop::master {
namespace {


std::array<double, kLegCount> JointAnglesRad(ConfigMap& map, std::string_view key) {
  const std::vector<double> degrees = map.Numbers(key, kLegCount, NumberRange::Closed(-360, 360));
  std::array<double, kLegCount> radians{};
  for (std::size_t i = 0; i < degrees.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      // Two joints at the same angle of one circle would sit on top of each other.
      const double apart = std::remainder(degrees[i] - degrees[j], 360.0);
      if (std::abs(apart) < 1e-6) {
        map.Fail(key, "joints " + std::to_string(j + 1) + " and " + std::to_string(i + 1) +
                          " are at the same angle");
      }
    }
    radians[i] = DegToRad(degrees[i]);
  }
  return radians;
}

kinematics::Hexapod ReadHexapod(ConfigMap& map) {
  const double base_radius_m = map.Number("base_radius_m", NumberRange::Positive());
  const auto base_angles_rad = JointAnglesRad(map, "base_angles_deg");
  const double platform_radius_m = map.Number("platform_radius_m", NumberRange::Positive());
  const auto platform_angles_rad = JointAnglesRad(map, "platform_angles_deg");
  const double min_length_m = map.Number("min_length_m", NumberRange::Positive());
  const double max_length_m = map.Number("max_length_m", NumberRange::Positive());
  if (!(min_length_m < max_length_m)) {
    map.Fail("max_length_m", "must be greater than min_length_m");
  }
  return kinematics::MakeCircularHexapod(base_radius_m, base_angles_rad, platform_radius_m,
                                         platform_angles_rad, min_length_m, max_length_m);
}

Eigen::Vector3d ReadVector3(ConfigMap& map, std::string_view key, NumberRange range) {
  const std::vector<double> values = map.Numbers(key, 3, range);
  return {values[0], values[1], values[2]};
}

// The level, centred pose at which the legs are at mid-stroke (kinematics::MidStrokeHeight).
double MidStrokeHeight(ConfigMap& actuators_map, const kinematics::Hexapod& hexapod) {
  const double height_m = kinematics::MidStrokeHeight(hexapod);
  if (!std::isfinite(height_m)) {
    actuators_map.Fail("max_length_m",
                       "the legs at mid-stroke are shorter than the joint circles are apart: "
                       "no level home pose exists");
  }
  return height_m;
}

void CheckHomeWithinRange(ConfigMap& map, const kinematics::Hexapod& hexapod,
                          const kinematics::PoseVector& home, std::string_view what) {
  const kinematics::LegLengths lengths = kinematics::LegLengthsAt(hexapod, home);
  for (int i = 0; i < kLegCount; ++i) {
    if (lengths[i] < hexapod.min_length_m || lengths[i] > hexapod.max_length_m) {
      map.Fail(lengths[i] < hexapod.min_length_m ? "min_length_m" : "max_length_m",
               std::string{what} + " leg " + std::to_string(i + 1) + " is " +
                   std::to_string(lengths[i]) + " m long at the home pose, outside its range");
    }
  }
}

control::AxisLimits ReadTranslationAxis(ConfigMap& envelope, std::string_view key) {
  ConfigMap axis = envelope.Map(key);
  control::AxisLimits limits;
  limits.displacement = axis.Number("displacement_m", NumberRange::Positive());
  limits.velocity = axis.Number("velocity_mps", NumberRange::Positive());
  limits.acceleration =
      axis.Number("acceleration_g", {0.0, bounds::kMaxTranslationAcceleration_g, true, false}) *
      kStandardGravity_mps2;
  axis.Finish();
  return limits;
}

control::AxisLimits ReadRotationAxis(ConfigMap& envelope, std::string_view key) {
  ConfigMap axis = envelope.Map(key);
  control::AxisLimits limits;
  limits.displacement =
      DegToRad(axis.Number("displacement_deg", {0.0, 90.0, true, true}));
  limits.velocity = DegToRad(axis.Number("velocity_dps", NumberRange::Positive()));
  limits.acceleration = DegToRad(axis.Number("acceleration_dps2", NumberRange::Positive()));
  axis.Finish();
  return limits;
}

PlatformConfig ReadPlatformConfig(ConfigMap& root) {
  PlatformConfig config;

  ConfigMap actuators = root.Map("actuators");
  config.actuators = ReadHexapod(actuators);
  config.home[2] = MidStrokeHeight(actuators, config.actuators);
  CheckHomeWithinRange(actuators, config.actuators, config.home, "actuator");
  actuators.Finish();

  ConfigMap potentiometers = root.Map("potentiometers");
  config.potentiometers = ReadHexapod(potentiometers);
  CheckHomeWithinRange(potentiometers, config.potentiometers, config.home, "potentiometer");
  PotentiometerSensing& sensing = config.potentiometer_sensing;
  sensing.adc_bits = static_cast<int>(potentiometers.Integer("adc_bits", 1, 24));
  sensing.noise_sigma_m = potentiometers.Number("noise_sigma_m", NumberRange::NonNegative());
  sensing.hysteresis_m = potentiometers.Number("hysteresis_m", NumberRange::NonNegative());
  sensing.dead_band_m = potentiometers.Number("dead_band_m", NumberRange::NonNegative());
  sensing.noise_enabled = potentiometers.Boolean("noise_enabled");
  sensing.hysteresis_enabled = potentiometers.Boolean("hysteresis_enabled");
  sensing.dead_band_enabled = potentiometers.Boolean("dead_band_enabled");
  potentiometers.Finish();

  ConfigMap platform = root.Map("platform");
  config.platform.mass_kg = platform.Number("mass_kg", NumberRange::Positive());
  config.platform.inertia_B_kgm2 =
      ReadVector3(platform, "inertia_kgm2", NumberRange::Positive());
  config.platform.p_BoBcm_B = ReadVector3(platform, "center_of_mass_m", NumberRange::Any());
  platform.Finish();

  ConfigMap leg = root.Map("leg");
  const double min_length_m = config.actuators.min_length_m;
  const NumberRange within_leg{0.0, min_length_m, false, true};
  config.leg.cylinder_mass_kg = leg.Number("cylinder_mass_kg", NumberRange::NonNegative());
  config.leg.piston_mass_kg = leg.Number("piston_mass_kg", NumberRange::NonNegative());
  config.leg.cylinder_com_from_base_m = leg.Number("cylinder_com_from_base_m", within_leg);
  config.leg.piston_com_from_platform_m = leg.Number("piston_com_from_platform_m", within_leg);
  config.leg.cylinder_transverse_inertia_kgm2 =
      leg.Number("cylinder_transverse_inertia_kgm2", NumberRange::NonNegative());
  config.leg.piston_transverse_inertia_kgm2 =
      leg.Number("piston_transverse_inertia_kgm2", NumberRange::NonNegative());
  leg.Finish();

  ConfigMap drive = root.Map("drive");
  config.drive.rated_speed_rpm = drive.Number("rated_speed_rpm", NumberRange::Positive());
  config.drive.rated_torque_Nm = drive.Number("rated_torque_Nm", NumberRange::Positive());
  config.drive.peak_torque_factor = drive.Number("peak_torque_factor", {1.0, 100.0});
  config.drive.screw_lead_m = drive.Number("screw_lead_m", NumberRange::Positive());
  config.drive.screw_efficiency = drive.Number("screw_efficiency", {0.0, 1.0, true, false});
  config.drive.top_leg_speed_mps = drive.Number("top_leg_speed_mps", NumberRange::Positive());
  drive.Finish();

  ConfigMap encoder = root.Map("encoder");
  config.encoder.pulses_per_rev = static_cast<int>(encoder.Integer("pulses_per_rev", 1, 1 << 24));
  config.encoder.counts_per_pulse = static_cast<int>(encoder.Integer("counts_per_pulse", 1, 4));
  encoder.Finish();

  ConfigMap envelope = root.Map("envelope");
  config.envelope.axes[0] = ReadTranslationAxis(envelope, "x");
  config.envelope.axes[1] = ReadTranslationAxis(envelope, "y");
  config.envelope.axes[2] = ReadTranslationAxis(envelope, "z");
  config.envelope.axes[3] = ReadRotationAxis(envelope, "roll");
  config.envelope.axes[4] = ReadRotationAxis(envelope, "pitch");
  config.envelope.axes[5] = ReadRotationAxis(envelope, "yaw");
  config.envelope.continuous_translation_m =
      envelope.Number("continuous_translation_m", NumberRange::Positive());
  config.envelope.continuous_rotation_rad =
      DegToRad(envelope.Number("continuous_rotation_deg", NumberRange::Positive()));
  envelope.Finish();

  ConfigMap controller = root.Map("controller");
  ControllerSettings& settings = config.controller;
  settings.period_s = controller.Number("period_s", {1e-5, 0.1});
  settings.potentiometer_feedback =
      controller.Choice("feedback", {"encoder", "potentiometers"}) == "potentiometers";
  settings.dynamics_feedforward = controller.Boolean("dynamics_feedforward");
  ConfigMap pid = controller.Map("leg_pid");
  settings.kp_per_s = pid.Number("kp_per_s", NumberRange::Closed(0.0, bounds::kMaxLegKp_per_s));
  settings.ki_per_s2 =
      pid.Number("ki_per_s2", NumberRange::Closed(0.0, bounds::kMaxLegKi_per_s2));
  settings.kd_s = pid.Number("kd_s", NumberRange::Closed(0.0, bounds::kMaxLegKd_s));
  settings.derivative_filter_s =
      pid.Number("derivative_filter_s",
                 NumberRange::Closed(0.0, bounds::kMaxLegDerivativeFilter_s));
  // The drives cannot go faster than their top leg speed; a loop that asks for more has lost
  // its output limit.
  settings.output_limit_mps = pid.Number(
      "output_limit_mps", {0.0, config.drive.top_leg_speed_mps, true, false});
  settings.anti_windup = pid.Choice("anti_windup", {"none", "clamping", "back_calculation"});
  settings.back_calculation_gain_per_s = pid.Number(
      "back_calculation_gain_per_s", {0.0, bounds::kMaxLegBackCalculationGain_per_s, true, false});
  pid.Finish();
  settings.parking_fraction = controller.Number("parking_fraction", {0.0, 1.0, true, false});
  settings.soft_limit_margin_m = controller.Number("soft_limit_margin_m", NumberRange::NonNegative());
  settings.max_following_error_m = controller.Number(
      "max_following_error_m", {0.0, bounds::kMaxFollowingError_m, true, false});
  settings.max_disagreement_m =
      controller.Number("max_disagreement_m", {0.0, bounds::kMaxDisagreement_m, true, false});
  settings.max_disagreement_rad = DegToRad(controller.Number(
      "max_disagreement_deg", {0.0, bounds::kMaxDisagreement_deg, true, false}));
  // The debounce is counted in cycles and bounded in time (one cycle at the least).
  const auto max_debounce_cycles = static_cast<long long>(
      std::floor(bounds::kMaxFaultDebounce_s / settings.period_s + 1e-9));
  settings.fault_debounce_cycles = static_cast<int>(
      controller.Integer("fault_debounce_cycles", 1, std::max(1LL, max_debounce_cycles)));
  settings.setpoint_timeout_s = controller.Number(
      "setpoint_timeout_s", {0.0, bounds::kMaxSetpointTimeout_s, true, false});
  settings.homing_cycles = static_cast<int>(controller.Integer("homing_cycles", 1, 100000));
  settings.overrun_streak_limit =
      static_cast<int>(controller.Integer("overrun_streak_limit", 1, bounds::kMaxOverrunStreak));
  controller.Finish();

  ConfigMap simulation = root.Map("simulation");
  config.simulation.velocity_loop_time_constant_s =
      simulation.Number("velocity_loop_time_constant_s", NumberRange::Positive());
  config.simulation.limit_switch_zone_m =
      simulation.Number("limit_switch_zone_m", NumberRange::NonNegative());
  config.simulation.seed =
      static_cast<std::uint64_t>(simulation.Integer("seed", 0, 1LL << 62));
  simulation.Finish();

  root.Finish();
  return config;
}

}  // namespace

double Drive::RatedThrust_n() const noexcept {
  return 2.0 * std::numbers::pi * rated_torque_Nm * screw_efficiency / screw_lead_m;
}

double Drive::PeakThrust_n() const noexcept { return RatedThrust_n() * peak_torque_factor; }

double Encoder::LegResolution_m(const Drive& drive) const noexcept {
  return drive.screw_lead_m / (static_cast<double>(pulses_per_rev) * counts_per_pulse);
}

PlatformConfig LoadPlatformConfig(const std::filesystem::path& path) {
  ConfigMap root = ConfigMap::LoadFile(path);
  return ReadPlatformConfig(root);
}

PlatformConfig ParsePlatformConfig(std::string_view yaml_text, const std::string& source_name) {
  ConfigMap root = ConfigMap::LoadString(yaml_text, source_name);
  return ReadPlatformConfig(root);
}

}  // namespace teleop::master

#pragma once
/// @file
/// The platform configuration (`deploy/config/platform.yaml`), loaded once into typed,
/// validated structs. All values SI; the file's degrees and g are converted on loading.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "teleop/control/motion_limiter.hpp"
#include "teleop/kinematics/hexapod.hpp"

namespace teleop::master {

/// Mass properties of the moving platform (thesis Table 1).
struct PlatformBody {
  double mass_kg = 0.0;
  /// Principal moments of inertia about the centre of mass, in B (kg m^2).
  Eigen::Vector3d inertia_B_kgm2 = Eigen::Vector3d::Zero();
  /// Centre of mass in B (m).
  Eigen::Vector3d p_BoBcm_B = Eigen::Vector3d::Zero();
};

/// Mass properties of one actuated leg: a cylinder on a universal joint at the base and a
/// piston on a spherical joint at the platform (thesis section 3.3, after Tsai).
struct LegBody {
  double cylinder_mass_kg = 0.0;
  double piston_mass_kg = 0.0;
  /// e1: the cylinder's centre of mass from the base joint, along the leg (m).
  double cylinder_com_from_base_m = 0.0;
  /// e2: the piston's centre of mass from the platform joint, along the leg (m).
  double piston_com_from_platform_m = 0.0;
  /// Inertia about an axis through the centre of mass, across the leg (kg m^2).
  double cylinder_transverse_inertia_kgm2 = 0.0;
  double piston_transverse_inertia_kgm2 = 0.0;
};

/// The servo drive and ball screw of each leg.
struct Drive {
  double rated_speed_rpm = 0.0;
  double rated_torque_Nm = 0.0;
  double peak_torque_factor = 0.0;  ///< peak torque / rated torque
  double screw_lead_m = 0.0;        ///< leg travel per motor revolution
  double screw_efficiency = 0.0;
  double top_leg_speed_mps = 0.0;
  /// Thrust along the leg at rated torque: 2 pi T eta / lead (N).
  [[nodiscard]] double RatedThrust_n() const noexcept;
  [[nodiscard]] double PeakThrust_n() const noexcept;
};

/// The motor encoder of each leg.
struct Encoder {
  int pulses_per_rev = 0;
  int counts_per_pulse = 0;  ///< 4 for quadrature decoding
  /// Leg travel per count: lead / (pulses * counts per pulse) (m).
  [[nodiscard]] double LegResolution_m(const Drive& drive) const noexcept;
};

/// The six linear potentiometers' electrical side and their imperfections (thesis 4.3.1).
struct PotentiometerSensing {
  int adc_bits = 0;  ///< quantisation over the hexapod's [min, max] length range
  double noise_sigma_m = 0.0;
  double hysteresis_m = 0.0;
  double dead_band_m = 0.0;
  bool noise_enabled = false;
  bool hysteresis_enabled = false;
  bool dead_band_enabled = false;
};

/// The motion envelope: Table 2 per axis [x, y, z, roll, pitch, yaw], and the Table 3 minimum
/// working space for continuous motion.
struct MotionEnvelope {
  /// Limits of each pose axis (thesis Table 2), in the motion limiter's own type so that the
  /// envelope reaches it unchanged.
  std::array<control::AxisLimits, control::kPoseAxisCount> axes{};
  double continuous_translation_m = 0.0;
  double continuous_rotation_rad = 0.0;
};

/// How the master's platform loop runs (the `controller` section).
struct ControllerSettings {
  double period_s = 0.001;
  bool potentiometer_feedback = false;  ///< false: encoder leg lengths
  bool dynamics_feedforward = true;
  double kp_per_s = 0.0;
  double ki_per_s2 = 0.0;
  double kd_s = 0.0;
  double derivative_filter_s = 0.0;
  double output_limit_mps = 0.0;
  std::string anti_windup;  ///< "none", "clamping" or "back_calculation"
  double back_calculation_gain_per_s = 0.0;
  double parking_fraction = 0.0;
  double soft_limit_margin_m = 0.0;
  double max_following_error_m = 0.0;
  double max_disagreement_m = 0.0;
  double max_disagreement_rad = 0.0;
  int fault_debounce_cycles = 0;
  double setpoint_timeout_s = 0.0;
  int homing_cycles = 0;
  int overrun_streak_limit = 0;
};

/// The simulated platform's own parameters (the `simulation` section).
struct SimulationSettings {
  double velocity_loop_time_constant_s = 0.0;
  double limit_switch_zone_m = 0.0;
  std::uint64_t seed = 0;
};

struct PlatformConfig {
  kinematics::Hexapod actuators;
  kinematics::Hexapod potentiometers;
  /// Home pose: level, centred, every actuated leg at mid-stroke (derived on loading).
  kinematics::PoseVector home = kinematics::PoseVector::Zero();
  PlatformBody platform;
  LegBody leg;
  Drive drive;
  Encoder encoder;
  PotentiometerSensing potentiometer_sensing;
  MotionEnvelope envelope;
  ControllerSettings controller;
  SimulationSettings simulation;
};

/// Loads and validates a platform configuration. Throws ConfigError naming the file, line
/// and key of the first problem: an unknown, missing or mistyped key, a non-finite or
/// out-of-range value, or values that contradict each other (duplicate joint angles, a
/// minimum length not below the maximum, a home pose outside a hexapod's range, ...).
[[nodiscard]] PlatformConfig LoadPlatformConfig(const std::filesystem::path& path);

/// The same from text in memory (for tests); `source_name` names it in errors.
[[nodiscard]] PlatformConfig ParsePlatformConfig(std::string_view yaml_text,
                                                 const std::string& source_name);

}  // namespace teleop::master

#include "teleop/master/platform_config.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "config_error.hpp"
#include "teleop/core/config_reader.hpp"
#include "teleop/core/units.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"
#include "thesis_platform.hpp"

namespace teleop::master {
namespace {

const char* const kDefaultConfig = TELEOP_DEFAULT_PLATFORM_CONFIG;

std::string DefaultText() {
  std::ifstream file(kDefaultConfig);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// The default text with `from` replaced once by `to` (the test fails if `from` is absent).
std::string Mutated(const std::string& from, const std::string& to) {
  std::string text = DefaultText();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the default configuration";
  if (at != std::string::npos) {
    text.replace(at, from.size(), to);
  }
  return text;
}

int LineOf(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

ConfigError ErrorOf(const std::string& text) {
  return test::ConfigErrorOf([&] { (void)ParsePlatformConfig(text, "platform.yaml"); });
}

void ExpectPoint(const Eigen::Vector3d& point, double radius_m, double angle_deg) {
  EXPECT_NEAR(point.x(), radius_m * std::cos(DegToRad(angle_deg)), 1e-15);
  EXPECT_NEAR(point.y(), radius_m * std::sin(DegToRad(angle_deg)), 1e-15);
  EXPECT_EQ(point.z(), 0.0);
}

TEST(PlatformConfig, DefaultHoldsTheThesisValues) {
  const PlatformConfig config = LoadPlatformConfig(kDefaultConfig);
  const std::array<double, 6> base_deg{10, 110, 130, 230, 250, 350};
  const std::array<double, 6> platform_deg{50, 70, 170, 190, 290, 310};
  const std::array<double, 6> pot_base_deg{70, 170, 190, 290, 310, 50};
  const std::array<double, 6> pot_platform_deg{110, 130, 230, 250, 350, 10};
  for (std::size_t i = 0; i < 6; ++i) {
    ExpectPoint(config.actuators.p_AoAi_A[i], 0.2125, base_deg[i]);
    ExpectPoint(config.actuators.p_BoBi_B[i], 0.1625, platform_deg[i]);
    ExpectPoint(config.potentiometers.p_AoAi_A[i], 0.19, pot_base_deg[i]);
    ExpectPoint(config.potentiometers.p_BoBi_B[i], 0.15, pot_platform_deg[i]);
  }
  EXPECT_EQ(config.actuators.min_length_m, 0.698);
  EXPECT_EQ(config.actuators.max_length_m, 0.948);
  EXPECT_EQ(config.potentiometers.min_length_m, 0.65);
  EXPECT_EQ(config.potentiometers.max_length_m, 0.95);

  EXPECT_EQ(config.platform.mass_kg, 5.0);
  EXPECT_EQ(config.platform.inertia_B_kgm2, Eigen::Vector3d(0.05127, 0.05466, 0.1046));
  EXPECT_EQ(config.platform.p_BoBcm_B, Eigen::Vector3d::Zero());
  EXPECT_EQ(config.leg.cylinder_mass_kg, 1.0);
  EXPECT_EQ(config.leg.piston_mass_kg, 1.0);
  EXPECT_EQ(config.leg.cylinder_com_from_base_m, 0.25);
  EXPECT_EQ(config.leg.piston_com_from_platform_m, 0.25);
  EXPECT_EQ(config.leg.cylinder_transverse_inertia_kgm2, 0.01);
  EXPECT_EQ(config.leg.piston_transverse_inertia_kgm2, 0.01);

  // 2 pi * 0.318 N m * 0.9 / 0.010 m = 179.825 N rated, three times that at peak.
  EXPECT_NEAR(config.drive.RatedThrust_n(), 179.825, 0.001);
  EXPECT_NEAR(config.drive.PeakThrust_n(), 539.474, 0.001);
  EXPECT_EQ(config.drive.top_leg_speed_mps, 0.5);
  EXPECT_EQ(config.drive.rated_speed_rpm, 3000.0);
  EXPECT_NEAR(config.encoder.LegResolution_m(config.drive), 1e-6, 1e-18);

  const PotentiometerSensing& pot = config.potentiometer_sensing;
  EXPECT_EQ(pot.adc_bits, 12);
  EXPECT_EQ(pot.noise_sigma_m, 1e-4);
  EXPECT_EQ(pot.hysteresis_m, 2e-4);
  EXPECT_EQ(pot.dead_band_m, 1e-4);
  EXPECT_TRUE(pot.noise_enabled && pot.hysteresis_enabled && pot.dead_band_enabled);

  for (int axis = 0; axis < 3; ++axis) {
    const control::AxisLimits& limits = config.envelope.axes[static_cast<std::size_t>(axis)];
    EXPECT_EQ(limits.displacement, 0.125);
    EXPECT_EQ(limits.velocity, 0.3);
    EXPECT_NEAR(limits.acceleration, (axis == 2 ? 0.5 : 0.3) * 9.80665, 1e-12);
  }
  for (int axis = 3; axis < 6; ++axis) {
    const control::AxisLimits& limits = config.envelope.axes[static_cast<std::size_t>(axis)];
    EXPECT_NEAR(limits.displacement, 25.0 * std::numbers::pi / 180.0, 1e-15);
    EXPECT_NEAR(limits.velocity, 20.0 * std::numbers::pi / 180.0, 1e-15);
    EXPECT_NEAR(limits.acceleration, 60.0 * std::numbers::pi / 180.0, 1e-15);
  }
  EXPECT_EQ(config.envelope.continuous_translation_m, 0.00225);
  EXPECT_NEAR(config.envelope.continuous_rotation_rad, 4.0 * std::numbers::pi / 180.0, 1e-15);
}

TEST(PlatformConfig, HomeIsLevelWithEveryLegAtMidStroke) {
  const PlatformConfig config = LoadPlatformConfig(kDefaultConfig);
  EXPECT_NEAR(config.home[2], 0.811586, 5e-7);  // the reference sheet's z0, to 6 digits
  for (const int axis : {0, 1, 3, 4, 5}) {
    EXPECT_EQ(config.home[axis], 0.0);
  }
  const kinematics::LegLengths lengths = kinematics::LegLengthsAt(config.actuators, config.home);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(lengths[i], 0.823, 1e-12) << "leg " << i + 1;
  }
}

TEST(PlatformConfig, UnknownKeyIsAnError) {
  const std::string text = Mutated("\nplatform:\n", "\nplatform:\n  colour: red\n");
  const ConfigError error = ErrorOf(text);
  EXPECT_EQ(error.key(), "platform.colour");
  EXPECT_EQ(error.line(), LineOf(text, "colour"));
  EXPECT_NE(std::string{error.what()}.find("platform.yaml:"), std::string::npos);
  EXPECT_NE(std::string{error.what()}.find("unknown key"), std::string::npos);
}

TEST(PlatformConfig, MissingKeyIsAnError) {
  const ConfigError error = ErrorOf(Mutated("  screw_efficiency: 0.9", "  # screw_efficiency: 0.9"));
  EXPECT_EQ(error.key(), "drive.screw_efficiency");
  EXPECT_NE(std::string{error.what()}.find("missing key"), std::string::npos);
}

TEST(PlatformConfig, WrongTypeIsAnError) {
  const ConfigError error = ErrorOf(Mutated("adc_bits: 12", "adc_bits: twelve"));
  EXPECT_EQ(error.key(), "potentiometers.adc_bits");
  EXPECT_GT(error.line(), 0);
}

TEST(PlatformConfig, NonFiniteValueIsAnError) {
  const std::string text = Mutated("platform_radius_m: 0.1625", "platform_radius_m: .nan");
  const ConfigError error = ErrorOf(text);
  EXPECT_EQ(error.key(), "actuators.platform_radius_m");
  EXPECT_EQ(error.line(), LineOf(text, ".nan"));
}

TEST(PlatformConfig, NonPositiveRadiusIsAnError) {
  EXPECT_EQ(ErrorOf(Mutated("base_radius_m: 0.2125", "base_radius_m: 0")).key(),
            "actuators.base_radius_m");
  EXPECT_EQ(ErrorOf(Mutated("base_radius_m: 0.19", "base_radius_m: -0.19")).key(),
            "potentiometers.base_radius_m");
}

TEST(PlatformConfig, MinLengthNotBelowMaxIsAnError) {
  const std::string text = Mutated("min_length_m: 0.698", "min_length_m: 0.948");
  const ConfigError error = ErrorOf(text);
  EXPECT_EQ(error.key(), "actuators.max_length_m");
  EXPECT_NE(std::string{error.what()}.find("greater than min_length_m"), std::string::npos);
}

TEST(PlatformConfig, DuplicateJointAnglesAreAnError) {
  const ConfigError same = ErrorOf(
      Mutated("base_angles_deg: [10, 110, 130", "base_angles_deg: [10, 110, 110"));
  EXPECT_EQ(same.key(), "actuators.base_angles_deg");
  EXPECT_NE(std::string{same.what()}.find("joints 2 and 3"), std::string::npos) << same.what();
  // -350 deg is 10 deg: the same joint position.
  const ConfigError wrapped = ErrorOf(
      Mutated("base_angles_deg: [10, 110, 130, 230, 250, 350]",
              "base_angles_deg: [10, 110, 130, 230, 250, -350]"));
  EXPECT_EQ(wrapped.key(), "actuators.base_angles_deg");
  EXPECT_NE(std::string{wrapped.what()}.find("joints 1 and 6"), std::string::npos);
}

TEST(PlatformConfig, WrongNumberOfJointAnglesIsAnError) {
  EXPECT_EQ(ErrorOf(Mutated("[50, 70, 170, 190, 290, 310]", "[50, 70, 170, 190, 290]")).key(),
            "actuators.platform_angles_deg");
}

TEST(PlatformConfig, OutOfRangeValuesAreErrors) {
  EXPECT_EQ(ErrorOf(Mutated("screw_efficiency: 0.9", "screw_efficiency: 1.5")).key(),
            "drive.screw_efficiency");
  EXPECT_EQ(ErrorOf(Mutated("cylinder_com_from_base_m: 0.25", "cylinder_com_from_base_m: 0.9"))
                .key(),
            "leg.cylinder_com_from_base_m");
  EXPECT_EQ(ErrorOf(Mutated("roll: {displacement_deg: 25", "roll: {displacement_deg: 95")).key(),
            "envelope.roll.displacement_deg");
  EXPECT_EQ(ErrorOf(Mutated("adc_bits: 12", "adc_bits: 40")).key(), "potentiometers.adc_bits");
}

TEST(PlatformConfig, HomeOutsideThePotentiometerRangeIsAnError) {
  const ConfigError error = ErrorOf(Mutated("max_length_m: 0.95", "max_length_m: 0.80"));
  EXPECT_EQ(error.key(), "potentiometers.max_length_m");
  EXPECT_NE(std::string{error.what()}.find("at the home pose"), std::string::npos);
}

// Each setting that would loosen the platform's safety, beyond its bound: refused, naming the
// file, the line of the value and the key. Values just past a bound sit beside absurd ones, so
// that a bound that is off (or compares the wrong way) fails here.
TEST(PlatformConfigBounds, EachDangerousSettingIsRefusedNamingItsFileLineAndKey) {
  struct Case {
    const char* from;
    const char* to;
    const char* key;
  };
  const Case cases[] = {
      {"kp_per_s: 40", "kp_per_s: 1e300", "controller.leg_pid.kp_per_s"},
      {"kp_per_s: 40", "kp_per_s: 200.1", "controller.leg_pid.kp_per_s"},
      {"ki_per_s2: 400", "ki_per_s2: 10001", "controller.leg_pid.ki_per_s2"},
      {"kd_s: 0 ", "kd_s: 0.011 ", "controller.leg_pid.kd_s"},
      {"derivative_filter_s: 0.002", "derivative_filter_s: 0.11",
       "controller.leg_pid.derivative_filter_s"},
      {"output_limit_mps: 0.5", "output_limit_mps: 0.51", "controller.leg_pid.output_limit_mps"},
      {"back_calculation_gain_per_s: 20", "back_calculation_gain_per_s: 1001",
       "controller.leg_pid.back_calculation_gain_per_s"},
      {"max_following_error_m: 0.005", "max_following_error_m: 0.021",
       "controller.max_following_error_m"},
      {"max_disagreement_m: 0.003", "max_disagreement_m: 0.011", "controller.max_disagreement_m"},
      {"max_disagreement_deg: 0.6", "max_disagreement_deg: 2.1",
       "controller.max_disagreement_deg"},
      {"fault_debounce_cycles: 5", "fault_debounce_cycles: 51", "controller.fault_debounce_cycles"},
      {"setpoint_timeout_s: 0.1", "setpoint_timeout_s: 1e12", "controller.setpoint_timeout_s"},
      {"setpoint_timeout_s: 0.1", "setpoint_timeout_s: 0.51", "controller.setpoint_timeout_s"},
      {"overrun_streak_limit: 10", "overrun_streak_limit: 101", "controller.overrun_streak_limit"},
      {"acceleration_g: 0.5}", "acceleration_g: 1.01}", "envelope.z.acceleration_g"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    const std::string text = Mutated(c.from, c.to);
    const ConfigError error = ErrorOf(text);
    EXPECT_EQ(error.file(), "platform.yaml");
    EXPECT_EQ(error.line(), LineOf(text, c.to)) << error.what();
    EXPECT_EQ(error.key(), c.key) << error.what();
    EXPECT_NE(std::string(error.what()).find("out of range"), std::string::npos) << error.what();
  }
}

// Every value at its bound is accepted: the bounds are where their comments say, inclusive.
TEST(PlatformConfigBounds, ValuesAtTheirBoundsLoad) {
  const std::vector<std::vector<std::pair<const char*, const char*>>> at_bounds = {
      {{"kp_per_s: 40", "kp_per_s: 200"}, {"ki_per_s2: 400", "ki_per_s2: 10000"},
       {"kd_s: 0 ", "kd_s: 0.01 "}, {"derivative_filter_s: 0.002", "derivative_filter_s: 0.1"},
       {"back_calculation_gain_per_s: 20", "back_calculation_gain_per_s: 1000"}},
      {{"max_following_error_m: 0.005", "max_following_error_m: 0.02"},
       {"max_disagreement_m: 0.003", "max_disagreement_m: 0.01"},
       {"max_disagreement_deg: 0.6", "max_disagreement_deg: 2"},
       {"fault_debounce_cycles: 5", "fault_debounce_cycles: 50"},
       {"setpoint_timeout_s: 0.1", "setpoint_timeout_s: 0.5"},
       {"overrun_streak_limit: 10", "overrun_streak_limit: 100"}},
      {{"acceleration_g: 0.5}", "acceleration_g: 1}"}},
  };
  for (const auto& edits : at_bounds) {
    std::string text = DefaultText();
    for (const auto& [from, to] : edits) {
      const auto at = text.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      text.replace(at, std::string(from).size(), to);
    }
    SCOPED_TRACE(edits.front().second);
    EXPECT_NO_THROW((void)ParsePlatformConfig(text, "platform.yaml"));
  }
}

// The debounce is bounded in time: at a 10 ms period the same 0.05 s is 5 cycles.
TEST(PlatformConfigBounds, TheFaultDebounceIsBoundedInTime) {
  std::string text = Mutated("period_s: 0.001", "period_s: 0.01");
  EXPECT_NO_THROW((void)ParsePlatformConfig(text, "platform.yaml"));
  const auto at = text.find("fault_debounce_cycles: 5");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string("fault_debounce_cycles: 5").size(), "fault_debounce_cycles: 6");
  EXPECT_EQ(ErrorOf(text).key(), "controller.fault_debounce_cycles");
}

TEST(PlatformConfig, MissingFileIsAnError) {
  EXPECT_THROW((void)LoadPlatformConfig("/nonexistent/platform.yaml"), ConfigError);
}

// The kinematics tests run on the thesis platform typed in from its reference numbers; the
// default configuration file must describe the same platform.
TEST(PlatformConfig, TheDefaultFileIsTheThesisPlatformOfTheKinematicsTests) {
  const PlatformConfig config = LoadPlatformConfig(kDefaultConfig);
  const kinematics::testing::ThesisPlatform& thesis = kinematics::testing::Thesis();
  const auto expect_same = [](const kinematics::Hexapod& file, const kinematics::Hexapod& typed,
                              const char* name) {
    for (std::size_t i = 0; i < kLegCount; ++i) {
      EXPECT_LT((file.p_AoAi_A[i] - typed.p_AoAi_A[i]).norm(), 1e-12) << name << " leg " << i;
      EXPECT_LT((file.p_BoBi_B[i] - typed.p_BoBi_B[i]).norm(), 1e-12) << name << " leg " << i;
    }
    EXPECT_DOUBLE_EQ(file.min_length_m, typed.min_length_m) << name;
    EXPECT_DOUBLE_EQ(file.max_length_m, typed.max_length_m) << name;
  };
  expect_same(config.actuators, thesis.actuators, "actuators");
  expect_same(config.potentiometers, thesis.potentiometers, "potentiometers");
  EXPECT_LT((config.home - thesis.home).cwiseAbs().maxCoeff(), 1e-12);
  for (std::size_t axis = 0; axis < 6; ++axis) {
    EXPECT_NEAR(config.envelope.axes[axis].displacement, thesis.envelope.axes[axis].displacement,
                1e-12)
        << axis;
  }
  EXPECT_NEAR(config.envelope.continuous_translation_m, thesis.envelope.continuous_translation_m,
              1e-12);
  EXPECT_NEAR(config.envelope.continuous_rotation_rad, thesis.envelope.continuous_rotation_rad,
              1e-12);
}

}  // namespace
}  // namespace teleop::master

// The IMU and kinematic-vehicle cue sources.

#include "teleop/cueing/cue_sources.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "teleop/core/setup_error.hpp"

namespace teleop::cueing {
namespace {

constexpr double kG = kStandardGravity_mps2;

TEST(ImuCue, CopiesTheReadingsInFrameV) {
  const VehicleCue cue = CueFromImu({0.5, -0.25, 9.7}, {0.01, -0.02, 0.3});
  EXPECT_EQ(cue.specific_force_V_mps2, Eigen::Vector3d(0.5, -0.25, 9.7));
  EXPECT_EQ(cue.angular_rate_V_radps, Eigen::Vector3d(0.01, -0.02, 0.3));
  EXPECT_TRUE(IsFinite(cue));
  EXPECT_FALSE(IsFinite(CueFromImu({0.0, std::nan(""), kG}, {0.0, 0.0, 0.0})));
}

TEST(KinematicVehicle, ConfigErrorsAreNamed) {
  EXPECT_EQ(KinematicVehicleConfigError(KinematicVehicleConfig{}), "");
  KinematicVehicleConfig bad;
  bad.wheelbase_m = 0.0;
  EXPECT_NE(KinematicVehicleConfigError(bad).find("wheelbase_m"), std::string::npos);
  bad = {};
  bad.acceleration_corner_radps = 1000.0;  // above a quarter of 100 Hz
  EXPECT_NE(KinematicVehicleConfigError(bad).find("acceleration_corner_radps"), std::string::npos);
  bad = {};
  bad.max_road_wheel_angle_rad = 2.0;
  EXPECT_THROW((void)MakeKinematicVehicle(bad), SetupError);
}

// Steady cornering: lateral v^2 tan(delta) / L, yaw rate v tan(delta) / L, both positive for
// a left turn; no longitudinal spike at start-up although the car is already moving.
TEST(KinematicVehicle, SteadyTurnGivesTheBicycleValues) {
  const KinematicVehicle model = MakeKinematicVehicle(KinematicVehicleConfig{});
  KinematicVehicleState state;
  const double v = 5.0;
  const double delta = 0.2;
  for (int k = 0; k < 50; ++k) {
    const KinematicCue out = KinematicVehicleStep(model, state, v, delta);
    ASSERT_TRUE(out.valid);
    EXPECT_NEAR(out.cue.specific_force_V_mps2.x(), 0.0, 1e-12);
    EXPECT_NEAR(out.cue.specific_force_V_mps2.y(), v * v * std::tan(delta) / 1.605, 1e-12);
    EXPECT_EQ(out.cue.specific_force_V_mps2.z(), kG);
    EXPECT_NEAR(out.cue.angular_rate_V_radps.z(), v * std::tan(delta) / 1.605, 1e-12);
    EXPECT_EQ(out.cue.angular_rate_V_radps.x(), 0.0);
  }
  // Reversing with the wheel to the left: the car yaws right, still accelerates to the left.
  KinematicVehicleState reverse;
  const KinematicCue back = KinematicVehicleStep(model, reverse, -2.0, 0.3);
  EXPECT_LT(back.cue.angular_rate_V_radps.z(), 0.0);
  EXPECT_GT(back.cue.specific_force_V_mps2.y(), 0.0);
}

// A speed ramp of 1.5 m/s^2 gives a longitudinal specific force of 1.5 m/s^2 once the
// derivative filter has settled (a first-order lag of 0.1 s).
TEST(KinematicVehicle, SpeedRampGivesItsSlope) {
  const KinematicVehicleConfig config;
  const KinematicVehicle model = MakeKinematicVehicle(config);
  KinematicVehicleState state;
  KinematicCue out;
  for (int k = 0; k < 300; ++k) {
    out = KinematicVehicleStep(model, state, 1.0 + 1.5 * config.period_s * k, 0.0);
  }
  // Tustin's filtered derivative of a sampled ramp settles on the slope exactly.
  EXPECT_NEAR(out.cue.specific_force_V_mps2.x(), 1.5, 1e-6);
  EXPECT_NEAR(out.cue.specific_force_V_mps2.y(), 0.0, 1e-12);
}

TEST(KinematicVehicle, NonFiniteInputIsInvalidAndNeutral) {
  const KinematicVehicle model = MakeKinematicVehicle(KinematicVehicleConfig{});
  KinematicVehicleState state;
  (void)KinematicVehicleStep(model, state, 3.0, 0.1);
  const KinematicCue out = KinematicVehicleStep(model, state, std::nan(""), 0.1);
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.cue.specific_force_V_mps2, Eigen::Vector3d(0.0, 0.0, kG));
  EXPECT_EQ(out.cue.angular_rate_V_radps, Eigen::Vector3d::Zero());
  // The derivative was left alone: the same speed again gives no acceleration.
  EXPECT_NEAR(KinematicVehicleStep(model, state, 3.0, 0.1).cue.specific_force_V_mps2.x(), 0.0,
              1e-12);
}

TEST(KinematicVehicle, RoadWheelAngleIsClampedSoTheCueStaysFinite) {
  const KinematicVehicleConfig config;
  const KinematicVehicle model = MakeKinematicVehicle(config);
  KinematicVehicleState state;
  const KinematicCue out = KinematicVehicleStep(model, state, 4.0, std::numbers::pi / 2.0);
  EXPECT_TRUE(IsFinite(out.cue));
  EXPECT_NEAR(out.cue.angular_rate_V_radps.z(),
              4.0 * std::tan(config.max_road_wheel_angle_rad) / config.wheelbase_m, 1e-12);
}

}  // namespace
}  // namespace teleop::cueing

// Bumps on the road: the scenario format's bump entries, the road's height under the ride
// model's corners, and the IMU's reading of a vehicle crossing a bump (heave and pitch for a
// bump across the lane, roll as well for a one-sided one, nothing on a flat road).

#include "teleop/vehicle/road.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "config_error.hpp"
#include "teleop/core/config_reader.hpp"
#include "teleop/core/units.hpp"
#include "teleop/vehicle/motion_sensors.hpp"
#include "teleop/vehicle/scenario.hpp"

namespace teleop::vehicle {
namespace {

constexpr double kG = kStandardGravity_mps2;

constexpr const char* kWithBumps = R"(name: bumps
duration_s: 10
start: {x_m: 0, y_m: 0, yaw_deg: 0}
obstacles: {}
bumps:
  bump_1: {from_m: [10, -2], to_m: [10, 2], length_m: 1.0, height_m: 0.05, side: both}
  bump_2: {from_m: [20, -2], to_m: [20, 2], length_m: 0.5, height_m: 0.03, side: left}
  bump_3: {from_m: [30, -2], to_m: [30, 2], length_m: 2, height_m: 0.1}
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

void ExpectError(const std::string& text, int line, const std::string& key) {
  SCOPED_TRACE(text);
  test::ExpectConfigError([&] { (void)ParseScenario(text, "bad.yaml"); }, "bad.yaml", line, key);
}

TEST(RoadBumpFormat, ParsesEveryField) {
  const Scenario s = ParseScenario(kWithBumps, "bumps.yaml");
  ASSERT_EQ(s.world.bumps.size(), 3U);
  EXPECT_EQ(s.world.bumps[0].p_WoA_W_m, Eigen::Vector2d(10, -2));
  EXPECT_EQ(s.world.bumps[0].p_WoB_W_m, Eigen::Vector2d(10, 2));
  EXPECT_EQ(s.world.bumps[0].length_m, 1.0);
  EXPECT_EQ(s.world.bumps[0].height_m, 0.05);
  EXPECT_EQ(s.world.bumps[0].side, BumpSide::kBoth);
  EXPECT_EQ(s.world.bumps[1].side, BumpSide::kLeft);
  EXPECT_EQ(s.world.bumps[2].side, BumpSide::kBoth) << "side defaults to both";
  // Bumps are optional.
  const std::string text = kWithBumps;
  const std::string none = text.substr(0, text.find("bumps:"));
  EXPECT_TRUE(ParseScenario(none, "none.yaml").world.bumps.empty());
}

TEST(RoadBumpFormat, RejectsBadBumpsNamingLineAndKey) {
  const std::string good = kWithBumps;
  ExpectError(Replace(good, "side: left", "side: middle"), 7, "bumps.bump_2.side");
  ExpectError(Replace(good, "height_m: 0.1", "height_m: 0.5"), 8, "bumps.bump_3.height_m");
  ExpectError(Replace(good, "length_m: 0.5", "length_m: 0"), 7, "bumps.bump_2.length_m");
  ExpectError(Replace(good, "to_m: [10, 2]", "to_m: [10, -2]"), 6, "bumps.bump_1.to_m");
  ExpectError(Replace(good, "height_m: 0.1}", "height_m: 0.1, width_m: 3}"), 8,
              "bumps.bump_3.width_m");
  ExpectError(Replace(good, "height_m: 0.1}", "}"), 8, "bumps.bump_3.height_m");
  ExpectError(Replace(good, "bump_3:", "bump_4:"), 8, "bumps.bump_4");
}

TEST(RoadBump, HeightIsTheThesisProfileAcrossTheCrest) {
  RoadBump bump;
  bump.p_WoA_W_m = {10.0, -2.0};
  bump.p_WoB_W_m = {10.0, 2.0};
  std::vector<RoadBump> bumps{bump};
  EXPECT_NEAR(RoadHeight(bumps, {10.0, 0.0}), 0.05, 1e-15);
  EXPECT_NEAR(RoadHeight(bumps, {10.25, 1.0}), 0.025, 1e-15);
  EXPECT_NEAR(RoadHeight(bumps, {9.75, -1.0}), 0.025, 1e-15);
  EXPECT_EQ(RoadHeight(bumps, {10.51, 0.0}), 0.0);
  EXPECT_EQ(RoadHeight(bumps, {10.0, 2.01}), 0.0) << "beside the lane";
  // A left-side bump (A on the right of an east-bound driver, so left is north) covers only
  // the half towards B.
  bumps[0].side = BumpSide::kLeft;
  EXPECT_NEAR(RoadHeight(bumps, {10.0, 1.0}), 0.05, 1e-15);
  EXPECT_EQ(RoadHeight(bumps, {10.0, -1.0}), 0.0);
  EXPECT_TRUE(RoadHeight({}, {10.0, 0.0}) == 0.0);
}

struct ImuPeaks {
  double f_z_max = -1e9, f_z_min = 1e9;
  double pitch_rate_max = 0.0, pitch_rate_min = 0.0;
  double roll_rate_abs = 0.0;
  double f_z_max_deviation_flat = 0.0;  // against the flat-ground overload
  double rate_max_deviation_flat = 0.0;
};

// An east-bound vehicle at `speed_mps` from x = 0 for 4 s over `bumps`, its IMU without noise
// or bias read every 5 ms (the emulator's physics step).
ImuPeaks CrossAt(double speed_mps, const std::vector<RoadBump>& bumps) {
  ImuModel imu;
  imu.accel_bias_mps2.setZero();
  imu.gyro_bias_radps.setZero();
  imu.accel_noise_sigma_mps2 = 0.0;
  imu.gyro_noise_sigma_radps = 0.0;
  const RideModelConfig ride_config;
  RideOnRoad ride;
  VehicleState state;
  state.speed_mps = speed_mps;
  NoiseSource noise(1);
  ImuPeaks p;
  const double dt = 0.005;
  for (int k = 0; k < 800; ++k) {
    state.x_W_m += speed_mps * dt;
    StepRide(ride_config, bumps, state, dt, ride);
    const ImuReading r =
        MeasureImu(imu, state, RideMotionNow(ride_config, ride), SensorFault::kNone, noise);
    const ImuReading flat = MeasureImu(imu, state, SensorFault::kNone, noise);
    p.f_z_max = std::max(p.f_z_max, r.specific_force_V_mps2.z());
    p.f_z_min = std::min(p.f_z_min, r.specific_force_V_mps2.z());
    p.pitch_rate_max = std::max(p.pitch_rate_max, r.w_WV_V_radps.y());
    p.pitch_rate_min = std::min(p.pitch_rate_min, r.w_WV_V_radps.y());
    p.roll_rate_abs = std::max(p.roll_rate_abs, std::abs(r.w_WV_V_radps.x()));
    p.f_z_max_deviation_flat =
        std::max(p.f_z_max_deviation_flat,
                 (r.specific_force_V_mps2 - flat.specific_force_V_mps2).cwiseAbs().maxCoeff());
    p.rate_max_deviation_flat = std::max(
        p.rate_max_deviation_flat, (r.w_WV_V_radps - flat.w_WV_V_radps).cwiseAbs().maxCoeff());
  }
  return p;
}

RoadBump BumpAcrossAt(double x_m, BumpSide side) {
  RoadBump bump;
  bump.p_WoA_W_m = {x_m, -2.5};
  bump.p_WoB_W_m = {x_m, 2.5};
  bump.side = side;
  return bump;
}

TEST(ImuOverABump, HeavesAndPitchesNoseUpFirst) {
  // Given the thesis' bump (1 m, 5 cm) across the lane 5 m ahead, when the vehicle crosses it
  // at 4 m/s.
  const ImuPeaks p = CrossAt(4.0, {BumpAcrossAt(5.0, BumpSide::kBoth)});
  // Then the vertical specific force swings well above and below g, the body pitches both
  // ways (the front rises first: nose up is a negative pitch rate), and it does not roll.
  EXPECT_GT(p.f_z_max, kG + 1.0);
  EXPECT_LT(p.f_z_min, kG - 0.5);
  EXPECT_LT(p.pitch_rate_min, -DegToRad(5.0));
  EXPECT_GT(p.pitch_rate_max, DegToRad(5.0));
  EXPECT_LT(p.roll_rate_abs, 1e-12);
}

TEST(ImuOverABump, AOneSidedBumpRollsAsWell) {
  const ImuPeaks p = CrossAt(4.0, {BumpAcrossAt(5.0, BumpSide::kLeft)});
  EXPECT_GT(p.roll_rate_abs, DegToRad(5.0));
  EXPECT_GT(p.f_z_max, kG + 0.3);
}

TEST(ImuOverABump, NothingWithoutABump) {
  // Without bumps, or with one the vehicle passes beside, the reading is the flat road's.
  for (const auto& bumps :
       {std::vector<RoadBump>{}, std::vector<RoadBump>{[] {
          RoadBump beside;
          beside.p_WoA_W_m = {5.0, 3.0};
          beside.p_WoB_W_m = {5.0, 6.0};
          return beside;
        }()}}) {
    const ImuPeaks p = CrossAt(4.0, bumps);
    EXPECT_EQ(p.f_z_max_deviation_flat, 0.0);
    EXPECT_EQ(p.rate_max_deviation_flat, 0.0);
    EXPECT_EQ(p.f_z_max, kG);
    EXPECT_EQ(p.f_z_min, kG);
  }
}

}  // namespace
}  // namespace teleop::vehicle

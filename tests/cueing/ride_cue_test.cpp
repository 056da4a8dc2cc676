// The thesis' bump (section 4.5) as a cue: the ride model of common/vehicle through
// CueFromRide and the classical washout, at 60 km/h over the 1 m, 5 cm bump.

#include "teleop/cueing/ride_cue.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "teleop/core/units.hpp"
#include "teleop/cueing/washout.hpp"

namespace teleop::cueing {
namespace {

using vehicle::BumpProfile;
using vehicle::BumpSide;
using vehicle::CornerVector;
using vehicle::RideModelConfig;
using vehicle::RideMotionAt;
using vehicle::RideState;
using vehicle::RideStep;

constexpr double kG = kStandardGravity_mps2;
constexpr double kSpeed = 60.0 / 3.6;  // m/s
constexpr double kPeriod = 0.001;

// At rest on a flat road the cue is what a level IMU reads: +g up, no rotation.
TEST(RideCue, AtRestIsLevel) {
  const VehicleCue cue = CueFromRide(vehicle::RideMotion{});
  EXPECT_EQ(cue.specific_force_V_mps2, Eigen::Vector3d(0.0, 0.0, kG));
  EXPECT_EQ(cue.angular_rate_V_radps, Eigen::Vector3d::Zero());
}

// The bump through the washout: the platform heaves up first and pitches nose up first, and
// stays inside Table 2.
TEST(Bump, CueThroughTheWashoutHeavesAndPitchesWithinTable2) {
  const RideModelConfig config;
  const Washout washout = MakeWashout(WashoutConfig{});
  WashoutState ws = WashoutStart(washout);
  VehicleCue level;
  level.specific_force_V_mps2.z() = kG;
  for (int k = 0; k < 3000; ++k) (void)WashoutStep(washout, ws, level, true);
  const kinematics::PoseVector home = washout.config.limits.home;
  const BumpProfile bump;
  RideState state;
  double first_heave_sign = 0.0, first_pitch_sign = 0.0, peak_heave = 0.0, peak_pitch = 0.0;
  kinematics::PoseVector previous = home;
  for (int k = 0; k < 5000; ++k) {
    const CornerVector start =
        vehicle::CornerRoadHeights(config, bump, BumpSide::kBoth, kSpeed * kPeriod * k);
    const CornerVector end =
        vehicle::CornerRoadHeights(config, bump, BumpSide::kBoth, kSpeed * kPeriod * (k + 1));
    RideStep(config, state, start, end, kPeriod);
    const WashoutOutput out =
        WashoutStep(washout, ws, CueFromRide(RideMotionAt(config, state, end)), true);
    const kinematics::PoseVector offset = out.pose_AB - home;
    if (first_heave_sign == 0.0 && std::abs(offset[2]) > 1e-6) first_heave_sign = offset[2];
    if (first_pitch_sign == 0.0 && std::abs(offset[4]) > 1e-6) first_pitch_sign = offset[4];
    peak_heave = std::max(peak_heave, std::abs(offset[2]));
    peak_pitch = std::max(peak_pitch, std::abs(offset[4]));
    EXPECT_LE(std::abs(offset[2]), 0.125 + 1e-12);
    EXPECT_LE(std::abs(out.pose_AB[2] - previous[2]) / kPeriod, 0.3 + 1e-9);
    previous = out.pose_AB;
  }
  EXPECT_GT(first_heave_sign, 0.0);
  EXPECT_LT(first_pitch_sign, 0.0);
  EXPECT_GT(peak_heave, 0.001);
  EXPECT_GT(peak_pitch, DegToRad(0.1));
  std::printf("bump through the washout: peak platform heave %.4f m, pitch %.3f deg\n",
              peak_heave, RadToDeg(peak_pitch));
}

}  // namespace
}  // namespace teleop::cueing

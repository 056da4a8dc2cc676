// The platform controller's forward kinematics: tracked solves that agree with a cold solve
// from home, restarts that keep a stale extrapolation from carrying over, and a potentiometer
// that jumps still caught as a disagreement.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "teleop/kinematics/forward_kinematics.hpp"
#include "teleop/master/hw/simulated_platform.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_controller.hpp"
#include "teleop/master/platform_setup.hpp"

namespace teleop::master {
namespace {

using kinematics::PoseVector;

// Forwards the simulated potentiometers and keeps the reading the controller was given.
class KeptReading final : public hw::Potentiometers {
 public:
  explicit KeptReading(hw::Potentiometers& inner) : inner_(inner) {}
  void Read(hw::PotentiometerReading& out) noexcept override {
    inner_.Read(out);
    reading = out;
  }
  void SetCommandedLengths(const kinematics::LegLengths& lengths_m) noexcept override {
    inner_.SetCommandedLengths(lengths_m);
  }
  hw::PotentiometerReading reading;

 private:
  hw::Potentiometers& inner_;
};

struct Rig {
  PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  hw::SimulatedPlatform plant;
  KeptReading pots;
  PlatformController controller;
  double t_s = 0.0;
  // Cycles whose poses were compared with cold solves, and the largest difference seen.
  int compared_encoder = 0;
  int compared_potentiometer = 0;
  double largest_difference = 0.0;

  Rig()
      : plant(MakeSimulatedPlatformConfig(config, RestPose(config))),
        pots(plant),
        controller(MakeControllerConfig(config), plant, pots) {}

  static PoseVector RestPose(const PlatformConfig& config) {
    PoseVector rest = config.home;
    rest[2] -= 0.03;
    return rest;
  }

  // One cycle; then each pose the controller reports for this cycle's readings is compared
  // with forward kinematics of the same readings solved cold from home.
  void Step() {
    controller.Step(t_s);
    plant.Advance(config.controller.period_s);
    t_s += config.controller.period_s;
    const PlatformStatus& status = controller.status();
    if (status.mode != PlatformMode::kOff && status.mode != PlatformMode::kHoming) {
      const kinematics::FkResult cold = kinematics::SolveForwardKinematics(
          config.actuators, status.leg_length_encoder_m, config.home);
      ASSERT_TRUE(cold.converged());
      largest_difference =
          std::max(largest_difference, (cold.pose - status.X_AB_encoder).cwiseAbs().maxCoeff());
      ++compared_encoder;
    }
    bool all_valid = true;
    for (const bool valid : pots.reading.valid) all_valid = all_valid && valid;
    if (all_valid && (status.faults & kFaultPotentiometer) == 0) {
      const kinematics::FkResult cold = kinematics::SolveForwardKinematics(
          config.potentiometers, pots.reading.lengths_m, config.home);
      if (cold.converged()) {
        largest_difference = std::max(
            largest_difference, (cold.pose - status.X_AB_potentiometer).cwiseAbs().maxCoeff());
        ++compared_potentiometer;
      }
    }
  }
  // Homes and parks, then asks to engage and runs one cycle; false when it never parked.
  bool HomeAndEngage() {
    controller.RequestStart();
    if (!RunUntil(PlatformMode::kParked)) return false;
    controller.RequestEngage();
    Step();
    return true;
  }
  bool RunUntil(PlatformMode mode, double limit_s = 20.0) {
    const double end_s = t_s + limit_s;
    while (t_s < end_s) {
      Step();
      if (controller.status().mode == mode && controller.status().cycle > 1) return true;
    }
    return false;
  }
  // The thesis' 200 mm circle in the x-y plane through home, 10 s a turn, from `start_s`.
  PoseVector CirclePose(double start_s) const {
    constexpr double kRadius_m = 0.1;
    const double phase = 2.0 * std::numbers::pi * (t_s - start_s) / 10.0;
    PoseVector X_AB = config.home;
    X_AB[0] += kRadius_m * (std::cos(phase) - 1.0);
    X_AB[1] += kRadius_m * std::sin(phase);
    return X_AB;
  }
  void FollowCircle(double start_s, int cycles) {
    for (int i = 0; i < cycles; ++i) {
      controller.SetPoseRequest(CirclePose(start_s), t_s);
      Step();
    }
  }
};

TEST(PlatformControllerKinematics, TrackedPosesEqualColdSolvesAlongTheCircle) {
  Rig rig;
  ASSERT_TRUE(rig.HomeAndEngage());
  ASSERT_EQ(rig.controller.status().mode, PlatformMode::kEngaged);
  rig.FollowCircle(rig.t_s, 3000);  // 0.3 of a turn, at up to 63 mm/s
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kEngaged);
  EXPECT_EQ(rig.controller.status().faults, kFaultNone);
  EXPECT_GT((rig.controller.status().X_AB_encoder - rig.config.home).head<3>().norm(), 0.05);
  EXPECT_GT(rig.compared_encoder, 3000);
  EXPECT_GT(rig.compared_potentiometer, 3000);
  EXPECT_LT(rig.largest_difference, 1e-9);
}

TEST(PlatformControllerKinematics, AfterAFaultAndAReEngageThePosesStillEqualColdSolves) {
  Rig rig;
  ASSERT_TRUE(rig.HomeAndEngage());
  const double start_s = rig.t_s;
  rig.FollowCircle(start_s, 1500);
  // Moving at speed, the setpoint source falls silent: the platform parks home, and is
  // re-engaged from rest, where the motion before says nothing.
  ASSERT_TRUE(rig.RunUntil(PlatformMode::kParked, 20.0));
  EXPECT_NE(rig.controller.status().faults & kFaultStaleSetpoint, 0u);
  rig.controller.RequestReset();
  rig.Step();
  rig.controller.RequestEngage();
  rig.Step();
  ASSERT_EQ(rig.controller.status().mode, PlatformMode::kEngaged);
  rig.FollowCircle(rig.t_s, 1500);
  // A leg that jams holds the platform in place at once: the drives brake mid-motion.
  rig.plant.InjectFault(hw::SimulatedFault::kStuckLeg, 2);
  rig.FollowCircle(start_s, 500);
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kParked);
  EXPECT_NE(rig.controller.status().faults & kFaultFollowing, 0u);
  rig.plant.ClearFaults();
  rig.controller.RequestReset();
  for (int i = 0; i < 100; ++i) rig.Step();
  EXPECT_LT(rig.largest_difference, 1e-9);
  EXPECT_GT(rig.compared_encoder, 3500);
}

TEST(PlatformControllerKinematics, APotentiometerThatJumpsIsCaughtAsADisagreement) {
  Rig rig;
  ASSERT_TRUE(rig.HomeAndEngage());
  const double start_s = rig.t_s;
  rig.FollowCircle(start_s, 1000);
  ASSERT_EQ(rig.controller.status().faults, kFaultNone);
  // 10 mm off on one channel, a consistent set of lengths of another pose: the tracked solve
  // follows it there, and the poses disagree.
  rig.plant.InjectFault(hw::SimulatedFault::kPotentiometerJump, 4, 0.010);
  rig.FollowCircle(start_s, 50);
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kParked);
  EXPECT_NE(rig.controller.status().faults & kFaultMeasurementDisagree, 0u);
  EXPECT_LT(rig.largest_difference, 1e-9);
}

}  // namespace
}  // namespace teleop::master

// The drive command's loop cycle in simulated time, without DDS or threads: the cue path's age
// check, the washout to home, and no allocation per cycle.

#include <cmath>
#include <cstdint>
#include <memory>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "teleop/master/drive_loop.hpp"
#include "teleop/master/hw/simulated_platform.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_setup.hpp"

namespace teleop::master {
namespace {

constexpr double kGravity_mps2 = 9.80665;

class DriveLoopTest : public ::testing::Test {
 protected:
  DriveLoopTest()
      : config_(LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG)),
        plant_(MakeSimulatedPlatformConfig(config_, RestPose(config_))),
        loop_(config_, DriveOptions{}, plant_, plant_, 1, vehicle_in_, snapshots_) {}

  // The platform powers up resting 50 mm below home, as `teleop-master drive` starts it.
  static kinematics::PoseVector RestPose(const PlatformConfig& config) {
    kinematics::PoseVector rest = config.home;
    rest[2] -= 0.05;
    return rest;
  }

  // One cycle at the next deadline of a loop that started at 1000 s; the test owns the plant
  // and steps it, as the drive's rig does.
  void Step() {
    loop_.Cycle(now_s_);
    plant_.Advance(config_.controller.period_s);
    ASSERT_TRUE(snapshots_.Read(snapshot_));
    now_s_ += config_.controller.period_s;
  }
  // Steps until `done` holds, at most `max_cycles`; returns whether it held.
  template <class Done>
  bool StepUntil(Done done, int max_cycles) {
    for (int i = 0; i < max_cycles; ++i) {
      Step();
      if (done()) return true;
    }
    return false;
  }
  // A vehicle state that arrived now, `transit_s` older than the fastest.
  void Arrive(double transit_s) {
    VehicleSample sample;
    sample.state.header.sequence_number = ++sequence_;
    sample.state.specific_force_V_mps2 = {1.0, 0.5, kGravity_mps2};
    sample.age_on_arrival_ns = std::llround(transit_s * 1e9);
    sample.received_monotonic_ns = std::llround(now_s_ * 1e9);
    vehicle_in_.Write(sample);
  }
  void Engage() {
    loop_.controller().RequestStart();
    ASSERT_TRUE(StepUntil(
        [&] { return snapshot_.mode == PlatformMode::kParked && snapshot_.cycle > 1; }, 30000));
    ASSERT_EQ(snapshot_.faults, kFaultNone);
    loop_.controller().RequestEngage();
    ASSERT_TRUE(StepUntil([&] { return snapshot_.mode == PlatformMode::kEngaged; }, 10));
  }
  double DistanceFromHome() const {
    double distance = 0.0;
    for (int i = 0; i < 6; ++i) {
      distance = std::max(distance, std::abs(snapshot_.X_AB_commanded[static_cast<std::size_t>(i)] -
                                             config_.home[i]));
    }
    return distance;
  }

  PlatformConfig config_;
  hw::SimulatedPlatform plant_;
  LatestValue<VehicleSample> vehicle_in_;
  LatestValue<LoopSnapshot> snapshots_;
  DriveLoop loop_;
  LoopSnapshot snapshot_;
  double now_s_ = 1000.0;
  std::uint64_t sequence_ = 0;
};

TEST_F(DriveLoopTest, NoCueBeforeEngagingEvenWithAFreshVehicleState) {
  loop_.controller().RequestStart();
  for (int i = 0; i < 500; ++i) {
    Arrive(0.0);
    Step();
    ASSERT_FALSE(snapshot_.cue_fresh);
  }
  EXPECT_NE(snapshot_.mode, PlatformMode::kEngaged);
  EXPECT_GE(snapshot_.vehicle_samples, 500U);
  // Nothing engaged, no cue: the run's totals stay empty.
  EXPECT_EQ(loop_.totals().engaged_cycles, 0U);
  EXPECT_EQ(loop_.totals().cue_cycles, 0U);
  EXPECT_EQ(CueAgeQuantile_s(loop_.totals(), 0.5), 0.0);
}

TEST_F(DriveLoopTest, TheSnapshotCarriesTheCueInputAndHowLongTheVehicleHasBeenStale) {
  Step();
  EXPECT_EQ(snapshot_.vehicle_stale_s, 0.0);  // no vehicle state yet: nothing is stale
  Engage();
  Arrive(0.001);
  Step();
  EXPECT_TRUE(snapshot_.cue_fresh);
  EXPECT_EQ(snapshot_.cue_specific_force_V_mps2[0], 1.0);
  EXPECT_EQ(snapshot_.cue_specific_force_V_mps2[1], 0.5);
  EXPECT_EQ(snapshot_.cue_specific_force_V_mps2[2], kGravity_mps2);
  EXPECT_EQ(snapshot_.vehicle_stale_s, 0.0);
  // Quiet for 1.5 s: stale since the last cycle the state was fresh (age 0.1 s).
  for (int i = 0; i < 1500; ++i) {
    Step();
  }
  EXPECT_FALSE(snapshot_.cue_fresh);
  EXPECT_NEAR(snapshot_.vehicle_stale_s, 1.5 - 0.1, 0.003);
}

TEST_F(DriveLoopTest, TrackingErrorIsSummedOverTheEngagedCyclesOnly) {
  Engage();
  const std::uint64_t engaged_before = loop_.totals().engaged_cycles;
  EXPECT_LE(engaged_before, 1U);  // the cycle that engaged
  for (int i = 0; i < 2000; ++i) {
    if (i % 10 == 0) Arrive(0.002);
    Step();
  }
  const DriveTotals& totals = loop_.totals();
  EXPECT_EQ(totals.engaged_cycles, engaged_before + 2000);
  // The platform moves (the cue tilts it) and the encoders follow within the acceptance
  // bounds of the circle (0.5 mm RMS): an error, but a small one.
  EXPECT_GT(TranslationErrorRms_m(totals), 0.0);
  EXPECT_LT(TranslationErrorRms_m(totals), 0.5e-3);
  EXPECT_GE(totals.translation_error_max_m, TranslationErrorRms_m(totals));
  EXPECT_GT(RotationErrorRms_rad(totals), 0.0);
  EXPECT_LT(RotationErrorRms_rad(totals), 1e-3);
  EXPECT_GE(totals.rotation_error_max_rad, RotationErrorRms_rad(totals));
}

TEST_F(DriveLoopTest, FreshStatesTiltThePlatformThenItWashesOutToHomeWithoutAllocating) {
  Engage();
  const long allocations_before = teleop::testing::AllocationCount();
  // 100 Hz vehicle states for 3 s: the cue is used, the platform pitches nose up and rolls
  // its left side up.
  for (int i = 0; i < 3000; ++i) {
    if (i % 10 == 0) Arrive(0.002);
    Step();
    ASSERT_TRUE(snapshot_.cue_fresh) << i;
  }
  EXPECT_LT(snapshot_.X_AB_commanded[4], -0.05);
  EXPECT_GT(snapshot_.X_AB_commanded[3], 0.02);
  // Every state was used for the 10 cycles until the next: ages 2, 3, ... 11 ms, 299 cycles
  // each; the last state's cycles wait for a newer one (none yet). The median is the 1495th
  // age, 6 ms; the p99 the 2961st, 11 ms, which is the largest: both to one bin.
  {
    const DriveTotals& totals = loop_.totals();
    EXPECT_EQ(totals.cue_cycles, 2990U);
    EXPECT_NEAR(CueAgeQuantile_s(totals, 0.5), 0.006, kCueAgeBin_s);
    EXPECT_NEAR(totals.cue_age_max_s, 0.011, 1e-6);
    EXPECT_EQ(CueAgeQuantile_s(totals, 0.99), totals.cue_age_max_s);
  }
  // The vehicle goes quiet: stale after the 0.1 s bound, then back home, still engaged.
  ASSERT_TRUE(StepUntil([&] { return !snapshot_.cue_fresh; }, 200));
  EXPECT_GT(snapshot_.vehicle_age_s, 0.1);
  EXPECT_LT(snapshot_.vehicle_age_s, 0.115);
  ASSERT_TRUE(StepUntil([&] { return DistanceFromHome() < 1e-6; }, 20000))
      << "pitch " << snapshot_.X_AB_commanded[4];
  EXPECT_EQ(snapshot_.mode, PlatformMode::kEngaged);
  EXPECT_EQ(snapshot_.faults, kFaultNone);
  EXPECT_EQ(teleop::testing::AllocationCount(), allocations_before);
  // The last state's fading tail (ages up to the 0.1 s bound) is its silence, not latency.
  EXPECT_NEAR(loop_.totals().cue_age_max_s, 0.011, 1e-6);
}

TEST(CueAgeQuantile, IsTheUpperEdgeOfTheQuantilesBinAndTheMaximumInTheOpenLastBin) {
  auto totals = std::make_unique<DriveTotals>();
  totals->cue_cycles = 100;
  totals->cue_age_histogram[100] = 50;  // 1.00 .. 1.01 ms
  totals->cue_age_histogram[300] = 49;  // 3.00 .. 3.01 ms
  totals->cue_age_histogram[kCueAgeBins - 1] = 1;  // the open last bin: 0.7 s
  totals->cue_age_max_s = 0.7;
  EXPECT_NEAR(CueAgeQuantile_s(*totals, 0.0), 1.01e-3, 1e-12);   // rank 1
  EXPECT_NEAR(CueAgeQuantile_s(*totals, 0.5), 1.01e-3, 1e-12);   // rank 50
  EXPECT_NEAR(CueAgeQuantile_s(*totals, 0.51), 3.01e-3, 1e-12);  // rank 51
  EXPECT_NEAR(CueAgeQuantile_s(*totals, 0.99), 3.01e-3, 1e-12);  // rank 99
  EXPECT_EQ(CueAgeQuantile_s(*totals, 1.0), 0.7);                 // rank 100, the last bin
}

TEST_F(DriveLoopTest, AStateTooLongInTransitIsNoCue) {
  Engage();
  for (int i = 0; i < 100; ++i) {
    Arrive(0.15);  // stamped 150 ms before it arrived: over the 0.1 s bound at once
    Step();
    ASSERT_FALSE(snapshot_.cue_fresh);
  }
  EXPECT_LT(DistanceFromHome(), 1e-9);
}

}  // namespace
}  // namespace teleop::master

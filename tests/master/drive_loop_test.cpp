// The drive command's loop cycle in simulated time, without DDS or threads: the cue path's age
// check, the washout to home, and no allocation per cycle.

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "drive_loop.hpp"
#include "teleop/master/platform_config.hpp"

namespace teleop::master {
namespace {

constexpr double kGravity_mps2 = 9.80665;

class DriveLoopTest : public ::testing::Test {
 protected:
  DriveLoopTest()
      : config_(LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG)),
        loop_(config_, DriveOptions{}, vehicle_in_, snapshots_) {}

  // One cycle at the next deadline of a loop that started at 1000 s.
  void Step() {
    loop_.Cycle(now_s_);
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
  // A vehicle state that arrived now, `transit_s` after it was stamped.
  void Arrive(double transit_s) {
    VehicleSample sample;
    sample.state.header.sequence_number = ++sequence_;
    sample.state.specific_force_V_mps2 = {1.0, 0.5, kGravity_mps2};
    sample.reception_stamp_ns = 1'700'000'000'000'000'000ULL;
    sample.state.header.source_stamp_ns =
        sample.reception_stamp_ns - static_cast<std::uint64_t>(std::llround(transit_s * 1e9));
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
      distance = std::max(distance, std::abs(snapshot_.commanded_pose[static_cast<std::size_t>(i)] -
                                             config_.home[i]));
    }
    return distance;
  }

  PlatformConfig config_;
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
  EXPECT_LT(snapshot_.commanded_pose[4], -0.05);
  EXPECT_GT(snapshot_.commanded_pose[3], 0.02);
  // The vehicle goes quiet: stale after the 0.1 s bound, then back home, still engaged.
  ASSERT_TRUE(StepUntil([&] { return !snapshot_.cue_fresh; }, 200));
  EXPECT_GT(snapshot_.vehicle_age_s, 0.1);
  EXPECT_LT(snapshot_.vehicle_age_s, 0.115);
  ASSERT_TRUE(StepUntil([&] { return DistanceFromHome() < 1e-6; }, 20000))
      << "pitch " << snapshot_.commanded_pose[4];
  EXPECT_EQ(snapshot_.mode, PlatformMode::kEngaged);
  EXPECT_EQ(snapshot_.faults, kFaultNone);
  EXPECT_EQ(teleop::testing::AllocationCount(), allocations_before);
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

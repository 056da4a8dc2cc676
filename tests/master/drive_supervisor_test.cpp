// The drive's supervisor (DriveSupervisor), tick by tick: Given what the loop's snapshots, the
// stop flag and the operator's word say at each 20 ms tick, When it ticks, Then it starts the
// operator, decides the end, asks to park and ends the drive as the rules say, and the exit
// status follows (DriveEndDue's rules themselves: drive_end_test.cpp).

#include "teleop/master/drive_supervisor.hpp"

#include <algorithm>
#include <cstdint>
#include <optional>

#include <gtest/gtest.h>

namespace teleop::master {
namespace {

constexpr double kTick_s = 0.02;
constexpr std::uint64_t kCyclesPerTick = 20;  // the 1 kHz loop between two 50 Hz ticks

DriveOptions EngageOptions() {
  DriveOptions options;
  options.duration_s = 40.0;
  options.park_after_vehicle_loss_s = 2.0;
  options.engage_at_start = true;
  return options;
}

// A drive's world as the supervisor sees it, moved on by one tick at a time.
class World {
 public:
  explicit World(const DriveOptions& options) : supervisor(options) {}

  SupervisorActions Tick() {
    in.elapsed_s += kTick_s;
    in.cycle += kCyclesPerTick;
    return supervisor.Tick(in);
  }
  // Ticks until `done(actions)` or `limit_s`; returns the actions that satisfied it.
  template <typename Done>
  std::optional<SupervisorActions> TickUntil(Done done, double limit_s) {
    const double until_s = in.elapsed_s + limit_s;
    while (in.elapsed_s < until_s) {
      const SupervisorActions actions = Tick();
      if (done(actions)) return actions;
    }
    return std::nullopt;
  }
  // Homing (2 s), then parked and engaged with a fresh vehicle state at every tick.
  void HomeAndEngage() {
    in.mode = PlatformMode::kHoming;
    in.pending_word_s = 0.0;
    for (int i = 0; i < 100; ++i) {
      ASSERT_FALSE(Tick().end);
      in.pending_word_s += kTick_s;
    }
    in.mode = PlatformMode::kParked;
    ASSERT_FALSE(Tick().start_operator);
    in.mode = PlatformMode::kEngaged;
    in.pending_word_s = -1.0;
    const SupervisorActions engaged = Tick();
    ASSERT_TRUE(engaged.start_operator);
    ASSERT_FALSE(engaged.end);
    in.vehicle_samples = 1;
    in.cue_engagement = 1.0;
  }

  DriveSupervisor supervisor;
  SupervisorInput in;
};

DriveEndFacts ParkedFacts(const World& world) {
  return {.mode = world.in.mode,
          .faults = world.in.faults,
          .home_asked = true,
          .had_operator = true,
          .vehicle_states = world.in.vehicle_samples,
          .first_uncommanded = std::nullopt};
}

TEST(DriveSupervisor, StartsTheOperatorOnceWhenThePlatformFirstEngages) {
  World world{EngageOptions()};
  world.HomeAndEngage();
  EXPECT_TRUE(world.supervisor.homed());
  EXPECT_TRUE(world.supervisor.engaged());
  for (int i = 0; i < 50; ++i) {
    const SupervisorActions actions = world.Tick();
    EXPECT_FALSE(actions.start_operator);
    EXPECT_FALSE(actions.end);
    EXPECT_FALSE(actions.park);
  }
  EXPECT_FALSE(world.supervisor.ending());
}

TEST(DriveSupervisor, AVehicleLostWashesOutThenParksAndExits3) {
  World world{EngageOptions()};
  world.HomeAndEngage();
  // The vehicle falls silent: stale grows, the washout fades the cue out over 2 s.
  const double silent_from_s = world.in.elapsed_s;
  const auto silence = [&](const SupervisorActions& actions) {
    world.in.vehicle_stale_s = world.in.elapsed_s - silent_from_s;
    world.in.cue_engagement = std::max(0.0, 1.0 - world.in.vehicle_stale_s / 2.5);
    return actions.end.has_value();
  };
  const std::optional<SupervisorActions> end = world.TickUntil(silence, 10.0);
  ASSERT_TRUE(end);
  EXPECT_EQ(*end->end, DriveEndReason::kVehicleLost);
  EXPECT_TRUE(end->park);
  EXPECT_FALSE(end->done);
  // Not before the bound and the washout both: stale > 2 s and the cue at home (2.5 s).
  EXPECT_GE(world.in.vehicle_stale_s, 2.5 - kTick_s);
  EXPECT_TRUE(world.supervisor.ending());

  // Parking: the controller leaves engaged, parks, and one tick later the drive is done.
  world.in.mode = PlatformMode::kParking;
  for (int i = 0; i < 25; ++i) ASSERT_FALSE(world.Tick().done);
  world.in.mode = PlatformMode::kParked;
  const SupervisorActions done = world.Tick();
  ASSERT_TRUE(done.done);
  EXPECT_TRUE(done.at_rest);
  EXPECT_NEAR(done.parking_s, 26 * kTick_s, 1e-9);
  EXPECT_TRUE(world.supervisor.done());
  EXPECT_EQ(world.supervisor.end_reason(), DriveEndReason::kVehicleLost);

  const DriveVerdict verdict = world.supervisor.Verdict(ParkedFacts(world));
  EXPECT_EQ(verdict.status, kDriveExitVehicleLost);
}

TEST(DriveSupervisor, AStopRequestParksAndEndsAtRestWithExit0) {
  World world{EngageOptions()};
  world.HomeAndEngage();
  world.in.stop_requested = true;
  const SupervisorActions end = world.Tick();
  ASSERT_EQ(end.end, DriveEndReason::kSignal);
  EXPECT_TRUE(end.park);
  world.in.mode = PlatformMode::kParked;
  ASSERT_TRUE(world.Tick().done);
  EXPECT_EQ(world.supervisor.Verdict(ParkedFacts(world)).status, kDriveExitOk);
}

TEST(DriveSupervisor, OnlyASnapshotAfterTheParkRequestCountsAsParked) {
  World world{EngageOptions()};
  world.HomeAndEngage();
  world.in.stop_requested = true;
  ASSERT_TRUE(world.Tick().park);
  // The controller sees the request in the loop's next cycle; parked counts only in a
  // snapshot of a cycle after that one.
  world.in.mode = PlatformMode::kParked;
  world.in.elapsed_s += kTick_s;
  EXPECT_FALSE(world.supervisor.Tick(world.in).done);  // the cycle has not moved on
  for (int cycle = 1; cycle <= 2; ++cycle) {
    world.in.cycle += 1;
    EXPECT_FALSE(world.supervisor.Tick(world.in).done) << "cycle +" << cycle;
  }
  world.in.cycle += 1;
  EXPECT_TRUE(world.supervisor.Tick(world.in).done);
}

TEST(DriveSupervisor, TheDurationEndsItAndTheParkingIsAskedForOnce) {
  World world{EngageOptions()};
  world.HomeAndEngage();
  const auto parks = [](const SupervisorActions& actions) { return actions.park; };
  const std::optional<SupervisorActions> end = world.TickUntil(parks, 60.0);
  ASSERT_TRUE(end);
  EXPECT_EQ(end->end, DriveEndReason::kDuration);
  EXPECT_NEAR(world.in.elapsed_s, 40.0, kTick_s + 1e-9);
  world.in.mode = PlatformMode::kParking;
  for (int i = 0; i < 100; ++i) {
    const SupervisorActions actions = world.Tick();
    EXPECT_FALSE(actions.park);
    EXPECT_FALSE(actions.end);
    EXPECT_FALSE(actions.start_operator);
  }
}

TEST(DriveSupervisor, AParkingThatNeverEndsGivesUpAfterTheSettleTimeoutAndExits1) {
  World world{EngageOptions()};
  world.HomeAndEngage();
  world.in.stop_requested = true;
  ASSERT_TRUE(world.Tick().park);
  world.in.mode = PlatformMode::kParking;  // stuck
  const auto done = [](const SupervisorActions& actions) { return actions.done; };
  const std::optional<SupervisorActions> gave_up = world.TickUntil(done, 2 * kDriveSettleTimeout_s);
  ASSERT_TRUE(gave_up);
  EXPECT_FALSE(gave_up->at_rest);
  EXPECT_GT(gave_up->parking_s, kDriveSettleTimeout_s);
  EXPECT_LT(gave_up->parking_s, kDriveSettleTimeout_s + 2 * kTick_s);
  EXPECT_EQ(world.supervisor.Verdict(ParkedFacts(world)).status, kDriveExitFailed);
}

TEST(DriveSupervisor, AFaultWhileEngagedWithEngageEndsItAsAFaultAndExits1) {
  World world{EngageOptions()};
  world.HomeAndEngage();
  world.in.faults = kFaultFollowing;
  const SupervisorActions end = world.Tick();
  ASSERT_EQ(end.end, DriveEndReason::kFault);
  EXPECT_TRUE(end.park);
  world.in.mode = PlatformMode::kParked;
  ASSERT_TRUE(world.Tick().done);
  EXPECT_EQ(world.supervisor.Verdict(ParkedFacts(world)).status, kDriveExitFailed);
}

TEST(DriveSupervisor, HomingThatNeverEndsIsHomingFailedAndNeverStartsTheOperator) {
  World world{EngageOptions()};
  world.in.mode = PlatformMode::kHoming;
  world.in.pending_word_s = 0.0;
  const auto ends = [&](const SupervisorActions& actions) {
    EXPECT_FALSE(actions.start_operator);
    world.in.pending_word_s += kTick_s;
    return actions.end.has_value();
  };
  const std::optional<SupervisorActions> end = world.TickUntil(ends, 2 * kDriveSettleTimeout_s);
  ASSERT_TRUE(end);
  EXPECT_EQ(end->end, DriveEndReason::kHomingFailed);
  EXPECT_FALSE(world.supervisor.homed());
  EXPECT_FALSE(world.supervisor.engaged());
  world.in.mode = PlatformMode::kOff;
  ASSERT_TRUE(world.Tick().done);
  EXPECT_EQ(world.supervisor.Verdict(ParkedFacts(world)).status, kDriveExitFailed);
}

TEST(DriveSupervisor, OnTheOperatorsWordAParkedDriveWithoutAFaultExits0) {
  DriveOptions options = EngageOptions();
  options.engage_at_start = false;
  options.duration_s = 1.0;
  World world{options};
  world.in.mode = PlatformMode::kOff;  // never homed: nobody asked
  const auto ends = [](const SupervisorActions& actions) { return actions.end.has_value(); };
  const std::optional<SupervisorActions> end = world.TickUntil(ends, 5.0);
  ASSERT_TRUE(end);
  EXPECT_EQ(end->end, DriveEndReason::kDuration);
  ASSERT_TRUE(world.Tick().done);  // off is at rest
  DriveEndFacts facts = ParkedFacts(world);
  facts.home_asked = false;
  facts.had_operator = false;
  EXPECT_EQ(world.supervisor.Verdict(facts).status, kDriveExitOk);
  // Asked to home but not parked at the end: the platform did not do what it was told.
  facts.home_asked = true;
  EXPECT_EQ(world.supervisor.Verdict(facts).status, kDriveExitFailed);
}

TEST(DriveSupervisor, AnOperatorWithoutAnyVehicleStateExits5) {
  World world{EngageOptions()};
  world.HomeAndEngage();
  world.in.vehicle_samples = 0;
  world.in.stop_requested = true;
  ASSERT_TRUE(world.Tick().park);
  world.in.mode = PlatformMode::kParked;
  ASSERT_TRUE(world.Tick().done);
  DriveEndFacts facts = ParkedFacts(world);
  facts.vehicle_states = 0;
  EXPECT_EQ(world.supervisor.Verdict(facts).status, kDriveExitNoVehicle);
}

}  // namespace
}  // namespace teleop::master

// The supervisor's rule for ending a drive (DriveEndDue), rule by rule: Given the phase and
// what the loop reports, When the supervisor ticks, Then the drive goes on or ends for the
// reason named.

#include <optional>

#include <gtest/gtest.h>

#include "teleop/master/drive_supervisor.hpp"

namespace teleop::master {
namespace {

// A drive with --engage: a latched fault ends it.
DriveOptions Options() {
  DriveOptions options;
  options.duration_s = 40.0;
  options.park_after_vehicle_loss_s = 2.0;
  options.engage_at_start = true;
  return options;
}

// The supervisor's phase (engaged since homing or not) and the tick's input.
struct Tick {
  bool engaged = false;
  SupervisorInput input;
};

std::optional<DriveEndReason> EndDue(const DriveOptions& options, const Tick& tick) {
  return DriveEndDue(options, tick.engaged, tick.input);
}

// Engaged and driving 10 s in, a vehicle state fresh now: nothing ends it.
Tick Driving() {
  return {.engaged = true,
          .input = {.elapsed_s = 10.0,
                    .stop_requested = false,
                    .mode = PlatformMode::kEngaged,
                    .faults = kFaultNone,
                    .vehicle_samples = 500,
                    .vehicle_stale_s = 0.0,
                    .cue_engagement = 1.0}};
}

Tick Homing() {
  Tick tick = Driving();
  tick.engaged = false;
  tick.input.mode = PlatformMode::kHoming;
  tick.input.elapsed_s = 3.0;
  tick.input.pending_word_s = 3.0;  // the word to home came at the start
  tick.input.vehicle_samples = 0;
  return tick;
}

TEST(DriveEnd, GoesOnWhileNothingEndsIt) {
  EXPECT_EQ(EndDue(Options(), Driving()), std::nullopt);
  EXPECT_EQ(EndDue(Options(), Homing()), std::nullopt);
}

TEST(DriveEnd, TheDurationEndsItWhileHomingOrDriving) {
  Tick tick = Driving();
  tick.input.elapsed_s = 40.0;
  EXPECT_EQ(EndDue(Options(), tick), DriveEndReason::kDuration);
  tick = Homing();
  tick.input.elapsed_s = 40.0;
  EXPECT_EQ(EndDue(Options(), tick), DriveEndReason::kDuration);
  // Duration 0: until stopped.
  DriveOptions forever = Options();
  forever.duration_s = 0.0;
  tick = Driving();
  tick.input.elapsed_s = 1e5;
  EXPECT_EQ(EndDue(forever, tick), std::nullopt);
}

TEST(DriveEnd, AStopRequestEndsItAsASignal) {
  Tick tick = Driving();
  tick.input.stop_requested = true;
  EXPECT_EQ(EndDue(Options(), tick), DriveEndReason::kSignal);
  tick.input.elapsed_s = 50.0;  // and the duration is over too: the signal came first in the rules
  EXPECT_EQ(EndDue(Options(), tick), DriveEndReason::kSignal);
  tick = Homing();
  tick.input.stop_requested = true;
  EXPECT_EQ(EndDue(Options(), tick), DriveEndReason::kSignal);
}

TEST(DriveEnd, AFaultWhileHomingOrTooLongHomingIsHomingFailed) {
  Tick tick = Homing();
  tick.input.faults = kFaultHoming | kFaultPotentiometer;
  EXPECT_EQ(EndDue(Options(), tick), DriveEndReason::kHomingFailed);
  tick = Homing();
  tick.input.elapsed_s = kDriveSettleTimeout_s + 0.1;
  tick.input.pending_word_s = kDriveSettleTimeout_s + 0.1;
  DriveOptions forever = Options();
  forever.duration_s = 0.0;
  EXPECT_EQ(EndDue(forever, tick), DriveEndReason::kHomingFailed);
}

TEST(DriveEnd, WithoutTheOperatorsWordThePlatformWaitsParkedForAsLongAsItTakes) {
  DriveOptions forever = Options();
  forever.duration_s = 0.0;
  Tick tick = Homing();
  tick.input.pending_word_s = -1.0;  // nobody asked to home
  tick.input.elapsed_s = 10 * kDriveSettleTimeout_s;
  EXPECT_EQ(EndDue(forever, tick), std::nullopt);
  // A word to home asked late counts from when it was given.
  tick.input.pending_word_s = kDriveSettleTimeout_s - 1.0;
  EXPECT_EQ(EndDue(forever, tick), std::nullopt);
  tick.input.pending_word_s = kDriveSettleTimeout_s + 1.0;
  EXPECT_EQ(EndDue(forever, tick), DriveEndReason::kHomingFailed);
}

TEST(DriveEnd, OnTheOperatorsWordAFaultLatchesAndTheDriveGoesOn) {
  DriveOptions on_word = Options();
  on_word.engage_at_start = false;
  Tick tick = Driving();
  tick.input.faults = kFaultDrive;
  EXPECT_EQ(EndDue(on_word, tick), std::nullopt);
  EXPECT_EQ(EndDue(Options(), tick), DriveEndReason::kFault);  // with --engage it ends
  tick = Homing();
  tick.input.pending_word_s = -1.0;
  tick.input.faults = kFaultHoming | kFaultPotentiometer;
  EXPECT_EQ(EndDue(on_word, tick), std::nullopt);
  tick.input.stop_requested = true;  // a stop still ends it
  EXPECT_EQ(EndDue(on_word, tick), DriveEndReason::kSignal);
}

TEST(DriveEnd, AFaultWhileDrivingEndsItBeforeAnythingElse) {
  Tick tick = Driving();
  tick.input.faults = kFaultFollowing;
  tick.input.stop_requested = true;
  tick.input.vehicle_stale_s = 5.0;
  EXPECT_EQ(EndDue(Options(), tick), DriveEndReason::kFault);
}

TEST(DriveEnd, AVehicleSilentForLongerThanTheBoundIsLostOnceItsCueWashedOut) {
  Tick tick = Driving();
  tick.input.cue_engagement = 0.0;
  tick.input.vehicle_stale_s = 2.0;  // at the bound: not yet
  EXPECT_EQ(EndDue(Options(), tick), std::nullopt);
  tick.input.vehicle_stale_s = 2.01;
  EXPECT_EQ(EndDue(Options(), tick), DriveEndReason::kVehicleLost);
  // Still fading out: wait for the washout to reach home first, but not for ever.
  tick.input.cue_engagement = 0.01;
  EXPECT_EQ(EndDue(Options(), tick), std::nullopt);
  tick.input.vehicle_stale_s = 2.0 + kDriveSettleTimeout_s + 0.01;
  EXPECT_EQ(EndDue(Options(), tick), DriveEndReason::kVehicleLost);
  tick.input.vehicle_stale_s = 2.01;
  tick.input.cue_engagement = 0.0;
  tick.input.stop_requested = true;  // lost before the signal: the vehicle's loss is the reason
  EXPECT_EQ(EndDue(Options(), tick), DriveEndReason::kVehicleLost);
}

TEST(DriveEnd, BeforeAnyVehicleStateThePlatformWaitsEngaged) {
  Tick tick = Driving();
  tick.input.vehicle_samples = 0;
  tick.input.vehicle_stale_s = 0.0;
  tick.input.elapsed_s = 39.0;
  EXPECT_EQ(EndDue(Options(), tick), std::nullopt);
}

TEST(DriveEnd, AVehicleLostWhileHomingEndsNothingUntilEngaged) {
  Tick tick = Homing();
  tick.input.vehicle_samples = 10;
  tick.input.vehicle_stale_s = 5.0;
  tick.input.cue_engagement = 0.0;
  EXPECT_EQ(EndDue(Options(), tick), std::nullopt);
  tick.engaged = true;
  EXPECT_EQ(EndDue(Options(), tick), DriveEndReason::kVehicleLost);
}

}  // namespace
}  // namespace teleop::master

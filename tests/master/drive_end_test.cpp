// The supervisor's rule for ending a drive (DriveEndDue), rule by rule: Given the phase and
// what the loop reports, When the supervisor ticks, Then the drive goes on or ends for the
// reason named.

#include <optional>

#include <gtest/gtest.h>

#include "teleop/master/drive_supervisor.hpp"

namespace teleop::master {
namespace {

DriveOptions Options() {
  DriveOptions options;
  options.duration_s = 40.0;
  options.park_after_vehicle_loss_s = 2.0;
  return options;
}

// Engaged and driving 10 s in, a vehicle state fresh now: nothing ends it.
DriveTick Driving() {
  return {.driving = true,
          .elapsed_s = 10.0,
          .stop_requested = false,
          .faults = kFaultNone,
          .vehicle_samples = 500,
          .vehicle_stale_s = 0.0,
          .cue_engagement = 1.0};
}

DriveTick Homing() {
  DriveTick tick = Driving();
  tick.driving = false;
  tick.elapsed_s = 3.0;
  tick.pending_word_s = 3.0;  // the word to home came at the start
  tick.vehicle_samples = 0;
  return tick;
}

TEST(DriveEnd, GoesOnWhileNothingEndsIt) {
  EXPECT_EQ(DriveEndDue(Options(), Driving()), std::nullopt);
  EXPECT_EQ(DriveEndDue(Options(), Homing()), std::nullopt);
}

TEST(DriveEnd, TheDurationEndsItWhileHomingOrDriving) {
  DriveTick tick = Driving();
  tick.elapsed_s = 40.0;
  EXPECT_EQ(DriveEndDue(Options(), tick), DriveEndReason::kDuration);
  tick = Homing();
  tick.elapsed_s = 40.0;
  EXPECT_EQ(DriveEndDue(Options(), tick), DriveEndReason::kDuration);
  // Duration 0: until stopped.
  DriveOptions forever = Options();
  forever.duration_s = 0.0;
  tick = Driving();
  tick.elapsed_s = 1e5;
  EXPECT_EQ(DriveEndDue(forever, tick), std::nullopt);
}

TEST(DriveEnd, AStopRequestEndsItAsASignal) {
  DriveTick tick = Driving();
  tick.stop_requested = true;
  EXPECT_EQ(DriveEndDue(Options(), tick), DriveEndReason::kSignal);
  tick.elapsed_s = 50.0;  // and the duration is over too: the signal came first in the rules
  EXPECT_EQ(DriveEndDue(Options(), tick), DriveEndReason::kSignal);
  tick = Homing();
  tick.stop_requested = true;
  EXPECT_EQ(DriveEndDue(Options(), tick), DriveEndReason::kSignal);
}

TEST(DriveEnd, AFaultWhileHomingOrTooLongHomingIsHomingFailed) {
  DriveTick tick = Homing();
  tick.faults = kFaultHoming | kFaultPotentiometer;
  EXPECT_EQ(DriveEndDue(Options(), tick), DriveEndReason::kHomingFailed);
  tick = Homing();
  tick.elapsed_s = kDriveSettleTimeout_s + 0.1;
  tick.pending_word_s = kDriveSettleTimeout_s + 0.1;
  DriveOptions forever = Options();
  forever.duration_s = 0.0;
  EXPECT_EQ(DriveEndDue(forever, tick), DriveEndReason::kHomingFailed);
}

TEST(DriveEnd, WithoutTheOperatorsWordThePlatformWaitsParkedForAsLongAsItTakes) {
  DriveOptions forever = Options();
  forever.duration_s = 0.0;
  DriveTick tick = Homing();
  tick.pending_word_s = -1.0;  // nobody asked to home
  tick.elapsed_s = 10 * kDriveSettleTimeout_s;
  EXPECT_EQ(DriveEndDue(forever, tick), std::nullopt);
  // A word to home asked late counts from when it was given.
  tick.pending_word_s = kDriveSettleTimeout_s - 1.0;
  EXPECT_EQ(DriveEndDue(forever, tick), std::nullopt);
  tick.pending_word_s = kDriveSettleTimeout_s + 1.0;
  EXPECT_EQ(DriveEndDue(forever, tick), DriveEndReason::kHomingFailed);
}

TEST(DriveEnd, OnTheOperatorsWordAFaultLatchesAndTheDriveGoesOn) {
  DriveTick tick = Driving();
  tick.ends_on_fault = false;
  tick.faults = kFaultDrive;
  EXPECT_EQ(DriveEndDue(Options(), tick), std::nullopt);
  tick = Homing();
  tick.ends_on_fault = false;
  tick.pending_word_s = -1.0;
  tick.faults = kFaultHoming | kFaultPotentiometer;
  EXPECT_EQ(DriveEndDue(Options(), tick), std::nullopt);
  tick.stop_requested = true;  // a stop still ends it
  EXPECT_EQ(DriveEndDue(Options(), tick), DriveEndReason::kSignal);
}

TEST(DriveEnd, AFaultWhileDrivingEndsItBeforeAnythingElse) {
  DriveTick tick = Driving();
  tick.faults = kFaultFollowing;
  tick.stop_requested = true;
  tick.vehicle_stale_s = 5.0;
  EXPECT_EQ(DriveEndDue(Options(), tick), DriveEndReason::kFault);
}

TEST(DriveEnd, AVehicleSilentForLongerThanTheBoundIsLostOnceItsCueWashedOut) {
  DriveTick tick = Driving();
  tick.cue_engagement = 0.0;
  tick.vehicle_stale_s = 2.0;  // at the bound: not yet
  EXPECT_EQ(DriveEndDue(Options(), tick), std::nullopt);
  tick.vehicle_stale_s = 2.01;
  EXPECT_EQ(DriveEndDue(Options(), tick), DriveEndReason::kVehicleLost);
  // Still fading out: wait for the washout to reach home first, but not for ever.
  tick.cue_engagement = 0.01;
  EXPECT_EQ(DriveEndDue(Options(), tick), std::nullopt);
  tick.vehicle_stale_s = 2.0 + kDriveSettleTimeout_s + 0.01;
  EXPECT_EQ(DriveEndDue(Options(), tick), DriveEndReason::kVehicleLost);
  tick.vehicle_stale_s = 2.01;
  tick.cue_engagement = 0.0;
  tick.stop_requested = true;  // lost before the signal: the vehicle's loss is the reason
  EXPECT_EQ(DriveEndDue(Options(), tick), DriveEndReason::kVehicleLost);
}

TEST(DriveEnd, BeforeAnyVehicleStateThePlatformWaitsEngaged) {
  DriveTick tick = Driving();
  tick.vehicle_samples = 0;
  tick.vehicle_stale_s = 0.0;
  tick.elapsed_s = 39.0;
  EXPECT_EQ(DriveEndDue(Options(), tick), std::nullopt);
}

TEST(DriveEnd, AVehicleLostWhileHomingEndsNothingUntilEngaged) {
  DriveTick tick = Homing();
  tick.vehicle_samples = 10;
  tick.vehicle_stale_s = 5.0;
  tick.cue_engagement = 0.0;
  EXPECT_EQ(DriveEndDue(Options(), tick), std::nullopt);
  tick.driving = true;
  EXPECT_EQ(DriveEndDue(Options(), tick), DriveEndReason::kVehicleLost);
}

}  // namespace
}  // namespace teleop::master

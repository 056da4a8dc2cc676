// What the master makes of the vehicle's states (vehicle_watch.hpp): its stops and who owns
// them, the gaps in its stream, and the drive's exit status, rule by rule.

#include <gtest/gtest.h>

#include "teleop/master/vehicle_watch.hpp"

namespace teleop::master {
namespace {

using messages::StopCause;
using messages::SupervisorMode;

messages::VehicleState State(SupervisorMode mode, StopCause cause, double speed_mps = 0.0) {
  messages::VehicleState state;
  state.supervisor_mode = mode;
  state.stop_cause = cause;
  state.speed_mps = speed_mps;
  return state;
}

TEST(StopOwner, EachCauseHasItsOwner) {
  EXPECT_EQ(OwnerOf(StopCause::kDeadManReleased, false), StopOwner::kOperator);
  EXPECT_EQ(OwnerOf(StopCause::kEmergencyStop, true), StopOwner::kOperator);
  EXPECT_EQ(OwnerOf(StopCause::kEmergencyStop, false), StopOwner::kUncommanded);
  EXPECT_EQ(OwnerOf(StopCause::kObstacle, false), StopOwner::kProtective);
  EXPECT_EQ(OwnerOf(StopCause::kLinkLoss, true), StopOwner::kUncommanded);
  EXPECT_EQ(OwnerOf(StopCause::kLoopStall, false), StopOwner::kUncommanded);
  EXPECT_EQ(OwnerOf(StopCause::kFault, false), StopOwner::kUncommanded);
}

TEST(VehicleStopLog, LogsEveryChangeOfModeOrCauseOnce) {
  VehicleStopLog log;
  const auto first = log.Observe(State(SupervisorMode::kStandby, StopCause::kNone), 0.1, false,
                                 false);
  ASSERT_TRUE(first.has_value());
  EXPECT_FALSE(first->from_mode.has_value());
  EXPECT_FALSE(first->stop.has_value());
  EXPECT_FALSE(
      log.Observe(State(SupervisorMode::kStandby, StopCause::kNone), 0.2, false, false));
  const auto driving =
      log.Observe(State(SupervisorMode::kDriving, StopCause::kNone, 0.1), 1.0, false, false);
  ASSERT_TRUE(driving.has_value());
  EXPECT_EQ(*driving->from_mode, SupervisorMode::kStandby);
  EXPECT_FALSE(log.Observe(State(SupervisorMode::kDriving, StopCause::kNone, 2.0), 2.0, false,
                           false));
  EXPECT_EQ(log.changes(), 2U);
  EXPECT_TRUE(log.stops().empty());
}

TEST(VehicleStopLog, ListsEachEntryIntoAStopWithTimeSpeedAndCause) {
  VehicleStopLog log;
  (void)log.Observe(State(SupervisorMode::kDriving, StopCause::kNone, 3.0), 1.0, false, false);
  const auto stop = log.Observe(State(SupervisorMode::kObstacleStop, StopCause::kObstacle, 4.2),
                                13.5, false, false);
  ASSERT_TRUE(stop && stop->stop);
  EXPECT_EQ(stop->stop->owner, StopOwner::kProtective);
  // A new cause while stopped is a new stop: the operator's emergency stop.
  (void)log.Observe(State(SupervisorMode::kEmergencyStop, StopCause::kEmergencyStop, 0.0), 18.9,
                    true, false);
  ASSERT_EQ(log.stops().size(), 2U);
  EXPECT_DOUBLE_EQ(log.stops()[0].t_s, 13.5);
  EXPECT_DOUBLE_EQ(log.stops()[0].speed_mps, 4.2);
  EXPECT_EQ(log.stops()[0].cause, StopCause::kObstacle);
  EXPECT_EQ(log.stops()[1].owner, StopOwner::kOperator);
  EXPECT_FALSE(log.FirstUncommanded().has_value());
}

TEST(VehicleStopLog, AStationsStopIsNotTheOperators) {
  VehicleStopLog log;
  (void)log.Observe(State(SupervisorMode::kDriving, StopCause::kNone, 2.0), 1.0, false, false);
  (void)log.Observe(State(SupervisorMode::kEmergencyStop, StopCause::kEmergencyStop, 2.0), 5.0,
                    false, false);
  ASSERT_TRUE(log.FirstUncommanded().has_value());
  EXPECT_EQ(log.FirstUncommanded()->cause, StopCause::kEmergencyStop);
}

TEST(VehicleStopLog, AVehicleFirstSeenStoppedIsAStop) {
  VehicleStopLog log;
  (void)log.Observe(State(SupervisorMode::kEmergencyStop, StopCause::kEmergencyStop), 0.5,
                    false, false);
  ASSERT_EQ(log.stops().size(), 1U);
  EXPECT_EQ(log.stops()[0].owner, StopOwner::kUncommanded);
}

TEST(VehicleStopLog, StopsAfterTheOperatorsEndAreListedButDoNotCount) {
  VehicleStopLog log;
  (void)log.Observe(State(SupervisorMode::kDriving, StopCause::kNone, 2.0), 1.0, false, false);
  (void)log.Observe(State(SupervisorMode::kStopping, StopCause::kLinkLoss, 2.0), 30.0, false,
                    true);
  ASSERT_EQ(log.stops().size(), 1U);
  EXPECT_TRUE(log.stops()[0].after_operator);
  EXPECT_FALSE(log.FirstUncommanded().has_value());
}

TEST(VehicleStateGapWatch, OpensOnceBeyondTheTimeoutAndClosesWhenAStateIsBack) {
  VehicleStateGapWatch watch{0.1};
  EXPECT_FALSE(watch.Tick(1.0, false, 0.0));  // nothing seen yet: no gap
  EXPECT_FALSE(watch.Tick(2.0, true, 0.05));
  const auto opened = watch.Tick(2.2, true, 0.12);
  ASSERT_TRUE(opened.has_value());
  EXPECT_TRUE(opened->open);
  EXPECT_NEAR(opened->t_s, 2.08, 1e-9);
  EXPECT_FALSE(watch.Tick(3.0, true, 0.9));  // still open: said once
  const auto closed = watch.Tick(4.1, true, 0.01);
  ASSERT_TRUE(closed.has_value());
  EXPECT_FALSE(closed->open);
  EXPECT_NEAR(closed->duration_s, 4.09 - 2.08, 1e-9);
  EXPECT_EQ(watch.gaps().size(), 1U);
}

DriveOutcome Clean() {
  return {.platform_ok = true,
          .vehicle_lost = false,
          .had_operator = true,
          .vehicle_states = 1000,
          .first_uncommanded = std::nullopt};
}

TEST(DecideDriveExit, ACleanDriveIsZero) {
  EXPECT_EQ(DecideDriveExit(Clean()).status, kDriveExitOk);
}

TEST(DecideDriveExit, EachRowOfTheTableAndItsOrder) {
  VehicleStop stall;
  stall.cause = StopCause::kLoopStall;
  stall.t_s = 12.5;
  stall.speed_mps = 2.6;

  DriveOutcome stopped = Clean();
  stopped.first_uncommanded = stall;
  const DriveVerdict verdict = DecideDriveExit(stopped);
  EXPECT_EQ(verdict.status, kDriveExitVehicleStopped);
  EXPECT_NE(verdict.reason.find("loop_stall at 12.50 s (2.60 m/s)"), std::string::npos)
      << verdict.reason;

  DriveOutcome none = Clean();
  none.vehicle_states = 0;
  EXPECT_EQ(DecideDriveExit(none).status, kDriveExitNoVehicle);

  DriveOutcome lost = stopped;
  lost.vehicle_lost = true;
  EXPECT_EQ(DecideDriveExit(lost).status, kDriveExitVehicleLost);  // lost beats stopped

  DriveOutcome failed = lost;
  failed.platform_ok = false;
  EXPECT_EQ(DecideDriveExit(failed).status, kDriveExitFailed);  // the platform first
}

TEST(DecideDriveExit, WithoutAnOperatorTheVehiclesStopsAndSilenceDoNotCount) {
  DriveOutcome viewer = Clean();
  viewer.had_operator = false;
  viewer.vehicle_states = 0;
  EXPECT_EQ(DecideDriveExit(viewer).status, kDriveExitOk);
  viewer.vehicle_states = 10;
  viewer.first_uncommanded = VehicleStop{};
  EXPECT_EQ(DecideDriveExit(viewer).status, kDriveExitOk);
}

}  // namespace
}  // namespace teleop::master

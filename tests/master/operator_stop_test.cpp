// The master's emergency stop and reset (OperatorStop), rule by rule: Given the operator's
// input and the terminal's commands, When time passes, Then the driver controls and the
// emergency-stop topic carry what the operator asked for, and nothing releases by itself.

#include <gtest/gtest.h>

#include "teleop/master/operator_stop.hpp"

namespace teleop::master {
namespace {

TEST(OperatorStop, StartsReleasedWithNoReset) {
  const OperatorStop stop;
  EXPECT_FALSE(stop.engaged());
  EXPECT_FALSE(stop.Output(0.0).engaged);
  EXPECT_FALSE(stop.Output(0.0).reset_request);
  EXPECT_EQ(stop.Describe(), "released");
}

TEST(OperatorStop, TheInputsStopIsEngagedWhileTheInputHoldsIt) {
  OperatorStop stop;
  EXPECT_TRUE(stop.Update(1.0, true, false).engaged);
  EXPECT_EQ(stop.Describe(), "engaged (operator input)");
  // Only the input releases its own stop (the wheel's clear button, the scenario's event).
  EXPECT_TRUE(stop.Update(100.0, true, false).engaged);
  EXPECT_FALSE(stop.Update(101.0, false, false).engaged);
  EXPECT_EQ(stop.engagements(), 1U);
}

TEST(OperatorStop, TheTerminalsStopStaysUntilTheTerminalReleasesIt) {
  OperatorStop stop;
  ASSERT_TRUE(stop.Engage(1.0).has_value());
  EXPECT_TRUE(stop.Update(2.0, false, false).engaged);
  EXPECT_TRUE(stop.Update(1000.0, false, false).engaged);  // never by itself
  EXPECT_EQ(stop.Describe(), "engaged (terminal)");
  ASSERT_TRUE(stop.Release(1001.0).has_value());
  EXPECT_FALSE(stop.Update(1002.0, false, false).engaged);
}

TEST(OperatorStop, ReleasingTheTerminalDoesNotReleaseTheInputsStop) {
  OperatorStop stop;
  (void)stop.Update(1.0, true, false);
  ASSERT_TRUE(stop.Engage(2.0).has_value());
  const auto released = stop.Release(3.0);
  ASSERT_FALSE(released.has_value());
  EXPECT_NE(released.error().find("operator's input still holds"), std::string::npos);
  EXPECT_TRUE(stop.Update(4.0, true, false).engaged);
}

TEST(OperatorStop, AResetPressIsHeldForTheResetHoldTime) {
  OperatorStop stop;
  EXPECT_TRUE(stop.Update(10.0, false, true).reset_request);  // the press
  EXPECT_TRUE(stop.Update(10.01, false, false).reset_request);  // let go at once: still held
  EXPECT_TRUE(stop.Output(10.0 + kResetHold_s - 0.01).reset_request);
  EXPECT_FALSE(stop.Output(10.0 + kResetHold_s + 0.01).reset_request);
}

TEST(OperatorStop, AHeldResetButtonHoldsTheRequestAndAGapIsANewPress) {
  OperatorStop stop;
  (void)stop.Update(0.0, false, true);
  EXPECT_TRUE(stop.Update(2.0, false, true).reset_request);  // held 2 s
  EXPECT_FALSE(stop.Update(2.6, false, false).reset_request);  // released, hold long over
}

TEST(OperatorStop, TheTerminalsResetIsHeldAndRefusedWhileEngaged) {
  OperatorStop stop;
  ASSERT_TRUE(stop.Engage(0.0).has_value());
  const auto refused = stop.Reset(1.0);
  ASSERT_FALSE(refused.has_value());
  EXPECT_NE(refused.error().find("release it before the reset"), std::string::npos);
  EXPECT_FALSE(stop.Output(1.0).reset_request);
  ASSERT_TRUE(stop.Release(2.0).has_value());
  ASSERT_TRUE(stop.Reset(3.0).has_value());
  EXPECT_TRUE(stop.Update(3.2, false, false).reset_request);
  EXPECT_FALSE(stop.Update(3.0 + kResetHold_s + 0.01, false, false).reset_request);
}

TEST(OperatorStop, NoResetIsSentTogetherWithTheStop) {
  OperatorStop stop;
  // A reset held on the input while the stop engages: the stop wins, and the reset pressed
  // before the stop does not come back when the stop is released.
  (void)stop.Update(0.0, false, true);
  EXPECT_FALSE(stop.Update(0.1, true, true).reset_request);
  EXPECT_FALSE(stop.Update(0.2, false, false).reset_request);
}

TEST(OperatorStop, EngagedWithinCoversAShortWhileAfterTheRelease) {
  OperatorStop stop;
  EXPECT_FALSE(stop.EngagedWithin(0.0, 2.0));
  ASSERT_TRUE(stop.Engage(1.0).has_value());
  EXPECT_TRUE(stop.EngagedWithin(1.5, 2.0));
  ASSERT_TRUE(stop.Release(5.0).has_value());
  EXPECT_TRUE(stop.EngagedWithin(6.9, 2.0));
  EXPECT_FALSE(stop.EngagedWithin(7.1, 2.0));
}

}  // namespace
}  // namespace teleop::master

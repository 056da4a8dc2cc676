// The scripted driver: a scenario's timeline played through the OperatorInput interface.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "teleop/core/setup_error.hpp"
#include "teleop/core/units.hpp"
#include "teleop/master/hw/scripted_driver.hpp"
#include "teleop/vehicle/scenario.hpp"

namespace teleop::master::hw {
namespace {

using messages::Gear;
using vehicle::ScriptedGear;
using vehicle::TimelineEvent;

std::vector<TimelineEvent> ThreeEvents() {
  std::vector<TimelineEvent> timeline(3);
  timeline[0].time_s = 1.0;
  timeline[0].enable = true;
  timeline[0].gear = ScriptedGear::kDrive;
  timeline[0].throttle_fraction = 0.0;
  timeline[0].steering_angle_rad = 0.2;
  timeline[1].time_s = 3.0;
  timeline[1].throttle_fraction = 0.4;
  timeline[1].emergency_stop = true;
  timeline[2].time_s = 5.0;
  timeline[2].throttle_fraction = 0.2;
  timeline[2].steering_angle_rad = -0.2;
  timeline[2].gear = ScriptedGear::kReverse;
  return timeline;
}

TEST(ScriptedDriver, StepHoldsEachValueUntilTheNextEventThatSetsIt) {
  const ScriptedDriver driver{ThreeEvents(), ScriptInterpolation::kStep};
  const messages::DriverControls idle = driver.At(0.5);
  EXPECT_EQ(idle, messages::DriverControls{});  // park, disabled, no pedals, straight
  const messages::DriverControls at_2 = driver.At(2.0);
  EXPECT_TRUE(at_2.enable);
  EXPECT_EQ(at_2.gear, Gear::kDrive);
  EXPECT_EQ(at_2.throttle_fraction, 0.0);
  EXPECT_EQ(at_2.steering_angle_rad, 0.2);
  EXPECT_FALSE(at_2.emergency_stop);
  const messages::DriverControls at_3 = driver.At(3.0);  // an event applies at its own time
  EXPECT_EQ(at_3.throttle_fraction, 0.4);
  EXPECT_TRUE(at_3.emergency_stop);
  EXPECT_EQ(at_3.steering_angle_rad, 0.2);
  const messages::DriverControls late = driver.At(100.0);
  EXPECT_EQ(late.throttle_fraction, 0.2);
  EXPECT_EQ(late.steering_angle_rad, -0.2);
  EXPECT_EQ(late.gear, Gear::kReverse);
  EXPECT_TRUE(late.enable);
}

TEST(ScriptedDriver, LinearRampsTheAnalogControlsBetweenTheEventsThatSetThem) {
  const ScriptedDriver driver{ThreeEvents(), ScriptInterpolation::kLinear};
  EXPECT_EQ(driver.At(0.99).throttle_fraction, 0.0);  // idle before the first event
  EXPECT_NEAR(driver.At(2.0).throttle_fraction, 0.2, 1e-12);
  EXPECT_NEAR(driver.At(4.0).throttle_fraction, 0.3, 1e-12);
  EXPECT_NEAR(driver.At(3.0).throttle_fraction, 0.4, 1e-12);
  // Steering is set at 1 s and 5 s only: the event at 3 s does not interrupt its ramp.
  EXPECT_NEAR(driver.At(3.0).steering_angle_rad, 0.0, 1e-12);
  EXPECT_NEAR(driver.At(4.0).steering_angle_rad, -0.1, 1e-12);
  EXPECT_NEAR(driver.At(7.0).throttle_fraction, 0.2, 1e-12);  // holds after the last
  // The discrete controls still step.
  EXPECT_EQ(driver.At(4.99).gear, Gear::kDrive);
  EXPECT_EQ(driver.At(5.0).gear, Gear::kReverse);
  EXPECT_FALSE(driver.At(2.99).emergency_stop);
  EXPECT_TRUE(driver.At(3.0).emergency_stop);
}

TEST(ScriptedDriver, TwoEventsAtOneTimeJumpToTheLaterOne) {
  std::vector<TimelineEvent> timeline(3);
  timeline[0].time_s = 0.0;
  timeline[0].brake_fraction = 0.0;
  timeline[1].time_s = 2.0;
  timeline[1].brake_fraction = 0.2;
  timeline[2].time_s = 2.0;
  timeline[2].brake_fraction = 1.0;
  const ScriptedDriver driver{timeline, ScriptInterpolation::kLinear};
  EXPECT_NEAR(driver.At(1.0).brake_fraction, 0.5, 1e-12);
  EXPECT_EQ(driver.At(2.0).brake_fraction, 1.0);
}

TEST(ScriptedDriver, ScriptTimeStartsAtTheFirstPoll) {
  ScriptedDriver driver{ThreeEvents(), ScriptInterpolation::kStep};
  InputResult result = driver.Poll(1000.0);
  ASSERT_TRUE(result.has_value());
  EXPECT_FALSE(result->enable);
  EXPECT_EQ(driver.script_time_s(), 0.0);
  result = driver.Poll(1001.0);
  ASSERT_TRUE(result.has_value());
  EXPECT_TRUE(result->enable);
  EXPECT_EQ(driver.script_time_s(), 1.0);
  EXPECT_EQ(result->header, messages::SampleHeader{});
}

TEST(ScriptedDriver, StepPlaysTheShippedDemoExactlyAsTheScenarioDefinesIt) {
  const vehicle::Scenario demo =
      vehicle::LoadScenario(std::filesystem::path{TELEOP_SOURCE_DIR} / "deploy/scenarios/demo.yaml");
  ASSERT_FALSE(demo.timeline.empty());
  const ScriptedDriver driver{demo.timeline, ScriptInterpolation::kStep};
  std::mt19937_64 rng{2026};
  std::uniform_real_distribution<double> time_s{-1.0, demo.duration_s + 1.0};
  std::vector<double> times;
  for (const TimelineEvent& event : demo.timeline) times.push_back(event.time_s);
  for (int i = 0; i < 1000; ++i) times.push_back(time_s(rng));
  for (const double t : times) {
    const vehicle::ScriptedDriver expected = vehicle::ScriptAt(demo, t).driver;
    const messages::DriverControls got = driver.At(t);
    EXPECT_EQ(got.throttle_fraction, expected.throttle_fraction) << t;
    EXPECT_EQ(got.brake_fraction, expected.brake_fraction) << t;
    EXPECT_EQ(got.steering_angle_rad, expected.steering_angle_rad) << t;
    EXPECT_EQ(static_cast<int>(got.gear), static_cast<int>(expected.gear)) << t;
    EXPECT_EQ(got.enable, expected.enable) << t;
    EXPECT_EQ(got.emergency_stop, expected.emergency_stop) << t;
  }
}

// A reset_request event is a press: the controls carry it for kResetPressHold_s from its time,
// exactly as ScriptAt says (the e-stop tests' scenario, tests/system/estop_rearm.yaml).
TEST(ScriptedDriver, AResetEventIsAPressHeldForTheHoldTime) {
  const vehicle::Scenario scenario = vehicle::LoadScenario(
      std::filesystem::path{TELEOP_SOURCE_DIR} / "tests/system/estop_rearm.yaml");
  const ScriptedDriver driver{scenario.timeline, ScriptInterpolation::kStep};
  EXPECT_FALSE(driver.At(6.99).reset_request);
  EXPECT_TRUE(driver.At(7.0).reset_request);
  EXPECT_TRUE(driver.At(7.0 + vehicle::kResetPressHold_s - 0.01).reset_request);
  EXPECT_FALSE(driver.At(7.0 + vehicle::kResetPressHold_s + 0.01).reset_request);
  EXPECT_TRUE(driver.At(5.0).emergency_stop);
  EXPECT_FALSE(driver.At(6.5).emergency_stop);
  for (const double t : {0.0, 6.99, 7.0, 7.3, 7.51, 20.0}) {
    EXPECT_EQ(driver.At(t).reset_request, vehicle::ScriptAt(scenario, t).driver.reset_request)
        << t;
  }
}

TEST(ScriptedDriver, RejectsAnUnsortedTimelineAndAnAngleBeyondTheMessageLimit) {
  std::vector<TimelineEvent> unsorted = ThreeEvents();
  unsorted[2].time_s = 2.0;
  EXPECT_THROW((ScriptedDriver{unsorted, ScriptInterpolation::kStep}), SetupError);
  std::vector<TimelineEvent> too_far = ThreeEvents();
  too_far[1].steering_angle_rad = DegToRad(70.0);
  EXPECT_THROW((ScriptedDriver{too_far, ScriptInterpolation::kStep}), SetupError);
}

}  // namespace
}  // namespace teleop::master::hw

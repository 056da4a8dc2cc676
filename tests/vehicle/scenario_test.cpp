// Scenario files: the format's rules, the timeline's semantics, and the shipped demo played
// through the physics (with and without a stand-in for the slave's obstacle stop).
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <string>

#include "config_error.hpp"
#include "teleop/core/config_reader.hpp"
#include "teleop/vehicle/range_sensors.hpp"
#include "teleop/vehicle/scenario.hpp"
#include "teleop/vehicle/vehicle_model.hpp"

namespace teleop::vehicle {
namespace {

const std::string kDemoPath = std::string{TELEOP_SOURCE_DIR} + "/deploy/scenarios/demo.yaml";

constexpr const char* kMinimal = R"(name: minimal
duration_s: 10
start: {x_m: 1, y_m: 2, yaw_deg: 90}
obstacles:
  obstacle_1: {shape: circle, center_m: [10, 2], radius_m: 0.3}
  obstacle_2: {shape: box, center_m: [20, 0], half_extents_m: [0.5, 2], yaw_deg: 30}
  obstacle_3: {shape: segment, from_m: [0, -3], to_m: [30, -3]}
timeline:
  event_1: {time_s: 0, enable: true, gear: drive, brake_fraction: 0.3}
  event_2: {time_s: 1, throttle_fraction: 0.2, brake_fraction: 0, steering_angle_deg: -10}
  event_3: {time_s: 1, laser_fault: garbage, steering_motor_stalled: true}
  event_4: {time_s: 5, emergency_stop: true, ultrasonic_rear_left_fault: garbage,
            imu_fault: garbage, wheel_speeds_fault: garbage}
  event_5: {time_s: 6, laser_fault: none, gear: reverse}
)";

// Expects ParseScenario to throw a ConfigError at `line` and `key`.
void ExpectError(const std::string& text, int line, const std::string& key) {
  SCOPED_TRACE(text);
  test::ExpectConfigError([&] { (void)ParseScenario(text, "bad.yaml"); }, "bad.yaml", line, key);
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(ScenarioTest, ParsesEveryShapeAndEvent) {
  const Scenario s = ParseScenario(kMinimal, "minimal.yaml");
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.duration_s, 10.0);
  EXPECT_EQ(s.start_x_W_m, 1.0);
  EXPECT_NEAR(s.start_yaw_WV_rad, std::numbers::pi / 2.0, 1e-15);
  ASSERT_EQ(s.world.circles.size(), 1U);
  ASSERT_EQ(s.world.boxes.size(), 1U);
  ASSERT_EQ(s.world.segments.size(), 1U);
  EXPECT_EQ(s.world.circles[0].radius_m, 0.3);
  EXPECT_NEAR(s.world.boxes[0].yaw_WB_rad, std::numbers::pi / 6.0, 1e-15);
  EXPECT_EQ(s.world.segments[0].p_WoB_W_m, Eigen::Vector2d(30.0, -3.0));
  EXPECT_EQ(s.timeline.size(), 5U);
}

TEST(ScenarioTest, ScriptAtAppliesEventsUpToTheTime) {
  const Scenario s = ParseScenario(kMinimal, "minimal.yaml");
  ScriptState at = ScriptAt(s, -1.0);
  EXPECT_FALSE(at.driver.enable) << "idle before the first event";
  EXPECT_EQ(at.driver.gear, ScriptedGear::kPark);
  at = ScriptAt(s, 0.5);
  EXPECT_TRUE(at.driver.enable);
  EXPECT_EQ(at.driver.gear, ScriptedGear::kDrive);
  EXPECT_EQ(at.driver.brake_fraction, 0.3);
  EXPECT_FALSE(at.actuator_faults.steering_motor_stalled);
  at = ScriptAt(s, 1.0);
  EXPECT_EQ(at.driver.brake_fraction, 0.0);
  EXPECT_EQ(at.driver.throttle_fraction, 0.2);
  EXPECT_NEAR(at.driver.steering_angle_rad, -10.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_TRUE(at.driver.enable) << "kept from event 1";
  EXPECT_EQ(at.sensor_faults.laser, SensorFault::kGarbage);
  EXPECT_TRUE(at.actuator_faults.steering_motor_stalled);
  at = ScriptAt(s, 5.5);
  EXPECT_TRUE(at.driver.emergency_stop);
  EXPECT_EQ(at.sensor_faults.ultrasonic[2], SensorFault::kGarbage);
  EXPECT_EQ(at.sensor_faults.ultrasonic[3], SensorFault::kNone);
  EXPECT_EQ(at.sensor_faults.imu, SensorFault::kGarbage);
  EXPECT_EQ(at.sensor_faults.wheel_speeds, SensorFault::kGarbage);
  at = ScriptAt(s, 100.0);
  EXPECT_EQ(at.sensor_faults.laser, SensorFault::kNone) << "cleared by event 5";
  EXPECT_EQ(at.driver.gear, ScriptedGear::kReverse);
  EXPECT_FALSE(ScriptAt(s, std::nan("")).driver.enable);
}

TEST(ScenarioTest, RejectsBadFilesNamingLineAndKey) {
  const std::string good = kMinimal;
  ExpectError(Replace(good, "radius_m: 0.3", "radius_m: 0.3, colour: red"), 5,
              "obstacles.obstacle_1.colour");
  ExpectError(Replace(good, "radius_m: 0.3", "radius_m: -0.3"), 5,
              "obstacles.obstacle_1.radius_m");
  ExpectError(Replace(good, "shape: box", "shape: cone"), 6, "obstacles.obstacle_2.shape");
  ExpectError(Replace(good, "obstacle_3:", "obstacle_4:"), 7, "obstacles.obstacle_4");
  ExpectError(Replace(good, "{time_s: 5,", "{time_s: 0.5,"), 12, "timeline.event_4.time_s");
  ExpectError(Replace(good, "{time_s: 6, laser_fault: none, gear: reverse}", "{time_s: 6}"), 14,
              "timeline.event_5.time_s");
  ExpectError(Replace(good, "gear: reverse", "gear: sport"), 14, "timeline.event_5.gear");
  ExpectError(Replace(good, "throttle_fraction: 0.2", "throttle_fraction: 1.2"), 10,
              "timeline.event_2.throttle_fraction");
  ExpectError(Replace(good, "throttle_fraction: 0.2", "throtle_fraction: 0.2"), 10,
              "timeline.event_2.throtle_fraction");
  ExpectError(Replace(good, "laser_fault: none", "laser_fault: broken"), 14,
              "timeline.event_5.laser_fault");
  ExpectError(Replace(good, "{time_s: 6,", "{time_s: 60,"), 14, "timeline.event_5.time_s");
  ExpectError(Replace(good, "yaw_deg: 90}", "yaw_deg: 90, z_m: 0}"), 3, "start.z_m");
  ExpectError(Replace(good, "duration_s: 10\n", "duration_s: 10\nspeed_mps: 3\n"), 3,
              "speed_mps");
  ExpectError(Replace(good, "to_m: [30, -3]", "to_m: [0, -3]"), 7, "obstacles.obstacle_3.to_m");
  ExpectError(Replace(good, "center_m: [10, 2]", "center_m: [10, nan]"), 5,
              "obstacles.obstacle_1.center_m[1]");
}

TEST(ScenarioTest, AResetRequestIsAPressAndOnlyTrue) {
  const std::string good = kMinimal;
  ExpectError(Replace(good, "gear: reverse", "gear: reverse, reset_request: false"), 14,
              "timeline.event_5.reset_request");
  const Scenario scenario = ParseScenario(
      Replace(good, "{time_s: 6, laser_fault: none, gear: reverse}", "{time_s: 6, reset_request: true}"),
      "reset.yaml");
  EXPECT_FALSE(ScriptAt(scenario, 5.9).driver.reset_request);
  EXPECT_TRUE(ScriptAt(scenario, 6.0).driver.reset_request);
  EXPECT_TRUE(ScriptAt(scenario, 6.0 + kResetPressHold_s - 0.01).driver.reset_request);
  EXPECT_FALSE(ScriptAt(scenario, 6.0 + kResetPressHold_s + 0.01).driver.reset_request);
}

TEST(ScenarioTest, MissingFileIsAnError) {
  EXPECT_THROW((void)LoadScenario("/nonexistent/scenario.yaml"), ConfigError);
}

// What the slave would turn the driver's inputs into, reduced to the essentials.
ActuatorInputs ToActuators(const VehicleModel& m, const ScriptedDriver& driver) {
  ActuatorInputs in;
  const bool may_drive = driver.enable && !driver.emergency_stop;
  in.direction = !may_drive                          ? DriveDirection::kNeutral
                 : driver.gear == ScriptedGear::kDrive   ? DriveDirection::kForward
                 : driver.gear == ScriptedGear::kReverse ? DriveDirection::kReverse
                                                         : DriveDirection::kNeutral;
  in.throttle = may_drive ? driver.throttle_fraction : 0.0;
  in.road_wheel_angle_setpoint_rad = driver.steering_angle_rad;
  const double brake = driver.emergency_stop || !driver.enable ? 1.0 : driver.brake_fraction;
  in.brake_cable_setpoint_m =
      brake > 0.0 ? m.brake.cable_slack_m + brake * (m.brake.cable_full_travel_m - m.brake.cable_slack_m)
                  : 0.0;
  return in;
}

struct DemoRun {
  double min_laser_m = 1e9;       // the nearest valid laser reading
  double speed_at_estop_mps = 0;  // when the emergency stop is pressed
  double max_speed_mps = 0;
  double max_yaw_rad = -10;
  bool collided = false;
  VehicleState final_state;
};

// Plays the demo at 200 Hz open loop: the driver's inputs straight to the actuators, no
// supervisor.
DemoRun PlayDemo() {
  const VehicleModel m;
  const RangeSensorsModel sensors;
  const Scenario s = LoadScenario(kDemoPath);
  VehicleState state = RestState(m, s.start_x_W_m, s.start_y_W_m, s.start_yaw_WV_rad);
  NoiseSource noise(2026);
  DemoRun run;
  constexpr double kDt = 0.005;
  const int steps = static_cast<int>(std::lround(s.duration_s / kDt));
  for (int i = 0; i < steps; ++i) {
    const double t = i * kDt;
    const ScriptState script = ScriptAt(s, t);
    const RangeReading laser =
        MeasureLaser(sensors.laser, s.world, state, script.sensor_faults.laser, noise);
    if (laser.valid) {
      run.min_laser_m = std::min(run.min_laser_m, laser.range_m);
    }
    const ActuatorInputs in = ToActuators(m, script.driver);
    if (script.driver.emergency_stop && run.speed_at_estop_mps == 0.0) {
      run.speed_at_estop_mps = std::max(state.speed_mps, 1e-12);
    }
    StepVehicle(m, in, kDt, state);
    run.max_speed_mps = std::max(run.max_speed_mps, state.speed_mps);
    run.collided = run.collided || FootprintCollides(VehicleBody{}, s.world, state);
    run.max_yaw_rad = std::max(run.max_yaw_rad, state.yaw_WV_rad);
  }
  run.final_state = state;
  return run;
}

TEST(ScenarioTest, DemoLoadsWithItsObstaclesAndTimeline) {
  const Scenario s = LoadScenario(kDemoPath);
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.world.boxes.size(), 2U);
  EXPECT_EQ(s.world.circles.size(), 1U);
  EXPECT_EQ(s.world.segments.size(), 4U);
  EXPECT_EQ(s.world.bumps.size(), 1U);
  EXPECT_EQ(s.timeline.size(), 8U);
  EXPECT_TRUE(ScriptAt(s, 0.0).driver.enable);
  EXPECT_TRUE(ScriptAt(s, s.duration_s).driver.emergency_stop);
}

TEST(ScenarioTest, DemoDrivenOpenLoopRunsIntoTheVan) {
  const DemoRun run = PlayDemo();
  EXPECT_GT(run.max_yaw_rad, 80.0 * std::numbers::pi / 180.0) << "the turn happened";
  EXPECT_GT(run.max_speed_mps, 2.0) << "drove off";
  EXPECT_LT(run.min_laser_m, 0.1) << "without a supervisor the script drives into the van";
  EXPECT_TRUE(run.collided);
}

// The demo with the slave's real supervisor and actuator loops (its obstacle stop short of the
// van, no stop before it, the turn of about 90 deg, the bump) is checked where that loop lives:
// tests/slave/slave_vehicle_test.cpp.

}  // namespace
}  // namespace teleop::vehicle

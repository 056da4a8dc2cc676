// The per-cycle functions of the simulated vehicle must not allocate (DESIGN: pure math, no
// allocation per cycle). This binary replaces the global operator new with a counting one and
// counts the allocations made while the vehicle, its sensors and a script run.

#include <cmath>
#include <new>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include "teleop/vehicle/motion_sensors.hpp"
#include "teleop/vehicle/range_sensors.hpp"
#include "teleop/vehicle/road.hpp"
#include "teleop/vehicle/scenario.hpp"
#include "teleop/vehicle/vehicle_model.hpp"

namespace teleop::vehicle {
namespace {

TEST(NoAllocation, VehicleSensorsAndScriptDoNotAllocate) {
  const VehicleModel model;
  const VehicleBody body;
  const ImuModel imu;
  const WheelSpeedModel wheel_speeds;
  const RangeSensorsModel ranges;
  const Scenario scenario = ParseScenario(R"(name: t
duration_s: 10
start: {x_m: 0, y_m: 0, yaw_deg: 0}
obstacles:
  obstacle_1: {shape: circle, center_m: [10, 1], radius_m: 0.3}
  obstacle_2: {shape: box, center_m: [20, 0], half_extents_m: [0.5, 2], yaw_deg: 30}
  obstacle_3: {shape: segment, from_m: [0, -3], to_m: [30, -3]}
bumps:
  bump_1: {from_m: [3, -2], to_m: [3, 2], length_m: 1.0, height_m: 0.05}
  bump_2: {from_m: [6, -2], to_m: [6, 2], length_m: 0.5, height_m: 0.03, side: right}
timeline:
  event_1: {time_s: 0, enable: true, gear: drive, throttle_fraction: 0.5}
  event_2: {time_s: 2, steering_angle_deg: 10, laser_fault: garbage}
)",
                                          "t.yaml");
  VehicleState state = RestState(model, 0.0, 0.0, 0.0);
  const RideModelConfig ride_config;
  RideOnRoad ride;
  NoiseSource noise(1);
  SensorFaults faults;
  faults.imu = SensorFault::kGarbage;
  double sum = 0.0;
  const long before = teleop::testing::AllocationCount();
  for (int k = 0; k < 2000; ++k) {
    const ScriptState script = ScriptAt(scenario, 0.005 * k);
    ActuatorInputs in;
    in.direction = DriveDirection::kForward;
    in.throttle = script.driver.throttle_fraction;
    in.road_wheel_angle_setpoint_rad = script.driver.steering_angle_rad;
    StepVehicle(model, in, 0.005, state);
    StepRide(ride_config, scenario.world.bumps, state, 0.005, ride);
    sum += MeasureImu(imu, state, RideMotionNow(ride_config, ride),
                      k % 2 == 0 ? SensorFault::kNone : faults.imu, noise)
               .specific_force_V_mps2.sum();
    sum += MeasureWheelSpeeds(wheel_speeds, model, state, SensorFault::kNone, noise).rear_left_mps;
    const RangeReadings readings =
        MeasureRanges(ranges, scenario.world, state, script.sensor_faults, noise);
    sum += readings.laser.range_m + readings.ultrasonic[0].range_m;
    sum += FootprintCollides(body, scenario.world, state) ? 1.0 : 0.0;
  }
  EXPECT_EQ(teleop::testing::AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace teleop::vehicle

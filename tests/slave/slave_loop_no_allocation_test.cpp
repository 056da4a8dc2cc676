// The slave's cycle (SlaveController::Step) and the ECU emulator's (VehicleEmulator::Step) must
// not allocate: they run on real-time loops. This binary counts allocations
// (teleop::test_allocation_counter) and drives both through a whole scenario on the in-process
// bus: arming, driving, steering, braking, an obstacle stop, injected faults and a link loss.

#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "teleop/can/in_process_can_bus.hpp"
#include "teleop/slave/sim/scripted_driver.hpp"
#include "teleop/slave/sim/vehicle_emulator.hpp"
#include "teleop/slave/slave_config.hpp"
#include "teleop/slave/slave_controller.hpp"
#include "teleop/vehicle/scenario.hpp"

namespace teleop::slave {
namespace {

constexpr const char* kScenario = R"(
name: no_allocation
duration_s: 30
start: {x_m: 0, y_m: 0, yaw_deg: 0}
obstacles:
  obstacle_1: {shape: circle, center_m: [30, 0], radius_m: 0.3}
  obstacle_2: {shape: segment, from_m: [0, -3], to_m: [40, -3]}
timeline:
  event_1: {time_s: 0, enable: true, gear: drive, brake_fraction: 0.4}
  event_2: {time_s: 0.5, brake_fraction: 0, throttle_fraction: 0.5}
  event_3: {time_s: 3, steering_angle_deg: 8}
  event_4: {time_s: 5, steering_angle_deg: -8, imu_fault: garbage}
  event_5: {time_s: 7, steering_angle_deg: 0, imu_fault: none}
  event_6: {time_s: 8, throttle_fraction: 0, brake_fraction: 0.5}
  event_7: {time_s: 11, throttle_fraction: 0.4, brake_fraction: 0}
)";

TEST(SlaveLoopNoAllocation, CounterSeesAnAllocation) {
  const long before = teleop::testing::AllocationCount();
  std::vector<double> buffer(100, 1.0);
  EXPECT_GT(teleop::testing::AllocationCount() - before, 0);
  EXPECT_EQ(buffer[99], 1.0);
}

TEST(SlaveLoopNoAllocation, SlaveAndEmulatorStepsDoNotAllocate) {
  const SlaveConfig config = LoadSlaveConfig(TELEOP_SLAVE_YAML);
  const vehicle::Scenario scenario = vehicle::ParseScenario(kScenario, "no_allocation.yaml");
  double now_s = 0.0;
  auto bus = can::InProcessCanBus::Create({[&now_s] {
    return std::chrono::nanoseconds{static_cast<std::int64_t>(now_s * 1e9)};
  }});
  can::InProcessCanPort slave_port = bus->Attach("slave");
  can::InProcessCanPort ecu_port = bus->Attach("ecus");
  sim::ScriptedDriverOptions driver_options;
  driver_options.link_loss_at_s = 25.0;
  sim::ScriptedDriverSource driver(scenario, driver_options);
  sim::VehicleEmulator emulator({}, scenario, ecu_port);
  for (const char* text : {"stall@20", "garbage:laser@22", "counter:0x186@27", "crc:0x185@28",
                           "stop:0x183@29"}) {
    const auto fault = sim::ParseFault(text);
    ASSERT_TRUE(fault);
    emulator.AddFault(*fault);
  }
  SlaveController controller(config, slave_port, driver);

  bool drove = false;
  bool obstacle_stop = false;
  const long before = teleop::testing::AllocationCount();
  for (int k = 0; k < 6000; ++k) {
    now_s = 0.005 * k;
    emulator.Step(now_s);
    const SlaveStepResult& result = controller.Step(now_s);
    drove = drove || result.supervisor.mode == messages::SupervisorMode::kDriving;
    obstacle_stop = obstacle_stop || result.supervisor.mode == messages::SupervisorMode::kObstacleStop;
  }
  const long allocations = teleop::testing::AllocationCount() - before;
  EXPECT_EQ(allocations, 0);
  // The run went through what it was meant to.
  EXPECT_TRUE(drove);
  EXPECT_TRUE(obstacle_stop);
  EXPECT_GT(controller.io().counters().frames_usable, 10000U);
}

}  // namespace
}  // namespace teleop::slave

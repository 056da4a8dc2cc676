// SafetySupervisor::Step() must not allocate (it runs on the slave's real-time loop). This
// binary links the counting operator new of tests/support.

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "teleop/slave/safety_supervisor.hpp"

namespace teleop::slave {
namespace {

TEST(NoAllocation, StepDoesNotAllocate) {
  SafetySupervisor supervisor{SafetySupervisorConfig{}};
  SupervisorInput input;
  int driving = 0;
  const long before = teleop::testing::AllocationCount();
  for (int k = 0; k < 2000; ++k) {
    input.now_s = 0.005 * k;
    input.commands = {};
    DriverCommand command;
    if (k % 2 == 0) {
      command.sequence_number = static_cast<std::uint64_t>(k);
      command.source_time_s = input.now_s;
      command.throttle_fraction = k < 2 ? 0.0 : 0.3;
      command.brake_fraction = k < 2 ? 0.5 : 0.0;
      command.gear = messages::Gear::kDrive;
      command.enable = true;
      command.emergency_stop = k == 1500;
      input.commands = std::span<const DriverCommand>{&command, 1};
    }
    input.speed_mps = 2.0;
    input.ranges.laser = {true, k > 1000 && k < 1100 ? 1.0 : 10.0};
    input.reset_request = k == 1800;
    const SupervisorOutput out = supervisor.Step(input);
    if (out.mode == messages::SupervisorMode::kDriving) ++driving;
  }
  EXPECT_EQ(teleop::testing::AllocationCount() - before, 0);
  EXPECT_GT(driving, 100);  // it did go through the driving path
}

}  // namespace
}  // namespace teleop::slave

// The 100 Hz driver-controls cycle: numbering, stamping, and the safe stop on a lost input.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <random>
#include <vector>

#include "allocation_counter.hpp"

#include "teleop/master/hw/driver_controls_generator.hpp"
#include "teleop/master/hw/scripted_driver.hpp"

namespace teleop::master::hw {
namespace {

using messages::DriverControls;
using messages::Gear;

// An input that returns whatever the test sets, and records the times it was polled at.
class FakeInput final : public OperatorInput {
 public:
  InputResult Poll(double now_s) noexcept override {
    polled_at_s.push_back(now_s);
    return next;
  }
  InputResult next = DriverControls{};
  std::vector<double> polled_at_s;
};

DriverControls Driving() {
  DriverControls c;
  c.throttle_fraction = 0.3;
  c.brake_fraction = 0.0;
  c.steering_angle_rad = -0.25;
  c.gear = Gear::kDrive;
  c.enable = true;
  return c;
}

constexpr double kPeriod_s = 0.01;
constexpr std::uint64_t kStartStamp_ns = std::uint64_t{1'765'000'000} * 1'000'000'000U;

TEST(DriverControlsGenerator, NumbersFromOneAndStampsWithTheGivenSourceTimeAndKey) {
  FakeInput input;
  input.next = Driving();
  DriverControlsGenerator generator{input, 42};
  EXPECT_EQ(kDriverControlsPeriod.count(), 10);
  for (std::uint64_t k = 0; k < 300; ++k) {
    const double now_s = 5.0 + static_cast<double>(k) * kPeriod_s;
    const std::uint64_t stamp_ns = kStartStamp_ns + k * std::uint64_t{10'000'000};
    const DriverControlsSample sample = generator.Step(now_s, stamp_ns);
    ASSERT_TRUE(sample.valid);
    EXPECT_FALSE(sample.fault.has_value());
    EXPECT_EQ(sample.controls.header.key, 42U);
    EXPECT_EQ(sample.controls.header.sequence_number, k + 1);
    EXPECT_EQ(sample.controls.header.source_stamp_ns, stamp_ns);
    DriverControls expected = Driving();
    expected.header = sample.controls.header;
    EXPECT_EQ(sample.controls, expected);
    EXPECT_EQ(input.polled_at_s.back(), now_s);
  }
  EXPECT_EQ(generator.statistics().samples, 300U);
  EXPECT_EQ(generator.statistics().invalid_samples, 0U);
}

TEST(DriverControlsGenerator, ALostInputGivesNumberedSafeStopSamplesUntilItIsBack) {
  FakeInput input;
  DriverControls driving = Driving();
  driving.emergency_stop = true;
  input.next = driving;
  DriverControlsGenerator generator{input, 1};
  ASSERT_TRUE(generator.Step(0.0, 1).valid);
  input.next = std::unexpected{InputFault::kDeviceLost};
  for (std::uint64_t k = 2; k <= 50; ++k) {
    const DriverControlsSample sample = generator.Step(static_cast<double>(k) * kPeriod_s, k);
    EXPECT_FALSE(sample.valid);
    EXPECT_EQ(sample.fault, InputFault::kDeviceLost);
    EXPECT_EQ(sample.controls.header.sequence_number, k);
    EXPECT_EQ(sample.controls.header.source_stamp_ns, k);
    EXPECT_FALSE(sample.controls.enable);
    EXPECT_EQ(sample.controls.throttle_fraction, 0.0);
    EXPECT_EQ(sample.controls.brake_fraction, 1.0);
    // Held as last valid: the wheels do not jerk straight, the stop stays on.
    EXPECT_EQ(sample.controls.steering_angle_rad, driving.steering_angle_rad);
    EXPECT_EQ(sample.controls.gear, Gear::kDrive);
    EXPECT_TRUE(sample.controls.emergency_stop);
  }
  EXPECT_EQ(generator.statistics().invalid_samples, 49U);
  input.next = Driving();
  const DriverControlsSample back = generator.Step(1.0, 51);
  EXPECT_TRUE(back.valid);
  EXPECT_EQ(back.controls.header.sequence_number, 51U);
  EXPECT_TRUE(back.controls.enable);
}

TEST(DriverControlsGenerator, ValuesOutsideTheMessageRangesAreInvalid) {
  FakeInput input;
  DriverControlsGenerator generator{input, 1};
  std::mt19937 rng{99};
  std::uniform_int_distribution<int> which{0, 3};
  for (int i = 0; i < 100; ++i) {
    DriverControls bad = Driving();
    switch (which(rng)) {
      case 0:
        bad.throttle_fraction = std::numeric_limits<double>::quiet_NaN();
        break;
      case 1:
        bad.brake_fraction = 1.0001;
        break;
      case 2:
        bad.steering_angle_rad = -1.01;
        break;
      default:
        bad.throttle_fraction = -0.01;
        break;
    }
    input.next = bad;
    const DriverControlsSample sample = generator.Step(static_cast<double>(i) * kPeriod_s, 0);
    EXPECT_FALSE(sample.valid);
    EXPECT_EQ(sample.fault, InputFault::kInvalidValue);
    EXPECT_FALSE(sample.controls.enable);
    EXPECT_FALSE(std::isnan(sample.controls.throttle_fraction));
  }
  EXPECT_EQ(generator.statistics().out_of_range_inputs, 100U);
}

TEST(DriverControlsGenerator, PlaysAScriptAtOneHundredHertz) {
  std::vector<vehicle::TimelineEvent> timeline(2);
  timeline[0].time_s = 0.0;
  timeline[0].enable = true;
  timeline[0].throttle_fraction = 0.0;
  timeline[1].time_s = 1.0;
  timeline[1].throttle_fraction = 1.0;
  ScriptedDriver driver{timeline, ScriptInterpolation::kLinear};
  DriverControlsGenerator generator{driver, 7};
  for (std::uint64_t k = 0; k <= 100; ++k) {
    const double script_time_s = static_cast<double>(k) * kPeriod_s;
    const std::uint64_t stamp_ns = kStartStamp_ns + k * std::uint64_t{10'000'000};
    const DriverControlsSample sample = generator.Step(10.0 + script_time_s, stamp_ns);
    ASSERT_TRUE(sample.valid);
    EXPECT_NEAR(sample.controls.throttle_fraction, script_time_s, 1e-9);
    EXPECT_EQ(sample.controls.header.sequence_number, k + 1);
  }
}

TEST(DriverControlsGenerator, StepAndTheScriptAllocateNothing) {
  const vehicle::Scenario demo = vehicle::LoadScenario(std::filesystem::path{TELEOP_SOURCE_DIR} /
                                                       "deploy/scenarios/demo.yaml");
  ScriptedDriver driver{demo.timeline, ScriptInterpolation::kLinear};
  DriverControlsGenerator generator{driver, 7};
  std::uint64_t valid = 0;
  const long before = testing::AllocationCount();
  for (std::uint64_t k = 0; k < 4000; ++k) {  // 40 s at 100 Hz, past the demo's end
    valid += generator.Step(static_cast<double>(k) * kPeriod_s, k).valid ? 1U : 0U;
  }
  EXPECT_EQ(testing::AllocationCount() - before, 0);
  EXPECT_EQ(valid, 4000U);
}

}  // namespace
}  // namespace teleop::master::hw

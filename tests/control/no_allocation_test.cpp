// The per-cycle functions must not allocate (DESIGN: pure math, no allocation per cycle).
// This binary replaces the global operator new with a counting one, and each test counts the
// allocations made while a loop of cycles runs (Drake's LimitMalloc, in miniature).

#include <cmath>
#include <new>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include "teleop/control/motion_limiter.hpp"
#include "teleop/control/pid.hpp"

namespace teleop::control {
namespace {

TEST(NoAllocation, PidUpdateDoesNotAllocate) {
  PidGains gains;
  gains.kp = 1.0;
  gains.ki = 1.0;
  gains.kd = 0.1;
  gains.derivative_filter_time_constant_s = 0.01;
  gains.output_min = -1.0;
  gains.output_max = 1.0;
  gains.back_calculation_gain_per_s = 1.0;
  ASSERT_EQ(PidGainsError(gains), "");
  PidState state;
  const long before = teleop::testing::AllocationCount();
  PidEnable(gains, state, 1.0, 0.0, 0.0);
  double sum = 0.0;
  for (int k = 0; k < 1000; ++k) sum += PidUpdate(gains, state, 1.0, 0.001 * k, 0.001).output;
  EXPECT_EQ(teleop::testing::AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(NoAllocation, LimitMotionDoesNotAllocate) {
  MotionLimiterConfig config;
  for (AxisLimits& axis : config.axes) axis = {0.1, 0.3, 3.0};
  config.period_s = 0.001;
  ASSERT_EQ(MotionLimiterConfigError(config), "");
  kinematics::PoseVector request = kinematics::PoseVector::Constant(0.05);
  const long before = teleop::testing::AllocationCount();
  MotionLimiterState state = MotionLimiterStartAt(config, kinematics::PoseVector::Zero());
  for (int k = 0; k < 1000; ++k) {
    request[k % 6] = -request[k % 6];
    (void)LimitMotion(config, state, request);
  }
  EXPECT_EQ(teleop::testing::AllocationCount() - before, 0);
}

}  // namespace
}  // namespace teleop::control

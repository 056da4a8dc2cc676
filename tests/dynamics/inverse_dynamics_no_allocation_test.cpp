// SolveInverseDynamics must not allocate: it runs in the 1 kHz loop. Global operator new is
// replaced in this test executable (teleop::test_allocation_counter) to count allocations.

#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include "dynamics_test_support.hpp"
#include "teleop/dynamics/inverse_dynamics.hpp"
#include "teleop/dynamics/pose_rates.hpp"

namespace teleop::dynamics {
namespace {

TEST(InverseDynamicsNoAllocation, ALoopOfEvaluationsAllocatesNothing) {
  const PlatformModel model = testing::ThesisModel();
  std::mt19937_64 rng(1);
  const testing::SmoothTrajectory trajectory(rng, 0.05, 10.0 * testing::kDeg);
  InverseDynamicsWorkspace workspace;
  InverseDynamicsResult result;
  double sum = 0.0;
  const long before = teleop::testing::AllocationCount();
  for (int k = 0; k < 1000; ++k) {
    const double t = 0.001 * k;
    Vector6d V;
    Vector6d A;
    PoseRatesToMotion(trajectory.Pose(t), trajectory.Rate(t), trajectory.Acceleration(t), V, A);
    if (SolveInverseDynamics(model, trajectory.Pose(t), V, A, workspace, result) ==
        DynamicsStatus::kOk) {
      sum += result.actuator_force_n.sum();
    }
  }
  EXPECT_EQ(teleop::testing::AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace teleop::dynamics

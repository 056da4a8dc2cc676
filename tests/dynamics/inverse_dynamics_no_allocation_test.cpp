// SolveInverseDynamics must not allocate: it runs in the 1 kHz loop. Global operator new is
// replaced in this test executable to count allocations while a flag is set.

#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "dynamics_test_support.hpp"
#include "teleop/dynamics/inverse_dynamics.hpp"
#include "teleop/dynamics/pose_rates.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return ::operator new(size, tag);
}
// The replaced operator new takes its memory from malloc, so free is the matching release
// (GCC cannot see that and warns).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace teleop::dynamics {
namespace {

TEST(InverseDynamicsNoAllocation, ALoopOfEvaluationsAllocatesNothing) {
  const PlatformModel model = testing::ThesisModel();
  std::mt19937_64 rng(1);
  const testing::SmoothTrajectory trajectory(rng, 0.05, 10.0 * testing::kDeg);
  InverseDynamicsWorkspace workspace;
  InverseDynamicsResult result;
  double sum = 0.0;
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 1000; ++k) {
    const double t = 0.001 * k;
    Vector6d V;
    Vector6d A;
    PoseRatesToMotion(trajectory.Pose(t), trajectory.Rate(t), trajectory.Acceleration(t), V, A);
    if (SolveInverseDynamics(model, trajectory.Pose(t), V, A, workspace, result) ==
        DynamicsStatus::kOk) {
      sum += result.actuator_forces_N.sum();
    }
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace teleop::dynamics

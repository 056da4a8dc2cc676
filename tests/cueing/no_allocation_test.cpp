// The per-cycle functions must not allocate (DESIGN: pure math, no allocation per cycle).
// This binary replaces the global operator new with a counting one.

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "teleop/cueing/cue_sources.hpp"
#include "teleop/cueing/ride_model.hpp"
#include "teleop/cueing/washout.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace teleop::cueing {
namespace {

TEST(NoAllocation, CounterSeesAnAllocation) {
  const long before = g_allocations.load();
  std::vector<double> buffer(100, 1.0);
  EXPECT_GT(g_allocations.load() - before, 0);
  EXPECT_EQ(buffer[99], 1.0);
}

TEST(NoAllocation, CueingCyclesDoNotAllocate) {
  const Washout washout = MakeWashout(WashoutConfig{});
  const KinematicVehicle vehicle = MakeKinematicVehicle(KinematicVehicleConfig{});
  const RideModelConfig ride;
  const BumpProfile bump;
  WashoutState ws = WashoutStart(washout);
  KinematicVehicleState ks;
  RideState rs;
  double sum = 0.0;
  const long before = g_allocations.load();
  for (int k = 0; k < 2000; ++k) {
    const KinematicCue kc = KinematicVehicleStep(vehicle, ks, 0.01 * k, 0.1);
    const CornerVector road = CornerRoadHeights(ride, bump, BumpSide::kLeft, 0.016 * k);
    RideStep(ride, rs, road, road, 0.001);
    const VehicleCue rc = CueFromRide(RideMotionAt(ride, rs, road));
    sum += WashoutStep(washout, ws, k % 2 == 0 ? kc.cue : rc, k % 7 != 0).pose_AB.sum();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace teleop::cueing

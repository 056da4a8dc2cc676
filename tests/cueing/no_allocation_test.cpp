// The per-cycle functions must not allocate (DESIGN: pure math, no allocation per cycle).
// This binary replaces the global operator new with a counting one.

#include <cmath>
#include <new>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include "teleop/cueing/cue_sources.hpp"
#include "teleop/cueing/ride_cue.hpp"
#include "teleop/cueing/washout.hpp"

namespace teleop::cueing {
namespace {

TEST(NoAllocation, CueingCyclesDoNotAllocate) {
  const Washout washout = MakeWashout(WashoutConfig{});
  const KinematicVehicle vehicle = MakeKinematicVehicle(KinematicVehicleConfig{});
  const vehicle::RideModelConfig ride;
  const vehicle::BumpProfile bump;
  WashoutState ws = WashoutStart(washout);
  KinematicVehicleState ks;
  vehicle::RideState rs;
  double sum = 0.0;
  const long before = teleop::testing::AllocationCount();
  for (int k = 0; k < 2000; ++k) {
    const KinematicCue kc = KinematicVehicleStep(vehicle, ks, 0.01 * k, 0.1);
    const vehicle::CornerVector road =
        vehicle::CornerRoadHeights(ride, bump, vehicle::BumpSide::kLeft, 0.016 * k);
    vehicle::RideStep(ride, rs, road, road, 0.001);
    const VehicleCue rc = CueFromRide(vehicle::RideMotionAt(ride, rs, road));
    sum += WashoutStep(washout, ws, k % 2 == 0 ? kc.cue : rc, k % 7 != 0).pose_AB.sum();
  }
  EXPECT_EQ(teleop::testing::AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace teleop::cueing

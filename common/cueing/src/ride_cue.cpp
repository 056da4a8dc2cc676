#include "teleop/cueing/ride_cue.hpp"

namespace teleop::cueing {

VehicleCue CueFromRide(const vehicle::RideMotion& motion) noexcept {
  VehicleCue cue;
  cue.specific_force_V_mps2 = vehicle::RideSpecificForce_V(motion);
  cue.angular_rate_V_radps = vehicle::RideAngularRate_V(motion);
  return cue;
}

}  // namespace teleop::cueing

#pragma once
/// @file
/// The thesis' half-car bump (section 4.5) as a cue source: the ride model of common/vehicle
/// (vehicle/ride_model.hpp, which the simulated vehicle's IMU uses as well) turned into the
/// motion a cue source hands to the washout.

#include "teleop/cueing/vehicle_cue.hpp"
#include "teleop/vehicle/ride_model.hpp"

namespace teleop::cueing {

/// The IMU reading of a ride motion in V at constant forward speed: specific force
/// vehicle::RideSpecificForce_V and angular rate vehicle::RideAngularRate_V. Real-time safe.
[[nodiscard]] VehicleCue CueFromRide(const vehicle::RideMotion& motion) noexcept;

}  // namespace teleop::cueing

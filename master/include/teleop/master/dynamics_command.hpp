#pragma once
// `teleop-master kinematics dynamics`: the inverse dynamics on JSON Lines, SI units.

#include <iosfwd>

#include "teleop/master/json_lines.hpp"
#include "teleop/master/platform_config.hpp"

namespace teleop::master {

/// `{"pose":[6],"twist":[6],"accel":[6]}` with optional `"wrench":[6]` -> `{"forces":[6]}`
/// per line. Pose `[x,y,z,roll,pitch,yaw]` (m, rad); twist `[v; w]` of B's origin and of B
/// in A (m/s, rad/s); accel its time derivative in A (m/s^2, rad/s^2); wrench: force on the
/// platform and moment about B's origin, both in A (N, N m). Forces: the six actuator forces
/// (N), positive pushing the legs apart. A malformed line, or a singular pose, gets one
/// `{"error":"line N: ..."}`, as do forces that are not finite (a twist far past anything
/// physical).
LinesTally RunDynamicsCommand(const PlatformConfig& config, std::istream& in, std::ostream& out);

}  // namespace teleop::master

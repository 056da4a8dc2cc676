#pragma once
/// @file
/// The platform configuration's mass properties as the model of teleop::dynamics.

#include "teleop/dynamics/platform_model.hpp"
#include "teleop/master/platform_config.hpp"

namespace teleop::master {

/// The actuated hexapod, the platform body (principal inertias of Table 1 about the CoM, in
/// B), the leg bodies and standard gravity along -z of A. Not real-time: call once at setup.
[[nodiscard]] dynamics::PlatformModel MakeDynamicsModel(const PlatformConfig& config);

}  // namespace teleop::master

#pragma once
/// @file
/// From the platform configuration to the controller's and the simulated platform's own
/// configurations. Not real-time: called once at start-up.

#include "teleop/master/hw/simulated_platform.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_controller.hpp"

namespace teleop::master {

/// The controller of the configured platform. Throws SetupError when the PID gains
/// or the motion limits are unusable (the loader's ranges make that a bug, not bad input).
[[nodiscard]] PlatformControllerConfig MakeControllerConfig(const PlatformConfig& config);

/// The simulated platform of the configuration, powered up at `initial_pose`, with the
/// potentiometer imperfections as configured (or all off with `ideal_sensors`).
[[nodiscard]] hw::SimulatedPlatformConfig MakeSimulatedPlatformConfig(
    const PlatformConfig& config, const kinematics::PoseVector& initial_pose,
    bool ideal_sensors = false);

}  // namespace teleop::master

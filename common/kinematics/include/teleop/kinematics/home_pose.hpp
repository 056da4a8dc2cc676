#pragma once
/// @file
/// The home pose of a hexapod: level, centred, every leg at mid-stroke.

#include "teleop/kinematics/hexapod.hpp"

namespace teleop::kinematics {

/// The height of the level, centred pose whose legs are at mid-stroke (m). With the usual
/// symmetric layout every leg has the same horizontal span, so all six are at mid-stroke
/// exactly; otherwise it is the height that puts their mean squared length at mid-stroke.
/// NaN when the legs at mid-stroke are shorter than the joint circles are apart (no such
/// pose). Real-time safe.
[[nodiscard]] double MidStrokeHeight(const Hexapod& hexapod) noexcept;

/// The pose [0, 0, MidStrokeHeight, 0, 0, 0] (m, rad). Real-time safe.
[[nodiscard]] PoseVector MidStrokeHome(const Hexapod& hexapod) noexcept;

}  // namespace teleop::kinematics

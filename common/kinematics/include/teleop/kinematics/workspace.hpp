#pragma once
/// @file
/// Workspace analysis: the largest single-axis excursion from home that keeps every leg of
/// one or more hexapods within its limits.

#include <array>
#include <span>
#include <string_view>

#include "teleop/kinematics/hexapod.hpp"

namespace teleop::kinematics {

/// A hexapod with the name used in reports ("actuators", "potentiometers").
struct NamedHexapod {
  std::string_view name;
  const Hexapod* hexapod = nullptr;
};

/// Which limit ended an excursion.
struct ExcursionLimit {
  std::string_view hexapod_name;   ///< empty when the search bound was reached first
  int leg = -1;                    ///< 0-based leg index, -1 when the search bound was reached
  bool at_max_length = false;      ///< true: the leg reached its max length; false: its min
  /// true: a Jacobian became singular (condition number above kSingularConditionNumber, or
  /// det J changed sign from home) before any leg limit; `hexapod_name` names it, leg is -1.
  bool singular = false;
};

/// The largest excursion along one axis in one direction.
struct AxisExcursion {
  int axis = 0;          ///< 0..5 = x, y, z, roll, pitch, yaw
  int direction = 1;     ///< +1 or -1
  double excursion = 0;  ///< magnitude (m for axes 0..2, rad for 3..5), >= 0
  ExcursionLimit limit;
};

/// Search bounds: translations up to `max_translation_m`, rotations up to `max_rotation_rad`,
/// resolved to `resolution` (m or rad) by bisection.
struct WorkspaceOptions {
  double max_translation_m = 1.0;
  double max_rotation_rad = 1.5;
  double resolution = 1e-9;
};

/// For each axis (x, y, z, roll, pitch, yaw) and direction (+, -), in that order, the largest
/// excursion from `home` with every leg of every hexapod within its limits and no singular
/// pose on the way. Found by marching in 1000 steps to the search bound, then bisecting the
/// first infeasible step to `options.resolution`; a limit region thinner than one step can be
/// missed. An excursion that reaches the search bound reports it with an empty limit. An
/// analysis, not for the loop: allocates, and costs a fixed-size SVD per pose tried.
[[nodiscard]] std::array<AxisExcursion, 12> AnalyzeWorkspace(
    std::span<const NamedHexapod> hexapods, const PoseVector& home,
    const WorkspaceOptions& options = {});

}  // namespace teleop::kinematics

#pragma once
// `teleop-master kinematics ik|fk|workspace`: the kinematics core on JSON Lines, SI units.

#include <iosfwd>

#include "teleop/master/json_lines.hpp"
#include "teleop/master/platform_config.hpp"

namespace teleop::master {

/// `{"pose":[6]}` -> `{"legs":[6],"reachable":bool}` per line (actuated legs), plus, when a
/// leg is out of its range, `"limits":[{"leg":n,"length":l,"bound":"min"|"max","limit":b}]`
/// (n from 1). An unreachable pose counts as a "no" answer.
LinesTally RunInverseKinematicsCommand(const PlatformConfig& config, std::istream& in,
                                std::ostream& out);

/// `{"legs":[6]}` with optional `"guess":[6]` (default: home) and `"sensor":true` (solve on the
/// potentiometer hexapod) -> `{"pose":[6],"iterations":n,"residual":r,"converged":bool}` (no residual for invalid
/// lengths), plus
/// `"reason"` when not converged, which counts as a "no" answer.
LinesTally RunForwardKinematicsCommand(const PlatformConfig& config, std::istream& in,
                                std::ostream& out);

/// One JSON object: per axis and direction the largest excursion from home within the leg
/// limits of both hexapods, what limits it, and the Table 2 target beside it. With `table`,
/// a human-readable table instead.
void RunWorkspaceCommand(const PlatformConfig& config, bool table, std::ostream& out);

}  // namespace teleop::master

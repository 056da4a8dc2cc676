#pragma once
// The words of `teleop-master drive`'s end: the names of modes, end reasons and faults, and
// the summary it prints last (its last line "drive: exit N: WHY" for people and scripts).

#include <iosfwd>

#include "teleop/master/drive_command.hpp"

namespace teleop::master {

/// Prints the summary of a drive that ended, the exit line last, and flushes `out`.
void PrintDriveSummary(const DriveOptions& options, const DriveSummary& summary,
                       std::ostream& out);

}  // namespace teleop::master

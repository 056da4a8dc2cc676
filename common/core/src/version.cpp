#include "teleop/core/version.hpp"

namespace teleop {

// Both come from the configure step (common/core/CMakeLists.txt), on this file alone, so that a
// new revision recompiles one file.
std::string_view ProjectVersion() { return TELEOP_PROJECT_VERSION; }
std::string_view GitRevision() { return TELEOP_GIT_REVISION; }

std::string VersionLine(std::string_view program) {
  std::string line(program);
  line += ' ';
  line += ProjectVersion();
  line += " (git ";
  line += GitRevision();
  line += ')';
  return line;
}

}  // namespace teleop

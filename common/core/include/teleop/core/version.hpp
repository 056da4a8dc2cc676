#pragma once

#include <string>
#include <string_view>

namespace teleop {

// The project's version (CMake's project version) and the git revision the build tree was
// configured from ("unknown" outside a git checkout), as every binary's --version prints them:
// "teleop-master 0.1.0 (git 1a2b3c4d5e6f)".
std::string_view ProjectVersion();
std::string_view GitRevision();
std::string VersionLine(std::string_view program);

}  // namespace teleop

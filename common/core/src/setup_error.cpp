#include "teleop/core/setup_error.hpp"

#include <iostream>

namespace teleop {

SetupError::SetupError(const std::string& what) : std::runtime_error(what) {}

SetupError::SetupError(const std::filesystem::path& path, const std::string& what)
    : std::runtime_error(path.string() + ": " + what) {}

int ReportSetupError(std::string_view program, const SetupError& error) {
  std::cerr << program << ": error: " << error.what() << std::endl;
  return kExitSetupError;
}

}  // namespace teleop

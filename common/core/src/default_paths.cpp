#include "teleop/core/default_paths.hpp"

#include <cstdlib>
#include <system_error>

namespace teleop {

std::filesystem::path DefaultConfigPath(std::string_view file_name) {
  if (const char* dir = std::getenv("TELEOP_CONFIG_DIR"); dir != nullptr && *dir != '\0') {
    return std::filesystem::path{dir} / file_name;
  }
  const std::filesystem::path source_dir{TELEOP_SOURCE_CONFIG_DIR};
  std::error_code error;
  if (std::filesystem::is_directory(source_dir, error)) {
    return source_dir / file_name;
  }
  return std::filesystem::path{TELEOP_INSTALLED_CONFIG_DIR} / file_name;
}

}  // namespace teleop

#include "teleop/dds/default_profiles_path.hpp"

#include <cstdlib>
#include <system_error>

namespace teleop::dds {

std::filesystem::path DefaultProfilesPath() {
  constexpr const char* kFileName = "teleop_profiles.xml";
  if (const char* dir = std::getenv("TELEOP_DDS_DIR"); dir != nullptr && *dir != '\0') {
    return std::filesystem::path{dir} / kFileName;
  }
  const std::filesystem::path source_dir{TELEOP_SOURCE_DDS_DIR};
  std::error_code error;
  if (std::filesystem::is_directory(source_dir, error)) {
    return source_dir / kFileName;
  }
  return std::filesystem::path{TELEOP_INSTALLED_DDS_DIR} / kFileName;
}

}  // namespace teleop::dds

#include "teleop/dds/default_profiles_path.hpp"

#include "teleop/core/default_paths.hpp"

namespace teleop::dds {

std::filesystem::path DefaultProfilesPath() {
  return DefaultDeployDir("TELEOP_DDS_DIR", TELEOP_SOURCE_DDS_DIR, "dds") / "teleop_profiles.xml";
}

}  // namespace teleop::dds

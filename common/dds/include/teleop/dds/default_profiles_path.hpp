#pragma once
/// @file
/// Where a binary finds the DDS profiles file.

#include <filesystem>

namespace teleop::dds {

/// The default DDS profiles file, `teleop_profiles.xml`: the source tree's `deploy/dds/` for a
/// binary of the build tree, else the installed copy under `<sysconfdir>/teleop/dds/` (found
/// beside the executable's tree first; see teleop::DefaultDeployDir). The environment variable
/// TELEOP_DDS_DIR overrides both. Does not check that the file exists; Participant does.
[[nodiscard]] std::filesystem::path DefaultProfilesPath();

}  // namespace teleop::dds

#pragma once
/// @file
/// Where a binary finds the DDS profiles file.

#include <filesystem>

namespace teleop::dds {

/// The default DDS profiles file, `teleop_profiles.xml`: the source tree's `deploy/dds/` when
/// it exists (running from a build), else the installed copy under `<sysconfdir>/teleop/dds/`.
/// The environment variable TELEOP_DDS_DIR overrides both. Does not check that the file
/// exists; Participant does.
[[nodiscard]] std::filesystem::path DefaultProfilesPath();

}  // namespace teleop::dds

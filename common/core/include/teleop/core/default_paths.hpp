#pragma once
/// @file
/// Where a binary finds its default configuration files.

#include <filesystem>
#include <string_view>

namespace teleop {

/// The default path of a configuration file (e.g. "platform.yaml"): the source tree's
/// `deploy/config/` when it exists (running from a build), else the installed copy under
/// `<sysconfdir>/teleop/`. The environment variable TELEOP_CONFIG_DIR overrides both.
/// Does not check that the file exists; loading it does.
[[nodiscard]] std::filesystem::path DefaultConfigPath(std::string_view file_name);

}  // namespace teleop

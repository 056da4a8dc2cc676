#pragma once
/// @file
/// Where a binary finds its default configuration files.

#include <filesystem>
#include <string_view>

namespace teleop {

/// The directory of one kind of deployment file for the running binary:
/// - the value of the environment variable `env_variable`, when it is set and not empty;
/// - `source_dir` (in the source tree) when the executable lies in this project's build tree;
/// - else the installed configuration directory `<prefix>/<sysconfdir>/teleop` joined with
///   `installed_subdir`: first where it lies relative to the executable (so that a tree
///   installed with any `--prefix` or DESTDIR finds its own copy), then at the configured
///   prefix.
/// An installed binary never reads the source tree, even on the machine that built it.
/// Does not check that files exist; loading them does. Not real-time safe.
[[nodiscard]] std::filesystem::path DefaultDeployDir(const char* env_variable,
                                                     const std::filesystem::path& source_dir,
                                                     std::string_view installed_subdir);

/// The default path of a configuration file (e.g. "platform.yaml"): DefaultDeployDir() of the
/// source tree's `deploy/config/` and the installed `<sysconfdir>/teleop/`, overridden by the
/// environment variable TELEOP_CONFIG_DIR. Does not check that the file exists.
[[nodiscard]] std::filesystem::path DefaultConfigPath(std::string_view file_name);

}  // namespace teleop

#pragma once
/// @file
/// Loading the IIO potentiometers' configuration block (`potentiometers_iio`, sample in
/// deploy/config/potentiometers_iio.yaml) through teleop::ConfigMap: every key required
/// (except where master/hw/README.md says), units in the keys, hard bounds, errors naming the file,
/// line and key. Not real-time safe.

#include <filesystem>
#include <string>
#include <string_view>

#include "teleop/core/config_reader.hpp"
#include "teleop/master/hw/iio_potentiometers.hpp"

namespace teleop::master::hw {

/// Reads a `potentiometers_iio` mapping (its keys, not the enclosing file), so that the block
/// can sit in any configuration file; calls `block.Finish()`. Throws ConfigError.
[[nodiscard]] IioPotentiometersConfig ReadIioPotentiometersConfig(ConfigMap& block);

/// A file whose top level holds exactly the `potentiometers_iio` block. Throws ConfigError.
[[nodiscard]] IioPotentiometersConfig LoadIioPotentiometersConfig(
    const std::filesystem::path& path);

/// The same from text in memory; `source_name` names it in errors.
[[nodiscard]] IioPotentiometersConfig ParseIioPotentiometersConfig(std::string_view yaml_text,
                                                                   std::string source_name);

}  // namespace teleop::master::hw

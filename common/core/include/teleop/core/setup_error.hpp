#pragma once
/// @file
/// SetupError: the second error tier. Every error of a bad setup -- a configuration file, a
/// command-line value that CLI11 cannot check, a device or interface, DDS profiles, an output
/// that cannot be created before the work starts -- is a SetupError or one of its subtypes
/// (ConfigError, dds::SetupError, can::CanSetupError, the hardware's setup errors). It is
/// thrown before the loops start and caught once, in main(), which reports it with
/// ReportSetupError() and exits kExitSetupError. A bug is not a SetupError: it is a
/// TELEOP_DEMAND (teleop/core/demand.hpp).
///
/// The message says what failed and why, led by the place where one applies:
/// "FILE:LINE: KEY: WHAT" for a configuration value (ConfigError), "PATH: WHAT" for a file or
/// device, "--OPTION VALUE: WHAT" for a command-line value.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace teleop {

/// Every binary's exit status for a bad setup (docs/exit-statuses.md).
inline constexpr int kExitSetupError = 2;

class SetupError : public std::runtime_error {
 public:
  /// `what` names what failed and why ("--duration must be in (0, 3600] s").
  explicit SetupError(const std::string& what);
  /// A file or device that is missing or unusable: "PATH: WHAT".
  SetupError(const std::filesystem::path& path, const std::string& what);
};

/// main()'s one report of a setup error: writes "PROGRAM: error: WHAT" to standard error and
/// returns kExitSetupError.
[[nodiscard]] int ReportSetupError(std::string_view program, const SetupError& error);

}  // namespace teleop

#pragma once
/// @file
/// Output files and run folders are never overwritten by a restart: a name that exists gets
/// a new, timestamped one. Used by every `--log`, `--can-log`, `--summary` and `--out`.

#include <chrono>
#include <filesystem>
#include <string_view>

namespace teleop {

/// `requested` when nothing exists there; otherwise the same name with the UTC time inserted
/// before the extension ("drive.csv" -> "drive-20261218T171650Z.csv", a folder "run" ->
/// "run-20261218T171650Z"), and "-2", "-3", ... after it while that exists too. A device or a
/// FIFO (or a link to one) is `requested` itself: writing it overwrites nothing. Checks the
/// file system only (another process may still create the name before the caller does).
[[nodiscard]] std::filesystem::path FreshPath(const std::filesystem::path& requested,
                                              std::chrono::system_clock::time_point now);

/// Creates the folder `dir` and its parents for outputs, before the work starts. Throws
/// SetupError "cannot create the NOUN DIR (WHAT): REASON" (NOUN e.g. "run folder", WHAT the
/// option it came from), also when `dir` is there but is not a folder.
void CreateOutputFolder(const std::filesystem::path& dir, std::string_view noun,
                        std::string_view what);

}  // namespace teleop

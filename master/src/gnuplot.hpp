#pragma once
// Plots through Debian's gnuplot: the master writes a script beside its CSV and runs it.

#include <filesystem>
#include <string>

namespace teleop::master {

/// Runs `gnuplot` (a program name looked up on PATH, or a path) on `script` and waits for it.
/// An empty string on success, else one sentence saying what went wrong (not installed, failed).
/// Whether `gnuplot` (a program name looked up on PATH, or a path) can be run, checked before
/// a run that ends with plots starts: an empty string when it is an executable file, else one
/// sentence saying it is missing.
[[nodiscard]] std::string GnuplotMissing(const std::string& gnuplot);

[[nodiscard]] std::string RunGnuplot(const std::string& gnuplot,
                                     const std::filesystem::path& script);

}  // namespace teleop::master

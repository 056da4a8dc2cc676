#include "teleop/core/default_paths.hpp"

#include <algorithm>
#include <iterator>
#include <cstdlib>
#include <system_error>

namespace teleop {
namespace {

// The running executable's directory; empty where /proc/self/exe cannot be read.
std::filesystem::path ExecutableDir() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path{} : exe.parent_path();
}

// Whether `inner` is `outer` or lies below it (both canonical where they exist).
bool IsWithin(const std::filesystem::path& inner, const std::filesystem::path& outer) {
  std::error_code error;
  const std::filesystem::path a = std::filesystem::weakly_canonical(inner, error);
  if (error) return false;
  const std::filesystem::path b = std::filesystem::weakly_canonical(outer, error);
  if (error) return false;
  const auto [a_end, b_end] = std::mismatch(a.begin(), a.end(), b.begin(), b.end());
  return b_end == b.end() || (std::next(b_end) == b.end() && b_end->empty());
}

}  // namespace

std::filesystem::path DefaultDeployDir(const char* env_variable,
                                       const std::filesystem::path& source_dir,
                                       std::string_view installed_subdir) {
  if (const char* dir = std::getenv(env_variable); dir != nullptr && *dir != '\0') {
    return std::filesystem::path{dir};
  }
  std::error_code error;
  const std::filesystem::path exe_dir = ExecutableDir();
  if (!exe_dir.empty() && IsWithin(exe_dir, TELEOP_BUILD_DIR) &&
      std::filesystem::is_directory(source_dir, error)) {
    return source_dir;
  }
  // TELEOP_BIN_TO_CONFIG_DIR: <sysconfdir>/teleop relative to <bindir>, "" when either is
  // configured as an absolute path (then only the configured place holds the files).
  const std::filesystem::path bin_to_config{TELEOP_BIN_TO_CONFIG_DIR};
  if (!exe_dir.empty() && !bin_to_config.empty()) {
    const std::filesystem::path beside = (exe_dir / bin_to_config / installed_subdir).lexically_normal();
    if (std::filesystem::is_directory(beside, error)) return beside;
  }
  return (std::filesystem::path{TELEOP_INSTALLED_CONFIG_DIR} / installed_subdir).lexically_normal();
}

std::filesystem::path DefaultConfigPath(std::string_view file_name) {
  return DefaultDeployDir("TELEOP_CONFIG_DIR", TELEOP_SOURCE_CONFIG_DIR, "") / file_name;
}

}  // namespace teleop

#include "teleop/core/fresh_path.hpp"

#include <ctime>
#include <string>
#include <system_error>

#include "teleop/core/setup_error.hpp"

namespace teleop {

std::filesystem::path FreshPath(const std::filesystem::path& requested,
                                std::chrono::system_clock::time_point now) {
  std::error_code error;
  if (!std::filesystem::exists(std::filesystem::symlink_status(requested, error))) {
    return requested;
  }
  // A device or a FIFO (/dev/null, a named pipe, /dev/stdout) is written as it is: writing
  // it overwrites no earlier run.
  const std::filesystem::file_status target = std::filesystem::status(requested, error);
  if (std::filesystem::is_character_file(target) || std::filesystem::is_block_file(target) ||
      std::filesystem::is_fifo(target)) {
    return requested;
  }
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  // A trailing separator ("runs/") names the folder itself.
  const std::filesystem::path plain =
      requested.has_filename() ? requested : requested.parent_path();
  const bool is_folder = std::filesystem::is_directory(plain, error);
  const std::string stem = is_folder ? plain.filename().string() : plain.stem().string();
  const std::string extension = is_folder ? std::string{} : plain.extension().string();
  for (int n = 1;; ++n) {
    std::string name = stem + "-" + stamp;
    if (n > 1) name += "-" + std::to_string(n);
    const std::filesystem::path candidate = plain.parent_path() / (name + extension);
    if (!std::filesystem::exists(std::filesystem::symlink_status(candidate, error))) {
      return candidate;
    }
  }
}

void CreateOutputFolder(const std::filesystem::path& dir, std::string_view noun,
                        std::string_view what) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir, error)) {
    throw SetupError("cannot create the " + std::string{noun} + " " + dir.string() + " (" +
                     std::string{what} +
                     "): " + (error ? error.message() : std::string{"not a directory"}));
  }
}

}  // namespace teleop

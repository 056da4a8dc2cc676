#include "gnuplot.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string_view>

extern char** environ;

namespace teleop::master {

std::string GnuplotMissing(const std::string& gnuplot) {
  const auto executable = [](const std::filesystem::path& path) {
    std::error_code error;
    return std::filesystem::is_regular_file(path, error) && ::access(path.c_str(), X_OK) == 0;
  };
  const std::string not_found =
      "\"" + gnuplot + "\" was not found (install the Debian package gnuplot-nox)";
  if (gnuplot.empty()) {
    return "no gnuplot program given";
  }
  if (gnuplot.find('/') != std::string::npos) {
    return executable(gnuplot) ? std::string{} : not_found;
  }
  // As posix_spawnp looks it up: each directory of PATH in turn.
  const char* path_variable = std::getenv("PATH");
  std::string_view path = path_variable != nullptr ? path_variable : "/usr/bin:/bin";
  while (true) {
    const std::size_t colon = path.find(':');
    const std::string_view directory = path.substr(0, colon);
    if (executable(std::filesystem::path{directory.empty() ? "." : directory} / gnuplot)) {
      return {};
    }
    if (colon == std::string_view::npos) {
      return not_found;
    }
    path.remove_prefix(colon + 1);
  }
}

std::string RunGnuplot(const std::string& gnuplot, const std::filesystem::path& script) {
  const std::string script_path = script.string();
  std::string program = gnuplot;
  std::string argument = script_path;
  std::array<char*, 3> argv{program.data(), argument.data(), nullptr};
  // gnuplot gets the default signal mask: the drive blocks SIGINT and SIGTERM for its
  // TerminationSignalWatch, and a blocked mask would outlive the exec.
  posix_spawnattr_t attributes;
  ::posix_spawnattr_init(&attributes);
  sigset_t none;
  sigemptyset(&none);
  ::posix_spawnattr_setsigmask(&attributes, &none);
  ::posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  const int spawn_error =
      ::posix_spawnp(&pid, gnuplot.c_str(), nullptr, &attributes, argv.data(), environ);
  ::posix_spawnattr_destroy(&attributes);
  if (spawn_error == ENOENT) {
    return "\"" + gnuplot + "\" was not found (install the Debian package gnuplot-nox)";
  }
  if (spawn_error != 0) {
    return "cannot run \"" + gnuplot + "\": " + std::strerror(spawn_error);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      return std::string{"waiting for gnuplot failed: "} + std::strerror(errno);
    }
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return "\"" + gnuplot + "\" failed on " + script_path;
  }
  return {};
}

}  // namespace teleop::master

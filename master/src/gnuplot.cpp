#include "gnuplot.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <array>
#include <cerrno>
#include <cstring>

extern char** environ;

namespace teleop::master {

std::string RunGnuplot(const std::string& gnuplot, const std::filesystem::path& script) {
  const std::string script_path = script.string();
  std::string program = gnuplot;
  std::string argument = script_path;
  std::array<char*, 3> argv{program.data(), argument.data(), nullptr};
  pid_t pid = 0;
  const int spawn_error =
      ::posix_spawnp(&pid, gnuplot.c_str(), nullptr, nullptr, argv.data(), environ);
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

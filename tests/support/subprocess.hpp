#pragma once
// A child process for tests, the one way tests start one: spawned with posix_spawnp, stdin
// from a file or /dev/null, stdout and stderr captured through pipes, waited for, stopped or
// killed with bounded timeouts. Killed (SIGKILL) on destruction, so that nothing lingers. The
// child inherits the test's other descriptors, among them its DDS domain reservations
// (dds_domain.hpp).

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "teleop/core/unique_fd.hpp"

extern char** environ;

namespace teleop::test {

class Subprocess {
 public:
  /// Starts `argv` (argv[0] looked up in PATH) with `stdin_file` as its standard input;
  /// throws std::runtime_error if it cannot.
  explicit Subprocess(std::vector<std::string> argv,
                      const std::filesystem::path& stdin_file = "/dev/null") {
    // Close-on-exec: the child gets only the ends dup2 gives it, as its stdout and stderr.
    std::array<int, 2> out_pipe{-1, -1};
    std::array<int, 2> err_pipe{-1, -1};
    if (pipe2(out_pipe.data(), O_CLOEXEC) != 0) throw std::runtime_error{"pipe failed"};
    UniqueFd out_read{out_pipe[0]};
    UniqueFd out_write{out_pipe[1]};
    if (pipe2(err_pipe.data(), O_CLOEXEC) != 0) throw std::runtime_error{"pipe failed"};
    UniqueFd err_read{err_pipe[0]};
    UniqueFd err_write{err_pipe[1]};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, stdin_file.c_str(), O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, out_write.get(), STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, err_write.get(), STDERR_FILENO);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    const int rc = posix_spawnp(&pid_, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    // The child holds the only writers now: its exit ends both pipes.
    out_write.Reset();
    err_write.Reset();
    out_fd_ = std::move(out_read);
    err_fd_ = std::move(err_read);
    if (rc != 0) {
      throw std::runtime_error{"cannot spawn " + argv[0]};
    }
  }
  ~Subprocess() {
    if (!exited_) {
      Kill();
    }
  }
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  [[nodiscard]] pid_t Pid() const { return pid_; }

  /// SIGKILL, then reap.
  void Kill() {
    if (exited_) return;
    ::kill(pid_, SIGKILL);
    Wait(std::chrono::seconds{10});
  }

  /// SIGTERM, a wait of up to `grace` for the child to end by itself, then SIGKILL. Its exit
  /// code (or 128 + signal).
  int Stop(std::chrono::milliseconds grace) {
    if (!exited_) ::kill(pid_, SIGTERM);
    if (const std::optional<int> code = Wait(grace)) return *code;
    Kill();
    return code_;
  }

  /// Waits up to `timeout` for the child to exit; returns its exit code (or 128 + signal), or
  /// nullopt if it is still running. Drains its output meanwhile.
  std::optional<int> Wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!exited_) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exited_ = true;
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      Drain(std::chrono::milliseconds{10});
    }
    Drain(std::chrono::milliseconds{0});
    return code_;
  }

  /// Reads what the child wrote, for up to `timeout` (returns early when something came).
  void Drain(std::chrono::milliseconds timeout) {
    pollfd fds[2] = {{out_fd_.get(), POLLIN, 0}, {err_fd_.get(), POLLIN, 0}};
    if (poll(fds, 2, static_cast<int>(timeout.count())) <= 0) return;
    char buffer[4096];
    for (int i = 0; i < 2; ++i) {
      if ((fds[i].revents & (POLLIN | POLLHUP)) == 0) continue;
      const ssize_t n = read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) (i == 0 ? out_ : err_).append(buffer, static_cast<std::size_t>(n));
    }
  }

  /// Waits until stdout contains `text`, up to `timeout`.
  bool WaitForOutput(const std::string& text, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (out_.find(text) == std::string::npos) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      Drain(std::chrono::milliseconds{20});
    }
    return true;
  }

  [[nodiscard]] const std::string& Out() const { return out_; }
  [[nodiscard]] const std::string& Err() const { return err_; }

 private:
  pid_t pid_ = -1;
  UniqueFd out_fd_;
  UniqueFd err_fd_;
  bool exited_ = false;
  int code_ = -1;
  std::string out_;
  std::string err_;
};

/// Polls `condition` until it holds or `timeout` passes.
template <class Condition>
bool WaitFor(Condition condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    usleep(2000);
  }
  return true;
}

}  // namespace teleop::test

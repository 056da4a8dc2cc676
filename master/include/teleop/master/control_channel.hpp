#pragma once
// The local control channel of a running `teleop-master drive`: the operator, or a second
// person at a terminal of the simulator PC, homes, engages or parks the platform or asks its
// state (`teleop-master home|engage|park|status`), engages or releases the master's emergency
// stop or asks for a reset (`teleop-master estop engage|release|status`, `teleop-master reset`).
//
// A Unix datagram socket at a path (default: $XDG_RUNTIME_DIR/teleop/master.sock, else
// /run/teleop/master.sock): the drive binds it with mode 0660, so only its user and group can
// send to it, and also checks each sender's credentials (SCM_CREDENTIALS). One datagram per
// command ("estop engage", "estop release", "estop status", "reset"); one answer per command,
// "ok TEXT" or "error TEXT". The command text's parser and the answer's format are pure; the
// socket is a thin layer over them.

#include <atomic>
#include <chrono>
#include <expected>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <thread>

#include "teleop/core/unique_fd.hpp"

namespace teleop::master {

enum class ControlCommand : std::uint8_t {
  kEstopEngage,
  kEstopRelease,
  kEstopStatus,
  kReset,
  kHome,    ///< home the platform and park it at home
  kEngage,  ///< engage (homing first when not homed)
  kPark,    ///< park at home
  kStatus,  ///< the platform's state
};

/// "estop engage", ... as sent on the socket.
[[nodiscard]] const char* ToString(ControlCommand command) noexcept;
/// Parses one command's text (words separated by spaces; a trailing newline is allowed).
/// The error names what is wrong and what is understood.
[[nodiscard]] std::expected<ControlCommand, std::string> ParseControlCommand(std::string_view text);

/// The answer to one command: "ok TEXT" or "error TEXT".
[[nodiscard]] std::string FormatControlReply(const std::expected<std::string, std::string>& result);
/// Back from the answer's text: the TEXT of "ok TEXT", or the error's TEXT; a malformed answer
/// is an error saying so.
[[nodiscard]] std::expected<std::string, std::string> ParseControlReply(std::string_view text);

/// $XDG_RUNTIME_DIR/teleop/master.sock when XDG_RUNTIME_DIR is set, else
/// /run/teleop/master.sock.
[[nodiscard]] std::filesystem::path DefaultControlSocketPath();

/// The drive's side: a bound socket and a thread answering each command with `handle`.
/// Move-less; unlinks its path when destroyed.
class ControlServer {
 public:
  using Handler = std::function<std::expected<std::string, std::string>(ControlCommand)>;
  /// Binds `path` (creating its folder with mode 0770 if missing). A stale socket file (no one
  /// listening) is replaced; one another drive listens on is a SetupError, as is a path
  /// that cannot be bound.
  ControlServer(std::filesystem::path path, Handler handle);
  ~ControlServer();
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] std::uint64_t answered() const noexcept { return answered_.load(); }
  [[nodiscard]] std::uint64_t refused() const noexcept { return refused_.load(); }

 private:
  void Run();

  std::filesystem::path path_;
  Handler handle_;
  UniqueFd fd_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> answered_{0};
  std::atomic<std::uint64_t> refused_{0};
  std::thread thread_;
};

/// The terminal's side: sends `command` to the drive at `path` and waits up to `timeout` for
/// its answer. The error says when no drive is listening there.
[[nodiscard]] std::expected<std::string, std::string> SendControlCommand(
    const std::filesystem::path& path, ControlCommand command,
    std::chrono::milliseconds timeout = std::chrono::milliseconds{2000});

}  // namespace teleop::master

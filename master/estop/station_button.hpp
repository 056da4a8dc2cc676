#pragma once
// The mapped buttons of an e-stop station on one evdev node: an engage and/or a release code
// (a mushroom button on a USB keyboard encoder, a joystick button), read without blocking from
// the station's loop.
// A press (value 1) is the action; a device that is missing, unplugged or fails to read is
// "lost", which the station treats as an engaged stop (fail-safe, as a broken wire of a wired
// e-stop chain stops the machine). A lost device is reopened at most every 0.5 s.

#include <cstdint>
#include <expected>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "teleop/core/unique_fd.hpp"

namespace teleop::master::estop {

struct ButtonSpec {
  std::filesystem::path path;  ///< the evdev node, best a stable /dev/input/by-id link
  std::uint16_t code = 0;      ///< KEY_* / BTN_* of linux/input-event-codes.h
};

/// "PATH:CODE" (the code in decimal, 0..767) -> the spec, or what is wrong with it.
[[nodiscard]] std::expected<ButtonSpec, std::string> ParseButtonSpec(std::string_view text);

/// What one Poll saw.
struct ButtonEvents {
  bool engage_pressed = false;   ///< the engage code was pressed since the last Poll
  bool release_pressed = false;  ///< the release code was pressed since the last Poll
  bool lost_now = false;   ///< the device went missing at this Poll (or was never there)
  bool back_now = false;   ///< the device was (re)opened at this Poll
};

/// The node of the station's buttons (one descriptor per node: evdev gives every reader every
/// event, a FIFO standing in for it would split them). Move-less; closes its descriptor on
/// destruction.
class StationButton {
 public:
  /// `path` and the codes of the buttons on it (either may be absent, not both).
  StationButton(std::filesystem::path path, std::optional<std::uint16_t> engage_code,
                std::optional<std::uint16_t> release_code);
  StationButton(const StationButton&) = delete;
  StationButton& operator=(const StationButton&) = delete;

  /// Reads what the node delivered; `now_s` monotonic seconds, for the reopen interval.
  ButtonEvents Poll(double now_s) noexcept;
  [[nodiscard]] bool open() const noexcept { return fd_.valid(); }
  [[nodiscard]] int fd() const noexcept { return fd_.get(); }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  void Lose() noexcept;

  std::filesystem::path path_;
  std::optional<std::uint16_t> engage_code_;
  std::optional<std::uint16_t> release_code_;
  UniqueFd fd_;
  bool announced_lost_ = false;
  double last_attempt_s_ = -1e9;
  std::string pending_;  // bytes of an incomplete record (a pipe may split one)
};

}  // namespace teleop::master::estop

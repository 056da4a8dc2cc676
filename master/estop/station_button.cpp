#include "station_button.hpp"

#include <fcntl.h>
#include <linux/input.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>

namespace teleop::master::estop {

std::expected<ButtonSpec, std::string> ParseButtonSpec(std::string_view text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0 || colon + 1 == text.size()) {
    return std::unexpected{"\"" + std::string{text} + "\": give PATH:CODE, e.g. "
                           "/dev/input/by-id/usb-button-event-kbd:28"};
  }
  const std::string_view number = text.substr(colon + 1);
  unsigned value = 0;
  const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), value);
  if (error != std::errc{} || end != number.data() + number.size() || value > KEY_MAX) {
    return std::unexpected{"\"" + std::string{number} + "\" is not a key code 0.." +
                           std::to_string(KEY_MAX)};
  }
  return ButtonSpec{std::filesystem::path{text.substr(0, colon)},
                    static_cast<std::uint16_t>(value)};
}

StationButton::StationButton(std::filesystem::path path, std::optional<std::uint16_t> engage_code,
                             std::optional<std::uint16_t> release_code)
    : path_{std::move(path)}, engage_code_{engage_code}, release_code_{release_code} {}

void StationButton::Lose() noexcept {
  fd_.Reset();
  pending_.clear();
}

ButtonEvents StationButton::Poll(double now_s) noexcept {
  ButtonEvents events;
  constexpr double kReopenInterval_s = 0.5;
  if (!fd_.valid() && now_s - last_attempt_s_ >= kReopenInterval_s) {
    last_attempt_s_ = now_s;
    fd_ = UniqueFd{::open(path_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
    if (fd_.valid()) {
      events.back_now = announced_lost_;
      announced_lost_ = false;
    }
  }
  if (!fd_.valid()) {
    events.lost_now = !announced_lost_;
    announced_lost_ = true;
    return events;
  }
  std::array<char, 64 * sizeof(input_event)> buffer{};
  for (int reads = 0; reads < 8; ++reads) {
    const ssize_t n = ::read(fd_.get(), buffer.data(), buffer.size());
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) break;
    if (n <= 0) {
      // ENODEV (unplugged), EIO, or end of file (a pipe's writer gone): lost.
      Lose();
      events.lost_now = !announced_lost_;
      announced_lost_ = true;
      events.back_now = false;
      return events;
    }
    try {
      pending_.append(buffer.data(), static_cast<std::size_t>(n));
    } catch (...) {
      pending_.clear();
    }
    std::size_t used = 0;
    while (pending_.size() - used >= sizeof(input_event)) {
      input_event event{};
      std::memcpy(&event, pending_.data() + used, sizeof event);
      used += sizeof event;
      if (event.type != EV_KEY || event.value != 1) continue;
      if (engage_code_ && event.code == *engage_code_) events.engage_pressed = true;
      if (release_code_ && event.code == *release_code_) events.release_pressed = true;
    }
    pending_.erase(0, used);
  }
  return events;
}

}  // namespace teleop::master::estop

#include "teleop/master/hw/operator_input.hpp"

#include <fcntl.h>
#include <linux/input.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <optional>
#include <string>
#include <system_error>
#include <utility>

#include "teleop/core/demand.hpp"
#include "teleop/core/unique_fd.hpp"
#include "teleop/master/hw/operator_input_mapper.hpp"

namespace teleop::master::hw {

std::string_view ToString(InputFault fault) noexcept {
  switch (fault) {
    case InputFault::kDeviceLost:
      return "device lost";
    case InputFault::kInvalidValue:
      return "invalid value";
  }
  return "unknown input fault";
}

namespace {

UniqueFd OpenEventNode(const char* path) noexcept {
  return UniqueFd{::open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
}

// The node under `directory` whose device reports `name`; none with errno = ENODEV when no
// node does.
UniqueFd OpenByName(const std::filesystem::path& directory, const std::string& name) noexcept {
  std::error_code error;
  std::filesystem::directory_iterator it{directory, error};
  if (error) {
    errno = error.value();
    return UniqueFd{};
  }
  try {
    for (const auto& entry : it) {
      if (!entry.path().filename().string().starts_with("event")) continue;
      UniqueFd fd{OpenEventNode(entry.path().c_str())};
      if (!fd.valid()) continue;
      std::array<char, 256> reported{};
      if (::ioctl(fd.get(), EVIOCGNAME(reported.size() - 1), reported.data()) < 0) continue;
      if (name == reported.data()) {
        return fd;
      }
    }
  } catch (...) {
    // A directory entry that vanished mid-scan (an unplug) or an allocation failure: not
    // found this time; the next attempt scans again.
  }
  errno = ENODEV;
  return UniqueFd{};
}

constexpr std::size_t kReadBatch = 64;
// Bounds the work of one Poll against a device that floods events.
constexpr int kMaxReadsPerPoll = 8;

struct Device {
  InputDeviceConfig config;
  UniqueFd fd;
  InputDeviceStatus status;
  double last_attempt_s = 0.0;
  // Bytes of an incomplete record (possible on a pipe; an evdev node returns whole ones).
  std::array<std::byte, kReadBatch * sizeof(input_event)> buffer{};
  std::size_t buffered = 0;
};

// What the device behind `fd` reports for the mapped axes on it; `first_errno` is the errno
// of the first EVIOCGABS that failed (0 if none did).
AxisReports ReadAxisReports(const OperatorInputMapper& mapper, std::size_t index, int fd,
                            int& first_errno) noexcept {
  AxisReports reports{};
  first_errno = 0;
  for (std::size_t i = 0; i < kMappedAxisCount; ++i) {
    const std::optional<std::uint16_t> code =
        mapper.AxisCodeOn(index, static_cast<MappedAxis>(i));
    if (!code) continue;
    input_absinfo info{};
    if (::ioctl(fd, EVIOCGABS(*code), &info) == 0) {
      reports[i] = info;
    } else if (first_errno == 0) {
      first_errno = errno;
    }
  }
  return reports;
}

}  // namespace

// Reads the devices and hands their events to the mapper; owns the descriptors.
struct EvdevOperatorInput::Impl {
  OperatorInputConfig config;
  OperatorInputMapper mapper;
  std::vector<Device> devices;

  explicit Impl(OperatorInputConfig c) : config{std::move(c)}, mapper{config} {
    devices.reserve(config.devices.size());
    for (const InputDeviceConfig& d : config.devices) {
      devices.push_back(Device{d, {}, {}, 0.0, {}, 0});
    }
  }

  void TryOpen(std::size_t index, double now_s) noexcept {
    Device& device = devices[index];
    device.last_attempt_s = now_s;
    ++device.status.open_attempts;
    UniqueFd fd = device.config.path.empty()
                      ? OpenByName(config.search_directory, device.config.name)
                      : OpenEventNode(device.config.path.c_str());
    if (!fd.valid()) {
      device.status.last_errno = errno;
      return;
    }
    int ioctl_errno = 0;
    const AxisReports reports = ReadAxisReports(mapper, index, fd.get(), ioctl_errno);
    switch (mapper.DeviceOpened(index, reports)) {
      case OpenVerdict::kUsable:
        break;
      case OpenVerdict::kRangeNotReported:
        device.status.last_errno = ioctl_errno != 0 ? ioctl_errno : ENOTTY;
        return;
      case OpenVerdict::kRangeEmpty:
        device.status.last_errno = ERANGE;  // a device reporting an empty range cannot be mapped
        return;
    }
    device.fd = std::move(fd);
    device.buffered = 0;
    device.status.open = true;
  }

  void MarkLost(std::size_t index, int error) noexcept {
    Device& device = devices[index];
    device.fd.Reset();
    device.status.open = false;
    device.status.last_errno = error;
    ++device.status.times_lost;
    mapper.DeviceLost(index);
  }

  void Handle(std::size_t index, const input_event& event) noexcept {
    Device& device = devices[index];
    ++device.status.events_read;
    switch (mapper.Handle(index, event)) {
      case EventEffect::kNone:
        break;
      case EventEffect::kDropped:
        ++device.status.events_dropped;
        break;
      case EventEffect::kResyncAxes: {
        int ignored = 0;
        mapper.Resync(index, ReadAxisReports(mapper, index, device.fd.get(), ignored));
        break;
      }
    }
  }

  void ReadDevice(std::size_t index) noexcept {
    Device& device = devices[index];
    for (int reads = 0; reads < kMaxReadsPerPoll; ++reads) {
      const ssize_t n = ::read(device.fd.get(), device.buffer.data() + device.buffered,
                               device.buffer.size() - device.buffered);
      if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) return;
        // ENODEV (unplugged), EIO, or anything else: the device cannot be trusted any more.
        MarkLost(index, errno);
        return;
      }
      if (n == 0) {
        // End of file: the writer of a pipe went away. An evdev node never does this.
        MarkLost(index, 0);
        return;
      }
      device.buffered += static_cast<std::size_t>(n);
      const std::size_t whole = device.buffered / sizeof(input_event);
      for (std::size_t i = 0; i < whole; ++i) {
        input_event event{};
        std::memcpy(&event, device.buffer.data() + i * sizeof(input_event), sizeof event);
        Handle(index, event);
      }
      const std::size_t used = whole * sizeof(input_event);
      const std::size_t rest = device.buffered - used;
      std::memmove(device.buffer.data(), device.buffer.data() + used, rest);
      device.buffered = rest;
    }
  }

  InputResult Poll(double now_s) noexcept {
    bool all_open = true;
    for (std::size_t i = 0; i < devices.size(); ++i) {
      Device& device = devices[i];
      if (!device.status.open && now_s - device.last_attempt_s >= config.reopen_interval_s) {
        TryOpen(i, now_s);
      }
      if (device.status.open) ReadDevice(i);
      all_open = all_open && device.status.open;
    }
    if (!all_open) return std::unexpected{InputFault::kDeviceLost};
    return mapper.Controls();
  }
};

EvdevOperatorInput::EvdevOperatorInput(OperatorInputConfig config, double now_s)
    : impl_{std::make_unique<Impl>(std::move(config))} {
  for (std::size_t i = 0; i < impl_->devices.size(); ++i) {
    impl_->TryOpen(i, now_s);
  }
}

EvdevOperatorInput::~EvdevOperatorInput() = default;
EvdevOperatorInput::EvdevOperatorInput(EvdevOperatorInput&&) noexcept = default;
EvdevOperatorInput& EvdevOperatorInput::operator=(EvdevOperatorInput&&) noexcept = default;

InputResult EvdevOperatorInput::Poll(double now_s) noexcept {
  TELEOP_DEMAND(impl_ != nullptr, "Poll on a moved-from EvdevOperatorInput");
  return impl_->Poll(now_s);
}

InputDeviceStatus EvdevOperatorInput::DeviceStatus(std::size_t index) const noexcept {
  TELEOP_DEMAND(impl_ != nullptr && index < impl_->devices.size(), "no such device");
  return impl_->devices[index].status;
}

std::string EvdevOperatorInput::Describe() const {
  TELEOP_DEMAND(impl_ != nullptr, "Describe on a moved-from EvdevOperatorInput");
  std::string text;
  for (const Device& device : impl_->devices) {
    if (!text.empty()) text += "; ";
    text += device.config.path.empty() ? "\"" + device.config.name + "\"" : device.config.path.string();
    text += ": ";
    if (device.status.open) {
      text += "open";
    } else if (device.status.last_errno == 0 && device.status.times_lost > 0) {
      text += "lost (end of file)";
    } else {
      text += std::strerror(device.status.last_errno);
    }
    text += " (lost " + std::to_string(device.status.times_lost) + " times)";
  }
  return text;
}

}  // namespace teleop::master::hw

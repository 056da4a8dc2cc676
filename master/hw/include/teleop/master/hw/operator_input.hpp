#pragma once
/// @file
/// The operator's wheel, pedals and buttons: the OperatorInput interface that the
/// 100 Hz driver-controls loop polls, and its Linux evdev implementation. A scripted driver
/// (scripted_driver.hpp) implements the same interface for demos and tests.
///
/// Frames and signs: the steering angle is the commanded road-wheel angle (rad), positive
/// left, as in messages::DriverControls; throttle and brake are pedal fractions in [0, 1].

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "teleop/master/hw/operator_input_config.hpp"
#include "teleop/messages/driver_controls.hpp"

namespace teleop::master::hw {

/// Why an input has no valid controls right now (error tier 3: a run-time fault, a value).
enum class InputFault : std::uint8_t {
  /// A device was unplugged, failed to read, or could not be (re)opened. The controls are
  /// not valid until it is back; the caller must treat this like a lost link (stop).
  kDeviceLost,
  /// The input produced a value outside the DriverControls ranges (or NaN): a broken input,
  /// treated like a lost one (reported by DriverControlsGenerator, never by Poll).
  kInvalidValue,
};

/// "device lost", "invalid value", for logs (off the loop thread).
[[nodiscard]] std::string_view ToString(InputFault fault) noexcept;

/// The controls the operator is giving, or why there are none. `header` is left zero: the
/// DriverControlsGenerator stamps sequence number, source time and key.
using InputResult = std::expected<messages::DriverControls, InputFault>;

/// A source of driver controls. Implementations are polled from one thread.
class OperatorInput {
 public:
  virtual ~OperatorInput() = default;

  /// Reads whatever the devices have delivered since the last call and returns the current
  /// controls. `now_s` is monotonic time (s, arbitrary epoch, non-decreasing between calls),
  /// used for bounded-rate reopening and for scripts. Never blocks; never throws.
  [[nodiscard]] virtual InputResult Poll(double now_s) noexcept = 0;

 protected:
  OperatorInput() = default;
  OperatorInput(const OperatorInput&) = default;
  OperatorInput& operator=(const OperatorInput&) = default;
  OperatorInput(OperatorInput&&) = default;
  OperatorInput& operator=(OperatorInput&&) = default;
};

/// How one device is doing, for logs and health (off the loop thread).
struct InputDeviceStatus {
  bool open = false;
  /// errno of the last failure (open, ioctl or read; 0 for end of file), 0 if none yet.
  int last_errno = 0;
  std::uint64_t times_lost = 0;    ///< transitions from open to lost
  std::uint64_t open_attempts = 0;
  std::uint64_t events_read = 0;
  std::uint64_t events_dropped = 0;  ///< SYN_DROPPED: the kernel's buffer overflowed
};

/// Wheel and pedals through Linux evdev (linux/input.h): non-blocking reads of
/// `struct input_event` from one or more devices, mapped by OperatorInputMapper (frames,
/// SYN_DROPPED, dead-man, e-stop latch and gears: operator_input_mapper.hpp).
///
/// Behaviour of the devices:
/// - A read error (ENODEV, EIO, any other than EAGAIN/EINTR) or end of file marks that
///   device lost; Poll then returns InputFault::kDeviceLost (never throws, never crashes)
///   and tries to reopen it at most once per `reopen_interval_s`.
/// - At every (re)open, and after dropped events, the axes are read from the device
///   (EVIOCGABS); a device that cannot report a range the mapping leaves to it counts as not
///   opened.
/// - A device that does not exist at construction is simply lost from the start (choice:
///   the simulator may be started before the wheel is plugged in, and it is the same state
///   as an unplugged wheel), so construction never fails on devices.
///
/// Real-time: Poll does not allocate except when reopening a device found by name (the
/// directory scan), which happens at most once per `reopen_interval_s`. Move-only; closes
/// its file descriptors (opened close-on-exec) on destruction.
class EvdevOperatorInput final : public OperatorInput {
 public:
  /// Tries to open every device once, at `now_s`. The config must have passed
  /// ParseOperatorInputConfig's validation (device indices in range).
  EvdevOperatorInput(OperatorInputConfig config, double now_s);
  ~EvdevOperatorInput() override;
  EvdevOperatorInput(EvdevOperatorInput&&) noexcept;
  EvdevOperatorInput& operator=(EvdevOperatorInput&&) noexcept;
  EvdevOperatorInput(const EvdevOperatorInput&) = delete;
  EvdevOperatorInput& operator=(const EvdevOperatorInput&) = delete;

  [[nodiscard]] InputResult Poll(double now_s) noexcept override;

  /// The status of device `index` (into config.devices).
  [[nodiscard]] InputDeviceStatus DeviceStatus(std::size_t index) const noexcept;
  /// "/dev/input/event3: No such device (lost 2 times)" per device, for logs.
  [[nodiscard]] std::string Describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace teleop::master::hw

#pragma once
/// @file
/// OperatorInputMapper: the evdev events of the operator's devices in, driver controls out.
/// Pure: no I/O, no clock. EvdevOperatorInput (operator_input.hpp) reads the devices and
/// hands over their events and, when it (re)opens a device or after dropped events, what the
/// device reports for its axes (EVIOCGABS); tests give arrays of `input_event`.
///
/// Rules:
/// - Axis and button changes take effect at the SYN_REPORT that ends their frame; an
///   emergency-stop press latches at once, even inside a frame that is being discarded.
/// - After SYN_DROPPED the events of that device are discarded up to and including the next
///   SYN_REPORT; that SYN_REPORT asks for the axes to be re-read (EventEffect::kResyncAxes),
///   and the dead-man and the reset button count as released (their release may be lost).
/// - The dead-man (`enable`) and the reset button count as released after every (re)open and
///   loss of their device, so a replugged wheel needs a fresh press; an autorepeat (value 2)
///   keeps a held button held but never holds a released one.
/// - The emergency stop stays latched until the clear button is pressed while the stop button
///   is not held, across device loss and reopening.
/// - Gear buttons act on a press (value 1) at the end of its frame: up and down step through
///   park, reverse, neutral, drive and stop at the ends; the others select their gear.
/// - Raw axis values outside the range are clamped; key values other than 0 (release),
///   1 (press) and 2 (autorepeat), other event types and codes the mapping does not name are
///   ignored. Controls() is always within the DriverControls ranges.
///
/// Real-time: every member but the constructor is noexcept and allocation-free.

#include <linux/input.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "teleop/master/hw/operator_input_config.hpp"
#include "teleop/messages/driver_controls.hpp"

namespace teleop::master::hw {

/// The mapped axes, as indices into AxisReports.
enum class MappedAxis : std::uint8_t { kSteering, kThrottle, kBrake };
inline constexpr std::size_t kMappedAxisCount = 3;

/// What a device reported for each mapped axis (EVIOCGABS: range and position), indexed by
/// MappedAxis; nullopt where it reported nothing (or the axis is on another device).
using AxisReports = std::array<std::optional<input_absinfo>, kMappedAxisCount>;

/// What one event asks of the reader of the device.
enum class EventEffect : std::uint8_t {
  kNone,
  /// SYN_DROPPED: the kernel's buffer overflowed; events are discarded until SYN_REPORT.
  kDropped,
  /// The SYN_REPORT after dropped events: read the device's axes and call Resync.
  kResyncAxes,
};

/// Whether a device's axis reports at (re)open let it be used.
enum class OpenVerdict : std::uint8_t {
  kUsable,
  /// An axis whose range the mapping leaves to the device got no report.
  kRangeNotReported,
  /// An axis whose range the mapping leaves to the device reported minimum >= maximum.
  kRangeEmpty,
};

class OperatorInputMapper {
 public:
  /// `config` as ParseOperatorInputConfig validated it. Device indices out of range are a
  /// bug (TELEOP_DEMAND). All devices start lost: the controls rest released and centred, in
  /// park, not enabled, the stop not latched.
  explicit OperatorInputMapper(const OperatorInputConfig& config);

  [[nodiscard]] std::size_t device_count() const noexcept { return device_count_; }
  /// The ABS_* code of `axis` when it is on `device`, which the reader then reports.
  [[nodiscard]] std::optional<std::uint16_t> AxisCodeOn(std::size_t device,
                                                        MappedAxis axis) const noexcept;

  /// `device` was (re)opened and reported `reports`. Unless kUsable, nothing changes and the
  /// device stays lost. Otherwise its axes take the reported ranges (where the mapping gives
  /// none) and positions (resting where none was reported), and its buttons count as
  /// released.
  [[nodiscard]] OpenVerdict DeviceOpened(std::size_t device, const AxisReports& reports) noexcept;
  /// `device` was lost: its frame in progress is forgotten and its buttons count as released.
  void DeviceLost(std::size_t device) noexcept;
  /// One event of `device` (ignored while the device is lost).
  [[nodiscard]] EventEffect Handle(std::size_t device, const input_event& event) noexcept;
  /// After kResyncAxes: the axes' positions as re-read (an axis without a report keeps its
  /// last position).
  void Resync(std::size_t device, const AxisReports& reports) noexcept;

  /// The controls as of the last committed frames (header zero). Valid whether or not every
  /// device is open; the reader decides whether to use them.
  [[nodiscard]] messages::DriverControls Controls() const noexcept;
  [[nodiscard]] bool open(std::size_t device) const noexcept;

 private:
  enum class Control : std::uint8_t;
  struct Axis {
    AxisConfig config;
    std::int32_t raw_min = 0;
    std::int32_t raw_max = 1;
    std::int32_t raw = 0;
    std::int32_t pending_raw = 0;
    bool known = false;  // no reading yet: the axis rests (a pedal released, the wheel centred)
    bool pending = false;
  };
  struct Button {
    Control control{};
    ButtonConfig config;
    bool held = false;              // committed state
    bool pending_held = false;      // state in the frame being read
    bool pressed_in_frame = false;  // a press (value 1) in the frame being read
  };
  struct DeviceState {
    bool open = false;
    bool dropping = false;  // after SYN_DROPPED, until the next SYN_REPORT
  };

  void ForgetFrame(std::size_t device) noexcept;
  void ReleaseButtons(std::size_t device) noexcept;
  void CommitFrame(std::size_t device) noexcept;
  [[nodiscard]] bool EmergencyStopHeld() const noexcept;
  [[nodiscard]] bool Held(Control control) const noexcept;

  std::size_t device_count_ = 0;
  double max_road_wheel_angle_rad_ = 0.0;
  std::array<Axis, kMappedAxisCount> axes_{};
  std::vector<Button> buttons_;
  std::vector<DeviceState> devices_;
  messages::Gear gear_ = messages::Gear::kPark;
  bool emergency_stop_latched_ = false;
};

}  // namespace teleop::master::hw

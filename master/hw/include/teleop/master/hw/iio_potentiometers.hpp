#pragma once
/// @file
/// The six potentiometers of the measurement hexapod read through Linux IIO (sysfs), behind
/// the same Potentiometers interface as the simulation.
///
/// Each leg is one IIO channel: a device (by its `name` attribute, as `iio:deviceN`, or by
/// an absolute sysfs path) and the channel's raw attribute (`in_voltage0_raw`,
/// `in_voltage_raw`, ...). The raw attribute of every leg is opened once, at construction;
/// each Read() then pread()s it at offset 0, which makes the kernel driver convert afresh.
/// A reading becomes a length through the leg's two-point stroke calibration, given either
/// in raw codes or in volts; volts need the channel's scale (mV per code) and offset (codes),
/// from sysfs (`in_voltage0_scale`, else the type-shared `in_voltage_scale`; offsets alike,
/// 0 when absent) or from the configuration:
///   volts = (raw + offset) * scale / 1000,  length = linear through the two calibration points.
///
/// Faults, per leg, each naming the leg, the device and the channel (DescribeFaults()):
/// - a read error, or the device gone (ENODEV: unbound, unplugged) while running;
/// - a reading at the ADC's rails (within `rail_margin_raw` codes of its lowest or highest
///   code: an open wire or a short) or beyond them;
/// - a length outside the calibrated stroke by more than `range_margin_m`;
/// - a frozen reading: the same raw value for at least `frozen_min_reads` reads while the
///   commanded length (Potentiometers::SetCommandedLengths) moved more than `frozen_travel_m`
///   from where it was when the raw value last changed. A platform at rest legitimately
///   reads one value for ever, and an ADC quieter than one code reads one value through a
///   slow move of less than a code, so time alone cannot tell a frozen channel.
/// A faulted leg reads `valid = false` (its length stays the last good one); the first fault
/// of each leg is latched for the report until ClearFaults().
///
/// A missing device, an unopenable channel or an unreadable scale at construction is a setup
/// error (IioSetupError) naming the path.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "teleop/core/setup_error.hpp"
#include "teleop/core/unique_fd.hpp"
#include "teleop/kinematics/hexapod.hpp"
#include "teleop/master/hw/potentiometers.hpp"

namespace teleop::master::hw {

/// Where the kernel lists IIO devices.
inline constexpr const char* kIioSysfsRoot = "/sys/bus/iio/devices";

/// A bad IIO setup: a device that is not there, a channel that cannot be opened, a scale that
/// cannot be read. The message names the leg and the path.
class IioSetupError : public SetupError {
 public:
  using SetupError::SetupError;
};

/// The unit of a leg's calibration readings.
enum class IioCalibrationUnit : std::uint8_t { kRaw, kVolts };

/// Where the scale and offset of volts calibrations come from.
enum class IioScaleSource : std::uint8_t { kSysfs, kConfigured };

/// One potentiometer's channel and its stroke calibration.
struct IioChannelConfig {
  /// The IIO device: its `name` attribute (e.g. "0-0050"), "iio:deviceN", or an absolute
  /// path of its sysfs folder.
  std::string device;
  /// The channel's raw attribute, e.g. "in_voltage0_raw".
  std::string channel;
  /// Two leg lengths (m) of the calibration and the readings there, pairwise; the stroke is
  /// the span between the two lengths.
  std::array<double, 2> stroke_ends_m{};
  std::array<double, 2> readings_at_ends{};
  IioCalibrationUnit unit = IioCalibrationUnit::kRaw;
};

struct IioPotentiometersConfig {
  std::array<IioChannelConfig, kLegCount> legs{};
  /// The ADC's lowest and highest code (0 and 4095 for a 12-bit unipolar ADC).
  long adc_min_raw = 0;
  long adc_max_raw = 4095;
  /// A reading this many codes or fewer from either end is at a rail.
  long rail_margin_raw = 0;
  /// How far past the calibrated stroke a length may read before it is out of range (m).
  double range_margin_m = 0.0;
  /// Frozen: the same raw value for at least `frozen_min_reads` reads while the commanded
  /// length moved more than `frozen_travel_m` (m).
  double frozen_travel_m = 0.01;
  int frozen_min_reads = 1;
  IioScaleSource scale_source = IioScaleSource::kSysfs;
  /// Used when scale_source is kConfigured: mV per code, and codes added before scaling.
  double scale_mV_per_raw = 1.0;
  double offset_raw = 0.0;
};

/// The state of one channel.
enum class IioChannelStatus : std::uint8_t {
  kOk,
  kNotRead,      ///< no Read() yet
  kReadError,    ///< pread failed, or returned nothing or no number
  kDeviceGone,   ///< the device went away (ENODEV)
  kAtRail,       ///< at or beyond the ADC's lowest or highest code (open wire, short)
  kOutOfRange,   ///< outside the calibrated stroke by more than the margin
  kFrozen,       ///< the same raw value while the commanded length moved
};

/// "ok", "read error", "device gone", ... Real-time safe.
[[nodiscard]] const char* IioChannelStatusName(IioChannelStatus status) noexcept;

/// A latched fault: what it was and what was read then.
struct IioChannelFault {
  IioChannelStatus status = IioChannelStatus::kOk;
  long raw = 0;            ///< the raw value read (rail, range, frozen)
  double length_m = 0.0;   ///< its length (range)
  int error_number = 0;    ///< errno of a failed read, 0 for an empty or malformed one
  double commanded_travel_m = 0.0;  ///< frozen: how far the commanded length had moved
};

class IioPotentiometers final : public Potentiometers {
 public:
  /// Resolves each leg's device under `sysfs_root` (ignored for a device given by absolute
  /// path), opens its raw attribute, reads the scale and offset where a volts calibration
  /// needs them. Throws IioSetupError naming the leg and the path. Not real-time safe.
  explicit IioPotentiometers(const IioPotentiometersConfig& config,
                             const std::filesystem::path& sysfs_root = kIioSysfsRoot);

  IioPotentiometers(IioPotentiometers&&) noexcept = default;
  IioPotentiometers& operator=(IioPotentiometers&&) noexcept = default;
  IioPotentiometers(const IioPotentiometers&) = delete;
  IioPotentiometers& operator=(const IioPotentiometers&) = delete;
  ~IioPotentiometers() override = default;

  /// Reads all six channels: one pread() each, no allocation, noexcept. It takes as long as
  /// the drivers' conversions (an I2C ADC at 400 kHz: about 0.15 ms per channel).
  void Read(PotentiometerReading& out) noexcept override;
  /// Real-time safe.
  void SetCommandedLengths(const kinematics::LegLengths& lengths_m) noexcept override;

  /// The current state of leg `leg` (0..5). Real-time safe.
  [[nodiscard]] IioChannelStatus status(int leg) const noexcept;
  /// The leg's first fault since construction or ClearFaults(); kOk when none.
  [[nodiscard]] const IioChannelFault& first_fault(int leg) const noexcept;
  /// The last raw value read on the leg. Real-time safe.
  [[nodiscard]] long last_raw(int leg) const noexcept;
  /// Forgets the latched faults. Real-time safe.
  void ClearFaults() noexcept;

  /// "leg 3 (device '0-0052' at /sys/bus/iio/devices/iio:device2, channel in_voltage_raw)".
  /// Not real-time safe.
  [[nodiscard]] std::string DescribeChannel(int leg) const;
  /// One line per leg with a latched fault, each naming the leg, device and channel and
  /// saying what was read; empty when none. Not real-time safe.
  [[nodiscard]] std::string DescribeFaults() const;

  /// The length of raw value `raw` on leg `leg` through its calibration (m). Real-time safe.
  [[nodiscard]] double LengthOfRaw(int leg, double raw) const noexcept;
  /// The raw value that reads `length_m` on leg `leg`, unrounded (for tests and tools).
  [[nodiscard]] double RawOfLength(int leg, double length_m) const noexcept;

 private:
  struct Channel {
    UniqueFd raw_fd;
    std::string device_label;  // "device '0-0050' at <path>"
    std::string channel;
    // length = length_at_zero_m + length_per_raw_m * raw
    double length_at_zero_m = 0.0;
    double length_per_raw_m = 0.0;
    double min_length_m = 0.0;  // the calibrated stroke widened by the margin
    double max_length_m = 0.0;
    IioChannelStatus status = IioChannelStatus::kNotRead;
    IioChannelFault first_fault;
    long last_raw = 0;
    bool have_raw = false;
    int unchanged_reads = 0;
    double commanded_at_change_m = 0.0;
    bool have_anchor = false;
  };

  void ReadChannel(int leg, Channel& channel, double& length_m) noexcept;
  void SetStatus(Channel& channel, const IioChannelFault& fault) noexcept;

  IioPotentiometersConfig config_;
  std::array<Channel, kLegCount> channels_;
  kinematics::LegLengths commanded_m_ = kinematics::LegLengths::Zero();
  bool have_commanded_ = false;
};

/// The factory a wiring layer calls for `potentiometers: iio`: the configuration's
/// `potentiometers_iio` block from `config_path` (iio_potentiometers_config.hpp), opened
/// under `sysfs_root`. Throws ConfigError or IioSetupError.
[[nodiscard]] std::unique_ptr<IioPotentiometers> MakeIioPotentiometers(
    const std::filesystem::path& config_path,
    const std::filesystem::path& sysfs_root = kIioSysfsRoot);

}  // namespace teleop::master::hw

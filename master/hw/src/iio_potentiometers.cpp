#include "teleop/master/hw/iio_potentiometers.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <system_error>
#include <vector>

#include "teleop/master/hw/iio_potentiometers_config.hpp"

namespace teleop::master::hw {
namespace {

namespace fs = std::filesystem;

std::string LegName(int leg) { return "leg " + std::to_string(leg + 1); }

std::string Trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ' || text.back() == '\t')) {
    text.pop_back();
  }
  return text;
}

// A small sysfs attribute's text, or the errno of the failure.
struct FileText {
  std::optional<std::string> text;
  int error_number = 0;
};

FileText ReadAttribute(const fs::path& path) {
  UniqueFd fd{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (!fd.valid()) {
    return {std::nullopt, errno};
  }
  std::array<char, 256> buffer{};
  const ssize_t n = ::pread(fd.get(), buffer.data(), buffer.size() - 1, 0);
  if (n < 0) {
    return {std::nullopt, errno};
  }
  return {Trimmed(std::string(buffer.data(), static_cast<std::size_t>(n))), 0};
}

std::optional<double> ParseDouble(const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc{} || ptr != end || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

// The folder of the device a leg names: an absolute path as given, "iio:deviceN" under the
// root, anything else the one device under the root whose `name` attribute matches.
fs::path ResolveDevice(const std::string& device, const fs::path& root, int leg) {
  static const std::regex kDeviceDir{"iio:device[0-9]+"};
  fs::path folder;
  if (device.starts_with('/')) {
    folder = device;
  } else if (std::regex_match(device, kDeviceDir)) {
    folder = root / device;
  } else {
    std::vector<fs::path> matches;
    std::vector<std::string> seen;
    std::error_code error;
    fs::directory_iterator it{root, error};
    if (error) {
      throw IioSetupError(LegName(leg) + ": cannot list IIO devices in " + root.string() +
                          ": " + error.message() + " (is the ADC's driver loaded?)");
    }
    for (const fs::directory_entry& entry : it) {
      const std::string entry_name = entry.path().filename().string();
      if (!std::regex_match(entry_name, kDeviceDir)) continue;
      const FileText name = ReadAttribute(entry.path() / "name");
      if (!name.text) continue;
      seen.push_back(entry_name + " '" + *name.text + "'");
      if (*name.text == device) matches.push_back(entry.path());
    }
    if (matches.empty()) {
      std::string listing;
      for (const std::string& s : seen) listing += (listing.empty() ? "" : ", ") + s;
      throw IioSetupError(LegName(leg) + ": no IIO device named '" + device + "' in " +
                          root.string() + " (there: " + (listing.empty() ? "none" : listing) +
                          ")");
    }
    if (matches.size() > 1) {
      std::string listing;
      for (const fs::path& p : matches) listing += " " + p.string();
      throw IioSetupError(LegName(leg) + ": IIO device name '" + device +
                          "' is not unique (" + listing.substr(1) +
                          "); name the device by its sysfs path");
    }
    return matches.front();
  }
  std::error_code error;
  if (!fs::is_directory(folder, error)) {
    throw IioSetupError(LegName(leg) + ": IIO device " + folder.string() + " does not exist");
  }
  return folder;
}

// "in_voltage0_raw" -> "in_voltage0_<suffix>" and the type-shared "in_voltage_<suffix>".
std::vector<std::string> AttributeCandidates(const std::string& raw_channel,
                                             const std::string& suffix) {
  const std::string stem = raw_channel.substr(0, raw_channel.size() - 4);  // drop "_raw"
  std::string shared;
  for (const char c : stem.substr(3)) {  // drop "in_"
    if (c < '0' || c > '9') shared += c;
  }
  shared = "in_" + shared;
  std::vector<std::string> names{stem + "_" + suffix};
  if (shared != stem) names.push_back(shared + "_" + suffix);
  return names;
}

// The channel's scale (mV per code) or offset (codes) from sysfs. A missing offset is 0; a
// missing or unreadable scale is a setup error naming every path tried.
double SysfsChannelValue(const fs::path& folder, const std::string& channel,
                         const std::string& suffix, int leg) {
  std::string tried;
  for (const std::string& name : AttributeCandidates(channel, suffix)) {
    const fs::path path = folder / name;
    const FileText text = ReadAttribute(path);
    if (text.text) {
      const std::optional<double> value = ParseDouble(*text.text);
      if (value) return *value;
      throw IioSetupError(LegName(leg) + ": " + path.string() + " reads '" + *text.text +
                          "', not a number");
    }
    // A driver without an offset has no offset file; one that has it but fails to read it
    // is as broken as an unreadable scale.
    if (suffix == "offset" && text.error_number != ENOENT) {
      throw IioSetupError(LegName(leg) + ": cannot read " + path.string() + ": " +
                          std::strerror(text.error_number));
    }
    tried += (tried.empty() ? "" : "; ") + path.string() + ": " +
             std::strerror(text.error_number);
  }
  if (suffix == "offset") {
    return 0.0;
  }
  throw IioSetupError(LegName(leg) + ": cannot read the channel's scale (" + tried +
                      "); calibrate in raw codes or set scale_source: configured");
}

// A sysfs raw attribute's text as a whole number: digits with an optional sign, then only
// a line end. Real-time safe.
bool ParseRaw(const char* text, std::size_t size, long& raw) noexcept {
  const char* end = text + size;
  const char* start = text;
  if (start != end && *start == '+') ++start;
  const auto [ptr, ec] = std::from_chars(start, end, raw);
  if (ec != std::errc{} || ptr == start) return false;
  for (const char* p = ptr; p != end; ++p) {
    if (*p != '\n' && *p != ' ' && *p != '\r' && *p != '\0') return false;
  }
  return true;
}

}  // namespace

const char* IioChannelStatusName(IioChannelStatus status) noexcept {
  switch (status) {
    case IioChannelStatus::kOk: return "ok";
    case IioChannelStatus::kNotRead: return "not read";
    case IioChannelStatus::kReadError: return "read error";
    case IioChannelStatus::kDeviceGone: return "device gone";
    case IioChannelStatus::kAtRail: return "at the ADC's rail";
    case IioChannelStatus::kOutOfRange: return "out of range";
    case IioChannelStatus::kFrozen: return "frozen";
  }
  return "unknown";
}

IioPotentiometers::IioPotentiometers(const IioPotentiometersConfig& config,
                                     const std::filesystem::path& sysfs_root)
    : config_(config) {
  for (int i = 0; i < kLegCount; ++i) {
    const IioChannelConfig& leg = config_.legs[static_cast<std::size_t>(i)];
    Channel& channel = channels_[static_cast<std::size_t>(i)];
    const fs::path folder = ResolveDevice(leg.device, sysfs_root, i);
    const fs::path raw_path = folder / leg.channel;
    channel.raw_fd = UniqueFd{::open(raw_path.c_str(), O_RDONLY | O_CLOEXEC)};
    if (!channel.raw_fd.valid()) {
      throw IioSetupError(LegName(i) + ": cannot open " + raw_path.string() + ": " +
                          std::strerror(errno));
    }
    channel.device_label = (leg.device == folder.string() ? "device " : "device '" +
                            leg.device + "' at ") + folder.string();
    channel.channel = leg.channel;

    // reading = reading_at_zero + reading_per_raw * raw, in the calibration's unit.
    double reading_at_zero = 0.0;
    double reading_per_raw = 1.0;
    if (leg.unit == IioCalibrationUnit::kVolts) {
      double scale_mV = config_.scale_mV_per_raw;
      double offset_raw = config_.offset_raw;
      if (config_.scale_source == IioScaleSource::kSysfs) {
        scale_mV = SysfsChannelValue(folder, leg.channel, "scale", i);
        offset_raw = SysfsChannelValue(folder, leg.channel, "offset", i);
        if (!(scale_mV > 0.0)) {
          throw IioSetupError(LegName(i) + ": the scale of " + raw_path.string() +
                              " is not positive");
        }
      }
      reading_per_raw = scale_mV / 1000.0;
      reading_at_zero = offset_raw * reading_per_raw;
    }
    const double length_per_reading = (leg.stroke_ends_m[1] - leg.stroke_ends_m[0]) /
                                      (leg.readings_at_ends[1] - leg.readings_at_ends[0]);
    channel.length_per_raw_m = length_per_reading * reading_per_raw;
    channel.length_at_zero_m =
        leg.stroke_ends_m[0] + (reading_at_zero - leg.readings_at_ends[0]) * length_per_reading;
    channel.min_length_m =
        std::min(leg.stroke_ends_m[0], leg.stroke_ends_m[1]) - config_.range_margin_m;
    channel.max_length_m =
        std::max(leg.stroke_ends_m[0], leg.stroke_ends_m[1]) + config_.range_margin_m;
  }
}

void IioPotentiometers::SetCommandedLengths(const kinematics::LegLengths& lengths_m) noexcept {
  commanded_m_ = lengths_m;
  have_commanded_ = true;
}

void IioPotentiometers::SetStatus(Channel& channel, const IioChannelFault& fault) noexcept {
  channel.status = fault.status;
  if (fault.status != IioChannelStatus::kOk &&
      channel.first_fault.status == IioChannelStatus::kOk) {
    channel.first_fault = fault;
  }
}

void IioPotentiometers::ReadChannel(int leg, Channel& channel, double& length_m) noexcept {
  // 32 bytes hold any integer sysfs prints; a longer text is malformed and fails to parse.
  std::array<char, 32> buffer;
  const ssize_t n = ::pread(channel.raw_fd.get(), buffer.data(), buffer.size(), 0);
  IioChannelFault fault;
  if (n < 0) {
    fault.error_number = errno;
    fault.status = (fault.error_number == ENODEV || fault.error_number == ENXIO)
                       ? IioChannelStatus::kDeviceGone
                       : IioChannelStatus::kReadError;
    SetStatus(channel, fault);
    return;
  }
  long raw = 0;
  if (!ParseRaw(buffer.data(), static_cast<std::size_t>(n), raw)) {
    fault.status = IioChannelStatus::kReadError;
    SetStatus(channel, fault);
    return;
  }
  fault.raw = raw;

  // Frozen: the commanded length's travel since the raw value last changed.
  const bool changed = !channel.have_raw || raw != channel.last_raw;
  channel.last_raw = raw;
  channel.have_raw = true;
  const double commanded_m = commanded_m_[leg];
  if (changed || !channel.have_anchor) {
    channel.unchanged_reads = 0;
    channel.commanded_at_change_m = commanded_m;
    channel.have_anchor = have_commanded_;
  } else if (channel.unchanged_reads < config_.frozen_min_reads) {
    ++channel.unchanged_reads;
  }

  const double length =
      channel.length_at_zero_m + channel.length_per_raw_m * static_cast<double>(raw);
  fault.length_m = length;
  if (raw <= config_.adc_min_raw + config_.rail_margin_raw ||
      raw >= config_.adc_max_raw - config_.rail_margin_raw) {
    fault.status = IioChannelStatus::kAtRail;
  } else if (length < channel.min_length_m || length > channel.max_length_m) {
    fault.status = IioChannelStatus::kOutOfRange;
  } else if (channel.have_anchor && channel.unchanged_reads >= config_.frozen_min_reads &&
             std::abs(commanded_m - channel.commanded_at_change_m) > config_.frozen_travel_m) {
    fault.status = IioChannelStatus::kFrozen;
    fault.commanded_travel_m = commanded_m - channel.commanded_at_change_m;
  } else {
    length_m = length;
  }
  SetStatus(channel, fault);
}

void IioPotentiometers::Read(PotentiometerReading& out) noexcept {
  for (int i = 0; i < kLegCount; ++i) {
    Channel& channel = channels_[static_cast<std::size_t>(i)];
    double length_m = out.lengths_m[i];
    ReadChannel(i, channel, length_m);
    out.lengths_m[i] = length_m;
    out.valid[static_cast<std::size_t>(i)] = channel.status == IioChannelStatus::kOk;
  }
}

IioChannelStatus IioPotentiometers::status(int leg) const noexcept {
  return channels_[static_cast<std::size_t>(leg)].status;
}

const IioChannelFault& IioPotentiometers::first_fault(int leg) const noexcept {
  return channels_[static_cast<std::size_t>(leg)].first_fault;
}

long IioPotentiometers::last_raw(int leg) const noexcept {
  return channels_[static_cast<std::size_t>(leg)].last_raw;
}

void IioPotentiometers::ClearFaults() noexcept {
  for (Channel& channel : channels_) {
    channel.first_fault = {};
  }
}

std::string IioPotentiometers::DescribeChannel(int leg) const {
  const Channel& channel = channels_[static_cast<std::size_t>(leg)];
  return LegName(leg) + " (" + channel.device_label + ", channel " + channel.channel + ")";
}

std::string IioPotentiometers::DescribeFaults() const {
  std::ostringstream text;
  for (int i = 0; i < kLegCount; ++i) {
    const IioChannelFault& fault = first_fault(i);
    if (fault.status == IioChannelStatus::kOk) continue;
    text << DescribeChannel(i) << ": " << IioChannelStatusName(fault.status);
    switch (fault.status) {
      case IioChannelStatus::kReadError:
      case IioChannelStatus::kDeviceGone:
        text << " ("
             << (fault.error_number != 0 ? std::strerror(fault.error_number)
                                         : "no number read")
             << ")";
        break;
      case IioChannelStatus::kAtRail:
        text << " (raw " << fault.raw << "; the ADC reads " << config_.adc_min_raw << " to "
             << config_.adc_max_raw << ", margin " << config_.rail_margin_raw << ")";
        break;
      case IioChannelStatus::kOutOfRange: {
        const Channel& channel = channels_[static_cast<std::size_t>(i)];
        text << " (raw " << fault.raw << " = " << fault.length_m << " m, allowed "
             << channel.min_length_m << " to " << channel.max_length_m << " m)";
        break;
      }
      case IioChannelStatus::kFrozen:
        text << " (raw " << fault.raw << " unchanged while the commanded length moved "
             << fault.commanded_travel_m * 1000.0 << " mm)";
        break;
      default: break;
    }
    text << "\n";
  }
  return text.str();
}

double IioPotentiometers::LengthOfRaw(int leg, double raw) const noexcept {
  const Channel& channel = channels_[static_cast<std::size_t>(leg)];
  return channel.length_at_zero_m + channel.length_per_raw_m * static_cast<double>(raw);
}

double IioPotentiometers::RawOfLength(int leg, double length_m) const noexcept {
  const Channel& channel = channels_[static_cast<std::size_t>(leg)];
  return (length_m - channel.length_at_zero_m) / channel.length_per_raw_m;
}

std::unique_ptr<IioPotentiometers> MakeIioPotentiometers(const std::filesystem::path& config_path,
                                                         const std::filesystem::path& sysfs_root) {
  return std::make_unique<IioPotentiometers>(LoadIioPotentiometersConfig(config_path),
                                             sysfs_root);
}

}  // namespace teleop::master::hw

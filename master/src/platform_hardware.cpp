#include "teleop/master/platform_hardware.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "teleop/canopen/cob_id.hpp"
#include "teleop/core/config_reader.hpp"
#include "teleop/master/hw/iio_potentiometers_config.hpp"

namespace teleop::master {
namespace {


// The bitrates of CiA 301's bit timing table that CAN controllers of this class offer.
constexpr std::array<long long, 6> kBitrates_bps = {125'000, 250'000, 500'000,
                                                    800'000, 1'000'000, 50'000};

std::chrono::milliseconds WholeMilliseconds(ConfigMap& map, std::string_view key, double value_s) {
  const double ms = value_s * 1000.0;
  if (std::abs(ms - std::round(ms)) > 1e-6) {
    map.Fail(key, "must be a whole number of milliseconds (the drives' heartbeat objects "
                  "count in ms)");
  }
  return std::chrono::milliseconds{static_cast<long long>(std::round(ms))};
}

std::array<long long, kLegCount> WholeNumbers(ConfigMap& map, std::string_view key, double min,
                                              double max) {
  const std::vector<double> values = map.Numbers(key, kLegCount, NumberRange::Closed(min, max));
  std::array<long long, kLegCount> whole{};
  for (std::size_t i = 0; i < kLegCount; ++i) {
    if (values[i] != std::floor(values[i])) {
      map.Fail(key, "entry " + std::to_string(i + 1) + " is not a whole number");
    }
    whole[i] = static_cast<long long>(values[i]);
  }
  return whole;
}

// The `iio` block: which file configures the IIO channels, and where their devices are. That
// file is opened only when it is used (`load`), so that a copy of hardware.yaml elsewhere
// runs the other potentiometers without it.
void ReadIio(ConfigMap& root, const std::filesystem::path& base_dir, bool load,
             PlatformHardwareConfig& config) {
  ConfigMap iio = root.Map("iio");
  const std::string file = iio.String("config_file");
  if (file.empty()) {
    iio.Fail("config_file", "must name the IIO potentiometers' file (potentiometers_iio.yaml)");
  }
  const std::filesystem::path path = std::filesystem::path{file}.is_absolute()
                                         ? std::filesystem::path{file}
                                         : base_dir / file;
  std::error_code error;
  if (load && !std::filesystem::is_regular_file(path, error)) {
    iio.Fail("config_file", "no such file: " + path.string());
  }
  const std::string sysfs_root = iio.String("sysfs_root");
  if (sysfs_root.empty() || !std::filesystem::path{sysfs_root}.is_absolute()) {
    iio.Fail("sysfs_root", "must be an absolute path (normally /sys/bus/iio/devices)");
  }
  iio.Finish();
  config.iio_config_file = path;
  config.iio_sysfs_root = sysfs_root;
  if (load) {
    // Loaded now, so that a wrong IIO file is bad setup before anything moves.
    config.iio = hw::LoadIioPotentiometersConfig(path);
  }
}

PlatformHardwareConfig ReadHardware(ConfigMap& root, const std::filesystem::path& base_dir) {
  PlatformHardwareConfig config;
  config.drives = root.Choice("drives", {"simulated", "canopen"}) == "canopen"
                      ? DrivesKind::kCanopen
                      : DrivesKind::kSimulated;
  const std::string potentiometers =
      root.Choice("potentiometers", {"simulated", "canopen_adc", "iio"});
  config.potentiometers = potentiometers == "canopen_adc" ? PotentiometersKind::kCanopenAdc
                          : potentiometers == "iio"       ? PotentiometersKind::kIio
                                                          : PotentiometersKind::kSimulated;
  if (config.drives == DrivesKind::kCanopen &&
      config.potentiometers == PotentiometersKind::kSimulated) {
    root.Fail("potentiometers",
              "simulated potentiometers need the simulated drives (one simulation is both); "
              "with canopen drives choose canopen_adc or iio");
  }
  if (config.drives == DrivesKind::kSimulated &&
      config.potentiometers == PotentiometersKind::kCanopenAdc) {
    root.Fail("potentiometers",
              "the CANopen ADC module is on the drives' bus: it needs drives: canopen");
  }
  // Required with `potentiometers: iio`; elsewhere its keys are read and checked when
  // present, so that a site switches with one word.
  const bool iio = config.potentiometers == PotentiometersKind::kIio;
  if (iio || root.Has("iio")) {
    ReadIio(root, base_dir, iio, config);
  }

  // The CANopen block is always read and checked, so that switching `drives` is one word.
  ConfigMap can = root.Map("canopen");
  config.can_interfaces = {can.String("bus0_interface")};
  const std::string second = can.String("bus1_interface");
  if (config.can_interfaces[0].empty() || config.can_interfaces[0] == "none") {
    can.Fail("bus0_interface", "bus 0 needs an interface");
  }
  if (second != "none") {
    if (second.empty() || second == config.can_interfaces[0]) {
      can.Fail("bus1_interface", "must be another interface than bus 0's, or none");
    }
    config.can_interfaces.push_back(second);
  }
  hw::CanopenLegDrivesConfig& drives = config.canopen;
  const long long bitrate_bps = can.Integer("bitrate_bps", 10'000, 1'000'000);
  if (std::find(kBitrates_bps.begin(), kBitrates_bps.end(), bitrate_bps) == kBitrates_bps.end()) {
    can.Fail("bitrate_bps", "must be one of 50000, 125000, 250000, 500000, 800000, 1000000");
  }
  drives.bitrate_bps = static_cast<std::uint32_t>(bitrate_bps);
  const double sync_period_s = can.Number(
      "sync_period_s",
      NumberRange::Closed(hardware_bounds::kMinSyncPeriod_s, hardware_bounds::kMaxSyncPeriod_s));
  const double sync_period_us = sync_period_s * 1e6;
  if (std::abs(sync_period_us - std::round(sync_period_us)) > 1e-6) {
    can.Fail("sync_period_s", "must be a whole number of microseconds (0x1006 counts in us)");
  }
  drives.sync_period = std::chrono::microseconds{static_cast<long long>(std::round(sync_period_us))};
  drives.max_bus_load = can.Number("max_bus_load_fraction",
                                   {0.0, hardware_bounds::kMaxBusLoadFraction, true, false});
  const double producer_s = can.Number("heartbeat_producer_s", NumberRange::Closed(0.001, 0.25));
  drives.heartbeat_period = WholeMilliseconds(can, "heartbeat_producer_s", producer_s);
  const double consumer_s = can.Number(
      "heartbeat_consumer_s", {producer_s, hardware_bounds::kMaxHeartbeatConsumer_s, true, false});
  drives.heartbeat_timeout = WholeMilliseconds(can, "heartbeat_consumer_s", consumer_s);
  drives.sdo_timeout = WholeMilliseconds(
      can, "sdo_timeout_s", can.Number("sdo_timeout_s", NumberRange::Closed(0.001, 10.0)));
  drives.boot_timeout = WholeMilliseconds(
      can, "boot_timeout_s", can.Number("boot_timeout_s", NumberRange::Closed(0.01, 60.0)));
  const auto node_ids = WholeNumbers(can, "drive_node_ids", 1, 127);
  const auto buses = WholeNumbers(can, "drive_buses", 0,
                                  static_cast<double>(config.can_interfaces.size() - 1));
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    for (std::size_t other = 0; other < leg; ++other) {
      if (node_ids[other] == node_ids[leg]) {
        can.Fail("drive_node_ids", "legs " + std::to_string(other + 1) + " and " +
                                       std::to_string(leg + 1) + " have the same node id");
      }
    }
    drives.drives[leg] = {static_cast<canopen::NodeId>(node_ids[leg]),
                          static_cast<std::size_t>(buses[leg])};
  }
  config.adc.node_id = static_cast<canopen::NodeId>(can.Integer("adc_node_id", 1, 127));
  if (std::find(node_ids.begin(), node_ids.end(), config.adc.node_id) != node_ids.end()) {
    can.Fail("adc_node_id", "is the node id of a drive");
  }
  config.adc_bus = static_cast<std::size_t>(
      can.Integer("adc_bus", 0, static_cast<long long>(config.can_interfaces.size() - 1)));
  config.adc.stale_after_reads = static_cast<int>(
      can.Integer("adc_stale_after_syncs", 1, hardware_bounds::kMaxAdcStaleSyncs));
  can.Finish();
  root.Finish();

  if (config.potentiometers == PotentiometersKind::kCanopenAdc) {
    // The module's two PDOs (8 and 4 bytes) every period, counted in its bus's plan.
    drives.other_traffic = {{config.adc_bus, 8, 1}, {config.adc_bus, 4, 1}};
  }
  return config;
}

}  // namespace

PlatformHardwareConfig LoadPlatformHardwareConfig(const std::filesystem::path& path) {
  ConfigMap root = ConfigMap::LoadFile(path);
  return ReadHardware(root, path.has_parent_path() ? path.parent_path()
                                                   : std::filesystem::path{"."});
}

PlatformHardwareConfig ParsePlatformHardwareConfig(std::string_view yaml_text,
                                                   const std::string& source_name,
                                                   const std::filesystem::path& base_dir) {
  ConfigMap root = ConfigMap::LoadString(yaml_text, source_name);
  return ReadHardware(root, base_dir);
}

}  // namespace teleop::master

// hardware.yaml: the shipped file is the simulated platform; every CANopen setting is checked
// against its bound with the file, line and key named.
#include "teleop/master/platform_hardware.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "config_error.hpp"
#include "scratch_dir.hpp"
#include "teleop/core/config_reader.hpp"

namespace teleop::master {
namespace {

std::string ShippedText() {
  std::ifstream file(TELEOP_DEFAULT_HARDWARE_CONFIG);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// Where the shipped file's relative `iio.config_file` is.
std::filesystem::path ShippedFolder() {
  return std::filesystem::path{TELEOP_DEFAULT_HARDWARE_CONFIG}.parent_path();
}

std::string Mutated(const std::string& from, const std::string& to) {
  std::string text = ShippedText();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in hardware.yaml";
  if (at != std::string::npos) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// The error for `text`, which must be rejected.
ConfigError ErrorOf(const std::string& text) {
  return test::ConfigErrorOf(
      [&] { (void)ParsePlatformHardwareConfig(text, "hardware.yaml", ShippedFolder()); });
}

TEST(PlatformHardwareConfig, TheShippedFileIsTheSimulatedPlatformWithTheDefaultCanopenPlan) {
  const PlatformHardwareConfig config = LoadPlatformHardwareConfig(TELEOP_DEFAULT_HARDWARE_CONFIG);
  EXPECT_EQ(config.drives, DrivesKind::kSimulated);
  EXPECT_EQ(config.potentiometers, PotentiometersKind::kSimulated);
  ASSERT_EQ(config.can_interfaces.size(), 1u);
  EXPECT_EQ(config.can_interfaces[0], "can0");
  EXPECT_EQ(config.canopen.sync_period, std::chrono::milliseconds{4});
  EXPECT_EQ(config.canopen.bitrate_bps, 1'000'000u);
  EXPECT_DOUBLE_EQ(config.canopen.max_bus_load, 0.7);
  EXPECT_EQ(config.canopen.heartbeat_period, std::chrono::milliseconds{10});
  EXPECT_EQ(config.canopen.heartbeat_timeout, std::chrono::milliseconds{25});
  for (std::size_t leg = 0; leg < 6; ++leg) {
    EXPECT_EQ(config.canopen.drives[leg].node_id, leg + 1);
    EXPECT_EQ(config.canopen.drives[leg].bus, 0u);
  }
  EXPECT_EQ(config.adc.node_id, 7);
  EXPECT_TRUE(config.canopen.other_traffic.empty());
}

TEST(PlatformHardwareConfig, CanopenDrivesOnTwoBusesWithTheAdcModuleCountedInItsBusPlan) {
  std::string text = Mutated("drives: simulated ", "drives: canopen ");
  text.replace(text.find("potentiometers: simulated "), 26, "potentiometers: canopen_adc ");
  text.replace(text.find("bus1_interface: none"), 20, "bus1_interface: can1");
  text.replace(text.find("drive_buses: [0, 0, 0, 0, 0, 0]"), 31, "drive_buses: [0, 0, 0, 1, 1, 1]");
  text.replace(text.find("adc_bus: 0"), 10, "adc_bus: 1");
  const PlatformHardwareConfig config =
      ParsePlatformHardwareConfig(text, "hardware.yaml", ShippedFolder());
  EXPECT_EQ(config.drives, DrivesKind::kCanopen);
  ASSERT_EQ(config.can_interfaces.size(), 2u);
  EXPECT_EQ(config.can_interfaces[1], "can1");
  EXPECT_EQ(config.canopen.drives[3].bus, 1u);
  EXPECT_EQ(config.adc_bus, 1u);
  ASSERT_EQ(config.canopen.other_traffic.size(), 2u);
  EXPECT_EQ(config.canopen.other_traffic[0].bus, 1u);
}

TEST(PlatformHardwareConfig, EachBadValueIsAnErrorAtItsLineAndKey) {
  struct Case {
    std::string from, to, key;
  };
  const Case cases[] = {
      {"sync_period_s: 0.004", "sync_period_s: 0.02", "canopen.sync_period_s"},
      {"sync_period_s: 0.004", "sync_period_s: 0.0040005", "canopen.sync_period_s"},
      {"bitrate_bps: 1000000", "bitrate_bps: 900000", "canopen.bitrate_bps"},
      {"max_bus_load_fraction: 0.7", "max_bus_load_fraction: 0.95", "canopen.max_bus_load_fraction"},
      {"heartbeat_consumer_s: 0.025", "heartbeat_consumer_s: 0.6", "canopen.heartbeat_consumer_s"},
      {"heartbeat_consumer_s: 0.025", "heartbeat_consumer_s: 0.01", "canopen.heartbeat_consumer_s"},
      {"heartbeat_producer_s: 0.01", "heartbeat_producer_s: 0.0105", "canopen.heartbeat_producer_s"},
      {"drive_node_ids: [1, 2, 3, 4, 5, 6]", "drive_node_ids: [1, 2, 3, 4, 5, 5]", "canopen.drive_node_ids"},
      {"drive_node_ids: [1, 2, 3, 4, 5, 6]", "drive_node_ids: [1, 2, 3, 4, 5, 128]", "canopen.drive_node_ids[5]"},
      {"drive_buses: [0, 0, 0, 0, 0, 0]", "drive_buses: [0, 0, 0, 0, 0, 1]", "canopen.drive_buses[5]"},
      {"adc_node_id: 7", "adc_node_id: 3", "canopen.adc_node_id"},
      {"drives: simulated ", "drives: canopen ", "potentiometers"},
      {"potentiometers: simulated ", "potentiometers: canopen_adc ", "potentiometers"},
      {"drives: simulated ", "drives: ethercat ", "drives"},
      {"boot_timeout_s: 2.0", "boot_timeout_s: 2.0\n  extra_s: 1", "canopen.extra_s"},
      {"config_file: potentiometers_iio.yaml", "config_file: \"\"", "iio.config_file"},
      {"sysfs_root: /sys/bus/iio/devices", "sysfs_root: sys/bus", "iio.sysfs_root"},
      {"sysfs_root: /sys/bus/iio/devices", "sysfs_root: /sys\n  extra: 1", "iio.extra"},
      {"potentiometers: simulated ", "potentiometers: ii ", "potentiometers"},
  };
  for (const Case& c : cases) {
    const std::string text = Mutated(c.from, c.to);
    const ConfigError error = ErrorOf(text);
    EXPECT_EQ(error.key(), c.key) << c.to << ": " << error.what();
    EXPECT_GT(error.line(), 0) << c.to;
    EXPECT_NE(std::string(error.what()).find("hardware.yaml:"), std::string::npos) << error.what();
  }
}

TEST(PlatformHardwareConfig, IioPotentiometersLoadTheirOwnFileBesideTheHardwareFile) {
  const PlatformHardwareConfig config = ParsePlatformHardwareConfig(
      Mutated("potentiometers: simulated ", "potentiometers: iio "), "hardware.yaml",
      ShippedFolder());
  EXPECT_EQ(config.drives, DrivesKind::kSimulated);
  EXPECT_EQ(config.potentiometers, PotentiometersKind::kIio);
  EXPECT_EQ(config.iio_config_file, ShippedFolder() / "potentiometers_iio.yaml");
  EXPECT_EQ(config.iio_sysfs_root, std::filesystem::path{"/sys/bus/iio/devices"});
  EXPECT_EQ(config.iio.legs[0].device, "0-0050");
  EXPECT_EQ(config.iio.legs[5].device, "0-0055");
  // With the CANopen drives too.
  std::string text = Mutated("potentiometers: simulated ", "potentiometers: iio ");
  text.replace(text.find("drives: simulated "), 18, "drives: canopen ");
  const PlatformHardwareConfig with_canopen =
      ParsePlatformHardwareConfig(text, "hardware.yaml", ShippedFolder());
  EXPECT_EQ(with_canopen.drives, DrivesKind::kCanopen);
  EXPECT_EQ(with_canopen.potentiometers, PotentiometersKind::kIio);
  EXPECT_TRUE(with_canopen.canopen.other_traffic.empty());
}

TEST(PlatformHardwareConfig, TheIioFileIsOpenedOnlyWhenTheIioPotentiometersAreChosen) {
  const std::string missing = Mutated("config_file: potentiometers_iio.yaml",
                                      "config_file: missing.yaml");
  EXPECT_NO_THROW((void)ParsePlatformHardwareConfig(missing, "hardware.yaml", ShippedFolder()));
  std::string iio = missing;
  iio.replace(iio.find("potentiometers: simulated "), 26, "potentiometers: iio ");
  const ConfigError error = ErrorOf(iio);
  EXPECT_EQ(error.key(), "iio.config_file") << error.what();
  EXPECT_NE(std::string(error.what()).find("no such file"), std::string::npos) << error.what();
}

TEST(PlatformHardwareConfig, TheIioBlockIsRequiredWithIioPotentiometers) {
  std::string text = Mutated("potentiometers: simulated ", "potentiometers: iio ");
  const auto at = text.find("iio:\n");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 4, "iio_elsewhere:");
  const ConfigError error = ErrorOf(text);
  EXPECT_EQ(error.key(), "iio") << error.what();
}

TEST(PlatformHardwareConfig, AWrongIioFileIsAnErrorNamingThatFileItsLineAndKey) {
  const test::ScratchDir dir{"teleop_hw_iio"};
  const std::filesystem::path iio = dir / "potentiometers_iio.yaml";
  {
    std::ifstream shipped(ShippedFolder() / "potentiometers_iio.yaml");
    std::ostringstream body;
    body << shipped.rdbuf();
    std::string yaml = body.str();
    yaml.replace(yaml.find("frozen_min_reads: 10"), 20, "frozen_min_reads: -3");
    std::ofstream{iio} << yaml;
  }
  std::string text =
      Mutated("config_file: potentiometers_iio.yaml", "config_file: " + iio.string());
  text.replace(text.find("potentiometers: simulated "), 26, "potentiometers: iio ");
  const ConfigError error = ErrorOf(text);
  EXPECT_EQ(error.key(), "potentiometers_iio.frozen_min_reads") << error.what();
  EXPECT_NE(std::string(error.what()).find(iio.string()), std::string::npos) << error.what();
  EXPECT_GT(error.line(), 0);
}

}  // namespace
}  // namespace teleop::master

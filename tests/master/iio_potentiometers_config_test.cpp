// The `potentiometers_iio` configuration block: the sample file, and each rule's error naming
// the file, line and key.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "config_error.hpp"
#include "teleop/core/config_reader.hpp"
#include "teleop/master/hw/iio_potentiometers_config.hpp"

namespace teleop::master::hw {
namespace {

constexpr const char* kSample = TELEOP_SOURCE_DIR "/deploy/config/potentiometers_iio.yaml";

std::string Leg(int n, const std::string& calibration = "volts_at_ends_V: [0.165, 3.135]") {
  return "  leg" + std::to_string(n) + ": {device: 0-005" + std::to_string(n - 1) +
         ", channel: in_voltage_raw, stroke_ends_m: [0.65, 0.95], " + calibration + "}\n";
}

// A valid block; `replace_leg1` stands in for leg 1's line, `extra` is added to the block.
std::string Yaml(const std::string& replace_leg1 = "", const std::string& extra = "",
                 const std::string& scale = "  scale_source: configured\n"
                                            "  scale_mV_per_raw: 0.8056640625\n"
                                            "  offset_raw: 0\n") {
  std::string text =
      "potentiometers_iio:\n"
      "  adc_min_raw: 0\n"
      "  adc_max_raw: 4095\n"
      "  rail_margin_raw: 8\n"
      "  range_margin_m: 0.003\n"
      "  frozen_travel_m: 0.01\n"
      "  frozen_min_reads: 20\n" +
      scale + extra;
  text += replace_leg1.empty() ? Leg(1) : replace_leg1;
  for (int n = 2; n <= 6; ++n) text += Leg(n);
  return text;
}

std::string ErrorOf(const std::string& yaml) {
  return test::ConfigErrorOf([&] { (void)ParseIioPotentiometersConfig(yaml, "pots.yaml"); }).what();
}

TEST(IioPotentiometersConfig, TheSampleFileHoldsTheThesisPlatformsSixChannels) {
  const IioPotentiometersConfig config = LoadIioPotentiometersConfig(kSample);
  EXPECT_EQ(config.adc_min_raw, 0);
  EXPECT_EQ(config.adc_max_raw, 4095);
  EXPECT_EQ(config.rail_margin_raw, 8);
  EXPECT_DOUBLE_EQ(config.range_margin_m, 0.003);
  EXPECT_DOUBLE_EQ(config.frozen_travel_m, 0.001);
  EXPECT_EQ(config.frozen_min_reads, 10);
  EXPECT_EQ(config.scale_source, IioScaleSource::kConfigured);
  EXPECT_DOUBLE_EQ(config.scale_mV_per_raw, 3300.0 / 4096.0);
  for (int i = 0; i < 6; ++i) {
    const IioChannelConfig& leg = config.legs[static_cast<std::size_t>(i)];
    EXPECT_EQ(leg.device, "0-005" + std::to_string(i));
    EXPECT_EQ(leg.channel, "in_voltage_raw");
    EXPECT_EQ(leg.unit, IioCalibrationUnit::kVolts);
    // platform.yaml's potentiometer range.
    EXPECT_DOUBLE_EQ(leg.stroke_ends_m[0], 0.65);
    EXPECT_DOUBLE_EQ(leg.stroke_ends_m[1], 0.95);
  }
}

TEST(IioPotentiometersConfig, RawCalibrationAndSysfsScaleNeedNoConfiguredScale) {
  const IioPotentiometersConfig config = ParseIioPotentiometersConfig(
      Yaml(Leg(1, "raw_at_ends: [205, 3890]"), "", "  scale_source: sysfs\n"), "pots.yaml");
  EXPECT_EQ(config.scale_source, IioScaleSource::kSysfs);
  EXPECT_EQ(config.legs[0].unit, IioCalibrationUnit::kRaw);
  EXPECT_DOUBLE_EQ(config.legs[0].readings_at_ends[1], 3890.0);
}

TEST(IioPotentiometersConfig, EachErrorNamesTheFileLineAndKey) {
  EXPECT_NO_THROW((void)ParseIioPotentiometersConfig(Yaml(), "pots.yaml"));
  // Line 11 is leg 1's line.
  {
    const std::string what =
        ErrorOf(Yaml(Leg(1, "raw_at_ends: [205, 3890], volts_at_ends_V: [0.1, 3]")));
    EXPECT_NE(what.find("pots.yaml:11: potentiometers_iio.leg1.volts_at_ends_V"),
              std::string::npos) << what;
    EXPECT_NE(what.find("exactly one of"), std::string::npos) << what;
  }
  {
    const std::string what = ErrorOf(Yaml(
        "  leg1: {device: 0-0050, channel: voltage0, stroke_ends_m: [0.65, 0.95], "
        "volts_at_ends_V: [0.165, 3.135]}\n"));
    EXPECT_NE(what.find("potentiometers_iio.leg1.channel"), std::string::npos) << what;
    EXPECT_NE(what.find("in_voltage0_raw"), std::string::npos) << what;
  }
  {
    const std::string what = ErrorOf(Yaml(Leg(1, "raw_at_ends: [205, 5000]")));
    EXPECT_NE(what.find("potentiometers_iio.leg1.raw_at_ends"), std::string::npos) << what;
  }
  {
    // rail_margin_raw is 8: code 4090 is at the rail.
    const std::string what = ErrorOf(Yaml(Leg(1, "raw_at_ends: [205, 4090]")));
    EXPECT_NE(what.find("pots.yaml:11: potentiometers_iio.leg1.raw_at_ends"), std::string::npos)
        << what;
    EXPECT_NE(what.find("rail"), std::string::npos) << what;
  }
  {
    // Millimetres where metres belong: past the hard bound.
    const std::string what = ErrorOf(Yaml(
        "  leg1: {device: 0-0050, channel: in_voltage_raw, stroke_ends_m: [650, 950], "
        "volts_at_ends_V: [0.165, 3.135]}\n"));
    EXPECT_NE(what.find("pots.yaml:11: potentiometers_iio.leg1.stroke_ends_m"),
              std::string::npos) << what;
  }
  {
    const std::string what = ErrorOf(Yaml("", "  range_margin_m_typo: 1\n"));
    EXPECT_NE(what.find("potentiometers_iio.range_margin_m_typo"), std::string::npos) << what;
  }
  {
    const std::string what = ErrorOf(Yaml("", "", "  scale_source: sysfs\n  offset_raw: 3\n"));
    EXPECT_NE(what.find("potentiometers_iio.offset_raw"), std::string::npos) << what;
  }
  {
    const std::string what = ErrorOf(Yaml("", "", "  scale_source: configured\n"));
    EXPECT_NE(what.find("potentiometers_iio.scale_mV_per_raw"), std::string::npos) << what;
  }
  {
    std::string yaml = Yaml();
    yaml.erase(yaml.find("  leg6:"));
    const std::string what = ErrorOf(yaml);
    EXPECT_NE(what.find("potentiometers_iio.leg6"), std::string::npos) << what;
  }
  {
    std::string yaml = Yaml();
    yaml.replace(yaml.find("frozen_travel_m: 0.01"), 21, "frozen_travel_m: 0");
    const std::string what = ErrorOf(yaml);
    EXPECT_NE(what.find("pots.yaml:6: potentiometers_iio.frozen_travel_m"), std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace teleop::master::hw

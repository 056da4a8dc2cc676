#include "teleop/master/hw/iio_potentiometers_config.hpp"

#include <cmath>
#include <regex>
#include <utility>
#include <vector>

namespace teleop::master::hw {
namespace {

// Hard bounds. Wide enough for any hexapod and ADC a site may have, narrow enough to catch a
// value in the wrong unit (mm for m, V for mV).
constexpr long long kRawLimit = 1LL << 24;           // a 24-bit ADC's codes, signed
constexpr double kMinStrokeEnd_m = 0.05;
constexpr double kMaxStrokeEnd_m = 5.0;
constexpr double kMinCalibrationSpan_m = 0.001;
constexpr double kMaxVolts_V = 50.0;
constexpr double kMaxRangeMargin_m = 0.05;
constexpr double kMaxFrozenTravel_m = 0.1;
constexpr long long kMaxFrozenReads = 100000;
constexpr double kMaxScale_mV_per_raw = 1000.0;

std::array<double, 2> Pair(ConfigMap& map, std::string_view key, NumberRange range) {
  const std::vector<double> values = map.Numbers(key, 2, range);
  return {values[0], values[1]};
}

IioChannelConfig ReadLeg(ConfigMap leg_map, const IioPotentiometersConfig& config) {
  IioChannelConfig leg;
  leg.device = leg_map.String("device");
  if (leg.device.empty()) {
    leg_map.Fail("device", "must name an IIO device (its name, iio:deviceN or a sysfs path)");
  }
  leg.channel = leg_map.String("channel");
  // The kernel's naming of a channel's raw attribute: in_<type>[<index>][-<type><index>]_raw.
  static const std::regex kChannelPattern{"in_[a-z]+[0-9]*(-[a-z]+[0-9]*)?_raw"};
  if (!std::regex_match(leg.channel, kChannelPattern)) {
    leg_map.Fail("channel", "must be a raw attribute such as in_voltage0_raw, not '" +
                                leg.channel + "'");
  }
  leg.stroke_ends_m =
      Pair(leg_map, "stroke_ends_m", NumberRange::Closed(kMinStrokeEnd_m, kMaxStrokeEnd_m));
  if (std::abs(leg.stroke_ends_m[1] - leg.stroke_ends_m[0]) < kMinCalibrationSpan_m) {
    leg_map.Fail("stroke_ends_m", "the two lengths must be at least 1 mm apart");
  }
  const bool has_raw = leg_map.Has("raw_at_ends");
  const bool has_volts = leg_map.Has("volts_at_ends_V");
  if (has_raw == has_volts) {
    leg_map.Fail(has_raw ? "volts_at_ends_V" : "raw_at_ends",
                 "give exactly one of raw_at_ends (codes) and volts_at_ends_V");
  }
  if (has_raw) {
    leg.unit = IioCalibrationUnit::kRaw;
    leg.readings_at_ends =
        Pair(leg_map, "raw_at_ends",
             NumberRange::Closed(static_cast<double>(config.adc_min_raw),
                                 static_cast<double>(config.adc_max_raw)));
    if (std::abs(leg.readings_at_ends[1] - leg.readings_at_ends[0]) < 1.0) {
      leg_map.Fail("raw_at_ends", "the two readings must be at least one code apart");
    }
    // The stroke's ends must read as positions, not as the open wire's rail.
    for (const double raw : leg.readings_at_ends) {
      if (raw <= static_cast<double>(config.adc_min_raw + config.rail_margin_raw) ||
          raw >= static_cast<double>(config.adc_max_raw - config.rail_margin_raw)) {
        leg_map.Fail("raw_at_ends", "a reading within rail_margin_raw of the ADC's ends would "
                                    "read as a rail fault at the stroke's end");
      }
    }
  } else {
    leg.unit = IioCalibrationUnit::kVolts;
    leg.readings_at_ends =
        Pair(leg_map, "volts_at_ends_V", NumberRange::Closed(-kMaxVolts_V, kMaxVolts_V));
    if (leg.readings_at_ends[1] == leg.readings_at_ends[0]) {
      leg_map.Fail("volts_at_ends_V", "the two readings must differ");
    }
  }
  leg_map.Finish();
  return leg;
}

}  // namespace

IioPotentiometersConfig ReadIioPotentiometersConfig(ConfigMap& block) {
  IioPotentiometersConfig config;
  config.adc_min_raw = static_cast<long>(block.Integer("adc_min_raw", -kRawLimit, kRawLimit));
  config.adc_max_raw = static_cast<long>(block.Integer("adc_max_raw", -kRawLimit, kRawLimit));
  if (config.adc_max_raw - config.adc_min_raw < 15) {
    block.Fail("adc_max_raw", "must be at least 15 codes above adc_min_raw (a 4-bit ADC)");
  }
  config.rail_margin_raw = static_cast<long>(
      block.Integer("rail_margin_raw", 0, (config.adc_max_raw - config.adc_min_raw) / 8));
  config.range_margin_m =
      block.Number("range_margin_m", NumberRange::Closed(0.0, kMaxRangeMargin_m));
  config.frozen_travel_m = block.Number(
      "frozen_travel_m", {0.0, kMaxFrozenTravel_m, /*min_exclusive=*/true, false});
  config.frozen_min_reads =
      static_cast<int>(block.Integer("frozen_min_reads", 1, kMaxFrozenReads));
  const std::string scale_source = block.Choice("scale_source", {"sysfs", "configured"});
  config.scale_source =
      scale_source == "sysfs" ? IioScaleSource::kSysfs : IioScaleSource::kConfigured;
  if (config.scale_source == IioScaleSource::kConfigured) {
    config.scale_mV_per_raw = block.Number(
        "scale_mV_per_raw", {0.0, kMaxScale_mV_per_raw, /*min_exclusive=*/true, false});
    config.offset_raw = block.Number(
        "offset_raw",
        NumberRange::Closed(-static_cast<double>(kRawLimit), static_cast<double>(kRawLimit)));
  } else if (block.Has("scale_mV_per_raw") || block.Has("offset_raw")) {
    block.Fail(block.Has("scale_mV_per_raw") ? "scale_mV_per_raw" : "offset_raw",
               "only with scale_source: configured (sysfs gives the scale and offset)");
  }
  for (int i = 0; i < kLegCount; ++i) {
    config.legs[static_cast<std::size_t>(i)] =
        ReadLeg(block.Map("leg" + std::to_string(i + 1)), config);
  }
  block.Finish();
  return config;
}

namespace {

IioPotentiometersConfig ReadFile(ConfigMap file) {
  ConfigMap block = file.Map("potentiometers_iio");
  IioPotentiometersConfig config = ReadIioPotentiometersConfig(block);
  file.Finish();
  return config;
}

}  // namespace

IioPotentiometersConfig LoadIioPotentiometersConfig(const std::filesystem::path& path) {
  return ReadFile(ConfigMap::LoadFile(path));
}

IioPotentiometersConfig ParseIioPotentiometersConfig(std::string_view yaml_text,
                                                     std::string source_name) {
  return ReadFile(ConfigMap::LoadString(yaml_text, std::move(source_name)));
}

}  // namespace teleop::master::hw

// IioPotentiometers against a fake sysfs tree in a temporary folder: the kernel's file names
// (iio:deviceN/name, in_voltage_raw, in_voltage0_raw, in_voltage[0]_scale, ..._offset), the
// values written as the kernel prints them. The reader opens the files once and pread()s them,
// so rewriting a file in place is a new conversion result.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "allocation_counter.hpp"
#include "fake_iio_sysfs.hpp"

#include "teleop/core/config_reader.hpp"
#include "teleop/master/hw/iio_potentiometers.hpp"
#include "teleop/master/hw/iio_potentiometers_config.hpp"

namespace teleop::master::hw {
namespace {

namespace fs = std::filesystem;
using test_support::FakeIio;
using test_support::WriteFile;

// Raw calibration: 0.65 m at code 205, 0.95 m at code 3890 (the sample's 5 %..95 % wiring).
IioPotentiometersConfig RawConfig() {
  IioPotentiometersConfig config;
  config.adc_min_raw = 0;
  config.adc_max_raw = 4095;
  config.rail_margin_raw = 8;
  config.range_margin_m = 0.003;
  config.frozen_travel_m = 0.01;
  config.frozen_min_reads = 20;
  for (int i = 0; i < kLegCount; ++i) {
    IioChannelConfig& leg = config.legs[static_cast<std::size_t>(i)];
    leg.device = "0-005" + std::to_string(i);
    leg.channel = "in_voltage_raw";
    leg.stroke_ends_m = {0.65, 0.95};
    leg.readings_at_ends = {205.0, 3890.0};
    leg.unit = IioCalibrationUnit::kRaw;
  }
  return config;
}

constexpr double kStep_m = 0.3 / (3890.0 - 205.0);

TEST(IioPotentiometers, RawCalibrationMapsCodesToLegLengthsEndToEnd) {
  FakeIio iio;
  IioPotentiometers pots{RawConfig(), iio.root()};
  const std::array<long, kLegCount> raws{205, 3890, 2048, 1000, 3000, 206};
  for (int i = 0; i < kLegCount; ++i) iio.SetRaw(i, raws[static_cast<std::size_t>(i)]);
  PotentiometerReading reading;
  pots.Read(reading);
  for (int i = 0; i < kLegCount; ++i) {
    const double raw = static_cast<double>(raws[static_cast<std::size_t>(i)]);
    EXPECT_TRUE(reading.valid[static_cast<std::size_t>(i)]) << pots.DescribeFaults();
    EXPECT_NEAR(reading.lengths_m[i], 0.65 + (raw - 205.0) * kStep_m, 1e-12) << "leg " << i + 1;
    EXPECT_EQ(pots.status(i), IioChannelStatus::kOk);
  }
  EXPECT_NEAR(reading.lengths_m[0], 0.65, 1e-12);
  EXPECT_NEAR(reading.lengths_m[1], 0.95, 1e-12);
  EXPECT_NEAR(pots.RawOfLength(2, pots.LengthOfRaw(2, 1234.0)), 1234.0, 1e-9);
}

TEST(IioPotentiometers, ReversedCalibrationReadsLongerAtLowerCodes) {
  FakeIio iio;
  IioPotentiometersConfig config = RawConfig();
  config.legs[3].readings_at_ends = {3890.0, 205.0};  // wired the other way round
  IioPotentiometers pots{config, iio.root()};
  iio.SetRaw(3, 205);
  PotentiometerReading reading;
  pots.Read(reading);
  EXPECT_NEAR(reading.lengths_m[3], 0.95, 1e-12);
}

TEST(IioPotentiometers, VoltsCalibrationUsesTheChannelsScaleAndOffsetFromSysfs) {
  FakeIio iio;
  IioPotentiometersConfig config = RawConfig();
  config.scale_source = IioScaleSource::kSysfs;
  for (IioChannelConfig& leg : config.legs) {
    leg.unit = IioCalibrationUnit::kVolts;
    leg.readings_at_ends = {0.165, 3.135};
  }
  // Leg 1: the type-shared scale only. Leg 2: its own indexed channel, whose own scale wins
  // over the shared one, and an offset.
  for (int i = 0; i < kLegCount; ++i) {
    WriteFile(iio.Device(i) / "in_voltage_scale", "0.805664062\n");
  }
  config.legs[1].channel = "in_voltage0_raw";
  WriteFile(iio.Device(1) / "in_voltage0_scale", "0.5\n");
  WriteFile(iio.Device(1) / "in_voltage_offset", "-100\n");
  iio.SetRaw(1, 3000, "in_voltage0_raw");
  iio.SetRaw(0, 2048);
  IioPotentiometers pots{config, iio.root()};
  PotentiometerReading reading;
  pots.Read(reading);

  const auto length_of_volts = [](double volts) {
    return 0.65 + (volts - 0.165) * 0.3 / (3.135 - 0.165);
  };
  EXPECT_TRUE(reading.valid[0] && reading.valid[1]) << pots.DescribeFaults();
  EXPECT_NEAR(reading.lengths_m[0], length_of_volts(2048 * 0.805664062e-3), 1e-12);
  EXPECT_NEAR(reading.lengths_m[1], length_of_volts((3000 - 100) * 0.5e-3), 1e-12);
}

TEST(IioPotentiometers, AnOffsetThatIsThereButUnreadableIsASetupError) {
  FakeIio iio;
  IioPotentiometersConfig config = RawConfig();
  config.scale_source = IioScaleSource::kSysfs;
  for (IioChannelConfig& leg : config.legs) {
    leg.unit = IioCalibrationUnit::kVolts;
    leg.readings_at_ends = {0.165, 3.135};
  }
  for (int i = 0; i < kLegCount; ++i) WriteFile(iio.Device(i) / "in_voltage_scale", "0.8\n");
  // A folder opens but does not read (EISDIR): an attribute whose show() fails.
  fs::create_directory(iio.Device(3) / "in_voltage_offset");
  try {
    IioPotentiometers pots{config, iio.root()};
    FAIL() << "an unreadable offset must not be taken as 0";
  } catch (const IioSetupError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("leg 4: cannot read " + (iio.Device(3) / "in_voltage_offset").string()),
              std::string::npos) << what;
  }
}

TEST(IioPotentiometers, ConfiguredScaleAndOffsetStandInForAnUnreadableSysfsScale) {
  FakeIio iio;  // no scale files at all, as the ADC121C without a regulator
  IioPotentiometersConfig config = RawConfig();
  config.scale_source = IioScaleSource::kConfigured;
  config.scale_mV_per_raw = 3300.0 / 4096.0;
  config.offset_raw = 2.0;
  for (IioChannelConfig& leg : config.legs) {
    leg.unit = IioCalibrationUnit::kVolts;
    leg.readings_at_ends = {0.165, 3.135};
  }
  IioPotentiometers pots{config, iio.root()};
  iio.SetRaw(4, 1998);
  PotentiometerReading reading;
  pots.Read(reading);
  EXPECT_NEAR(reading.lengths_m[4], 0.65 + (2000 * 3.3 / 4096 - 0.165) * 0.3 / 2.97, 1e-12);

  config.scale_source = IioScaleSource::kSysfs;
  try {
    IioPotentiometers unreadable{config, iio.root()};
    FAIL() << "a volts calibration without a readable scale must not start";
  } catch (const IioSetupError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("leg 1"), std::string::npos) << what;
    EXPECT_NE(what.find((iio.Device(0) / "in_voltage_scale").string()), std::string::npos)
        << what;
    EXPECT_NE(what.find("scale_source: configured"), std::string::npos) << what;
  }
}

TEST(IioPotentiometers, DevicesAreFoundByNameByDeviceFolderAndByPath) {
  FakeIio iio;
  IioPotentiometersConfig config = RawConfig();
  config.legs[1].device = "iio:device1";
  config.legs[2].device = iio.Device(2).string();
  // Leg 4 reads device 5's channel: naming follows the `name` attribute, not the folder order.
  config.legs[3].device = "0-0055";
  iio.SetRaw(5, 3000);
  iio.SetRaw(2, 1000);
  IioPotentiometers pots{config, iio.root()};
  PotentiometerReading reading;
  pots.Read(reading);
  EXPECT_NEAR(reading.lengths_m[3], 0.65 + (3000 - 205) * kStep_m, 1e-12);
  EXPECT_NEAR(reading.lengths_m[2], 0.65 + (1000 - 205) * kStep_m, 1e-12);
  EXPECT_NE(pots.DescribeChannel(3).find("leg 4 (device '0-0055' at " +
                                         iio.Device(5).string() + ", channel in_voltage_raw)"),
            std::string::npos)
      << pots.DescribeChannel(3);
}

std::string SetupError(const IioPotentiometersConfig& config, const fs::path& root) {
  try {
    IioPotentiometers pots{config, root};
  } catch (const IioSetupError& error) {
    return error.what();
  }
  return "";
}

TEST(IioPotentiometers, AMissingDeviceOrChannelIsASetupErrorNamingTheLegAndPath) {
  FakeIio iio;
  IioPotentiometersConfig config = RawConfig();
  config.legs[4].device = "0-0057";
  std::string what = SetupError(config, iio.root());
  EXPECT_NE(what.find("leg 5: no IIO device named '0-0057' in " + iio.root().string()),
            std::string::npos) << what;
  EXPECT_NE(what.find("iio:device0 '0-0050'"), std::string::npos) << what;

  config = RawConfig();
  config.legs[2].device = "iio:device9";
  what = SetupError(config, iio.root());
  EXPECT_NE(what.find("leg 3: IIO device " + (iio.root() / "iio:device9").string() +
                      " does not exist"), std::string::npos) << what;

  config = RawConfig();
  config.legs[5].channel = "in_voltage3_raw";
  what = SetupError(config, iio.root());
  EXPECT_NE(what.find("leg 6: cannot open " + (iio.Device(5) / "in_voltage3_raw").string()),
            std::string::npos) << what;

  WriteFile(iio.Device(4) / "name", "0-0050\n");
  what = SetupError(RawConfig(), iio.root());
  EXPECT_NE(what.find("leg 1: IIO device name '0-0050' is not unique"), std::string::npos)
      << what;

  what = SetupError(RawConfig(), iio.root() / "absent");
  EXPECT_NE(what.find("cannot list IIO devices in " + (iio.root() / "absent").string()),
            std::string::npos) << what;
}

TEST(IioPotentiometers, ReadingsAtTheAdcRailsAreFaultsNamingTheChannel) {
  FakeIio iio;
  IioPotentiometers pots{RawConfig(), iio.root()};
  iio.SetRaw(1, 0);     // open wire: the low rail
  iio.SetRaw(4, 4090);  // within the margin of 4095
  iio.SetRaw(5, 4086);  // just outside the margin: plausible, though beyond the stroke
  PotentiometerReading reading;
  pots.Read(reading);
  EXPECT_FALSE(reading.valid[1]);
  EXPECT_FALSE(reading.valid[4]);
  EXPECT_EQ(pots.status(1), IioChannelStatus::kAtRail);
  EXPECT_EQ(pots.status(4), IioChannelStatus::kAtRail);
  EXPECT_EQ(pots.status(5), IioChannelStatus::kOutOfRange);
  EXPECT_TRUE(reading.valid[0]);
  const std::string report = pots.DescribeFaults();
  EXPECT_NE(report.find("leg 2 (device '0-0051' at " + iio.Device(1).string() +
                        ", channel in_voltage_raw): at the ADC's rail (raw 0;"),
            std::string::npos) << report;
  EXPECT_NE(report.find("leg 5 (device '0-0054'"), std::string::npos) << report;
  EXPECT_EQ(report.find("leg 1 "), std::string::npos) << report;
}

TEST(IioPotentiometers, ALengthPastTheCalibratedStrokeByMoreThanTheMarginIsOutOfRange) {
  FakeIio iio;
  IioPotentiometers pots{RawConfig(), iio.root()};
  const auto raw_at = [](double length_m) {
    return static_cast<long>(std::lround(205.0 + (length_m - 0.65) / kStep_m));
  };
  iio.SetRaw(0, raw_at(0.65 - 0.0029));  // within the 3 mm margin
  iio.SetRaw(2, raw_at(0.65 - 0.0032));  // beyond it
  iio.SetRaw(3, raw_at(0.95 + 0.0032));
  PotentiometerReading reading;
  pots.Read(reading);
  EXPECT_TRUE(reading.valid[0]) << pots.DescribeFaults();
  EXPECT_EQ(pots.status(2), IioChannelStatus::kOutOfRange);
  EXPECT_EQ(pots.status(3), IioChannelStatus::kOutOfRange);
  EXPECT_NEAR(pots.first_fault(3).length_m, 0.9532, kStep_m);
  const std::string report = pots.DescribeFaults();
  EXPECT_NE(report.find("leg 3 (device '0-0052' at " + iio.Device(2).string() +
                        ", channel in_voltage_raw): out of range"),
            std::string::npos) << report;
  EXPECT_NE(report.find("leg 4 (device '0-0053'"), std::string::npos) << report;
}

TEST(IioPotentiometers, AMalformedOrEmptyReadIsAReadErrorAndTheLastGoodLengthIsKept) {
  FakeIio iio;
  IioPotentiometers pots{RawConfig(), iio.root()};
  iio.SetRaw(2, 1000);
  PotentiometerReading reading;
  pots.Read(reading);
  const double good_m = reading.lengths_m[2];
  ASSERT_TRUE(reading.valid[2]);

  WriteFile(iio.Device(2) / "in_voltage_raw", "12x\n");
  pots.Read(reading);
  EXPECT_FALSE(reading.valid[2]);
  EXPECT_EQ(pots.status(2), IioChannelStatus::kReadError);
  EXPECT_EQ(reading.lengths_m[2], good_m);

  // A channel that reads nothing: what a device whose attribute went empty gives.
  WriteFile(iio.Device(2) / "in_voltage_raw", "");
  pots.Read(reading);
  EXPECT_EQ(pots.status(2), IioChannelStatus::kReadError);
  const std::string report = pots.DescribeFaults();
  EXPECT_NE(report.find("leg 3 (device '0-0052' at " + iio.Device(2).string() +
                        ", channel in_voltage_raw): read error (no number read)"),
            std::string::npos) << report;
}

TEST(IioPotentiometers, ADeviceThatDisappearsMidRunFaultsItsLegAndTheOthersReadOn) {
  FakeIio iio;
  IioPotentiometers pots{RawConfig(), iio.root()};
  PotentiometerReading reading;
  pots.Read(reading);
  ASSERT_TRUE(reading.valid[4]);
  // The device's folder goes and its attribute with it; an open regular file would keep
  // its old text, so the attribute is emptied first, as a removed sysfs node reads no value.
  // (The kernel's own ENODEV of an unbound device is tested in user-mode Linux.)
  WriteFile(iio.Device(4) / "in_voltage_raw", "");
  fs::remove_all(iio.Device(4));
  for (int cycle = 0; cycle < 3; ++cycle) pots.Read(reading);
  EXPECT_FALSE(reading.valid[4]);
  EXPECT_EQ(pots.status(4), IioChannelStatus::kReadError);
  for (int i : {0, 1, 2, 3, 5}) EXPECT_TRUE(reading.valid[static_cast<std::size_t>(i)]);
  EXPECT_NE(pots.DescribeFaults().find("leg 5 (device '0-0054'"), std::string::npos);
}

TEST(IioPotentiometers, AValueThatStaysPutWhileItsCommandedLengthMovesIsFrozen) {
  FakeIio iio;
  IioPotentiometers pots{RawConfig(), iio.root()};
  PotentiometerReading reading;
  kinematics::LegLengths commanded = kinematics::LegLengths::Constant(0.8);
  // At rest every channel reads one value for ever, and that is no fault.
  for (int cycle = 0; cycle < 500; ++cycle) {
    pots.SetCommandedLengths(commanded);
    pots.Read(reading);
  }
  for (int i = 0; i < kLegCount; ++i) ASSERT_EQ(pots.status(i), IioChannelStatus::kOk);

  // Then legs 2 and 6 are commanded out at 1.5 mm a cycle. Leg 2's channel follows; leg 6's
  // changes once, on the first cycle, and then stays put.
  int frozen_at = -1;
  for (int cycle = 1; cycle <= 40 && frozen_at < 0; ++cycle) {
    commanded[1] += 0.0015;
    commanded[5] += 0.0015;
    iio.SetRaw(1, std::lround(205.0 + (commanded[1] - 0.65) / kStep_m));
    if (cycle == 1) iio.SetRaw(5, 2049);
    pots.SetCommandedLengths(commanded);
    pots.Read(reading);
    if (pots.status(5) == IioChannelStatus::kFrozen) frozen_at = cycle;
  }
  // Past 10 mm of travel from the 8th cycle on, but frozen only after 20 unchanged reads.
  EXPECT_EQ(frozen_at, 21);
  EXPECT_FALSE(reading.valid[5]);
  EXPECT_TRUE(reading.valid[1]) << pots.DescribeFaults();
  const std::string report = pots.DescribeFaults();
  EXPECT_NE(report.find("leg 6 (device '0-0055' at " + iio.Device(5).string() +
                        ", channel in_voltage_raw): frozen (raw 2049 unchanged while the "
                        "commanded length moved 30 mm)"),
            std::string::npos) << report;

  // A channel that has read one value at rest is frozen as soon as its command has moved
  // far enough: the unchanged reads at rest count.
  IioPotentiometers rested{RawConfig(), iio.root()};
  commanded.setConstant(0.8);
  for (int cycle = 0; cycle < 50; ++cycle) {
    rested.SetCommandedLengths(commanded);
    rested.Read(reading);
  }
  int rested_frozen_at = -1;
  for (int cycle = 1; cycle <= 40 && rested_frozen_at < 0; ++cycle) {
    commanded[0] += 0.0015;
    rested.SetCommandedLengths(commanded);
    rested.Read(reading);
    if (rested.status(0) == IioChannelStatus::kFrozen) rested_frozen_at = cycle;
  }
  EXPECT_EQ(rested_frozen_at, 7);  // 10.5 mm

  // The channel moves again: it reads valid, and the latched fault stays for the report.
  commanded[5] += 0.0015;
  iio.SetRaw(5, 2100);
  pots.SetCommandedLengths(commanded);
  pots.Read(reading);
  EXPECT_TRUE(reading.valid[5]);
  EXPECT_EQ(pots.first_fault(5).status, IioChannelStatus::kFrozen);
  pots.ClearFaults();
  EXPECT_EQ(pots.DescribeFaults(), "");
}

TEST(IioPotentiometers, AShortCommandedMoveWithinNoiseIsNotFrozen) {
  FakeIio iio;
  IioPotentiometers pots{RawConfig(), iio.root()};
  PotentiometerReading reading;
  kinematics::LegLengths commanded = kinematics::LegLengths::Constant(0.8);
  // 100 reads while the commanded length oscillates by 5 mm: less than frozen_travel_m.
  for (int cycle = 0; cycle < 100; ++cycle) {
    commanded[0] = 0.8 + 0.005 * std::sin(0.1 * cycle);
    pots.SetCommandedLengths(commanded);
    pots.Read(reading);
    ASSERT_EQ(pots.status(0), IioChannelStatus::kOk) << "cycle " << cycle;
  }
  // Without commanded lengths at all there is nothing to judge by.
  IioPotentiometers uncommanded{RawConfig(), iio.root()};
  for (int cycle = 0; cycle < 100; ++cycle) uncommanded.Read(reading);
  EXPECT_EQ(uncommanded.status(0), IioChannelStatus::kOk);
}

TEST(IioPotentiometers, ReadAllocatesNothingOnGoodOrFaultedChannels) {
  FakeIio iio;
  IioPotentiometers pots{RawConfig(), iio.root()};
  iio.SetRaw(1, 0);                                      // at a rail
  WriteFile(iio.Device(2) / "in_voltage_raw", "oops\n");  // read error
  PotentiometerReading reading;
  kinematics::LegLengths commanded = kinematics::LegLengths::Constant(0.8);
  pots.Read(reading);
  const long before = teleop::testing::AllocationCount();
  for (int cycle = 0; cycle < 1000; ++cycle) {
    commanded[5] += 0.0001;  // leg 6 turns frozen on the way
    pots.SetCommandedLengths(commanded);
    pots.Read(reading);
  }
  EXPECT_EQ(teleop::testing::AllocationCount(), before);
  EXPECT_EQ(pots.status(5), IioChannelStatus::kFrozen);
  EXPECT_EQ(pots.status(1), IioChannelStatus::kAtRail);
  EXPECT_EQ(pots.status(2), IioChannelStatus::kReadError);
}

TEST(IioPotentiometers, TheFactoryLoadsTheConfigurationAndOpensTheChannels) {
  FakeIio iio;
  PotentiometerReading reading;
  const std::unique_ptr<IioPotentiometers> pots = MakeIioPotentiometers(
      fs::path{TELEOP_SOURCE_DIR} / "deploy/config/potentiometers_iio.yaml", iio.root());
  iio.SetRaw(0, 205);
  pots->Read(reading);
  // The sample: 3300 mV over 4096 codes, 0.165 V at 0.65 m, 3.135 V at 0.95 m.
  EXPECT_NEAR(reading.lengths_m[0], 0.65 + (205 * 3.3 / 4096 - 0.165) * 0.3 / 2.97, 1e-12);
  EXPECT_TRUE(reading.valid[0]);
}

}  // namespace
}  // namespace teleop::master::hw

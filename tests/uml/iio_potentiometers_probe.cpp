// The IIO potentiometers against six real kernel ADCs (i2c-stub + ti-adc081c) inside
// user-mode Linux; iio_potentiometers_test.sh drives it. Sub-commands:
//   raws CONFIG PLATFORM CASE    the six raw codes that read the potentiometer lengths of test
//                                pose CASE through CONFIG's calibration (for i2cset)
//   check CONFIG PLATFORM CASE   reads the six ADCs, solves forward kinematics on the
//                                potentiometer hexapod and checks that the lengths read, and
//                                those of the solved pose, are within one ADC step of the set
//                                ones; prints a table; also the actuated legs homing would take
//   rail CONFIG LEG              leg LEG (1..6) reads at a rail, named in the report
//   gone CONFIG ADDRESS LEG      removes the I2C device at ADDRESS while the channels are open:
//                                leg LEG reads "device gone", the others read on
//   sysfs-scale CONFIG           a volts calibration with scale_source: sysfs fails to start,
//                                naming in_voltage_scale and the kernel's error
// Exit status 0 when the check holds, 1 when not, 2 for a usage or setup error.

#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <string>

#include "teleop/kinematics/forward_kinematics.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"
#include "teleop/master/hw/iio_potentiometers.hpp"
#include "teleop/master/hw/iio_potentiometers_config.hpp"
#include "teleop/master/platform_config.hpp"

namespace {

using teleop::kLegCount;
using teleop::kinematics::LegLengths;
using teleop::kinematics::PoseVector;
using teleop::master::hw::IioChannelStatus;
using teleop::master::hw::IioPotentiometers;
using teleop::master::hw::PotentiometerReading;

PoseVector TestPose(int index) {
  PoseVector pose;
  switch (index) {
    case 0: pose << 0.0, 0.0, 0.811586, 0.0, 0.0, 0.0; break;  // home
    case 1: pose << 0.05, -0.03, 0.85, 0.1, -0.05, 0.08; break;
    case 2: pose << -0.08, 0.06, 0.76, -0.12, 0.1, -0.2; break;
    case 3: pose << 0.0, 0.0, 0.93, 0.0, 0.0, 0.0; break;   // near the stroke's long end
    case 4: pose << 0.0, 0.0, 0.70, 0.0, 0.0, 0.0; break;   // near its short end
    default: throw std::runtime_error("no test pose " + std::to_string(index));
  }
  return pose;
}

LegLengths Legs(const teleop::kinematics::Hexapod& hexapod, const PoseVector& pose) {
  teleop::kinematics::LegSolution legs;
  teleop::kinematics::SolveInverseKinematics(hexapod, pose, legs);
  return legs.lengths_m;
}

int Raws(IioPotentiometers& pots, const teleop::master::PlatformConfig& platform, int index) {
  const LegLengths lengths = Legs(platform.potentiometers, TestPose(index));
  for (int i = 0; i < kLegCount; ++i) {
    if (lengths[i] < platform.potentiometers.min_length_m ||
        lengths[i] > platform.potentiometers.max_length_m) {
      std::cerr << "test pose " << index << " puts leg " << i + 1 << " outside the stroke\n";
      return 2;
    }
    std::cout << (i ? " " : "") << std::lround(pots.RawOfLength(i, lengths[i]));
  }
  std::cout << "\n";
  return 0;
}

int Check(IioPotentiometers& pots, const teleop::master::PlatformConfig& platform, int index) {
  const PoseVector pose = TestPose(index);
  const LegLengths set = Legs(platform.potentiometers, pose);
  PotentiometerReading reading;
  pots.Read(reading);
  int failures = 0;
  for (int i = 0; i < kLegCount; ++i) {
    if (!reading.valid[static_cast<std::size_t>(i)]) ++failures;
  }
  if (failures > 0) {
    std::cout << "FAIL: invalid channels:\n" << pots.DescribeFaults();
    return 1;
  }
  const teleop::kinematics::FkResult fk = teleop::kinematics::SolveForwardKinematics(
      platform.potentiometers, reading.lengths_m, platform.home);
  if (!fk.converged()) {
    std::cout << "FAIL: forward kinematics did not converge\n";
    return 1;
  }
  const LegLengths fk_lengths = Legs(platform.potentiometers, fk.pose);
  const LegLengths actuators_set = Legs(platform.actuators, pose);
  const LegLengths actuators_fk = Legs(platform.actuators, fk.pose);
  std::printf("pose %d [%g %g %g %g %g %g]: fk in %d iterations\n", index, pose[0], pose[1],
              pose[2], pose[3], pose[4], pose[5], fk.iterations);
  std::printf("  leg   set (m)    raw   read (m)   read-set (um)  fk-set (um)  step (um)"
              "  actuator set/homed (m)\n");
  for (int i = 0; i < kLegCount; ++i) {
    const double step_m = std::abs(pots.LengthOfRaw(i, 1.0) - pots.LengthOfRaw(i, 0.0));
    const double read_error_m = reading.lengths_m[i] - set[i];
    const double fk_error_m = fk_lengths[i] - set[i];
    const bool ok = std::abs(read_error_m) <= step_m && std::abs(fk_error_m) <= step_m;
    failures += ok ? 0 : 1;
    std::printf("  %d   %.6f  %5ld   %.6f   %+8.1f     %+8.1f    %6.1f    %.6f / %.6f%s\n",
                i + 1, set[i], pots.last_raw(i), reading.lengths_m[i], read_error_m * 1e6,
                fk_error_m * 1e6, step_m * 1e6, actuators_set[i], actuators_fk[i],
                ok ? "" : "  <- more than one ADC step");
  }
  std::printf("  pose error: %.1f um, %.1f urad; actuated legs homed within %.1f um\n",
              (fk.pose.head<3>() - pose.head<3>()).norm() * 1e6,
              (fk.pose.tail<3>() - pose.tail<3>()).cwiseAbs().maxCoeff() * 1e6,
              (actuators_fk - actuators_set).cwiseAbs().maxCoeff() * 1e6);
  return failures == 0 ? 0 : 1;
}

int Rail(IioPotentiometers& pots, int leg) {
  PotentiometerReading reading;
  pots.Read(reading);
  const std::string report = pots.DescribeFaults();
  std::cout << report;
  const std::string named = "leg " + std::to_string(leg) + " (device '0-005" +
                            std::to_string(leg - 1) + "'";
  return pots.status(leg - 1) == IioChannelStatus::kAtRail &&
                 !reading.valid[static_cast<std::size_t>(leg - 1)] &&
                 report.find(named) != std::string::npos
             ? 0
             : 1;
}

int Gone(IioPotentiometers& pots, const std::string& address, int leg) {
  PotentiometerReading reading;
  pots.Read(reading);
  for (int i = 0; i < kLegCount; ++i) {
    if (!reading.valid[static_cast<std::size_t>(i)]) {
      std::cout << "FAIL: before the removal:\n" << pots.DescribeFaults();
      return 1;
    }
  }
  {
    std::ofstream remove{"/sys/bus/i2c/devices/i2c-0/delete_device"};
    remove << address << "\n";
  }
  pots.Read(reading);
  const std::string report = pots.DescribeFaults();
  std::cout << report;
  int failures = 0;
  for (int i = 0; i < kLegCount; ++i) {
    const bool should_fail = i == leg - 1;
    if (reading.valid[static_cast<std::size_t>(i)] == should_fail) ++failures;
  }
  const std::string named = "leg " + std::to_string(leg) + " (device '0-005" +
                            std::to_string(leg - 1) + "'";
  if (pots.status(leg - 1) != IioChannelStatus::kDeviceGone ||
      report.find(named) == std::string::npos ||
      report.find("No such device") == std::string::npos) {
    ++failures;
  }
  return failures == 0 ? 0 : 1;
}

int SysfsScale(teleop::master::hw::IioPotentiometersConfig config) {
  config.scale_source = teleop::master::hw::IioScaleSource::kSysfs;
  try {
    IioPotentiometers pots{config};
  } catch (const teleop::master::hw::IioSetupError& error) {
    const std::string what = error.what();
    std::cout << what << "\n";
    return what.find("leg 1: cannot read the channel's scale") != std::string::npos &&
                   what.find("in_voltage_scale: Invalid argument") != std::string::npos
               ? 0
               : 1;
  }
  std::cout << "FAIL: started without a readable scale\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: iio_potentiometers_probe raws|check|rail|gone|sysfs-scale CONFIG ...\n";
    return 2;
  }
  const std::string command = argv[1];
  try {
    const auto config = teleop::master::hw::LoadIioPotentiometersConfig(argv[2]);
    if (command == "sysfs-scale") return SysfsScale(config);
    IioPotentiometers pots{config};
    if ((command == "raws" || command == "check") && argc == 5) {
      const auto platform = teleop::master::LoadPlatformConfig(argv[3]);
      const int index = std::stoi(argv[4]);
      return command == "raws" ? Raws(pots, platform, index) : Check(pots, platform, index);
    }
    if (command == "rail" && argc == 4) return Rail(pots, std::stoi(argv[3]));
    if (command == "gone" && argc == 5) return Gone(pots, argv[3], std::stoi(argv[4]));
  } catch (const std::exception& error) {
    std::cerr << "iio_potentiometers_probe: " << error.what() << "\n";
    return 2;
  }
  std::cerr << "iio_potentiometers_probe: bad arguments\n";
  return 2;
}

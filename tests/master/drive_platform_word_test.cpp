// `teleop-master drive` moves the platform only on the operator's word: `teleop-master home`,
// `engage`, `park` and `status` over the control channel against the real process on the
// simulated plant; drive on IIO potentiometers (a fake sysfs tree) homes from their readings
// and refuses to engage once a fault latched; a bad hardware.yaml is bad setup. DDS on the
// loopback profile, domains from the allocator; every wait has a deadline.

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dds_domain.hpp"
#include "scratch_dir.hpp"
#include "drive_process_support.hpp"
#include "fake_iio_sysfs.hpp"
#include "sample_messages.hpp"
#include "subprocess.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"
#include "teleop/master/hw/iio_potentiometers_config.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_setup.hpp"
#include "teleop/messages/platform_state.hpp"
#include "teleop/messages/vehicle_state.hpp"

namespace teleop::master {
namespace {

using namespace std::chrono_literals;
namespace m = teleop::messages;
namespace fs = std::filesystem;

constexpr std::uint32_t kVehicleId = 4;
constexpr std::uint32_t kPlatformId = 6;

using drive_test::Loopback;

using Answer = drive_test::TerminalResult;
Answer Send(const std::string& command, const std::string& socket) {
  return drive_test::Terminal({command}, socket);
}

constexpr auto Distance_m = drive_test::PositionFrom_m;
constexpr auto Angle_rad = drive_test::RotationFrom_rad;
kinematics::PoseVector ToPose(const m::PoseMessage& pose) {
  kinematics::PoseVector X;
  X << pose.x_m, pose.y_m, pose.z_m, pose.roll_rad, pose.pitch_rad, pose.yaw_rad;
  return X;
}

// The drive's platform states as a test reads them, with a vehicle that accelerates and turns
// left all the while (a cue that would tilt an engaged platform).
class Watch {
 public:
  explicit Watch(std::uint32_t domain) : participant_{Loopback(domain, "drive-word-test")} {
    vehicle_ = test::SampleMessage<m::VehicleState>();
    vehicle_.header.key = kVehicleId;
    vehicle_.specific_force_V_mps2 = {1.0, 0.5, 9.80665};
    vehicle_.angular_rate_V_radps = {0.0, 0.0, 0.0};
  }
  // Takes every state that arrived, publishing the vehicle's state meanwhile; calls `each` for
  // every state until it returns true (then returns true), for at most `timeout`.
  bool Until(test::Subprocess& drive, const std::function<bool(const m::PlatformState&)>& each,
             std::chrono::milliseconds timeout) {
    const auto give_up = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < give_up) {
      vehicle_writer_.Publish(vehicle_);
      dds::Received<m::PlatformState> received;
      while (states_.TryTake(received)) {
        latest = received.message;
        ++count;
        if (each(received.message)) return true;
      }
      drive.Drain(10ms);
    }
    return false;
  }

  m::PlatformState latest{};
  std::uint64_t count = 0;

 private:
  dds::Participant participant_;
  dds::Writer<m::VehicleState> vehicle_writer_{participant_};
  dds::Reader<m::PlatformState> states_{participant_, [] {
                                          dds::ReaderOptions options;
                                          options.key = kPlatformId;
                                          options.queue_capacity = 512;
                                          return options;
                                        }()};
  m::VehicleState vehicle_{};
};

// Given `drive` without --engage on the simulated plant (ideal potentiometers, so that their
// pose is the platform's true pose), when nobody gives a word for 150 platform states (3 s)
// while the vehicle accelerates, then the platform stays off and does not move; `home` parks
// it at home, where it stays for 100 states of the same cue; `engage` makes it follow the
// cue (it tilts); `park` brings it home; engaged again, SIGTERM parks it before the process
// exits 0, and the log says so.
TEST(DrivePlatformWord, ThePlatformMovesOnlyOnTheOperatorsWord) {
  const test::DdsDomain domain;
  const PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  const test::ScratchDir folder{"teleop_drive_word"};
  const std::string socket = (folder / "master.sock").string();
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(), "--vehicle-id",
                          std::to_string(kVehicleId), "--platform-id", std::to_string(kPlatformId),
                          "--ideal-sensors", "--control-socket", socket}};
  Watch watch{domain.Id()};
  ASSERT_TRUE(drive.WaitForOutput("parked until the operator's word", 40s)) << drive.Out()
                                                                           << drive.Err();
  std::optional<kinematics::PoseVector> rest;
  std::uint64_t moved = 0;
  std::uint64_t not_off = 0;
  const std::uint64_t start = watch.count;
  ASSERT_TRUE(watch.Until(
      drive,
      [&](const m::PlatformState& state) {
        if (!rest) rest = ToPose(state.X_AB_potentiometer);
        if (Distance_m(state.X_AB_potentiometer, *rest) > 1e-4) ++moved;
        if (state.mode != m::PlatformMode::kInit) ++not_off;
        return watch.count >= start + 150;
      },
      30s)) << drive.Out();
  EXPECT_EQ(not_off, 0U);
  EXPECT_EQ(moved, 0U);
  // It rests 50 mm below home, where it powered up.
  EXPECT_NEAR(rest->z(), config.home.z() - 0.05, 1e-3);
  const Answer idle = Send("status", socket);
  EXPECT_EQ(idle.status, 0) << idle.out;
  EXPECT_NE(idle.out.find("platform off (not homed), faults: none"), std::string::npos)
      << idle.out;
  const Answer nothing_to_park = Send("park", socket);
  EXPECT_NE(nothing_to_park.out.find("already parked (not homed"), std::string::npos)
      << nothing_to_park.out;

  const Answer home = Send("home", socket);
  EXPECT_EQ(home.status, 0) << home.out;
  EXPECT_NE(home.out.find("homing"), std::string::npos) << home.out;
  ASSERT_TRUE(watch.Until(
      drive, [&](const m::PlatformState& s) { return s.mode == m::PlatformMode::kParked; }, 40s))
      << drive.Out();
  EXPECT_LT(Distance_m(watch.latest.X_AB_potentiometer, config.home), 1e-3);
  const std::uint64_t parked_start = watch.count;
  moved = 0;
  std::uint64_t not_parked = 0;
  ASSERT_TRUE(watch.Until(
      drive,
      [&](const m::PlatformState& state) {
        if (Distance_m(state.X_AB_potentiometer, config.home) > 1e-3 ||
            Angle_rad(state.X_AB_potentiometer, config.home) > 1e-3) {
          ++moved;
        }
        if (state.mode != m::PlatformMode::kParked) ++not_parked;
        return watch.count >= parked_start + 100;
      },
      30s)) << drive.Out();
  EXPECT_EQ(moved, 0U);
  EXPECT_EQ(not_parked, 0U);

  const Answer engage = Send("engage", socket);
  EXPECT_EQ(engage.status, 0) << engage.out;
  EXPECT_NE(engage.out.find("engaging"), std::string::npos) << engage.out;
  // Accelerating and turning left: the platform tilts (pitches nose up, rolls left side up).
  const auto tilts = [&] {
    return watch.Until(
        drive,
        [&](const m::PlatformState& s) {
          return s.mode == m::PlatformMode::kRunning &&
                 Angle_rad(s.X_AB_potentiometer, config.home) > 0.01;
        },
        40s);
  };
  ASSERT_TRUE(tilts()) << drive.Out();
  const Answer again = Send("engage", socket);
  EXPECT_NE(again.out.find("already engaged"), std::string::npos) << again.out;
  const Answer engaged = Send("status", socket);
  EXPECT_NE(engaged.out.find("platform engaged, faults: none"), std::string::npos)
      << engaged.out;

  const Answer park = Send("park", socket);
  EXPECT_EQ(park.status, 0) << park.out;
  EXPECT_NE(park.out.find("parking to home"), std::string::npos) << park.out;
  ASSERT_TRUE(watch.Until(
      drive, [&](const m::PlatformState& s) { return s.mode == m::PlatformMode::kParked; }, 40s))
      << drive.Out();
  EXPECT_LT(Distance_m(watch.latest.X_AB_potentiometer, config.home), 1e-3);
  EXPECT_LT(Angle_rad(watch.latest.X_AB_potentiometer, config.home), 2e-3);

  // Stopping parks first.
  ASSERT_EQ(Send("engage", socket).status, 0);
  ASSERT_TRUE(tilts()) << drive.Out();
  ASSERT_EQ(::kill(drive.Pid(), SIGTERM), 0);
  const std::optional<int> code = drive.Wait(60s);
  ASSERT_TRUE(code.has_value()) << drive.Out() << drive.Err();
  EXPECT_EQ(*code, 0) << drive.Out();
  EXPECT_NE(drive.Out().find("stop requested: the platform is engaged; parking to home under "
                             "the parking limits before exiting"),
            std::string::npos)
      << drive.Out();
  EXPECT_NE(drive.Out().find("teleop-master drive: at rest after"), std::string::npos)
      << drive.Out();
  EXPECT_NE(drive.Out().find("parked at the end: yes"), std::string::npos) << drive.Out();
  // The last state published is parked at home.
  (void)watch.Until(drive, [](const m::PlatformState&) { return false; }, 500ms);
  EXPECT_EQ(watch.latest.mode, m::PlatformMode::kParked);
  EXPECT_LT(Distance_m(watch.latest.X_AB_potentiometer, config.home), 1e-3);
}

// A hardware.yaml of the source tree's with `potentiometers: iio` on the fake sysfs tree, and
// the source tree's potentiometers_iio.yaml (devices 0-0050..0-0055, 0.165 V..3.135 V over the
// 0.65..0.95 m stroke, 3300 mV / 4096 codes).
fs::path WriteIioHardware(const fs::path& dir, const fs::path& sysfs_root) {
  const fs::path source_config = fs::path{TELEOP_DEFAULT_PLATFORM_CONFIG}.parent_path();
  std::ifstream in{source_config / "hardware.yaml"};
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const auto replace = [&yaml](const std::string& from, const std::string& to) {
    const std::size_t at = yaml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    yaml.replace(at, from.size(), to);
  };
  replace("potentiometers: simulated", "potentiometers: iio");
  replace("config_file: potentiometers_iio.yaml",
          "config_file: " + (source_config / "potentiometers_iio.yaml").string());
  replace("sysfs_root: /sys/bus/iio/devices", "sysfs_root: " + sysfs_root.string());
  const fs::path path = dir / "hardware.yaml";
  std::ofstream{path} << yaml;
  return path;
}

// Given the fake IIO ADCs reading the potentiometer lengths of a pose 30 mm below home and
// 2 deg rolled (not where the simulated drives rest: the readings, not the simulation, tell
// the leg lengths), when `engage` is asked, then the drive homes from those readings: its
// potentiometer pose is that pose and the encoder pose starts there; as the readings stay put
// while the drives move, a fault latches and parks, and `engage` is refused naming it.
TEST(DrivePlatformWord, OnIioPotentiometersItHomesFromTheirReadings) {
  const test::DdsDomain domain;
  const PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  hw::test_support::FakeIio iio;
  const test::ScratchDir dir{"teleop_drive_iio"};
  const fs::path hardware = WriteIioHardware(dir.Path(), iio.root());
  kinematics::PoseVector read_pose = config.home;
  read_pose[2] -= 0.03;
  read_pose[3] += 2.0 * std::numbers::pi / 180.0;
  kinematics::LegSolution lengths;
  kinematics::SolveInverseKinematics(MakeControllerConfig(config).potentiometers, read_pose,
                                     lengths);
  for (int leg = 0; leg < 6; ++leg) {
    const double volts = 0.165 + (lengths.lengths_m[leg] - 0.65) / 0.3 * (3.135 - 0.165);
    iio.SetRaw(leg, std::lround(volts * 1000.0 / 0.8056640625));
  }
  const test::ScratchDir folder{"teleop_drive_iio"};
  const std::string socket = (folder / "master.sock").string();
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--hardware", hardware.string(),
                          "--domain", domain.Arg(), "--vehicle-id", std::to_string(kVehicleId),
                          "--platform-id", std::to_string(kPlatformId), "--control-socket",
                          socket}};
  Watch watch{domain.Id()};
  ASSERT_TRUE(drive.WaitForOutput("parked until the operator's word", 40s)) << drive.Out()
                                                                           << drive.Err();
  const Answer engage = Send("engage", socket);
  EXPECT_EQ(engage.status, 0) << engage.out;
  EXPECT_NE(engage.out.find("homing, then engaging"), std::string::npos) << engage.out;
  std::optional<m::PlatformState> homed;
  ASSERT_TRUE(watch.Until(
      drive,
      [&](const m::PlatformState& s) {
        if (!homed && s.mode != m::PlatformMode::kInit && s.mode != m::PlatformMode::kHoming) {
          homed = s;
        }
        return homed && s.latched_faults != 0 && s.mode == m::PlatformMode::kFault;
      },
      40s)) << drive.Out();
  // Homing took the readings: the potentiometer pose is the pose they were made for (one
  // 0.8 mV code is 81 um of leg), and the encoders started from it.
  EXPECT_LT(Distance_m(homed->X_AB_potentiometer, read_pose), 5e-4);
  EXPECT_LT(Angle_rad(homed->X_AB_potentiometer, read_pose), 1e-3);
  EXPECT_LT(Distance_m(homed->X_AB_encoder, read_pose), 5e-3);
  EXPECT_EQ(homed->latched_faults & kFaultHoming, 0U);
  const Answer refused = Send("engage", socket);
  EXPECT_EQ(refused.status, 1) << refused.out;
  EXPECT_NE(refused.out.find("refused: a fault is latched: "), std::string::npos)
      << refused.out;
  const Answer status = Send("status", socket);
  EXPECT_NE(status.out.find("platform parked, faults: "), std::string::npos) << status.out;
  EXPECT_EQ(status.out.find("faults: none"), std::string::npos) << status.out;

  ASSERT_EQ(::kill(drive.Pid(), SIGTERM), 0);
  const std::optional<int> code = drive.Wait(60s);
  ASSERT_TRUE(code.has_value()) << drive.Out() << drive.Err();
  EXPECT_EQ(*code, 1) << drive.Out();  // a fault latched: not a clean drive
}

// A bad hardware.yaml for drive is bad setup (exit 2) naming the file, the line and the key,
// before anything moves.
TEST(DrivePlatformWord, ABadHardwareFileIsBadSetupNamingFileLineAndKey) {
  const test::DdsDomain domain;
  const hw::test_support::FakeIio iio;
  const test::ScratchDir dir{"teleop_drive_iio"};
  const fs::path good = WriteIioHardware(dir.Path(), iio.root());
  std::stringstream text;
  text << std::ifstream{good}.rdbuf();
  struct Case {
    std::string from;
    std::string to;
    std::string key;
    std::string message;
  };
  const Case cases[] = {
      {"config_file: /", "config_file: /nonexistent/", "iio.config_file", "no such file"},
      {"sysfs_root: /", "sysfs_root: relative/", "iio.sysfs_root", "absolute path"},
      {"drives: simulated", "drives: simulatd", "drives", ""},
      {"potentiometers: iio", "potentiometers: canopen_adc", "potentiometers", "drives: canopen"},
      {"bitrate_bps: 1000000", "bitrate_bps: 1000000\n  bitrate_typo: 1", "canopen.bitrate_typo",
       "unknown key"},
  };
  for (const Case& c : cases) {
    std::string yaml = text.str();
    const std::size_t at = yaml.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    yaml.replace(at, c.from.size(), c.to);
    const fs::path path = dir.Path() / "bad_hardware.yaml";
    std::ofstream{path} << yaml;
    test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                            TELEOP_DEFAULT_PLATFORM_CONFIG, "--hardware", path.string(),
                            "--domain", domain.Arg(), "--control-socket", "none"}};
    const std::optional<int> code = drive.Wait(30s);
    ASSERT_TRUE(code.has_value()) << c.key;
    EXPECT_EQ(*code, 2) << c.key << drive.Out() << drive.Err();
    // "FILE:LINE: KEY: ", with the regex characters of the path and the key escaped.
    const auto literal = [](const std::string& plain) {
      return std::regex_replace(plain, std::regex{R"([.^$|()\[\]{}*+?\\])"}, R"(\$&)");
    };
    const std::regex named{literal(path.string()) + ":[1-9][0-9]*: " + literal(c.key) + ": "};
    EXPECT_TRUE(std::regex_search(drive.Err(), named)) << c.key << ": " << drive.Err();
    EXPECT_NE(drive.Err().find(c.message), std::string::npos) << c.key << ": " << drive.Err();
    EXPECT_EQ(drive.Out().find("homing"), std::string::npos) << drive.Out();
  }
  // Real potentiometers have no ideal setting.
  test::Subprocess ideal{{TELEOP_MASTER_BINARY, "drive", "--engage", "--hardware", good.string(),
                          "--ideal-sensors", "--domain", domain.Arg(), "--control-socket", "none"}};
  EXPECT_EQ(ideal.Wait(30s).value_or(-1), 2) << ideal.Err();
  EXPECT_NE(ideal.Err().find("--ideal-sensors is a setting of the simulated potentiometers"),
            std::string::npos)
      << ideal.Err();
  test::Subprocess missing{{TELEOP_MASTER_BINARY, "drive", "--hardware",
                            (dir.Path() / "none.yaml").string(), "--control-socket", "none"}};
  EXPECT_EQ(missing.Wait(30s).value_or(-1), 2) << missing.Err();
  EXPECT_NE(missing.Err().find((dir.Path() / "none.yaml").string()), std::string::npos)
      << missing.Err();
}

}  // namespace
}  // namespace teleop::master

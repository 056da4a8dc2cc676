// `teleop-master drive` as a child process with a test publisher of vehicle state, and its
// core's setup errors. Every participant uses the loopback profile, each test its own domain
// from the allocator; every wait has a deadline.

#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dds_domain.hpp"
#include "scratch_dir.hpp"
#include "teleop/master/drive_command.hpp"
#include "drive_process_support.hpp"
#include "fake_input_device.hpp"
#include "sample_messages.hpp"
#include "subprocess.hpp"
#include "teleop/core/realtime_priority.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/messages/driver_controls.hpp"
#include "teleop/messages/health.hpp"

namespace teleop::master {
namespace {

using namespace std::chrono_literals;
namespace m = teleop::messages;

constexpr std::uint32_t kVehicleId = 3;
constexpr std::uint32_t kPlatformId = 5;

using drive_test::Loopback;

// The platform states a test has seen: the newest, and whether their sequence numbers only
// ever increased.
struct PlatformStates {
  m::PlatformState latest{};
  std::uint64_t count = 0;
  std::uint64_t not_increasing = 0;

  void Take(dds::Reader<m::PlatformState>& reader) {
    dds::Received<m::PlatformState> received;
    while (reader.TryTake(received)) {
      if (count > 0 && received.message.header.sequence_number <= latest.header.sequence_number) {
        ++not_increasing;
      }
      latest = received.message;
      ++count;
    }
  }
};

using drive_test::PositionFrom_m;
using drive_test::RotationFrom_rad;

// Given the drive process running (a child process: two Fast DDS 2.9.1 participants in one
// process can deadlock when one deletes a writer while the other's liveliness timer delivers
// to it in-process) and a vehicle publishing a steady acceleration and left turn, the
// platform engages and tilts (nose up, left side up); when the vehicle goes quiet the cue
// washes out to home while the platform stays engaged; SIGTERM parks it and it exits 0.
TEST(DriveProcess, CuesMoveThePlatformAndWashOutWhenTheVehicleStops) {
  const test::DdsDomain domain;
  const PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(),
                          "--vehicle-id", std::to_string(kVehicleId), "--platform-id",
                          std::to_string(kPlatformId)}};

  dds::Participant participant{Loopback(domain.Id(), "drive-test")};
  dds::Writer<m::VehicleState> vehicle_writer{participant};
  dds::ReaderOptions reader_options;
  reader_options.key = kPlatformId;
  reader_options.queue_capacity = 256;
  dds::Reader<m::PlatformState> platform_reader{participant, reader_options};
  PlatformStates states;

  // Engaged, with platform state flowing.
  ASSERT_TRUE(test::WaitFor(
      [&] {
        drive.Drain(0ms);
        states.Take(platform_reader);
        return states.latest.mode == m::PlatformMode::kRunning;
      },
      40s)) << drive.Out() << drive.Err();
  const std::uint64_t engaged_count = states.count;

  // Accelerating at 1 m/s^2 and turning left at 0.5 m/s^2: tilt coordination pitches the
  // platform nose up (negative pitch) and rolls its left side up (positive roll).
  m::VehicleState vehicle = test::SampleMessage<m::VehicleState>();
  vehicle.header.key = kVehicleId;
  vehicle.specific_force_V_mps2 = {1.0, 0.5, 9.80665};
  vehicle.angular_rate_V_radps = {0.0, 0.0, 0.0};
  const bool tilted = test::WaitFor(
      [&] {
        vehicle_writer.Publish(vehicle);
        drive.Drain(10ms);  // also paces the 100 Hz stream; not synchronisation
        states.Take(platform_reader);
        return states.latest.X_AB_commanded.pitch_rad < -0.02 &&
               states.latest.X_AB_commanded.roll_rad > 0.01;
      },
      20s);
  ASSERT_TRUE(tilted) << "pitch " << states.latest.X_AB_commanded.pitch_rad << " roll "
                      << states.latest.X_AB_commanded.roll_rad << "\n" << drive.Out();
  EXPECT_EQ(states.latest.mode, m::PlatformMode::kRunning);

  // The vehicle goes quiet: the commanded pose returns to home, still engaged.
  const bool home = test::WaitFor(
      [&] {
        drive.Drain(0ms);
        states.Take(platform_reader);
        return PositionFrom_m(states.latest.X_AB_commanded, config.home) < 1e-4 &&
               RotationFrom_rad(states.latest.X_AB_commanded, config.home) < 1e-4;
      },
      30s);
  ASSERT_TRUE(home) << "commanded pitch " << states.latest.X_AB_commanded.pitch_rad << "\n"
                    << drive.Out();
  EXPECT_EQ(states.latest.mode, m::PlatformMode::kRunning);
  EXPECT_EQ(states.latest.latched_faults, 0U);
  EXPECT_GT(states.count, engaged_count + 50);
  EXPECT_EQ(states.not_increasing, 0U);
  EXPECT_GT(states.latest.loop_period_s, 0.0);

  // Stop: it parks, says so on platform state, and exits 0.
  ASSERT_EQ(::kill(drive.Pid(), SIGTERM), 0);
  EXPECT_TRUE(test::WaitFor(
      [&] {
        drive.Drain(0ms);
        states.Take(platform_reader);
        return states.latest.mode == m::PlatformMode::kParked;
      },
      30s));
  const std::optional<int> code = drive.Wait(60s);
  ASSERT_TRUE(code.has_value()) << drive.Out() << drive.Err();
  EXPECT_EQ(*code, 0) << drive.Out() << drive.Err();
  EXPECT_NE(drive.Out().find("stopped by signal"), std::string::npos) << drive.Out();
  EXPECT_NE(drive.Out().find("homed: yes, engaged: yes, parked at the end: yes, latched "
                             "faults: none"),
            std::string::npos)
      << drive.Out();
  EXPECT_EQ(drive.Out().find("vehicle states received: 0,"), std::string::npos) << drive.Out();
}

TEST(DriveCore, AMissingProfilesFileIsASetupError) {
  const test::DdsDomain domain;
  const PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  DriveOptions options;
  options.domain_id = domain.Id();
  options.profiles_file = "/nonexistent/teleop_profiles.xml";
  const std::atomic<bool> stop{false};
  std::ostringstream log;
  EXPECT_THROW((void)RunDrive(config, options, stop, log), dds::SetupError);
}

TEST(DriveBinary, ExitsZeroAfterTheDuration) {
  const test::DdsDomain domain;
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(), "--duration", "3"}};
  const std::optional<int> code = drive.Wait(60s);
  ASSERT_TRUE(code.has_value()) << drive.Out() << drive.Err();
  EXPECT_EQ(*code, 0) << drive.Out() << drive.Err();
  EXPECT_NE(drive.Out().find("parked at the end: yes"), std::string::npos) << drive.Out();
  EXPECT_NE(drive.Out().find("duration over"), std::string::npos) << drive.Out();
}

TEST(DriveBinary, PublishesTheScriptedDriversControlsWhileEngaged) {
  const test::DdsDomain domain;
  dds::Participant participant{Loopback(domain.Id(), "drive-driver-test")};
  dds::ReaderOptions reader_options;
  reader_options.key = 1;  // the drive's default vehicle id
  dds::Reader<m::DriverControls> controls_reader{participant, reader_options};
  const std::string scenario =
      (std::filesystem::path{TELEOP_DEFAULT_PLATFORM_CONFIG}.parent_path().parent_path() /
       "scenarios" / "demo.yaml")
          .string();
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(), "--duration", "4",
                          "--driver-scenario", scenario}};
  // The timeline's first event enables the dead-man with the brake on and the gear in drive.
  std::uint64_t received = 0;
  std::uint64_t last_sequence = 0;
  bool increasing = true;
  m::DriverControls latest{};
  const auto give_up = std::chrono::steady_clock::now() + 30s;
  dds::Received<m::DriverControls> sample;
  while (received < 100 && std::chrono::steady_clock::now() < give_up) {
    while (controls_reader.TryTake(sample)) {
      increasing = increasing && sample.message.header.sequence_number > last_sequence;
      last_sequence = sample.message.header.sequence_number;
      latest = sample.message;
      ++received;
    }
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_GE(received, 100u) << drive.Out() << drive.Err();
  EXPECT_TRUE(increasing);
  EXPECT_TRUE(latest.enable);
  EXPECT_EQ(latest.gear, m::Gear::kDrive);
  const std::optional<int> code = drive.Wait(60s);
  ASSERT_TRUE(code.has_value()) << drive.Out() << drive.Err();
  // The operator drove, but no vehicle answered: exit 5, and the last line says so.
  EXPECT_EQ(*code, 5) << drive.Out() << drive.Err();
  EXPECT_NE(drive.Out().find("drive: exit 5: no vehicle state ever arrived"), std::string::npos)
      << drive.Out();
  EXPECT_NE(drive.Out().find("driver controls published: "), std::string::npos) << drive.Out();
}

TEST(DriveBinary, StopsCleanlyOnSigterm) {
  const test::DdsDomain domain;
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg()}};
  ASSERT_TRUE(drive.WaitForOutput("teleop-master drive: engaged", 40s)) << drive.Out()
                                                                         << drive.Err();
  ASSERT_EQ(::kill(drive.Pid(), SIGTERM), 0);
  const std::optional<int> code = drive.Wait(60s);
  ASSERT_TRUE(code.has_value()) << drive.Out() << drive.Err();
  EXPECT_EQ(*code, 0) << drive.Out() << drive.Err();
  EXPECT_NE(drive.Out().find("stopped by signal"), std::string::npos) << drive.Out();
  EXPECT_NE(drive.Out().find("parked at the end: yes"), std::string::npos) << drive.Out();
}

TEST(DriveBinary, AMissingProfilesFileExitsNonZeroWithAClearMessage) {
  const test::DdsDomain domain;
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(), "--duration", "1",
                          "--profiles-file", "/nonexistent/teleop_profiles.xml"}};
  const std::optional<int> code = drive.Wait(30s);
  ASSERT_TRUE(code.has_value());
  EXPECT_NE(*code, 0);
  EXPECT_NE(drive.Err().find("/nonexistent/teleop_profiles.xml"), std::string::npos)
      << drive.Err();
  EXPECT_NE(drive.Err().find("does not exist"), std::string::npos) << drive.Err();
}

nlohmann::json ReadSummary(const std::filesystem::path& dir) {
  std::ifstream in(dir / "master_summary.json");
  return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
}

std::string DemoScenario() {
  return (std::filesystem::path{TELEOP_DEFAULT_PLATFORM_CONFIG}.parent_path().parent_path() /
          "scenarios" / "demo.yaml")
      .string();
}

// Whether this process may give a thread SCHED_FIFO at `priority` (root, CAP_SYS_NICE or an
// rtprio limit): the drive's operator thread then must get it too.
bool FifoPermitted(int priority) {
  std::promise<void> done;
  std::thread probe([future = done.get_future()]() mutable { future.wait(); });
  const bool granted = SetFifoPriority(probe.native_handle(), priority).empty();
  done.set_value();
  probe.join();
  return granted;
}

// Given the drive engaged with the scripted operator and a vehicle publishing its state from
// another process, when that process is killed (SIGKILL), the master logs the vehicle lost,
// stops its operator, parks and exits 3; master_summary.json says "vehicle_lost".
TEST(DriveProcess, ParksAndExitsThreeWhenTheVehicleIsLost) {
  const test::DdsDomain domain;
  // The run folder, made by the drive: a name not taken yet.
  const test::ScratchDir scratch{"drive_test_vehicle_lost"};
  const std::filesystem::path out = scratch / "run_folder";
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(),
                          "--vehicle-id", std::to_string(kVehicleId), "--driver-scenario",
                          DemoScenario(), "--out", out.string()}};  // the default 2 s bound
  test::Subprocess vehicle{{TELEOP_TEST_PUBLISHER, "--topic", "vehicle_state", "--domain",
                            domain.Arg(), "--key", std::to_string(kVehicleId),
                            "--rate", "100"}};
  ASSERT_TRUE(drive.WaitForOutput("teleop-master drive: engaged", 40s))
      << drive.Out() << drive.Err();
  ASSERT_TRUE(drive.WaitForOutput("first vehicle state", 30s)) << drive.Out() << drive.Err();
  // Driving on the vehicle's cues for a moment; then the vehicle dies without a word.
  drive.Drain(500ms);
  EXPECT_EQ(drive.Out().find("vehicle lost"), std::string::npos) << drive.Out();
  vehicle.Kill();

  const std::optional<int> code = drive.Wait(20s);
  ASSERT_TRUE(code.has_value()) << "still running 20 s after the vehicle died\n"
                                << drive.Out() << drive.Err();
  EXPECT_EQ(*code, 3) << drive.Out() << drive.Err();
  EXPECT_NE(drive.Out().find("teleop-master drive: vehicle lost: no fresh state from vehicle " +
                             std::to_string(kVehicleId)),
            std::string::npos)
      << drive.Out();
  EXPECT_NE(drive.Out().find("(end reason vehicle_lost)"), std::string::npos) << drive.Out();
  EXPECT_NE(drive.Out().find("parked at the end: yes, latched faults: none"), std::string::npos)
      << drive.Out();
  // The parking comes after the loss, not before it.
  EXPECT_LT(drive.Out().find("vehicle lost:"), drive.Out().rfind("drive: parked")) << drive.Out();

  const nlohmann::json summary = ReadSummary(out);
  ASSERT_TRUE(summary.is_object()) << drive.Out() << drive.Err();
  EXPECT_EQ(summary["end_reason"], "vehicle_lost");
  EXPECT_EQ(summary["parked_at_end"], true);
  EXPECT_EQ(summary["latched_faults"], nlohmann::json::array());
  EXPECT_GT(summary["vehicle_states_received"].get<int>(), 0);
  EXPECT_GT(summary["cue_active_s"].get<double>(), 0.0);
  // The age of a used cue is within the stale bound (0.1 s), and not zero: it includes the
  // time since arrival.
  EXPECT_GT(summary["cue_age_ms"]["p50"].get<double>(), 0.0);
  EXPECT_LE(summary["cue_age_ms"]["p50"].get<double>(), summary["cue_age_ms"]["p99"].get<double>());
  EXPECT_LE(summary["cue_age_ms"]["p99"].get<double>(), summary["cue_age_ms"]["max"].get<double>());
  EXPECT_LE(summary["cue_age_ms"]["max"].get<double>(), 100.0);

  // The scripted operator drove while engaged, on the thread priority it was allowed.
  EXPECT_EQ(drive.Out().find("driver controls published: 0 "), std::string::npos) << drive.Out();
  if (FifoPermitted(70)) {
    EXPECT_NE(drive.Out().find("(SCHED_FIFO yes)"), std::string::npos) << drive.Out();
  } else {
    EXPECT_NE(drive.Out().find("the driver-controls publisher runs at normal priority"),
              std::string::npos)
        << drive.Out();
    EXPECT_NE(drive.Out().find("(SCHED_FIFO no)"), std::string::npos) << drive.Out();
  }
}

// Given no vehicle at all, the drive waits engaged at home (a slave may start later), however
// short the vehicle-loss bound; after the duration it parks, exits 0 and leaves its run
// folder: the CSV, the summary and the three plots.
TEST(DriveBinary, WritesTheRunFolderAndWaitsEngagedWithoutAVehicle) {
  const test::DdsDomain domain;
  // The run folder, made by the drive: a name not taken yet.
  const test::ScratchDir scratch{"drive_test_run_folder"};
  const std::filesystem::path out = scratch / "run_folder";
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(), "--duration", "4",
                          "--park-after-vehicle-loss", "0.5", "--out", out.string()}};
  const std::optional<int> code = drive.Wait(60s);
  ASSERT_TRUE(code.has_value()) << drive.Out() << drive.Err();
  EXPECT_EQ(*code, 0) << drive.Out() << drive.Err();
  EXPECT_EQ(drive.Out().find("vehicle lost"), std::string::npos) << drive.Out();
  EXPECT_NE(drive.Out().find("tracking error (commanded vs encoder pose, engaged)"),
            std::string::npos)
      << drive.Out();
  EXPECT_NE(drive.Out().find("run folder: " + out.string()), std::string::npos) << drive.Out();

  const nlohmann::json summary = ReadSummary(out);
  ASSERT_TRUE(summary.is_object()) << drive.Out() << drive.Err();
  EXPECT_EQ(summary["end_reason"], "duration");
  EXPECT_EQ(summary["parked_at_end"], true);
  EXPECT_EQ(summary["vehicle_states_received"].get<int>(), 0);
  EXPECT_GT(summary["loop"]["cycles"].get<int>(), 1000);
  // Engaged at home, the encoders follow to well within a millimetre.
  EXPECT_LT(summary["tracking_error_max_mm"].get<double>(), 1.0);

  std::ifstream csv(out / "platform.csv");
  const std::string text{std::istreambuf_iterator<char>(csv), std::istreambuf_iterator<char>()};
  EXPECT_EQ(text.rfind("t_s,unix_time_s,mode,latched_faults,cue_fresh,", 0), 0U);
  EXPECT_NE(text.find(",engaged,"), std::string::npos);
  EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 50);
  for (const char* png : {"cue_and_pose.png", "leg_lengths.png", "tracking_error.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out / png)) << png;
  }
}

// An unwritable run folder and an out-of-range vehicle-loss bound are bad setup: exit 2 with a
// message naming it, before the platform moves (no mode is logged).
TEST(DriveBinary, AnUnwritableRunFolderFailsBeforeAnythingMoves) {
  const test::DdsDomain domain;
  // The run folder, made by the drive: a name not taken yet.
  const test::ScratchDir scratch{"drive_test_setup_errors"};
  const std::filesystem::path out = scratch / "run_folder";
  std::filesystem::create_directories(out);
  std::ofstream{out / "a_file"} << "x";
  const std::string unwritable = (out / "a_file" / "run").string();
  struct Case {
    std::vector<std::string> arguments;
    std::string message;
  };
  const Case cases[] = {
      {{"--out", unwritable}, "cannot create the run folder " + unwritable},
      {{"--park-after-vehicle-loss", "0"}, "--park-after-vehicle-loss must be in [0.1, 600] s"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> argv{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                                  TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(),
                                  "--duration", "1"};
    argv.insert(argv.end(), c.arguments.begin(), c.arguments.end());
    test::Subprocess drive{argv};
    const std::optional<int> code = drive.Wait(30s);
    ASSERT_TRUE(code.has_value()) << c.message;
    EXPECT_EQ(*code, 2) << drive.Out() << drive.Err();
    EXPECT_NE(drive.Err().find(c.message), std::string::npos) << drive.Err();
    EXPECT_EQ(drive.Out().find("homing"), std::string::npos) << drive.Out();
  }
  EXPECT_FALSE(std::filesystem::exists(out / "run"));
}

// Without gnuplot a drive still records: it says at the start that the plots will be skipped,
// drives, writes the CSV, the summary and the plot script and names the folder; a
// second drive with the same --out keeps the first folder and writes a new one beside it.
TEST(DriveBinary, AMissingGnuplotSkipsThePlotsAndARestartKeepsThePreviousFolder) {
  const test::DdsDomain domain;
  // The run folder, made by the drive: a name not taken yet.
  const test::ScratchDir scratch{"drive_test_no_gnuplot"};
  const std::filesystem::path out = scratch / "run_folder";
  std::filesystem::create_directories(out);
  const std::string run = (out / "run").string();
  const auto drive_once = [&] {
    test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--config",
                            TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(), "--duration", "1",
                            "--control-socket", (out / "master.sock").string(), "--out",
                            run, "--gnuplot", "/nonexistent/gnuplot"}};
    const std::optional<int> code = drive.Wait(60s);
    EXPECT_TRUE(code.has_value()) << drive.Out() << drive.Err();
    // Not a setup error and not a failed plot. (A loaded host may not finish homing within
    // the short drive: exit 1 for the platform is not what this test is about.)
    EXPECT_NE(code.value_or(-1), 2) << drive.Out() << drive.Err();
    EXPECT_NE(code.value_or(-1), -1);
    EXPECT_EQ(drive.Out().find("plots failed"), std::string::npos) << drive.Out();
    return drive.Out();
  };
  const std::string first = drive_once();
  EXPECT_NE(first.find("plots skipped: \"/nonexistent/gnuplot\" was not found"),
            std::string::npos)
      << first;
  EXPECT_LT(first.find("plots skipped"), first.find("homing")) << "said before anything moves";
  EXPECT_NE(first.find("run folder: " + run + " (platform.csv, master_summary.json; plots "
                       "skipped"),
            std::string::npos)
      << first;
  for (const char* file : {"platform.csv", "master_summary.json", "plots.gp"}) {
    EXPECT_TRUE(std::filesystem::exists(out / "run" / file)) << file;
  }
  EXPECT_FALSE(std::filesystem::exists(out / "run" / "leg_lengths.png"));
  const auto first_csv_size = std::filesystem::file_size(out / "run" / "platform.csv");

  const std::string second = drive_once();
  EXPECT_NE(second.find("run folder " + run + " exists: writing " + run + "-"), std::string::npos)
      << second;
  EXPECT_EQ(std::filesystem::file_size(out / "run" / "platform.csv"), first_csv_size);
  int folders = 0;
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    if (entry.is_directory() && entry.path().filename().string().rfind("run", 0) == 0) {
      ++folders;
      EXPECT_TRUE(std::filesystem::exists(entry.path() / "master_summary.json")) << entry.path();
    }
  }
  EXPECT_EQ(folders, 2);
}

TEST(DriveBinary, HelpDocumentsTheExitStatuses) {
  test::Subprocess help{{TELEOP_MASTER_BINARY, "drive", "--help"}};
  const std::optional<int> code = help.Wait(30s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
  EXPECT_NE(help.Out().find("--park-after-vehicle-loss"), std::string::npos) << help.Out();
  EXPECT_NE(help.Out().find("--out"), std::string::npos) << help.Out();
  EXPECT_NE(help.Out().find("3 the vehicle was lost"), std::string::npos) << help.Out();
}

// The operator at the wheel and pedals: `drive --operator-input FILE` publishes what the evdev
// devices give (here a FIFO standing in for the node, with the raw ranges in the mapping, as
// tests/master/operator_input_test.cpp does), and when the device goes away (the FIFO's
// writer closes: end of file, as an unplugged wheel gives ENODEV) the samples become the safe
// stop at once and the master says so.
TEST(DriveBinary, TheOperatorsWheelDrivesAndItsUnplugIsTheSafeStop) {
  const test::DdsDomain domain;
  const test::ScratchDir dir{"teleop_drive_input"};
  hw::test_support::FakeDevice wheel{dir.Path() / "event-wheel"};
  const std::filesystem::path mapping = dir.Path() / "operator.yaml";
  std::ofstream{mapping} << "devices:\n  device_1: {path: \"" << wheel.path().string()
                         << "\"}\n"
                            "axes:\n"
                            "  steering: {device: 1, code: 0, raw_min: -1000, raw_max: 1000,"
                            " dead_zone_fraction: 0, inverted: false}\n"
                            "  throttle: {device: 1, code: 2, raw_min: 0, raw_max: 1000,"
                            " dead_zone_fraction: 0, inverted: false}\n"
                            "  brake: {device: 1, code: 5, raw_min: 0, raw_max: 1000,"
                            " dead_zone_fraction: 0, inverted: false}\n"
                            "max_road_wheel_angle_deg: 30\n"
                            "buttons:\n"
                            "  enable: {device: 1, code: 288}\n"
                            "  emergency_stop: {device: 1, code: 289}\n"
                            "  emergency_stop_clear: {device: 1, code: 290}\n"
                            "  gear_up: {device: 1, code: 291}\n"
                            "  gear_down: {device: 1, code: 292}\n"
                            "reopen_interval_s: 0.5\n";

  dds::Participant participant{Loopback(domain.Id(), "drive-evdev-test")};
  dds::ReaderOptions reader_options;
  reader_options.key = 1;
  dds::Reader<m::DriverControls> controls_reader{participant, reader_options};
  dds::Reader<m::Health> health_reader{participant, reader_options};
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(), "--duration", "30",
                          "--operator-input", mapping.string()}};
  // Once the platform follows, the operator holds the dead-man, half brake, and steers half
  // right (raw -500 of -1000: the mapping is not inverted, so raw max is full left).
  ASSERT_TRUE(drive.WaitForOutput("engaged", 30s)) << drive.Out() << drive.Err();
  wheel.Key(288, 1);
  wheel.Abs(5, 500);
  wheel.Abs(0, -500);
  wheel.Syn();

  // take_until: samples until `done` says so or the deadline; the last one in `latest`.
  m::DriverControls latest{};
  const auto take_until = [&](const std::function<bool(const m::DriverControls&)>& done) {
    const auto give_up = std::chrono::steady_clock::now() + 30s;
    dds::Received<m::DriverControls> sample;
    while (std::chrono::steady_clock::now() < give_up) {
      while (controls_reader.TryTake(sample)) {
        latest = sample.message;
        if (done(latest)) return true;
      }
      std::this_thread::sleep_for(5ms);
    }
    return false;
  };
  ASSERT_TRUE(take_until([](const m::DriverControls& c) { return c.enable; }))
      << drive.Out() << drive.Err();
  EXPECT_NEAR(latest.brake_fraction, 0.5, 1e-9);
  EXPECT_NEAR(latest.throttle_fraction, 0.0, 1e-9);
  EXPECT_NEAR(latest.steering_angle_rad, -0.5 * 30.0 * M_PI / 180.0, 1e-9);

  wheel.Unplug();
  ASSERT_TRUE(take_until([](const m::DriverControls& c) { return !c.enable; }))
      << drive.Out() << drive.Err();
  EXPECT_EQ(latest.brake_fraction, 1.0);
  EXPECT_EQ(latest.throttle_fraction, 0.0);
  EXPECT_TRUE(drive.WaitForOutput("operator input lost (device lost)", 10s))
      << drive.Out() << drive.Err();
  // The master's health says so too: bit 31 of its active faults, no platform fault latched.
  bool health_says_lost = false;
  const auto health_give_up = std::chrono::steady_clock::now() + 10s;
  dds::Received<m::Health> health;
  while (!health_says_lost && std::chrono::steady_clock::now() < health_give_up) {
    while (health_reader.TryTake(health)) {
      health_says_lost = (health.message.active_faults & (1u << 31)) != 0 &&
                         health.message.latched_faults == 0;
    }
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(health_says_lost);
  ::kill(drive.Pid(), SIGTERM);
  const std::optional<int> code = drive.Wait(60s);
  ASSERT_TRUE(code.has_value()) << drive.Out() << drive.Err();
  EXPECT_EQ(*code, 5) << drive.Out() << drive.Err();  // an operator, and no vehicle answered
  EXPECT_NE(drive.Out().find("of them the safe stop for a lost input"), std::string::npos)
      << drive.Out();
}

// Both operators at once is a setup error (exit 2), as is a mapping that does not load.
TEST(DriveBinary, AnOperatorInputThatCannotBeUsedIsASetupError) {
  const test::DdsDomain domain;
  test::Subprocess both{{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                         TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(), "--duration", "1",
                         "--operator-input", TELEOP_DEFAULT_PLATFORM_CONFIG, "--driver-scenario",
                         TELEOP_DEFAULT_PLATFORM_CONFIG}};
  EXPECT_EQ(both.Wait(30s).value_or(-1), 2) << both.Err();
  EXPECT_NE(both.Err().find("give one"), std::string::npos) << both.Err();
  test::Subprocess missing{{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                            TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(), "--duration", "1",
                            "--operator-input", "/nonexistent/operator.yaml"}};
  EXPECT_EQ(missing.Wait(30s).value_or(-1), 2) << missing.Err();
  EXPECT_NE(missing.Err().find("/nonexistent/operator.yaml"), std::string::npos)
      << missing.Err();
}

}  // namespace
}  // namespace teleop::master

namespace teleop::master {
namespace {

// `teleop-master estop|reset` against a running drive, as a second person at a terminal does.
using drive_test::Terminal;
using drive_test::TerminalResult;

// Given a drive with the scripted operator and its control socket, the terminal's `estop
// engage` sets the flag in the driver controls and engages the master's instance of the
// emergency-stop topic (station "master", released from the start); a reset is refused while
// engaged; `estop release` clears both; `reset` then sets reset_request for 0.5 s (about fifty
// 100 Hz samples). With the drive gone, a command is a clear error with exit 3.
TEST(DriveBinary, TheTerminalsEmergencyStopAndResetReachTheVehicleTopics) {
  const test::DdsDomain domain;
  const test::ScratchDir folder{"teleop_drive_estop"};
  const std::string socket = (folder / "master.sock").string();
  dds::Participant participant{Loopback(domain.Id(), "drive-estop-test")};
  dds::ReaderOptions options;
  options.key = 1;  // the drive's default vehicle id
  options.queue_capacity = 1024;
  dds::Reader<m::DriverControls> controls{participant, options};
  dds::Reader<m::EmergencyStop> stops{participant, options};
  const std::string scenario =
      (std::filesystem::path{TELEOP_DEFAULT_PLATFORM_CONFIG}.parent_path().parent_path()
           .parent_path() / "tests" / "system" / "drive_rearm.yaml")
          .string();
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--engage", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", domain.Arg(),
                          "--duration", "40", "--driver-scenario", scenario,
                          "--control-socket", socket}};
  ASSERT_TRUE(drive.WaitForOutput("teleop-master drive: engaged", 40s)) << drive.Out()
                                                                         << drive.Err();
  m::DriverControls latest_controls{};
  m::EmergencyStop latest_stop{};
  std::uint64_t reset_samples = 0;
  const auto take_until = [&](const std::function<bool()>& done) {
    const auto give_up = std::chrono::steady_clock::now() + 10s;
    dds::Received<m::DriverControls> c;
    dds::Received<m::EmergencyStop> e;
    while (std::chrono::steady_clock::now() < give_up) {
      while (controls.TryTake(c)) {
        latest_controls = c.message;
        if (c.message.reset_request) ++reset_samples;
      }
      while (stops.TryTake(e)) {
        if (e.message.station.View() == "master") latest_stop = e.message;
      }
      if (done()) return true;
      drive.Drain(5ms);
    }
    return false;
  };
  ASSERT_TRUE(take_until([&] {
    return latest_controls.enable && latest_stop.header.sequence_number > 0;
  })) << drive.Out();
  EXPECT_FALSE(latest_stop.engaged);
  EXPECT_FALSE(latest_controls.emergency_stop);

  TerminalResult engage = Terminal({"estop", "engage"}, socket);
  EXPECT_EQ(engage.status, 0) << engage.out;
  EXPECT_NE(engage.out.find("emergency stop engaged"), std::string::npos) << engage.out;
  EXPECT_TRUE(take_until([&] { return latest_controls.emergency_stop && latest_stop.engaged; }))
      << drive.Out();
  const TerminalResult refused = Terminal({"reset"}, socket);
  EXPECT_EQ(refused.status, 1) << refused.out;
  EXPECT_NE(refused.out.find("release it before the reset"), std::string::npos) << refused.out;
  const TerminalResult status = Terminal({"estop", "status"}, socket);
  EXPECT_NE(status.out.find("engaged (terminal)"), std::string::npos) << status.out;

  const TerminalResult release = Terminal({"estop", "release"}, socket);
  EXPECT_EQ(release.status, 0) << release.out;
  EXPECT_TRUE(take_until([&] { return !latest_controls.emergency_stop && !latest_stop.engaged; }))
      << drive.Out();
  EXPECT_EQ(reset_samples, 0U);  // the refused reset sent nothing

  const TerminalResult reset = Terminal({"reset"}, socket);
  EXPECT_EQ(reset.status, 0) << reset.out;
  ASSERT_TRUE(take_until([&] { return latest_controls.reset_request; })) << drive.Out();
  EXPECT_TRUE(take_until([&] { return !latest_controls.reset_request; })) << drive.Out();
  EXPECT_GE(reset_samples, 40U);
  EXPECT_LE(reset_samples, 55U);

  ASSERT_EQ(::kill(drive.Pid(), SIGTERM), 0);
  const std::optional<int> code = drive.Wait(60s);
  ASSERT_TRUE(code.has_value()) << drive.Out() << drive.Err();
  EXPECT_EQ(*code, 5) << drive.Out();  // the operator drove, but no vehicle answered
  EXPECT_NE(drive.Out().find("the master's emergency stop engaged 1 times, released at the end"),
            std::string::npos)
      << drive.Out();
  const TerminalResult gone = Terminal({"estop", "engage"}, socket);
  EXPECT_EQ(gone.status, 3) << gone.out;
  EXPECT_NE(gone.out.find("no teleop-master drive is running"), std::string::npos) << gone.out;
}

TEST(DriveBinary, TheTerminalCommandsDocumentTheirExitStatuses) {
  const TerminalResult help = Terminal({"estop", "engage", "--help"}, "/nonexistent.sock");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("3 no drive answered"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace teleop::master

// `teleop-master drive`: its core (RunDrive) on a thread with a test publisher of vehicle
// state, and the binary as a child process. Every participant uses the loopback profile, each
// test its own domain id; every wait has a deadline.

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "drive_command.hpp"
#include "sample_messages.hpp"
#include "subprocess.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/master/platform_config.hpp"

namespace teleop::master {
namespace {

using namespace std::chrono_literals;
namespace m = teleop::messages;

constexpr std::uint32_t kVehicleId = 3;
constexpr std::uint32_t kPlatformId = 5;

dds::ParticipantOptions Loopback(std::uint32_t domain, const char* name) {
  dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = name;
  return options;
}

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

double PositionFromHome_m(const m::PoseMessage& pose, const kinematics::PoseVector& home) {
  return std::sqrt(std::pow(pose.x_m - home[0], 2) + std::pow(pose.y_m - home[1], 2) +
                   std::pow(pose.z_m - home[2], 2));
}

double RotationFromHome_rad(const m::PoseMessage& pose, const kinematics::PoseVector& home) {
  return std::max({std::abs(pose.roll_rad - home[3]), std::abs(pose.pitch_rad - home[4]),
                   std::abs(pose.yaw_rad - home[5])});
}

// Given the drive core running and a vehicle publishing a steady acceleration and left turn,
// the platform engages and tilts (nose up, left side up); when the vehicle goes quiet the cue
// washes out to home while the platform stays engaged; a stop request parks it and returns.
TEST(DriveCore, CuesMoveThePlatformAndWashOutWhenTheVehicleStops) {
  const PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  DriveOptions options;
  options.domain_id = 176;
  options.vehicle_id = kVehicleId;
  options.platform_id = kPlatformId;
  std::atomic<bool> stop{false};
  std::ostringstream log;
  auto drive = std::async(std::launch::async,
                          [&] { return RunDrive(config, options, stop, log); });
  // Whatever fails below, the drive is told to stop before the future's destructor waits.
  struct StopOnExit {
    std::atomic<bool>& stop;
    ~StopOnExit() { stop.store(true); }
  } stop_on_exit{stop};

  dds::Participant participant{Loopback(options.domain_id, "drive-test")};
  dds::Writer<m::VehicleState> vehicle_writer{participant};
  dds::ReaderOptions reader_options;
  reader_options.key = kPlatformId;
  reader_options.queue_capacity = 256;
  dds::Reader<m::PlatformState> platform_reader{participant, reader_options};
  PlatformStates states;

  // Engaged, with platform state flowing.
  ASSERT_TRUE(test::WaitFor(
      [&] {
        states.Take(platform_reader);
        return states.latest.mode == m::PlatformMode::kRunning;
      },
      40s)) << log.str();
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
        std::this_thread::sleep_for(10ms);  // pacing the 100 Hz stream, not synchronisation
        states.Take(platform_reader);
        return states.latest.X_AB_commanded.pitch_rad < -0.02 &&
               states.latest.X_AB_commanded.roll_rad > 0.01;
      },
      20s);
  ASSERT_TRUE(tilted) << "pitch " << states.latest.X_AB_commanded.pitch_rad << " roll "
                      << states.latest.X_AB_commanded.roll_rad << "\n" << log.str();
  EXPECT_EQ(states.latest.mode, m::PlatformMode::kRunning);

  // The vehicle goes quiet: the commanded pose returns to home, still engaged.
  const bool home = test::WaitFor(
      [&] {
        states.Take(platform_reader);
        return PositionFromHome_m(states.latest.X_AB_commanded, config.home) < 1e-4 &&
               RotationFromHome_rad(states.latest.X_AB_commanded, config.home) < 1e-4;
      },
      30s);
  ASSERT_TRUE(home) << "commanded pitch " << states.latest.X_AB_commanded.pitch_rad << "\n"
                    << log.str();
  EXPECT_EQ(states.latest.mode, m::PlatformMode::kRunning);
  EXPECT_EQ(states.latest.latched_faults, 0U);
  EXPECT_GT(states.count, engaged_count + 50);
  EXPECT_EQ(states.not_increasing, 0U);
  EXPECT_GT(states.latest.loop_period_s, 0.0);

  // Stop: it parks and returns.
  stop.store(true);
  ASSERT_EQ(drive.wait_for(60s), std::future_status::ready) << log.str();
  const DriveSummary summary = drive.get();
  EXPECT_TRUE(summary.homed);
  EXPECT_TRUE(summary.engaged);
  EXPECT_TRUE(summary.parked_at_end);
  EXPECT_TRUE(summary.stopped_by_request);
  EXPECT_EQ(summary.faults, 0U) << log.str();
  EXPECT_GT(summary.vehicle_samples, 20U);
  EXPECT_GT(summary.cue_active_s, 0.2);
  EXPECT_GT(summary.platform_states_published, states.count / 2);
  // The last state published says parked.
  EXPECT_TRUE(test::WaitFor(
      [&] {
        states.Take(platform_reader);
        return states.latest.mode == m::PlatformMode::kParked;
      },
      5s));
}

TEST(DriveCore, AMissingProfilesFileIsASetupError) {
  const PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  DriveOptions options;
  options.domain_id = 177;
  options.profiles_file = "/nonexistent/teleop_profiles.xml";
  const std::atomic<bool> stop{false};
  std::ostringstream log;
  EXPECT_THROW((void)RunDrive(config, options, stop, log), dds::SetupError);
}

TEST(DriveBinary, ExitsZeroAfterTheDuration) {
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", "178", "--duration", "3"}};
  const std::optional<int> code = drive.Wait(60s);
  ASSERT_TRUE(code.has_value()) << drive.Out() << drive.Err();
  EXPECT_EQ(*code, 0) << drive.Out() << drive.Err();
  EXPECT_NE(drive.Out().find("parked at the end: yes"), std::string::npos) << drive.Out();
  EXPECT_NE(drive.Out().find("duration over"), std::string::npos) << drive.Out();
}

TEST(DriveBinary, StopsCleanlyOnSigterm) {
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", "179"}};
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
  test::Subprocess drive{{TELEOP_MASTER_BINARY, "drive", "--config",
                          TELEOP_DEFAULT_PLATFORM_CONFIG, "--domain", "180", "--duration", "1",
                          "--profiles-file", "/nonexistent/teleop_profiles.xml"}};
  const std::optional<int> code = drive.Wait(30s);
  ASSERT_TRUE(code.has_value());
  EXPECT_NE(*code, 0);
  EXPECT_NE(drive.Err().find("/nonexistent/teleop_profiles.xml"), std::string::npos)
      << drive.Err();
  EXPECT_NE(drive.Err().find("does not exist"), std::string::npos) << drive.Err();
}

}  // namespace
}  // namespace teleop::master

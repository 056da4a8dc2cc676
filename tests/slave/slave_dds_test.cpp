// teleop-slave over DDS, as a user runs it: the real binary in its own process (one Fast DDS
// participant per process), driven by driver controls published from this test on the
// loopback profile, watched through its vehicle state.

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dds_domain.hpp"
#include "subprocess.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/messages/driver_controls.hpp"
#include "teleop/messages/vehicle_state.hpp"

namespace teleop {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::uint32_t kVehicle = 1;

// The slave as a child process on `domain`, for `duration_s`.
test::Subprocess StartSlave(const test::DdsDomain& domain, double duration_s) {
  return test::Subprocess{{TELEOP_SLAVE_BINARY, "--sim", "--dds", "--domain", domain.Arg(),
                           "--scenario",
                           std::string{TELEOP_SOURCE_DIR} + "/deploy/scenarios/slave_drive.yaml",
                           "--duration", std::to_string(duration_s), "--priority", "0"}};
}

messages::DriverControls Controls(double throttle, double brake) {
  messages::DriverControls controls;
  controls.header.key = kVehicle;
  controls.throttle_fraction = throttle;
  controls.brake_fraction = brake;
  controls.gear = messages::Gear::kDrive;
  controls.enable = true;
  return controls;
}

TEST(SlaveOverDds, DrivesOnTheMastersControlsAndStopsWhenTheyCease) {
  const test::DdsDomain domain;
  dds::ParticipantOptions options;
  options.domain_id = domain.Id();
  options.name = "slave-dds-test";
  dds::Participant participant(options);  // the loopback profile
  dds::Writer<messages::DriverControls> controls_writer(participant);
  dds::ReaderOptions reader_options;
  reader_options.key = kVehicle;
  dds::Reader<messages::VehicleState> state_reader(participant, reader_options);

  test::Subprocess slave = StartSlave(domain, 30.0);
  messages::VehicleState state;
  dds::Received<messages::VehicleState> received;
  // The latest vehicle state; the slave's log read on the way, so that its pipe never fills.
  const auto take_state = [&] {
    if (state_reader.TryTakeLatest(received)) state = received.message;
    slave.Drain(std::chrono::milliseconds{0});
  };

  // Safe first command (enabled, no throttle, brake pressed) until the slave arms, then
  // throttle until it moves. The 100 Hz pace is the publisher's, not a synchronisation.
  const auto publish_until = [&](const messages::DriverControls& controls, auto done,
                                 std::chrono::seconds limit) {
    const auto give_up = Clock::now() + limit;
    while (Clock::now() < give_up) {
      messages::DriverControls sample = controls;
      (void)controls_writer.Publish(sample);
      take_state();
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds{10});
    }
    return false;
  };
  ASSERT_TRUE(publish_until(Controls(0.0, 0.5),
                            [&] { return state.supervisor_mode == messages::SupervisorMode::kDriving; },
                            std::chrono::seconds{15}))
      << "the slave never armed; last mode " << static_cast<int>(state.supervisor_mode);
  ASSERT_TRUE(publish_until(Controls(0.3, 0.0), [&] { return state.speed_mps > 0.5; },
                            std::chrono::seconds{10}))
      << "speed " << state.speed_mps;
  EXPECT_GT(state.applied_throttle_fraction, 0.0);
  EXPECT_GT(state.last_command_sequence, 0u);

  // The master falls silent: link loss, a controlled stop, standstill; never driving again.
  const auto give_up = Clock::now() + std::chrono::seconds{10};
  bool stopping_seen = false;
  while (Clock::now() < give_up && !(stopping_seen && std::abs(state.speed_mps) < 0.05)) {
    take_state();
    stopping_seen = stopping_seen || state.supervisor_mode == messages::SupervisorMode::kStopping;
    if (stopping_seen) {
      EXPECT_NE(state.supervisor_mode, messages::SupervisorMode::kDriving);
      EXPECT_EQ(state.applied_throttle_fraction, 0.0);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds{10});
  }
  EXPECT_TRUE(stopping_seen);
  EXPECT_LT(std::abs(state.speed_mps), 0.05);
  EXPECT_EQ(slave.Stop(std::chrono::seconds{10}), 0) << slave.Err();
}

TEST(SlaveOverDds, EndsByItselfAfterItsDuration) {
  const test::DdsDomain domain;
  test::Subprocess slave = StartSlave(domain, 2.0);
  EXPECT_EQ(slave.Wait(std::chrono::seconds{20}), 0) << slave.Out() << slave.Err();
}

}  // namespace
}  // namespace teleop

// teleop-estop as a process: its word on the emergency-stop topic (station NAME, keyed by the
// vehicle id) from its mapped evdev buttons (a FIFO stands in for the node, as in
// operator_input_test.cpp), and the fail-safe of a lost button device. DDS on the loopback
// profile, on a domain of the test's own from the allocator.

#include <linux/input.h>
#include <signal.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "dds_domain.hpp"
#include "scratch_dir.hpp"
#include "fake_input_device.hpp"
#include "subprocess.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/messages/driver_controls.hpp"

namespace teleop::master {
namespace {

using namespace std::chrono_literals;
namespace m = teleop::messages;
using hw::test_support::FakeDevice;

constexpr std::uint32_t kVehicleId = 4;

// The station's word as this test's reader sees it, on the test's own domain.
class StationWord {
 public:
  explicit StationWord(std::string station)
      : station_{std::move(station)},
        participant_{Options(domain_.Id())},
        reader_{participant_, ReaderOptions()} {}

  // The domain, for the station's `--domain`.
  [[nodiscard]] std::string Domain() const { return domain_.Arg(); }

  // Takes samples until `done` holds for the station's latest word, bounded.
  bool Until(const std::function<bool(const m::EmergencyStop&)>& done, test::Subprocess& station) {
    const auto give_up = std::chrono::steady_clock::now() + 10s;
    dds::Received<m::EmergencyStop> sample;
    while (std::chrono::steady_clock::now() < give_up) {
      while (reader_.TryTake(sample)) {
        if (sample.message.station.View() == station_) {
          latest = sample.message;
          ++count;
        }
      }
      if (count > 0 && done(latest)) return true;
      station.Drain(10ms);
    }
    return false;
  }

  m::EmergencyStop latest{};
  int count = 0;

 private:
  static dds::ParticipantOptions Options(std::uint32_t domain) {
    dds::ParticipantOptions options;
    options.domain_id = domain;
    options.name = "estop-station-test";
    return options;
  }
  static dds::ReaderOptions ReaderOptions() {
    dds::ReaderOptions options;
    options.key = kVehicleId;
    options.queue_capacity = 256;
    return options;
  }
  test::DdsDomain domain_;
  std::string station_;
  dds::Participant participant_;
  dds::Reader<m::EmergencyStop> reader_;
};

// Given a station started released with an engage and a release button on one device, a press
// of the engage button engages its stop on the topic, the release button releases it, and the
// device unplugged engages it again and refuses a release until the device is back.
TEST(EstopStation, ItsButtonsEngageAndReleaseAndALostDeviceEngages) {
  const test::ScratchDir dir{"teleop_estop_station"};
  FakeDevice device{dir.Path() / "event0"};
  const std::string node = device.path().string();
  StationWord word{"bench-buttons"};
  test::Subprocess station{{TELEOP_ESTOP_BINARY, "--domain", word.Domain(),
                            "--vehicle-id", std::to_string(kVehicleId), "--station",
                            "bench-buttons", "--start-released", "--engage-button", node + ":" +
                            std::to_string(KEY_SPACE), "--release-button",
                            node + ":" + std::to_string(KEY_R)}};
  ASSERT_TRUE(word.Until([](const m::EmergencyStop& s) { return !s.engaged; }, station))
      << station.Out() << station.Err();
  EXPECT_EQ(word.latest.header.key, kVehicleId);

  device.Press(KEY_SPACE);
  EXPECT_TRUE(word.Until([](const m::EmergencyStop& s) { return s.engaged; }, station))
      << station.Out();
  EXPECT_NE(word.latest.reason.View().find("bench-buttons"), std::string::npos);
  device.Release(KEY_SPACE);
  device.Press(KEY_R);
  EXPECT_TRUE(word.Until([](const m::EmergencyStop& s) { return !s.engaged; }, station))
      << station.Out();

  // Repeated while nothing changes (every 0.5 s): a late joiner and the deadline see it.
  const int before = word.count;
  EXPECT_TRUE(word.Until([&](const m::EmergencyStop&) { return word.count >= before + 2; },
                         station));

  device.Unplug();
  EXPECT_TRUE(word.Until([](const m::EmergencyStop& s) { return s.engaged; }, station))
      << station.Out();
  EXPECT_TRUE(station.WaitForOutput("is lost", 5s)) << station.Out();
  device.Plug();
  EXPECT_TRUE(station.WaitForOutput("is back", 5s)) << station.Out();
  device.Press(KEY_R);
  EXPECT_TRUE(word.Until([](const m::EmergencyStop& s) { return !s.engaged; }, station))
      << station.Out();

  ASSERT_EQ(::kill(station.Pid(), SIGTERM), 0);
  const std::optional<int> code = station.Wait(20s);
  ASSERT_TRUE(code.has_value()) << station.Out();
  EXPECT_EQ(*code, 0) << station.Out() << station.Err();
  EXPECT_NE(station.Out().find("keeps this station's last word: released"), std::string::npos)
      << station.Out();
}

// It starts engaged unless told otherwise, and a bad button mapping or the station name of
// the master is bad setup (exit 2).
TEST(EstopStation, StartsEngagedAndRefusesABadSetup) {
  StationWord word{"bench-engaged"};
  test::Subprocess station{{TELEOP_ESTOP_BINARY, "--domain", word.Domain(),
                            "--vehicle-id", std::to_string(kVehicleId), "--station",
                            "bench-engaged"}};
  EXPECT_TRUE(word.Until([](const m::EmergencyStop& s) { return s.engaged; }, station))
      << station.Out() << station.Err();
  ::kill(station.Pid(), SIGINT);
  EXPECT_EQ(station.Wait(20s).value_or(-1), 0) << station.Out();

  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--station", "master"},
        std::vector<std::string>{"--engage-button", "/dev/input/event0"},
        std::vector<std::string>{"--release-button", "/dev/input/event0:99999"}}) {
    std::vector<std::string> argv{TELEOP_ESTOP_BINARY, "--domain", word.Domain()};
    argv.insert(argv.end(), bad.begin(), bad.end());
    test::Subprocess setup{argv};
    EXPECT_EQ(setup.Wait(20s).value_or(-1), 2) << bad[0] << " " << bad[1] << setup.Err();
  }
}

}  // namespace
}  // namespace teleop::master

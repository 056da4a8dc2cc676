// A publisher process for the tests: writes one topic at a fixed rate on the loopback profile
// until killed or until --count samples were written. Prints "ready" once its writer exists.
//   teleop_dds_test_publisher --topic vehicle_state --domain 101 --rate 100 [--count N]
//       [--key ID] [--writer-profile NAME --extra-profiles FILE]
//       [--profile lan --interface IP --peer IP]

#include <sys/prctl.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "sample_messages.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/topics.hpp"
#include "teleop/dds/writer.hpp"

namespace {

using namespace std::chrono_literals;
namespace tdds = teleop::dds;

struct Args {
  std::string topic = "vehicle_state";
  std::uint32_t domain = tdds::kDefaultDomainId;
  double rate_hz = 100.0;
  std::uint64_t count = 0;
  std::uint32_t key = 1;
  std::string writer_profile;  // empty: the topic's own
  std::string extra_profiles;  // another profiles file to load first (test profiles)
  std::string profile = "loopback";
  std::string interface_address;
  std::vector<std::string> peers;
};

template <class Msg>
int Run(const Args& args) {
  tdds::ParticipantOptions options;
  options.domain_id = args.domain;
  options.name = "teleop-test-publisher";
  options.profile = args.profile;
  options.interface_address = args.interface_address;
  options.initial_peers = args.peers;
  tdds::Participant participant{options};
  if (!args.extra_profiles.empty()) tdds::LoadProfilesFile(args.extra_profiles);
  tdds::WriterOptions writer_options;
  writer_options.profile = args.writer_profile;
  tdds::Writer<Msg> writer{participant, writer_options};
  std::cout << "ready" << std::endl;
  Msg message = teleop::test::SampleMessage<Msg>();
  message.header.key = args.key;
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>{1.0 / args.rate_hz});
  auto next = std::chrono::steady_clock::now();
  for (std::uint64_t i = 0; args.count == 0 || i < args.count; ++i) {
    writer.Publish(message);
    next += period;
    std::this_thread::sleep_until(next);  // the publisher's own pace, absolute deadlines
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Never outlive the test that started it, even when that test aborts.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  Args args;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const char* value = argv[i + 1];
    if (flag == "--topic") args.topic = value;
    else if (flag == "--domain") args.domain = static_cast<std::uint32_t>(std::stoul(value));
    else if (flag == "--rate") args.rate_hz = std::stod(value);
    else if (flag == "--count") args.count = std::stoull(value);
    else if (flag == "--key") args.key = static_cast<std::uint32_t>(std::stoul(value));
    else if (flag == "--writer-profile") args.writer_profile = value;
    else if (flag == "--extra-profiles") args.extra_profiles = value;
    else if (flag == "--profile") args.profile = value;
    else if (flag == "--interface") args.interface_address = value;
    else if (flag == "--peer") args.peers.emplace_back(value);
    else {
      std::cerr << "unknown flag " << flag << '\n';
      return 2;
    }
  }
  namespace m = teleop::messages;
  try {
    switch (tdds::FindTopic(args.topic).value()) {
      case tdds::TopicId::kDriverControls: return Run<m::DriverControls>(args);
      case tdds::TopicId::kEmergencyStop: return Run<m::EmergencyStop>(args);
      case tdds::TopicId::kVehicleState: return Run<m::VehicleState>(args);
      case tdds::TopicId::kRanges: return Run<m::Ranges>(args);
      case tdds::TopicId::kPlatformState: return Run<m::PlatformState>(args);
      case tdds::TopicId::kHealth: return Run<m::Health>(args);
    }
  } catch (const std::exception& error) {
    std::cerr << "teleop_dds_test_publisher: " << error.what() << '\n';
    return 1;
  }
  return 2;
}

// The cost of DDS Security, in one run: one-way latency of driver_controls (master -> slave)
// and vehicle_state (slave -> master) with security off (lan-insecure), sign-only, encrypted,
// and encrypted with the payload encrypted once more (the governances of teleop-pki.sh
// --sign-only, of its default and of --encrypt-payload), and the time from creating a
// participant to its reader's first matched writer. Over UDPv4 on 127.0.0.1 (the lan profile's
// transport: no shared memory), one process with Fast DDS's in-process delivery off, two
// participants per mode; both stamps come from this host's CLOCK_REALTIME, so source -> reception is one way.
// The modes take turns in blocks of 100 samples, so that load on this shared machine falls on
// all of them alike. The site PKIs are made in a temporary folder.
//   security_bench [--samples 2000] [--period-us 2000] [--discoveries 5] [--domain 160]
// (it runs itself again, "--what discovery", to time discovery in a fresh process).

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "sample_messages.hpp"
#include "teleop/core/quantile.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"

namespace {

using namespace std::chrono_literals;
namespace tdds = teleop::dds;
namespace msg = teleop::messages;
using Clock = std::chrono::steady_clock;

struct Mode {
  const char* name;
  const char* profile;
  const char* pki_options;  // nullptr: no PKI (security off)
};
constexpr Mode kModes[] = {{"off", "lan-insecure", nullptr},
                           {"sign-only", "lan", "--sign-only"},
                           {"encrypted", "lan", ""},
                           {"encrypted+payload", "lan", "--encrypt-payload"}};

tdds::ParticipantOptions Options(const Mode& mode, const std::filesystem::path& dir,
                                 std::uint32_t domain, const char* role) {
  tdds::ParticipantOptions options;
  options.profile = mode.profile;
  options.interface_address = "127.0.0.1";
  options.initial_peers = {"127.0.0.1"};
  options.domain_id = domain;
  options.name = std::string{"teleop-"} + role;
  options.partition = "vehicle_1";
  options.security_dir = dir / role;
  return options;
}

// Latencies of one topic in one mode, in microseconds.
struct Series {
  std::mutex mutex;
  std::vector<double> one_way_us;
  std::atomic<std::uint64_t> received{0};
};

template <class Msg>
tdds::Reader<Msg> MakeReader(tdds::Participant& participant, Series& series) {
  tdds::ReaderOptions options;
  options.max_age = std::chrono::nanoseconds{0};
  options.queue_capacity = 0;
  return tdds::Reader<Msg>{participant, options, [&series](const tdds::Received<Msg>& r) {
                             const double us = static_cast<double>(
                                                   r.reception_stamp_ns -
                                                   r.message.header.source_stamp_ns) /
                                               1e3;
                             {
                               const std::lock_guard lock{series.mutex};
                               series.one_way_us.push_back(us);
                             }
                             series.received.fetch_add(1);
                           }};
}

// Two participants of one mode: the master's side and the slave's side.
struct Pair {
  tdds::Participant master;
  tdds::Participant slave;
  Series controls;
  Series state;
  tdds::Writer<msg::DriverControls> controls_writer{master};
  tdds::Reader<msg::DriverControls> controls_reader = MakeReader<msg::DriverControls>(slave, controls);
  tdds::Writer<msg::VehicleState> state_writer{slave};
  tdds::Reader<msg::VehicleState> state_reader = MakeReader<msg::VehicleState>(master, state);

  Pair(const Mode& mode, const std::filesystem::path& dir, std::uint32_t domain)
      : master{Options(mode, dir, domain, "master")}, slave{Options(mode, dir, domain, "slave")} {}
};

bool WaitFor(const auto& condition, Clock::duration limit) {
  const auto until = Clock::now() + limit;
  while (!condition()) {
    if (Clock::now() > until) return false;
    std::this_thread::sleep_for(100us);
  }
  return true;
}

// One sample, then wait (bounded) for it before the next: a latency, not a throughput.
template <class Msg>
void Send(tdds::Writer<Msg>& writer, Series& series, Msg& message) {
  const std::uint64_t before = series.received.load();
  writer.Publish(message);
  WaitFor([&] { return series.received.load() > before; }, 100ms);
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t samples = 2000;
  auto period = std::chrono::microseconds{2000};
  int discoveries = 5;
  std::uint32_t domain = 160;
  std::string what = "latency";  // "discovery": the child process that measures discovery
  std::string pki_root;          // the child's: the parent's PKIs
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--samples") samples = std::stoul(argv[i + 1]);
    else if (flag == "--period-us") period = std::chrono::microseconds{std::stol(argv[i + 1])};
    else if (flag == "--discoveries") discoveries = std::stoi(argv[i + 1]);
    else if (flag == "--domain") domain = static_cast<std::uint32_t>(std::stoul(argv[i + 1]));
    else if (flag == "--what") what = argv[i + 1];
    else if (flag == "--pki") pki_root = argv[i + 1];
    else {
      std::cerr << "usage: security_bench [--samples N] [--period-us US] [--discoveries N] [--domain D]\n";
      return 2;
    }
  }
  // Separate processes never take Fast DDS's in-process shortcut (which also fails to decode
  // protected payloads): every sample goes through UDP.
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  char pattern[] = "/tmp/teleop_security_bench.XXXXXX";
  if (pki_root.empty() && mkdtemp(pattern) == nullptr) return 2;
  const std::filesystem::path root{pki_root.empty() ? std::string{pattern} : pki_root};
  try {
    std::vector<std::filesystem::path> dirs;
    for (std::size_t m = 0; m < std::size(kModes); ++m) {
      const auto dir = root / kModes[m].name;
      dirs.push_back(dir);
      if (kModes[m].pki_options == nullptr || !pki_root.empty()) continue;
      const std::string command = std::string{TELEOP_PKI_TOOL} + " --dir " + dir.string() +
                                  " init --domain " + std::to_string(domain + m) + " " +
                                  kModes[m].pki_options + " > /dev/null";
      if (std::system(command.c_str()) != 0) throw tdds::SetupError{"teleop-pki failed: " + command};
    }

    // Discovery, in a process of its own (see main): a new slave-side participant and its
    // reader against a running master side, each kept to the end.
    if (what == "discovery") {
      std::vector<std::unique_ptr<tdds::Participant>> keep;
      std::vector<std::unique_ptr<tdds::Writer<msg::DriverControls>>> keep_writers;
      std::vector<std::unique_ptr<tdds::Reader<msg::DriverControls>>> keep_readers;
      std::vector<std::unique_ptr<Series>> keep_series;
      std::printf("discovery: participant creation -> first matched writer (ms), %d each\n",
                  discoveries);
      for (std::size_t m = 0; m < std::size(kModes); ++m) {
        const auto d = domain + static_cast<std::uint32_t>(m);
        keep.push_back(std::make_unique<tdds::Participant>(Options(kModes[m], dirs[m], d, "master")));
        keep_writers.push_back(std::make_unique<tdds::Writer<msg::DriverControls>>(*keep.back()));
        std::vector<double> ms;
        for (int i = 0; i < discoveries; ++i) {
          const auto start = Clock::now();
          keep.push_back(std::make_unique<tdds::Participant>(Options(kModes[m], dirs[m], d, "slave")));
          keep_series.push_back(std::make_unique<Series>());
          keep_readers.push_back(std::make_unique<tdds::Reader<msg::DriverControls>>(
              MakeReader<msg::DriverControls>(*keep.back(), *keep_series.back())));
          auto& reader = *keep_readers.back();
          const bool matched = WaitFor([&] { return reader.Status().matched_writers > 0; }, 10s);
          ms.push_back(matched ? std::chrono::duration<double, std::milli>(Clock::now() - start).count()
                               : 10000.0);
        }
        if (ms.empty()) continue;
        std::printf("  %-17s p50 %7.1f  max %7.1f\n", kModes[m].name, teleop::Quantile(ms, 0.5),
                    *std::max_element(ms.begin(), ms.end()));
      }
      std::fflush(stdout);
      return 0;  // the parent removes the PKIs
    }

    std::vector<std::unique_ptr<Pair>> pairs;
    for (std::size_t m = 0; m < std::size(kModes); ++m) {
      pairs.push_back(std::make_unique<Pair>(kModes[m], dirs[m], domain + static_cast<std::uint32_t>(m)));
    }
    for (std::size_t m = 0; m < pairs.size(); ++m) {
      auto& pair = pairs[m];
      if (!WaitFor([&] { return pair->controls_reader.Status().matched_writers > 0 &&
                                pair->state_reader.Status().matched_writers > 0; }, 10s)) {
        throw tdds::SetupError{std::string{"the "} + kModes[m].name +
                               " participants did not match within 10 s (driver_controls " +
                               std::to_string(pair->controls_reader.Status().matched_writers) +
                               ", vehicle_state " +
                               std::to_string(pair->state_reader.Status().matched_writers) + ")"};
      }
    }
    auto controls = teleop::test::SampleMessage<msg::DriverControls>();
    auto state = teleop::test::SampleMessage<msg::VehicleState>();
    constexpr std::size_t kBlock = 100;
    auto next = Clock::now();
    for (std::size_t done = 0; done < samples; done += kBlock) {
      for (auto& pair : pairs) {
        for (std::size_t i = 0; i < kBlock; ++i) {
          Send(pair->controls_writer, pair->controls, controls);
          Send(pair->state_writer, pair->state, state);
          next += period;
          std::this_thread::sleep_until(next);
        }
      }
    }
    std::printf("one-way latency over UDPv4 on 127.0.0.1 (us), %zu samples per topic and mode\n",
                samples);
    std::printf("  %-16s %-17s %8s %8s %8s %9s\n", "topic", "security", "p50", "p99", "max",
                "+p50");
    for (const char* topic : {"driver_controls", "vehicle_state"}) {
      double off_p50 = 0.0;
      for (std::size_t m = 0; m < std::size(kModes); ++m) {
        Series& series = std::string{topic} == "driver_controls" ? pairs[m]->controls : pairs[m]->state;
        const std::lock_guard lock{series.mutex};
        const double p50 = teleop::Quantile(series.one_way_us, 0.5);
        if (m == 0) off_p50 = p50;
        std::printf("  %-16s %-17s %8.1f %8.1f %8.1f %9.1f   (%zu received)\n", topic,
                    kModes[m].name, p50, teleop::Quantile(series.one_way_us, 0.99),
                    series.one_way_us.empty() ? 0.0
                        : *std::max_element(series.one_way_us.begin(), series.one_way_us.end()),
                    p50 - off_p50, series.one_way_us.size());
      }
    }
    // Discovery in a fresh process: in this one, participants made on a domain where others
    // were just deleted sometimes did not match at all, which separate processes never see.
    const std::string child = std::filesystem::read_symlink("/proc/self/exe").string() +
                              " --what discovery --pki " + root.string() + " --discoveries " +
                              std::to_string(discoveries) + " --domain " + std::to_string(domain);
    std::fflush(stdout);
    if (std::system(child.c_str()) != 0) throw tdds::SetupError{"the discovery run failed"};
  } catch (const std::exception& error) {
    std::cerr << "security_bench: " << error.what() << "\n";
    if (pki_root.empty()) std::filesystem::remove_all(root);
    return 2;
  }
  std::filesystem::remove_all(root);
  return 0;
}

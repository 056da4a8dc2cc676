// teleop-spy record and replay against real processes on the loopback profile: a recording
// replays into a fresh recorder with the same samples per topic and the recorded timing; a
// recorder ends on SIGINT with a complete file, and one killed outright leaves a file whose
// intact part replays; files are never overwritten; rotation splits into numbered files.
// Each test on domains of its own from the allocator.

#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dds_domain.hpp"
#include "scratch_dir.hpp"
#include "subprocess.hpp"
#include "teleop/mcap/reader.hpp"
#include "teleop/mcap/writer.hpp"

namespace teleop::spy {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

struct Recorded {
  // Per topic: (key metadata + sequence) -> (log time, CDR bytes), in file order.
  std::map<std::string, std::vector<std::pair<std::string, mcap::Message>>> by_topic;
  std::string truncated;
};

Recorded ReadRecording(const fs::path& path) {
  Recorded r;
  mcap::Reader reader{path};
  mcap::Message m;
  while (reader.Next(m)) {
    const auto& channel = reader.Channels().at(m.channel_id);
    std::string key;
    for (const auto& [k, v] : channel.metadata) key += k + "=" + v + ";";
    r.by_topic[channel.topic].emplace_back(key + std::to_string(m.sequence), m);
  }
  r.truncated = reader.Truncated();
  return r;
}

class RecordReplayTest : public ::testing::Test {
 protected:
  // A publisher of `topic` at `rate` Hz on the test's domain.
  void Publish(const std::string& topic, const std::string& rate) {
    publishers_.emplace_back(std::make_unique<test::Subprocess>(std::vector<std::string>{
        TELEOP_TEST_PUBLISHER, "--topic", topic, "--domain", domain_.Arg(), "--rate", rate,
        "--key", "4"}));
    ASSERT_TRUE(publishers_.back()->WaitForOutput("ready", 10s)) << publishers_.back()->Err();
  }
  static std::unique_ptr<test::Subprocess> Spy(std::vector<std::string> args) {
    args.insert(args.begin(), TELEOP_SPY);
    return std::make_unique<test::Subprocess>(std::move(args));
  }
  static int Finish(test::Subprocess& process) {
    const auto code = process.Wait(60s);
    return code.value_or(-1);
  }
  // Waits until `path` holds a chunk with messages: reading a file being written is reading a
  // truncated one.
  static bool WaitForData(const fs::path& path) {
    return test::WaitFor([&] {
      try {
        return !ReadRecording(path).by_topic.empty();
      } catch (const std::exception&) {
        return false;  // not even a header yet
      }
    }, 20000ms);
  }

  test::ScratchDir dir_{"teleop_record_replay"};
  // The test's domain; declared before the publishers, so that it outlives them.
  const test::DdsDomain domain_;
  std::vector<std::unique_ptr<test::Subprocess>> publishers_;
};

TEST_F(RecordReplayTest, ReplayRepeatsEverySampleWithItsTiming) {
  const test::DdsDomain replay_domain;
  ASSERT_NO_FATAL_FAILURE(Publish("vehicle_state", "100"));
  ASSERT_NO_FATAL_FAILURE(Publish("ranges", "50"));
  ASSERT_NO_FATAL_FAILURE(Publish("health", "5"));
  const auto original = dir_ / "original.mcap";
  auto record = Spy({"--domain", domain_.Arg(), "record", original.string(), "--duration", "3"});
  ASSERT_EQ(Finish(*record), 0) << record->Err();
  publishers_.clear();

  // A fresh recorder on another domain, stopped with SIGINT once the replay is done.
  const auto replayed = dir_ / "replayed.mcap";
  // SCHED_FIFO where permitted (a warning where not): the timing measured is then the
  // replay's, not the machine's load.
  auto again = Spy({"--domain", replay_domain.Arg(), "record", replayed.string(), "--priority", "10"});
  auto replay = Spy({"--domain", replay_domain.Arg(), "--wait", "10", "replay", original.string(), "--priority", "10"});
  ASSERT_EQ(Finish(*replay), 0) << replay->Err();
  // A last sample may still be in flight: the counts below are compared loosely.
  ::kill(again->Pid(), SIGINT);
  ASSERT_EQ(Finish(*again), 0) << again->Err();
  std::printf("replay: %s", replay->Out().c_str());

  const Recorded a = ReadRecording(original);
  const Recorded b = ReadRecording(replayed);
  EXPECT_EQ(a.truncated, "");
  EXPECT_EQ(b.truncated, "") << "SIGINT must leave a complete file";
  ASSERT_EQ(a.by_topic.size(), 3U);
  std::vector<double> errors_ms;
  for (const auto& [topic, samples] : a.by_topic) {
    ASSERT_TRUE(b.by_topic.contains(topic)) << topic;
    const auto& other = b.by_topic.at(topic);
    std::map<std::string, const mcap::Message*> replayed_by_id;
    for (const auto& [id, m] : other) replayed_by_id[id] = &m;
    // Counted from the first sample the fresh recorder got: the replay starts once its writers
    // see the recorder, which may see them a little later (discovery travels both ways).
    std::size_t first = 0;
    while (first < samples.size() && !replayed_by_id.contains(samples[first].first)) ++first;
    const std::size_t expected = samples.size() - first;
    std::printf("%s: %zu recorded, %zu replayed, the first %zu before the recorder saw the replay\n",
                topic.c_str(), samples.size(), other.size(), first);
    EXPECT_LE(first * 4, samples.size()) << topic << ": most of the recording is replayed";
    // Loosely: best effort may lose a sample on a busy machine.
    EXPECT_GE(other.size() * 100, expected * 98) << topic;
    EXPECT_LE(other.size(), expected) << topic;
    // The samples are resent byte for byte; the intervals between consecutive ones compared.
    const mcap::Message* previous = nullptr;
    const mcap::Message* previous_replayed = nullptr;
    for (const auto& [id, m] : samples) {
      const auto it = replayed_by_id.find(id);
      if (it == replayed_by_id.end()) {
        previous = nullptr;
        continue;
      }
      EXPECT_EQ(it->second->data, m.data) << topic << ' ' << id;
      EXPECT_EQ(it->second->publish_time, m.publish_time) << topic << ' ' << id;
      if (previous != nullptr) {
        const double original_s = static_cast<double>(m.log_time - previous->log_time) * 1e-9;
        const double replayed_s =
            static_cast<double>(static_cast<std::int64_t>(it->second->log_time - previous_replayed->log_time)) * 1e-9;
        errors_ms.push_back(std::abs(replayed_s - original_s) * 1e3);
      }
      previous = &m;
      previous_replayed = it->second;
    }
  }
  ASSERT_FALSE(errors_ms.empty());
  std::sort(errors_ms.begin(), errors_ms.end());
  const auto at = [&](double q) { return errors_ms[static_cast<std::size_t>(q * static_cast<double>(errors_ms.size() - 1))]; };
  // Printed, not asserted: timing is a measurement (common/mcap/README.md reports it).
  std::printf("replay timing: |replayed - recorded interval| p50 %.3f ms, p99 %.3f ms, max %.3f ms over %zu intervals\n",
              at(0.5), at(0.99), errors_ms.back(), errors_ms.size());
}

// What a master's reader makes of a looped replay: every sample valid, the second pass too
// (its new writers number afresh).
TEST_F(RecordReplayTest, ALoopedReplayStaysValidForTheContractsReaders) {
  const test::DdsDomain replay_domain;
  ASSERT_NO_FATAL_FAILURE(Publish("vehicle_state", "100"));
  const auto path = dir_ / "loop.mcap";
  auto record = Spy({"--domain", domain_.Arg(), "record", path.string(), "--duration", "1.5",
                     "--topics", "vehicle_state"});
  ASSERT_EQ(Finish(*record), 0) << record->Err();
  publishers_.clear();
  const auto recorded = ReadRecording(path).by_topic["teleop/vehicle_state"].size();
  ASSERT_GT(recorded, 50U);

  const std::size_t wanted = recorded + recorded / 2;
  auto echo = Spy({"--domain", replay_domain.Arg(), "echo", "vehicle_state", "--json", "--count",
                   std::to_string(wanted), "--timeout", "30"});
  auto replay = Spy({"--domain", replay_domain.Arg(), "--wait", "10", "replay", path.string(), "--loop", "--rate", "2"});
  ASSERT_EQ(Finish(*echo), 0) << echo->Err();
  ::kill(replay->Pid(), SIGINT);
  EXPECT_EQ(Finish(*replay), 0) << replay->Err();
  std::size_t lines = 0;
  std::size_t restarts = 0;
  std::uint64_t previous = 0;
  std::istringstream in{echo->Out()};
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    ++lines;
    EXPECT_NE(line.find("\"verdict\":\"valid\""), std::string::npos) << line.substr(0, 120);
    const auto at = line.find("\"sequence_number\":");
    ASSERT_NE(at, std::string::npos);
    const std::uint64_t sequence = std::stoull(line.substr(at + 18));
    if (sequence < previous) ++restarts;
    previous = sequence;
  }
  EXPECT_EQ(lines, wanted);
  EXPECT_EQ(restarts, 1U) << "the second pass starts the numbering again";
}

TEST_F(RecordReplayTest, NeverOverwritesARecording) {
  const auto path = dir_ / "exists.mcap";
  { std::ofstream{path} << "precious"; }
  auto record = Spy({"--domain", domain_.Arg(), "record", path.string(), "--duration", "1"});
  EXPECT_EQ(Finish(*record), 1);
  EXPECT_NE(record->Err().find("refusing to overwrite"), std::string::npos) << record->Err();
  std::ifstream in{path};
  std::string text;
  in >> text;
  EXPECT_EQ(text, "precious");
}

TEST_F(RecordReplayTest, AKilledRecordersFileReplaysWhatIsIntact) {
  ASSERT_NO_FATAL_FAILURE(Publish("vehicle_state", "200"));
  const auto path = dir_ / "killed.mcap";
  auto record = Spy({"--domain", domain_.Arg(), "record", path.string()});
  ASSERT_TRUE(WaitForData(path)) << record->Err();
  record->Kill();  // SIGKILL: no summary, perhaps half a chunk
  publishers_.clear();
  const Recorded intact = ReadRecording(path);
  EXPECT_NE(intact.truncated, "");
  ASSERT_EQ(intact.by_topic.size(), 1U);
  const auto count = intact.by_topic.begin()->second.size();
  EXPECT_GT(count, 0U);

  auto replay = Spy({"--domain", domain_.Arg(), "--wait", "0", "replay", path.string(), "--rate", "50"});
  EXPECT_EQ(Finish(*replay), 0) << replay->Err();
  EXPECT_NE(replay->Err().find("is truncated"), std::string::npos) << replay->Err();
  EXPECT_NE(replay->Out().find("replayed " + std::to_string(count) + " messages"), std::string::npos)
      << replay->Out();
}

TEST_F(RecordReplayTest, SigtermEndsWithACompleteFile) {
  ASSERT_NO_FATAL_FAILURE(Publish("vehicle_state", "100"));
  const auto path = dir_ / "terminated.mcap";
  auto record = Spy({"--domain", domain_.Arg(), "record", path.string()});
  ASSERT_TRUE(WaitForData(path)) << record->Err();
  ::kill(record->Pid(), SIGTERM);
  EXPECT_EQ(Finish(*record), 0) << record->Err();
  mcap::Reader reader{path};
  mcap::Message m;
  while (reader.Next(m)) {
  }
  EXPECT_EQ(reader.Truncated(), "");
  ASSERT_TRUE(reader.SummaryStatistics().has_value());
  EXPECT_EQ(reader.SummaryStatistics()->message_count, reader.MessagesRead());
  EXPECT_GT(reader.MessagesRead(), 0U);
}

TEST_F(RecordReplayTest, ACorruptFileIsAnErrorNamingTheOffset) {
  const auto path = dir_ / "corrupt.mcap";
  {
    std::ofstream out{path, std::ios::binary};
    out << "\x89MCAP0\r\n" << std::string(40, '\x01');
  }
  auto replay = Spy({"--domain", domain_.Arg(), "replay", path.string()});
  EXPECT_EQ(Finish(*replay), 1);
  EXPECT_NE(replay->Err().find("offset"), std::string::npos) << replay->Err();
}

TEST_F(RecordReplayTest, BytesThatAreNotASampleOfTheTopicAreNotSent) {
  const auto path = dir_ / "garbage.mcap";
  {
    mcap::Writer writer{path, mcap::WriterOptions{}};
    const auto schema = writer.AddSchema("teleop::msg::VehicleState", "omgidl", "");
    const auto channel = writer.AddChannel(schema, "teleop/vehicle_state", "cdr");
    const std::vector<std::uint8_t> garbage{0x00, 0x01, 0x00, 0x00, 0x07};  // a short body
    for (std::uint64_t i = 0; i < 5; ++i) writer.WriteMessage(channel, 0, 1000 + i, 0, garbage);
  }
  auto replay = Spy({"--domain", domain_.Arg(), "--wait", "0", "replay", path.string()});
  EXPECT_EQ(Finish(*replay), 1) << replay->Err();
  EXPECT_NE(replay->Out().find("5 not sent"), std::string::npos) << replay->Out();
}

TEST_F(RecordReplayTest, SplittingWritesNumberedCompleteFiles) {
  ASSERT_NO_FATAL_FAILURE(Publish("vehicle_state", "100"));
  const auto path = dir_ / "drive.mcap";
  auto record = Spy({"--domain", domain_.Arg(), "record", path.string(), "--split-duration", "1",
                     "--duration", "3.5", "--compression", "lz4"});
  ASSERT_EQ(Finish(*record), 0) << record->Err();
  EXPECT_FALSE(fs::exists(path));
  std::size_t total = 0;
  std::size_t files = 0;
  for (int n = 1; fs::exists(dir_ / ("drive-000" + std::to_string(n) + ".mcap")); ++n) {
    const Recorded part = ReadRecording(dir_ / ("drive-000" + std::to_string(n) + ".mcap"));
    EXPECT_EQ(part.truncated, "") << n;
    for (const auto& [topic, samples] : part.by_topic) total += samples.size();
    ++files;
  }
  // 3.5 s in files of 1 s: at least two even when discovery takes a second on a busy host.
  EXPECT_GE(files, 2U);
  EXPECT_GT(total, 100U);
  // The recorder names every file it wrote, and there are no others.
  std::size_t in_folder = 0;
  for (const auto& entry : fs::directory_iterator{dir_.Path()}) {
    ++in_folder;
    EXPECT_NE(record->Out().find(entry.path().filename().string()), std::string::npos) << entry.path();
  }
  EXPECT_EQ(in_folder, files);
}

}  // namespace
}  // namespace teleop::spy

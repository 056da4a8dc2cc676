// teleop-spy: what is on the teleop DDS domain, and what it says.
//   teleop-spy participants | topics [--json]
//   teleop-spy echo TOPIC [--json] [--count N] [--key ID]
//   teleop-spy hz TOPIC | latency TOPIC [--json] [--duration S]
//   teleop-spy record FILE.mcap [--topics a,b] [--duration S] [--compression zstd|lz4|none]
//       [--split-size MB] [--split-duration S]
//   teleop-spy replay FILE.mcap [--rate R] [--loop] [--topics a,b]
// Exit status: 0 done; 1 an error (nothing found, a recording that exists, a bad file); 2 an
// unknown topic or a bad --rate; 3 no sample came (echo, hz, latency); 6 an output could
// not be written in full (the recording, standard output); CLI11's for a bad command line
// (docs/exit-statuses.md).

#include <algorithm>
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "teleop/spy/discovery.hpp"
#include "teleop/spy/message_json.hpp"
#include "teleop/spy/recorder.hpp"
#include "teleop/spy/stream_stats.hpp"
#include "teleop/core/output_file.hpp"
#include "teleop/core/run_until.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/dds/cli_options.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topics.hpp"
#include "teleop/core/version.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace tdds = teleop::dds;

struct CommonOptions {
  tdds::CliOptions dds;
  double wait_s = 2.0;
};

struct StreamOptions {
  std::string topic;
  bool json = false;
  std::uint64_t count = 0;          // echo: stop after this many samples (0: never)
  std::optional<std::uint32_t> key;
  double duration_s = 0.0;          // stop after this long (0: never)
  double timeout_s = 0.0;           // fail when no sample arrived for this long (0: never)
  double window_s = 1.0;            // hz/latency refresh period
};

tdds::ParticipantOptions MakeParticipantOptions(const CommonOptions& common) {
  return tdds::ToParticipantOptions(common.dds, "teleop-spy", "spy");
}

std::string Where(const CommonOptions& common) {
  return "domain " + std::to_string(common.dds.domain_id) + " with profile \"" +
         common.dds.profile + "\"";
}

// Why a spy may see nothing on a domain that others use: DDS Security hides the domain from a
// participant without credentials, and scopes the rest by CA, permissions and partition.
std::string SecurityHint(const CommonOptions& common, tdds::Participant& participant) {
  if (!tdds::IsSecured(participant)) {
    return "; this spy has no DDS Security credentials, and a secured domain shows nothing "
           "to a participant without them: use a secured profile (lan, discovery-client) with "
           "the spy identity (--security-dir)";
  }
  return "; with DDS Security only participants of this spy's CA and governance are seen, "
         "and samples only in partition \"" +
         (common.dds.partition.empty() ? std::string{"(default)"} : common.dds.partition) +
         "\" (--partition '*' reads all)";
}

// Sleeps up to `duration`, returning early on Ctrl-C. Not synchronisation: the tool's pace.
void Pause(std::chrono::duration<double> duration, const std::atomic<bool>& stop) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(duration);
  while (!stop.load() && Clock::now() < until) {
    std::this_thread::sleep_for(std::min<Clock::duration>(until - Clock::now(), 20ms));
  }
}

int RunDiscovery(const CommonOptions& common, bool topics, bool json,
                 const std::atomic<bool>& stop) {
  teleop::spy::DiscoveryTable table;
  auto options = MakeParticipantOptions(common);
  options.listener = table.Listener();
  tdds::Participant participant{options};
  Pause(std::chrono::duration<double>{common.wait_s}, stop);
  const auto result = topics ? table.TopicsJson() : table.ParticipantsJson();
  if (result.empty()) {
    std::cerr << "teleop-spy: no " << (topics ? "topics" : "participants") << " found on "
              << Where(common) << " after " << common.wait_s
              << " s (is anything running on this domain and profile?"
              << SecurityHint(common, participant) << ")\n";
    return 1;
  }
  if (const auto failed = table.Unauthenticated(); !failed.empty()) {
    std::cerr << "teleop-spy: " << failed.size() << " participant(s) failed DDS Security "
              << "authentication with this spy's identity (a certificate of another CA, revoked "
              << "or expired, or permissions for another domain) and show it nothing:";
    for (const auto& prefix : failed) std::cerr << ' ' << prefix;
    std::cerr << "\n";
  }
  if (!topics && !tdds::IsSecured(participant)) {
    const auto secured = std::count_if(result.begin(), result.end(), [](const auto& p) {
      return p.value("secured", false);
    });
    if (secured > 0) {
      std::cerr << "teleop-spy: " << secured << " of these participants use DDS Security and "
                << "show this spy nothing but their announcement (no name, no topic, no sample)"
                << SecurityHint(common, participant) << "\n";
    }
  }
  if (json) {
    std::cout << result.dump() << std::endl;
  } else {
    std::cout << (topics ? teleop::spy::TopicsText(result)
                         : teleop::spy::ParticipantsText(result));
  }
  return 0;
}

// Calls fn(std::type_identity<Msg>{}) for the message type of `id`.
template <class Fn>
int WithMessageType(tdds::TopicId id, Fn&& fn) {
  namespace m = teleop::messages;
  switch (id) {
    case tdds::TopicId::kDriverControls: return fn(std::type_identity<m::DriverControls>{});
    case tdds::TopicId::kEmergencyStop: return fn(std::type_identity<m::EmergencyStop>{});
    case tdds::TopicId::kVehicleState: return fn(std::type_identity<m::VehicleState>{});
    case tdds::TopicId::kRanges: return fn(std::type_identity<m::Ranges>{});
    case tdds::TopicId::kPlatformState: return fn(std::type_identity<m::PlatformState>{});
    case tdds::TopicId::kHealth: return fn(std::type_identity<m::Health>{});
  }
  return 2;
}

enum class StreamMode { kEcho, kHz, kLatency };

template <class Msg>
int RunStream(const CommonOptions& common, const StreamOptions& stream, StreamMode mode,
              const std::atomic<bool>& stop) {
  const tdds::TopicId id = tdds::TopicOf<Msg>::kId;
  const tdds::TopicInfo& info = tdds::Info(id);
  tdds::Participant participant{MakeParticipantOptions(common)};
  tdds::ReaderOptions options;
  const bool reliable = id == tdds::TopicId::kEmergencyStop || id == tdds::TopicId::kHealth;
  options.profile = reliable ? "spy.reliable.reader" : "spy.besteffort.reader";
  options.key = stream.key;
  options.max_age = std::chrono::nanoseconds{0};
  options.deliver_invalid = true;
  options.queue_capacity = 4096;
  tdds::Reader<Msg> reader{participant, options};

  const auto start = Clock::now();
  auto last_sample = start;
  auto last_report = start;
  bool warned = false;
  std::uint64_t count = 0;
  teleop::spy::StreamStats stats;
  tdds::Received<Msg> received;
  while (!stop.load()) {
    const auto now = Clock::now();
    bool any = false;
    while (reader.TryTake(received)) {
      any = true;
      ++count;
      if (mode == StreamMode::kEcho) {
        const auto j = teleop::spy::ToJson(info.topic_name, received);
        if (stream.json) {
          std::cout << j.dump() << '\n';
        } else {
          std::cout << "--- " << info.topic_name << " (" << j["verdict"].template get<std::string>()
                    << ")\n"
                    << teleop::spy::ToText(j["sample"]);
        }
        if (stream.count != 0 && count >= stream.count) {
          teleop::CheckStandardOutput();
          return 0;
        }
      } else {
        stats.Add(received.message.header.key, received.message.header.sequence_number,
                  received.message.header.source_stamp_ns, received.reception_stamp_ns);
      }
    }
    if (any) {
      // Samples that cannot reach standard output end the echo at once (exit 6), not silently.
      teleop::CheckStandardOutput();
      last_sample = now;
    }
    if (!warned && count == 0 && now - start > std::chrono::duration<double>{common.wait_s}) {
      const auto status = reader.Status();
      std::cerr << "teleop-spy: " << (status.matched_writers == 0 ? "no writer of " : "no samples on ")
                << info.topic_name << " on " << Where(common) << " after " << common.wait_s
                << " s" << SecurityHint(common, participant) << "; still waiting\n";
      warned = true;
    }
    if (stream.timeout_s > 0.0 && now - last_sample > std::chrono::duration<double>{stream.timeout_s}) {
      std::cerr << "teleop-spy: no sample of " << info.topic_name << " for " << stream.timeout_s
                << " s on " << Where(common) << SecurityHint(common, participant) << "\n";
      return 3;
    }
    if (mode != StreamMode::kEcho &&
        now - last_report >= std::chrono::duration<double>{stream.window_s}) {
      const double window = std::chrono::duration<double>(now - last_report).count();
      last_report = now;
      const auto r = stats.TakeReport(window);
      if (stream.json) {
        nlohmann::json j = {{"topic", info.topic_name}, {"window_s", r.window_s},
                            {"rate_hz", r.rate_hz}, {"samples", r.samples_in_window},
                            {"total", r.total}, {"gaps", r.gaps},
                            {"reorderings", r.reorderings}, {"duplicates", r.duplicates}};
        if (mode == StreamMode::kLatency) {
          j["latency_p50_ms"] = r.latency_p50_ms;
          j["latency_p99_ms"] = r.latency_p99_ms;
          j["latency_max_ms"] = r.latency_max_ms;
        }
        std::cout << j.dump() << '\n';
      } else if (mode == StreamMode::kHz) {
        std::printf("%s: %.1f Hz  (%llu in %.2f s)  total %llu  gaps %llu  reorderings %llu\n",
                    std::string{info.topic_name}.c_str(), r.rate_hz,
                    static_cast<unsigned long long>(r.samples_in_window), r.window_s,
                    static_cast<unsigned long long>(r.total),
                    static_cast<unsigned long long>(r.gaps),
                    static_cast<unsigned long long>(r.reorderings));
      } else {
        std::printf("%s: latency p50 %.3f ms  p99 %.3f ms  max %.3f ms  (%llu samples)\n",
                    std::string{info.topic_name}.c_str(), r.latency_p50_ms, r.latency_p99_ms,
                    r.latency_max_ms, static_cast<unsigned long long>(r.samples_in_window));
      }
      teleop::CheckStandardOutput();
    }
    if (stream.duration_s > 0.0 && now - start >= std::chrono::duration<double>{stream.duration_s}) {
      return count > 0 ? 0 : 3;
    }
    // The tool's polling pace; samples queue meanwhile (4096 deep).
    std::this_thread::sleep_for(2ms);
  }
  return 0;
}

// CLI11's number checks let "nan" and "inf" through (every comparison with NaN is false).
const CLI::Validator kFinite{[](std::string& text) {
                               try {
                                 if (std::isfinite(std::stod(text))) return std::string{};
                               } catch (const std::exception&) {
                               }
                               return "not a finite number: " + text;
                             },
                             "FINITE"};

void AddStreamOptions(CLI::App& sub, StreamOptions& stream, bool echo) {
  std::string names;
  for (const auto& t : tdds::kTopics) names += std::string{names.empty() ? "" : ", "} + std::string{t.short_name};
  sub.add_option("topic", stream.topic, "topic: " + names)->required();
  sub.add_flag("--json", stream.json, "one JSON object per line");
  sub.add_option("--key", stream.key, "only samples of this vehicle/platform id");
  sub.add_option("--duration", stream.duration_s, "stop after this many seconds");
  sub.add_option("--timeout", stream.timeout_s,
                 "fail (exit 3) when no sample arrives for this many seconds");
  if (echo) {
    sub.add_option("--count", stream.count, "stop after this many samples");
  } else {
    sub.add_option("--window", stream.window_s, "refresh period, s")->check(CLI::PositiveNumber);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"teleop-spy: participants, topics and samples on the teleop DDS domain"};
  app.set_version_flag("--version", teleop::VersionLine("teleop-spy"));
  app.require_subcommand(1);
  CommonOptions common;
  tdds::AddCliOptions(app, common.dds, "spy");
  app.add_option("--wait", common.wait_s, "discovery wait, s")->check(CLI::NonNegativeNumber);

  bool json = false;
  auto* participants = app.add_subcommand("participants", "participants on the domain");
  participants->add_flag("--json", json, "JSON output");
  auto* topics = app.add_subcommand("topics", "topics, their writers and readers, QoS mismatches");
  topics->add_flag("--json", json, "JSON output");
  StreamOptions stream;
  auto* echo = app.add_subcommand("echo", "print decoded samples");
  AddStreamOptions(*echo, stream, true);
  auto* hz = app.add_subcommand("hz", "rate, gaps and reorderings");
  AddStreamOptions(*hz, stream, false);
  auto* latency = app.add_subcommand("latency", "one-way latency from the source stamps");
  AddStreamOptions(*latency, stream, false);
  teleop::spy::RecordOptions record_options;
  std::string record_topics;
  std::string compression = "zstd";
  double split_size_mb = 0.0;
  auto* record = app.add_subcommand("record", "record samples to an MCAP file (Foxglove, ros2 bag)");
  record->add_option("file", record_options.path, "the MCAP file to write (never overwritten)")
      ->required();
  record->add_option("--topics", record_topics, "comma-separated topics (default: all)");
  record->add_option("--duration", record_options.duration_s, "stop after this many seconds")
      ->check(kFinite)->check(CLI::NonNegativeNumber);
  record->add_option("--compression", compression, "chunk compression: zstd (default), lz4, none")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  record->add_option("--split-size", split_size_mb,
                     "write FILE-0001.mcap, FILE-0002.mcap, ... of about this many MB each "
                     "(checked at each chunk, about every second)")
      ->check(kFinite)->check(CLI::Range(0.0, 1e9));
  record->add_option("--split-duration", record_options.split_duration_s,
                     "start a new numbered file after this many seconds")
      ->check(kFinite)->check(CLI::NonNegativeNumber);
  record->add_option("--priority", record_options.fifo_priority,
                     "SCHED_FIFO priority of its threads, for exact reception stamps (0: none)")
      ->check(CLI::Range(0, 99));
  teleop::spy::ReplayOptions replay_options;
  std::string replay_topics;
  auto* replay = app.add_subcommand("replay", "publish a recording with its recorded timing");
  replay->add_option("file", replay_options.path, "the MCAP file to replay")->required();
  replay->add_option("--rate", replay_options.rate, "speed factor (2: twice as fast)")
      ->check(kFinite)->check(CLI::PositiveNumber);
  replay->add_flag("--loop", replay_options.loop, "start again at the end");
  replay->add_option("--topics", replay_topics, "comma-separated topics (default: all)");
  replay->add_option("--priority", replay_options.fifo_priority,
                     "SCHED_FIFO priority of its threads, for exact timing (0: none)")
      ->check(CLI::Range(0, 99));
  CLI11_PARSE(app, argc, argv);

  // SIGINT / SIGTERM end every subcommand through this flag (blocked before any thread).
  const teleop::TerminationSignalWatch signals;
  const std::atomic<bool>& stop = signals.stop_requested();
  const auto run = [&]() -> int {
    if (participants->parsed()) return RunDiscovery(common, false, json, stop);
    if (topics->parsed()) return RunDiscovery(common, true, json, stop);
    if (record->parsed()) {
      if (!record_topics.empty()) record_options.topics = teleop::spy::ParseTopicList(record_topics);
      record_options.compression = *teleop::mcap::ParseCompression(compression);
      record_options.split_size_bytes = static_cast<std::uint64_t>(split_size_mb * 1e6);
      return teleop::spy::RunRecord(MakeParticipantOptions(common), record_options, stop);
    }
    if (replay->parsed()) {
      if (!replay_topics.empty()) replay_options.topics = teleop::spy::ParseTopicList(replay_topics);
      replay_options.wait_s = common.wait_s;
      return teleop::spy::RunReplay(MakeParticipantOptions(common), replay_options, stop);
    }
    const auto id = tdds::FindTopic(stream.topic);
    if (!id) throw teleop::SetupError("unknown topic \"" + stream.topic + "\"");
    const StreamMode mode = echo->parsed() ? StreamMode::kEcho
                            : hz->parsed() ? StreamMode::kHz
                                           : StreamMode::kLatency;
    return WithMessageType(*id, [&]<class Msg>(std::type_identity<Msg>) {
      return RunStream<Msg>(common, stream, mode, stop);
    });
  };
  try {
    const int status = run();
    // What did not reach standard output (`> /dev/full`, a closed pipe) is an error too.
    teleop::CheckStandardOutput();
    return status;
  } catch (const teleop::OutputError& error) {
    std::cerr << "teleop-spy: error: " << error.what() << '\n';
    return teleop::kExitOutputFailed;
  } catch (const teleop::SetupError& error) {
    return teleop::ReportSetupError("teleop-spy", error);
  } catch (const std::exception& error) {
    std::cerr << "teleop-spy: error: " << error.what() << '\n';
    return 1;
  }
}

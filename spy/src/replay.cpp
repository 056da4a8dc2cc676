// teleop-spy replay: a recording's samples back on the domain, with their recorded timing.

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include "teleop/core/setup_error.hpp"
#include "teleop/spy/recorder.hpp"
#include "teleop/mcap/reader.hpp"

namespace teleop::spy {

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr auto kOthersWait = 1s;

// What one channel of the file replays on: its topic, or nothing (skipped).
struct Route {
  std::optional<dds::TopicId> topic;
};

// A first pass: every channel, and whether the file is readable at all.
struct Scan {
  std::map<std::uint16_t, mcap::Channel> channels;
  std::map<std::uint16_t, mcap::Schema> schemas;
  std::uint64_t messages = 0;
  std::string truncated;
  std::string error;
};

Scan ScanFile(const std::filesystem::path& path) {
  Scan scan;
  mcap::Reader reader{path};
  mcap::Message message;
  try {
    while (reader.Next(message)) ++scan.messages;
  } catch (const mcap::FormatError& error) {
    scan.error = error.what();
  }
  scan.channels = reader.Channels();
  scan.schemas = reader.Schemas();
  scan.truncated = reader.Truncated();
  return scan;
}

}  // namespace

int RunReplay(const dds::ParticipantOptions& participant_options, const ReplayOptions& options,
              const std::atomic<bool>& stop) {
  if (!(options.rate > 0.0)) throw SetupError("--rate must be a positive number");
  const Scan scan = ScanFile(options.path);

  // Each channel to its topic, when the file's schema is the type this build knows.
  std::map<std::uint16_t, Route> routes;
  std::map<dds::TopicId, std::uint64_t> per_topic;
  for (const auto& [id, channel] : scan.channels) {
    Route route;
    const auto topic = dds::FindTopic(channel.topic);
    const auto schema = scan.schemas.find(channel.schema_id);
    if (!topic) {
      std::cerr << "teleop-spy: skipping channel " << id << ": \"" << channel.topic
                << "\" is not a topic of the contract\n";
    } else if (channel.message_encoding != "cdr" || schema == scan.schemas.end() ||
               schema->second.name != dds::Info(*topic).type_name) {
      std::cerr << "teleop-spy: skipping channel " << id << " (" << channel.topic
                << "): its encoding \"" << channel.message_encoding << "\" and schema \""
                << (schema == scan.schemas.end() ? std::string{} : schema->second.name)
                << "\" are not cdr and " << dds::Info(*topic).type_name << "\n";
    } else if (options.topics.empty() ||
               std::find(options.topics.begin(), options.topics.end(), *topic) != options.topics.end()) {
      route.topic = topic;
      per_topic.try_emplace(*topic, 0);
    }
    routes[id] = route;
  }
  if (per_topic.empty()) {
    std::cerr << "teleop-spy: " << options.path.string() << " holds nothing to replay"
              << (scan.error.empty() ? "" : ": " + scan.error) << "\n";
    return 1;
  }

  RequestFifoPriority(options.fifo_priority);
  dds::Participant participant{participant_options};
  std::cerr << "teleop-spy: replaying " << scan.messages << " messages of "
            << options.path.string() << " at rate " << options.rate
            << (options.loop ? ", looping" : "") << "\n";
  std::uint64_t replayed = 0;
  std::uint64_t write_errors = 0;
  std::string error;
  do {
    // New writers for each pass: readers take a new writer's sequence numbers afresh, so that
    // a looped recording is not rejected as going backwards.
    std::map<dds::TopicId, std::unique_ptr<dds::SerializedWriter>> writers;
    for (const auto& [topic, count] : per_topic) {
      writers[topic] = std::make_unique<dds::SerializedWriter>(participant, topic);
    }
    // Best-effort samples written before a reader matched are gone: wait for readers, up to
    // --wait, but no longer than kOthersWait after the first reader of any topic appeared, so
    // that topics nobody reads (a master reads only the vehicle state) do not hold it up.
    auto wait_until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>{options.wait_s});
    bool any_matched = false;
    while (!stop.load() && Clock::now() < wait_until) {
      const auto matched = std::count_if(writers.begin(), writers.end(),
                                         [](const auto& w) { return w.second->MatchedReaders() > 0; });
      if (static_cast<std::size_t>(matched) == writers.size()) break;
      if (matched > 0 && !any_matched) {
        any_matched = true;
        wait_until = std::min(wait_until, Clock::now() + kOthersWait);
      }
      std::this_thread::sleep_for(10ms);
    }
    mcap::Reader reader{options.path};
    mcap::Message message;
    std::optional<std::uint64_t> first_log_time;
    const auto start = Clock::now();
    try {
      while (!stop.load() && reader.Next(message)) {
        const Route& route = routes[message.channel_id];
        if (!route.topic) continue;
        if (!first_log_time) first_log_time = message.log_time;
        // Log times as recorded; one earlier than its predecessor goes out at once.
        const double offset_s =
            message.log_time > *first_log_time
                ? static_cast<double>(message.log_time - *first_log_time) * 1e-9 / options.rate
                : 0.0;
        std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>{offset_s}));
        if (writers[*route.topic]->Write(message.data)) {
          ++per_topic[*route.topic];
          ++replayed;
        } else {
          ++write_errors;
        }
      }
    } catch (const mcap::FormatError& e) {
      error = e.what();
    }
    if (!reader.Truncated().empty() && error.empty() && !stop.load()) {
      std::cerr << "teleop-spy: " << options.path.string() << " is truncated ("
                << reader.Truncated() << "); replayed the " << reader.MessagesRead()
                << " intact messages\n";
    }
  } while (options.loop && error.empty() && !stop.load());

  std::cout << "teleop-spy: replayed " << replayed << " messages";
  for (const auto& [topic, count] : per_topic) {
    std::cout << ", " << dds::Info(topic).short_name << ' ' << count;
  }
  if (write_errors > 0) {
    std::cout << "; " << write_errors << " not sent (not a sample of its topic's type, or "
              << "refused by DDS)";
  }
  std::cout << std::endl;
  if (!error.empty()) {
    std::cerr << "teleop-spy: " << error << "; replayed the messages before it\n";
    return 1;
  }
  return write_errors > 0 ? 1 : 0;
}

}  // namespace teleop::spy

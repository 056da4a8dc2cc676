#include "teleop/spy/recorder.hpp"

#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <system_error>
#include <thread>

#include "teleop/core/output_file.hpp"
#include "teleop/core/realtime_priority.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/dds/clock.hpp"
#include "teleop/idl/idl_text.hpp"

namespace teleop::spy {

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// How often the recorder closes its chunk: what a killed recorder can lose at most.
constexpr auto kFlushPeriod = 1s;

std::filesystem::path NumberedPath(const std::filesystem::path& path, std::size_t number) {
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "-%04zu", number);
  std::filesystem::path numbered = path;
  numbered.replace_filename(path.stem().string() + suffix + path.extension().string());
  return numbered;
}

bool Splitting(const RecordOptions& options) {
  return options.split_size_bytes > 0 || options.split_duration_s > 0.0;
}

}  // namespace

void RequestFifoPriority(int priority) {
  if (const std::string refusal = SetFifoPriority(::pthread_self(), priority);
      !refusal.empty()) {
    std::cerr << "teleop-spy: warning: SCHED_FIFO " << priority << " not granted (" << refusal
              << "): timing at normal priority\n";
  }
}

std::vector<dds::TopicId> ParseTopicList(const std::string& list) {
  std::vector<dds::TopicId> topics;
  std::stringstream in{list};
  std::string name;
  while (std::getline(in, name, ',')) {
    if (name.empty()) continue;
    const auto id = dds::FindTopic(name);
    if (!id) throw SetupError{"unknown topic \"" + name + "\" in --topics"};
    // Named twice (short and full name): still one reader, or every sample is kept twice.
    if (std::find(topics.begin(), topics.end(), *id) == topics.end()) topics.push_back(*id);
  }
  if (topics.empty()) throw SetupError{"--topics names no topic"};
  return topics;
}

std::filesystem::path FirstRecordingPath(const RecordOptions& options) {
  return Splitting(options) ? NumberedPath(options.path, 1) : options.path;
}

Recording::Recording(RecordOptions options) : options_{std::move(options)} { Open(); }

std::filesystem::path Recording::NextPath() const {
  return Splitting(options_) ? NumberedPath(options_.path, files_.size() + 1) : options_.path;
}

void Recording::Open() {
  const auto path = NextPath();
  mcap::WriterOptions writer_options;
  writer_options.compression = options_.compression;
  writer_.emplace(path, writer_options);
  files_.push_back(path);
  schemas_.clear();
  channels_.clear();
  file_start_ns_ = 0;
}

std::uint64_t Recording::Bytes() const noexcept {
  return closed_bytes_ + (writer_ ? writer_->BytesWritten() : 0);
}

void Recording::Add(dds::TopicId topic, const dds::SerializedSample& sample) {
  if (!writer_) return;
  if (file_start_ns_ == 0) file_start_ns_ = sample.reception_stamp_ns;
  const bool too_big = options_.split_size_bytes > 0 &&
                       writer_->BytesWritten() >= options_.split_size_bytes;
  const bool too_long =
      options_.split_duration_s > 0.0 &&
      static_cast<double>(sample.reception_stamp_ns - file_start_ns_) * 1e-9 >= options_.split_duration_s;
  if (writer_->MessageCount() > 0 && (too_big || too_long)) {
    writer_->Close();
    closed_bytes_ += writer_->BytesWritten();
    writer_.reset();
    try {
      Open();
    } catch (const SetupError& error) {
      // The next file of a running recording: a failed output now, no longer a bad setup.
      throw OutputError(error.what());
    }
    file_start_ns_ = sample.reception_stamp_ns;
  }
  const dds::TopicInfo& info = dds::Info(topic);
  auto schema = schemas_.find(topic);
  if (schema == schemas_.end()) {
    const std::string type_name{info.type_name};
    const std::string_view idl = idl::IdlTextOf(type_name);
    schema = schemas_.emplace(topic, writer_->AddSchema(type_name, "omgidl", std::string{idl})).first;
  }
  auto channel = channels_.find({topic, sample.key});
  if (channel == channels_.end()) {
    const auto id = writer_->AddChannel(schema->second, std::string{info.topic_name}, "cdr", sample.key);
    channel = channels_.emplace(std::pair{topic, sample.key}, id).first;
  }
  // The sequence field is 32 bits: the sample's own number modulo 2^32.
  writer_->WriteMessage(channel->second, static_cast<std::uint32_t>(sample.sequence_number),
                        sample.reception_stamp_ns, sample.source_stamp_ns, sample.cdr);
  ++messages_;
}

void Recording::Flush() {
  if (writer_) writer_->Flush();
}

void Recording::Close() {
  if (!writer_) return;
  writer_->Close();
  closed_bytes_ += writer_->BytesWritten();
  writer_.reset();
}

int RunRecord(const dds::ParticipantOptions& participant_options, const RecordOptions& options,
              const std::atomic<bool>& stop) {
  // Refuse before joining the domain: an existing recording is never overwritten.
  const auto first = FirstRecordingPath(options);
  if (std::filesystem::exists(first)) {
    std::cerr << "teleop-spy: " << first.string()
              << " exists; refusing to overwrite it (choose another file name)\n";
    return 1;
  }
  std::vector<dds::TopicId> topics = options.topics;
  if (topics.empty()) {
    for (std::size_t i = 0; i < dds::kTopics.size(); ++i) topics.push_back(static_cast<dds::TopicId>(i));
  }

  Recording recording{options};
  RequestFifoPriority(options.fifo_priority);
  // Fast DDS threads hand samples over here; this thread writes the file.
  std::mutex mutex;
  std::vector<std::pair<dds::TopicId, dds::SerializedSample>> pending;
  std::vector<std::pair<dds::TopicId, dds::SerializedSample>> writing;

  dds::Participant participant{participant_options};
  std::vector<std::unique_ptr<dds::SerializedReader>> readers;
  for (const auto topic : topics) {
    const bool reliable = topic == dds::TopicId::kEmergencyStop || topic == dds::TopicId::kHealth;
    readers.push_back(std::make_unique<dds::SerializedReader>(
        participant, topic, reliable ? "spy.reliable.reader" : "spy.besteffort.reader",
        [&, topic](dds::SerializedSample&& sample) {
          const std::lock_guard lock{mutex};
          pending.emplace_back(topic, std::move(sample));
        }));
  }
  std::cerr << "teleop-spy: recording " << topics.size() << " topic(s) to "
            << first.string() << (options.split_size_bytes > 0 || options.split_duration_s > 0
                                      ? " (and further numbered files)" : "")
            << "\n";

  const auto start = Clock::now();
  auto last_flush = start;
  const auto drain = [&] {
    {
      const std::lock_guard lock{mutex};
      writing.swap(pending);
    }
    for (const auto& [topic, sample] : writing) recording.Add(topic, sample);
    writing.clear();
  };
  while (!stop.load()) {
    const auto now = Clock::now();
    if (options.duration_s > 0.0 && now - start >= std::chrono::duration<double>{options.duration_s}) break;
    drain();
    if (now - last_flush >= kFlushPeriod) {
      recording.Flush();
      last_flush = now;
    }
    std::this_thread::sleep_for(10ms);  // the writer's pace; samples queue meanwhile
  }
  readers.clear();  // no more callbacks after this
  drain();
  recording.Close();
  std::cout << "teleop-spy: recorded " << recording.Messages() << " messages, "
            << recording.Bytes() << " bytes, in";
  for (const auto& file : recording.Files()) std::cout << ' ' << file.string();
  std::cout << std::endl;
  return 0;
}

}  // namespace teleop::spy

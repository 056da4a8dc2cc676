#pragma once
// teleop-spy record: every sample of the chosen topics into MCAP files, one channel per topic
// and key, each schema the topic type's OMG IDL, each message its serialized CDR as sent.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "teleop/dds/participant.hpp"
#include "teleop/dds/serialized.hpp"
#include "teleop/dds/topics.hpp"
#include "teleop/mcap/writer.hpp"

namespace teleop::spy {

struct RecordOptions {
  std::filesystem::path path;             ///< FILE.mcap; with splitting FILE-0001.mcap, ...
  std::vector<dds::TopicId> topics;       ///< empty: every topic of the contract
  double duration_s = 0.0;                ///< 0: until stopped
  mcap::Compression compression = mcap::Compression::kZstd;
  std::uint64_t split_size_bytes = 0;     ///< 0: no splitting by size
  double split_duration_s = 0.0;          ///< 0: no splitting by time
  int fifo_priority = 0;                  ///< SCHED_FIFO for its threads (1..99); 0: none
};

/// The file side of a recording, without DDS: channels per topic and key, rotation. Every file
/// it starts is complete in itself (its own schemas and channels).
class Recording {
 public:
  /// Creates the first file. Throws SetupError when it exists (never overwritten) or
  /// cannot be created; Add(), Flush() and Close() throw OutputError when a write fails or
  /// the next file of a split recording cannot be created.
  explicit Recording(RecordOptions options);
  /// Writes one sample; starts the next file first when splitting says so.
  void Add(dds::TopicId topic, const dds::SerializedSample& sample);
  /// Closes the open chunk so that a killed recorder loses nothing before this.
  void Flush();
  /// Closes the open file (summary and footer). Idempotent.
  void Close();

  /// The files written so far, in order.
  [[nodiscard]] const std::vector<std::filesystem::path>& Files() const noexcept { return files_; }
  [[nodiscard]] std::uint64_t Messages() const noexcept { return messages_; }
  [[nodiscard]] std::uint64_t Bytes() const noexcept;

 private:
  std::filesystem::path NextPath() const;
  void Open();

  RecordOptions options_;
  std::vector<std::filesystem::path> files_;
  std::optional<mcap::Writer> writer_;
  std::map<dds::TopicId, std::uint16_t> schemas_;
  std::map<std::pair<dds::TopicId, std::map<std::string, std::string>>, std::uint16_t> channels_;
  std::uint64_t file_start_ns_ = 0;
  std::uint64_t messages_ = 0;
  std::uint64_t closed_bytes_ = 0;
};

/// The file names a recording of these options writes first: FILE, or FILE-0001 when split.
[[nodiscard]] std::filesystem::path FirstRecordingPath(const RecordOptions& options);

/// Records until `stop` is set or the duration has passed; prints a summary on stdout.
/// Returns the exit code. Throws on bad setup (existing file, DDS).
int RunRecord(const dds::ParticipantOptions& participant, const RecordOptions& options,
              const std::atomic<bool>& stop);

struct ReplayOptions {
  std::filesystem::path path;
  double rate = 1.0;                 ///< 2: twice as fast
  bool loop = false;
  std::vector<dds::TopicId> topics;  ///< empty: every topic in the file
  double wait_s = 2.0;               ///< how long to wait for readers before publishing
  int fifo_priority = 0;             ///< SCHED_FIFO for its threads (1..99); 0: none
};

/// Asks SCHED_FIFO at `priority` for the calling thread, before the participant exists, so
/// that Fast DDS's threads inherit it: reception stamps and replay timing then hold under
/// load. A warning on stderr where it is not permitted; nothing for 0.
void RequestFifoPriority(int priority);

/// Publishes a recording's samples with their recorded timing (log times) on writers of each
/// topic's own QoS profile. Returns the exit code: 0 also for a truncated file (what is
/// intact is replayed, and stderr says where it ends), 1 for a corrupt one.
int RunReplay(const dds::ParticipantOptions& participant, const ReplayOptions& options,
              const std::atomic<bool>& stop);

/// Parses "vehicle_state,ranges" (short or full names). Throws SetupError naming the
/// unknown topic.
[[nodiscard]] std::vector<dds::TopicId> ParseTopicList(const std::string& list);

}  // namespace teleop::spy

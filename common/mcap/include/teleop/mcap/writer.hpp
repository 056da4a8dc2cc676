#pragma once
/// @file
/// Writes an indexed, chunked MCAP file: magic, Header, Schema and Channel records, Chunks of
/// Message records each followed by their MessageIndex records, DataEnd with the CRC of the
/// data section; then the summary (Schemas, Channels, Statistics, ChunkIndexes), one
/// SummaryOffset per group, the Footer with the summary CRC, and the closing magic.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "teleop/core/output_file.hpp"
#include "teleop/mcap/crc32.hpp"
#include "teleop/mcap/records.hpp"

namespace teleop::mcap {

struct WriterOptions {
  Compression compression = Compression::kZstd;
  /// A chunk is closed once its uncompressed records reach this many bytes.
  std::size_t chunk_size = std::size_t{1} << 20;
  std::string profile;  ///< MCAP profile; empty for none (the "ros2" profile is for ROS 2 types)
  std::string library = "teleop-mcap";
};

/// Not thread-safe: one thread writes. A file that cannot be created (it exists) throws
/// teleop::SetupError, a write or close that fails (a full disk) teleop::OutputError, each
/// naming the file and the reason.
class Writer {
 public:
  /// Creates `path`; an existing file is never overwritten (teleop::SetupError).
  Writer(const std::filesystem::path& path, WriterOptions options);
  /// Closes the file as Close() does; errors are swallowed here (call Close() to see them).
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Writes a Schema record; returns its id (1, 2, ...).
  std::uint16_t AddSchema(std::string name, std::string encoding, std::string data);
  /// Writes a Channel record; returns its id (0, 1, ...). `schema_id` must come from AddSchema.
  std::uint16_t AddChannel(std::uint16_t schema_id, std::string topic,
                           std::string message_encoding,
                           std::map<std::string, std::string> metadata = {});
  /// Appends a Message record to the open chunk (closing it when full). `channel_id` must come
  /// from AddChannel.
  void WriteMessage(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                    std::uint64_t publish_time, std::span<const std::uint8_t> data);
  /// Closes the open chunk (if any) and hands the file to the kernel, so that a recorder killed
  /// later loses nothing written before this.
  void Flush();
  /// Ends the data section and writes the summary and the footer. Idempotent.
  void Close();

  /// Bytes written to the file so far (excluding the open chunk).
  [[nodiscard]] std::uint64_t BytesWritten() const noexcept { return offset_; }
  [[nodiscard]] std::uint64_t MessageCount() const noexcept { return statistics_.message_count; }
  [[nodiscard]] const std::filesystem::path& Path() const noexcept { return path_; }

 private:
  void Put(std::span<const std::uint8_t> bytes);
  void CloseChunk();

  std::filesystem::path path_;
  WriterOptions options_;
  OutputFile file_;
  std::uint64_t offset_ = 0;
  Crc32 data_crc_;
  bool closed_ = false;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  Statistics statistics_;
  // The open chunk.
  std::vector<std::uint8_t> chunk_records_;
  std::map<std::uint16_t, MessageIndex> chunk_message_indexes_;
  std::uint64_t chunk_start_time_ = 0;
  std::uint64_t chunk_end_time_ = 0;
  std::vector<std::uint8_t> scratch_;
};

}  // namespace teleop::mcap

#pragma once
/// @file
/// Reads an MCAP file front to back, message by message, checking as it goes: the magic, every
/// record's length against the file, each chunk's CRC and size, that messages name known
/// channels, the data-section CRC at DataEnd and, at the end, the summary's statistics against
/// what was read and the summary CRC. A file that ends early (a recorder that was killed) is
/// not an error: every intact message is delivered and Truncated() says where it ended.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "teleop/mcap/crc32.hpp"
#include "teleop/mcap/records.hpp"

namespace teleop::mcap {

class Reader {
 public:
  /// Opens `path` and reads the magic and the Header. Throws FormatError when it is not an
  /// MCAP file, teleop::SetupError when it cannot be opened.
  explicit Reader(const std::filesystem::path& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// The next message in file order into `out`; false at the end of the data (complete or
  /// truncated). Throws FormatError naming the offset and the record when the file is corrupt.
  bool Next(Message& out);

  [[nodiscard]] const Header& GetHeader() const noexcept { return header_; }
  /// The schemas and channels seen so far (all of them once Next() returned false).
  [[nodiscard]] const std::map<std::uint16_t, Schema>& Schemas() const noexcept { return schemas_; }
  [[nodiscard]] const std::map<std::uint16_t, Channel>& Channels() const noexcept { return channels_; }
  /// After the end: why the file ended early ("" for a complete file).
  [[nodiscard]] const std::string& Truncated() const noexcept { return truncated_; }
  /// After the end of a complete file: its summary's Statistics record, checked against the
  /// messages and chunks read.
  [[nodiscard]] const std::optional<Statistics>& SummaryStatistics() const noexcept {
    return summary_statistics_;
  }
  [[nodiscard]] std::uint64_t MessagesRead() const noexcept { return messages_read_; }

 private:
  bool NextRecord(Message& out);
  // One record from the file: false (and truncated_ set) when the file ends inside it.
  bool ReadRecord(std::uint8_t& opcode, std::vector<std::uint8_t>& content, std::uint64_t& at);
  // A Schema, Channel or Message record, in a chunk or not: true (and `out` set) for a message.
  bool Handle(Opcode opcode, std::span<const std::uint8_t> content, std::uint64_t at, Message& out);
  void OpenChunk(const std::vector<std::uint8_t>& content, std::uint64_t at);
  void AddSchema(Schema schema, std::uint64_t at);
  void AddChannel(Channel channel, std::uint64_t at);
  void ReadSummary();
  [[noreturn]] void Fail(std::uint64_t at, const std::string& why) const;

  std::filesystem::path path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::uint64_t size_ = 0;
  std::uint64_t offset_ = 0;
  Crc32 crc_;  // of every byte before the current record
  Header header_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::string truncated_;
  std::optional<Statistics> summary_statistics_;
  std::uint64_t messages_read_ = 0;
  std::uint32_t chunks_read_ = 0;
  bool done_ = false;
  // The open chunk's decompressed records and where the next one starts.
  std::vector<std::uint8_t> chunk_;
  std::size_t chunk_at_ = 0;
  std::uint64_t chunk_offset_ = 0;
  std::vector<std::uint8_t> content_;
};

}  // namespace teleop::mcap

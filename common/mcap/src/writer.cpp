#include "teleop/mcap/writer.hpp"

#include <string_view>
#include <utility>

namespace teleop::mcap {

Writer::Writer(const std::filesystem::path& path, WriterOptions options)
    : path_{path},
      options_{std::move(options)},
      // O_EXCL, so that a recording is never overwritten, even by a race with another writer.
      file_{path, "the recording", OutputFile::Create::kExclusive} {
  Put(kMagic);
  scratch_.clear();
  Append(scratch_, Header{options_.profile, options_.library});
  Put(scratch_);
}

Writer::~Writer() {
  try {
    Close();
  } catch (const std::exception&) {
    // Close() reports; a destructor must not throw.
  }
}

void Writer::Put(std::span<const std::uint8_t> bytes) {
  file_.Write(std::string_view{reinterpret_cast<const char*>(bytes.data()), bytes.size()});
  data_crc_.Update(bytes);
  offset_ += bytes.size();
}

std::uint16_t Writer::AddSchema(std::string name, std::string encoding, std::string data) {
  Schema schema{static_cast<std::uint16_t>(schemas_.size() + 1), std::move(name),
                std::move(encoding), std::move(data)};
  // Outside the chunks, written at once: a truncated file still has every schema in use
  // before the first chunk that needs it.
  scratch_.clear();
  Append(scratch_, schema);
  Put(scratch_);
  schemas_.push_back(std::move(schema));
  ++statistics_.schema_count;
  return schemas_.back().id;
}

std::uint16_t Writer::AddChannel(std::uint16_t schema_id, std::string topic,
                                 std::string message_encoding,
                                 std::map<std::string, std::string> metadata) {
  Channel channel{static_cast<std::uint16_t>(channels_.size()), schema_id, std::move(topic),
                  std::move(message_encoding), std::move(metadata)};
  scratch_.clear();
  Append(scratch_, channel);
  Put(scratch_);
  channels_.push_back(std::move(channel));
  ++statistics_.channel_count;
  return channels_.back().id;
}

void Writer::WriteMessage(std::uint16_t channel_id, std::uint32_t sequence,
                          std::uint64_t log_time, std::uint64_t publish_time,
                          std::span<const std::uint8_t> data) {
  if (chunk_records_.empty()) {
    chunk_start_time_ = log_time;
    chunk_end_time_ = log_time;
  }
  chunk_start_time_ = std::min(chunk_start_time_, log_time);
  chunk_end_time_ = std::max(chunk_end_time_, log_time);
  auto& index = chunk_message_indexes_[channel_id];
  index.channel_id = channel_id;
  index.records.emplace_back(log_time, chunk_records_.size());
  Message message{channel_id, sequence, log_time, publish_time, {}};
  // The record by hand: its data is appended in place, not copied into a Message first.
  chunk_records_.push_back(static_cast<std::uint8_t>(Opcode::kMessage));
  const std::uint64_t length = 2 + 4 + 8 + 8 + data.size();
  for (int i = 0; i < 8; ++i) chunk_records_.push_back(static_cast<std::uint8_t>(length >> (8 * i)));
  const auto le = [&](std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) chunk_records_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  le(message.channel_id, 2);
  le(message.sequence, 4);
  le(message.log_time, 8);
  le(message.publish_time, 8);
  chunk_records_.insert(chunk_records_.end(), data.begin(), data.end());

  if (statistics_.message_count == 0) {
    statistics_.message_start_time = log_time;
    statistics_.message_end_time = log_time;
  }
  statistics_.message_start_time = std::min(statistics_.message_start_time, log_time);
  statistics_.message_end_time = std::max(statistics_.message_end_time, log_time);
  ++statistics_.message_count;
  ++statistics_.channel_message_counts[channel_id];
  if (chunk_records_.size() >= options_.chunk_size) CloseChunk();
}

void Writer::CloseChunk() {
  if (chunk_records_.empty()) return;
  Chunk chunk;
  chunk.message_start_time = chunk_start_time_;
  chunk.message_end_time = chunk_end_time_;
  chunk.uncompressed_size = chunk_records_.size();
  chunk.uncompressed_crc = ComputeCrc32(chunk_records_);
  chunk.compression = std::string{CompressionName(options_.compression)};
  chunk.records = Compress(options_.compression, chunk_records_);

  ChunkIndex index;
  index.message_start_time = chunk.message_start_time;
  index.message_end_time = chunk.message_end_time;
  index.chunk_start_offset = offset_;
  index.compression = chunk.compression;
  index.compressed_size = chunk.records.size();
  index.uncompressed_size = chunk.uncompressed_size;
  scratch_.clear();
  Append(scratch_, chunk);
  index.chunk_length = scratch_.size();
  Put(scratch_);

  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel_id, message_index] : chunk_message_indexes_) {
    index.message_index_offsets[channel_id] = offset_;
    scratch_.clear();
    Append(scratch_, message_index);
    Put(scratch_);
  }
  index.message_index_length = offset_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  ++statistics_.chunk_count;
  chunk_records_.clear();
  chunk_message_indexes_.clear();
}

void Writer::Flush() {
  if (closed_) return;
  CloseChunk();
  file_.Flush();
}

void Writer::Close() {
  if (closed_) return;
  closed_ = true;
  CloseChunk();
  scratch_.clear();
  Append(scratch_, DataEnd{data_crc_.Value()});
  Put(scratch_);

  // The summary: each group of records of one opcode, and where it is.
  const std::uint64_t summary_start = offset_;
  std::vector<std::uint8_t> summary;
  std::vector<SummaryOffset> groups;
  const auto group = [&](Opcode opcode, auto&& records) {
    if (records.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const auto& record : records) Append(summary, record);
    groups.push_back({static_cast<std::uint8_t>(opcode), start,
                      summary_start + summary.size() - start});
  };
  group(Opcode::kSchema, schemas_);
  group(Opcode::kChannel, channels_);
  group(Opcode::kStatistics, std::vector<Statistics>{statistics_});
  group(Opcode::kChunkIndex, chunk_indexes_);
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& g : groups) Append(summary, g);

  Footer footer{summary_start, summary_offset_start, 0};
  std::vector<std::uint8_t> footer_bytes;
  Append(footer_bytes, footer);
  // The summary CRC covers the summary and the footer up to (not including) the CRC itself.
  Crc32 summary_crc;
  summary_crc.Update(summary);
  summary_crc.Update(std::span{footer_bytes}.first(footer_bytes.size() - 4));
  footer.summary_crc = summary_crc.Value();
  footer_bytes.clear();
  Append(footer_bytes, footer);
  Put(summary);
  Put(footer_bytes);
  Put(kMagic);
  file_.Close();
}

}  // namespace teleop::mcap

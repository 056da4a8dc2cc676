#include "teleop/mcap/reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

#include "teleop/core/setup_error.hpp"

namespace teleop::mcap {
namespace {

std::uint64_t Le(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace

Reader::Reader(const std::filesystem::path& path)
    : path_{path}, file_{std::fopen(path.c_str(), "rb"), &std::fclose} {
  if (!file_) {
    throw SetupError{"cannot open " + path.string() + ": " + std::strerror(errno)};
  }
  std::error_code error;
  size_ = std::filesystem::file_size(path, error);
  if (error) throw SetupError{"cannot read the size of " + path.string() + ": " + error.message()};
  std::uint8_t magic[kMagic.size()];
  if (std::fread(magic, 1, sizeof magic, file_.get()) != sizeof magic ||
      !std::equal(kMagic.begin(), kMagic.end(), magic)) {
    throw FormatError{path.string() + ": not an MCAP file (no MCAP magic at offset 0)"};
  }
  crc_.Update(magic);
  offset_ = sizeof magic;
  std::uint8_t opcode = 0;
  std::uint64_t at = 0;
  if (!ReadRecord(opcode, content_, at)) {
    throw FormatError{path.string() + ": " + truncated_};
  }
  if (opcode != static_cast<std::uint8_t>(Opcode::kHeader)) {
    Fail(at, "the first record is " + OpcodeName(opcode) + ", not the Header");
  }
  header_ = ParseHeader(content_, at);
}

Reader::~Reader() = default;

void Reader::Fail(std::uint64_t at, const std::string& why) const {
  throw FormatError{path_.string() + ": offset " + std::to_string(at) + ": " + why};
}

bool Reader::ReadRecord(std::uint8_t& opcode, std::vector<std::uint8_t>& content,
                        std::uint64_t& at) {
  at = offset_;
  std::uint8_t prefix[9];
  const std::size_t got = std::fread(prefix, 1, sizeof prefix, file_.get());
  if (got != sizeof prefix) {
    truncated_ = got == 0 ? "the file ends at offset " + std::to_string(at) +
                                " without the end of its data section (DataEnd)"
                          : "the file ends at offset " + std::to_string(at + got) +
                                " inside a record's opcode and length";
    return false;
  }
  opcode = prefix[0];
  const std::uint64_t length = Le(prefix + 1, 8);
  if (length > size_ - at - sizeof prefix) {
    truncated_ = "the " + OpcodeName(opcode) + " record at offset " + std::to_string(at) +
                 " needs " + std::to_string(length) + " bytes, but the file ends at offset " +
                 std::to_string(size_);
    return false;
  }
  content.resize(static_cast<std::size_t>(length));
  if (std::fread(content.data(), 1, content.size(), file_.get()) != content.size()) {
    truncated_ = "cannot read the " + OpcodeName(opcode) + " record at offset " +
                 std::to_string(at);
    return false;
  }
  crc_.Update(prefix);
  crc_.Update(content);
  offset_ = at + sizeof prefix + length;
  return true;
}

void Reader::AddSchema(Schema schema, std::uint64_t at) {
  const auto [it, inserted] = schemas_.try_emplace(schema.id, schema);
  if (!inserted && (it->second.name != schema.name || it->second.data != schema.data)) {
    Fail(at, "a second, different Schema record with id " + std::to_string(schema.id));
  }
}

void Reader::AddChannel(Channel channel, std::uint64_t at) {
  if (channel.schema_id != 0 && !schemas_.contains(channel.schema_id)) {
    Fail(at, "the Channel record of topic \"" + channel.topic + "\" names schema " +
                 std::to_string(channel.schema_id) + ", which no earlier Schema record defines");
  }
  const auto [it, inserted] = channels_.try_emplace(channel.id, channel);
  if (!inserted && (it->second.topic != channel.topic || it->second.schema_id != channel.schema_id)) {
    Fail(at, "a second, different Channel record with id " + std::to_string(channel.id));
  }
}

void Reader::OpenChunk(const std::vector<std::uint8_t>& content, std::uint64_t at) {
  const Chunk chunk = ParseChunk(content, at);
  chunk_ = Decompress(chunk.compression, chunk.records, chunk.uncompressed_size, at);
  if (chunk.uncompressed_crc != 0) {
    const std::uint32_t crc = ComputeCrc32(chunk_);
    if (crc != chunk.uncompressed_crc) {
      char text[80];
      std::snprintf(text, sizeof text, "the Chunk record's CRC is 0x%08X, its records' 0x%08X",
                    chunk.uncompressed_crc, crc);
      Fail(at, text);
    }
  }
  chunk_at_ = 0;
  chunk_offset_ = at;
  ++chunks_read_;
}

bool Reader::Handle(Opcode opcode, std::span<const std::uint8_t> content, std::uint64_t at,
                    Message& out) {
  switch (opcode) {
    case Opcode::kMessage:
      out = ParseMessage(content, at);
      if (!channels_.contains(out.channel_id)) {
        Fail(at, "a Message on channel " + std::to_string(out.channel_id) +
                     ", which no earlier Channel record defines");
      }
      ++messages_read_;
      return true;
    case Opcode::kSchema: AddSchema(ParseSchema(content, at), at); break;
    case Opcode::kChannel: AddChannel(ParseChannel(content, at), at); break;
    default: break;
  }
  return false;
}

bool Reader::Next(Message& out) {
  try {
    return NextRecord(out);
  } catch (const FormatError& error) {
    // The record parsers and decompressors name the offset; the file is named here.
    const std::string what = error.what();
    if (what.starts_with(path_.string() + ": ")) throw;
    throw FormatError{path_.string() + ": " + what};
  }
}

bool Reader::NextRecord(Message& out) {
  while (!done_) {
    // Records inside the open chunk first.
    if (chunk_at_ < chunk_.size()) {
      const std::size_t left = chunk_.size() - chunk_at_;
      const auto where = "in the Chunk record at offset " + std::to_string(chunk_offset_) +
                         ", its record at " + std::to_string(chunk_at_);
      if (left < 9) Fail(chunk_offset_, where + " is cut short");
      const std::uint8_t opcode = chunk_[chunk_at_];
      const std::uint64_t length = Le(chunk_.data() + chunk_at_ + 1, 8);
      if (length > left - 9) Fail(chunk_offset_, where + " (" + OpcodeName(opcode) + ") runs past the chunk's end");
      const std::span<const std::uint8_t> content{chunk_.data() + chunk_at_ + 9,
                                                  static_cast<std::size_t>(length)};
      chunk_at_ += 9 + static_cast<std::size_t>(length);
      const auto kind = static_cast<Opcode>(opcode);
      if (kind != Opcode::kMessage && kind != Opcode::kSchema && kind != Opcode::kChannel) {
        Fail(chunk_offset_, where + " is a " + OpcodeName(opcode) +
                                " record, which a chunk may not hold");
      }
      if (Handle(kind, content, chunk_offset_, out)) return true;
      continue;
    }
    chunk_.clear();
    chunk_at_ = 0;

    const std::uint32_t crc_before = crc_.Value();
    std::uint8_t opcode = 0;
    std::uint64_t at = 0;
    if (!ReadRecord(opcode, content_, at)) {
      done_ = true;
      return false;
    }
    switch (static_cast<Opcode>(opcode)) {
      case Opcode::kMessage:
      case Opcode::kSchema:
      case Opcode::kChannel:
        if (Handle(static_cast<Opcode>(opcode), content_, at, out)) return true;
        break;
      case Opcode::kChunk: OpenChunk(content_, at); break;
      case Opcode::kDataEnd: {
        const DataEnd end = ParseDataEnd(content_, at);
        if (end.data_section_crc != 0 && end.data_section_crc != crc_before) {
          char text[96];
          std::snprintf(text, sizeof text,
                        "the DataEnd record's data-section CRC is 0x%08X, the data's 0x%08X",
                        end.data_section_crc, crc_before);
          Fail(at, text);
        }
        ReadSummary();
        done_ = true;
        return false;
      }
      case Opcode::kHeader:
      case Opcode::kFooter:
        Fail(at, "a second " + OpcodeName(opcode) + " record inside the data section");
      default:
        if (opcode == 0) Fail(at, "opcode 0x00 is reserved: this is not a record");
        break;  // message indexes, attachments, metadata and future records: not needed here
    }
  }
  return false;
}

void Reader::ReadSummary() {
  const std::uint64_t summary_start = offset_;
  Crc32 summary_crc;
  std::uint8_t opcode = 0;
  std::uint64_t at = 0;
  for (;;) {
    if (!ReadRecord(opcode, content_, at)) {
      truncated_ = "the summary is incomplete: " + truncated_;
      return;
    }
    if (opcode == static_cast<std::uint8_t>(Opcode::kFooter)) break;
    // The summary CRC covers each record whole.
    std::uint8_t prefix[9];
    prefix[0] = opcode;
    for (int i = 0; i < 8; ++i) prefix[1 + i] = static_cast<std::uint8_t>(content_.size() >> (8 * i));
    summary_crc.Update(prefix);
    summary_crc.Update(content_);
    switch (static_cast<Opcode>(opcode)) {
      case Opcode::kSchema: AddSchema(ParseSchema(content_, at), at); break;
      case Opcode::kChannel: AddChannel(ParseChannel(content_, at), at); break;
      case Opcode::kStatistics: summary_statistics_ = ParseStatistics(content_, at); break;
      case Opcode::kChunkIndex: (void)ParseChunkIndex(content_, at); break;
      default: break;
    }
  }
  const Footer footer = ParseFooter(content_, at);
  if (footer.summary_start != 0 && footer.summary_start != summary_start) {
    Fail(at, "the Footer puts the summary at offset " + std::to_string(footer.summary_start) +
                 ", but it starts at " + std::to_string(summary_start));
  }
  if (footer.summary_crc != 0) {
    std::uint8_t prefix[9 + 16];
    prefix[0] = opcode;
    for (int i = 0; i < 8; ++i) prefix[1 + i] = static_cast<std::uint8_t>(content_.size() >> (8 * i));
    std::copy_n(content_.begin(), 16, prefix + 9);
    summary_crc.Update(prefix);
    if (summary_crc.Value() != footer.summary_crc) Fail(at, "the Footer's summary CRC does not match the summary");
  }
  std::uint8_t magic[kMagic.size()];
  if (std::fread(magic, 1, sizeof magic, file_.get()) != sizeof magic) {
    truncated_ = "the file ends at offset " + std::to_string(offset_) + " without the closing magic";
    return;
  }
  if (!std::equal(kMagic.begin(), kMagic.end(), magic)) {
    Fail(offset_, "the closing magic is wrong");
  }
  if (summary_statistics_) {
    const Statistics& s = *summary_statistics_;
    if (s.message_count != messages_read_ || s.chunk_count != chunks_read_) {
      Fail(summary_start, "the summary's Statistics count " + std::to_string(s.message_count) +
                              " messages in " + std::to_string(s.chunk_count) +
                              " chunks, the data section holds " + std::to_string(messages_read_) +
                              " in " + std::to_string(chunks_read_));
    }
  }
}

}  // namespace teleop::mcap

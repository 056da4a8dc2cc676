// common/mcap against the MCAP specification: each record's bytes, the CRC of a known buffer,
// writer -> reader round trips for every compression, and truncated or corrupt files.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "scratch_dir.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/mcap/crc32.hpp"
#include "teleop/mcap/reader.hpp"
#include "teleop/mcap/records.hpp"
#include "teleop/mcap/writer.hpp"

namespace teleop::mcap {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes Of(std::string_view text) { return {text.begin(), text.end()}; }

Bytes Le(std::uint64_t v, int n) {
  Bytes b;
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  return b;
}

Bytes Cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

Bytes Str(std::string_view s) { return Cat({Le(s.size(), 4), Of(s)}); }

template <class R>
Bytes Encode(const R& record) {
  Bytes out;
  Append(out, record);
  return out;
}

TEST(Crc32Test, KnownValues) {
  EXPECT_EQ(ComputeCrc32(Of("123456789")), 0xCBF43926U);  // the CRC-32/ISO-HDLC check value
  EXPECT_EQ(ComputeCrc32({}), 0U);
  Crc32 pieces;
  pieces.Update(Of("1234"));
  pieces.Update(Of("56789"));
  EXPECT_EQ(pieces.Value(), 0xCBF43926U);
}

TEST(RecordsTest, MagicIsTheSpecificationsBytes) {
  EXPECT_EQ(Bytes(kMagic.begin(), kMagic.end()), (Bytes{0x89, 0x4D, 0x43, 0x41, 0x50, 0x30, 0x0D, 0x0A}));
}

TEST(RecordsTest, HeaderBytes) {
  EXPECT_EQ(Encode(Header{"ros2", "lib"}),
            Cat({{0x01}, Le(15, 8), Str("ros2"), Str("lib")}));
}

TEST(RecordsTest, SchemaBytes) {
  EXPECT_EQ(Encode(Schema{3, "a::B", "omgidl", "struct B {};"}),
            Cat({{0x03}, Le(2 + 8 + 10 + 16, 8), Le(3, 2), Str("a::B"), Str("omgidl"),
                 Str("struct B {};")}));
}

TEST(RecordsTest, ChannelBytesWithTheMetadataMapsByteLength) {
  EXPECT_EQ(Encode(Channel{1, 3, "t", "cdr", {{"k", "v"}, {"kk", "w"}}}),
            Cat({{0x04}, Le(2 + 2 + 5 + 7 + 4 + 10 + 11, 8), Le(1, 2), Le(3, 2), Str("t"),
                 Str("cdr"), Le(21, 4), Str("k"), Str("v"), Str("kk"), Str("w")}));
}

TEST(RecordsTest, MessageBytesEndWithTheDataUnprefixed) {
  EXPECT_EQ(Encode(Message{2, 7, 0x0102030405060708ULL, 9, {0xAA, 0xBB}}),
            Cat({{0x05}, Le(24, 8), Le(2, 2), Le(7, 4), Le(0x0102030405060708ULL, 8), Le(9, 8),
                 {0xAA, 0xBB}}));
}

TEST(RecordsTest, ChunkBytesHaveAUint64RecordsLength) {
  EXPECT_EQ(Encode(Chunk{10, 20, 3, 0x11223344U, "zstd", {1, 2, 3}}),
            Cat({{0x06}, Le(8 + 8 + 8 + 4 + 8 + 8 + 3, 8), Le(10, 8), Le(20, 8), Le(3, 8),
                 Le(0x11223344U, 4), Str("zstd"), Le(3, 8), {1, 2, 3}}));
}

TEST(RecordsTest, MessageIndexBytes) {
  EXPECT_EQ(Encode(MessageIndex{5, {{100, 0}, {200, 31}}}),
            Cat({{0x07}, Le(2 + 4 + 32, 8), Le(5, 2), Le(32, 4), Le(100, 8), Le(0, 8), Le(200, 8),
                 Le(31, 8)}));
}

TEST(RecordsTest, ChunkIndexBytes) {
  ChunkIndex r{1, 2, 3, 4, {{7, 8}}, 9, "lz4", 10, 11};
  EXPECT_EQ(Encode(r), Cat({{0x08}, Le(8 * 4 + 4 + 10 + 8 + 7 + 16, 8), Le(1, 8), Le(2, 8),
                            Le(3, 8), Le(4, 8), Le(10, 4), Le(7, 2), Le(8, 8), Le(9, 8),
                            Str("lz4"), Le(10, 8), Le(11, 8)}));
}

TEST(RecordsTest, StatisticsBytes) {
  Statistics r{100, 2, 3, 0, 0, 4, 5, 6, {{1, 60}, {2, 40}}};
  EXPECT_EQ(Encode(r), Cat({{0x0B}, Le(8 + 2 + 4 * 4 + 16 + 4 + 20, 8), Le(100, 8), Le(2, 2),
                            Le(3, 4), Le(0, 4), Le(0, 4), Le(4, 4), Le(5, 8), Le(6, 8),
                            Le(20, 4), Le(1, 2), Le(60, 8), Le(2, 2), Le(40, 8)}));
}

TEST(RecordsTest, SummaryOffsetDataEndAndFooterBytes) {
  EXPECT_EQ(Encode(SummaryOffset{0x08, 1000, 55}),
            Cat({{0x0E}, Le(17, 8), {0x08}, Le(1000, 8), Le(55, 8)}));
  EXPECT_EQ(Encode(DataEnd{0xDEADBEEFU}), Cat({{0x0F}, Le(4, 8), {0xEF, 0xBE, 0xAD, 0xDE}}));
  EXPECT_EQ(Encode(Footer{1, 2, 3}), Cat({{0x02}, Le(20, 8), Le(1, 8), Le(2, 8), Le(3, 4)}));
}

TEST(RecordsTest, ParsingShortContentNamesTheRecordAndOffset) {
  const Bytes short_schema = Cat({Le(1, 2), Le(100, 4), Of("abc")});
  try {
    (void)ParseSchema(short_schema, 4242);
    FAIL() << "parsed a string that runs past the record";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string{e.what()}.find("Schema record at offset 4242"), std::string::npos) << e.what();
  }
}

class FileTest : public ::testing::Test {
 protected:

  // `count` messages over 3 channels with varied payloads; small chunks so that there are many.
  std::vector<Message> WriteFile(const std::filesystem::path& path, Compression compression,
                                 int count = 600) {
    std::vector<Message> written;
    WriterOptions options;
    options.compression = compression;
    options.chunk_size = 4096;
    Writer writer{path, options};
    const auto schema = writer.AddSchema("teleop::msg::T", "omgidl", "struct T { long a; };");
    std::vector<std::uint16_t> channels;
    for (int c = 0; c < 3; ++c) {
      channels.push_back(writer.AddChannel(schema, "teleop/t", "cdr", {{"vehicle_id", std::to_string(c)}}));
    }
    std::mt19937 random{42};
    for (int i = 0; i < count; ++i) {
      Message m;
      m.channel_id = channels[static_cast<std::size_t>(i % 3)];
      m.sequence = static_cast<std::uint32_t>(i);
      m.log_time = std::uint64_t{1'700'000'000'000'000'000} + static_cast<std::uint64_t>(i) * std::uint64_t{1'000'000};
      m.publish_time = m.log_time - 500;
      m.data.resize(4 + random() % 64);
      for (auto& b : m.data) b = static_cast<std::uint8_t>(random() % 7);  // compressible
      writer.WriteMessage(m.channel_id, m.sequence, m.log_time, m.publish_time, m.data);
      written.push_back(m);
    }
    writer.Close();
    return written;
  }

  static Bytes ReadBytes(const std::filesystem::path& path) {
    std::ifstream in{path, std::ios::binary};
    return {std::istreambuf_iterator<char>{in}, {}};
  }
  static void WriteBytes(const std::filesystem::path& path, const Bytes& bytes) {
    std::ofstream out{path, std::ios::binary | std::ios::trunc};
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  static std::vector<Message> ReadAll(Reader& reader) {
    std::vector<Message> read;
    Message m;
    while (reader.Next(m)) read.push_back(m);
    return read;
  }

  test::ScratchDir dir_{"teleop_mcap_test"};
};

// The offset of the first Chunk record: the data section's records are walked by their lengths.
std::size_t FirstChunkAt(const Bytes& bytes) {
  std::size_t at = kMagic.size();
  while (at + 9 <= bytes.size() && bytes[at] != static_cast<std::uint8_t>(Opcode::kChunk)) {
    std::uint64_t length = 0;
    for (std::size_t i = 0; i < 8; ++i) length |= static_cast<std::uint64_t>(bytes[at + 1 + i]) << (8 * i);
    at += 9 + static_cast<std::size_t>(length);
  }
  return at;
}

void ExpectSame(const std::vector<Message>& a, const std::vector<Message>& b, std::size_t n) {
  ASSERT_GE(a.size(), n);
  ASSERT_GE(b.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(a[i].channel_id, b[i].channel_id) << i;
    EXPECT_EQ(a[i].sequence, b[i].sequence) << i;
    EXPECT_EQ(a[i].log_time, b[i].log_time) << i;
    EXPECT_EQ(a[i].publish_time, b[i].publish_time) << i;
    EXPECT_EQ(a[i].data, b[i].data) << i;
  }
}

TEST_F(FileTest, RoundTripForEveryCompression) {
  for (const auto compression : {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    const auto path = dir_ / (std::string{"rt-"} + std::string{CompressionName(compression)} + ".mcap");
    const auto written = WriteFile(path, compression);
    Reader reader{path};
    const auto read = ReadAll(reader);
    ASSERT_EQ(read.size(), written.size());
    ExpectSame(read, written, written.size());
    EXPECT_EQ(reader.Truncated(), "");
    ASSERT_TRUE(reader.SummaryStatistics().has_value());
    const Statistics& s = *reader.SummaryStatistics();
    EXPECT_EQ(s.message_count, written.size());
    EXPECT_GT(s.chunk_count, 5U);
    EXPECT_EQ(s.channel_count, 3U);
    EXPECT_EQ(s.schema_count, 1U);
    EXPECT_EQ(s.channel_message_counts.at(1), written.size() / 3);
    EXPECT_EQ(s.message_start_time, written.front().log_time);
    EXPECT_EQ(s.message_end_time, written.back().log_time);
    ASSERT_EQ(reader.Channels().size(), 3U);
    EXPECT_EQ(reader.Channels().at(2).metadata.at("vehicle_id"), "2");
    EXPECT_EQ(reader.Schemas().at(1).encoding, "omgidl");
  }
}

TEST_F(FileTest, FileLayoutFollowsTheSpecification) {
  const auto path = dir_ / "layout.mcap";
  (void)WriteFile(path, Compression::kZstd, 30);
  const Bytes bytes = ReadBytes(path);
  ASSERT_GT(bytes.size(), 2 * kMagic.size() + 29);
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), bytes.begin()));
  EXPECT_TRUE(std::equal(kMagic.begin(), kMagic.end(), bytes.end() - 8));
  const std::size_t footer_at = bytes.size() - 8 - 29;
  ASSERT_EQ(bytes[footer_at], 0x02);
  const Footer footer = ParseFooter(std::span{bytes}.subspan(footer_at + 9, 20), footer_at);
  // The summary CRC: from the summary's start through the footer's summary_offset_start.
  EXPECT_EQ(footer.summary_crc,
            ComputeCrc32(std::span{bytes}.subspan(footer.summary_start,
                                                  footer_at + 1 + 8 + 16 - footer.summary_start)));
  // The DataEnd record sits right before the summary; its CRC covers everything before it.
  const std::size_t data_end_at = footer.summary_start - 13;
  ASSERT_EQ(bytes[data_end_at], 0x0F);
  const DataEnd end = ParseDataEnd(std::span{bytes}.subspan(data_end_at + 9, 4), data_end_at);
  EXPECT_EQ(end.data_section_crc, ComputeCrc32(std::span{bytes}.first(data_end_at)));
  // The summary offsets point at groups of one opcode each.
  for (std::size_t at = footer.summary_offset_start; at < footer_at; at += 9 + 17) {
    ASSERT_EQ(bytes[at], 0x0E);
    const std::uint8_t group = bytes[at + 9];
    std::uint64_t start = 0;
    for (int i = 0; i < 8; ++i) start |= static_cast<std::uint64_t>(bytes[at + 10 + static_cast<std::size_t>(i)]) << (8 * i);
    EXPECT_EQ(bytes[start], group);
  }
}

TEST_F(FileTest, NeverOverwritesAFile) {
  const auto path = dir_ / "exists.mcap";
  WriteBytes(path, Of("precious"));
  EXPECT_THROW((Writer{path, WriterOptions{}}), std::runtime_error);
  EXPECT_EQ(ReadBytes(path), Of("precious"));
}

TEST_F(FileTest, EveryTruncationDeliversTheIntactPrefixAndSaysWhere) {
  const auto path = dir_ / "whole.mcap";
  const auto written = WriteFile(path, Compression::kZstd);
  const Bytes bytes = ReadBytes(path);
  const auto cut_path = dir_ / "cut.mcap";
  std::size_t last_count = 0;
  for (std::size_t size = 8; size < bytes.size(); size += 37) {
    WriteBytes(cut_path, Bytes(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(size)));
    std::optional<Reader> reader;
    try {
      reader.emplace(cut_path);
    } catch (const FormatError& e) {
      EXPECT_LT(size, 8U + 9U + 40U) << "only a cut inside the Header may refuse the file: " << e.what();
      continue;
    }
    const auto read = ReadAll(*reader);
    ExpectSame(read, written, read.size());
    EXPECT_GE(read.size(), last_count) << "a longer prefix never yields fewer messages";
    last_count = read.size();
    EXPECT_NE(reader->Truncated().find("offset"), std::string::npos) << size << ": " << reader->Truncated();
  }
  EXPECT_GT(last_count, written.size() / 2);
}

TEST_F(FileTest, ACorruptChunkIsAnErrorNamingItsOffset) {
  const auto path = dir_ / "plain.mcap";
  (void)WriteFile(path, Compression::kNone, 60);
  Bytes bytes = ReadBytes(path);
  // Flip a byte in the first chunk's records (past its 9 + 44-byte head).
  const std::size_t at = FirstChunkAt(bytes);
  bytes[at + 9 + 44 + 30] ^= 0x40;
  const auto bad = dir_ / "bad.mcap";
  WriteBytes(bad, bytes);
  Reader reader{bad};
  try {
    (void)ReadAll(reader);
    FAIL() << "read a chunk whose CRC does not match";
  } catch (const FormatError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("offset " + std::to_string(at)), std::string::npos) << what;
    EXPECT_NE(what.find("CRC"), std::string::npos) << what;
  }
}

TEST_F(FileTest, ACorruptCompressedChunkIsAnError) {
  for (const auto compression : {Compression::kZstd, Compression::kLz4}) {
    const auto path = dir_ / (std::string{"c-"} + std::string{CompressionName(compression)} + ".mcap");
    (void)WriteFile(path, compression, 300);
    Bytes bytes = ReadBytes(path);
    const std::size_t at = FirstChunkAt(bytes);
    for (std::size_t i = at + 9 + 50; i < at + 9 + 90; ++i) bytes[i] = static_cast<std::uint8_t>(bytes[i] * 31 + 7);
    const auto bad = dir_ / "bad.mcap";
    std::filesystem::remove(bad);
    WriteBytes(bad, bytes);
    Reader reader{bad};
    EXPECT_THROW((void)ReadAll(reader), FormatError) << CompressionName(compression);
  }
}

TEST_F(FileTest, AChangedByteOutsideTheChunksFailsTheDataCrc) {
  const auto path = dir_ / "crc.mcap";
  (void)WriteFile(path, Compression::kZstd, 30);
  Bytes bytes = ReadBytes(path);
  // The Schema's text is the first record after the Header: change a letter of it.
  const std::size_t schema_at = 8 + 9 + 4 + 0 + 4 + std::string{"teleop-mcap"}.size();
  ASSERT_EQ(bytes[schema_at], 0x03);
  // Its data starts after opcode, length, id, name and encoding: 9 + 2 + 18 + 10 + 4 bytes.
  bytes[schema_at + 43 + 2] ^= 0x01;
  const auto bad = dir_ / "bad.mcap";
  WriteBytes(bad, bytes);
  Reader reader{bad};
  try {
    (void)ReadAll(reader);
    FAIL() << "a changed byte went unnoticed";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string{e.what()}.find("data-section CRC"), std::string::npos) << e.what();
  }
}

TEST_F(FileTest, NotAnMcapFile) {
  const auto path = dir_ / "text.mcap";
  WriteBytes(path, Of("this is not a recording, just some text of some length"));
  EXPECT_THROW(Reader{path}, FormatError);
  EXPECT_THROW(Reader{dir_ / "missing.mcap"}, SetupError);
}

TEST_F(FileTest, RandomDamageNeverCrashes) {
  const auto path = dir_ / "r.mcap";
  (void)WriteFile(path, Compression::kLz4, 200);
  const Bytes original = ReadBytes(path);
  std::mt19937 random{7};
  const auto bad = dir_ / "bad.mcap";
  int errors = 0;
  for (int round = 0; round < 200; ++round) {
    Bytes bytes = original;
    for (int k = 0; k < 4; ++k) bytes[random() % bytes.size()] = static_cast<std::uint8_t>(random());
    WriteBytes(bad, bytes);
    try {
      Reader reader{bad};
      (void)ReadAll(reader);
    } catch (const FormatError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 150) << "most random damage must be detected (CRCs)";
}

}  // namespace
}  // namespace teleop::mcap

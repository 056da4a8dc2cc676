// The file side of teleop-spy record, without DDS: one schema per type holding the type's IDL,
// one channel per topic and key, rotation into numbered files that are each complete, and no
// file ever overwritten.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <system_error>

#include "teleop/spy/recorder.hpp"
#include "scratch_dir.hpp"
#include "teleop/core/output_file.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/idl/idl_text.hpp"
#include "teleop/mcap/reader.hpp"

namespace teleop::spy {
namespace {

namespace fs = std::filesystem;

class RecordingTest : public ::testing::Test {
 protected:

  static dds::SerializedSample Sample(std::uint32_t key, std::uint64_t i) {
    dds::SerializedSample s;
    s.cdr.assign(200, static_cast<std::uint8_t>(i));
    s.cdr[0] = 0;
    s.cdr[1] = 1;  // CDR little-endian encapsulation
    s.reception_stamp_ns = 1'800'000'000'000'000'000ULL + i * 10'000'000ULL;
    s.source_stamp_ns = s.reception_stamp_ns - 1000;
    s.sequence_number = i;
    s.key = {{"vehicle_id", std::to_string(key)}};
    return s;
  }

  test::ScratchDir dir_{"teleop_recording_test"};
};

TEST(IdlTextTest, EveryTopicsTypeHasItsSelfContainedIdl) {
  for (const auto& topic : dds::kTopics) {
    const std::string_view idl = idl::IdlTextOf(topic.type_name);
    const std::string name{topic.type_name.substr(topic.type_name.rfind(':') + 1)};
    EXPECT_NE(idl.find("struct " + name + " {"), std::string_view::npos) << topic.type_name;
    EXPECT_EQ(idl.find("#include"), std::string_view::npos) << topic.type_name;
  }
  EXPECT_TRUE(idl::IdlTextOf("teleop::msg::NoSuchType").empty());
  EXPECT_TRUE(idl::IdlTextOf("VehicleState").empty()) << "only fully qualified names";
}

TEST(TopicListTest, ShortAndFullNamesOnceEachUnknownRefused) {
  EXPECT_EQ(ParseTopicList("vehicle_state,teleop/ranges,teleop/vehicle_state"),
            (std::vector<dds::TopicId>{dds::TopicId::kVehicleState, dds::TopicId::kRanges}));
  EXPECT_THROW((void)ParseTopicList("vehicle_state,vehicle_states"), SetupError);
  EXPECT_THROW((void)ParseTopicList(","), SetupError);
}

TEST_F(RecordingTest, OneSchemaPerTypeOneChannelPerTopicAndKey) {
  RecordOptions options;
  options.path = dir_ / "run.mcap";
  {
    Recording recording{options};
    for (std::uint64_t i = 0; i < 30; ++i) {
      recording.Add(dds::TopicId::kVehicleState, Sample(static_cast<std::uint32_t>(1 + i % 2), i));
      recording.Add(dds::TopicId::kRanges, Sample(1, i));
    }
    recording.Close();
    EXPECT_EQ(recording.Files(), std::vector<fs::path>{options.path});
    EXPECT_EQ(recording.Messages(), 60U);
    EXPECT_EQ(recording.Bytes(), fs::file_size(options.path));
  }
  mcap::Reader reader{options.path};
  mcap::Message m;
  std::uint64_t count = 0;
  while (reader.Next(m)) {
    const auto& channel = reader.Channels().at(m.channel_id);
    EXPECT_EQ(m.publish_time + 1000, m.log_time);
    EXPECT_EQ(m.data.size(), 200U);
    EXPECT_EQ(channel.message_encoding, "cdr");
    ++count;
  }
  EXPECT_EQ(count, 60U);
  EXPECT_EQ(reader.Truncated(), "");
  ASSERT_EQ(reader.Schemas().size(), 2U);
  ASSERT_EQ(reader.Channels().size(), 3U);
  std::set<std::string> channels;
  for (const auto& [id, channel] : reader.Channels()) {
    channels.insert(channel.topic + " " + channel.metadata.at("vehicle_id"));
    const auto& schema = reader.Schemas().at(channel.schema_id);
    EXPECT_EQ(schema.encoding, "omgidl");
    EXPECT_EQ(schema.data, idl::IdlTextOf(schema.name)) << schema.name;
  }
  EXPECT_EQ(channels, (std::set<std::string>{"teleop/ranges 1", "teleop/vehicle_state 1",
                                             "teleop/vehicle_state 2"}));
}

TEST_F(RecordingTest, SplittingBySizeWritesNumberedCompleteFiles) {
  RecordOptions options;
  options.path = dir_ / "drive.mcap";
  options.compression = mcap::Compression::kNone;
  options.split_size_bytes = 20'000;
  Recording recording{options};
  for (std::uint64_t i = 0; i < 1000; ++i) {
    recording.Add(dds::TopicId::kVehicleState, Sample(1, i));
    if (i % 50 == 49) recording.Flush();  // as the recorder does every second
  }
  recording.Close();
  ASSERT_GE(recording.Files().size(), 5U);
  std::uint64_t total = 0;
  for (std::size_t n = 0; n < recording.Files().size(); ++n) {
    const auto& file = recording.Files()[n];
    char name[32];
    std::snprintf(name, sizeof name, "drive-%04zu.mcap", n + 1);
    EXPECT_EQ(file.filename(), name);
    mcap::Reader reader{file};
    mcap::Message m;
    while (reader.Next(m)) ++total;
    EXPECT_EQ(reader.Truncated(), "") << file;
    EXPECT_EQ(reader.Schemas().size(), 1U) << "each file has its own schema";
    EXPECT_LT(fs::file_size(file), 20'000U + 50 * 250U + 10'000U) << file;
  }
  EXPECT_EQ(total, 1000U);
  EXPECT_FALSE(fs::exists(options.path));
}

TEST_F(RecordingTest, ANextFileThatExistsIsNotOverwritten) {
  RecordOptions options;
  options.path = dir_ / "drive.mcap";
  options.split_duration_s = 0.1;
  { std::ofstream{dir_ / "drive-0002.mcap"} << "precious"; }
  Recording recording{options};
  recording.Add(dds::TopicId::kVehicleState, Sample(1, 0));
  EXPECT_THROW(
      {
        for (std::uint64_t i = 1; i < 30; ++i) recording.Add(dds::TopicId::kVehicleState, Sample(1, i));
      },
      OutputError);
  std::ifstream in{dir_ / "drive-0002.mcap"};
  std::string text;
  in >> text;
  EXPECT_EQ(text, "precious");
  // The first file was closed completely before the next one was tried.
  mcap::Reader reader{dir_ / "drive-0001.mcap"};
  mcap::Message m;
  while (reader.Next(m)) {
  }
  EXPECT_EQ(reader.Truncated(), "");
  EXPECT_EQ(reader.MessagesRead(), 10U);
}

}  // namespace
}  // namespace teleop::spy

// teleop-spy against a real publisher process: it finds the publisher and its QoS, echoes its
// samples as JSON that parses, reports its rate within a tolerance, and says clearly when
// nothing is there.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "dds_domain.hpp"
#include "subprocess.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"

namespace teleop::spy {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

std::vector<json> JsonLines(const std::string& text) {
  std::vector<json> lines;
  std::istringstream in{text};
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(json::parse(line));  // throws if it does not parse
  }
  return lines;
}

class SpyTest : public ::testing::Test {
 protected:
  // A vehicle_state publisher at 50 Hz on the test's domain.
  void StartPublisher() {
    publisher_.emplace(std::vector<std::string>{TELEOP_TEST_PUBLISHER, "--topic",
                                                "vehicle_state", "--domain", domain_.Arg(), "--rate",
                                                "50", "--key", "4"});
    ASSERT_TRUE(publisher_->WaitForOutput("ready", 10s)) << publisher_->Err();
  }
  // Runs the spy to completion (bounded) and returns its exit code.
  static int Spy(std::vector<std::string> args, std::string& out, std::string& err) {
    args.insert(args.begin(), TELEOP_SPY);
    test::Subprocess spy{std::move(args)};
    const auto code = spy.Wait(60s);
    out = spy.Out();
    err = spy.Err();
    return code.value_or(-1);
  }

  // The test's own domain; declared first, so that it outlives the publisher.
  const test::DdsDomain domain_;
  std::optional<test::Subprocess> publisher_;
};

TEST_F(SpyTest, TopicsShowsThePublisherItsTypeKeyAndQos) {
  ASSERT_NO_FATAL_FAILURE(StartPublisher());
  std::string out, err;
  ASSERT_EQ(Spy({"--domain", domain_.Arg(), "topics", "--json"}, out, err), 0) << err;
  const json topics = json::parse(out);
  const json* vehicle_state = nullptr;
  for (const auto& t : topics) {
    if (t["topic"] == "teleop/vehicle_state") vehicle_state = &t;
  }
  ASSERT_NE(vehicle_state, nullptr) << out;
  EXPECT_EQ((*vehicle_state)["type"], "teleop::msg::VehicleState");
  EXPECT_TRUE((*vehicle_state)["keyed"].get<bool>());
  ASSERT_EQ((*vehicle_state)["writers"].size(), 1U);
  const json& writer = (*vehicle_state)["writers"][0];
  EXPECT_EQ(writer["participant"], "teleop-test-publisher");
  EXPECT_EQ(writer["qos"]["reliability"], "BEST_EFFORT");
  EXPECT_DOUBLE_EQ(writer["qos"]["deadline_s"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(writer["qos"]["liveliness_lease_s"].get<double>(), 0.5);
  EXPECT_TRUE((*vehicle_state)["mismatches"].empty());

  ASSERT_EQ(Spy({"--domain", domain_.Arg(), "participants"}, out, err), 0) << err;
  EXPECT_NE(out.find("teleop-test-publisher"), std::string::npos) << out;
  EXPECT_NE(out.find("teleop/vehicle_state"), std::string::npos) << out;
}

TEST_F(SpyTest, EchoPrintsOneParsableJsonObjectPerSample) {
  ASSERT_NO_FATAL_FAILURE(StartPublisher());
  std::string out, err;
  ASSERT_EQ(Spy({"--domain", domain_.Arg(), "echo", "vehicle_state", "--json", "--count", "5",
                 "--key", "4", "--timeout", "10"},
                out, err),
            0)
      << err;
  const auto lines = JsonLines(out);
  ASSERT_EQ(lines.size(), 5U) << out;
  std::uint64_t last_sequence = 0;
  for (const auto& line : lines) {
    EXPECT_EQ(line["topic"], "teleop/vehicle_state");
    EXPECT_EQ(line["verdict"], "valid");
    const json& sample = line["sample"];
    EXPECT_EQ(sample["vehicle_id"], 4);
    EXPECT_DOUBLE_EQ(sample["speed_mps"].get<double>(), 3.5);
    EXPECT_EQ(sample["supervisor_mode"], "stopping");
    EXPECT_EQ(sample["stop_cause"], "link_loss");
    EXPECT_EQ(sample["specific_force_V_mps2"].size(), 3U);
    EXPECT_GT(sample["sequence_number"].get<std::uint64_t>(), last_sequence);
    last_sequence = sample["sequence_number"].get<std::uint64_t>();
  }
}

TEST_F(SpyTest, HzReportsTheRateWithinTenPercent) {
  ASSERT_NO_FATAL_FAILURE(StartPublisher());
  std::string out, err;
  ASSERT_EQ(Spy({"--domain", domain_.Arg(), "hz", "vehicle_state", "--json", "--duration", "5.5",
                 "--window", "2"},
                out, err),
            0)
      << err;
  const auto reports = JsonLines(out);
  ASSERT_GE(reports.size(), 2U) << out;
  // The last full window: discovery may eat into the first one.
  const json& last = reports.back();
  EXPECT_NEAR(last["rate_hz"].get<double>(), 50.0, 5.0) << out;
  EXPECT_EQ(last["reorderings"], 0);
  EXPECT_LE(last["gaps"].get<int>(), 2) << "loopback should lose (almost) nothing";

  ASSERT_EQ(Spy({"--domain", domain_.Arg(), "latency", "vehicle_state", "--json", "--duration", "3.5",
                 "--window", "1.5"},
                out, err),
            0)
      << err;
  const auto latency = JsonLines(out).back();
  EXPECT_GT(latency["latency_p50_ms"].get<double>(), 0.0) << out;
  EXPECT_LT(latency["latency_p50_ms"].get<double>(), 50.0) << out;
  EXPECT_GE(latency["latency_max_ms"].get<double>(), latency["latency_p99_ms"].get<double>());
}

TEST_F(SpyTest, TopicsReportsAQosMismatch) {
  // A writer that offers no deadline, and a reader (this test) that asks for 50 ms.
  test::Subprocess publisher{{TELEOP_TEST_PUBLISHER, "--topic", "vehicle_state", "--domain",
                              domain_.Arg(), "--rate", "20", "--writer-profile",
                              "test.vehicle_state.writer.no_deadline", "--extra-profiles",
                              TELEOP_TEST_PROFILES}};
  ASSERT_TRUE(publisher.WaitForOutput("ready", 10s)) << publisher.Err();
  dds::ParticipantOptions options;
  options.domain_id = domain_.Id();
  options.name = "mismatched-reader";
  dds::Participant participant{options};
  dds::Reader<messages::VehicleState> reader{participant};
  std::string out, err;
  ASSERT_EQ(Spy({"--domain", domain_.Arg(), "topics", "--json"}, out, err), 0) << err;
  bool deadline_mismatch = false;
  for (const auto& t : json::parse(out)) {
    for (const auto& mismatch : t["mismatches"]) {
      deadline_mismatch = deadline_mismatch ||
                          mismatch["reason"].get<std::string>().starts_with("DEADLINE");
    }
  }
  EXPECT_TRUE(deadline_mismatch) << out;
  ASSERT_EQ(Spy({"--domain", domain_.Arg(), "topics"}, out, err), 0) << err;
  EXPECT_NE(out.find("QoS MISMATCH DEADLINE"), std::string::npos) << out;
}

TEST_F(SpyTest, TopicsWarnsOfASecondWriterOfDriverControls) {
  std::vector<std::unique_ptr<test::Subprocess>> writers;
  for (int i = 0; i < 2; ++i) {
    writers.push_back(std::make_unique<test::Subprocess>(std::vector<std::string>{
        TELEOP_TEST_PUBLISHER, "--topic", "driver_controls", "--domain", domain_.Arg(), "--rate", "20"}));
    ASSERT_TRUE(writers.back()->WaitForOutput("ready", 10s)) << writers.back()->Err();
  }
  std::string out, err;
  // Discovery of both writers may take a moment; the spy waits for the domain to settle.
  ASSERT_EQ(Spy({"--domain", domain_.Arg(), "topics"}, out, err), 0) << err;
  EXPECT_NE(out.find("WARNING 2 writers of driver controls"), std::string::npos) << out;
}

TEST_F(SpyTest, SaysClearlyWhenNothingIsFound) {
  std::string out, err;
  EXPECT_EQ(Spy({"--domain", domain_.Arg(), "--wait", "1", "topics"}, out, err), 1);
  EXPECT_NE(err.find("no topics found on domain " + domain_.Arg()), std::string::npos) << err;
  EXPECT_EQ(Spy({"--domain", domain_.Arg(), "--wait", "1", "echo", "vehicle_state", "--timeout", "2"},
                out, err),
            3);
  EXPECT_NE(err.find("no writer of teleop/vehicle_state on domain " + domain_.Arg()), std::string::npos)
      << err;
  EXPECT_EQ(Spy({"--domain", domain_.Arg(), "echo", "no_such_topic"}, out, err), 2);
  EXPECT_NE(err.find("unknown topic"), std::string::npos) << err;
}

}  // namespace
}  // namespace teleop::spy

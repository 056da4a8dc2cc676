// The Foxglove WebSocket protocol's pure part: the server's operations and frames byte for
// byte, and every way a client's text can be wrong.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "teleop/view/foxglove_protocol.hpp"

namespace teleop::view {
namespace {

using nlohmann::json;

TEST(FoxgloveProtocol, MessageFrameIsOpcodeSubscriptionTimestampPayload) {
  const std::string frame = MessageFrame(0x01020304U, 0x1122334455667788ULL, "{}");
  const std::string expected{"\x01\x04\x03\x02\x01\x88\x77\x66\x55\x44\x33\x22\x11{}", 15};
  EXPECT_EQ(frame, expected);
}

TEST(FoxgloveProtocol, AdvertiseListsEachChannelWithItsJsonSchema) {
  const auto text = AdvertiseText({{3, "teleop/ranges", "teleop::msg::Ranges", R"({"type":"object"})"}});
  const json j = json::parse(text);
  EXPECT_EQ(j["op"], "advertise");
  ASSERT_EQ(j["channels"].size(), 1U);
  const auto& c = j["channels"][0];
  EXPECT_EQ(c["id"], 3);
  EXPECT_EQ(c["topic"], "teleop/ranges");
  EXPECT_EQ(c["encoding"], "json");
  EXPECT_EQ(c["schemaEncoding"], "jsonschema");
  EXPECT_EQ(c["schemaName"], "teleop::msg::Ranges");
  EXPECT_EQ(c["schema"], R"({"type":"object"})");
}

TEST(FoxgloveProtocol, ServerInfoAndStatusAreTheProtocolsShapes) {
  const json info = json::parse(ServerInfoText("teleop-view"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "teleop-view");
  EXPECT_TRUE(info["capabilities"].is_array());
  const json status = json::parse(StatusText(StatusLevel::kError, "bad"));
  EXPECT_EQ(status["op"], "status");
  EXPECT_EQ(status["level"], 2);
  EXPECT_EQ(status["message"], "bad");
}

TEST(FoxgloveProtocol, StatusSurvivesInvalidUtf8) {
  const json status = json::parse(StatusText(StatusLevel::kWarning, "op \"\xff\xfe\""));
  EXPECT_EQ(status["level"], 1);
}

TEST(FoxgloveProtocol, SubscribeAndUnsubscribeParse) {
  const auto sub = ParseClientText(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":7,"channelId":1}]})");
  ASSERT_TRUE(sub.subscribe);
  ASSERT_EQ(sub.subscribe->subscriptions.size(), 2U);
  EXPECT_EQ(sub.subscribe->subscriptions[1].first, 7U);
  EXPECT_EQ(sub.subscribe->subscriptions[1].second, 1U);
  const auto unsub = ParseClientText(R"({"op":"unsubscribe","subscriptionIds":[7, 0]})");
  ASSERT_TRUE(unsub.unsubscribe);
  EXPECT_EQ(unsub.unsubscribe->subscription_ids, (std::vector<std::uint32_t>{7, 0}));
}

// Given a hostile text, the request is rejected with a reason that names the problem.
void ExpectRejected(const std::string& text, const std::string& reason_part) {
  const auto request = ParseClientText(text);
  ASSERT_TRUE(request.rejected) << text;
  EXPECT_FALSE(request.subscribe);
  EXPECT_FALSE(request.unsubscribe);
  EXPECT_NE(request.rejected->reason.find(reason_part), std::string::npos)
      << text << " -> " << request.rejected->reason;
}

TEST(FoxgloveProtocol, HostileTextIsRejectedWithAReason) {
  ExpectRejected("", "malformed JSON");
  ExpectRejected("{\"op\":", "malformed JSON");
  ExpectRejected("[1,2]", "JSON object");
  ExpectRejected("{}", "\"op\"");
  ExpectRejected(R"({"op":5})", "\"op\"");
  ExpectRejected(R"({"op":"fly"})", "unknown op \"fly\"");
  ExpectRejected(R"({"op":"subscribe"})", "subscriptions");
  ExpectRejected(R"({"op":"subscribe","subscriptions":{}})", "subscriptions");
  ExpectRejected(R"({"op":"subscribe","subscriptions":[3]})", "channelId");
  ExpectRejected(R"({"op":"subscribe","subscriptions":[{"id":1}]})", "channelId");
  ExpectRejected(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})", "integers");
  ExpectRejected(R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})", "integers");
  ExpectRejected(R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
                 "integers");
  ExpectRejected(R"({"op":"subscribe","subscriptions":[{"id":"1","channelId":1}]})", "integers");
  ExpectRejected(R"({"op":"unsubscribe","subscriptionIds":["a"]})", "integers");
  ExpectRejected(R"({"op":"unsubscribe"})", "subscriptionIds");
  ExpectRejected(R"({"op":"advertise","channels":[]})", "read-only");
  ExpectRejected(R"({"op":"setParameters","parameters":[]})", "read-only");
}

TEST(FoxgloveProtocol, ALongUnknownOpIsQuotedShort) {
  const auto request = ParseClientText(R"({"op":")" + std::string(10000, 'x') + "\"}");
  ASSERT_TRUE(request.rejected);
  EXPECT_LT(request.rejected->reason.size(), 100U);
}

}  // namespace
}  // namespace teleop::view

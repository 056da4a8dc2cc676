#include "teleop/view/foxglove_protocol.hpp"

#include <limits>

namespace teleop::view {

namespace {

using nlohmann::json;

// A JSON number that is a uint32 id; anything else (negative, fractional, too big, a string)
// is not.
std::optional<std::uint32_t> Id(const json& value) {
  if (value.is_number_unsigned()) {
    const auto v = value.get<std::uint64_t>();
    if (v <= std::numeric_limits<std::uint32_t>::max()) return static_cast<std::uint32_t>(v);
  } else if (value.is_number_integer()) {
    const auto v = value.get<std::int64_t>();
    if (v >= 0 && v <= std::numeric_limits<std::uint32_t>::max()) {
      return static_cast<std::uint32_t>(v);
    }
  }
  return std::nullopt;
}

ClientRequest Reject(std::string reason) {
  ClientRequest request;
  request.rejected = Rejected{std::move(reason)};
  return request;
}

}  // namespace

std::string ServerInfoText(std::string_view server_name) {
  return json{{"op", "serverInfo"},
              {"name", server_name},
              {"capabilities", json::array()},
              {"supportedEncodings", json::array()},
              {"metadata", json::object()}}
      .dump();
}

std::string AdvertiseText(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schemaEncoding", "jsonschema"},
                    {"schema", c.schema}});
  }
  return json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

std::string StatusText(StatusLevel level, std::string_view message) {
  // The reason may quote the client's bytes: replace invalid UTF-8 instead of throwing.
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::string MessageFrame(std::uint32_t subscription_id, std::uint64_t stamp_ns,
                         std::string_view payload) {
  std::string frame;
  frame.reserve(13 + payload.size());
  frame.push_back('\x01');
  for (int i = 0; i < 4; ++i) frame.push_back(static_cast<char>((subscription_id >> (8 * i)) & 0xFFU));
  for (int i = 0; i < 8; ++i) frame.push_back(static_cast<char>((stamp_ns >> (8 * i)) & 0xFFU));
  frame.append(payload);
  return frame;
}

ClientRequest ParseClientText(std::string_view text) {
  const json message = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (message.is_discarded()) return Reject("malformed JSON");
  if (!message.is_object()) return Reject("a message must be a JSON object");
  const auto op_it = message.find("op");
  if (op_it == message.end() || !op_it->is_string()) return Reject("no \"op\" string");
  // Quoted back in the status; a long name is cut so that the reply stays small.
  const auto op = op_it->get<std::string>().substr(0, 64);
  if (op == "subscribe") {
    const auto it = message.find("subscriptions");
    if (it == message.end() || !it->is_array()) return Reject("subscribe: no \"subscriptions\" array");
    Subscribe subscribe;
    for (const auto& s : *it) {
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId")) {
        return Reject("subscribe: each subscription needs \"id\" and \"channelId\"");
      }
      const auto id = Id(s["id"]);
      const auto channel = Id(s["channelId"]);
      if (!id || !channel) return Reject("subscribe: ids must be integers in [0, 2^32)");
      subscribe.subscriptions.emplace_back(*id, *channel);
    }
    ClientRequest request;
    request.subscribe = std::move(subscribe);
    return request;
  }
  if (op == "unsubscribe") {
    const auto it = message.find("subscriptionIds");
    if (it == message.end() || !it->is_array()) {
      return Reject("unsubscribe: no \"subscriptionIds\" array");
    }
    Unsubscribe unsubscribe;
    for (const auto& s : *it) {
      const auto id = Id(s);
      if (!id) return Reject("unsubscribe: ids must be integers in [0, 2^32)");
      unsubscribe.subscription_ids.push_back(*id);
    }
    ClientRequest request;
    request.unsubscribe = std::move(unsubscribe);
    return request;
  }
  if (op == "advertise" || op == "unadvertise" || op == "getParameters" ||
      op == "setParameters" || op == "subscribeParameterUpdates" ||
      op == "unsubscribeParameterUpdates" || op == "callService" ||
      op == "subscribeConnectionGraph" || op == "unsubscribeConnectionGraph" ||
      op == "fetchAsset") {
    return Reject("op \"" + op + "\" is not offered: this server is read-only");
  }
  return Reject("unknown op \"" + op + "\"");
}

}  // namespace teleop::view

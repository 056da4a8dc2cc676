#pragma once
// The Foxglove WebSocket protocol (subprotocol "foxglove.websocket.v1"), the part a read-only
// server speaks: its JSON operations, the binary message frame, and the checked parsing of
// what a client sends. Pure: no IO, so every hostile input is tested without a socket.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace teleop::view {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

/// One advertised channel: JSON messages with a JSON Schema.
struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string schema_name;
  std::string schema;  ///< the JSON Schema, as text
};

enum class StatusLevel : int { kInfo = 0, kWarning = 1, kError = 2 };

[[nodiscard]] std::string ServerInfoText(std::string_view server_name);
[[nodiscard]] std::string AdvertiseText(const std::vector<Channel>& channels);
[[nodiscard]] std::string StatusText(StatusLevel level, std::string_view message);

/// The binary message-data frame: opcode 0x01, the subscription id (uint32, little endian),
/// the timestamp (uint64 ns since the epoch, little endian), then the payload.
[[nodiscard]] std::string MessageFrame(std::uint32_t subscription_id, std::uint64_t stamp_ns,
                                       std::string_view payload);

struct Subscribe {
  /// (subscription id, channel id) pairs, as the client sent them.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
/// A client message the server does not act on, with the reason for the status reply.
struct Rejected {
  std::string reason;
};

/// What a client's text message asks for. Malformed JSON, a missing or mistyped field, an
/// unknown op or one this read-only server does not offer: Rejected with a reason.
struct ClientRequest {
  std::optional<Subscribe> subscribe;
  std::optional<Unsubscribe> unsubscribe;
  std::optional<Rejected> rejected;
};
[[nodiscard]] ClientRequest ParseClientText(std::string_view text);

}  // namespace teleop::view

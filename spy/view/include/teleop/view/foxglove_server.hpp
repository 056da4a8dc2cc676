#pragma once
// The live view's servers, on one Asio thread: the Foxglove WebSocket protocol on one port and
// the page (static files plus generated JSON documents) over HTTP on another.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "teleop/view/foxglove_protocol.hpp"

namespace teleop::view {

struct ServerOptions {
  /// The IPv4 address both servers bind: 127.0.0.1 keeps them on this host; 0.0.0.0 lets an
  /// instructor's browser on the LAN in.
  std::string address = "127.0.0.1";
  std::uint16_t websocket_port = 8765;
  std::uint16_t http_port = 8080;
  /// The page's files; requests outside it are refused.
  std::filesystem::path web_root;
  /// Per client: the most message bytes waiting for a client that reads slowly (or never).
  /// Past it the oldest waiting messages are dropped and counted.
  std::size_t client_queue_bytes = 1 << 20;
  /// More clients than this are refused at the handshake, which bounds the server's memory.
  std::size_t max_clients = 16;
  /// The largest text message a client may send; longer ones close its connection.
  std::size_t max_client_message_bytes = 64 * 1024;
};

struct ServerStats {
  std::size_t clients = 0;
  std::uint64_t dropped_messages = 0;  ///< over all clients since start
  std::uint64_t rejected_requests = 0; ///< client messages answered with an error status
};

class FoxgloveServer {
 public:
  /// Binds both ports and starts serving. `documents`: generated files by URL path (e.g.
  /// "/config/platform.json"), served before the web root. Throws SetupError when a port
  /// cannot be bound.
  FoxgloveServer(ServerOptions options, std::vector<Channel> channels,
                 std::map<std::string, std::string> documents);
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// Sends a JSON message on a channel to every client subscribed to it. Thread-safe; returns
  /// at once (the sending happens on the server's thread).
  void Publish(std::uint32_t channel_id, std::uint64_t stamp_ns, std::string payload);

  [[nodiscard]] ServerStats Stats() const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace teleop::view

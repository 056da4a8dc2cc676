#include "teleop/view/foxglove_server.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "teleop/core/setup_error.hpp"

namespace teleop::view {

namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
using namespace std::chrono_literals;

// How many bytes are handed to the socket layer ahead of the client's reading; the rest waits
// in the client's own bounded queue, where the oldest can still be dropped.
constexpr std::size_t kWriteAheadBytes = 64 * 1024;
constexpr auto kFlushPeriod = 10ms;
constexpr auto kDropReportPeriod = 1s;
constexpr std::uintmax_t kMaxFileBytes = 16U << 20U;

std::string ContentType(const std::filesystem::path& path) {
  const auto ext = path.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

// A URL path that names a file below the web root: letters, digits, '.', '_', '-' and '/',
// no empty, "." or ".." segment.
bool IsSafeResource(std::string_view resource) {
  if (resource.size() < 2 || resource.front() != '/' || resource.size() > 256) return false;
  const bool chars_ok = std::all_of(resource.begin(), resource.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '.' || c == '_' || c == '-' || c == '/';
  });
  if (!chars_ok) return false;
  std::size_t start = 1;
  while (start <= resource.size()) {
    const auto end = std::min(resource.find('/', start), resource.size());
    const auto segment = resource.substr(start, end - start);
    if (segment.empty() || segment == "." || segment == "..") return false;
    start = end + 1;
  }
  return true;
}

// websocketpp logs each client's transport errors (a client that vanished mid-write) as
// "fatal"; they are the clients' business, and the server's own failures surface as
// exceptions from listen().
void QuietLogs(WsServer& server) {
  server.clear_access_channels(websocketpp::log::alevel::all);
  server.clear_error_channels(websocketpp::log::elevel::all);
}

}  // namespace

class FoxgloveServer::Impl {
 public:
  Impl(ServerOptions options, std::vector<Channel> channels,
       std::map<std::string, std::string> documents)
      : options_(std::move(options)),
        channels_(std::move(channels)),
        documents_(std::move(documents)),
        flush_timer_(io_) {
    SetUpWebSocket();
    SetUpHttp();
    Listen(ws_, options_.websocket_port, "WebSocket");
    Listen(http_, options_.http_port, "HTTP");
    ScheduleFlush();
    thread_ = std::thread([this] { Run(); });
  }

  ~Impl() {
    asio::post(io_, [this] {
      std::error_code ec;
      ws_.stop_listening(ec);
      http_.stop_listening(ec);
      flush_timer_.cancel();
      for (auto& [hdl, client] : clients_) {
        ws_.close(hdl, websocketpp::close::status::going_away, "server stops", ec);
      }
    });
    // Closing handshakes get a moment; then the loop stops whatever is left.
    asio::post(io_, [this] { io_.stop(); });
    if (thread_.joinable()) thread_.join();
  }

  void Publish(std::uint32_t channel_id, std::uint64_t stamp_ns, std::string payload) {
    asio::post(io_, [this, channel_id, stamp_ns, payload = std::move(payload)] {
      for (auto& [hdl, client] : clients_) {
        bool queued = false;
        for (const auto& [subscription, channel] : client.subscriptions) {
          if (channel != channel_id) continue;
          Enqueue(client, MessageFrame(subscription, stamp_ns, payload));
          queued = true;
        }
        if (queued) Flush(hdl, client);
      }
    });
  }

  ServerStats Stats() const {
    return {client_count_.load(), dropped_.load(), rejected_.load()};
  }

 private:
  struct Client {
    std::map<std::uint32_t, std::uint32_t> subscriptions;  // subscription id -> channel id
    std::deque<std::string> pending;                        // message frames not yet sent
    std::size_t pending_bytes = 0;
    std::uint64_t dropped = 0;
    std::uint64_t dropped_reported = 0;
    std::chrono::steady_clock::time_point last_drop_report{};
  };

  void Run() {
    // A handler's exception must not end the server for every client.
    while (true) {
      try {
        io_.run();
        return;
      } catch (const std::exception&) {
        continue;
      }
    }
  }

  void SetUpWebSocket() {
    ws_.init_asio(&io_);
    ws_.set_reuse_addr(true);
    QuietLogs(ws_);
    ws_.set_max_message_size(options_.max_client_message_bytes);
    ws_.set_validate_handler([this](Handle hdl) {
      auto con = ws_.get_con_from_hdl(hdl);
      const auto& offered = con->get_requested_subprotocols();
      if (std::find(offered.begin(), offered.end(), kSubprotocol) == offered.end()) {
        con->set_status(websocketpp::http::status_code::bad_request);
        con->set_body("this server speaks the subprotocol foxglove.websocket.v1 only\n");
        return false;
      }
      if (clients_.size() >= options_.max_clients) {
        con->set_status(websocketpp::http::status_code::service_unavailable);
        con->set_body("too many clients\n");
        return false;
      }
      con->select_subprotocol(std::string{kSubprotocol});
      return true;
    });
    ws_.set_open_handler([this](Handle hdl) {
      clients_.emplace(hdl, Client{});
      client_count_.store(clients_.size());
      SendText(hdl, ServerInfoText("teleop-view"));
      SendText(hdl, AdvertiseText(channels_));
    });
    const auto forget = [this](Handle hdl) {
      clients_.erase(hdl);
      client_count_.store(clients_.size());
    };
    ws_.set_close_handler(forget);
    ws_.set_fail_handler(forget);
    ws_.set_message_handler([this](Handle hdl, WsServer::message_ptr message) {
      OnClientMessage(hdl, *message);
    });
    ws_.set_http_handler([this](Handle hdl) {
      auto con = ws_.get_con_from_hdl(hdl);
      con->set_status(websocketpp::http::status_code::upgrade_required);
      con->set_body("a Foxglove WebSocket server; the page is on port " +
                    std::to_string(options_.http_port) + "\n");
    });
  }

  void SetUpHttp() {
    http_.init_asio(&io_);
    http_.set_reuse_addr(true);
    QuietLogs(http_);
    http_.set_max_http_body_size(0);
    http_.set_validate_handler([](Handle) { return false; });
    http_.set_http_handler([this](Handle hdl) { OnHttpRequest(hdl); });
  }

  void Listen(WsServer& server, std::uint16_t port, const char* what) {
    std::error_code ec;
    const auto address = asio::ip::make_address(options_.address, ec);
    if (ec) throw SetupError("bad address \"" + options_.address + "\": " + ec.message());
    server.listen(asio::ip::tcp::endpoint{address, port}, ec);
    if (ec) {
      throw SetupError(std::string{"cannot serve "} + what + " on " + options_.address +
                       ":" + std::to_string(port) + ": " + ec.message());
    }
    server.start_accept(ec);
    if (ec) throw SetupError(std::string{"cannot accept on the "} + what + " port: " + ec.message());
  }

  void OnClientMessage(Handle hdl, const WsServer::message_ptr::element_type& message) {
    const auto it = clients_.find(hdl);
    if (it == clients_.end()) return;
    Client& client = it->second;
    if (message.get_opcode() != websocketpp::frame::opcode::text) {
      Reply(hdl, StatusLevel::kError, "binary client messages are not offered: this server is read-only");
      return;
    }
    const ClientRequest request = ParseClientText(message.get_payload());
    if (request.rejected) {
      Reply(hdl, StatusLevel::kError, request.rejected->reason);
      return;
    }
    if (request.subscribe) {
      for (const auto& [subscription, channel] : request.subscribe->subscriptions) {
        const bool known = std::any_of(channels_.begin(), channels_.end(),
                                       [&](const Channel& c) { return c.id == channel; });
        if (!known) {
          Reply(hdl, StatusLevel::kError, "subscribe: unknown channel " + std::to_string(channel));
        } else if (client.subscriptions.count(subscription) != 0) {
          Reply(hdl, StatusLevel::kError,
                "subscribe: subscription id " + std::to_string(subscription) + " is in use");
        } else if (client.subscriptions.size() >= 4 * channels_.size()) {
          Reply(hdl, StatusLevel::kError, "subscribe: too many subscriptions");
        } else {
          client.subscriptions.emplace(subscription, channel);
        }
      }
    }
    if (request.unsubscribe) {
      for (const auto id : request.unsubscribe->subscription_ids) {
        if (client.subscriptions.erase(id) == 0) {
          Reply(hdl, StatusLevel::kWarning, "unsubscribe: no subscription " + std::to_string(id));
        }
      }
    }
  }

  void Reply(Handle hdl, StatusLevel level, const std::string& text) {
    if (level == StatusLevel::kError) rejected_.fetch_add(1);
    SendText(hdl, StatusText(level, text));
  }

  // Text messages are few and small, but a client that sends bad input without reading the
  // answers must not grow the server's buffers: past the queue bound the answer is dropped.
  void SendText(Handle hdl, const std::string& text) {
    std::error_code ec;
    auto con = ws_.get_con_from_hdl(hdl, ec);
    if (ec || con->get_buffered_amount() > options_.client_queue_bytes) return;
    con->send(text, websocketpp::frame::opcode::text);
  }

  void Enqueue(Client& client, std::string frame) {
    while (!client.pending.empty() &&
           client.pending_bytes + frame.size() > options_.client_queue_bytes) {
      client.pending_bytes -= client.pending.front().size();
      client.pending.pop_front();
      ++client.dropped;
      dropped_.fetch_add(1);
    }
    if (frame.size() > options_.client_queue_bytes) {
      ++client.dropped;
      dropped_.fetch_add(1);
      return;
    }
    client.pending_bytes += frame.size();
    client.pending.push_back(std::move(frame));
  }

  void Flush(Handle hdl, Client& client) {
    std::error_code ec;
    auto con = ws_.get_con_from_hdl(hdl, ec);
    if (ec || con->get_state() != websocketpp::session::state::open) return;
    while (!client.pending.empty() && con->get_buffered_amount() < kWriteAheadBytes) {
      con->send(client.pending.front(), websocketpp::frame::opcode::binary);
      client.pending_bytes -= client.pending.front().size();
      client.pending.pop_front();
    }
  }

  void ScheduleFlush() {
    flush_timer_.expires_after(kFlushPeriod);
    flush_timer_.async_wait([this](const std::error_code& ec) {
      if (ec) return;
      const auto now = std::chrono::steady_clock::now();
      for (auto& [hdl, client] : clients_) {
        Flush(hdl, client);
        if (client.dropped > client.dropped_reported &&
            now - client.last_drop_report >= kDropReportPeriod) {
          SendText(hdl, StatusText(StatusLevel::kWarning,
                                   std::to_string(client.dropped) +
                                       " messages dropped so far: this client reads slower "
                                       "than the data arrives"));
          client.dropped_reported = client.dropped;
          client.last_drop_report = now;
        }
      }
      ScheduleFlush();
    });
  }

  void OnHttpRequest(Handle hdl) {
    auto con = http_.get_con_from_hdl(hdl);
    con->append_header("Cache-Control", "no-store");
    const auto& method = con->get_request().get_method();
    if (method != "GET" && method != "HEAD") {
      con->set_status(websocketpp::http::status_code::method_not_allowed);
      return;
    }
    std::string resource = con->get_resource();
    resource = resource.substr(0, resource.find('?'));
    if (resource == "/") resource = "/index.html";
    if (const auto doc = documents_.find(resource); doc != documents_.end()) {
      con->append_header("Content-Type", "application/json");
      con->set_body(doc->second);
      con->set_status(websocketpp::http::status_code::ok);
      return;
    }
    std::error_code ec;
    const auto path = options_.web_root / resource.substr(1);
    if (!IsSafeResource(resource) || !std::filesystem::is_regular_file(path, ec) ||
        std::filesystem::file_size(path, ec) > kMaxFileBytes) {
      con->set_status(websocketpp::http::status_code::not_found);
      con->set_body("not found\n");
      return;
    }
    std::ifstream file{path, std::ios::binary};
    std::string body{std::istreambuf_iterator<char>{file}, std::istreambuf_iterator<char>{}};
    con->append_header("Content-Type", ContentType(path));
    con->set_body(std::move(body));
    con->set_status(websocketpp::http::status_code::ok);
  }

  ServerOptions options_;
  std::vector<Channel> channels_;
  std::map<std::string, std::string> documents_;
  asio::io_context io_;
  WsServer ws_;
  WsServer http_;
  asio::steady_timer flush_timer_;
  std::map<Handle, Client, std::owner_less<Handle>> clients_;
  std::atomic<std::size_t> client_count_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::thread thread_;
};

FoxgloveServer::FoxgloveServer(ServerOptions options, std::vector<Channel> channels,
                               std::map<std::string, std::string> documents)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(channels), std::move(documents))) {}

FoxgloveServer::~FoxgloveServer() = default;

void FoxgloveServer::Publish(std::uint32_t channel_id, std::uint64_t stamp_ns, std::string payload) {
  impl_->Publish(channel_id, stamp_ns, std::move(payload));
}

ServerStats FoxgloveServer::Stats() const { return impl_->Stats(); }

}  // namespace teleop::view

// teleop-view: the live view. A read-only DDS participant (like teleop-spy, with the spy's
// identity on a secured domain) that serves every topic of the contract over the Foxglove
// WebSocket protocol, and the project's page (the platform in 3D, the vehicle, the link) over
// HTTP from the same process.
//   teleop-view [--port 8765] [--http 8080] [--address 127.0.0.1] [DDS options of teleop-spy]

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <tuple>
#include <type_traits>
#include <vector>

#include "teleop/spy/discovery.hpp"
#include "teleop/view/foxglove_server.hpp"
#include "teleop/view/json_schema.hpp"
#include "teleop/spy/message_json.hpp"
#include "teleop/view/platform_scene.hpp"
#include "teleop/spy/stream_stats.hpp"
#include "teleop/dds/cli_options.hpp"
#include "teleop/core/default_paths.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topics.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/core/version.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace tdds = teleop::dds;
namespace m = teleop::messages;
namespace view = teleop::view;

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

// The channel of the view's own link statistics, after the contract's topics.
constexpr std::uint32_t kLinkChannelId = static_cast<std::uint32_t>(tdds::kTopics.size()) + 1;
constexpr std::string_view kLinkTopic = "teleop/view/link";
constexpr auto kLinkPeriod = 500ms;
// The platform for Foxglove's 3D panel, derived from platform_state.
constexpr std::uint32_t kTransformChannelId = kLinkChannelId + 1;
constexpr std::uint32_t kSceneChannelId = kLinkChannelId + 2;

std::uint32_t ChannelId(tdds::TopicId id) { return static_cast<std::uint32_t>(id) + 1; }

// The page's files: beside the binary in the build tree (spy/view/www), else installed:
// first relative to the binary (an install with another prefix or a DESTDIR), then at the
// configured prefix.
std::filesystem::path DefaultWebRoot() {
  std::error_code ec;
  const auto exe_dir = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  if (!ec) {
    for (const auto& dir : {exe_dir / "www", exe_dir / TELEOP_VIEW_BIN_TO_WEB_DIR}) {
      if (std::filesystem::is_regular_file(dir / "index.html", ec)) return dir.lexically_normal();
    }
  }
  return std::filesystem::path{TELEOP_VIEW_INSTALLED_WEB_DIR};
}

// The platform's geometry for the page: joint centres, stroke and home, from platform.yaml.
std::string PlatformDocument(const std::filesystem::path& path,
                             const teleop::master::PlatformConfig& config) {
  nlohmann::json base = nlohmann::json::array();
  nlohmann::json top = nlohmann::json::array();
  for (int i = 0; i < teleop::kLegCount; ++i) {
    const auto& a = config.actuators.p_AoAi_A[static_cast<std::size_t>(i)];
    const auto& b = config.actuators.p_BoBi_B[static_cast<std::size_t>(i)];
    base.push_back({a.x(), a.y(), a.z()});
    top.push_back({b.x(), b.y(), b.z()});
  }
  nlohmann::json home = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) home.push_back(config.home(i));
  return nlohmann::json{{"source", path.string()},
                        {"p_AoAi_A", base},
                        {"p_BoBi_B", top},
                        {"min_length_m", config.actuators.min_length_m},
                        {"max_length_m", config.actuators.max_length_m},
                        {"home_X_AB", home}}
      .dump();
}

template <class Msg>
struct TopicReader {
  using Message = Msg;
  explicit TopicReader(tdds::Participant& participant)
      : reader(participant, Options()) {}

  static tdds::ReaderOptions Options() {
    const tdds::TopicId id = tdds::TopicOf<Msg>::kId;
    tdds::ReaderOptions options;
    // The spy's reader profiles: they match every writer of the topic.
    const bool reliable = id == tdds::TopicId::kEmergencyStop || id == tdds::TopicId::kHealth;
    options.profile = reliable ? "spy.reliable.reader" : "spy.besteffort.reader";
    options.max_age = std::chrono::nanoseconds{0};
    options.queue_capacity = 4096;
    return options;
  }

  tdds::Reader<Msg> reader;
  teleop::spy::StreamStats stats;
  std::uint64_t last_reception_ns = 0;
};

template <class Msg>
view::Channel ChannelOf() {
  const auto& info = tdds::Info(tdds::TopicOf<Msg>::kId);
  view::Channel channel;
  channel.id = ChannelId(tdds::TopicOf<Msg>::kId);
  channel.topic = std::string{info.topic_name};
  channel.schema_name = std::string{info.type_name};
  channel.schema = view::SchemaOf(teleop::spy::ToJson(Msg{}), channel.schema_name).dump();
  return channel;
}

struct Options {
  teleop::dds::CliOptions dds;
  view::ServerOptions server;
  std::string platform_config = teleop::DefaultConfigPath("platform.yaml").string();
};

// Reads what arrived on one topic, publishes it, and counts it for the link channel.
std::string Dump(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

template <class Reader>
void Drain(Reader& r, view::FoxgloveServer& server, const teleop::kinematics::Hexapod& hexapod) {
  tdds::Received<typename Reader::Message> received;
  while (r.reader.TryTake(received)) {
    const auto& h = received.message.header;
    r.stats.Add(h.key, h.sequence_number, h.source_stamp_ns, received.reception_stamp_ns);
    r.last_reception_ns = received.reception_stamp_ns;
    // dump() writes NaN and infinities as null, which the schema allows; bounded strings of
    // the messages may hold invalid UTF-8 from a hostile writer, replaced here.
    server.Publish(ChannelId(tdds::TopicOf<typename Reader::Message>::kId), h.source_stamp_ns,
                   Dump(teleop::spy::ToJson(received.message)));
    if constexpr (std::is_same_v<typename Reader::Message, m::PlatformState>) {
      server.Publish(kTransformChannelId, h.source_stamp_ns,
                     Dump(view::PlatformTransform(received.message)));
      server.Publish(kSceneChannelId, h.source_stamp_ns,
                     Dump(view::PlatformScene(hexapod, received.message)));
    }
  }
}

// One topic's line of the link channel: rate, gaps, source-to-view latency over the window
// and the time since its last sample (-1: none yet).
template <class Reader>
nlohmann::json LinkEntry(Reader& r, double window_s, std::uint64_t now_ns) {
  const auto report = r.stats.TakeReport(window_s);
  const auto status = r.reader.Status();
  const double age_s = r.last_reception_ns == 0
                           ? -1.0
                           : static_cast<double>(now_ns - std::min(now_ns, r.last_reception_ns)) * 1e-9;
  return {{"topic", tdds::Info(tdds::TopicOf<typename Reader::Message>::kId).topic_name},
          {"rate_hz", report.rate_hz},
          {"total", report.total},
          {"gaps", report.gaps},
          {"latency_p50_ms", report.latency_p50_ms},
          {"latency_p99_ms", report.latency_p99_ms},
          {"last_sample_age_s", age_s},
          {"matched_writers", status.matched_writers},
          {"rejected", status.received - status.accepted}};
}

nlohmann::json LinkDocument(const std::vector<nlohmann::json>& topics,
                            const teleop::spy::DiscoveryTable* discovery,
                            const view::ServerStats& stats) {
  nlohmann::json participants = nlohmann::json::array();
  if (discovery != nullptr) {
    for (const auto& p : discovery->Participants()) {
      if (p.alive) participants.push_back(p.name.empty() ? p.guid_prefix : p.name);
    }
  }
  return {{"topics", topics},
          {"participants", participants},
          {"view_clients", stats.clients},
          {"view_dropped_messages", stats.dropped_messages},
          {"view_rejected_requests", stats.rejected_requests}};
}

int Run(const Options& options) {
  // Bad setup first, before joining the domain.
  const auto platform = teleop::master::LoadPlatformConfig(options.platform_config);
  teleop::spy::DiscoveryTable discovery;
  auto participant_options = teleop::dds::ToParticipantOptions(options.dds, "teleop-view", "spy");
  participant_options.listener = discovery.Listener();
  tdds::Participant participant{participant_options};

  std::tuple<TopicReader<m::DriverControls>, TopicReader<m::EmergencyStop>,
             TopicReader<m::VehicleState>, TopicReader<m::Ranges>,
             TopicReader<m::PlatformState>, TopicReader<m::Health>>
      readers{participant, participant, participant, participant, participant, participant};

  std::vector<view::Channel> channels;
  std::apply([&](auto&... r) {
    (channels.push_back(ChannelOf<typename std::decay_t<decltype(r)>::Message>()), ...);
  }, readers);
  const auto link_example = LinkDocument(
      {LinkEntry(std::get<0>(readers), 1.0, 0)}, nullptr, view::ServerStats{});
  channels.push_back({kLinkChannelId, std::string{kLinkTopic}, "teleop_view.Link",
                      view::SchemaOf(link_example, "teleop_view.Link").dump()});

  const m::PlatformState home_state{};
  channels.push_back({kTransformChannelId, "teleop/view/platform_transform",
                      "foxglove.FrameTransform",
                      view::SchemaOf(view::PlatformTransform(home_state), "foxglove.FrameTransform").dump()});
  channels.push_back({kSceneChannelId, "teleop/view/platform_scene", "foxglove.SceneUpdate",
                      view::SchemaOf(view::PlatformScene(platform.actuators, home_state),
                                     "foxglove.SceneUpdate").dump()});

  std::map<std::string, std::string> documents;
  documents["/config/platform.json"] = PlatformDocument(options.platform_config, platform);
  documents["/config/view.json"] =
      nlohmann::json{{"websocket_port", options.server.websocket_port},
                     {"domain", options.dds.domain_id},
                     {"link_topic", kLinkTopic}}
          .dump();
  view::ServerOptions server_options = options.server;
  if (server_options.web_root.empty()) server_options.web_root = DefaultWebRoot();
  view::FoxgloveServer server{server_options, channels, documents};
  std::cout << "teleop-view: Foxglove WebSocket on ws://" << server_options.address << ':'
            << server_options.websocket_port << ", page on http://" << server_options.address
            << ':' << server_options.http_port << "/ (DDS domain " << options.dds.domain_id
            << ", profile \"" << options.dds.profile << "\")" << std::endl;

  auto last_link = Clock::now();
  while (!g_stop.load()) {
    std::apply([&](auto&... r) { (Drain(r, server, platform.actuators), ...); }, readers);
    const auto now = Clock::now();
    if (now - last_link >= kLinkPeriod) {
      const double window_s = std::chrono::duration<double>(now - last_link).count();
      last_link = now;
      const auto now_ns = tdds::RealtimeNowNs();
      std::vector<nlohmann::json> topics;
      std::apply([&](auto&... r) { (topics.push_back(LinkEntry(r, window_s, now_ns)), ...); },
                 readers);
      server.Publish(kLinkChannelId, now_ns, Dump(LinkDocument(topics, &discovery, server.Stats())));
    }
    // The view's polling pace: 200 Hz keeps up with every stream (samples queue meanwhile,
    // 4096 deep per topic) and costs little.
    std::this_thread::sleep_for(5ms);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"teleop-view: the live view of the teleop DDS domain (Foxglove WebSocket + page)"};
  app.set_version_flag("--version", teleop::VersionLine("teleop-view"));
  Options options;
  app.add_option("--port", options.server.websocket_port, "Foxglove WebSocket port");
  app.add_option("--http", options.server.http_port, "the page's HTTP port");
  app.add_option("--address", options.server.address,
                 "IPv4 address to serve on (default 127.0.0.1: this host only; 0.0.0.0: all)");
  app.add_option("--web-root", options.server.web_root, "the page's folder (default: the "
                 "build tree's spy/view/www, else the installed one)");
  app.add_option("--client-queue-bytes", options.server.client_queue_bytes,
                 "per client: message bytes waiting before the oldest are dropped")
      ->check(CLI::Range(std::size_t{4096}, std::size_t{1} << 30));
  app.add_option("--platform-config", options.platform_config,
                 "platform.yaml whose geometry the page draws");
  // A read-only participant like the spy: the spy identity's credentials by default.
  teleop::dds::AddCliOptions(app, options.dds, "spy");
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGPIPE, SIG_IGN);
  try {
    return Run(options);
  } catch (const teleop::SetupError& error) {
    return teleop::ReportSetupError("teleop-view", error);
  } catch (const std::exception& error) {
    std::cerr << "teleop-view: error: " << error.what() << '\n';
    return 1;
  }
}

// Round trip of each topic's message through the teleop::dds wrappers versus a bare Fast DDS
// DataWriter/DataReader of the same type and QoS profile, in the same run and over the same
// participants (loopback profile). Ping on one domain, echo back on another; the echo runs in
// the reader's listener on both paths. Blocks of wrapper and bare round trips alternate so that
// drift in the machine's load hits both alike.
//   dds_bench [round_trips_per_topic] [--intraprocess]   (default 2000, shared memory)
// Prints p50/p99 per topic and path, and the wrapper's p50 overhead in percent.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <driver_controlsPubSubTypes.h>
#include <healthPubSubTypes.h>
#include <platform_statePubSubTypes.h>
#include <rangesPubSubTypes.h>
#include <vehicle_statePubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "teleop/dds/wire.hpp"
#include "bare_dds.hpp"
#include "teleop/core/quantile.hpp"
#include "../dds/sample_messages.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace fdds = eprosima::fastdds::dds;
namespace tdds = teleop::dds;
namespace m = teleop::messages;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr std::uint32_t kPingDomain = 200;
constexpr std::uint32_t kPongDomain = 201;

template <class Msg> struct WireOf;
template <> struct WireOf<m::DriverControls> { using Type = teleop::msg::DriverControls; using PubSub = teleop::msg::DriverControlsPubSubType; };
template <> struct WireOf<m::EmergencyStop> { using Type = teleop::msg::EmergencyStop; using PubSub = teleop::msg::EmergencyStopPubSubType; };
template <> struct WireOf<m::VehicleState> { using Type = teleop::msg::VehicleState; using PubSub = teleop::msg::VehicleStatePubSubType; };
template <> struct WireOf<m::Ranges> { using Type = teleop::msg::Ranges; using PubSub = teleop::msg::RangesPubSubType; };
template <> struct WireOf<m::PlatformState> { using Type = teleop::msg::PlatformState; using PubSub = teleop::msg::PlatformStatePubSubType; };
template <> struct WireOf<m::Health> { using Type = teleop::msg::Health; using PubSub = teleop::msg::HealthPubSubType; };

// The four participants: ping writer side (A) and reader side (B) on one domain, pong writer
// side (B2) and reader side (A2) on the other.
struct Participants {
  static tdds::ParticipantOptions Options(std::uint32_t domain, const char* name) {
    tdds::ParticipantOptions o;
    o.domain_id = domain;
    o.name = name;
    return o;
  }
  tdds::Participant ping_out{Options(kPingDomain, "bench-ping-out")};
  tdds::Participant ping_in{Options(kPingDomain, "bench-ping-in")};
  tdds::Participant pong_out{Options(kPongDomain, "bench-pong-out")};
  tdds::Participant pong_in{Options(kPongDomain, "bench-pong-in")};
};

// Waits for `counter` to reach `target`, spinning politely; false after `timeout`.
bool AwaitCount(const std::atomic<std::uint64_t>& counter, std::uint64_t target,
                Clock::duration timeout) {
  const auto deadline = Clock::now() + timeout;
  while (counter.load(std::memory_order_acquire) < target) {
    if (Clock::now() > deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

template <class Msg>
class WrapperPath {
 public:
  explicit WrapperPath(Participants& p)
      : ping_writer_{p.ping_out},
        pong_reader_{p.pong_in, Options(),
                     [this](const tdds::Received<Msg>&) {
                       returned_.fetch_add(1, std::memory_order_release);
                     }},
        pong_writer_{p.pong_out},
        ping_reader_{p.ping_in, Options(),
                     [this](const tdds::Received<Msg>& r) { pong_writer_.Write(r.message); }} {}

  bool Matched() const {
    return ping_writer_.MatchedReaders() > 0 && pong_writer_.MatchedReaders() > 0;
  }
  // One round trip; nullopt if the sample (best effort) was lost.
  std::optional<double> RoundTripUs(Msg& message) {
    const std::uint64_t target = returned_.load() + 1;
    const auto start = Clock::now();
    ping_writer_.Publish(message);
    if (!AwaitCount(returned_, target, 200ms)) {
      returned_.store(target);
      return std::nullopt;
    }
    return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
  }

 private:
  static tdds::ReaderOptions Options() {
    tdds::ReaderOptions o;
    o.queue_capacity = 0;  // the callback is the consumer here
    return o;
  }
  std::atomic<std::uint64_t> returned_{0};
  tdds::Writer<Msg> ping_writer_;
  tdds::Reader<Msg> pong_reader_;
  tdds::Writer<Msg> pong_writer_;
  tdds::Reader<Msg> ping_reader_;
};

// The same with bare Fast DDS entities on the same participants, QoS from the same profiles.
template <class Msg>
class BarePath {
 public:
  using Wire = typename WireOf<Msg>::Type;

  explicit BarePath(Participants& p) {
    const tdds::TopicInfo& info = tdds::Info(tdds::TopicOf<Msg>::kId);
    const std::string topic = "bench/" + std::string{info.short_name};
    ping_writer_ = MakeWriter(p.ping_out.Native(), topic, std::string{info.writer_profile});
    pong_reader_ = MakeReader(p.pong_in.Native(), topic, std::string{info.reader_profile},
                              &pong_listener_);
    pong_writer_ = MakeWriter(p.pong_out.Native(), topic, std::string{info.writer_profile});
    echo_listener_.out = pong_writer_;
    ping_reader_ = MakeReader(p.ping_in.Native(), topic, std::string{info.reader_profile},
                              &echo_listener_);
  }
  ~BarePath() {
    for (auto* r : {ping_reader_, pong_reader_}) r->set_listener(nullptr);
    for (auto* r : {ping_reader_, pong_reader_}) const_cast<fdds::Subscriber*>(r->get_subscriber())->delete_datareader(r);
    for (auto* w : {ping_writer_, pong_writer_}) const_cast<fdds::Publisher*>(w->get_publisher())->delete_datawriter(w);
  }
  BarePath(const BarePath&) = delete;
  BarePath& operator=(const BarePath&) = delete;

  bool Matched() const {
    fdds::PublicationMatchedStatus a, b;
    ping_writer_->get_publication_matched_status(a);
    pong_writer_->get_publication_matched_status(b);
    return a.current_count > 0 && b.current_count > 0;
  }
  std::optional<double> RoundTripUs(Wire& wire) {
    const std::uint64_t target = pong_listener_.returned.load() + 1;
    const auto start = Clock::now();
    wire.sequence_number(wire.sequence_number() + 1);
    ping_writer_->write(&wire);
    if (!AwaitCount(pong_listener_.returned, target, 200ms)) {
      pong_listener_.returned.store(target);
      return std::nullopt;
    }
    return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
  }

 private:
  struct EchoListener : fdds::DataReaderListener {
    fdds::DataWriter* out = nullptr;
    Wire wire;
    void on_data_available(fdds::DataReader* reader) override {
      fdds::SampleInfo info;
      while (reader->take_next_sample(&wire, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) out->write(&wire);
      }
    }
  };
  struct CountListener : fdds::DataReaderListener {
    std::atomic<std::uint64_t> returned{0};
    Wire wire;
    void on_data_available(fdds::DataReader* reader) override {
      fdds::SampleInfo info;
      while (reader->take_next_sample(&wire, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) returned.fetch_add(1, std::memory_order_release);
      }
    }
  };

  static fdds::DataWriter* MakeWriter(fdds::DomainParticipant& participant,
                                      const std::string& topic, const std::string& profile) {
    auto* publisher = participant.create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    return teleop::bench::MakeBareWriter(
        *publisher, teleop::bench::BareTopic<typename WireOf<Msg>::PubSub>(participant, topic),
        profile);
  }
  static fdds::DataReader* MakeReader(fdds::DomainParticipant& participant,
                                      const std::string& topic, const std::string& profile,
                                      fdds::DataReaderListener* listener) {
    auto* subscriber = participant.create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    return teleop::bench::MakeBareReader(
        *subscriber, teleop::bench::BareTopic<typename WireOf<Msg>::PubSub>(participant, topic),
        profile, listener);
  }

  EchoListener echo_listener_;
  CountListener pong_listener_;
  fdds::DataWriter* ping_writer_ = nullptr;
  fdds::DataWriter* pong_writer_ = nullptr;
  fdds::DataReader* ping_reader_ = nullptr;
  fdds::DataReader* pong_reader_ = nullptr;
};

template <class Msg>
void Measure(Participants& participants, int round_trips) {
  const tdds::TopicInfo& info = tdds::Info(tdds::TopicOf<Msg>::kId);
  WrapperPath<Msg> wrapper{participants};
  BarePath<Msg> bare{participants};
  const auto deadline = Clock::now() + 15s;
  while (!(wrapper.Matched() && bare.Matched())) {
    if (Clock::now() > deadline) throw std::runtime_error{"no match for " + std::string{info.short_name}};
    std::this_thread::sleep_for(5ms);
  }
  std::this_thread::sleep_for(200ms);  // let both directions of discovery settle (not a sync)

  Msg message = teleop::test::SampleMessage<Msg>();
  typename WireOf<Msg>::Type wire;
  // The bare path sends the same content, converted once outside the timing.
  teleop::dds::internal::Wire<Msg>::ToWire(message, wire);
  wire.sequence_number(0);
  std::vector<double> wrapper_us, bare_us;
  int lost_wrapper = 0, lost_bare = 0;
  constexpr int kBlock = 100;
  constexpr int kWarmup = 50;
  for (int i = 0; i < kWarmup; ++i) {
    (void)wrapper.RoundTripUs(message);
    (void)bare.RoundTripUs(wire);
  }
  for (int done = 0; done < round_trips; done += kBlock) {
    for (int i = 0; i < kBlock; ++i) {
      if (auto us = wrapper.RoundTripUs(message)) wrapper_us.push_back(*us); else ++lost_wrapper;
    }
    for (int i = 0; i < kBlock; ++i) {
      if (auto us = bare.RoundTripUs(wire)) bare_us.push_back(*us); else ++lost_bare;
    }
  }
  const double w50 = teleop::Quantile(wrapper_us, 0.5), b50 = teleop::Quantile(bare_us, 0.5);
  std::printf("| %-15s | %8.1f | %8.1f | %8.1f | %8.1f | %+6.1f %% | %d/%d |\n",
              std::string{info.short_name}.c_str(), w50, teleop::Quantile(wrapper_us, 0.99), b50,
              teleop::Quantile(bare_us, 0.99), 100.0 * (w50 - b50) / b50, lost_wrapper, lost_bare);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int round_trips = 2000;
  bool intraprocess = false;
  for (int i = 1; i < argc; ++i) {
    if (std::string{argv[i]} == "--intraprocess") intraprocess = true;
    else round_trips = std::atoi(argv[i]);
  }
  // By default the participants talk as separate processes would (shared memory): Fast DDS's
  // intra-process shortcut would measure a path that master and slave never take.
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery =
      intraprocess ? eprosima::fastrtps::INTRAPROCESS_FULL : eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  try {
    Participants participants;
    std::printf("round trips per topic and path: %d (loopback profile, %s)\n", round_trips,
                intraprocess ? "intra-process delivery" : "intra-process off: shared memory");
    std::printf("| topic           | wrap p50 | wrap p99 | bare p50 | bare p99 | p50 over | lost w/b |\n");
    std::printf("|-----------------|----------|----------|----------|----------|----------|----------|\n");
    Measure<m::DriverControls>(participants, round_trips);
    Measure<m::EmergencyStop>(participants, round_trips);
    Measure<m::VehicleState>(participants, round_trips);
    Measure<m::Ranges>(participants, round_trips);
    Measure<m::PlatformState>(participants, round_trips);
    Measure<m::Health>(participants, round_trips);
    std::printf("(times in microseconds)\n");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "dds_bench: %s\n", error.what());
    return 1;
  }
  return 0;
}

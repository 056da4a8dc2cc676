// Deadline missed and liveliness lost fire, within the profile's bounds, when a publisher
// process is killed with SIGKILL; a QoS mismatch is reported on both sides, not silent.

#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <chrono>
#include <cstdint>
#include <mutex>
#include <vector>

#include "dds_domain.hpp"
#include "sample_messages.hpp"
#include "subprocess.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"

namespace teleop::dds {
namespace {

using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;
namespace m = teleop::messages;

struct TimedEvent {
  Event event;
  SteadyClock::time_point when;
};

class EventLog {
 public:
  void Add(const Event& e) {
    const std::lock_guard lock{mutex_};
    events_.push_back({e, SteadyClock::now()});
  }
  // The first event of `kind` at or after `since`.
  std::optional<SteadyClock::time_point> First(EventKind kind, SteadyClock::time_point since) {
    const std::lock_guard lock{mutex_};
    for (const auto& e : events_) {
      if (e.event.kind == kind && e.when >= since) return e.when;
    }
    return std::nullopt;
  }
  std::optional<Event> Last(EventKind kind) {
    const std::lock_guard lock{mutex_};
    for (auto it = events_.rbegin(); it != events_.rend(); ++it) {
      if (it->event.kind == kind) return it->event;
    }
    return std::nullopt;
  }

 private:
  std::mutex mutex_;
  std::vector<TimedEvent> events_;
};

std::chrono::milliseconds ToMs(const eprosima::fastrtps::Duration_t& d) {
  return std::chrono::milliseconds{d.to_ns() / 1'000'000};
}

TEST(QosEvents, DeadlineAndLivelinessFireWhenThePublisherIsKilled) {
  // The bounds come from the profile itself, so the test follows the XML.
  LoadProfilesFile(DefaultProfilesPath());
  eprosima::fastdds::dds::DataReaderQos profile_qos;
  // Any participant's subscriber reads the same process-wide profiles.
  const test::DdsDomain domain;
  ParticipantOptions options;
  options.domain_id = domain.Id();
  options.name = "events-reader";
  Participant participant{options};
  auto* subscriber =
      participant.Native().create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  ASSERT_NE(subscriber, nullptr);
  ASSERT_EQ(subscriber->get_datareader_qos_from_profile("vehicle_state.reader", profile_qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  const auto deadline = ToMs(profile_qos.deadline().period);
  const auto lease = ToMs(profile_qos.liveliness().lease_duration);
  ASSERT_EQ(deadline, 50ms);
  ASSERT_EQ(lease, 500ms);

  EventLog log;
  ReaderOptions reader_options;
  reader_options.on_event = [&](const Event& e) { log.Add(e); };
  Reader<m::VehicleState> reader{participant, reader_options};

  test::Subprocess publisher{{TELEOP_TEST_PUBLISHER, "--topic", "vehicle_state", "--domain",
                              domain.Arg(), "--rate", "100"}};
  ASSERT_TRUE(publisher.WaitForOutput("ready", 10s)) << publisher.Err();
  ASSERT_TRUE(test::WaitFor([&] { return reader.Status().accepted >= 20; }, 10s));
  // A loaded host may delay a 100 Hz sample past the 50 ms deadline while the publisher
  // lives: those misses are the host's, not the kill's, and are left out below.
  const std::uint64_t missed_alive = reader.Status().deadline_missed;

  const auto killed_at = SteadyClock::now();
  publisher.Kill();

  ASSERT_TRUE(test::WaitFor(
      [&] { return log.First(EventKind::kLivelinessLost, killed_at).has_value(); }, 5s))
      << "liveliness lost never reported";
  const auto deadline_at = log.First(EventKind::kDeadlineMissed, killed_at);
  const auto lost_at = log.First(EventKind::kLivelinessLost, killed_at);
  ASSERT_TRUE(deadline_at.has_value()) << "deadline missed never reported";
  const auto deadline_delay =
      std::chrono::duration_cast<std::chrono::milliseconds>(*deadline_at - killed_at);
  const auto lost_delay =
      std::chrono::duration_cast<std::chrono::milliseconds>(*lost_at - killed_at);
  EXPECT_GT(reader.Status().deadline_missed, missed_alive);
  // The deadline (50 ms) fires before the liveliness lease (500 ms) runs out: a load that
  // delays the reader's event thread delays both alike, so the order holds under load.
  EXPECT_LT(deadline_delay, lost_delay) << deadline_delay.count() << " ms";
  // The last liveliness assertion was at most one announcement period (lease / 5) before it;
  // load only makes the event later (within the 5 s wait above).
  EXPECT_GE(lost_delay, lease - lease / 5 - 50ms) << lost_delay.count() << " ms";
  EXPECT_EQ(reader.Status().alive_writers, 0);
  EXPECT_GE(reader.Status().liveliness_lost, 1U);
  std::printf("deadline missed after %lld ms, liveliness lost after %lld ms\n",
              static_cast<long long>(deadline_delay.count()),
              static_cast<long long>(lost_delay.count()));
}

TEST(QosEvents, IncompatibleQosIsReportedOnBothSides) {
  LoadProfilesFile(TELEOP_TEST_PROFILES);
  const test::DdsDomain domain;
  ParticipantOptions options;
  options.domain_id = domain.Id();
  options.name = "incompatible-reader";
  Participant subscriber{options};
  options.name = "incompatible-writer";
  Participant publisher{options};

  EventLog reader_log;
  EventLog writer_log;
  ReaderOptions reader_options;
  reader_options.on_event = [&](const Event& e) { reader_log.Add(e); };
  Reader<m::VehicleState> reader{subscriber, reader_options};
  WriterOptions writer_options;
  writer_options.profile = "test.vehicle_state.writer.no_deadline";
  writer_options.on_event = [&](const Event& e) { writer_log.Add(e); };
  Writer<m::VehicleState> writer{publisher, writer_options};

  ASSERT_TRUE(test::WaitFor(
      [&] { return reader.Status().incompatible_qos > 0 && writer.Status().incompatible_qos > 0; },
      10s));
  EXPECT_EQ(QosPolicyName(reader.Status().last_incompatible_policy), "DEADLINE");
  EXPECT_EQ(QosPolicyName(writer.Status().last_incompatible_policy), "DEADLINE");
  ASSERT_TRUE(reader_log.Last(EventKind::kIncompatibleQos).has_value());
  EXPECT_EQ(reader.Status().matched_writers, 0);
  EXPECT_EQ(writer.MatchedReaders(), 0);
}

}  // namespace
}  // namespace teleop::dds

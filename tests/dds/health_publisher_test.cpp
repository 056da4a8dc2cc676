// The heartbeat: published once per period, at once on a change, and seen by a late joiner.

#include <gtest/gtest.h>

#include <chrono>

#include "dds_domain.hpp"
#include "subprocess.hpp"
#include "teleop/dds/health_publisher.hpp"
#include "teleop/dds/reader.hpp"

namespace teleop::dds {
namespace {

using namespace std::chrono_literals;
namespace m = teleop::messages;

TEST(HealthPublisher, LateJoinerSeesTheLastStateAndChangesArriveAtOnce) {
  const test::DdsDomain domain;
  ParticipantOptions options;
  options.domain_id = domain.Id();
  options.name = "health-writer";
  Participant publisher_participant{options};
  HealthPublisherOptions health_options;
  health_options.system_id = 5;
  health_options.role = m::Role::kSlave;
  health_options.version = "9.9.9";
  health_options.period = 10s;  // only changes and the first sample within the test
  HealthPublisher health{publisher_participant, health_options};
  // The first sample goes out at once; a change made before it left would be coalesced.
  ASSERT_TRUE(test::WaitFor([&] { return health.Status().written >= 1; }, 5s));
  health.Update(2, "DRIVING", 0x1, 0x0);
  ASSERT_TRUE(test::WaitFor([&] { return health.Status().written >= 2; }, 5s));

  // Joins after both samples were written: transient-local hands it the last one.
  options.name = "health-reader";
  Participant reader_participant{options};
  Reader<m::Health> reader{reader_participant};
  Received<m::Health> received;
  ASSERT_TRUE(test::WaitFor([&] { return reader.TryTake(received); }, 10s));
  EXPECT_EQ(received.message.header.key, 5U);
  EXPECT_EQ(received.message.role, m::Role::kSlave);
  EXPECT_EQ(received.message.mode_name.View(), "DRIVING");
  EXPECT_EQ(received.message.latched_faults, 0x1U);
  EXPECT_EQ(received.message.version.View(), "9.9.9");

  const auto changed_at = std::chrono::steady_clock::now();
  health.Update(4, "EMERGENCY", 0x3, 0x2);
  ASSERT_TRUE(test::WaitFor(
      [&] { return reader.TryTake(received) && received.message.mode_code == 4; }, 5s));
  EXPECT_LT(std::chrono::steady_clock::now() - changed_at, 1s) << "a change waits for no period";
  EXPECT_EQ(received.message.active_faults, 0x2U);
  EXPECT_GT(received.message.uptime_s, 0.0);
}

}  // namespace
}  // namespace teleop::dds

// Each type round-trips through a real writer and reader (two participants, loopback profile)
// with every field compared; the reader's validation rejects bad samples with the right verdict.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include "dds_domain.hpp"
#include "sample_messages.hpp"
#include "subprocess.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"

namespace teleop::dds {
namespace {

using namespace std::chrono_literals;
namespace m = teleop::messages;

ParticipantOptions Loopback(std::uint32_t domain, const char* name) {
  ParticipantOptions options;
  options.domain_id = domain;
  options.name = name;
  return options;
}

template <class Msg>
class RoundTripTest : public ::testing::Test {};

using MessageTypes = ::testing::Types<m::DriverControls, m::EmergencyStop, m::VehicleState,
                                      m::Ranges, m::PlatformState, m::Health>;
TYPED_TEST_SUITE(RoundTripTest, MessageTypes);

TYPED_TEST(RoundTripTest, EveryFieldArrivesUnchanged) {
  using Msg = TypeParam;
  const test::DdsDomain domain;
  Participant publisher{Loopback(domain.Id(), "roundtrip-writer")};
  Participant subscriber{Loopback(domain.Id(), "roundtrip-reader")};
  ReaderOptions reader_options;
  reader_options.max_age = 0ns;  // the sample's stamp is fixed in the past on purpose
  Reader<Msg> reader{subscriber, reader_options};
  Writer<Msg> writer{publisher};

  const Msg sent = test::SampleMessage<Msg>();
  ASSERT_NE(sent, Msg{});
  ASSERT_TRUE(test::WaitFor([&] { return writer.MatchedReaders() > 0; }, 10s));
  // Best-effort topics may lose the first sample while the reader's side still matches; the
  // same sample is repeated (the reader drops the repeats as not newer).
  Received<Msg> received;
  const bool arrived = test::WaitFor(
      [&] {
        writer.Write(sent);
        return reader.TryTake(received);
      },
      10s);
  ASSERT_TRUE(arrived);
  EXPECT_EQ(received.verdict, SampleVerdict::kValid);
  EXPECT_EQ(received.message, sent);
  EXPECT_GT(received.reception_stamp_ns, 0U);
  EXPECT_EQ(reader.Status().accepted, 1U);
}

class ValidationTest : public ::testing::Test {
 protected:
  static constexpr std::uint64_t kNow = 2'000'000'000'000'000'000ULL;
  ValidationTest()
      : publisher_{Loopback(120, "validation-writer")},
        subscriber_{Loopback(120, "validation-reader")},
        reader_{subscriber_, [] {
                  ReaderOptions o;
                  o.deliver_invalid = true;
                  o.max_age = 100ms;
                  o.queue_capacity = 64;
                  o.clock = [] { return kNow; };
                  return o;
                }()},
        writer_{publisher_} {}

  // Writes `message` until the reader delivers it (best effort) and returns the verdict.
  SampleVerdict Verdict(const m::DriverControls& message) {
    Received<m::DriverControls> received;
    const std::uint64_t before = reader_.Status().received;
    const bool arrived = test::WaitFor(
        [&] {
          if (reader_.Status().received == before) writer_.Write(message);
          return reader_.TryTake(received);
        },
        10s);
    EXPECT_TRUE(arrived);
    return received.verdict;
  }
  m::DriverControls Next() {
    m::DriverControls c = test::SampleMessage<m::DriverControls>();
    c.header.sequence_number = ++sequence_;
    c.header.source_stamp_ns = kNow - 1'000'000;  // 1 ms old
    return c;
  }

  Participant publisher_;
  Participant subscriber_;
  Reader<m::DriverControls> reader_;
  Writer<m::DriverControls> writer_;
  std::uint64_t sequence_ = 100;
};

TEST_F(ValidationTest, RejectsEachKindOfBadSample) {
  ASSERT_TRUE(test::WaitFor([&] { return writer_.MatchedReaders() > 0; }, 10s));
  EXPECT_EQ(Verdict(Next()), SampleVerdict::kValid);

  auto nan = Next();
  nan.steering_angle_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(Verdict(nan), SampleVerdict::kNonFinite);

  auto range = Next();
  range.throttle_fraction = 1.5;
  EXPECT_EQ(Verdict(range), SampleVerdict::kOutOfRange);

  auto old_sequence = Next();
  old_sequence.header.sequence_number = 50;
  EXPECT_EQ(Verdict(old_sequence), SampleVerdict::kSequenceNotIncreasing);

  // The same sample again (a replay, or a duplicate on the wire) is not new data.
  const auto repeated = Next();
  EXPECT_EQ(Verdict(repeated), SampleVerdict::kValid);
  EXPECT_EQ(Verdict(repeated), SampleVerdict::kSequenceNotIncreasing);

  auto stale = Next();
  stale.header.source_stamp_ns = kNow - 200'000'000;  // 200 ms > 100 ms
  EXPECT_EQ(Verdict(stale), SampleVerdict::kStale);
  // Close to the bound on either side: 101 ms and 89 ms later than the fastest transit.
  auto just_stale = Next();
  just_stale.header.source_stamp_ns = kNow - 102'000'000;
  EXPECT_EQ(Verdict(just_stale), SampleVerdict::kStale);
  auto just_fresh = Next();
  just_fresh.header.source_stamp_ns = kNow - 90'000'000;
  EXPECT_EQ(Verdict(just_fresh), SampleVerdict::kValid);

  // Ages are judged by the receiver against the writer's fastest recent sample, whatever the
  // two clocks say: a stamp 50 ms ahead is a faster transit, and then the usual 1 ms-old
  // stamps are 51 ms late (within the bound), and 151 ms late is stale.
  auto ahead = Next();
  ahead.header.source_stamp_ns = kNow + 50'000'000;
  EXPECT_EQ(Verdict(ahead), SampleVerdict::kValid);
  EXPECT_EQ(Verdict(Next()), SampleVerdict::kValid);
  auto late = Next();
  late.header.source_stamp_ns = kNow - 101'000'000;
  EXPECT_EQ(Verdict(late), SampleVerdict::kStale);

  EXPECT_EQ(Verdict(Next()), SampleVerdict::kValid);
  const ReaderStatus status = reader_.Status();
  EXPECT_EQ(status.accepted, 6U);
  EXPECT_EQ(status.by_verdict[static_cast<std::size_t>(SampleVerdict::kNonFinite)], 1U);
  EXPECT_EQ(status.by_verdict[static_cast<std::size_t>(SampleVerdict::kStale)], 3U);
  EXPECT_EQ(status.by_verdict[static_cast<std::size_t>(SampleVerdict::kSequenceNotIncreasing)],
            2U);
}

TEST(ReaderKeyFilter, DropsOtherVehicles) {
  Participant publisher{Loopback(121, "key-writer")};
  Participant subscriber{Loopback(121, "key-reader")};
  ReaderOptions options;
  options.key = 2;
  Reader<m::VehicleState> reader{subscriber, options};
  Writer<m::VehicleState> writer{publisher};
  ASSERT_TRUE(test::WaitFor([&] { return writer.MatchedReaders() > 0; }, 10s));
  // The topic is best effort: a sample of either vehicle may be lost, so the writer sends a
  // pair (vehicle 1, then 2) with fresh sequence numbers until the reader has taken one of
  // vehicle 2 and filtered one of vehicle 1; every sample it takes must be vehicle 2's.
  m::VehicleState state = test::SampleMessage<m::VehicleState>();
  Received<m::VehicleState> received;
  std::uint64_t taken = 0;
  std::uint64_t taken_of_other_vehicles = 0;
  const bool both_seen = test::WaitFor(
      [&] {
        for (std::uint32_t key : {1U, 2U}) {
          state.header.key = key;
          ++state.header.sequence_number;
          writer.Publish(state);
        }
        while (reader.TryTake(received)) {
          ++taken;
          if (received.message.header.key != 2U) ++taken_of_other_vehicles;
        }
        return taken > 0 && reader.Status().filtered_by_key > 0;
      },
      10s);
  EXPECT_TRUE(both_seen) << taken << " samples taken, " << reader.Status().filtered_by_key
                         << " filtered by key";
  EXPECT_EQ(taken_of_other_vehicles, 0U);
}

}  // namespace
}  // namespace teleop::dds

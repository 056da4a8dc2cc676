#include "teleop/core/latest_value.hpp"

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include <gtest/gtest.h>

namespace teleop {
namespace {

// Every field carries the same number: a torn copy (half old, half new) shows as a mismatch.
struct Stamped {
  std::uint64_t sequence = 0;
  std::array<std::uint64_t, 31> copies{};
};

Stamped Make(std::uint64_t sequence) {
  Stamped value;
  value.sequence = sequence;
  value.copies.fill(sequence);
  return value;
}

bool Whole(const Stamped& value) {
  for (const std::uint64_t copy : value.copies) {
    if (copy != value.sequence) {
      return false;
    }
  }
  return true;
}

TEST(LatestValue, NothingToReadBeforeTheFirstWrite) {
  LatestValue<Stamped> latest;
  Stamped out = Make(7);
  EXPECT_FALSE(latest.Read(out));
  EXPECT_FALSE(latest.ReadNew(out));
  EXPECT_EQ(out.sequence, 7U);
  EXPECT_EQ(latest.WriteCount(), 0U);
}

TEST(LatestValue, TheReaderGetsTheNewestValueOnce) {
  LatestValue<Stamped> latest;
  latest.Write(Make(1));
  latest.Write(Make(2));
  latest.Write(Make(3));
  Stamped out;
  ASSERT_TRUE(latest.ReadNew(out));
  EXPECT_EQ(out.sequence, 3U);
  EXPECT_TRUE(Whole(out));
  out = Make(0);
  EXPECT_FALSE(latest.ReadNew(out));  // nothing new
  EXPECT_EQ(out.sequence, 0U);
  ASSERT_TRUE(latest.Read(out));  // but the last value stays readable
  EXPECT_EQ(out.sequence, 3U);
  latest.Write(Make(4));
  ASSERT_TRUE(latest.ReadNew(out));
  EXPECT_EQ(out.sequence, 4U);
  EXPECT_EQ(latest.WriteCount(), 4U);
}

// A writer and a reader hammer one LatestValue: every value read is whole, sequences only
// increase, and the reader ends on the writer's last value. Bounded by the write count; the
// reader spins on the value itself, no sleeps.
TEST(LatestValue, WriterAndReaderThreadsNeverTear) {
  constexpr std::uint64_t kWrites = 300'000;
  LatestValue<Stamped> latest;
  std::atomic<bool> reader_ready{false};

  std::uint64_t reads = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  std::uint64_t last_seen = 0;
  std::thread reader([&] {
    reader_ready.store(true);
    Stamped out;
    while (last_seen < kWrites) {
      const bool fresh = (reads % 2 == 0) ? latest.ReadNew(out) : latest.Read(out);
      if (!fresh) {
        ++reads;
        continue;
      }
      ++reads;
      if (!Whole(out)) {
        ++torn;
      }
      if (out.sequence < last_seen) {
        ++backwards;
      }
      last_seen = out.sequence;
    }
  });
  while (!reader_ready.load()) {
    std::this_thread::yield();
  }
  for (std::uint64_t sequence = 1; sequence <= kWrites; ++sequence) {
    latest.Write(Make(sequence));
  }
  reader.join();

  EXPECT_EQ(torn, 0U);
  EXPECT_EQ(backwards, 0U);
  EXPECT_EQ(last_seen, kWrites);
  EXPECT_EQ(latest.WriteCount(), kWrites);
  EXPECT_GT(reads, 1U);
}

}  // namespace
}  // namespace teleop

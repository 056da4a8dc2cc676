// The spy's rate, gap, reordering and latency arithmetic, on made-up streams.

#include <gtest/gtest.h>

#include "teleop/spy/stream_stats.hpp"

namespace teleop::spy {
namespace {

TEST(StreamStats, CountsGapsReorderingsDuplicatesAndRate) {
  StreamStats stats;
  const std::uint64_t t0 = 1'000'000'000;
  for (std::uint64_t seq : {1ULL, 2ULL, 3ULL, 6ULL, 5ULL, 6ULL, 7ULL}) {
    stats.Add(9, seq, t0, t0 + 2'000'000);  // 2 ms latency each
  }
  const StreamReport r = stats.TakeReport(0.5);
  EXPECT_EQ(r.total, 7U);
  EXPECT_EQ(r.gaps, 2U);         // 4 and 5 missing when 6 came (5 came later, reordered)
  EXPECT_EQ(r.reorderings, 1U);  // 5 after 6
  EXPECT_EQ(r.duplicates, 1U);   // the second 6
  EXPECT_DOUBLE_EQ(r.rate_hz, 14.0);
  EXPECT_DOUBLE_EQ(r.latency_p50_ms, 2.0);
  EXPECT_DOUBLE_EQ(r.latency_max_ms, 2.0);
}

TEST(StreamStats, LatencyQuantilesAreTheNearestRankSamples) {
  StreamStats stats;
  // Latencies 100, 99, ..., 1 ms: the median is the 50th smallest, the p99 the 99th.
  for (std::uint64_t i = 0; i < 100; ++i) {
    stats.Add(1, i + 1, 0, (100 - i) * 1'000'000);
  }
  const StreamReport r = stats.TakeReport(1.0);
  EXPECT_DOUBLE_EQ(r.latency_p50_ms, 50.0);
  EXPECT_DOUBLE_EQ(r.latency_p99_ms, 99.0);
  EXPECT_DOUBLE_EQ(r.latency_max_ms, 100.0);
}

TEST(StreamStats, KeysAreSeparateStreamsAndWindowsReset) {
  StreamStats stats;
  stats.Add(1, 10, 0, 1'000'000);
  stats.Add(2, 50, 0, 3'000'000);
  stats.Add(1, 11, 0, 2'000'000);
  StreamReport r = stats.TakeReport(1.0);
  EXPECT_EQ(r.gaps, 0U);
  EXPECT_DOUBLE_EQ(r.latency_p50_ms, 2.0);
  EXPECT_DOUBLE_EQ(r.latency_max_ms, 3.0);
  r = stats.TakeReport(1.0);
  EXPECT_EQ(r.samples_in_window, 0U);
  EXPECT_EQ(r.total, 3U);
  EXPECT_DOUBLE_EQ(r.rate_hz, 0.0);
}

}  // namespace
}  // namespace teleop::spy

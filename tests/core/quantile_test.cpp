// The nearest-rank quantile of samples and of histograms, against tables worked out by hand.

#include "teleop/core/quantile.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace teleop {
namespace {

struct RankCase {
  double q;
  std::size_t count;
  std::size_t rank;  // ceil(q count), at least 1, by hand
};

TEST(NearestRank, IsTheCeilingOfQTimesTheCountAndAtLeastOne) {
  const std::array<RankCase, 12> table{{
      {0.0, 5, 1},      // 0 -> at least 1: the minimum
      {0.1, 5, 1},      // 0.5 -> 1
      {0.2, 5, 1},      // 1.0 -> 1
      {0.21, 5, 2},     // 1.05 -> 2
      {0.5, 4, 2},      // 2.0 -> 2: the lower of the two middle samples
      {0.5, 5, 3},      // 2.5 -> 3
      {0.07, 100, 7},   // 7.000000000000001 in doubles: the whole number 7, not 8
      {0.99, 100, 99},
      {0.999, 1000, 999},
      {0.991, 100, 100},  // 99.1 -> 100
      {1.0, 5, 5},        // the maximum
      {0.5, 0, 0},        // no samples, no rank
  }};
  for (const RankCase& c : table) {
    EXPECT_EQ(NearestRank(c.q, c.count), c.rank) << "q " << c.q << " of " << c.count;
  }
}

TEST(Quantile, OfFiveSamplesMatchesTheTable) {
  // Sorted: 1 3 5 7 9.
  const std::array<std::pair<double, double>, 9> table{{
      {0.0, 1.0}, {0.1, 1.0}, {0.2, 1.0}, {0.21, 3.0}, {0.5, 5.0},
      {0.6, 5.0}, {0.61, 7.0}, {0.99, 9.0}, {1.0, 9.0},
  }};
  const std::vector<double> sorted{1.0, 3.0, 5.0, 7.0, 9.0};
  for (const auto& [q, expected] : table) {
    EXPECT_EQ(QuantileOfSorted(sorted, q), expected) << "q " << q;
    std::vector<double> shuffled{7.0, 1.0, 9.0, 3.0, 5.0};
    EXPECT_EQ(Quantile(shuffled, q), expected) << "q " << q;
  }
}

TEST(Quantile, OfAHundredSamplesIsTheSampleOfThatRank) {
  std::vector<double> values(100);
  std::iota(values.rbegin(), values.rend(), 1.0);  // 100, 99, ..., 1
  EXPECT_EQ(Quantile(values, 0.01), 1.0);
  EXPECT_EQ(Quantile(values, 0.011), 2.0);
  EXPECT_EQ(Quantile(values, 0.5), 50.0);
  EXPECT_EQ(Quantile(values, 0.99), 99.0);
  EXPECT_EQ(Quantile(values, 1.0), 100.0);
}

TEST(Quantile, OfNothingIsZeroAndOfOneSampleIsThatSample) {
  std::vector<double> none;
  EXPECT_EQ(Quantile(none, 0.5), 0.0);
  EXPECT_EQ(QuantileOfSorted(none, 0.99), 0.0);
  std::vector<double> one{-4.5};
  EXPECT_EQ(Quantile(one, 0.0), -4.5);
  EXPECT_EQ(Quantile(one, 1.0), -4.5);
}

TEST(HistogramBin, CountsEachValueInItsBinAndTheRestAtTheEnds) {
  constexpr double kWidth = 1e-3;
  EXPECT_EQ(HistogramBin(0.0, kWidth, 5), 0U);
  EXPECT_EQ(HistogramBin(0.9e-3, kWidth, 5), 0U);
  EXPECT_EQ(HistogramBin(1.5e-3, kWidth, 5), 1U);
  EXPECT_EQ(HistogramBin(3.5e-3, kWidth, 5), 3U);
  EXPECT_EQ(HistogramBin(4.2e-3, kWidth, 5), 4U);
  EXPECT_EQ(HistogramBin(1e9, kWidth, 5), 4U);
  EXPECT_EQ(HistogramBin(std::numeric_limits<double>::infinity(), kWidth, 5), 4U);
  EXPECT_EQ(HistogramBin(-1.0, kWidth, 5), 0U);
  EXPECT_EQ(HistogramBin(std::nan(""), kWidth, 5), 0U);
}

// Bins of 1 ms; two samples in [0, 1) ms, one in [2, 3) ms, two in the open last bin, whose
// largest is 7.5 ms.
constexpr std::array<std::uint32_t, 5> kCounts{2, 0, 1, 0, 2};
constexpr double kWidth_s = 1e-3;
constexpr double kMax_s = 7.5e-3;
// The table by hand: rank ceil(5 q), its bin, the bin's upper edge (the last bin: the maximum).
constexpr std::array<std::pair<double, double>, 7> kHistogramTable{{
    {0.0, 1e-3},    // rank 1, bin 0
    {0.4, 1e-3},    // rank 2, bin 0
    {0.41, 3e-3},   // rank 3, bin 2
    {0.6, 3e-3},    // rank 3, bin 2
    {0.61, kMax_s}, // rank 4, the last bin
    {0.99, kMax_s}, // rank 5
    {1.0, kMax_s},
}};

TEST(HistogramQuantile, IsTheUpperEdgeOfTheBinOfTheRankOrTheMaximumInTheLastBin) {
  for (const auto& [q, expected] : kHistogramTable) {
    EXPECT_DOUBLE_EQ(HistogramQuantile(kCounts, kWidth_s, kMax_s, q), expected) << "q " << q;
  }
}

TEST(HistogramQuantile, OfAtomicCountersMatchesTheSameTable) {
  std::array<std::atomic<std::uint32_t>, kCounts.size()> counts{};
  for (std::size_t i = 0; i < kCounts.size(); ++i) counts[i].store(kCounts[i]);
  for (const auto& [q, expected] : kHistogramTable) {
    EXPECT_DOUBLE_EQ(HistogramQuantile(counts, kWidth_s, kMax_s, q), expected) << "q " << q;
  }
}

TEST(HistogramQuantile, IsNeverAboveTheMaximumAndZeroForNothingCounted) {
  // Every sample in bin 2 ([2, 3) ms), the largest 2.2 ms: the edge 3 ms would overstate it.
  const std::array<std::uint32_t, 5> counts{0, 0, 4, 0, 0};
  EXPECT_DOUBLE_EQ(HistogramQuantile(counts, kWidth_s, 2.2e-3, 0.5), 2.2e-3);
  const std::array<std::uint32_t, 5> empty{};
  EXPECT_EQ(HistogramQuantile(empty, kWidth_s, 0.0, 0.5), 0.0);
}

TEST(QuantileDeathTest, AQOutsideZeroToOneIsABug) {
  EXPECT_DEATH((void)NearestRank(1.5, 10), "a quantile lies in");
  EXPECT_DEATH((void)NearestRank(std::nan(""), 10), "a quantile lies in");
  EXPECT_DEATH((void)HistogramQuantile(kCounts, kWidth_s, kMax_s, -0.1), "a quantile lies in");
}

}  // namespace
}  // namespace teleop

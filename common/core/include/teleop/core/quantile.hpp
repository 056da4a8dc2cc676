#pragma once
/// @file
/// Quantiles of measured samples (latencies, cycle times), for run summaries, the spy's stream
/// statistics and the benchmarks: one estimator for all of them.
///
/// The estimator is the nearest rank (Hyndman and Fan's type 1, the inverse of the empirical
/// distribution function): the `q` quantile of n samples is the k-th smallest of them, with
/// k = ceil(q n), at least 1. It is always one of the samples: q = 0 gives the minimum, q = 1
/// the maximum, the median of 1, 2, 3, 4 is 2. A product q n within 1e-9 of a whole number
/// counts as that number, so that the 0.99 quantile of 100 samples is the 99th whatever the
/// rounding of 0.99 * 100.
///
/// A histogram holds samples in bins of equal width from 0: bin i counts the samples in
/// [i w, (i + 1) w), the last bin also every larger one. Its `q` quantile is the upper edge of
/// the bin that holds the k-th smallest sample, but never above the largest sample seen (which
/// the caller keeps exactly); in the last bin, which is open above, it is that largest sample.
/// So it is a bound that the sample quantile does not exceed, within one bin width of it
/// (below the last bin).
///
/// `q` must lie in [0, 1] (a violated demand otherwise). None of these functions allocates.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>

namespace teleop {

/// The rank (1 .. count) of the `q` quantile of `count` ordered samples; 0 when count is 0.
[[nodiscard]] std::size_t NearestRank(double q, std::size_t count) noexcept;

/// The `q` quantile of samples sorted in ascending order; 0 when there are none.
[[nodiscard]] double QuantileOfSorted(std::span<const double> sorted, double q) noexcept;

/// The `q` quantile of finite samples in any order, which it reorders (a partial sort,
/// O(n)); 0 when there are none.
[[nodiscard]] double Quantile(std::span<double> values, double q) noexcept;

/// The bin of a histogram of `bins` bins `bin_width` wide that counts `value`: a value below 0
/// (or NaN) counts in bin 0, one beyond the range in the last bin. Real-time safe.
[[nodiscard]] std::size_t HistogramBin(double value, double bin_width,
                                       std::size_t bins) noexcept;

/// The `q` quantile of the samples counted in `counts` (bins `bin_width` wide), never above
/// `max_seen`; 0 when nothing is counted. Not for a real-time loop: it scans every bin.
[[nodiscard]] double HistogramQuantile(std::span<const std::uint32_t> counts, double bin_width,
                                       double max_seen, double q) noexcept;
/// The same over counters that another thread may still be incrementing: the rank is taken
/// from one pass over the counts, the bin from a second.
[[nodiscard]] double HistogramQuantile(std::span<const std::atomic<std::uint32_t>> counts,
                                       double bin_width, double max_seen, double q) noexcept;

}  // namespace teleop

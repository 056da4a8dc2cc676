#include "teleop/core/quantile.hpp"

#include <algorithm>
#include <cmath>

#include "teleop/core/demand.hpp"

namespace teleop {
namespace {

std::uint64_t CountAt(std::span<const std::uint32_t> counts, std::size_t bin) noexcept {
  return counts[bin];
}
std::uint64_t CountAt(std::span<const std::atomic<std::uint32_t>> counts,
                      std::size_t bin) noexcept {
  return counts[bin].load(std::memory_order_relaxed);
}

// One scan for both kinds of counter: the total, then the bin where the running sum reaches
// the nearest rank. Counters only grow, so the second pass reaches the rank of the first.
template <class Counts>
double HistogramQuantileOf(Counts counts, double bin_width, double max_seen, double q) noexcept {
  TELEOP_DEMAND(q >= 0.0 && q <= 1.0, "a quantile lies in [0, 1]");
  std::uint64_t total = 0;
  for (std::size_t bin = 0; bin < counts.size(); ++bin) {
    total += CountAt(counts, bin);
  }
  if (total == 0) {
    return 0.0;
  }
  const std::uint64_t rank = NearestRank(q, static_cast<std::size_t>(total));
  std::uint64_t seen = 0;
  for (std::size_t bin = 0; bin < counts.size(); ++bin) {
    seen += CountAt(counts, bin);
    if (seen >= rank) {
      // The last bin is open above: only the largest sample bounds it.
      return bin + 1 == counts.size() ? max_seen
                                      : std::min(static_cast<double>(bin + 1) * bin_width, max_seen);
    }
  }
  return max_seen;
}

}  // namespace

std::size_t NearestRank(double q, std::size_t count) noexcept {
  TELEOP_DEMAND(q >= 0.0 && q <= 1.0, "a quantile lies in [0, 1]");
  if (count == 0) {
    return 0;
  }
  const double position = q * static_cast<double>(count);
  const double whole = std::round(position);
  const double rank =
      std::abs(position - whole) <= 1e-9 * std::max(1.0, position) ? whole : std::ceil(position);
  return std::clamp(static_cast<std::size_t>(rank), std::size_t{1}, count);
}

double QuantileOfSorted(std::span<const double> sorted, double q) noexcept {
  const std::size_t rank = NearestRank(q, sorted.size());
  return rank == 0 ? 0.0 : sorted[rank - 1];
}

double Quantile(std::span<double> values, double q) noexcept {
  const std::size_t rank = NearestRank(q, values.size());
  if (rank == 0) {
    return 0.0;
  }
  TELEOP_DEMAND(std::ranges::all_of(values, [](double v) { return std::isfinite(v); }),
                "quantiles are of finite samples");
  const auto kth = values.begin() + static_cast<std::ptrdiff_t>(rank - 1);
  std::nth_element(values.begin(), kth, values.end());
  return *kth;
}

std::size_t HistogramBin(double value, double bin_width, std::size_t bins) noexcept {
  TELEOP_DEMAND(bins > 0 && bin_width > 0.0, "a histogram has bins of a positive width");
  const double bin = std::floor(value / bin_width);
  if (!(bin > 0.0)) {
    return 0;
  }
  return bin < static_cast<double>(bins - 1) ? static_cast<std::size_t>(bin) : bins - 1;
}

double HistogramQuantile(std::span<const std::uint32_t> counts, double bin_width,
                         double max_seen, double q) noexcept {
  return HistogramQuantileOf(counts, bin_width, max_seen, q);
}

double HistogramQuantile(std::span<const std::atomic<std::uint32_t>> counts, double bin_width,
                         double max_seen, double q) noexcept {
  return HistogramQuantileOf(counts, bin_width, max_seen, q);
}

}  // namespace teleop

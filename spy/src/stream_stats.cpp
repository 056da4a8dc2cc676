#include "teleop/spy/stream_stats.hpp"

#include <algorithm>

#include "teleop/core/quantile.hpp"

namespace teleop::spy {

void StreamStats::Add(std::uint64_t key, std::uint64_t sequence, std::uint64_t source_stamp_ns,
                      std::uint64_t reception_stamp_ns) {
  ++totals_.total;
  ++window_count_;
  auto [it, inserted] = last_sequence_.try_emplace(key, sequence);
  if (!inserted) {
    const std::uint64_t last = it->second;
    if (sequence == last) {
      ++totals_.duplicates;
    } else if (sequence < last) {
      ++totals_.reorderings;
    } else {
      totals_.gaps += sequence - last - 1;
      it->second = sequence;
    }
  }
  const double latency_ms =
      (static_cast<double>(reception_stamp_ns) - static_cast<double>(source_stamp_ns)) * 1e-6;
  latencies_ms_.push_back(latency_ms);
}

StreamReport StreamStats::TakeReport(double window_s) {
  StreamReport report = totals_;
  report.window_s = window_s;
  report.samples_in_window = window_count_;
  report.rate_hz = window_s > 0.0 ? static_cast<double>(window_count_) / window_s : 0.0;
  if (!latencies_ms_.empty()) {
    std::sort(latencies_ms_.begin(), latencies_ms_.end());
    report.latency_p50_ms = QuantileOfSorted(latencies_ms_, 0.50);
    report.latency_p99_ms = QuantileOfSorted(latencies_ms_, 0.99);
    report.latency_max_ms = latencies_ms_.back();
  }
  latencies_ms_.clear();
  window_count_ = 0;
  return report;
}

}  // namespace teleop::spy

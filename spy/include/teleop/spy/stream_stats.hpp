#pragma once
// Rate, gaps, reorderings and one-way latency of a sample stream, from the samples' sequence
// numbers and source stamps. Pure: time comes in with the samples.

#include <cstdint>
#include <map>
#include <vector>

namespace teleop::spy {

struct StreamReport {
  double window_s = 0.0;
  std::uint64_t samples_in_window = 0;
  double rate_hz = 0.0;
  std::uint64_t total = 0;
  std::uint64_t gaps = 0;        ///< missing sequence numbers, since start
  std::uint64_t reorderings = 0; ///< samples older than one already seen, since start
  std::uint64_t duplicates = 0;
  double latency_p50_ms = 0.0;   ///< over the window; source stamp to reception; nearest rank
  double latency_p99_ms = 0.0;
  double latency_max_ms = 0.0;
};

class StreamStats {
 public:
  /// `key` separates streams (one per writer key); stamps in ns since the epoch.
  void Add(std::uint64_t key, std::uint64_t sequence, std::uint64_t source_stamp_ns,
           std::uint64_t reception_stamp_ns);
  /// The report over the samples since the last call (the window), then starts a new window.
  /// `window_s`: the wall time the window covered.
  StreamReport TakeReport(double window_s);

 private:
  std::map<std::uint64_t, std::uint64_t> last_sequence_;
  std::vector<double> latencies_ms_;
  std::uint64_t window_count_ = 0;
  StreamReport totals_;
};

}  // namespace teleop::spy

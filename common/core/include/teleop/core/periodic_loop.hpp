#pragma once
/// @file
/// The real-time loop of a process (STYLE.md point 7): one thread that runs a cycle function
/// on absolute CLOCK_MONOTONIC deadlines, counts overruns and measures how long each cycle
/// took, with SCHED_FIFO and locked memory where the process may have them.
///
/// The cycle function runs on the loop thread and must itself be real-time safe. The loop
/// adds nothing that allocates, locks or logs after Start(): statistics go to a fixed
/// histogram of atomics that other threads read.
///
/// Events: with a wake handler, the thread waits on a Wakeup instead of sleeping, and runs the
/// handler between two cycles whenever the Wakeup is posted (a fresh input that must not wait
/// for the next cycle), on the same thread as the cycles, so that the two never run at once.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <thread>

#include "teleop/core/wakeup.hpp"

namespace teleop {

/// What the loop measured so far. Cycle times are the cycle function's own duration; the
/// period jitter is how late each cycle started against its deadline. Medians and p99 are
/// nearest-rank quantiles of 1 us histograms (teleop/core/quantile.hpp): the upper edge of
/// the quantile's bin, at most the maximum.
struct LoopStatistics {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;  ///< cycles that ended after the next deadline
  int consecutive_overruns = 0;
  std::uint64_t wakes = 0;  ///< wake-handler runs between cycles
  double cycle_min_s = 0.0;
  double cycle_median_s = 0.0;
  double cycle_p99_s = 0.0;
  double cycle_max_s = 0.0;
  double start_lateness_median_s = 0.0;
  double start_lateness_p99_s = 0.0;
  double start_lateness_max_s = 0.0;
};

/// How the loop thread was set up.
struct LoopSetup {
  bool realtime_priority = false;  ///< SCHED_FIFO was granted
  bool memory_locked = false;      ///< mlockall succeeded
  std::string warning;             ///< what was not granted and why, for the caller to log
};

/// The SCHED_FIFO priority of the threads that feed a loop (its DDS participant's threads, an
/// operator's command stream): below the loop's, so that they never delay a cycle, and above
/// every normal thread, so that load on the host does not stall them past the link-loss
/// bound. 0 (normal scheduling) when the loop itself runs without SCHED_FIFO.
[[nodiscard]] constexpr int FeederPriority(int loop_priority) noexcept {
  return loop_priority <= 0 ? 0 : (loop_priority > 10 ? loop_priority - 10 : 1);
}

class PeriodicLoop {
 public:
  /// `cycle(now_s)` runs once per period; `now_s` is the cycle's deadline on CLOCK_MONOTONIC
  /// (s). `fifo_priority` is tried for SCHED_FIFO (1..99); 0 leaves the scheduler alone.
  /// `lock_memory` tries mlockall(MCL_CURRENT | MCL_FUTURE) for the whole process. `name`
  /// says which thread a warning is about ("SCHED_FIFO not granted (...): NAME runs at
  /// normal priority").
  PeriodicLoop(std::chrono::nanoseconds period, std::function<void(double now_s)> cycle,
               int fifo_priority = 80, bool lock_memory = true, std::string name = "the loop");
  ~PeriodicLoop();
  PeriodicLoop(const PeriodicLoop&) = delete;
  PeriodicLoop& operator=(const PeriodicLoop&) = delete;

  /// Before Start(): between cycles, run `on_wake(now_s)` (`now_s`: CLOCK_MONOTONIC, s) each
  /// time `wakeup` is posted, and again at the time it returns (s, the same clock) if that
  /// comes before the next cycle; +infinity asks for nothing. `wakeup` must outlive the loop;
  /// the handler must be real-time safe and short against the period.
  void SetWakeHandler(Wakeup& wakeup, std::function<double(double now_s)> on_wake);

  /// Starts the thread; returns what it could get (priority, locked memory). Not real-time.
  LoopSetup Start();
  /// Asks the thread to stop after its current cycle and joins it. Idempotent.
  void Stop();

  /// Safe from any thread while running.
  [[nodiscard]] LoopStatistics Statistics() const;

 private:
  // Histogram bins of 1 us up to 20 ms; the last bin collects anything longer.
  static constexpr std::size_t kBins = 20000;
  static constexpr double kBin_s = 1e-6;
  using Histogram = std::array<std::atomic<std::uint32_t>, kBins>;

  void Run();
  // Until the cycle is due; false when Stop() ended the wait.
  bool WaitForDeadline(std::int64_t deadline_ns);
  static void Record(Histogram& histogram, std::int64_t duration_ns) noexcept;

  std::chrono::nanoseconds period_;
  std::function<void(double)> cycle_;
  Wakeup* wakeup_ = nullptr;
  std::function<double(double)> on_wake_;
  int fifo_priority_;
  bool lock_memory_;
  std::string name_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> priority_granted_{false};
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<int> consecutive_overruns_{0};
  std::atomic<std::uint64_t> wakes_{0};
  std::atomic<std::int64_t> cycle_min_ns_{0};
  std::atomic<std::int64_t> cycle_max_ns_{0};
  std::atomic<std::int64_t> lateness_max_ns_{0};
  Histogram cycle_histogram_{};
  Histogram lateness_histogram_{};
};

}  // namespace teleop

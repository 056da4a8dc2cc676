#include "teleop/core/periodic_loop.hpp"

#include <time.h>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <limits>

#include "teleop/core/demand.hpp"
#include "teleop/core/quantile.hpp"
#include "teleop/core/realtime_priority.hpp"

namespace teleop {
namespace {

constexpr std::int64_t kNanosPerSecond = 1'000'000'000;

std::int64_t ToNanos(const timespec& time) {
  return static_cast<std::int64_t>(time.tv_sec) * kNanosPerSecond + time.tv_nsec;
}

timespec FromNanos(std::int64_t nanos) {
  timespec time{};
  time.tv_sec = static_cast<time_t>(nanos / kNanosPerSecond);
  time.tv_nsec = static_cast<long>(nanos % kNanosPerSecond);
  return time;
}

std::int64_t MonotonicNanos() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  return ToNanos(now);
}

}  // namespace

PeriodicLoop::PeriodicLoop(std::chrono::nanoseconds period, std::function<void(double)> cycle,
                           int fifo_priority, bool lock_memory, std::string name)
    : period_(period),
      cycle_(std::move(cycle)),
      fifo_priority_(fifo_priority),
      lock_memory_(lock_memory),
      name_(std::move(name)) {}

PeriodicLoop::~PeriodicLoop() { Stop(); }

void PeriodicLoop::SetWakeHandler(Wakeup& wakeup, std::function<double(double)> on_wake) {
  TELEOP_DEMAND(!thread_.joinable(), "PeriodicLoop::SetWakeHandler after Start()");
  wakeup_ = &wakeup;
  on_wake_ = std::move(on_wake);
}

LoopSetup PeriodicLoop::Start() {
  LoopSetup setup;
  if (lock_memory_) {
    if (const std::string refusal = LockProcessMemory(); refusal.empty()) {
      setup.memory_locked = true;
    } else {
      setup.warning += "mlockall failed (" + refusal + "); ";
    }
  }
  stop_.store(false);
  cycle_min_ns_.store(std::numeric_limits<std::int64_t>::max());
  thread_ = std::thread([this] { Run(); });
  if (fifo_priority_ > 0) {
    if (const std::string refusal = SetFifoPriority(thread_.native_handle(), fifo_priority_);
        refusal.empty()) {
      setup.realtime_priority = true;
      priority_granted_.store(true);
    } else {
      setup.warning += "SCHED_FIFO not granted (" + refusal + "): " + name_ +
                       " runs at normal priority; ";
    }
  }
  return setup;
}

void PeriodicLoop::Stop() {
  stop_.store(true);
  if (wakeup_ != nullptr) wakeup_->Post();  // a waiting loop ends now, not at its deadline
  if (thread_.joinable()) {
    thread_.join();
  }
}

void PeriodicLoop::Record(Histogram& histogram, std::int64_t duration_ns) noexcept {
  histogram[HistogramBin(static_cast<double>(duration_ns) * 1e-9, kBin_s, kBins)].fetch_add(
      1, std::memory_order_relaxed);
}

bool PeriodicLoop::WaitForDeadline(std::int64_t deadline_ns) {
  if (wakeup_ == nullptr) {
    const timespec wake = FromNanos(deadline_ns);
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
    }
    return true;
  }
  // Until the cycle's deadline: the handler at every post, and at the time it asked for.
  std::int64_t retry_ns = std::numeric_limits<std::int64_t>::max();
  while (!stop_.load(std::memory_order_relaxed)) {
    const std::int64_t until_ns = std::min(deadline_ns, retry_ns);
    const bool posted = wakeup_->WaitUntil(until_ns);
    if (!posted && until_ns == deadline_ns) return true;
    if (stop_.load(std::memory_order_relaxed)) break;  // Stop() posts
    retry_ns = std::numeric_limits<std::int64_t>::max();
    const std::int64_t now_ns = MonotonicNanos();
    if (now_ns >= deadline_ns) return true;  // the cycle first; it handles what is new as well
    const double next_s = on_wake_(static_cast<double>(now_ns) * 1e-9);
    wakes_.fetch_add(1, std::memory_order_relaxed);
    if (std::isfinite(next_s)) {
      retry_ns = std::max(now_ns + 1, static_cast<std::int64_t>(std::ceil(next_s * 1e9)));
    }
  }
  return false;
}

void PeriodicLoop::Run() {
  const std::int64_t period_ns = period_.count();
  std::int64_t deadline_ns = MonotonicNanos() + period_ns;
  while (!stop_.load(std::memory_order_relaxed)) {
    if (!WaitForDeadline(deadline_ns)) break;
    const std::int64_t start_ns = MonotonicNanos();
    cycle_(static_cast<double>(deadline_ns) * 1e-9);
    const std::int64_t end_ns = MonotonicNanos();

    const std::int64_t duration_ns = end_ns - start_ns;
    const std::int64_t lateness_ns = start_ns - deadline_ns;
    Record(cycle_histogram_, duration_ns);
    Record(lateness_histogram_, lateness_ns);
    if (duration_ns < cycle_min_ns_.load(std::memory_order_relaxed)) {
      cycle_min_ns_.store(duration_ns, std::memory_order_relaxed);
    }
    if (duration_ns > cycle_max_ns_.load(std::memory_order_relaxed)) {
      cycle_max_ns_.store(duration_ns, std::memory_order_relaxed);
    }
    if (lateness_ns > lateness_max_ns_.load(std::memory_order_relaxed)) {
      lateness_max_ns_.store(lateness_ns, std::memory_order_relaxed);
    }
    cycles_.fetch_add(1, std::memory_order_relaxed);

    deadline_ns += period_ns;
    if (end_ns > deadline_ns) {
      // Overrun: count it and skip the deadlines already missed rather than running a burst
      // of late cycles to catch up.
      overruns_.fetch_add(1, std::memory_order_relaxed);
      consecutive_overruns_.fetch_add(1, std::memory_order_relaxed);
      const std::int64_t missed = (end_ns - deadline_ns) / period_ns + 1;
      deadline_ns += missed * period_ns;
    } else {
      consecutive_overruns_.store(0, std::memory_order_relaxed);
    }
  }
}

LoopStatistics PeriodicLoop::Statistics() const {
  LoopStatistics statistics;
  statistics.cycles = cycles_.load();
  statistics.overruns = overruns_.load();
  statistics.consecutive_overruns = consecutive_overruns_.load();
  statistics.wakes = wakes_.load();
  if (statistics.cycles == 0) {
    return statistics;
  }
  statistics.cycle_min_s = static_cast<double>(cycle_min_ns_.load()) * 1e-9;
  statistics.cycle_max_s = static_cast<double>(cycle_max_ns_.load()) * 1e-9;
  statistics.start_lateness_max_s = static_cast<double>(lateness_max_ns_.load()) * 1e-9;
  statistics.cycle_median_s =
      HistogramQuantile(cycle_histogram_, kBin_s, statistics.cycle_max_s, 0.5);
  statistics.cycle_p99_s = HistogramQuantile(cycle_histogram_, kBin_s, statistics.cycle_max_s, 0.99);
  statistics.start_lateness_median_s =
      HistogramQuantile(lateness_histogram_, kBin_s, statistics.start_lateness_max_s, 0.5);
  statistics.start_lateness_p99_s =
      HistogramQuantile(lateness_histogram_, kBin_s, statistics.start_lateness_max_s, 0.99);
  return statistics;
}

}  // namespace teleop

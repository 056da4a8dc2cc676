#include "teleop/core/periodic_loop.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace teleop {
namespace {

using std::chrono::milliseconds;

// Waits until `done` holds, polling; fails the test after `limit` instead of hanging.
template <typename Done>
bool WaitFor(Done done, std::chrono::seconds limit = std::chrono::seconds{20}) {
  const auto give_up = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > give_up) {
      return false;
    }
    std::this_thread::yield();
  }
  return true;
}

TEST(PeriodicLoop, RunsOnAbsoluteDeadlinesOnePeriodApart) {
  constexpr int kCycles = 200;
  std::vector<double> deadlines_s;
  deadlines_s.reserve(kCycles + 10);
  std::atomic<int> count{0};
  PeriodicLoop* running = nullptr;
  // The overruns counted when the last recorded cycle starts: those of the cycles before it,
  // which are the ones that can have moved a recorded deadline.
  std::atomic<std::uint64_t> overruns_before_last{0};
  PeriodicLoop loop(milliseconds{1}, [&](double now_s) {
    if (count.load() < kCycles) {
      deadlines_s.push_back(now_s);  // reserved: no allocation
      if (count.load() == kCycles - 1) {
        overruns_before_last.store(running->Statistics().overruns);
      }
      count.fetch_add(1);
    }
  }, 0, false);
  running = &loop;
  loop.Start();
  ASSERT_TRUE(WaitFor([&] { return count.load() >= kCycles; }));
  loop.Stop();
  const LoopStatistics statistics = loop.Statistics();
  EXPECT_GE(statistics.cycles, static_cast<std::uint64_t>(kCycles));
  // Deadlines are a fixed grid: each one a whole number of periods after the first, and a
  // period after the previous unless that cycle overran: then two or more, once per overrun.
  std::uint64_t skips = 0;
  for (std::size_t i = 1; i < deadlines_s.size(); ++i) {
    const double periods = (deadlines_s[i] - deadlines_s[i - 1]) / 1e-3;
    EXPECT_NEAR(periods, std::round(periods), 1e-6) << i;
    EXPECT_GE(std::round(periods), 1.0) << i;
    if (std::round(periods) > 1.0) ++skips;
  }
  EXPECT_EQ(skips, overruns_before_last.load());
  // Quantiles of one histogram, bounded by the exact extremes.
  EXPECT_LE(statistics.cycle_min_s, statistics.cycle_median_s);
  EXPECT_LE(statistics.cycle_median_s, statistics.cycle_p99_s);
  EXPECT_LE(statistics.cycle_p99_s, statistics.cycle_max_s);
  EXPECT_LE(statistics.start_lateness_median_s, statistics.start_lateness_p99_s);
  EXPECT_LE(statistics.start_lateness_p99_s, statistics.start_lateness_max_s);
}

TEST(PeriodicLoop, CountsAnOverrunAndSkipsTheMissedDeadlines) {
  std::atomic<int> count{0};
  std::vector<double> deadlines_s;
  deadlines_s.reserve(64);
  PeriodicLoop loop(milliseconds{1}, [&](double now_s) {
    const int n = count.load();
    if (n < 40) {
      deadlines_s.push_back(now_s);
      if (n == 10) {
        // Far longer than the period: the loop must notice and not run a burst to catch up.
        std::this_thread::sleep_for(milliseconds{5});
      }
      count.fetch_add(1);
    }
  }, 0, false);
  loop.Start();
  ASSERT_TRUE(WaitFor([&] { return count.load() >= 40; }));
  loop.Stop();
  EXPECT_GE(loop.Statistics().overruns, 1u);
  EXPECT_GE(loop.Statistics().cycle_max_s, 0.005);
  const double gap_periods = (deadlines_s[11] - deadlines_s[10]) / 1e-3;
  EXPECT_GE(std::round(gap_periods), 5.0);
}

TEST(PeriodicLoop, StopIsIdempotentAndStartReportsWhatItGot) {
  PeriodicLoop loop(milliseconds{1}, [](double) {}, 0, false);
  const LoopSetup setup = loop.Start();
  EXPECT_FALSE(setup.realtime_priority);  // priority 0 asks for nothing
  EXPECT_FALSE(setup.memory_locked);
  loop.Stop();
  loop.Stop();
}

}  // namespace
}  // namespace teleop

namespace teleop {
namespace {

TEST(PeriodicLoopWake, APostRunsTheHandlerBetweenCyclesAndAtTheTimeItAsks) {
  // Given a loop with a 10 s period (no cycle within the test after the first deadline is
  // far away) and a wake handler that asks to run once more 2 ms after its first call.
  Wakeup wakeup;
  std::atomic<int> cycles{0};
  std::atomic<int> wakes{0};
  std::atomic<double> first_wake_s{0.0};
  std::atomic<double> second_wake_s{0.0};
  PeriodicLoop loop(std::chrono::seconds{10}, [&](double) { cycles.fetch_add(1); }, 0, false);
  loop.SetWakeHandler(wakeup, [&](double now_s) {
    const int n = wakes.fetch_add(1) + 1;
    if (n == 1) {
      first_wake_s.store(now_s);
      return now_s + 0.002;
    }
    second_wake_s.store(now_s);
    return std::numeric_limits<double>::infinity();
  });
  loop.Start();
  // When another thread posts.
  wakeup.Post();
  // Then the handler ran on the loop's thread before any cycle, and once more at (not
  // before) the time it asked for; nothing else wakes it.
  ASSERT_TRUE(WaitFor([&] { return wakes.load() >= 2; }));
  EXPECT_EQ(cycles.load(), 0);
  EXPECT_GE(second_wake_s.load() - first_wake_s.load(), 0.002 - 1e-6);
  wakeup.Post();
  ASSERT_TRUE(WaitFor([&] { return wakes.load() >= 3; }));
  loop.Stop();
  EXPECT_EQ(loop.Statistics().wakes, 3U);
  EXPECT_EQ(loop.Statistics().cycles, 0U);
}

TEST(Wakeup, KeepsAPostForTheNextWaitAndTimesOutWithoutOne) {
  // Given a post with nobody waiting, twice.
  Wakeup wakeup;
  wakeup.Post();
  wakeup.Post();
  const auto now_ns = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
  // Then the next wait returns at once as posted, and the one after times out: the two posts
  // were one wake-up.
  EXPECT_TRUE(wakeup.WaitUntil(now_ns() + 5'000'000'000));
  EXPECT_FALSE(wakeup.WaitUntil(now_ns() + 1'000'000));
}

}  // namespace
}  // namespace teleop

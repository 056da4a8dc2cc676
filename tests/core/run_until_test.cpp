// How a run ends on SIGINT / SIGTERM: WaitForEndOfRun and TerminationSignalWatch. The signals
// are sent to the whole process (kill), as a terminal or systemd sends them; every thread of
// this test binary has them blocked while a test sends one, so none dies of it.

#include "teleop/core/run_until.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

namespace teleop {
namespace {

bool Blocked(int signal) {
  sigset_t mask;
  sigemptyset(&mask);
  pthread_sigmask(SIG_BLOCK, nullptr, &mask);
  return sigismember(&mask, signal) == 1;
}

// Restores the calling thread's signal mask at the end of a test that blocks for good.
class SavedMask {
 public:
  SavedMask() { pthread_sigmask(SIG_BLOCK, nullptr, &mask_); }
  ~SavedMask() { pthread_sigmask(SIG_SETMASK, &mask_, nullptr); }
  SavedMask(const SavedMask&) = delete;
  SavedMask& operator=(const SavedMask&) = delete;

 private:
  sigset_t mask_{};
};

// Polls `flag` for at most 10 s (a bound against a hang, not a speed assertion).
bool Becomes(const std::atomic<bool>& flag) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds{10};
  while (!flag.load()) {
    if (std::chrono::steady_clock::now() > give_up) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds{1});
  }
  return true;
}

TEST(WaitForEndOfRun, EndsAfterTheDurationWithoutASignal) {
  const SavedMask saved;
  BlockTerminationSignals();
  EXPECT_TRUE(Blocked(SIGINT));
  EXPECT_TRUE(Blocked(SIGTERM));
  EXPECT_FALSE(WaitForEndOfRun(0.02));
  EXPECT_FALSE(WaitForEndOfRun(0.0));
  EXPECT_FALSE(WaitForEndOfRun(-1.0));
}

TEST(WaitForEndOfRun, ASignalEndsItEarly) {
  const SavedMask saved;
  BlockTerminationSignals();
  ASSERT_EQ(::kill(::getpid(), SIGINT), 0);  // pending until the wait takes it
  EXPECT_TRUE(WaitForEndOfRun(30.0));
  ASSERT_EQ(::kill(::getpid(), SIGTERM), 0);
  EXPECT_TRUE(WaitForEndOfRun(std::numeric_limits<double>::infinity()));
}

TEST(TerminationSignalWatch, SetsItsFlagOnSigtermAndSigint) {
  for (const int signal : {SIGTERM, SIGINT}) {
    const TerminationSignalWatch watch;
    EXPECT_FALSE(watch.stop_requested().load());
    ASSERT_EQ(::kill(::getpid(), signal), 0);
    EXPECT_TRUE(Becomes(watch.stop_requested())) << "signal " << signal;
  }
}

TEST(TerminationSignalWatch, EndsWithoutASignalAndGivesTheMaskBack) {
  ASSERT_FALSE(Blocked(SIGTERM));
  {
    const TerminationSignalWatch watch;
    EXPECT_TRUE(Blocked(SIGTERM));
    EXPECT_TRUE(Blocked(SIGINT));
    EXPECT_FALSE(watch.stop_requested().load());
  }  // the destructor wakes its thread and joins it: no signal needed
  EXPECT_FALSE(Blocked(SIGTERM));
  EXPECT_FALSE(Blocked(SIGINT));
  // Its own wake-up is not left pending for the process.
  sigset_t pending;
  sigemptyset(&pending);
  sigpending(&pending);
  EXPECT_NE(sigismember(&pending, SIGTERM), 1);
}

}  // namespace
}  // namespace teleop

#include "teleop/core/run_until.hpp"

#include <pthread.h>
#include <signal.h>
#include <time.h>

#include <cerrno>
#include <cmath>

namespace teleop {
namespace {

sigset_t TerminationSignals() noexcept {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  return signals;
}

double MonotonicSeconds() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace

void BlockTerminationSignals() noexcept {
  const sigset_t signals = TerminationSignals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
}

bool WaitForEndOfRun(double duration_s) noexcept {
  const sigset_t signals = TerminationSignals();
  if (std::isinf(duration_s) && duration_s > 0.0) {
    // No end but a signal: a service's run (converting infinity to a timespec would be UB).
    for (;;) {
      if (sigwaitinfo(&signals, nullptr) > 0) return true;
      if (errno != EINTR) return false;
    }
  }
  const double end_s = MonotonicSeconds() + duration_s;
  for (;;) {
    const double left_s = end_s - MonotonicSeconds();
    if (!(left_s > 0.0)) return false;
    timespec timeout{};
    timeout.tv_sec = static_cast<time_t>(std::floor(left_s));
    timeout.tv_nsec = static_cast<long>((left_s - std::floor(left_s)) * 1e9);
    if (sigtimedwait(&signals, nullptr, &timeout) > 0) return true;
    if (errno != EINTR && errno != EAGAIN) return false;
  }
}

TerminationSignalWatch::TerminationSignalWatch() {
  const sigset_t signals = TerminationSignals();
  pthread_sigmask(SIG_BLOCK, &signals, &old_mask_);
  waiter_ = std::thread([this, signals] {
    for (;;) {
      const int signal = sigwaitinfo(&signals, nullptr);
      if (ending_.load()) return;  // the destructor's wake-up, not the operator's
      if (signal > 0) {
        signalled_.store(true);
      } else if (errno != EINTR) {
        return;
      }
    }
  });
}

TerminationSignalWatch::~TerminationSignalWatch() {
  ending_.store(true);
  // Directed at the waiter, which has the signal blocked: it stays pending for that thread
  // alone and ends its sigwaitinfo.
  pthread_kill(waiter_.native_handle(), SIGTERM);
  waiter_.join();
  pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
}

}  // namespace teleop

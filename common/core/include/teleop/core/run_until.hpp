#pragma once
/// @file
/// How the project's executables end a run: after its duration, or earlier on SIGINT /
/// SIGTERM, always through the same orderly shutdown (stop the loop, park, flush the log, print
/// the summary). The signals are blocked and received synchronously (sigwait), so no signal
/// handler and no global flag is involved.

#include <signal.h>

#include <atomic>
#include <thread>

namespace teleop {

/// Blocks SIGINT and SIGTERM in the calling thread and in every thread it starts afterwards,
/// so that WaitForEndOfRun() or a TerminationSignalWatch receives them. Call first in main(),
/// before any thread starts.
void BlockTerminationSignals() noexcept;

/// Waits until `duration_s` has passed on CLOCK_MONOTONIC or SIGINT / SIGTERM arrives.
/// `duration_s` = +infinity waits for a signal only. Returns true when a signal ended the wait.
/// Not real-time: for the main thread.
bool WaitForEndOfRun(double duration_s) noexcept;

/// For a run that ends by itself or on SIGINT / SIGTERM: blocks both in the calling thread (so
/// in every thread it starts afterwards: construct it before any), and a thread of its own
/// waits for them and sets stop_requested(). The destructor ends that thread and restores the
/// calling thread's signal mask (a signal still pending then acts as it would have).
class TerminationSignalWatch {
 public:
  TerminationSignalWatch();
  ~TerminationSignalWatch();
  TerminationSignalWatch(const TerminationSignalWatch&) = delete;
  TerminationSignalWatch& operator=(const TerminationSignalWatch&) = delete;

  /// True once SIGINT or SIGTERM arrived; safe from any thread.
  [[nodiscard]] const std::atomic<bool>& stop_requested() const noexcept { return signalled_; }

 private:
  sigset_t old_mask_{};
  std::atomic<bool> signalled_{false};
  std::atomic<bool> ending_{false};
  std::thread waiter_;
};

}  // namespace teleop

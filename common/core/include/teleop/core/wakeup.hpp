#pragma once
/// @file
/// A wake-up signal between threads: any thread (a DDS callback, another loop) posts; one
/// thread waits for a post or an absolute CLOCK_MONOTONIC deadline, whichever comes first.
/// Posts that arrive while nobody waits are kept (coalesced) for the next wait.
///
/// Real-time safety: Post() never blocks or allocates and is async-signal-safe (sem_post);
/// WaitUntil() blocks only until its deadline.

#include <semaphore.h>

#include <cstdint>

namespace teleop {

class Wakeup {
 public:
  Wakeup() noexcept;
  ~Wakeup();
  Wakeup(const Wakeup&) = delete;
  Wakeup& operator=(const Wakeup&) = delete;

  /// Wakes the waiting thread, or the next wait. Real-time safe, from any thread.
  void Post() noexcept;
  /// Waits until a post or `deadline_ns` (CLOCK_MONOTONIC, ns). Returns true when posted
  /// (every pending post is consumed), false when the deadline passed. One waiter only.
  bool WaitUntil(std::int64_t deadline_ns) noexcept;

 private:
  sem_t semaphore_;
};

}  // namespace teleop

#include "teleop/core/wakeup.hpp"

#include <time.h>

#include <cerrno>

#include "teleop/core/demand.hpp"

namespace teleop {

Wakeup::Wakeup() noexcept {
  TELEOP_DEMAND(::sem_init(&semaphore_, 0, 0) == 0, "Wakeup: sem_init failed");
}

Wakeup::~Wakeup() { ::sem_destroy(&semaphore_); }

void Wakeup::Post() noexcept {
  // A semaphore at its maximum count is posted already: EOVERFLOW loses nothing.
  (void)::sem_post(&semaphore_);
}

bool Wakeup::WaitUntil(std::int64_t deadline_ns) noexcept {
  timespec deadline{};
  deadline.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  deadline.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  int result = 0;
  while ((result = ::sem_clockwait(&semaphore_, CLOCK_MONOTONIC, &deadline)) != 0 &&
         errno == EINTR) {
  }
  if (result != 0) return false;  // ETIMEDOUT
  // Several posts since the last wait are one wake-up.
  while (::sem_trywait(&semaphore_) == 0) {
  }
  return true;
}

}  // namespace teleop

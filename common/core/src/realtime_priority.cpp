#include "teleop/core/realtime_priority.hpp"

#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace teleop {

std::string SetFifoPriority(pthread_t thread, int priority) {
  if (priority <= 0) return {};
  sched_param parameters{};
  parameters.sched_priority = priority;
  const int error = ::pthread_setschedparam(thread, SCHED_FIFO, &parameters);
  if (error == 0) return {};
  return std::strerror(error);
}

std::string LockProcessMemory() {
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return {};
  return std::strerror(errno);
}

ScopedFifoPriority::ScopedFifoPriority(int priority) {
  if (priority <= 0) return;
  const bool saved = ::pthread_getschedparam(::pthread_self(), &saved_policy_, &saved_param_) == 0;
  refusal_ = SetFifoPriority(::pthread_self(), priority);
  restore_ = saved && refusal_.empty();
}

ScopedFifoPriority::~ScopedFifoPriority() {
  if (restore_) ::pthread_setschedparam(::pthread_self(), saved_policy_, &saved_param_);
}

}  // namespace teleop

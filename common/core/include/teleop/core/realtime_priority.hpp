#pragma once
/// @file
/// SCHED_FIFO for one thread and locked memory for the process (STYLE.md point 7): the one
/// place the project asks the scheduler for real-time priority and the kernel to lock memory.
/// Where either is refused (no CAP_SYS_NICE or RLIMIT_RTPRIO, no CAP_IPC_LOCK or a small
/// RLIMIT_MEMLOCK) the process runs without it and the caller gets the reason to log as a
/// warning.

#include <pthread.h>
#include <sched.h>

#include <string>

namespace teleop {

/// Asks SCHED_FIFO `priority` for `thread`. Returns an empty string when granted or when
/// `priority` <= 0 (leave the scheduler alone), else why it was refused, in the system's words
/// (strerror: "Operation not permitted"; a priority above 99 is refused as "Invalid
/// argument"), for the caller's warning. Not real-time: for setup.
[[nodiscard]] std::string SetFifoPriority(pthread_t thread, int priority);

/// Locks every page the process has mapped and will map (mlockall(MCL_CURRENT | MCL_FUTURE)),
/// so that no page fault stalls a real-time cycle. Returns an empty string when locked, else
/// why not, in the system's words (strerror), for the caller's warning. The lock holds for the
/// whole process until it exits. Not real-time: for setup.
[[nodiscard]] std::string LockProcessMemory();

/// SCHED_FIFO `priority` for the calling thread for the object's lifetime; the destructor
/// restores the thread's scheduling as it was. Threads the calling thread starts meanwhile
/// inherit the priority (PTHREAD_INHERIT_SCHED, std::thread's default): that is how a library
/// without thread settings of its own gets its threads a priority.
class ScopedFifoPriority {
 public:
  /// `priority` <= 0: nothing changes.
  explicit ScopedFifoPriority(int priority);
  ~ScopedFifoPriority();
  ScopedFifoPriority(const ScopedFifoPriority&) = delete;
  ScopedFifoPriority& operator=(const ScopedFifoPriority&) = delete;

  /// Empty when granted or not asked for; else why not (as SetFifoPriority says it).
  [[nodiscard]] const std::string& refusal() const noexcept { return refusal_; }

 private:
  bool restore_ = false;
  int saved_policy_ = SCHED_OTHER;
  sched_param saved_param_{};
  std::string refusal_;
};

}  // namespace teleop

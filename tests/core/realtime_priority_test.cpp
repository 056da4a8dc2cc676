// SetFifoPriority and ScopedFifoPriority: what they ask of the scheduler, what they say when
// it refuses, and that the scoped priority is given back. Whether this host grants SCHED_FIFO
// at all is probed first; each test checks the branch the host takes.

#include "teleop/core/realtime_priority.hpp"

#include <pthread.h>
#include <sched.h>

#include <future>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace teleop {
namespace {

int PolicyOf(pthread_t thread) {
  int policy = -1;
  sched_param parameters{};
  EXPECT_EQ(::pthread_getschedparam(thread, &policy, &parameters), 0);
  return policy;
}

// Runs `body` on a new thread (so that a granted priority never outlives the test) and
// returns what it returned.
template <typename Body>
auto OnOwnThread(Body body) {
  auto task = std::packaged_task<decltype(body())()>{body};
  auto result = task.get_future();
  std::thread thread{std::move(task)};
  thread.join();
  return result.get();
}

TEST(SetFifoPriority, ZeroLeavesTheSchedulerAlone) {
  const int before = PolicyOf(::pthread_self());
  EXPECT_EQ(SetFifoPriority(::pthread_self(), 0), "");
  EXPECT_EQ(SetFifoPriority(::pthread_self(), -5), "");
  EXPECT_EQ(PolicyOf(::pthread_self()), before);
}

TEST(SetFifoPriority, APriorityAbove99IsRefusedWithTheSystemsReason) {
  const auto [refusal, policy] = OnOwnThread([] {
    const std::string why = SetFifoPriority(::pthread_self(), 100);
    return std::pair{why, PolicyOf(::pthread_self())};
  });
  EXPECT_EQ(refusal, "Invalid argument");
  EXPECT_EQ(policy, SCHED_OTHER);
}

TEST(SetFifoPriority, GrantedOrRefusedAsTheHostAllows) {
  const auto [refusal, policy] = OnOwnThread([] {
    const std::string why = SetFifoPriority(::pthread_self(), 1);
    return std::pair{why, PolicyOf(::pthread_self())};
  });
  if (refusal.empty()) {
    EXPECT_EQ(policy, SCHED_FIFO);
  } else {
    EXPECT_EQ(refusal, "Operation not permitted");
    EXPECT_EQ(policy, SCHED_OTHER);
  }
}

TEST(ScopedFifoPriority, StartedThreadsInheritItAndTheThreadGetsItsSchedulingBack) {
  struct Seen {
    std::string refusal;
    int inside = -1;
    int child = -1;
    int after = -1;
  };
  const Seen seen = OnOwnThread([] {
    Seen s;
    {
      const ScopedFifoPriority priority{1};
      s.refusal = priority.refusal();
      s.inside = PolicyOf(::pthread_self());
      std::thread child{[&s] { s.child = PolicyOf(::pthread_self()); }};
      child.join();
    }
    s.after = PolicyOf(::pthread_self());
    return s;
  });
  EXPECT_EQ(seen.after, SCHED_OTHER);
  if (seen.refusal.empty()) {
    EXPECT_EQ(seen.inside, SCHED_FIFO);
    EXPECT_EQ(seen.child, SCHED_FIFO);
  } else {
    EXPECT_EQ(seen.inside, SCHED_OTHER);
    EXPECT_EQ(seen.child, SCHED_OTHER);
  }
}

TEST(ScopedFifoPriority, ZeroChangesNothingAndSaysNothing) {
  const int before = PolicyOf(::pthread_self());
  {
    const ScopedFifoPriority priority{0};
    EXPECT_EQ(priority.refusal(), "");
    EXPECT_EQ(PolicyOf(::pthread_self()), before);
  }
  EXPECT_EQ(PolicyOf(::pthread_self()), before);
}

}  // namespace
}  // namespace teleop

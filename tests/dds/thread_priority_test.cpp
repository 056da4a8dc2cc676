// The participant's own threads (receive, events) run at ParticipantOptions::thread_priority
// under SCHED_FIFO, and the creating thread gets its own scheduling back. Read from
// /proc/self/task/*/stat, as `ps -L -o rtprio,policy` would.

#include <sched.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "dds_domain.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::dds {
namespace {

struct ThreadScheduling {
  int rt_priority = 0;
  int policy = 0;
};

// Fields 40 (rt_priority) and 41 (policy) of a task's stat line, counted after the comm.
ThreadScheduling SchedulingOf(const std::filesystem::path& stat) {
  std::ifstream in{stat};
  std::string line;
  std::getline(in, line);
  std::istringstream fields{line.substr(line.rfind(')') + 2)};  // field 3 on
  std::string field;
  ThreadScheduling scheduling;
  for (int index = 3; fields >> field; ++index) {
    if (index == 40) scheduling.rt_priority = std::stoi(field);
    if (index == 41) scheduling.policy = std::stoi(field);
  }
  return scheduling;
}

std::set<std::string> Threads() {
  std::set<std::string> tids;
  for (const auto& entry : std::filesystem::directory_iterator{"/proc/self/task"}) {
    tids.insert(entry.path().filename().string());
  }
  return tids;
}

bool MayUseFifo() {
  sched_param param{};
  param.sched_priority = 1;
  if (::sched_setscheduler(0, SCHED_FIFO, &param) != 0) return false;
  param.sched_priority = 0;
  ::sched_setscheduler(0, SCHED_OTHER, &param);
  return true;
}

TEST(ParticipantThreads, RunAtTheGivenFifoPriorityAndTheCreatorGetsItsOwnBack) {
  const test::DdsDomain domain;
  if (!MayUseFifo()) GTEST_SKIP() << "this process may not use SCHED_FIFO";
  const std::set<std::string> before = Threads();
  ParticipantOptions options;
  options.domain_id = domain.Id();
  options.name = "thread-priority-test";
  options.thread_priority = 37;
  const Participant participant{options};
  int fifo_threads = 0;
  for (const std::string& tid : Threads()) {
    if (before.contains(tid)) continue;
    const ThreadScheduling scheduling =
        SchedulingOf(std::filesystem::path{"/proc/self/task"} / tid / "stat");
    EXPECT_EQ(scheduling.policy, SCHED_FIFO) << "thread " << tid;
    EXPECT_EQ(scheduling.rt_priority, 37) << "thread " << tid;
    ++fifo_threads;
  }
  EXPECT_GE(fifo_threads, 2);  // at least a receive thread and the event thread
  EXPECT_EQ(::sched_getscheduler(0), SCHED_OTHER);
}

TEST(ParticipantThreads, NoPriorityLeavesThemAsTheCreator) {
  const test::DdsDomain domain;
  const std::set<std::string> before = Threads();
  ParticipantOptions options;
  options.domain_id = domain.Id();
  options.name = "thread-priority-test";
  const Participant participant{options};
  for (const std::string& tid : Threads()) {
    if (before.contains(tid)) continue;
    EXPECT_EQ(SchedulingOf(std::filesystem::path{"/proc/self/task"} / tid / "stat").policy,
              SCHED_OTHER)
        << "thread " << tid;
  }
  options.thread_priority = 100;
  EXPECT_THROW(Participant{options}, SetupError);
}

}  // namespace
}  // namespace teleop::dds

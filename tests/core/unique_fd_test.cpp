// UniqueFd closes what it owns exactly once, and moves ownership.

#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cerrno>
#include <utility>

#include "teleop/core/unique_fd.hpp"

namespace teleop {
namespace {

bool IsOpen(int fd) { return ::fcntl(fd, F_GETFD) != -1 || errno != EBADF; }

TEST(UniqueFd, ClosesItsDescriptorWhenDestroyedOrReset) {
  std::array<int, 2> ends{};
  ASSERT_EQ(::pipe(ends.data()), 0);
  {
    const UniqueFd read_end{ends[0]};
    EXPECT_TRUE(read_end.valid());
    EXPECT_EQ(read_end.get(), ends[0]);
  }
  EXPECT_FALSE(IsOpen(ends[0]));
  UniqueFd write_end{ends[1]};
  write_end.Reset();
  EXPECT_FALSE(write_end.valid());
  EXPECT_FALSE(IsOpen(ends[1]));
}

TEST(UniqueFd, MovingHandsOverOwnershipAndReleaseGivesItUp) {
  std::array<int, 2> ends{};
  ASSERT_EQ(::pipe(ends.data()), 0);
  UniqueFd a{ends[0]};
  UniqueFd b{std::move(a)};
  EXPECT_FALSE(a.valid());  // NOLINT(bugprone-use-after-move): the moved-from state is defined
  EXPECT_EQ(b.get(), ends[0]);
  UniqueFd c{ends[1]};
  c = std::move(b);  // c's own descriptor closes, and it takes b's
  EXPECT_FALSE(IsOpen(ends[1]));
  EXPECT_TRUE(IsOpen(ends[0]));
  const int released = c.Release();
  EXPECT_FALSE(c.valid());
  EXPECT_TRUE(IsOpen(released));
  ::close(released);
}

TEST(UniqueFd, CloseReportsOnceAndLeavesNothingToCloseAgain) {
  std::array<int, 2> ends{};
  ASSERT_EQ(::pipe2(ends.data(), O_CLOEXEC), 0);
  UniqueFd read_end{ends[0]};
  EXPECT_EQ(read_end.Close(), 0);
  EXPECT_FALSE(read_end.valid());
  EXPECT_FALSE(IsOpen(ends[0]));
  EXPECT_EQ(read_end.Close(), 0);  // nothing held: nothing closed, nothing reported
  // A number that is not open (closed behind the owner's back) is reported, not retried.
  ASSERT_EQ(::close(ends[1]), 0);
  UniqueFd stale{ends[1]};
  EXPECT_EQ(stale.Close(), EBADF);
  EXPECT_FALSE(stale.valid());
}

}  // namespace
}  // namespace teleop

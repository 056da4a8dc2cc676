// The DDS domain allocator: reservations never share an id, in one process or across a child
// (a shell test's helper, dds_domains.sh, in a child process), a reservation lasts while a
// child holds its descriptor, and the pool's end is a clear error.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dds_domain.hpp"
#include "scratch_dir.hpp"
#include "subprocess.hpp"

namespace teleop::test {
namespace {

using std::chrono::seconds;

class DdsDomainTest : public ::testing::Test {
 protected:
  // A pool of `ids` with lock files of this test's own.
  [[nodiscard]] DdsDomainPool Pool(std::vector<std::uint32_t> ids) const {
    return {scratch_.Path(), std::move(ids)};
  }

  // Reserves a domain with dds_domains.sh in a child shell from the same lock folder and
  // `pool` (ids, space-separated); the child's exit code and what it printed (its id, or why
  // it has none).
  std::pair<int, std::string> ReserveInShell(const std::string& pool) const {
    Subprocess shell{{"bash", "-c",
                      "source \"$0\" && TELEOP_TEST_DOMAIN_DIR=$1 TELEOP_TEST_DOMAIN_POOL=$2 "
                      "teleop_reserve_dds_domain id && echo \"$id\"",
                      TELEOP_DDS_DOMAINS_SH, scratch_.Path().string(), pool}};
    const int code = shell.Wait(seconds{20}).value_or(-1);
    std::string out = shell.Out() + shell.Err();
    out.erase(std::remove(out.begin(), out.end(), '\n'), out.end());
    return {code, out};
  }

  ScratchDir scratch_{"dds_domain_test"};
};

TEST_F(DdsDomainTest, TwoReservationsInOneProcessGetDifferentIds) {
  const DdsDomainPool pool = Pool({7, 8, 9});
  const DdsDomain first{pool};
  const DdsDomain second{pool};
  EXPECT_NE(first.Id(), second.Id());
  for (const DdsDomain* domain : {&first, &second}) {
    EXPECT_NE(std::find(pool.ids.begin(), pool.ids.end(), domain->Id()), pool.ids.end());
  }
}

TEST_F(DdsDomainTest, TheDefaultPoolGivesDifferentIdsToo) {
  const DdsDomain first;
  const DdsDomain second;
  EXPECT_NE(first.Id(), second.Id());
  EXPECT_EQ(first.Arg(), std::to_string(first.Id()));
}

TEST_F(DdsDomainTest, AChildShellGetsAnotherId) {
  const DdsDomain mine{Pool({11, 12})};
  const auto [code, out] = ReserveInShell("11 12");
  ASSERT_EQ(code, 0) << out;
  EXPECT_NE(out, mine.Arg());
  EXPECT_TRUE(out == "11" || out == "12") << out;
}

TEST_F(DdsDomainTest, AReleasedIdIsFreeAgain) {
  const DdsDomainPool pool = Pool({21});
  std::uint32_t id = 0;
  {
    const DdsDomain first{pool};
    id = first.Id();
  }
  const DdsDomain again{pool};
  EXPECT_EQ(again.Id(), id);
}

TEST_F(DdsDomainTest, TheReservationLastsWhileAChildHoldsItsDescriptor) {
  const DdsDomainPool pool = Pool({31});
  auto reservation = std::make_unique<DdsDomain>(pool);
  Subprocess child{{"sleep", "60"}};
  reservation.reset();
  EXPECT_THROW(DdsDomain{pool}, std::runtime_error);
  child.Kill();
  EXPECT_NO_THROW(DdsDomain{pool});
}

TEST_F(DdsDomainTest, ThePoolsEndIsAClearError) {
  const DdsDomainPool pool = Pool({41, 43});
  const DdsDomain first{pool};
  const DdsDomain second{pool};
  try {
    const DdsDomain third{pool};
    FAIL() << "a third reservation from two ids got " << third.Id();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string{error.what()}.find("no free DDS domain"), std::string::npos)
        << error.what();
    EXPECT_NE(std::string{error.what()}.find(scratch_.Path().string()), std::string::npos)
        << error.what();
  }
  const auto [code, out] = ReserveInShell("41 43");
  EXPECT_NE(code, 0);
  EXPECT_NE(out.find("no free DDS domain"), std::string::npos) << out;
}

TEST_F(DdsDomainTest, ThePoolLeavesOutTheDeployedIdsAndEqualsTheShellHelpers) {
  const DdsDomainPool pool = DefaultDdsDomainPool();
  ASSERT_FALSE(pool.ids.empty());
  for (const std::uint32_t id : pool.ids) {
    EXPECT_GE(id, 1U);
    EXPECT_LE(id, 232U);
    EXPECT_NE(id, 42U);
    EXPECT_NE(id, 184U);
  }
  Subprocess shell{{"bash", "-c", "source \"$0\" && teleop_dds_domain_pool", TELEOP_DDS_DOMAINS_SH}};
  ASSERT_EQ(shell.Wait(seconds{20}), 0) << shell.Err();
  std::istringstream words{shell.Out()};
  std::vector<std::uint32_t> shell_ids;
  for (std::uint32_t id = 0; words >> id;) shell_ids.push_back(id);
  EXPECT_EQ(shell_ids, pool.ids);
}

}  // namespace
}  // namespace teleop::test

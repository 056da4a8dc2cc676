// A restart never overwrites the previous run's files or folder.
#include "scratch_dir.hpp"
#include "teleop/core/fresh_path.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>

namespace teleop {
namespace {

namespace fs = std::filesystem;

class FreshPathTest : public ::testing::Test {
 protected:
  test::ScratchDir scratch_{"teleop_fresh"};
  const fs::path dir_ = scratch_.Path();
  // 2026-12-18 17:16:50 UTC.
  std::chrono::system_clock::time_point now_ =
      std::chrono::system_clock::from_time_t(1797614210);
  void Touch(const fs::path& path) { std::ofstream(path) << "x"; }
};

TEST_F(FreshPathTest, ANewNameIsKept) {
  EXPECT_EQ(FreshPath(dir_ / "drive.csv", now_), dir_ / "drive.csv");
}

TEST_F(FreshPathTest, AnExistingFileGetsTheTimeBeforeItsExtension) {
  Touch(dir_ / "drive.csv");
  EXPECT_EQ(FreshPath(dir_ / "drive.csv", now_), dir_ / "drive-20261218T171650Z.csv");
}

TEST_F(FreshPathTest, ASecondRestartInTheSameSecondCountsOn) {
  Touch(dir_ / "drive.csv");
  Touch(dir_ / "drive-20261218T171650Z.csv");
  Touch(dir_ / "drive-20261218T171650Z-2.csv");
  EXPECT_EQ(FreshPath(dir_ / "drive.csv", now_), dir_ / "drive-20261218T171650Z-3.csv");
}

TEST_F(FreshPathTest, AnExistingFolderGetsTheTimeAtTheEndOfItsName) {
  fs::create_directories(dir_ / "run.1");
  EXPECT_EQ(FreshPath(dir_ / "run.1", now_), dir_ / "run.1-20261218T171650Z");
  EXPECT_EQ(FreshPath(dir_ / "run.1/", now_), dir_ / "run.1-20261218T171650Z");
}

TEST_F(FreshPathTest, ADanglingSymlinkCountsAsTaken) {
  fs::create_symlink(dir_ / "nowhere", dir_ / "link.log");
  EXPECT_EQ(FreshPath(dir_ / "link.log", now_), dir_ / "link-20261218T171650Z.log");
}

TEST_F(FreshPathTest, ADeviceIsWrittenAsItIs) {
  EXPECT_EQ(FreshPath("/dev/null", now_), fs::path{"/dev/null"});
  EXPECT_EQ(FreshPath("/dev/full", now_), fs::path{"/dev/full"});
}

}  // namespace
}  // namespace teleop

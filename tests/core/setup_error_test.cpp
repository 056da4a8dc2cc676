// The one base of setup errors: its message styles, main()'s report and exit status, and the
// output folder every `--out` makes before the work starts.
#include "teleop/core/setup_error.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "scratch_dir.hpp"
#include "teleop/core/config_reader.hpp"
#include "teleop/core/fresh_path.hpp"
#include "teleop/core/output_file.hpp"

namespace teleop {
namespace {

namespace fs = std::filesystem;

// What `make` throws as a SetupError ("(no error)" when it throws nothing).
template <class F>
std::string SetupErrorOf(F make) {
  try {
    make();
  } catch (const SetupError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(SetupErrorTest, APathLeadsItsMessage) {
  EXPECT_STREQ(SetupError(fs::path{"/dev/ttyX"}, "no such device").what(),
               "/dev/ttyX: no such device");
  EXPECT_STREQ(SetupError("--duration must be in (0, 3600] s").what(),
               "--duration must be in (0, 3600] s");
}

TEST(SetupErrorTest, AConfigurationErrorIsOneWithFileLineAndKey) {
  const std::string what = SetupErrorOf([] {
    ConfigMap map = ConfigMap::LoadString("loop:\n  rate_hz: -5\n", "slave.yaml");
    ConfigMap loop = map.Map("loop");
    (void)loop.Number("rate_hz", NumberRange::Positive());
  });
  EXPECT_EQ(what.rfind("slave.yaml:2: loop.rate_hz: ", 0), 0U) << what;
}

TEST(SetupErrorTest, AnOutputThatCannotBeCreatedIsOne) {
  const test::ScratchDir dir{"teleop-setup-error"};
  const std::string what =
      SetupErrorOf([&] { OutputFile file(dir / "missing/log.csv", "--log"); });
  EXPECT_EQ(what, "cannot create " + (dir / "missing/log.csv").string() +
                      " (--log): No such file or directory");
}

TEST(SetupErrorTest, MainReportsItOnOneLineAndExitsTwo) {
  ::testing::internal::CaptureStderr();
  const int status = ReportSetupError("teleop-x", SetupError("--station must have 1 to 32 characters"));
  EXPECT_EQ(::testing::internal::GetCapturedStderr(),
            "teleop-x: error: --station must have 1 to 32 characters\n");
  EXPECT_EQ(status, 2);
  EXPECT_EQ(kExitSetupError, 2);
}

TEST(SetupErrorTest, AnOutputFolderIsMadeWithItsParents) {
  const test::ScratchDir dir{"teleop-setup-error"};
  EXPECT_EQ(SetupErrorOf([&] { CreateOutputFolder(dir / "a/b/run", "run folder", "--out"); }),
            "(no error)");
  EXPECT_TRUE(fs::is_directory(dir / "a/b/run"));
  // A folder that is there already is used as it is.
  EXPECT_EQ(SetupErrorOf([&] { CreateOutputFolder(dir / "a/b/run", "run folder", "--out"); }),
            "(no error)");
}

TEST(SetupErrorTest, AnOutputFolderInTheWayOfAFileIsOne) {
  const test::ScratchDir dir{"teleop-setup-error"};
  std::ofstream(dir / "file") << "x";
  const std::string on_file =
      SetupErrorOf([&] { CreateOutputFolder(dir / "file", "run folder", "--out"); });
  EXPECT_EQ(on_file.rfind("cannot create the run folder " + (dir / "file").string() + " (--out): ", 0),
            0U)
      << on_file;
  const std::string under_file =
      SetupErrorOf([&] { CreateOutputFolder(dir / "file/run", "output folder", "--out"); });
  EXPECT_EQ(under_file.rfind(
                "cannot create the output folder " + (dir / "file/run").string() + " (--out): ", 0),
            0U)
      << under_file;
}

}  // namespace
}  // namespace teleop

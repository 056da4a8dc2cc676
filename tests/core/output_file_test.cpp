// Every output reports its failures with its path: on create, on write and on close.
#include "scratch_dir.hpp"
#include "teleop/core/output_file.hpp"
#include "teleop/core/setup_error.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace teleop {
namespace {

namespace fs = std::filesystem;

class OutputFileTest : public ::testing::Test {
 protected:
  test::ScratchDir scratch_{"teleop_output"};
  const fs::path dir_ = scratch_.Path();
  static std::string Read(const fs::path& path) {
    std::ifstream file(path);
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
  }
};

TEST_F(OutputFileTest, WritesTheStreamAndTheRowsInOrder) {
  OutputFile file(dir_ / "log.csv", "--log");
  file.stream() << "t_s,x\n";
  EXPECT_TRUE(file.WriteRow("0.5,1\n"));
  file.stream() << 1.5 << ',' << 2 << '\n';
  file.Close();
  EXPECT_EQ(Read(dir_ / "log.csv"), "t_s,x\n0.5,1\n1.5,2\n");
  EXPECT_FALSE(file.failed());
  EXPECT_EQ(file.lost_rows(), 0u);
}

TEST_F(OutputFileTest, ACreateThatFailsNamesThePathTheOutputAndTheReason) {
  try {
    OutputFile file(dir_ / "missing" / "log.csv", "--log");
    FAIL() << "created a file in a folder that does not exist";
  } catch (const OutputError&) {
    FAIL() << "a create failure is a bad setup, not an OutputError";
  } catch (const SetupError& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find((dir_ / "missing" / "log.csv").string()), std::string::npos) << text;
    EXPECT_NE(text.find("--log"), std::string::npos) << text;
    EXPECT_NE(text.find("No such file or directory"), std::string::npos) << text;
  }
}

TEST_F(OutputFileTest, AnExclusiveCreateRefusesAFileThatExists) {
  std::ofstream(dir_ / "rec.mcap") << "earlier";
  EXPECT_THROW(OutputFile(dir_ / "rec.mcap", "record", OutputFile::Create::kExclusive),
               SetupError);
  EXPECT_EQ(Read(dir_ / "rec.mcap"), "earlier");
}

TEST_F(OutputFileTest, AReplaceTruncatesARegularFile) {
  std::ofstream(dir_ / "summary.json") << "a much longer earlier text";
  OutputFile file(dir_ / "summary.json", "--summary");
  file.Write("{}\n");
  file.Close();
  EXPECT_EQ(Read(dir_ / "summary.json"), "{}\n");
}

TEST_F(OutputFileTest, AWriteToAFullDeviceThrowsAtTheFlushWithThePathAndTheReason) {
  OutputFile file("/dev/full", "--summary");
  file.Write("{}\n");  // buffered: not yet written
  try {
    file.Close();
    FAIL() << "closing /dev/full after a write succeeded";
  } catch (const OutputError& error) {
    const std::string text = error.what();
    EXPECT_NE(text.find("/dev/full"), std::string::npos) << text;
    EXPECT_NE(text.find("--summary"), std::string::npos) << text;
    EXPECT_NE(text.find("No space left on device"), std::string::npos) << text;
  }
  EXPECT_TRUE(file.failed());
}

TEST_F(OutputFileTest, ALogOnAFullDeviceCountsEveryLostRowAndNeverThrows) {
  OutputFile file("/dev/full", "--log");
  // More than one buffer's worth, so that writes fail while rows are still being given.
  const std::string row = std::string(99, 'x') + "\n";
  std::uint64_t refused = 0;
  for (int i = 0; i < 2000; ++i) {
    if (!file.WriteRow(row)) ++refused;
  }
  EXPECT_GT(refused, 0u);
  EXPECT_FALSE(file.TryClose());
  EXPECT_EQ(file.lost_rows(), 2000u);
  EXPECT_NE(file.error().find("/dev/full (--log)"), std::string::npos) << file.error();
}

TEST_F(OutputFileTest, AFailedStreamLatchesAndCheckThrows) {
  OutputFile file("/dev/full", "plots.gp");
  for (int i = 0; i < 100000; ++i) file.stream() << "plot " << i << '\n';
  EXPECT_TRUE(file.failed());
  EXPECT_THROW(file.Check(), OutputError);
  EXPECT_THROW(file.Close(), OutputError);
  EXPECT_GT(file.lost_rows(), 0u);
  EXPECT_LE(file.lost_rows(), 100000u);
}

TEST_F(OutputFileTest, ANullDeviceTakesEverything) {
  OutputFile file("/dev/null", "--log");
  for (int i = 0; i < 10000; ++i) EXPECT_TRUE(file.WriteRow("row\n"));
  EXPECT_TRUE(file.TryClose());
  EXPECT_EQ(file.lost_rows(), 0u);
}

TEST_F(OutputFileTest, AMovedFileKeepsWriting) {
  OutputFile first(dir_ / "a.csv", "--out");
  first.Write("one\n");
  OutputFile second = std::move(first);
  second.Write("two\n");
  second.Close();
  EXPECT_EQ(Read(dir_ / "a.csv"), "one\ntwo\n");
}

}  // namespace
}  // namespace teleop

// candump's log format, line by line, and the log written through a LoggingCanPort. The
// expected lines are candump's (can-utils 2020.11, `candump -l`); tests/uml/candump_log_test.sh
// checks the same lines against candump itself on vcan.
#include "scratch_dir.hpp"
#include "teleop/can/candump_log.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "teleop/can/in_process_can_bus.hpp"

namespace teleop::can {
namespace {

using std::chrono::nanoseconds;

CanFrame Frame(std::uint32_t id, bool extended, std::vector<std::uint8_t> bytes) {
  CanFrame frame;
  frame.id = id;
  frame.extended = extended;
  frame.dlc = static_cast<std::uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) frame.data[i] = bytes[i];
  return frame;
}

constexpr nanoseconds kStamp{1'734'541'234'567'890'123};  // 2024-12-18, sub-microsecond part

TEST(CandumpLogLine, StandardIdsWithEveryDlcFrom0To8) {
  const std::vector<std::uint8_t> all{0x01, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF};
  const std::vector<std::string> expected{
      "(1734541234.567890) can0 123#",
      "(1734541234.567890) can0 123#01",
      "(1734541234.567890) can0 123#0123",
      "(1734541234.567890) can0 123#012345",
      "(1734541234.567890) can0 123#01234567",
      "(1734541234.567890) can0 123#0123456789",
      "(1734541234.567890) can0 123#0123456789AB",
      "(1734541234.567890) can0 123#0123456789ABCD",
      "(1734541234.567890) can0 123#0123456789ABCDEF"};
  for (std::size_t dlc = 0; dlc <= 8; ++dlc) {
    const CanFrame frame =
        Frame(0x123, false,
              std::vector<std::uint8_t>(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(dlc)));
    EXPECT_EQ(CandumpLogLine(frame, "can0", kStamp), expected[dlc]);
  }
}

TEST(CandumpLogLine, IdsArePaddedToTheirFormat) {
  EXPECT_EQ(CandumpLogLine(Frame(0x001, false, {0xFF}), "vcan0", kStamp),
            "(1734541234.567890) vcan0 001#FF");
  EXPECT_EQ(CandumpLogLine(Frame(0x7FF, false, {}), "vcan0", kStamp),
            "(1734541234.567890) vcan0 7FF#");
  EXPECT_EQ(CandumpLogLine(Frame(0x00000042, true, {0x00}), "vcan0", kStamp),
            "(1734541234.567890) vcan0 00000042#00");
  EXPECT_EQ(CandumpLogLine(Frame(0x1FFFFFFF, true, {0xDE, 0xAD}), "vcan0", kStamp),
            "(1734541234.567890) vcan0 1FFFFFFF#DEAD");
}

TEST(CandumpLogLine, RemoteFramesCarryRAndTheirDlcButNoData) {
  EXPECT_EQ(CandumpLogLine(Frame(0x123, false, {}), "can0", kStamp, true),
            "(1734541234.567890) can0 123#R");
  CanFrame with_dlc = Frame(0x123, false, {0xAA, 0xBB, 0xCC});
  EXPECT_EQ(CandumpLogLine(with_dlc, "can0", kStamp, true), "(1734541234.567890) can0 123#R3");
  EXPECT_EQ(CandumpLogLine(Frame(0x12345678, true, {}), "can0", kStamp, true),
            "(1734541234.567890) can0 12345678#R");
}

TEST(CandumpLogLine, SecondsArePaddedToTenDigitsAndMicrosecondsToSix) {
  EXPECT_EQ(CandumpLogLine(Frame(0x100, false, {}), "can0", nanoseconds{42'000'007'999}),
            "(0000000042.000007) can0 100#");
}

nanoseconds FixedClock() noexcept { return nanoseconds{1'700'000'000'250'000'000}; }

class CandumpLogFile : public ::testing::Test {
 protected:
  test::ScratchDir scratch_{"teleop_candump"};
  const std::filesystem::path dir_ = scratch_.Path();
  std::vector<std::string> Lines(const std::filesystem::path& path) {
    std::ifstream file(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(file, line);) lines.push_back(line);
    return lines;
  }
};

TEST_F(CandumpLogFile, ALoggingPortRecordsWhatItSendsAndReceivesInTimeOrder) {
  const auto bus = InProcessCanBus::Create();
  InProcessCanPort slave = bus->Attach("slave");
  InProcessCanPort ecu = bus->Attach("ecu");
  const std::filesystem::path path = dir_ / "bus.log";
  {
    CandumpLog log(path, "vcan0", 64, &FixedClock);
    // Received frames keep their own stamps here, as SocketCAN's kernel stamps would be.
    LoggingCanPort port(slave, log, true);
    ASSERT_EQ(port.Send(Frame(0x101, false, {0x01, 0x02})), CanStatus::kOk);
    CanFrame incoming = Frame(0x181, false, {0xAB});
    ASSERT_EQ(ecu.Send(incoming), CanStatus::kOk);
    CanFrame received;
    ASSERT_EQ(port.Receive(received, std::chrono::milliseconds{100}), CanStatus::kOk);
    log.Stop();
    EXPECT_EQ(log.written(), 2U);
    EXPECT_EQ(log.dropped(), 0U);
    EXPECT_TRUE(log.ok());
    const std::vector<std::string> lines = Lines(path);
    ASSERT_EQ(lines.size(), 2U);
    EXPECT_EQ(lines[0], "(1700000000.250000) vcan0 101#0102");
    // The in-process bus stamps with its own clock; the line keeps that stamp.
    EXPECT_EQ(lines[1], CandumpLogLine(received, "vcan0", received.receive_time));
  }
}

TEST_F(CandumpLogFile, APathThatCannotBeCreatedIsASetupErrorNamingIt) {
  const std::filesystem::path path = dir_ / "no-such-dir" / "bus.log";
  try {
    CandumpLog log(path, "can0");
    FAIL() << "expected CanSetupError";
  } catch (const CanSetupError& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
  }
}

TEST_F(CandumpLogFile, AFailedSendIsNotLogged) {
  const auto bus = InProcessCanBus::Create();
  InProcessCanPort slave = bus->Attach("slave");
  const std::filesystem::path path = dir_ / "bus.log";
  CandumpLog log(path, "can0", 64, &FixedClock);
  LoggingCanPort port(slave, log, false);
  CanFrame invalid = Frame(0x800, false, {});  // 12 bits: not a standard id
  EXPECT_EQ(port.Send(invalid), CanStatus::kInvalidFrame);
  log.Stop();
  EXPECT_EQ(log.written(), 0U);
  EXPECT_TRUE(Lines(path).empty());
}

// The loop's side of the log is real-time safe: sending through a LoggingCanPort allocates
// nothing, and a full queue drops (and counts) rather than waits. The writer holds the frames
// meanwhile: with the fixed clock, a frame never ages past the hold-back until Stop().
TEST_F(CandumpLogFile, TheLoopsSideAllocatesNothingAndAFullQueueDropsAndCounts) {
  const auto bus = InProcessCanBus::Create();
  InProcessCanPort slave = bus->Attach("slave");
  InProcessCanPort ecu = bus->Attach("ecu", 1024);
  const std::filesystem::path path = dir_ / "bus.log";
  CandumpLog log(path, "can0", 16, &FixedClock);
  LoggingCanPort port(slave, log, false);
  const CanFrame frame = Frame(0x101, false, {0x01, 0x02, 0x03});
  ASSERT_EQ(port.Send(frame), CanStatus::kOk);  // any first-use allocation of the bus
  const long before = teleop::testing::AllocationCount();
  for (int i = 0; i < 100; ++i) {
    ASSERT_EQ(port.Send(frame), CanStatus::kOk);
  }
  EXPECT_EQ(teleop::testing::AllocationCount() - before, 0);
  log.Stop();
  // 16 queued and one held by the writer at most: the rest were dropped, none lost unsaid.
  EXPECT_EQ(log.written() + log.dropped(), 101U);
  EXPECT_GT(log.dropped(), 0U);
  std::ifstream file(path);
  std::size_t lines = 0;
  for (std::string line; std::getline(file, line);) ++lines;
  EXPECT_EQ(lines, log.written());
}

}  // namespace
}  // namespace teleop::can

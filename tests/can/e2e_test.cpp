// CRC-8 SAE J1850 and the E2E receiver's counter state machine.
#include "teleop/can/e2e.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace teleop::can {
namespace {

std::vector<std::uint8_t> Bytes(std::string_view text) { return {text.begin(), text.end()}; }

TEST(Crc8SaeJ1850, CheckValueOf123456789Is0x4B) {
  EXPECT_EQ(Crc8SaeJ1850(Bytes("123456789")), 0x4B);
}

TEST(Crc8SaeJ1850, EmptyInputIsInitXorOut) {
  // No bytes: 0xFF ^ 0xFF.
  EXPECT_EQ(Crc8SaeJ1850({}), 0x00);
}

TEST(Crc8SaeJ1850, SingleZeroByteByHand) {
  // 0xFF ^ 0x00 = 0xFF shifted 8 times with polynomial 0x1D:
  // FF->E3->DB->AB->4B->96->31->62->C4, then ^0xFF = 0x3B.
  const std::array<std::uint8_t, 1> zero{0x00};
  EXPECT_EQ(Crc8SaeJ1850(zero), 0x3B);
}

TEST(Crc8SaeJ1850, ChainedUpdatesEqualOnePass) {
  const std::vector<std::uint8_t> all = Bytes("123456789");
  const std::uint8_t first = Crc8SaeJ1850Update(0xFF, std::span(all).first(4));
  const std::uint8_t both = Crc8SaeJ1850Update(first, std::span(all).subspan(4));
  EXPECT_EQ(static_cast<std::uint8_t>(both ^ 0xFFU), 0x4B);
}

TEST(E2eCrc, CoversDataIdLowThenHighThenBytesAfterTheCrc) {
  // Computed independently (python, bitwise): crc8([0x01, 0x0A, 0x15, 0xD2, 0x04, 0x96]).
  const std::array<std::uint8_t, 5> payload{0x00, 0x15, 0xD2, 0x04, 0x96};
  EXPECT_EQ(E2eCrc(0x0A01, payload), 0xD6);
  // The CRC byte itself is not covered.
  const std::array<std::uint8_t, 5> other_crc_byte{0xAB, 0x15, 0xD2, 0x04, 0x96};
  EXPECT_EQ(E2eCrc(0x0A01, other_crc_byte), 0xD6);
  // Swapping the data ID's bytes changes the CRC.
  EXPECT_NE(E2eCrc(0x010A, payload), 0xD6);
}

TEST(AliveCounter, CountsZeroToFourteenAndWraps) {
  AliveCounter counter;
  for (int round = 0; round < 2; ++round) {
    for (std::uint8_t expected = 0; expected <= kAliveCounterMax; ++expected) {
      EXPECT_EQ(counter.Next(), expected);
    }
  }
}

// Given a receiver that tolerates two lost frames (max delta 3)...
class E2eReceiverTest : public ::testing::Test {
 protected:
  E2eReceiver receiver_{3};
};

TEST_F(E2eReceiverTest, FirstFrameIsInitialThenConsecutiveAreOk) {
  EXPECT_EQ(receiver_.Check(7), E2eStatus::kInitial);
  EXPECT_EQ(receiver_.Check(8), E2eStatus::kOk);
  EXPECT_EQ(receiver_.Check(9), E2eStatus::kOk);
}

TEST_F(E2eReceiverTest, WrapsFrom14To0) {
  EXPECT_EQ(receiver_.Check(13), E2eStatus::kInitial);
  EXPECT_EQ(receiver_.Check(14), E2eStatus::kOk);
  EXPECT_EQ(receiver_.Check(0), E2eStatus::kOk);
}

TEST_F(E2eReceiverTest, LostFramesWithinToleranceAreOkSomeLost) {
  EXPECT_EQ(receiver_.Check(1), E2eStatus::kInitial);
  EXPECT_EQ(receiver_.Check(3), E2eStatus::kOkSomeLost);  // one lost
  EXPECT_EQ(receiver_.Check(6), E2eStatus::kOkSomeLost);  // two lost
  EXPECT_EQ(receiver_.Check(13), E2eStatus::kWrongSequence);  // six lost
  EXPECT_EQ(receiver_.Check(14), E2eStatus::kOk);  // resynchronised on 13
}

TEST_F(E2eReceiverTest, WrapAroundLossCountsAcrossTheWrap) {
  EXPECT_EQ(receiver_.Check(13), E2eStatus::kInitial);
  EXPECT_EQ(receiver_.Check(1), E2eStatus::kOkSomeLost);  // 14 and 0 lost: delta 3
}

TEST_F(E2eReceiverTest, StuckCounterIsRepeatedAndCounted) {
  EXPECT_EQ(receiver_.Check(4), E2eStatus::kInitial);
  EXPECT_EQ(receiver_.Check(4), E2eStatus::kRepeated);
  EXPECT_EQ(receiver_.Check(4), E2eStatus::kRepeated);
  EXPECT_EQ(receiver_.repeated_in_a_row(), 2U);
  EXPECT_EQ(receiver_.Check(5), E2eStatus::kOk);
  EXPECT_EQ(receiver_.repeated_in_a_row(), 0U);
}

TEST_F(E2eReceiverTest, ReplayedOlderFrameIsWrongSequence) {
  for (std::uint8_t c = 0; c <= 6; ++c) {
    (void)receiver_.Check(c);
  }
  EXPECT_EQ(receiver_.Check(2), E2eStatus::kWrongSequence);  // an old frame replayed
}

TEST_F(E2eReceiverTest, CounterFifteenIsAnError) {
  EXPECT_EQ(receiver_.Check(3), E2eStatus::kInitial);
  EXPECT_EQ(receiver_.Check(15), E2eStatus::kError);
  EXPECT_EQ(receiver_.errors_in_a_row(), 1U);
  EXPECT_EQ(receiver_.Check(4), E2eStatus::kOk);  // the error did not move the reference
  EXPECT_EQ(receiver_.errors_in_a_row(), 0U);
}

TEST_F(E2eReceiverTest, TheLastCounterWithOtherBytesIsAConflictAndDropsTheReference) {
  // Given a receiver that took counter 4 with content 0xAA.
  EXPECT_EQ(receiver_.Check(3, 0x11), E2eStatus::kInitial);
  EXPECT_EQ(receiver_.Check(4, 0xAA), E2eStatus::kOk);
  // When a frame with counter 4 but other bytes arrives (a replay beside the genuine sender).
  EXPECT_EQ(receiver_.Check(4, 0xBB), E2eStatus::kConflict);
  // Then the next frame only sets the reference again, and the one after it is used.
  EXPECT_EQ(receiver_.Check(5, 0xCC), E2eStatus::kInitial);
  EXPECT_EQ(receiver_.Check(6, 0xDD), E2eStatus::kOk);
}

TEST_F(E2eReceiverTest, AReplayStreamOneAheadOfTheSenderIsTakenAtMostOnce) {
  // Given a genuine sender and a replayer whose counters run one ahead of it, interleaved
  // (replayed bytes differ from the genuine ones with the same counter).
  EXPECT_EQ(receiver_.Check(0, 100), E2eStatus::kInitial);
  EXPECT_EQ(receiver_.Check(1, 101), E2eStatus::kOk);  // genuine
  int replayed_taken = 0;
  for (std::uint8_t genuine = 2; genuine < 14; ++genuine) {
    const std::uint8_t replayed = genuine;  // the replayer's frame with the next counter first
    if (IsUsable(receiver_.Check(replayed, 900U + replayed))) ++replayed_taken;
    // The genuine frame reveals the conflict: the stream is not used while both send.
    EXPECT_EQ(receiver_.Check(genuine, 100U + genuine), E2eStatus::kConflict)
        << "genuine " << int{genuine};
  }
  // Then only the first replayed frame could pass for the genuine one.
  EXPECT_EQ(replayed_taken, 1);
}

TEST_F(E2eReceiverTest, ResetMakesTheNextFrameInitial) {
  EXPECT_EQ(receiver_.Check(3), E2eStatus::kInitial);
  receiver_.Reset();
  EXPECT_EQ(receiver_.Check(3), E2eStatus::kInitial);
}

TEST(E2eStatusTest, OnlyOkAndSomeLostAreUsable) {
  EXPECT_FALSE(IsUsable(E2eStatus::kInitial));
  EXPECT_FALSE(IsUsable(E2eStatus::kConflict));
  EXPECT_TRUE(IsUsable(E2eStatus::kOk));
  EXPECT_TRUE(IsUsable(E2eStatus::kOkSomeLost));
  EXPECT_FALSE(IsUsable(E2eStatus::kRepeated));
  EXPECT_FALSE(IsUsable(E2eStatus::kWrongSequence));
  EXPECT_FALSE(IsUsable(E2eStatus::kError));
}

}  // namespace
}  // namespace teleop::can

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

TEST(E2eCrc, CoversDataIdLowThenHighThenTheEpochThenBytesAfterTheCrc) {
  // Computed independently (python, bitwise): crc8([0x01, 0x0A, epoch, 0x15, 0xD2, 0x04, 0x96]).
  const std::array<std::uint8_t, 5> payload{0x00, 0x15, 0xD2, 0x04, 0x96};
  EXPECT_EQ(E2eCrc(0x0A01, 0x00, payload), 0x14);
  EXPECT_EQ(E2eCrc(0x0A01, 0x37, payload), 0x30);
  // The CRC byte itself is not covered.
  const std::array<std::uint8_t, 5> other_crc_byte{0xAB, 0x15, 0xD2, 0x04, 0x96};
  EXPECT_EQ(E2eCrc(0x0A01, 0x37, other_crc_byte), 0x30);
  // Swapping the data ID's bytes changes the CRC.
  EXPECT_NE(E2eCrc(0x010A, 0x37, payload), 0x30);
}

TEST(E2eCrc, EveryOtherEpochGivesAnotherCrc) {
  // The epoch is one byte of the CRC's input: any change of it is an error burst of at most 8
  // bits, which CRC-8 always detects. So no two epochs share a CRC for the same bytes.
  const std::array<std::uint8_t, 8> payload{0x00, 0x13, 0x00, 0x00, 0xFF, 0x7F, 0x01, 0x80};
  std::array<bool, 256> crcs{};
  for (std::size_t epoch = 0; epoch < kEpochCount; ++epoch) {
    const std::uint8_t crc = E2eCrc(0x0C01, static_cast<std::uint8_t>(epoch), payload);
    EXPECT_FALSE(crcs[crc]) << "epoch " << epoch;
    crcs[crc] = true;
  }
}

TEST(FreshnessSender, AdvancesTheEpochBeforeAnyMessageRepeatsACounterInIt) {
  FreshnessSender sender(250);
  // Message 0 every time, message 1 every third time: message 0's 16th frame is the first of
  // a new epoch, and message 1's counter carries on across it.
  std::array<std::array<bool, kAliveCounterModulo>, 2> seen{};
  std::uint8_t epoch = 250;
  int epochs = 0;
  for (int frame = 0; frame < 15 * 300; ++frame) {
    for (std::size_t message = 0; message < 2; ++message) {
      if (message == 1 && frame % 3 != 0) continue;
      const FreshnessSender::Stamp stamp = sender.Next(message);
      if (stamp.epoch != epoch) {
        EXPECT_EQ(stamp.epoch, static_cast<std::uint8_t>(epoch + 1U)) << "frame " << frame;
        epoch = stamp.epoch;
        ++epochs;
        seen = {};
      }
      EXPECT_FALSE(seen[message][stamp.counter]) << "a counter twice in epoch " << int{epoch};
      seen[message][stamp.counter] = true;
    }
  }
  // Message 0 sends 15 frames per epoch: 300 epochs, wrapping past 255.
  EXPECT_EQ(epochs, 299);
  EXPECT_EQ(sender.epoch(), static_cast<std::uint8_t>(250 + 299));
}

// A node's frames of two messages as a FreshnessSender stamps them, and a receiver of both.
class FreshnessReceiverTest : public ::testing::Test {
 protected:
  static constexpr std::uint16_t kDataId[2] = {0x0C01, 0x0C04};

  struct Frame {
    std::array<std::uint8_t, 4> bytes{};
    std::uint8_t counter = 0;
    std::size_t message = 0;
  };

  Frame Send(std::size_t message, std::uint8_t value = 0x42) {
    const FreshnessSender::Stamp stamp = sender_.Next(message);
    Frame frame;
    frame.message = message;
    frame.counter = stamp.counter;
    frame.bytes = {0, stamp.counter, value, static_cast<std::uint8_t>(message)};
    frame.bytes[0] = E2eCrc(kDataId[message], stamp.epoch, frame.bytes);
    return frame;
  }

  FreshnessReceiver::Verdict Receive(const Frame& frame) {
    E2eReceiver& message = messages_[frame.message];
    const FreshnessReceiver::Verdict verdict =
        freshness_.Resolve(kDataId[frame.message], frame.bytes, frame.counter, message);
    if (verdict == FreshnessReceiver::Verdict::kInEpoch) {
      message.MarkSeen(freshness_.epoch(), frame.counter);
    }
    return verdict;
  }

  void Synchronise() {
    for (int i = 0; i < FreshnessReceiver::kFramesToSynchronise; ++i) (void)Receive(Send(static_cast<std::size_t>(i % 2)));
    ASSERT_TRUE(freshness_.synchronised());
    ASSERT_EQ(freshness_.epoch(), sender_.epoch());
  }

  FreshnessSender sender_{77};
  FreshnessReceiver freshness_;
  std::array<E2eReceiver, 2> messages_{E2eReceiver(1), E2eReceiver(1)};
};

TEST_F(FreshnessReceiverTest, FindsTheEpochFromFourFramesAndFollowsIt) {
  for (int i = 0; i < FreshnessReceiver::kFramesToSynchronise - 1; ++i) {
    EXPECT_EQ(Receive(Send(0)), FreshnessReceiver::Verdict::kSynchronising);
  }
  EXPECT_EQ(Receive(Send(1)), FreshnessReceiver::Verdict::kInEpoch);
  EXPECT_TRUE(freshness_.synchronised());
  EXPECT_EQ(freshness_.epoch(), 77);
  EXPECT_EQ(freshness_.synchronisations(), 1U);
  // Followed across 300 epochs (wrapping), every frame in its epoch.
  for (int i = 0; i < 15 * 300; ++i) {
    ASSERT_EQ(Receive(Send(0)), FreshnessReceiver::Verdict::kInEpoch) << "frame " << i;
    ASSERT_EQ(freshness_.epoch(), sender_.epoch());
  }
}

TEST_F(FreshnessReceiverTest, SynchronisesAcrossAnEpochChange) {
  // 13 frames of message 0 before the receiver starts: its 4 frames span epochs 77 and 78.
  for (int i = 0; i < 13; ++i) (void)Send(0);
  for (int i = 0; i < FreshnessReceiver::kFramesToSynchronise; ++i) (void)Receive(Send(0));
  EXPECT_TRUE(freshness_.synchronised());
  EXPECT_EQ(freshness_.epoch(), 78);
}

TEST_F(FreshnessReceiverTest, ACopyOfAnEarlierEpochsFrameFailsWhateverItsCounter) {
  // Frames captured in four epochs, then the receiver joins 150 epochs later: each capture is
  // tried where its counter is the next one expected (at most 214 epochs after it).
  std::vector<Frame> captured;
  for (int i = 0; i < 15 * 4; ++i) captured.push_back(Send(0, static_cast<std::uint8_t>(i)));
  for (int i = 0; i < 15 * 150; ++i) (void)Send(0);
  Synchronise();
  int tried = 0;
  for (const Frame& old : captured) {
    // Bring the genuine stream to just before the capture's counter.
    for (int guard = 0; guard < 15; ++guard) {
      const Frame next = Send(0);
      ASSERT_EQ(Receive(next), FreshnessReceiver::Verdict::kInEpoch);
      if (static_cast<std::uint8_t>((next.counter + 1) % kAliveCounterModulo) == old.counter) break;
    }
    EXPECT_EQ(Receive(old), FreshnessReceiver::Verdict::kNoEpoch)
        << "a copy of counter " << int{old.counter} << " taken";
    ++tried;
  }
  EXPECT_EQ(tried, 60);
  EXPECT_EQ(freshness_.epoch(), sender_.epoch());  // the copies moved nothing
}

TEST_F(FreshnessReceiverTest, OnlyACopy255Or256EpochsOldCanPassTheCrc) {
  // The limit of an 8-bit CRC: the epoch byte comes back after 256 epochs. A copy of a frame
  // of epoch E - 256 or E - 255 passes the CRC in E or E + 1; every younger one fails.
  const Frame old = Send(0);
  for (int epochs = 1; epochs <= 256; ++epochs) {
    for (int i = 0; i < 15; ++i) (void)Send(0);
    FreshnessReceiver joined(sender_.epoch());
    const E2eReceiver unseen(1);
    const FreshnessReceiver::Verdict verdict =
        joined.Resolve(kDataId[0], old.bytes, old.counter, unseen);
    if (epochs < 255) {
      EXPECT_EQ(verdict, FreshnessReceiver::Verdict::kNoEpoch) << epochs << " epochs old";
    } else {
      EXPECT_EQ(verdict, FreshnessReceiver::Verdict::kInEpoch) << epochs << " epochs old";
    }
  }
}

TEST_F(FreshnessReceiverTest, ACopyOfAFrameOfTheCurrentEpochIsSeenNotNew) {
  Synchronise();
  // A new epoch, then 14 frames in it: the 15th counter value is still unseen in it.
  Frame first;
  do {
    first = Send(0);
    ASSERT_EQ(Receive(first), FreshnessReceiver::Verdict::kInEpoch);
  } while (freshness_.epoch() == static_cast<std::uint8_t>(77));
  for (int i = 0; i < 14; ++i) ASSERT_EQ(Receive(Send(0)), FreshnessReceiver::Verdict::kInEpoch);
  // The copy of the epoch's first frame carries the counter expected next: it is a copy
  // (seen in the epoch), and the genuine next frame, in the next epoch, is new.
  EXPECT_EQ(Receive(first), FreshnessReceiver::Verdict::kSeenInEpoch);
  const std::uint8_t epoch = freshness_.epoch();
  EXPECT_EQ(Receive(Send(0)), FreshnessReceiver::Verdict::kInEpoch);
  EXPECT_EQ(freshness_.epoch(), static_cast<std::uint8_t>(epoch + 1U));
}

TEST_F(FreshnessReceiverTest, ACorruptFrameWhileSynchronisingStartsOver) {
  (void)Receive(Send(0));
  (void)Receive(Send(0));
  Frame corrupt = Send(0);
  corrupt.bytes[2] ^= 0x01U;
  EXPECT_EQ(Receive(corrupt), FreshnessReceiver::Verdict::kSynchronising);
  EXPECT_FALSE(freshness_.synchronised());
  for (int i = 0; i < FreshnessReceiver::kFramesToSynchronise - 1; ++i) (void)Receive(Send(0));
  EXPECT_FALSE(freshness_.synchronised());
  EXPECT_EQ(Receive(Send(1)), FreshnessReceiver::Verdict::kInEpoch);
  EXPECT_EQ(freshness_.epoch(), sender_.epoch());
}

TEST_F(FreshnessReceiverTest, FramesThatFailDoNotMoveItOffALiveSendersEpoch) {
  Synchronise();
  FreshnessSender stranger(200);
  for (int i = 0; i < 100; ++i) {
    const FreshnessSender::Stamp stamp = stranger.Next(0);
    Frame frame{{0, stamp.counter, 0x42, 0}, stamp.counter, 0};
    frame.bytes[0] = E2eCrc(kDataId[0], stamp.epoch, frame.bytes);
    EXPECT_EQ(Receive(frame), FreshnessReceiver::Verdict::kNoEpoch);
  }
  EXPECT_EQ(Receive(Send(0)), FreshnessReceiver::Verdict::kInEpoch);
  EXPECT_EQ(freshness_.epoch(), sender_.epoch());
}

TEST_F(FreshnessReceiverTest, ResynchroniseFindsARestartedSendersNewEpoch) {
  Synchronise();
  sender_ = FreshnessSender(3);
  EXPECT_EQ(Receive(Send(0)), FreshnessReceiver::Verdict::kNoEpoch);
  freshness_.Resynchronise();
  for (int i = 0; i < FreshnessReceiver::kFramesToSynchronise; ++i) (void)Receive(Send(0));
  EXPECT_TRUE(freshness_.synchronised());
  EXPECT_EQ(freshness_.epoch(), 3);
  EXPECT_EQ(freshness_.synchronisations(), 2U);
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

TEST(E2eErrorScore, CountsErrorsInARowAndErrorsBetweenGoodFramesButLetsSparseOnesFade) {
  E2eErrorScore in_a_row;
  for (std::uint32_t n = 1; n <= 4; ++n) {
    in_a_row.Bad();
    EXPECT_EQ(in_a_row.errors(), n);
  }
  // One bad frame after each good one (a node sending beside the genuine one): 3 at the fifth.
  E2eErrorScore interleaved;
  int bad_frames = 0;
  while (interleaved.errors() < 3 && bad_frames < 100) {
    interleaved.Good();
    interleaved.Bad();
    ++bad_frames;
  }
  EXPECT_EQ(bad_frames, 5);
  // One bad frame in three never scores more than 1.
  E2eErrorScore sparse;
  for (int i = 0; i < 300; ++i) {
    if (i % 3 == 0) sparse.Bad(); else sparse.Good();
    EXPECT_LE(sparse.errors(), 1U) << i;
  }
  // Good frames take it back to zero, never below.
  for (int i = 0; i < 10; ++i) in_a_row.Good();
  EXPECT_EQ(in_a_row.errors(), 0U);
  in_a_row.Bad();
  EXPECT_EQ(in_a_row.errors(), 1U);
}

TEST(E2eStatusTest, OnlyOkAndSomeLostAreUsable) {
  EXPECT_FALSE(IsUsable(E2eStatus::kSynchronising));
  EXPECT_FALSE(IsUsable(E2eStatus::kStale));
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

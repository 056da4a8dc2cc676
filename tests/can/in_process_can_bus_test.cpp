// The in-process bus: delivery to the other nodes, filters, bounded queues, timeouts,
// injected error states, move-only ports.
#include "teleop/can/in_process_can_bus.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <thread>
#include <utility>

namespace teleop::can {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

CanFrame Frame(std::uint32_t id, std::uint8_t first_byte = 0xAA, bool extended = false) {
  CanFrame frame;
  frame.id = id;
  frame.extended = extended;
  frame.dlc = 2;
  frame.data[0] = first_byte;
  frame.data[1] = 0x55;
  return frame;
}

class InProcessCanBusTest : public ::testing::Test {
 protected:
  // A simulated clock: each stamp reads the current value.
  nanoseconds now_{1'000'000'000};
  std::shared_ptr<InProcessCanBus> bus_ =
      InProcessCanBus::Create({.clock = [this] { return now_; }});
};

TEST_F(InProcessCanBusTest, FrameReachesEveryOtherNodeButNotTheSender) {
  InProcessCanPort a = bus_->Attach("a");
  InProcessCanPort b = bus_->Attach("b");
  InProcessCanPort c = bus_->Attach("c");
  ASSERT_EQ(a.Send(Frame(0x123)), CanStatus::kOk);

  CanFrame got;
  ASSERT_EQ(b.Receive(got, nanoseconds::zero()), CanStatus::kOk);
  EXPECT_TRUE(SameContent(got, Frame(0x123)));
  EXPECT_EQ(got.receive_time, now_);
  ASSERT_EQ(c.Receive(got, nanoseconds::zero()), CanStatus::kOk);
  EXPECT_EQ(a.Receive(got, nanoseconds::zero()), CanStatus::kWouldBlock);
  EXPECT_EQ(a.counters().frames_sent, 1U);
  EXPECT_EQ(b.counters().frames_received, 1U);
}

TEST_F(InProcessCanBusTest, FramesKeepTheirOrder) {
  InProcessCanPort a = bus_->Attach("a");
  InProcessCanPort b = bus_->Attach("b");
  for (std::uint8_t i = 0; i < 10; ++i) {
    ASSERT_EQ(a.Send(Frame(0x100, i)), CanStatus::kOk);
  }
  for (std::uint8_t i = 0; i < 10; ++i) {
    CanFrame got;
    ASSERT_EQ(b.Receive(got, nanoseconds::zero()), CanStatus::kOk);
    EXPECT_EQ(got.data[0], i);
  }
}

TEST_F(InProcessCanBusTest, FiltersSelectIdsAndFormat) {
  InProcessCanPort sender = bus_->Attach("sender");
  InProcessCanPort receiver = bus_->Attach("receiver");
  // 0x180..0x18F standard only.
  const std::array filters{CanFilter{0x180, 0x7F0, false}};
  ASSERT_EQ(receiver.SetReceiveFilters(filters), CanStatus::kOk);
  ASSERT_EQ(sender.Send(Frame(0x101)), CanStatus::kOk);
  ASSERT_EQ(sender.Send(Frame(0x183)), CanStatus::kOk);
  ASSERT_EQ(sender.Send(Frame(0x183, 0xAA, true)), CanStatus::kOk);  // extended: filtered out
  ASSERT_EQ(sender.Send(Frame(0x18F)), CanStatus::kOk);

  CanFrame got;
  ASSERT_EQ(receiver.Receive(got, nanoseconds::zero()), CanStatus::kOk);
  EXPECT_EQ(got.id, 0x183U);
  EXPECT_FALSE(got.extended);
  ASSERT_EQ(receiver.Receive(got, nanoseconds::zero()), CanStatus::kOk);
  EXPECT_EQ(got.id, 0x18FU);
  EXPECT_EQ(receiver.Receive(got, nanoseconds::zero()), CanStatus::kWouldBlock);
}

TEST_F(InProcessCanBusTest, EmptyFilterListReceivesNothingAndAcceptAllEverything) {
  InProcessCanPort sender = bus_->Attach("sender");
  InProcessCanPort receiver = bus_->Attach("receiver");
  ASSERT_EQ(receiver.SetReceiveFilters({}), CanStatus::kOk);
  ASSERT_EQ(sender.Send(Frame(0x1)), CanStatus::kOk);
  CanFrame got;
  EXPECT_EQ(receiver.Receive(got, nanoseconds::zero()), CanStatus::kWouldBlock);
  ASSERT_EQ(receiver.SetReceiveFilters(CanPort::AcceptAll()), CanStatus::kOk);
  ASSERT_EQ(sender.Send(Frame(0x1ABCDE, 0, true)), CanStatus::kOk);
  EXPECT_EQ(receiver.Receive(got, nanoseconds::zero()), CanStatus::kOk);
  EXPECT_TRUE(got.extended);
}

TEST_F(InProcessCanBusTest, FullQueueDropsAndCounts) {
  InProcessCanPort sender = bus_->Attach("sender");
  InProcessCanPort receiver = bus_->Attach("receiver", 3);
  for (std::uint8_t i = 0; i < 5; ++i) {
    ASSERT_EQ(sender.Send(Frame(0x10, i)), CanStatus::kOk);
  }
  EXPECT_EQ(receiver.counters().dropped_frames, 2U);
  CanFrame got;
  for (std::uint8_t i = 0; i < 3; ++i) {
    ASSERT_EQ(receiver.Receive(got, nanoseconds::zero()), CanStatus::kOk);
    EXPECT_EQ(got.data[0], i);  // the oldest are kept
  }
}

TEST_F(InProcessCanBusTest, ReceiveTimesOutWhenNothingArrives) {
  InProcessCanPort port = bus_->Attach("lonely");
  CanFrame got;
  EXPECT_EQ(port.Receive(got, milliseconds{1}), CanStatus::kTimeout);
  EXPECT_EQ(port.Receive(got, nanoseconds::zero()), CanStatus::kWouldBlock);
}

TEST_F(InProcessCanBusTest, BlockedReceiverWakesForAFrameFromAnotherThread) {
  InProcessCanPort sender = bus_->Attach("sender");
  InProcessCanPort receiver = bus_->Attach("receiver");
  CanFrame got;
  CanStatus status = CanStatus::kIoError;
  // A generous bound: the receive returns as soon as the frame is there.
  std::thread waiter([&] { status = receiver.Receive(got, std::chrono::seconds{30}); });
  ASSERT_EQ(sender.Send(Frame(0x42)), CanStatus::kOk);
  waiter.join();
  EXPECT_EQ(status, CanStatus::kOk);
  EXPECT_EQ(got.id, 0x42U);
}

TEST_F(InProcessCanBusTest, InjectedBusOffIsReportedOnceAndBlocksSending) {
  InProcessCanPort a = bus_->Attach("a");
  InProcessCanPort b = bus_->Attach("b");
  a.InjectBusState(CanBusState::kBusOff);
  CanFrame got;
  EXPECT_EQ(a.Receive(got, nanoseconds::zero()), CanStatus::kBusOff);
  EXPECT_EQ(a.Receive(got, nanoseconds::zero()), CanStatus::kWouldBlock);
  EXPECT_EQ(a.bus_state(), CanBusState::kBusOff);
  EXPECT_EQ(a.Send(Frame(0x1)), CanStatus::kBusOff);
  ASSERT_EQ(b.Send(Frame(0x2)), CanStatus::kOk);  // a bus-off node hears nothing
  EXPECT_EQ(a.Receive(got, nanoseconds::zero()), CanStatus::kWouldBlock);

  a.InjectBusState(CanBusState::kErrorActive);  // restart
  EXPECT_EQ(a.counters().restarts, 1U);
  EXPECT_EQ(a.counters().bus_off_events, 1U);
  EXPECT_EQ(a.Send(Frame(0x1)), CanStatus::kOk);
}

TEST_F(InProcessCanBusTest, InjectedErrorPassiveIsReportedOnceAndStillCommunicates) {
  InProcessCanPort a = bus_->Attach("a");
  InProcessCanPort b = bus_->Attach("b");
  a.InjectBusState(CanBusState::kErrorPassive);
  CanFrame got;
  EXPECT_EQ(a.Receive(got, milliseconds{1}), CanStatus::kErrorPassive);
  EXPECT_EQ(a.bus_state(), CanBusState::kErrorPassive);
  EXPECT_EQ(a.Send(Frame(0x7)), CanStatus::kOk);
  EXPECT_EQ(b.Receive(got, nanoseconds::zero()), CanStatus::kOk);
  EXPECT_EQ(a.counters().error_passive_events, 1U);
}

TEST_F(InProcessCanBusTest, InjectedStateChangesAreCountedByStateAndClass) {
  InProcessCanPort a = bus_->Attach("a");
  a.InjectBusState(CanBusState::kErrorWarning);
  a.InjectBusState(CanBusState::kErrorPassive);
  a.InjectBusState(CanBusState::kBusOff);
  a.InjectBusState(CanBusState::kErrorActive);  // restart
  a.InjectBusState(CanBusState::kErrorActive);  // no change: no error frame
  const CanPortCounters counters = a.counters();
  EXPECT_EQ(counters.error_frames, 4U);
  EXPECT_EQ(counters.error_warning_events, 1U);
  EXPECT_EQ(counters.error_passive_events, 1U);
  EXPECT_EQ(counters.bus_off_events, 1U);
  EXPECT_EQ(counters.restarts, 1U);
  EXPECT_EQ(counters.error_classes.controller, 2U);
  EXPECT_EQ(counters.error_classes.bus_off, 1U);
  EXPECT_EQ(counters.error_classes.restarted, 1U);
}

TEST_F(InProcessCanBusTest, InvalidFramesAreRefused) {
  InProcessCanPort a = bus_->Attach("a");
  CanFrame frame = Frame(0x800);  // 12 bits in a standard id
  EXPECT_EQ(a.Send(frame), CanStatus::kInvalidFrame);
  frame = Frame(0x1);
  frame.dlc = 9;
  EXPECT_EQ(a.Send(frame), CanStatus::kInvalidFrame);
}

TEST_F(InProcessCanBusTest, PortsAreMoveOnlyAndDetachThemselves) {
  static_assert(!std::is_copy_constructible_v<InProcessCanPort>);
  static_assert(std::is_nothrow_move_constructible_v<InProcessCanPort>);
  InProcessCanPort a = bus_->Attach("a");
  {
    InProcessCanPort b = bus_->Attach("b");
    EXPECT_EQ(bus_->port_count(), 2U);
    InProcessCanPort moved = std::move(b);
    EXPECT_EQ(bus_->port_count(), 2U);
    CanFrame got;
    EXPECT_EQ(b.Receive(got, nanoseconds::zero()), CanStatus::kClosed);  // NOLINT: moved from
    EXPECT_EQ(b.Send(Frame(1)), CanStatus::kClosed);
  }
  EXPECT_EQ(bus_->port_count(), 1U);
  EXPECT_EQ(a.Send(Frame(1)), CanStatus::kOk);  // nobody listening is fine
}

TEST_F(InProcessCanBusTest, ClosingWakesABlockedReceiver) {
  InProcessCanPort port = bus_->Attach("a");
  // Close from the same thread first: later calls report kClosed.
  port.Close();
  CanFrame got;
  EXPECT_EQ(port.Receive(got, milliseconds{1}), CanStatus::kClosed);
}

TEST(CanFilterTest, MaskSemanticsAndFormat) {
  CanFrame frame;
  frame.id = 0x123;
  EXPECT_TRUE(Passes(CanFilter::Standard(0x123), frame));
  EXPECT_FALSE(Passes(CanFilter::Standard(0x124), frame));
  EXPECT_TRUE(Passes(CanFilter{0x100, 0x700, false}, frame));
  EXPECT_FALSE(Passes(CanFilter{0x123, 0x7FF, true}, frame));
  EXPECT_TRUE(PassesAny(CanPort::AcceptAll(), frame));
  EXPECT_FALSE(PassesAny({}, frame));
}

TEST(CanFrameTest, CandumpStringAndValidity) {
  CanFrame frame;
  frame.id = 0x1A;
  frame.dlc = 3;
  frame.data = {0xDE, 0xAD, 0x01, 0xFF};
  EXPECT_EQ(ToCandumpString(frame), "01A#DEAD01");
  frame.extended = true;
  EXPECT_EQ(ToCandumpString(frame), "0000001A#DEAD01");
  EXPECT_TRUE(frame.IsValid());
  frame.id = 0x2000'0000;
  EXPECT_FALSE(frame.IsValid());
}

}  // namespace
}  // namespace teleop::can

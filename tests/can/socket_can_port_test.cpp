// SocketCanPort on the virtual CAN interfaces vcan0 and vcan1. Runs inside user-mode Linux
// (tests/uml/run-in-uml.sh creates the interfaces); the host kernel has no CAN.
#include "teleop/can/socket_can_port.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstring>
#include <string>
#include <utility>

#include "teleop/core/unique_fd.hpp"

namespace teleop::can {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

// Device names belong in tests only.
constexpr const char* kBus = "vcan0";
constexpr const char* kOtherBus = "vcan1";
// Long enough never to expire when a frame is on its way; a receive returns when it arrives.
constexpr milliseconds kPatience{5000};

CanFrame Frame(std::uint32_t id, std::uint8_t first = 0x11, bool extended = false) {
  CanFrame frame;
  frame.id = id;
  frame.extended = extended;
  frame.dlc = 3;
  frame.data = {first, 0x22, 0x33};
  return frame;
}

nanoseconds RealtimeNow() {
  return std::chrono::duration_cast<nanoseconds>(
      std::chrono::system_clock::now().time_since_epoch());
}

// A plain raw socket for injecting frames a CanPort would refuse to send (error frames).
class RawInjector {
 public:
  explicit RawInjector(const char* interface_name) {
    fd_ = UniqueFd{socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW)};
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = static_cast<int>(if_nametoindex(interface_name));
    ok_ = fd_.valid() &&
          bind(fd_.get(), reinterpret_cast<const sockaddr*>(&address), sizeof(address)) == 0;
  }
  RawInjector(const RawInjector&) = delete;
  RawInjector& operator=(const RawInjector&) = delete;

  bool SendError(canid_t error_class, std::uint8_t controller = 0) {
    can_frame raw{};
    raw.can_id = CAN_ERR_FLAG | error_class;
    raw.len = CAN_ERR_DLC;
    raw.data[1] = controller;
    return ok_ && write(fd_.get(), &raw, sizeof(raw)) == static_cast<ssize_t>(sizeof(raw));
  }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  UniqueFd fd_;
  bool ok_ = false;
};

TEST(SocketCanPort, SendsToAnotherSocketWithContentAndKernelTimestamp) {
  SocketCanPort sender(kBus);
  SocketCanPort receiver(kBus);
  const nanoseconds before = RealtimeNow();
  ASSERT_EQ(sender.Send(Frame(0x123)), CanStatus::kOk);
  CanFrame got;
  ASSERT_EQ(receiver.Receive(got, kPatience), CanStatus::kOk);
  const nanoseconds after = RealtimeNow();
  EXPECT_TRUE(SameContent(got, Frame(0x123))) << ToCandumpString(got);
  // The kernel stamped it on CLOCK_REALTIME between our two readings of that clock.
  EXPECT_GE(got.receive_time, before);
  EXPECT_LE(got.receive_time, after);
  EXPECT_EQ(sender.counters().frames_sent, 1U);
  EXPECT_EQ(receiver.counters().frames_received, 1U);
  EXPECT_EQ(receiver.name(), kBus);
}

TEST(SocketCanPort, ExtendedFramesAndEveryDlc) {
  SocketCanPort sender(kBus);
  SocketCanPort receiver(kBus);
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
    CanFrame frame = Frame(0x1ABCDE00U + dlc, 0xF0, true);
    frame.dlc = dlc;
    frame.data = {1, 2, 3, 4, 5, 6, 7, 8};
    ASSERT_EQ(sender.Send(frame), CanStatus::kOk);
    CanFrame got;
    ASSERT_EQ(receiver.Receive(got, kPatience), CanStatus::kOk);
    EXPECT_TRUE(got.extended);
    EXPECT_TRUE(SameContent(got, frame)) << ToCandumpString(got);
    for (std::size_t i = dlc; i < 8; ++i) {
      EXPECT_EQ(got.data[i], 0) << "bytes past the dlc are zero";
    }
  }
}

TEST(SocketCanPort, OwnFramesOnlyWhenAskedFor) {
  SocketCanPort plain(kBus);
  SocketCanPort own(kBus, SocketCanOptions{.filters = {}, .receive_own_frames = true});
  ASSERT_EQ(plain.Send(Frame(0x10)), CanStatus::kOk);
  CanFrame got;
  EXPECT_EQ(plain.Receive(got, nanoseconds::zero()), CanStatus::kWouldBlock);
  ASSERT_EQ(own.Receive(got, kPatience), CanStatus::kOk);  // plain's frame
  ASSERT_EQ(own.Send(Frame(0x11)), CanStatus::kOk);
  ASSERT_EQ(own.Receive(got, kPatience), CanStatus::kOk);
  EXPECT_EQ(got.id, 0x11U);
}

TEST(SocketCanPort, KernelFiltersSelectIdsAndFormat) {
  SocketCanPort sender(kBus);
  SocketCanPort receiver(kBus, SocketCanOptions{.filters = {CanFilter{0x180, 0x7F0, false}}});
  ASSERT_EQ(sender.Send(Frame(0x101)), CanStatus::kOk);
  ASSERT_EQ(sender.Send(Frame(0x183, 0x11, true)), CanStatus::kOk);  // extended: no
  ASSERT_EQ(sender.Send(Frame(0x183)), CanStatus::kOk);
  ASSERT_EQ(sender.Send(Frame(0x190)), CanStatus::kOk);
  ASSERT_EQ(sender.Send(Frame(0x18F)), CanStatus::kOk);
  CanFrame got;
  ASSERT_EQ(receiver.Receive(got, kPatience), CanStatus::kOk);
  EXPECT_EQ(got.id, 0x183U);
  EXPECT_FALSE(got.extended);
  ASSERT_EQ(receiver.Receive(got, kPatience), CanStatus::kOk);
  EXPECT_EQ(got.id, 0x18FU);
  EXPECT_EQ(receiver.Receive(got, nanoseconds::zero()), CanStatus::kWouldBlock);

  // Replaced at run time; an empty list receives nothing.
  const std::array filters{CanFilter::Standard(0x101)};
  ASSERT_EQ(receiver.SetReceiveFilters(filters), CanStatus::kOk);
  ASSERT_EQ(sender.Send(Frame(0x183)), CanStatus::kOk);
  ASSERT_EQ(sender.Send(Frame(0x101)), CanStatus::kOk);
  ASSERT_EQ(receiver.Receive(got, kPatience), CanStatus::kOk);
  EXPECT_EQ(got.id, 0x101U);
  ASSERT_EQ(receiver.SetReceiveFilters({}), CanStatus::kOk);
  ASSERT_EQ(sender.Send(Frame(0x101)), CanStatus::kOk);
  EXPECT_EQ(receiver.Receive(got, milliseconds{20}), CanStatus::kTimeout);
}

TEST(SocketCanPort, TimeoutAndZeroTimeoutPoll) {
  SocketCanPort port(kBus);
  CanFrame got;
  EXPECT_EQ(port.Receive(got, milliseconds{20}), CanStatus::kTimeout);
  EXPECT_EQ(port.Receive(got, nanoseconds::zero()), CanStatus::kWouldBlock);
}

TEST(SocketCanPort, NativeHandlePollsReadableWhenAFrameWaits) {
  SocketCanPort sender(kBus);
  SocketCanPort receiver(kBus);
  pollfd entry{receiver.native_handle(), POLLIN, 0};
  EXPECT_EQ(poll(&entry, 1, 0), 0);
  ASSERT_EQ(sender.Send(Frame(0x55)), CanStatus::kOk);
  entry.revents = 0;
  ASSERT_EQ(poll(&entry, 1, static_cast<int>(kPatience.count())), 1);
  EXPECT_NE(entry.revents & POLLIN, 0);
  CanFrame got;
  EXPECT_EQ(receiver.Receive(got, nanoseconds::zero()), CanStatus::kOk);
}

TEST(SocketCanPort, InterfacesAreSeparateBuses) {
  SocketCanPort on_zero(kBus);
  SocketCanPort on_one(kOtherBus);
  SocketCanPort sender_one(kOtherBus);
  ASSERT_EQ(sender_one.Send(Frame(0x77)), CanStatus::kOk);
  CanFrame got;
  ASSERT_EQ(on_one.Receive(got, kPatience), CanStatus::kOk);
  EXPECT_EQ(on_zero.Receive(got, milliseconds{20}), CanStatus::kTimeout);
}

TEST(SocketCanPort, ErrorFramesBecomeControllerStates) {
  RawInjector injector(kBus);
  ASSERT_TRUE(injector.ok());
  SocketCanPort port(kBus);
  CanFrame got;

  // Warning: decoded, nothing to report; the receive goes on waiting and times out.
  ASSERT_TRUE(injector.SendError(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING));
  EXPECT_EQ(port.Receive(got, milliseconds{50}), CanStatus::kTimeout);
  EXPECT_EQ(port.bus_state(), CanBusState::kErrorWarning);

  ASSERT_TRUE(injector.SendError(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE));
  EXPECT_EQ(port.Receive(got, kPatience), CanStatus::kErrorPassive);
  EXPECT_EQ(port.bus_state(), CanBusState::kErrorPassive);

  ASSERT_TRUE(injector.SendError(CAN_ERR_BUSOFF));
  EXPECT_EQ(port.Receive(got, kPatience), CanStatus::kBusOff);
  EXPECT_EQ(port.bus_state(), CanBusState::kBusOff);

  ASSERT_TRUE(injector.SendError(CAN_ERR_RESTARTED));
  EXPECT_EQ(port.Receive(got, milliseconds{50}), CanStatus::kTimeout);
  EXPECT_EQ(port.bus_state(), CanBusState::kErrorActive);

  const CanPortCounters counters = port.counters();
  EXPECT_EQ(counters.error_frames, 4U);
  EXPECT_EQ(counters.error_passive_events, 1U);
  EXPECT_EQ(counters.bus_off_events, 1U);
  EXPECT_EQ(counters.restarts, 1U);
  EXPECT_EQ(counters.frames_received, 0U);
}

TEST(SocketCanPort, DataFrameAfterAnErrorFrameIsStillDelivered) {
  RawInjector injector(kBus);
  ASSERT_TRUE(injector.ok());
  SocketCanPort sender(kBus);
  SocketCanPort port(kBus);
  ASSERT_TRUE(injector.SendError(CAN_ERR_PROT));
  ASSERT_EQ(sender.Send(Frame(0x321)), CanStatus::kOk);
  CanFrame got;
  ASSERT_EQ(port.Receive(got, kPatience), CanStatus::kOk);
  EXPECT_EQ(got.id, 0x321U);
  EXPECT_EQ(port.counters().error_frames, 1U);
}

TEST(SocketCanPort, FloodingAnUnreadSocketCountsDroppedFrames) {
  SocketCanPort sender(kBus);
  SocketCanPort slow(kBus);
  int sent = 0;
  for (int i = 0; i < 20000 && sent < 5000; ++i) {
    if (sender.Send(Frame(0x200)) == CanStatus::kOk) {
      ++sent;
    }
  }
  ASSERT_EQ(sent, 5000);
  // The kernel stamps each frame it queues with the socket's drop count at that moment: the
  // frames queued before the buffer filled carry no drops, the first one queued after the
  // drain carries them all.
  CanFrame got;
  ASSERT_EQ(slow.Receive(got, kPatience), CanStatus::kOk);
  std::uint64_t received = 1;
  while (slow.Receive(got, nanoseconds::zero()) == CanStatus::kOk) {
    ++received;
  }
  EXPECT_LT(received, 5000U);
  ASSERT_EQ(sender.Send(Frame(0x201)), CanStatus::kOk);
  ASSERT_EQ(slow.Receive(got, kPatience), CanStatus::kOk);
  EXPECT_EQ(got.id, 0x201U);
  EXPECT_EQ(slow.counters().dropped_frames + received, 5000U)
      << "every frame was either received or counted as dropped";
}

TEST(SocketCanPort, MissingInterfaceIsASetupErrorNamingIt) {
  try {
    SocketCanPort port("vcan9");
    FAIL() << "opened a missing interface";
  } catch (const CanSetupError& error) {
    EXPECT_NE(std::string(error.what()).find("'vcan9'"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("no such network interface"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(SocketCanPort("lo"), CanSetupError);  // exists, but is not a CAN interface
  EXPECT_THROW(SocketCanPort(""), CanSetupError);
}

TEST(SocketCanPort, InvalidFramesAreRefused) {
  SocketCanPort port(kBus);
  EXPECT_EQ(port.Send(Frame(0x800)), CanStatus::kInvalidFrame);
  CanFrame frame = Frame(0x1);
  frame.dlc = 9;
  EXPECT_EQ(port.Send(frame), CanStatus::kInvalidFrame);
}

TEST(SocketCanPort, MoveOnlyAndClosesItsSocket) {
  static_assert(!std::is_copy_constructible_v<SocketCanPort>);
  static_assert(std::is_nothrow_move_constructible_v<SocketCanPort>);
  int fd = -1;
  {
    SocketCanPort first(kBus);
    fd = first.native_handle();
    ASSERT_GE(fd, 0);
    SocketCanPort second = std::move(first);
    EXPECT_EQ(second.native_handle(), fd);
    CanFrame got;
    EXPECT_EQ(first.Receive(got, nanoseconds::zero()), CanStatus::kClosed);  // NOLINT: moved
    EXPECT_EQ(first.Send(Frame(1)), CanStatus::kClosed);
    EXPECT_EQ(fcntl(fd, F_GETFD), FD_CLOEXEC);
  }
  EXPECT_EQ(fcntl(fd, F_GETFD), -1) << "the socket was not closed";
}

}  // namespace
}  // namespace teleop::can

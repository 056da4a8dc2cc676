#include "teleop/can/socket_can_port.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <utility>

#include "teleop/core/unique_fd.hpp"

namespace teleop::can {

namespace {

std::string ErrnoText(int error_number) { return std::strerror(error_number); }

[[noreturn]] void ThrowSetup(const std::string& interface_name, const std::string& what,
                             int error_number) {
  std::string message = "CAN interface '" + interface_name + "': " + what;
  if (error_number != 0) {
    message += ": " + ErrnoText(error_number);
  }
  throw CanSetupError(message);
}

std::vector<can_filter> ToKernelFilters(std::span<const CanFilter> filters) {
  std::vector<can_filter> kernel;
  kernel.reserve(filters.size());
  for (const CanFilter& filter : filters) {
    // The format flag is always compared; remote frames never pass (the rtr flag is in the mask
    // and 0 in the id).
    const canid_t id_bits = filter.extended ? (filter.id & CAN_EFF_MASK) | CAN_EFF_FLAG
                                            : filter.id & CAN_SFF_MASK;
    const canid_t mask_bits = (filter.mask & (filter.extended ? CAN_EFF_MASK : CAN_SFF_MASK)) |
                              CAN_EFF_FLAG | CAN_RTR_FLAG;
    kernel.push_back(can_filter{id_bits, mask_bits});
  }
  return kernel;
}

int SetFilters(int fd, std::span<const CanFilter> filters) noexcept {
  try {
    const std::vector<can_filter> kernel = ToKernelFilters(filters);
    // An empty filter list receives nothing, matching the CanPort contract.
    const void* data = kernel.empty() ? nullptr : kernel.data();
    const auto size = static_cast<socklen_t>(kernel.size() * sizeof(can_filter));
    return setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, data, size) == 0 ? 0 : errno;
  } catch (...) {
    return ENOMEM;
  }
}

timespec ToTimespec(std::chrono::nanoseconds duration) noexcept {
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(duration);
  timespec spec{};
  spec.tv_sec = static_cast<time_t>(seconds.count());
  spec.tv_nsec = static_cast<long>((duration - seconds).count());
  return spec;
}

std::chrono::nanoseconds MonotonicNow() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return std::chrono::seconds{now.tv_sec} + std::chrono::nanoseconds{now.tv_nsec};
}

}  // namespace

ErrorFrameInfo DecodeErrorFrame(std::uint32_t error_class, const std::array<std::uint8_t, 8>& data,
                                CanBusState previous) noexcept {
  ErrorFrameInfo info;
  info.state = previous;
  if ((error_class & CAN_ERR_CRTL) != 0U) {
    const std::uint8_t controller = data[1];
    if ((controller & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) != 0U) {
      info.controller_overflow = true;
    }
    // The most severe condition named in the frame wins.
    if ((controller & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U) {
      info.state = CanBusState::kErrorPassive;
    } else if ((controller & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0U) {
      info.state = CanBusState::kErrorWarning;
    } else if ((controller & CAN_ERR_CRTL_ACTIVE) != 0U) {
      info.state = CanBusState::kErrorActive;
    }
  }
  if ((error_class & (CAN_ERR_PROT | CAN_ERR_ACK | CAN_ERR_TRX | CAN_ERR_BUSERROR |
                      CAN_ERR_LOSTARB | CAN_ERR_TX_TIMEOUT)) != 0U) {
    info.bus_error = true;
  }
  if ((error_class & CAN_ERR_RESTARTED) != 0U) {
    info.restarted = true;
    info.state = CanBusState::kErrorActive;
  }
  if ((error_class & CAN_ERR_BUSOFF) != 0U) {
    info.bus_off = true;
    info.state = CanBusState::kBusOff;
  }
  if ((error_class & CAN_ERR_CNT) != 0U) {
    info.tx_error_count = data[6];
    info.rx_error_count = data[7];
  }
  return info;
}

void CountErrorClasses(std::uint32_t error_class, CanErrorClassCounts& counts) noexcept {
  const auto count = [error_class](std::uint32_t bit, std::uint64_t& counter) {
    if ((error_class & bit) != 0U) ++counter;
  };
  count(CAN_ERR_TX_TIMEOUT, counts.tx_timeout);
  count(CAN_ERR_LOSTARB, counts.lost_arbitration);
  count(CAN_ERR_CRTL, counts.controller);
  count(CAN_ERR_PROT, counts.protocol);
  count(CAN_ERR_TRX, counts.transceiver);
  count(CAN_ERR_ACK, counts.no_ack);
  count(CAN_ERR_BUSOFF, counts.bus_off);
  count(CAN_ERR_BUSERROR, counts.bus_error);
  count(CAN_ERR_RESTARTED, counts.restarted);
}

SocketCanPort::SocketCanPort(std::string interface_name, const SocketCanOptions& options)
    : interface_name_(std::move(interface_name)) {
  if (interface_name_.empty() || interface_name_.size() >= IFNAMSIZ) {
    ThrowSetup(interface_name_, "not a valid interface name", 0);
  }
  UniqueFd socket_fd{socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW)};
  if (!socket_fd.valid()) {
    const int error_number = errno;
    ThrowSetup(interface_name_,
               "cannot open a raw CAN socket (does this kernel have SocketCAN? load the can and "
               "can-raw modules)",
               error_number);
  }
  // The socket is this object's only once it is set up: a throw below closes it.
  const int fd = socket_fd.get();
  const auto fail = [this](const std::string& what, int error_number) {
    ThrowSetup(interface_name_, what, error_number);
  };

  const unsigned index = if_nametoindex(interface_name_.c_str());
  if (index == 0) {
    fail("no such network interface (create it, e.g. 'ip link add dev " + interface_name_ +
             " type vcan && ip link set up " + interface_name_ + "')",
         0);
  }

  const can_err_mask_t error_mask = CAN_ERR_MASK;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &error_mask, sizeof(error_mask)) != 0) {
    fail("cannot enable error frames (CAN_RAW_ERR_FILTER)", errno);
  }
  const int own = options.receive_own_frames ? 1 : 0;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof(own)) != 0) {
    fail("cannot set CAN_RAW_RECV_OWN_MSGS", errno);
  }
  const int error_number = options.filters.empty() ? SetFilters(fd, AcceptAll())
                                                   : SetFilters(fd, options.filters);
  if (error_number != 0) {
    fail("cannot set the receive filters (CAN_RAW_FILTER)", error_number);
  }
  if (options.receive_buffer_bytes < 0) {
    fail("the receive buffer size is negative", 0);
  }
  if (options.receive_buffer_bytes > 0 &&
      setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &options.receive_buffer_bytes,
                 sizeof(options.receive_buffer_bytes)) != 0 &&
      setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &options.receive_buffer_bytes,
                 sizeof(options.receive_buffer_bytes)) != 0) {
    fail("cannot set the receive buffer (SO_RCVBUF)", errno);
  }
  const int on = 1;
  if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) != 0) {
    fail("cannot enable kernel receive timestamps (SO_TIMESTAMPNS)", errno);
  }
  if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) != 0) {
    fail("cannot enable the dropped-frame count (SO_RXQ_OVFL)", errno);
  }

  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(index);
  if (bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    fail("cannot bind a raw CAN socket (is it a CAN interface?)", errno);
  }
  fd_ = std::move(socket_fd);
}

SocketCanPort::~SocketCanPort() = default;

SocketCanPort::SocketCanPort(SocketCanPort&& other) noexcept
    : interface_name_(std::move(other.interface_name_)),
      fd_(std::move(other.fd_)),
      state_(other.state_.load()),
      frames_sent_(other.frames_sent_.load()),
      last_errno_(other.last_errno_.load()),
      receive_counters_(other.receive_counters_),
      kernel_drop_count_(other.kernel_drop_count_) {}

SocketCanPort& SocketCanPort::operator=(SocketCanPort&& other) noexcept {
  if (this != &other) {
    interface_name_ = std::move(other.interface_name_);
    fd_ = std::move(other.fd_);
    state_ = other.state_.load();
    frames_sent_ = other.frames_sent_.load();
    last_errno_ = other.last_errno_.load();
    receive_counters_ = other.receive_counters_;
    kernel_drop_count_ = other.kernel_drop_count_;
  }
  return *this;
}

void SocketCanPort::Close() noexcept { fd_.Reset(); }

CanPortCounters SocketCanPort::counters() const noexcept {
  CanPortCounters counters = receive_counters_;
  counters.frames_sent = frames_sent_.load(std::memory_order_relaxed);
  return counters;
}

CanStatus SocketCanPort::IoError(int error_number) noexcept {
  last_errno_.store(error_number, std::memory_order_relaxed);
  return CanStatus::kIoError;
}

CanStatus SocketCanPort::Send(const CanFrame& frame) noexcept {
  if (!fd_.valid()) {
    return CanStatus::kClosed;
  }
  if (!frame.IsValid()) {
    return CanStatus::kInvalidFrame;
  }
  can_frame raw{};
  raw.can_id = frame.extended ? (frame.id | CAN_EFF_FLAG) : frame.id;
  raw.len = frame.dlc;
  std::memcpy(raw.data, frame.data.data(), frame.dlc);
  const ssize_t written = ::send(fd_.get(), &raw, sizeof(raw), MSG_DONTWAIT);
  if (written == static_cast<ssize_t>(sizeof(raw))) {
    frames_sent_.fetch_add(1, std::memory_order_relaxed);
    return CanStatus::kOk;
  }
  if (written >= 0) {
    return IoError(EIO);
  }
  const int error_number = errno;
  if (error_number == EAGAIN || error_number == ENOBUFS) {
    // ENOBUFS: the interface's transmit queue is full; a bus-off controller stops taking frames.
    return bus_state() == CanBusState::kBusOff ? CanStatus::kBusOff : CanStatus::kWouldBlock;
  }
  if (error_number == ENETDOWN && bus_state() == CanBusState::kBusOff) {
    return CanStatus::kBusOff;
  }
  return IoError(error_number);
}

CanStatus SocketCanPort::ReadOne(CanFrame& frame) noexcept {
  can_frame raw{};
  iovec vector{&raw, sizeof(raw)};
  // Room for the timestamp and the drop count.
  alignas(cmsghdr) std::array<unsigned char, CMSG_SPACE(sizeof(timespec)) +
                                                 CMSG_SPACE(sizeof(std::uint32_t))>
      control{};
  msghdr message{};
  message.msg_iov = &vector;
  message.msg_iovlen = 1;
  message.msg_control = control.data();
  message.msg_controllen = control.size();

  const ssize_t got = ::recvmsg(fd_.get(), &message, MSG_DONTWAIT);
  if (got < 0) {
    const int error_number = errno;
    if (error_number == EAGAIN || error_number == EINTR) {
      return CanStatus::kWouldBlock;
    }
    return IoError(error_number);
  }
  if (got != static_cast<ssize_t>(sizeof(raw))) {
    return IoError(EPROTO);  // a CAN FD frame or a truncated read: not on a classic CAN bus
  }

  std::chrono::nanoseconds stamp{0};
  for (cmsghdr* header = CMSG_FIRSTHDR(&message); header != nullptr;
       header = CMSG_NXTHDR(&message, header)) {
    if (header->cmsg_level != SOL_SOCKET) {
      continue;
    }
    if (header->cmsg_type == SO_TIMESTAMPNS) {
      timespec spec{};
      std::memcpy(&spec, CMSG_DATA(header), sizeof(spec));
      stamp = std::chrono::seconds{spec.tv_sec} + std::chrono::nanoseconds{spec.tv_nsec};
    } else if (header->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(header), sizeof(drops));
      // The kernel reports a running total for the socket.
      receive_counters_.dropped_frames += drops - kernel_drop_count_;
      kernel_drop_count_ = drops;
    }
  }

  if ((raw.can_id & CAN_ERR_FLAG) != 0U) {
    ++receive_counters_.error_frames;
    std::array<std::uint8_t, 8> data{};
    std::memcpy(data.data(), raw.data, data.size());
    const CanBusState previous = state_.load(std::memory_order_relaxed);
    const ErrorFrameInfo info = DecodeErrorFrame(raw.can_id & CAN_ERR_MASK, data, previous);
    CountErrorClasses(raw.can_id & CAN_ERR_MASK, receive_counters_.error_classes);
    state_.store(info.state, std::memory_order_relaxed);
    if (info.restarted) {
      ++receive_counters_.restarts;
    }
    if (info.state != previous) {
      if (info.state == CanBusState::kErrorWarning) {
        ++receive_counters_.error_warning_events;
      }
      if (info.state == CanBusState::kBusOff) {
        ++receive_counters_.bus_off_events;
        return CanStatus::kBusOff;
      }
      if (info.state == CanBusState::kErrorPassive) {
        ++receive_counters_.error_passive_events;
        return CanStatus::kErrorPassive;
      }
    }
    return CanStatus::kTimeout;  // nothing to report: the caller keeps waiting
  }
  if ((raw.can_id & CAN_RTR_FLAG) != 0U) {
    return CanStatus::kTimeout;  // remote frames are not used on this bus
  }

  frame.extended = (raw.can_id & CAN_EFF_FLAG) != 0U;
  frame.id = raw.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  frame.dlc = raw.len > CanFrame::kMaxDlc ? static_cast<std::uint8_t>(CanFrame::kMaxDlc) : raw.len;
  frame.data = {};
  std::memcpy(frame.data.data(), raw.data, frame.dlc);
  frame.receive_time = stamp;
  ++receive_counters_.frames_received;
  return CanStatus::kOk;
}

CanStatus SocketCanPort::Receive(CanFrame& frame, std::chrono::nanoseconds timeout) noexcept {
  if (!fd_.valid()) {
    return CanStatus::kClosed;
  }
  // A poll without waiting reads the clock never: a loop that drains its socket every cycle
  // pays one system call per frame, not three.
  if (timeout <= std::chrono::nanoseconds::zero()) {
    for (;;) {
      const CanStatus status = ReadOne(frame);
      if (status != CanStatus::kTimeout) {
        return status;
      }
    }
  }
  // Bounded so that the deadline cannot overflow (a day is "forever" for a CAN receive).
  const std::chrono::nanoseconds deadline =
      MonotonicNow() + std::min(timeout, std::chrono::nanoseconds{std::chrono::hours{24}});
  for (;;) {
    const CanStatus status = ReadOne(frame);
    if (status != CanStatus::kWouldBlock && status != CanStatus::kTimeout) {
      return status;
    }
    if (status == CanStatus::kWouldBlock) {
      const std::chrono::nanoseconds remaining = deadline - MonotonicNow();
      if (remaining <= std::chrono::nanoseconds::zero()) {
        return timeout <= std::chrono::nanoseconds::zero() ? CanStatus::kWouldBlock
                                                           : CanStatus::kTimeout;
      }
      pollfd entry{fd_.get(), POLLIN, 0};
      const timespec wait = ToTimespec(remaining);
      const int ready = ::ppoll(&entry, 1, &wait, nullptr);
      if (ready < 0 && errno != EINTR) {
        return IoError(errno);
      }
      if (ready > 0 && (entry.revents & (POLLERR | POLLNVAL)) != 0) {
        return IoError((entry.revents & POLLNVAL) != 0 ? EBADF : EIO);
      }
    }
    // An error frame with nothing to report, or poll said ready: read again.
  }
}

CanStatus SocketCanPort::SetReceiveFilters(std::span<const CanFilter> filters) noexcept {
  if (!fd_.valid()) {
    return CanStatus::kClosed;
  }
  const int error_number = SetFilters(fd_.get(), filters);
  return error_number == 0 ? CanStatus::kOk : IoError(error_number);
}

}  // namespace teleop::can

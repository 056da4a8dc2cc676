#pragma once
/// @file
/// SocketCanPort: a CanPort on a Linux SocketCAN interface (can0, vcan0, ...) through a raw
/// CAN socket: kernel receive filters (CAN_RAW_FILTER), error frames enabled
/// (CAN_RAW_ERR_FILTER) and decoded into the controller state, non-blocking I/O with ppoll
/// for the timeout, kernel receive timestamps (SO_TIMESTAMPNS) and the kernel's count of
/// dropped frames (SO_RXQ_OVFL).

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "teleop/can/can_port.hpp"
#include "teleop/core/unique_fd.hpp"

namespace teleop::can {

struct SocketCanOptions {
  /// Receive filters; empty means accept every frame.
  std::vector<CanFilter> filters;
  /// Also receive the frames this socket sent (CAN_RAW_RECV_OWN_MSGS). Other sockets on the
  /// same interface see them regardless (the kernel's local loopback stays on).
  bool receive_own_frames = false;
  /// The socket's receive buffer in bytes (SO_RCVBUFFORCE where the process may, else
  /// SO_RCVBUF, which the kernel caps at net.core.rmem_max); 0 keeps the kernel's default.
  /// A node that reads every frame of a busy bus needs room for the frames that arrive while
  /// it is descheduled: each frame takes about 1 KiB of buffer.
  int receive_buffer_bytes = 0;
};

/// What one SocketCAN error frame says. Pure data, decoded by DecodeErrorFrame().
struct ErrorFrameInfo {
  /// The controller state after this error frame.
  CanBusState state = CanBusState::kErrorActive;
  bool bus_off = false;
  bool restarted = false;
  /// The controller lost received frames (its own receive overflow).
  bool controller_overflow = false;
  /// A bus error: protocol violation, missing ACK, transceiver fault, arbitration lost or a
  /// transmit timeout.
  bool bus_error = false;
  /// Transmit / receive error counters when the frame carries them (CAN_ERR_CNT), else 0.
  std::uint8_t tx_error_count = 0;
  std::uint8_t rx_error_count = 0;
};

/// Decodes a SocketCAN error frame (linux/can/error.h): `error_class` is the can_id with the
/// error flag removed, `data` its 8 bytes, `previous` the state before it. Pure, real-time safe.
[[nodiscard]] ErrorFrameInfo DecodeErrorFrame(std::uint32_t error_class,
                                              const std::array<std::uint8_t, 8>& data,
                                              CanBusState previous) noexcept;

/// Adds one error frame whose error id (without CAN_ERR_FLAG) is `error_class` to `counts`,
/// one count per class it names. Pure.
void CountErrorClasses(std::uint32_t error_class, CanErrorClassCounts& counts) noexcept;

/// Send and Receive may be called from two threads (one each); the other calls belong to the
/// receiving thread, except bus_state() and last_errno(), which any thread may read.
class SocketCanPort final : public CanPort {
 public:
  /// Opens a raw CAN socket bound to `interface_name`. Throws CanSetupError naming the
  /// interface when the kernel has no SocketCAN, the interface does not exist or is not a CAN
  /// interface, or a socket option is refused.
  explicit SocketCanPort(std::string interface_name, const SocketCanOptions& options = {});
  ~SocketCanPort() override;
  SocketCanPort(SocketCanPort&& other) noexcept;
  SocketCanPort& operator=(SocketCanPort&& other) noexcept;
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  CanStatus Send(const CanFrame& frame) noexcept override;
  CanStatus Receive(CanFrame& frame, std::chrono::nanoseconds timeout) noexcept override;
  CanStatus SetReceiveFilters(std::span<const CanFilter> filters) noexcept override;
  [[nodiscard]] CanBusState bus_state() const noexcept override {
    return state_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] CanPortCounters counters() const noexcept override;
  [[nodiscard]] int last_errno() const noexcept override {
    return last_errno_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::string_view name() const noexcept override { return interface_name_; }

  /// Closes the socket now; later calls return kClosed.
  void Close() noexcept;
  [[nodiscard]] bool is_open() const noexcept { return fd_.valid(); }
  /// The socket, for callers that multiplex several ports with poll (POLLIN means Receive
  /// has something: a frame or an error frame).
  [[nodiscard]] int native_handle() const noexcept { return fd_.get(); }

 private:
  CanStatus IoError(int error_number) noexcept;
  /// Reads one frame that is ready. kOk for a data frame, kWouldBlock when nothing was
  /// there, kBusOff / kErrorPassive for such a transition, kTimeout for an error frame that
  /// changed nothing reportable (the caller goes on waiting).
  CanStatus ReadOne(CanFrame& frame) noexcept;

  std::string interface_name_;
  UniqueFd fd_;
  // Send may run on another thread than Receive: what both touch is atomic. The receive-side
  // counters are written by the receiving thread only.
  std::atomic<CanBusState> state_{CanBusState::kErrorActive};
  std::atomic<std::uint64_t> frames_sent_{0};
  std::atomic<int> last_errno_{0};
  CanPortCounters receive_counters_{};  // frames_sent unused here
  std::uint32_t kernel_drop_count_ = 0;
};

}  // namespace teleop::can

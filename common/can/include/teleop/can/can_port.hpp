#pragma once
/// @file
/// CanPort: one node's connection to a CAN bus. Two implementations: SocketCanPort (Linux raw
/// sockets) and InProcessCanPort (an in-process bus for tests and the simulated run). Code
/// that talks CAN takes a CanPort& and cannot tell them apart.
///
/// All calls on the I/O path are noexcept and return a CanStatus (error tier 3); opening a
/// port that cannot be opened is a setup error and throws CanSetupError (tier 2).

#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "teleop/can/can_frame.hpp"
#include "teleop/core/setup_error.hpp"

namespace teleop::can {

/// The result of a CanPort call.
enum class CanStatus : std::uint8_t {
  kOk,            ///< The frame was sent or received.
  kTimeout,       ///< Receive: nothing arrived within a positive timeout.
  kWouldBlock,    ///< Receive with a zero timeout found nothing; Send found the queue full.
  kBusOff,        ///< The controller went bus-off (reported once, on the transition).
  kErrorPassive,  ///< The controller went error-passive (reported once, on the transition).
  kClosed,        ///< The port was moved from or closed.
  kIoError,       ///< The operating system refused the call; see CanPort::last_errno().
  kInvalidFrame,  ///< Send: the frame's id or dlc is out of range.
};

[[nodiscard]] std::string_view ToString(CanStatus status) noexcept;

/// The fault-confinement state of the node's CAN controller (ISO 11898-1).
enum class CanBusState : std::uint8_t {
  kErrorActive,   ///< Normal operation.
  kErrorWarning,  ///< An error counter passed 96.
  kErrorPassive,  ///< An error counter passed 127: the node may only send passive error flags.
  kBusOff,        ///< The transmit error counter passed 255: the node is off the bus.
};

[[nodiscard]] std::string_view ToString(CanBusState state) noexcept;

/// A receive filter with the kernel's semantics: a frame passes when
/// `(frame.id & mask) == (id & mask)` and its format (standard/extended) equals `extended`.
/// A port with several filters receives a frame that passes any of them.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;

  /// Exactly one standard id.
  [[nodiscard]] static constexpr CanFilter Standard(std::uint32_t standard_id) noexcept {
    return {standard_id, CanFrame::kMaxStandardId, false};
  }
};

/// Whether `frame` passes `filter` (the rule above). Pure; used by the in-process bus and by
/// tests.
[[nodiscard]] bool Passes(const CanFilter& filter, const CanFrame& frame) noexcept;
/// Whether `frame` passes any of `filters`.
[[nodiscard]] bool PassesAny(std::span<const CanFilter> filters, const CanFrame& frame) noexcept;

/// Error frames by the classes their error id names (linux/can/error.h, CAN_ERR_*); one frame
/// may name several classes.
struct CanErrorClassCounts {
  std::uint64_t tx_timeout = 0;        ///< CAN_ERR_TX_TIMEOUT
  std::uint64_t lost_arbitration = 0;  ///< CAN_ERR_LOSTARB
  std::uint64_t controller = 0;        ///< CAN_ERR_CRTL: warning/passive/active, overflows
  std::uint64_t protocol = 0;          ///< CAN_ERR_PROT: bit, form, stuff errors
  std::uint64_t transceiver = 0;       ///< CAN_ERR_TRX
  std::uint64_t no_ack = 0;            ///< CAN_ERR_ACK: nobody acknowledged a sent frame
  std::uint64_t bus_off = 0;           ///< CAN_ERR_BUSOFF
  std::uint64_t bus_error = 0;         ///< CAN_ERR_BUSERROR
  std::uint64_t restarted = 0;         ///< CAN_ERR_RESTARTED
};

/// Counters a port keeps since it was opened.
struct CanPortCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;
  /// Error frames seen (SocketCAN) or error states injected (in-process).
  std::uint64_t error_frames = 0;
  CanErrorClassCounts error_classes;
  /// Changes of the controller state into error-warning, error-passive and bus-off.
  std::uint64_t error_warning_events = 0;
  std::uint64_t bus_off_events = 0;
  std::uint64_t error_passive_events = 0;
  /// Controller restarts after bus-off.
  std::uint64_t restarts = 0;
  /// Frames lost because a receive queue was full (kernel socket buffer or in-process queue).
  std::uint64_t dropped_frames = 0;
};

/// A bad setup: a missing or unusable interface, no SocketCAN in the kernel. The message names
/// the interface.
class CanSetupError : public SetupError {
 public:
  using SetupError::SetupError;
};

/// One node on a CAN bus. Move-only; an implementation closes itself in its destructor.
/// Send and Receive may run on two threads (one each); see each implementation for the rest.
class CanPort {
 public:
  virtual ~CanPort() = default;

  /// Queues `frame` for sending without blocking. kOk, kWouldBlock (transmit queue full),
  /// kBusOff (the controller is off the bus), kInvalidFrame, kClosed, kIoError.
  /// Real-time safe for SocketCanPort (one non-blocking system call).
  virtual CanStatus Send(const CanFrame& frame) noexcept = 0;

  /// Waits up to `timeout` for a frame that passes the port's filters and writes it, with its
  /// receive timestamp, to `frame`. A zero timeout polls: kWouldBlock when nothing is there.
  /// Error frames are decoded into bus_state(); a transition to bus-off or error-passive is
  /// returned once as kBusOff / kErrorPassive (`frame` untouched). Other results: kOk,
  /// kTimeout, kClosed, kIoError.
  virtual CanStatus Receive(CanFrame& frame, std::chrono::nanoseconds timeout) noexcept = 0;

  /// Replaces the port's receive filters. An empty span receives nothing; use AcceptAll() to
  /// receive everything. Not real-time safe (may allocate): set filters before the loop runs.
  virtual CanStatus SetReceiveFilters(std::span<const CanFilter> filters) noexcept = 0;

  /// The controller state as last reported.
  [[nodiscard]] virtual CanBusState bus_state() const noexcept = 0;
  [[nodiscard]] virtual CanPortCounters counters() const noexcept = 0;
  /// The errno of the last kIoError, 0 if none.
  [[nodiscard]] virtual int last_errno() const noexcept = 0;
  /// The interface or node name, for messages.
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;

  /// Filters that accept every standard and every extended frame.
  [[nodiscard]] static std::span<const CanFilter> AcceptAll() noexcept;

 protected:
  CanPort() = default;
  CanPort(CanPort&&) noexcept = default;
  CanPort& operator=(CanPort&&) noexcept = default;
  CanPort(const CanPort&) = delete;
  CanPort& operator=(const CanPort&) = delete;
};

}  // namespace teleop::can

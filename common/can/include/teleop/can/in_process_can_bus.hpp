#pragma once
/// @file
/// An in-process CAN bus: ports attached to one InProcessCanBus see each other's frames, as
/// nodes on one wire do. For unit tests and the default simulated run. Thread-safe: each port
/// may be used from its own thread. A frame sent by one port is offered to every other port;
/// a port keeps the frames that pass its filters in a bounded queue (full: the frame is
/// dropped and counted). Error states can be injected per port to test the reactions to
/// bus-off and error-passive.
///
/// Not real-time safe in the strict sense (a mutex per port, a condition variable to wait),
/// but it does not allocate after Attach().

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "teleop/can/can_port.hpp"

namespace teleop::can {

class InProcessCanBus;

/// A node on an InProcessCanBus. Move-only; detaches itself in its destructor.
class InProcessCanPort final : public CanPort {
 public:
  ~InProcessCanPort() override;
  InProcessCanPort(InProcessCanPort&& other) noexcept;
  InProcessCanPort& operator=(InProcessCanPort&& other) noexcept;
  InProcessCanPort(const InProcessCanPort&) = delete;
  InProcessCanPort& operator=(const InProcessCanPort&) = delete;

  CanStatus Send(const CanFrame& frame) noexcept override;
  CanStatus Receive(CanFrame& frame, std::chrono::nanoseconds timeout) noexcept override;
  CanStatus SetReceiveFilters(std::span<const CanFilter> filters) noexcept override;
  [[nodiscard]] CanBusState bus_state() const noexcept override;
  [[nodiscard]] CanPortCounters counters() const noexcept override;
  [[nodiscard]] int last_errno() const noexcept override { return 0; }
  [[nodiscard]] std::string_view name() const noexcept override;

  /// Puts this node's controller into `state`, as an error frame would. A change to
  /// kBusOff or kErrorPassive is reported once by the next Receive; while kBusOff, Send
  /// returns kBusOff and the node receives nothing. Going from kBusOff to kErrorActive counts
  /// as a restart.
  void InjectBusState(CanBusState state) noexcept;

  /// Detaches from the bus now; later calls return kClosed.
  void Close() noexcept;

 private:
  friend class InProcessCanBus;
  struct Node;
  InProcessCanPort(std::shared_ptr<InProcessCanBus> bus, std::shared_ptr<Node> node) noexcept;

  std::shared_ptr<InProcessCanBus> bus_;
  std::shared_ptr<Node> node_;
};

struct InProcessCanBusOptions {
  /// The clock that stamps received frames (see CanFrame::receive_time). Default: the
  /// system clock, as the kernel stamps SocketCAN frames. Tests inject a simulated clock.
  std::function<std::chrono::nanoseconds()> clock;
};

/// The bus. Create it with Create() (ports share ownership of it), then Attach() nodes.
class InProcessCanBus : public std::enable_shared_from_this<InProcessCanBus> {
 public:
  [[nodiscard]] static std::shared_ptr<InProcessCanBus> Create(InProcessCanBusOptions options = {});
  ~InProcessCanBus();
  InProcessCanBus(const InProcessCanBus&) = delete;
  InProcessCanBus& operator=(const InProcessCanBus&) = delete;

  /// A new node named `name` that receives everything until filters are set, keeping at most
  /// `queue_capacity` frames (> 0).
  [[nodiscard]] InProcessCanPort Attach(std::string name, std::size_t queue_capacity = 256);

  /// Number of attached ports.
  [[nodiscard]] std::size_t port_count() const;

 private:
  friend class InProcessCanPort;
  struct Impl;
  explicit InProcessCanBus(InProcessCanBusOptions options);
  void Deliver(const InProcessCanPort::Node* sender, const CanFrame& frame) noexcept;
  void Detach(const InProcessCanPort::Node* node) noexcept;

  std::unique_ptr<Impl> impl_;
};

}  // namespace teleop::can

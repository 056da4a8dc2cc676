#include "teleop/can/in_process_can_bus.hpp"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <utility>
#include <vector>

#include "teleop/core/demand.hpp"

namespace teleop::can {

// One node's state, shared by its port and the bus. Everything below `mutex` is guarded by it.
struct InProcessCanPort::Node {
  Node(std::string node_name, std::size_t capacity) : name(std::move(node_name)), queue(capacity) {
    filters.assign(CanPort::AcceptAll().begin(), CanPort::AcceptAll().end());
  }

  const std::string name;
  mutable std::mutex mutex;
  std::condition_variable arrived;
  std::vector<CanFrame> queue;  // ring buffer of fixed capacity
  std::size_t head = 0;         // index of the oldest frame
  std::size_t size = 0;
  std::vector<CanFilter> filters;
  CanBusState state = CanBusState::kErrorActive;
  bool state_report_pending = false;
  bool closed = false;
  CanPortCounters counters{};
};

struct InProcessCanBus::Impl {
  std::function<std::chrono::nanoseconds()> clock;
  mutable std::mutex mutex;  // guards `nodes`; taken before any node's mutex
  std::vector<std::shared_ptr<InProcessCanPort::Node>> nodes;
};

namespace {
std::chrono::nanoseconds SystemClockNow() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::system_clock::now().time_since_epoch());
}
}  // namespace

std::shared_ptr<InProcessCanBus> InProcessCanBus::Create(InProcessCanBusOptions options) {
  return std::shared_ptr<InProcessCanBus>(new InProcessCanBus(std::move(options)));
}

InProcessCanBus::InProcessCanBus(InProcessCanBusOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->clock = options.clock ? std::move(options.clock) : SystemClockNow;
}

InProcessCanBus::~InProcessCanBus() = default;

InProcessCanPort InProcessCanBus::Attach(std::string name, std::size_t queue_capacity) {
  TELEOP_DEMAND(queue_capacity > 0, "an in-process CAN port needs a receive queue");
  auto node = std::make_shared<InProcessCanPort::Node>(std::move(name), queue_capacity);
  {
    const std::lock_guard lock(impl_->mutex);
    impl_->nodes.push_back(node);
  }
  return InProcessCanPort(shared_from_this(), std::move(node));
}

std::size_t InProcessCanBus::port_count() const {
  const std::lock_guard lock(impl_->mutex);
  return impl_->nodes.size();
}

void InProcessCanBus::Deliver(const InProcessCanPort::Node* sender, const CanFrame& frame) noexcept {
  CanFrame stamped = frame;
  stamped.receive_time = impl_->clock();
  for (std::size_t i = stamped.dlc; i < CanFrame::kMaxDlc; ++i) {
    stamped.data[i] = 0;
  }
  const std::lock_guard bus_lock(impl_->mutex);
  for (const auto& node : impl_->nodes) {
    if (node.get() == sender) {
      continue;
    }
    std::unique_lock lock(node->mutex);
    if (node->closed || node->state == CanBusState::kBusOff || !PassesAny(node->filters, stamped)) {
      continue;
    }
    if (node->size == node->queue.size()) {
      ++node->counters.dropped_frames;
      continue;
    }
    node->queue[(node->head + node->size) % node->queue.size()] = stamped;
    ++node->size;
    lock.unlock();
    node->arrived.notify_one();
  }
}

void InProcessCanBus::Detach(const InProcessCanPort::Node* node) noexcept {
  const std::lock_guard lock(impl_->mutex);
  std::erase_if(impl_->nodes, [node](const auto& entry) { return entry.get() == node; });
}

InProcessCanPort::InProcessCanPort(std::shared_ptr<InProcessCanBus> bus,
                                   std::shared_ptr<Node> node) noexcept
    : bus_(std::move(bus)), node_(std::move(node)) {}

InProcessCanPort::~InProcessCanPort() { Close(); }

InProcessCanPort::InProcessCanPort(InProcessCanPort&& other) noexcept
    : bus_(std::move(other.bus_)), node_(std::move(other.node_)) {}

InProcessCanPort& InProcessCanPort::operator=(InProcessCanPort&& other) noexcept {
  if (this != &other) {
    Close();
    bus_ = std::move(other.bus_);
    node_ = std::move(other.node_);
  }
  return *this;
}

void InProcessCanPort::Close() noexcept {
  if (!node_) {
    return;
  }
  {
    const std::lock_guard lock(node_->mutex);
    node_->closed = true;
  }
  node_->arrived.notify_all();
  bus_->Detach(node_.get());
  node_.reset();
  bus_.reset();
}

CanStatus InProcessCanPort::Send(const CanFrame& frame) noexcept {
  if (!node_) {
    return CanStatus::kClosed;
  }
  if (!frame.IsValid()) {
    return CanStatus::kInvalidFrame;
  }
  {
    const std::lock_guard lock(node_->mutex);
    if (node_->state == CanBusState::kBusOff) {
      return CanStatus::kBusOff;
    }
    ++node_->counters.frames_sent;
  }
  bus_->Deliver(node_.get(), frame);
  return CanStatus::kOk;
}

CanStatus InProcessCanPort::Receive(CanFrame& frame, std::chrono::nanoseconds timeout) noexcept {
  if (!node_) {
    return CanStatus::kClosed;
  }
  std::unique_lock lock(node_->mutex);
  const auto ready = [this] {
    return node_->closed || node_->state_report_pending || node_->size > 0;
  };
  if (!ready()) {
    if (timeout <= std::chrono::nanoseconds::zero()) {
      return CanStatus::kWouldBlock;
    }
    // The deadline is on the monotonic clock: a timeout is a duration, not a wall-clock time.
    // Bounded so that the wait's deadline cannot overflow.
    const auto bounded = std::min(timeout, std::chrono::nanoseconds{std::chrono::hours{24}});
    if (!node_->arrived.wait_for(lock, bounded, ready)) {
      return CanStatus::kTimeout;
    }
  }
  if (node_->closed) {
    return CanStatus::kClosed;
  }
  if (node_->state_report_pending) {
    node_->state_report_pending = false;
    return node_->state == CanBusState::kBusOff ? CanStatus::kBusOff : CanStatus::kErrorPassive;
  }
  frame = node_->queue[node_->head];
  node_->head = (node_->head + 1) % node_->queue.size();
  --node_->size;
  ++node_->counters.frames_received;
  return CanStatus::kOk;
}

CanStatus InProcessCanPort::SetReceiveFilters(std::span<const CanFilter> filters) noexcept {
  if (!node_) {
    return CanStatus::kClosed;
  }
  const std::lock_guard lock(node_->mutex);
  try {
    node_->filters.assign(filters.begin(), filters.end());
  } catch (...) {
    return CanStatus::kIoError;
  }
  return CanStatus::kOk;
}

CanBusState InProcessCanPort::bus_state() const noexcept {
  if (!node_) {
    return CanBusState::kErrorActive;
  }
  const std::lock_guard lock(node_->mutex);
  return node_->state;
}

CanPortCounters InProcessCanPort::counters() const noexcept {
  if (!node_) {
    return {};
  }
  const std::lock_guard lock(node_->mutex);
  return node_->counters;
}

std::string_view InProcessCanPort::name() const noexcept {
  return node_ ? std::string_view(node_->name) : std::string_view("(closed)");
}

void InProcessCanPort::InjectBusState(CanBusState state) noexcept {
  if (!node_) {
    return;
  }
  {
    const std::lock_guard lock(node_->mutex);
    const CanBusState previous = node_->state;
    if (state == previous) {
      return;
    }
    // Counted as the error frame a SocketCAN controller would send for the change.
    ++node_->counters.error_frames;
    node_->state = state;
    if (state == CanBusState::kBusOff) {
      ++node_->counters.error_classes.bus_off;
      ++node_->counters.bus_off_events;
      node_->state_report_pending = true;
    } else if (state == CanBusState::kErrorPassive) {
      ++node_->counters.error_classes.controller;
      ++node_->counters.error_passive_events;
      node_->state_report_pending = true;
    } else {
      node_->state_report_pending = false;
      if (state == CanBusState::kErrorWarning) ++node_->counters.error_warning_events;
      if (previous == CanBusState::kBusOff) {
        ++node_->counters.error_classes.restarted;
        ++node_->counters.restarts;
      } else {
        ++node_->counters.error_classes.controller;
      }
    }
  }
  node_->arrived.notify_all();
}

}  // namespace teleop::can

#pragma once
// Private: a bounded single-producer single-consumer queue with preallocated slots. The
// consumer (the loop thread) never blocks and never allocates; the producer side is called
// under the reader's lock, so several Fast DDS threads may feed it.

#include <atomic>
#include <bit>
#include <cstddef>
#include <vector>

namespace teleop::dds::internal {

template <class T>
class SpscQueue {
 public:
  explicit SpscQueue(std::size_t capacity)
      : slots_(capacity == 0 ? 0 : std::bit_ceil(capacity)), mask_(slots_.size() - 1) {}

  [[nodiscard]] bool Enabled() const noexcept { return !slots_.empty(); }

  /// Producer. Returns false (and drops `value`) when full.
  bool TryPush(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= slots_.size()) {
      return false;
    }
    slots_[head & mask_] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer. Returns false when empty.
  bool TryPop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) {
      return false;
    }
    out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

 private:
  std::vector<T> slots_;
  std::size_t mask_;
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
};

}  // namespace teleop::dds::internal

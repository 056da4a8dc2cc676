#pragma once
/// @file
/// LatestValue<T>: hands the newest value of a plain struct from one thread to another
/// without locks (STYLE.md point 8), e.g. the loop's status to the publisher thread, or the
/// newest vehicle state from a DDS thread to the loop.
///
/// A triple buffer: three slots, of which the writer owns one (it fills it), the reader owns
/// one (it copies out of it) and the third sits in the middle holding the newest complete
/// value. Write() fills its slot and swaps it with the middle one; a read that sees a fresh
/// middle slot swaps its own slot for it. Both swaps are one atomic exchange, so both sides
/// are wait-free: the writer never blocks or retries, the reader never waits for the writer
/// and never sees a half-written value. Slots are only ever touched by their owner, so there
/// is no data race at all (unlike a seqlock's racy copy).
///
/// Exactly one writer thread and one reader thread (each side keeps private state). Values
/// that are written faster than they are read are skipped: the reader gets the newest.

#include <atomic>
#include <cstdint>
#include <type_traits>

namespace teleop {

template <class T>
  requires std::is_trivially_copyable_v<T> && std::is_default_constructible_v<T>
class LatestValue {
 public:
  LatestValue() = default;
  LatestValue(const LatestValue&) = delete;
  LatestValue& operator=(const LatestValue&) = delete;

  /// Publishes `value` as the newest. Writer thread only. Real-time safe, wait-free.
  void Write(const T& value) noexcept {
    slots_[back_].value = value;
    const std::uint8_t previous =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = static_cast<std::uint8_t>(previous & kIndexMask);
    written_.store(written_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }

  /// Copies the newest value into `out` if one was written since the last read; returns
  /// whether it did (`out` is untouched otherwise). Reader thread only. Real-time safe.
  bool ReadNew(T& out) noexcept {
    if (!TakeFresh()) {
      return false;
    }
    out = slots_[front_].value;
    return true;
  }

  /// Copies the newest value into `out`, new or already read; returns false (leaving `out`
  /// untouched) only when nothing was ever written. Reader thread only. Real-time safe.
  bool Read(T& out) noexcept {
    TakeFresh();
    if (!have_value_) {
      return false;
    }
    out = slots_[front_].value;
    return true;
  }

  /// How many values were written so far. Any thread.
  [[nodiscard]] std::uint64_t WriteCount() const noexcept {
    return written_.load(std::memory_order_acquire);
  }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;

  // Swaps the reader's slot for the middle one when the middle holds an unread value.
  bool TakeFresh() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) {
      return false;
    }
    const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = static_cast<std::uint8_t>(previous & kIndexMask);
    have_value_ = true;
    return true;
  }

  // Each slot on its own cache line, so that the two sides do not share one.
  struct alignas(64) Slot {
    T value{};
  };
  Slot slots_[3]{};
  alignas(64) std::atomic<std::uint8_t> middle_{1};
  std::atomic<std::uint64_t> written_{0};
  alignas(64) std::uint8_t back_ = 0;  // the writer's slot
  alignas(64) std::uint8_t front_ = 2;  // the reader's slot
  bool have_value_ = false;
};

}  // namespace teleop

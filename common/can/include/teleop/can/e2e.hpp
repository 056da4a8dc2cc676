#pragma once
/// @file
/// End-to-end protection of CAN frames after AUTOSAR E2E profile 1: a CRC-8 (SAE J1850) and a
/// 4-bit alive counter in every protected frame, and the receiver's check of the counter's
/// progression.
///
/// The exact arrangement, for a frame of `dlc` bytes d[0] .. d[dlc-1] (dlc >= 2):
///  - d[0] is the CRC; the counter is the low nibble of d[1] (bits 8..11 in Intel bit
///    numbering), counting 0, 1, ..., 14, 0, ... (15 is never sent: a receiver treats it as
///    an error, as profile 1 does).
///  - The CRC is CRC-8 SAE J1850: polynomial 0x1D (x^8 + x^4 + x^3 + x^2 + 1), initial value
///    0xFF, final XOR 0xFF, no reflection (check value 0x4B over "123456789"), computed over
///    the message's 16-bit data ID, low byte first then high byte, followed by
///    d[1] .. d[dlc-1]: every payload byte except the CRC byte itself, including the counter.
///  - The data ID is a constant per message (see vehicle_protocol.hpp) that is never sent: a
///    frame that reaches the wrong decoder, or was built for another message, fails the CRC.
/// The layout (CRC at byte 0, counter nibble at bits 8..11, data ID mode "both bytes", counter
/// 0..14) is profile 1's; the CRC parameters are the standard CRC-8 SAE J1850 ones stated above.
/// Bit-compatibility with a particular AUTOSAR E2E library is not claimed: the check value
/// and the hand-computed vectors in tests/can are the reference.

#include <cstdint>
#include <span>
#include <string_view>

namespace teleop::can {

/// CRC-8 SAE J1850 of `bytes`, starting from the register value `start` (0xFF for a fresh
/// CRC) and without the final XOR. Chain calls to cover several pieces, then XOR with 0xFF.
[[nodiscard]] std::uint8_t Crc8SaeJ1850Update(std::uint8_t start,
                                             std::span<const std::uint8_t> bytes) noexcept;

/// The full CRC-8 SAE J1850 (init 0xFF, final XOR 0xFF) of `bytes`.
[[nodiscard]] std::uint8_t Crc8SaeJ1850(std::span<const std::uint8_t> bytes) noexcept;

/// The E2E CRC of a protected payload as described above: `payload` is d[0] .. d[dlc-1]
/// (d[0] is skipped). Requires payload.size() >= 2.
[[nodiscard]] std::uint8_t E2eCrc(std::uint16_t data_id,
                                  std::span<const std::uint8_t> payload) noexcept;

/// Counter values run 0 .. kAliveCounterMax and wrap.
inline constexpr std::uint8_t kAliveCounterMax = 14;
inline constexpr std::uint8_t kAliveCounterModulo = kAliveCounterMax + 1;

/// The sender's alive counter: Next() returns 0, 1, ..., 14, 0, ...
class AliveCounter {
 public:
  [[nodiscard]] std::uint8_t Next() noexcept {
    const std::uint8_t value = next_;
    next_ = static_cast<std::uint8_t>((next_ + 1) % kAliveCounterModulo);
    return value;
  }

 private:
  std::uint8_t next_ = 0;
};

/// What the receiver concluded about one frame (profile 1's check status, made stricter: the
/// first frame after construction, Reset() or a conflict only sets the reference).
enum class E2eStatus : std::uint8_t {
  kInitial,        ///< The first valid frame since construction, Reset() or a kConflict: it
                   ///< sets the reference but its data is not used (it may be a replay).
  kOk,             ///< The counter advanced by exactly one.
  kOkSomeLost,     ///< It advanced by 2 .. max_delta_counter: frames were lost, within tolerance.
  kRepeated,       ///< The same counter and the same bytes again: a stuck sender or a replay of
                   ///< the last frame; no new data.
  kConflict,       ///< The same counter as the last frame but other bytes: two senders of one
                   ///< message, one of them replaying. No new data; the receiver drops its
                   ///< reference, so the next frame is kInitial.
  kWrongSequence,  ///< It jumped by more than max_delta_counter (or went back): too many lost
                   ///< frames or an old frame replayed. Not used; the receiver resynchronises on
                   ///< it, so only a frame that follows it by exactly one is used again.
  kError,          ///< The frame was unusable: wrong length, wrong CRC or counter 15.
};

[[nodiscard]] std::string_view ToString(E2eStatus status) noexcept;

/// True for the statuses whose data may be used (kOk, kOkSomeLost).
[[nodiscard]] constexpr bool IsUsable(E2eStatus status) noexcept {
  return status == E2eStatus::kOk || status == E2eStatus::kOkSomeLost;
}

/// The receiver's state for one message: a small pure state machine, real-time safe.
///
/// A frame's data is used only when its counter follows the last frame's by 1 ..
/// max_delta_counter. A replay of the last frame is kRepeated; a replayed frame with an older
/// counter is kWrongSequence; a replayed frame that carries the next counter and reaches the
/// receiver before the genuine one is indistinguishable from it by CRC and counter alone, but
/// the genuine frame then arrives as kConflict and the receiver uses nothing more until two
/// frames in a row follow each other again.
class E2eReceiver {
 public:
  /// `max_delta_counter` in 1..14: the largest counter step still accepted (1 + frames that
  /// may be lost in a row).
  explicit E2eReceiver(std::uint8_t max_delta_counter) noexcept;

  /// Checks the counter of a frame whose length and CRC were verified; `content` is the
  /// frame's bytes (any fixed packing, e.g. little-endian), compared with the last frame's to
  /// tell a repeat from a conflict.
  E2eStatus Check(std::uint8_t counter, std::uint64_t content = 0) noexcept;
  /// Records a frame that failed its length or CRC check; returns kError.
  E2eStatus RecordError() noexcept;
  /// Forgets the reference counter: the next frame is kInitial again (e.g. after a timeout).
  void Reset() noexcept;

  /// Frames in a row that repeated the last counter (a stuck counter grows this).
  [[nodiscard]] std::uint32_t repeated_in_a_row() const noexcept { return repeated_in_a_row_; }
  /// Frames in a row that were kError.
  [[nodiscard]] std::uint32_t errors_in_a_row() const noexcept { return errors_in_a_row_; }
  [[nodiscard]] std::uint8_t max_delta_counter() const noexcept { return max_delta_counter_; }

 private:
  std::uint8_t max_delta_counter_;
  bool has_reference_ = false;
  std::uint8_t last_counter_ = 0;
  std::uint64_t last_content_ = 0;
  std::uint32_t repeated_in_a_row_ = 0;
  std::uint32_t errors_in_a_row_ = 0;
};

}  // namespace teleop::can

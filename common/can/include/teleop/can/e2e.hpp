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
///    the message's 16-bit data ID, low byte first then high byte, then the sender's 8-bit
///    freshness epoch, then d[1] .. d[dlc-1]: every payload byte except the CRC byte itself,
///    including the counter.
///  - The data ID is a constant per message (see vehicle_protocol.hpp) that is never sent: a
///    frame that reaches the wrong decoder, or was built for another message, fails the CRC.
///  - The epoch is never sent either: it is the implicit upper part of the counter (see
///    FreshnessSender). A message's (epoch, counter) pair comes back only after 256 epochs, so
///    a copy of a frame up to 254 epochs old fails the CRC or carries a counter already seen
///    in its epoch (FreshnessReceiver), where the counter alone would take one in 15.
/// The layout (CRC at byte 0, counter nibble at bits 8..11, data ID mode "both bytes", counter
/// 0..14) is profile 1's; the CRC parameters are the standard CRC-8 SAE J1850 ones stated above.
/// The implicit epoch is this protocol's own, after AUTOSAR SecOC's truncated freshness value
/// (there with a MAC, here with the CRC: it defeats replays, not forgery).
/// Bit-compatibility with a particular AUTOSAR E2E library is not claimed: the check value
/// and the hand-computed vectors in tests/can are the reference.

#include <array>
#include <bitset>
#include <cstddef>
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
/// (d[0] is skipped), `epoch` the sender's freshness epoch. Requires payload.size() >= 2.
[[nodiscard]] std::uint8_t E2eCrc(std::uint16_t data_id, std::uint8_t epoch,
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

/// Epochs run 0 .. 255 and wrap.
inline constexpr std::size_t kEpochCount = 256;

/// The sender's freshness for one node: an alive counter per message and one epoch for all
/// of them. Next() returns a message's next counter and the epoch its frame carries.
///
/// The epoch advances before any of the node's messages would send a counter value a second
/// time within it, that is before its 16th frame in the epoch. So within an epoch each
/// message's counter values are all different, and a (epoch, counter) pair of a message
/// comes back only after 256 epochs: at least 256 x 15 frames of the node's fastest message
/// (38 s for a 10 ms message). A receiver follows the epoch from the frames themselves
/// (FreshnessReceiver): it is never sent.
class FreshnessSender {
 public:
  /// The most messages one node sends.
  static constexpr std::size_t kMaxMessages = 8;

  /// `first_epoch`: drawn at random when the node starts, so that a restarted node does not
  /// reuse the epochs of its last run (a receiver then finds the new one).
  explicit FreshnessSender(std::uint8_t first_epoch) noexcept : epoch_(first_epoch) {}

  struct Stamp {
    std::uint8_t counter = 0;
    std::uint8_t epoch = 0;
  };
  /// The stamp of the next frame of message `message` (< kMaxMessages, the node's own
  /// numbering of its messages).
  [[nodiscard]] Stamp Next(std::size_t message) noexcept;

  [[nodiscard]] std::uint8_t epoch() const noexcept { return epoch_; }

 private:
  std::uint8_t epoch_;
  std::array<AliveCounter, kMaxMessages> counters_{};
  std::array<std::uint8_t, kMaxMessages> frames_in_epoch_{};
};

/// A first epoch for a node that starts, from std::random_device. Not real-time safe: for
/// construction.
[[nodiscard]] std::uint8_t RandomFirstEpoch();

/// What the receiver concluded about one frame (profile 1's check status, made stricter: the
/// first frame after construction, Reset() or a conflict only sets the reference).
enum class E2eStatus : std::uint8_t {
  kSynchronising,  ///< The sender's epoch is not known yet (after start or a timeout): the
                   ///< receiver is finding it from the frames. Not used, not an error.
  kInitial,        ///< The first valid frame since construction, Reset() or a kConflict: it
                   ///< sets the reference but its data is not used (it may be a replay).
  kOk,             ///< The counter advanced by exactly one.
  kOkSomeLost,     ///< It advanced by 2 .. max_delta_counter: frames were lost, within tolerance.
  kRepeated,       ///< The same counter and the same bytes again: a stuck sender or a replay of
                   ///< the last frame; no new data.
  kConflict,       ///< The same counter as the last frame but other bytes, both valid in the
                   ///< epoch: two senders of one message. No new data; the receiver drops its
                   ///< reference, so the next frame is kInitial.
  kStale,          ///< A counter already seen in the current epoch, not the last one: an
                   ///< earlier frame of this epoch again. Not used; the reference is kept.
  kWrongSequence,  ///< It jumped by more than max_delta_counter (or went back): too many lost
                   ///< frames. Not used; the receiver resynchronises on it, so only a frame
                   ///< that follows it by exactly one is used again.
  kError,          ///< The frame was unusable: wrong length, counter 15, or a CRC that holds in
                   ///< none of the epochs it may carry (corrupted, or a copy of a frame of an
                   ///< earlier epoch).
};

[[nodiscard]] std::string_view ToString(E2eStatus status) noexcept;

/// True for the statuses whose data may be used (kOk, kOkSomeLost).
[[nodiscard]] constexpr bool IsUsable(E2eStatus status) noexcept {
  return status == E2eStatus::kOk || status == E2eStatus::kOkSomeLost;
}

/// The receiver's state for one message: a small pure state machine, real-time safe.
///
/// A frame's data is used only when its counter follows the last frame's by 1 ..
/// max_delta_counter within the sender's epoch (FreshnessReceiver). A copy of the last frame
/// is kRepeated; a copy of another frame of the current epoch is kStale; a copy of a frame of
/// an earlier epoch fails the CRC, whatever its counter. A second live sender of the message
/// shows as kConflict.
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

  /// True when a frame with `counter` has passed its CRC in `epoch` already.
  [[nodiscard]] bool SeenInEpoch(std::uint8_t epoch, std::uint8_t counter) const noexcept;
  /// Records that a frame with `counter` passed its CRC in `epoch`.
  void MarkSeen(std::uint8_t epoch, std::uint8_t counter) noexcept;
  /// True when `counter` is the last frame's (a repeat or a conflict, not an older frame).
  [[nodiscard]] bool IsLastCounter(std::uint8_t counter) const noexcept {
    return has_reference_ && counter == last_counter_;
  }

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
  bool has_seen_epoch_ = false;
  std::uint8_t seen_epoch_ = 0;
  std::uint16_t seen_counters_ = 0;  // bit c: counter c passed its CRC in seen_epoch_
};

/// A stream's E2E errors for the fault rule (max_consecutive_e2e_errors and the ECUs' command
/// rule): each bad frame adds one, each good frame takes back half of one, never below zero.
/// From a clean stream, N errors in a row score N, as a count in a row would; errors between
/// good frames add up too, so a node that sends beside the genuine one (a replay, a second
/// commander) is caught: one bad frame after each good one scores 3 at the fifth bad frame.
/// Sparse errors fade: one bad frame in three never scores more than 1.
class E2eErrorScore {
 public:
  void Bad() noexcept { half_errors_ += 2; }
  void Good() noexcept { half_errors_ = half_errors_ > 0 ? half_errors_ - 1 : 0; }
  void Clear() noexcept { half_errors_ = 0; }
  /// The score in whole errors, rounded down.
  [[nodiscard]] std::uint32_t errors() const noexcept { return half_errors_ / 2; }

 private:
  std::uint32_t half_errors_ = 0;
};

/// A receiver's knowledge of one sending node's epoch, shared by the receivers of all its
/// messages. Real-time safe.
///
/// Synchronising: the epoch is unknown (at start, and after Resynchronise()). Each frame of
/// the node narrows the epochs its CRC allows; from one frame to the next the node may have
/// advanced by one. Once kFramesToSynchronise frames have left exactly one epoch, the receiver
/// is synchronised on it (a wrong epoch survives each frame with probability 1/256: after four
/// frames, with a chance below one in a million). A frame that no candidate allows starts over.
///
/// Synchronised on epoch E: a frame is in E if its CRC holds with E and its counter has not
/// been seen in E yet, else in E + 1 if its CRC holds with E + 1 (the node advanced; the
/// receiver follows). Nothing else: a copy of a frame of epoch E - k (k = 1 .. 254) differs
/// from both in one byte of the CRC's input, which CRC-8 always detects, so it is a CRC error
/// whatever its counter; only a copy of a frame 255 or 256 epochs old can pass, and then only
/// if its counter is the next one.
///
/// The owner calls Resynchronise() when the node has gone quiet for a message's timeout (it
/// may have restarted with a new epoch). Frames that fail do not resynchronise: a live node's
/// frames keep the receiver on its epoch however many copies arrive beside them.
class FreshnessReceiver {
 public:
  static constexpr int kFramesToSynchronise = 4;

  /// Synchronising: the epoch is found from the frames.
  FreshnessReceiver() noexcept = default;
  /// Synchronised on `known_epoch` from the start: for a tool or a test that knows the
  /// sender's epoch.
  explicit FreshnessReceiver(std::uint8_t known_epoch) noexcept
      : synchronised_(true), epoch_(known_epoch) {}

  enum class Verdict : std::uint8_t {
    kSynchronising,  ///< Not synchronised yet: the frame was used to find the epoch.
    kInEpoch,        ///< The CRC holds in epoch(); the counter is new in it.
    kSeenInEpoch,    ///< The CRC holds in epoch() but the counter was seen in it: a copy.
    kNoEpoch,        ///< The CRC holds in neither epoch it may carry.
  };

  /// Finds the epoch of a frame of message `data_id` whose payload (d[0] .. d[dlc-1], dlc >= 2)
  /// has the counter `counter`; `message` is that message's receiver (its seen counters).
  /// On kInEpoch or kSeenInEpoch, epoch() is the frame's epoch.
  Verdict Resolve(std::uint16_t data_id, std::span<const std::uint8_t> payload,
                  std::uint8_t counter, const E2eReceiver& message) noexcept;

  /// Forgets the epoch: the next frames synchronise again.
  void Resynchronise() noexcept;

  [[nodiscard]] bool synchronised() const noexcept { return synchronised_; }
  [[nodiscard]] std::uint8_t epoch() const noexcept { return epoch_; }
  /// Times the receiver found the node's epoch.
  [[nodiscard]] std::uint32_t synchronisations() const noexcept { return synchronisations_; }

 private:
  bool synchronised_ = false;
  std::uint8_t epoch_ = 0;
  std::bitset<kEpochCount> candidates_;  // epoch e still possible
  int frames_seen_ = 0;
  std::uint32_t synchronisations_ = 0;
};

}  // namespace teleop::can

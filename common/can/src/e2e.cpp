#include "teleop/can/e2e.hpp"

#include <array>
#include <random>

#include "teleop/core/demand.hpp"

namespace teleop::can {

namespace {
constexpr std::uint8_t kPolynomial = 0x1D;

constexpr std::array<std::uint8_t, 256> MakeTable() noexcept {
  std::array<std::uint8_t, 256> table{};
  for (unsigned value = 0; value < 256; ++value) {
    unsigned crc = value;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x80U) != 0U ? ((crc << 1U) ^ kPolynomial) : (crc << 1U);
    }
    table[value] = static_cast<std::uint8_t>(crc & 0xFFU);
  }
  return table;
}
constexpr std::array<std::uint8_t, 256> kTable = MakeTable();
}  // namespace

std::uint8_t Crc8SaeJ1850Update(std::uint8_t start, std::span<const std::uint8_t> bytes) noexcept {
  std::uint8_t crc = start;
  for (const std::uint8_t byte : bytes) {
    crc = kTable[static_cast<std::uint8_t>(crc ^ byte)];
  }
  return crc;
}

std::uint8_t Crc8SaeJ1850(std::span<const std::uint8_t> bytes) noexcept {
  return static_cast<std::uint8_t>(Crc8SaeJ1850Update(0xFF, bytes) ^ 0xFFU);
}

std::uint8_t E2eCrc(std::uint16_t data_id, std::uint8_t epoch,
                    std::span<const std::uint8_t> payload) noexcept {
  TELEOP_DEMAND(payload.size() >= 2, "an E2E-protected frame has at least a CRC and a counter");
  const std::array<std::uint8_t, 3> implicit{static_cast<std::uint8_t>(data_id & 0xFFU),
                                             static_cast<std::uint8_t>(data_id >> 8U), epoch};
  std::uint8_t crc = Crc8SaeJ1850Update(0xFF, implicit);
  crc = Crc8SaeJ1850Update(crc, payload.subspan(1));
  return static_cast<std::uint8_t>(crc ^ 0xFFU);
}

std::uint8_t RandomFirstEpoch() {
  std::random_device device;
  return static_cast<std::uint8_t>(device() & 0xFFU);
}

FreshnessSender::Stamp FreshnessSender::Next(std::size_t message) noexcept {
  TELEOP_DEMAND(message < kMaxMessages, "FreshnessSender: message index out of range");
  if (frames_in_epoch_[message] == kAliveCounterModulo) {
    // This message would repeat a counter value within the epoch: every message of the node
    // moves on to the next one.
    ++epoch_;
    frames_in_epoch_.fill(0);
  }
  ++frames_in_epoch_[message];
  return {.counter = counters_[message].Next(), .epoch = epoch_};
}

std::string_view ToString(E2eStatus status) noexcept {
  switch (status) {
    case E2eStatus::kSynchronising: return "synchronising";
    case E2eStatus::kInitial: return "initial";
    case E2eStatus::kOk: return "ok";
    case E2eStatus::kOkSomeLost: return "ok-some-lost";
    case E2eStatus::kRepeated: return "repeated";
    case E2eStatus::kConflict: return "conflict";
    case E2eStatus::kStale: return "stale";
    case E2eStatus::kWrongSequence: return "wrong-sequence";
    case E2eStatus::kError: return "error";
  }
  return "unknown";
}

E2eReceiver::E2eReceiver(std::uint8_t max_delta_counter) noexcept
    : max_delta_counter_(max_delta_counter) {
  TELEOP_DEMAND(max_delta_counter >= 1 && max_delta_counter < kAliveCounterModulo,
                "max_delta_counter must be in 1..14");
}

E2eStatus E2eReceiver::Check(std::uint8_t counter, std::uint64_t content) noexcept {
  if (counter > kAliveCounterMax) {
    return RecordError();
  }
  errors_in_a_row_ = 0;
  if (!has_reference_) {
    has_reference_ = true;
    last_counter_ = counter;
    last_content_ = content;
    repeated_in_a_row_ = 0;
    return E2eStatus::kInitial;
  }
  const auto delta = static_cast<std::uint8_t>(
      (counter + kAliveCounterModulo - last_counter_) % kAliveCounterModulo);
  if (delta == 0) {
    if (content != last_content_) {
      // Two different frames with one counter: one of them was not the sender's. Which one
      // cannot be told, so neither is trusted until the stream proves itself again.
      has_reference_ = false;
      repeated_in_a_row_ = 0;
      return E2eStatus::kConflict;
    }
    ++repeated_in_a_row_;
    return E2eStatus::kRepeated;
  }
  repeated_in_a_row_ = 0;
  last_counter_ = counter;
  last_content_ = content;
  if (delta == 1) {
    return E2eStatus::kOk;
  }
  if (delta <= max_delta_counter_) {
    return E2eStatus::kOkSomeLost;
  }
  return E2eStatus::kWrongSequence;
}

E2eStatus E2eReceiver::RecordError() noexcept {
  ++errors_in_a_row_;
  return E2eStatus::kError;
}

void E2eReceiver::Reset() noexcept {
  has_reference_ = false;
  repeated_in_a_row_ = 0;
  errors_in_a_row_ = 0;
}

bool E2eReceiver::SeenInEpoch(std::uint8_t epoch, std::uint8_t counter) const noexcept {
  return has_seen_epoch_ && seen_epoch_ == epoch && counter <= kAliveCounterMax &&
         (seen_counters_ & (1U << counter)) != 0U;
}

void E2eReceiver::MarkSeen(std::uint8_t epoch, std::uint8_t counter) noexcept {
  if (counter > kAliveCounterMax) return;
  if (!has_seen_epoch_ || seen_epoch_ != epoch) {
    has_seen_epoch_ = true;
    seen_epoch_ = epoch;
    seen_counters_ = 0;
  }
  seen_counters_ = static_cast<std::uint16_t>(seen_counters_ | (1U << counter));
}

namespace {
bool CrcHolds(std::uint16_t data_id, std::uint8_t epoch,
              std::span<const std::uint8_t> payload) noexcept {
  return payload[0] == E2eCrc(data_id, epoch, payload);
}
}  // namespace

FreshnessReceiver::Verdict FreshnessReceiver::Resolve(std::uint16_t data_id,
                                                      std::span<const std::uint8_t> payload,
                                                      std::uint8_t counter,
                                                      const E2eReceiver& message) noexcept {
  TELEOP_DEMAND(payload.size() >= 2, "an E2E-protected frame has at least a CRC and a counter");
  if (synchronised_) {
    const bool holds_now = CrcHolds(data_id, epoch_, payload);
    if (holds_now && !message.SeenInEpoch(epoch_, counter)) {
      return Verdict::kInEpoch;
    }
    const auto next = static_cast<std::uint8_t>(epoch_ + 1U);
    if (CrcHolds(data_id, next, payload)) {
      epoch_ = next;
      return Verdict::kInEpoch;
    }
    return holds_now ? Verdict::kSeenInEpoch : Verdict::kNoEpoch;
  }
  // Synchronising: the epochs this frame allows, among those the last frames left (each
  // possibly advanced by one since).
  std::bitset<kEpochCount> allowed;
  std::size_t last = 0;
  for (std::size_t epoch = 0; epoch < kEpochCount; ++epoch) {
    const bool possible = frames_seen_ == 0 || candidates_[epoch] ||
                          candidates_[(epoch + kEpochCount - 1) % kEpochCount];
    if (possible && CrcHolds(data_id, static_cast<std::uint8_t>(epoch), payload)) {
      allowed.set(epoch);
      last = epoch;
    }
  }
  candidates_ = allowed;
  frames_seen_ = allowed.none() ? 0 : frames_seen_ + 1;
  if (frames_seen_ >= kFramesToSynchronise && allowed.count() == 1) {
    synchronised_ = true;
    epoch_ = static_cast<std::uint8_t>(last);
    ++synchronisations_;
    return Verdict::kInEpoch;
  }
  return Verdict::kSynchronising;
}

void FreshnessReceiver::Resynchronise() noexcept {
  synchronised_ = false;
  candidates_.reset();
  frames_seen_ = 0;
}

}  // namespace teleop::can

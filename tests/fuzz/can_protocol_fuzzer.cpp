// Every decoder of the vehicle CAN protocol table and the E2E and freshness receivers behind it
// (common/can: vehicle_protocol, e2e). The input is a sequence of 11-byte records, one frame
// each, fed in order to one E2E receiver per table message and one freshness receiver per
// sending node, as a bus delivers them. The nodes with an even id start synchronised on epoch
// kFuzzEpoch, the others find their epoch from the frames.
//   byte 0: bit 7 set: a raw 11-bit id (bits 2..0 high bits, byte 1 low bits), bit 6 extended;
//           clear: the id of table message (byte 1 mod the table's size)
//   byte 2: dlc (mod 9); bit 4: the CRC byte is made right for the id's data ID in the node's
//           epoch (bit 5: in the next one), so that the fuzzer also reaches the counter and
//           range checks
//   bytes 3..10: data
// Checked for every frame and message type: Decode in the epoch before and after agrees with
// DecodeChecked; at most one type accepts an id; a decoded message encodes again (same counter
// and epoch) to a frame that decodes and re-encodes to itself.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <tuple>
#include <vector>

#include "teleop/can/can_frame.hpp"
#include "teleop/can/e2e.hpp"
#include "teleop/can/vehicle_protocol.hpp"
#include "teleop/core/demand.hpp"

namespace {

using namespace teleop::can;
using teleop::WheelSpeeds;

using MessageTypes =
    std::tuple<SteeringCommand, BrakeCommand, DriveCommand, SteeringFeedback, BrakeFeedback,
               DriveFeedback, BatteryStatus, WheelSpeeds, ImuSpecificForce, ImuAngularRate,
               LaserRange, UltrasonicRanges, Heartbeat, FaultReport>;

constexpr std::size_t kRecordSize = 11;
constexpr std::uint8_t kFuzzEpoch = 0x5A;

using Freshness = std::array<FreshnessReceiver, 7>;  // by node id

FreshnessReceiver& FreshnessOf(Freshness& freshness, const MessageSpec* spec) {
  return freshness[spec != nullptr ? static_cast<std::size_t>(spec->sender) : 0];
}

CanFrame FrameOf(std::span<const std::uint8_t, kRecordSize> record, Freshness& freshness) {
  const std::span<const MessageSpec> table = VehicleMessages();
  CanFrame frame;
  if ((record[0] & 0x80U) != 0) {
    frame.id = (static_cast<std::uint32_t>(record[0] & 0x07U) << 8U) | record[1];
    frame.extended = (record[0] & 0x40U) != 0;
  } else {
    frame.id = table[record[1] % table.size()].id;
  }
  frame.dlc = static_cast<std::uint8_t>((record[2] & 0x0FU) % (CanFrame::kMaxDlc + 1));
  for (std::size_t i = 0; i < frame.dlc; ++i) frame.data[i] = record[3 + i];
  const MessageSpec* spec = FindMessage(frame.id);
  if ((record[2] & 0x10U) != 0 && spec != nullptr && frame.dlc >= 2) {
    const FreshnessReceiver& node = FreshnessOf(freshness, spec);
    const auto epoch = static_cast<std::uint8_t>((node.synchronised() ? node.epoch() : kFuzzEpoch) +
                                                 ((record[2] & 0x20U) != 0 ? 1U : 0U));
    frame.data[0] = E2eCrc(spec->data_id, epoch, std::span{frame.data.data(), frame.dlc});
  }
  return frame;
}

template <class Message>
bool CheckOneType(const CanFrame& frame, E2eReceiver& receiver, FreshnessReceiver& freshness) {
  const bool was_synchronised = freshness.synchronised();
  const std::uint8_t epoch_before = freshness.epoch();
  const auto before = Decode<Message>(frame, epoch_before);
  const Checked<Message> checked = DecodeChecked<Message>(frame, receiver, freshness);
  const auto decoded = Decode<Message>(frame, freshness.epoch());
  if (!decoded && decoded.error() == CodecError::kWrongId) {
    TELEOP_DEMAND(checked.error == CodecError::kWrongId, "DecodeChecked took a frame of another id");
    return true;
  }
  TELEOP_DEMAND(!checked.usable() || decoded.has_value(), "an undecodable frame is usable");
  TELEOP_DEMAND(checked.e2e == E2eStatus::kSynchronising || checked.e2e == E2eStatus::kStale ||
                    checked.error.has_value() || decoded.has_value(),
                "DecodeChecked passed a frame that does not decode in its epoch");
  TELEOP_DEMAND(!was_synchronised || !before.has_value() || checked.error != CodecError::kWrongCrc,
                "a frame whose CRC holds in the receiver's epoch failed the CRC");
  TELEOP_DEMAND(!was_synchronised || freshness.epoch() == epoch_before ||
                    freshness.epoch() == static_cast<std::uint8_t>(epoch_before + 1U),
                "the epoch moved by more than one");
  if (decoded) {
    const auto encoded = Encode(decoded->message, decoded->counter, freshness.epoch());
    TELEOP_DEMAND(encoded.has_value(), "a decoded message does not encode again");
    TELEOP_DEMAND(encoded->id == frame.id && encoded->dlc == frame.dlc,
                  "a decoded message encodes to another id or length");
    const auto again = Decode<Message>(*encoded, freshness.epoch());
    TELEOP_DEMAND(again.has_value() && again->counter == decoded->counter,
                  "an encoded message does not decode");
    const auto twice = Encode(again->message, again->counter, freshness.epoch());
    TELEOP_DEMAND(twice.has_value() && SameContent(*twice, *encoded),
                  "decode and encode do not reach a fixed point");
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const MessageSpec> table = VehicleMessages();
  std::vector<E2eReceiver> receivers;
  receivers.reserve(table.size());
  for (const MessageSpec& spec : table) receivers.push_back(MakeE2eReceiver(spec.id));
  E2eReceiver outside_table{1};
  Freshness freshness{};
  for (std::size_t node = 0; node < freshness.size(); node += 2) {
    freshness[node] = FreshnessReceiver(kFuzzEpoch);
  }

  const std::span<const std::uint8_t> input{data, size};
  for (std::size_t at = 0; at + kRecordSize <= input.size(); at += kRecordSize) {
    const CanFrame frame = FrameOf(input.subspan(at).first<kRecordSize>(), freshness);
    const MessageSpec* spec = FindMessage(frame.id);
    E2eReceiver& receiver =
        spec != nullptr ? receivers[static_cast<std::size_t>(spec - table.data())] : outside_table;
    FreshnessReceiver& node = FreshnessOf(freshness, spec);
    const int accepting = std::apply(
        [&](auto... message) {
          return (0 + ... + (CheckOneType<decltype(message)>(frame, receiver, node) ? 0 : 1));
        },
        MessageTypes{});
    TELEOP_DEMAND(accepting <= 1, "more than one message type accepts a frame");
  }
  return 0;
}

// Every decoder of the vehicle CAN protocol table and the E2E receiver behind it
// (common/can: vehicle_protocol, e2e). The input is a sequence of 11-byte records, one frame
// each, fed in order to one E2E receiver per table message, as a bus delivers them:
//   byte 0: bit 7 set: a raw 11-bit id (bits 2..0 high bits, byte 1 low bits), bit 6 extended;
//           clear: the id of table message (byte 1 mod the table's size)
//   byte 2: dlc (mod 9); bit 4: the CRC byte is made right for the id's data ID, so that the
//           fuzzer also reaches the counter and range checks
//   bytes 3..10: data
// Checked for every frame and message type: Decode and DecodeChecked agree; at most one type
// accepts an id; a decoded message encodes again (same counter) to a frame that decodes and
// re-encodes to itself.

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

CanFrame FrameOf(std::span<const std::uint8_t, kRecordSize> record) {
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
    frame.data[0] = E2eCrc(spec->data_id, std::span{frame.data.data(), frame.dlc});
  }
  return frame;
}

template <class Message>
bool CheckOneType(const CanFrame& frame, E2eReceiver& receiver) {
  const auto decoded = Decode<Message>(frame);
  const Checked<Message> checked = DecodeChecked<Message>(frame, receiver);
  TELEOP_DEMAND(decoded.has_value() == !checked.error.has_value(),
                "Decode and DecodeChecked disagree on a frame");
  TELEOP_DEMAND(decoded.has_value() || checked.error == decoded.error(),
                "Decode and DecodeChecked give different errors");
  TELEOP_DEMAND(!checked.usable() || decoded.has_value(), "an undecodable frame is usable");
  if (decoded) {
    const auto encoded = Encode(decoded->message, decoded->counter);
    TELEOP_DEMAND(encoded.has_value(), "a decoded message does not encode again");
    TELEOP_DEMAND(encoded->id == frame.id && encoded->dlc == frame.dlc,
                  "a decoded message encodes to another id or length");
    const auto again = Decode<Message>(*encoded);
    TELEOP_DEMAND(again.has_value() && again->counter == decoded->counter,
                  "an encoded message does not decode");
    const auto twice = Encode(again->message, again->counter);
    TELEOP_DEMAND(twice.has_value() && SameContent(*twice, *encoded),
                  "decode and encode do not reach a fixed point");
  }
  return !decoded.has_value() && decoded.error() == CodecError::kWrongId;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const MessageSpec> table = VehicleMessages();
  std::vector<E2eReceiver> receivers;
  receivers.reserve(table.size());
  for (const MessageSpec& spec : table) receivers.push_back(MakeE2eReceiver(spec.id));
  E2eReceiver outside_table{1};

  const std::span<const std::uint8_t> input{data, size};
  for (std::size_t at = 0; at + kRecordSize <= input.size(); at += kRecordSize) {
    const CanFrame frame = FrameOf(input.subspan(at).first<kRecordSize>());
    const MessageSpec* spec = FindMessage(frame.id);
    E2eReceiver& receiver =
        spec != nullptr ? receivers[static_cast<std::size_t>(spec - table.data())] : outside_table;
    const int accepting = std::apply(
        [&](auto... message) {
          return (0 + ... + (CheckOneType<decltype(message)>(frame, receiver) ? 0 : 1));
        },
        MessageTypes{});
    TELEOP_DEMAND(accepting <= 1, "more than one message type accepts a frame");
  }
  return 0;
}

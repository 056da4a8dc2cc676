#pragma once
/// @file
/// Decoding, in a test, a frame of a node whose epoch the test does not know: a slave or an
/// emulator draws its first epoch at random. Only the CRC depends on the epoch, not the values.

#include <cstddef>
#include <cstdint>
#include <expected>

#include "teleop/can/can_frame.hpp"
#include "teleop/can/e2e.hpp"
#include "teleop/can/vehicle_protocol.hpp"

namespace teleop::test {

/// Decode() in the first epoch whose CRC holds; kWrongCrc when none does.
template <class Message>
std::expected<can::Decoded<Message>, can::CodecError> DecodeInAnyEpoch(const can::CanFrame& frame) {
  std::expected<can::Decoded<Message>, can::CodecError> decoded =
      std::unexpected(can::CodecError::kWrongCrc);
  for (std::size_t epoch = 0; epoch < can::kEpochCount; ++epoch) {
    decoded = can::Decode<Message>(frame, static_cast<std::uint8_t>(epoch));
    if (decoded || decoded.error() != can::CodecError::kWrongCrc) break;
  }
  return decoded;
}

}  // namespace teleop::test

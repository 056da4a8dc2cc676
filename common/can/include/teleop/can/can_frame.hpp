#pragma once
/// @file
/// The classic CAN frame as a value type, shared by every CanPort implementation.

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace teleop::can {

/// One classic CAN data frame (no CAN FD, no remote frames).
struct CanFrame {
  static constexpr std::size_t kMaxDlc = 8;
  static constexpr std::uint32_t kMaxStandardId = 0x7FF;
  static constexpr std::uint32_t kMaxExtendedId = 0x1FFF'FFFF;

  /// Identifier without flags: 11 bits, or 29 bits when `extended`.
  std::uint32_t id = 0;
  bool extended = false;
  /// Number of data bytes, 0..8. Bytes past `dlc` are zero in received frames and ignored in
  /// sent ones.
  std::uint8_t dlc = 0;
  std::array<std::uint8_t, kMaxDlc> data{};
  /// When the frame was received: nanoseconds since the Unix epoch on CLOCK_REALTIME, the
  /// clock the Linux kernel stamps CAN frames with (SO_TIMESTAMPNS), so that the stamps agree
  /// with those of candump. An in-process bus stamps with its own injected clock. Zero for a
  /// frame that was not received.
  std::chrono::nanoseconds receive_time{0};

  /// True when the id fits its format and dlc <= 8.
  [[nodiscard]] bool IsValid() const noexcept;
};

/// Same id, format, dlc and the first dlc data bytes; the timestamp is not compared.
[[nodiscard]] bool SameContent(const CanFrame& a, const CanFrame& b) noexcept;

/// candump's compact form, "123#DEADBEEF" (extended ids with 8 hex digits). For logs and test
/// messages; allocates, so not for the loop thread.
[[nodiscard]] std::string ToCandumpString(const CanFrame& frame);

}  // namespace teleop::can

#pragma once
/// @file
/// The clock of source stamps: ns since the Unix epoch (CLOCK_REALTIME), comparable across
/// time-synchronised hosts. Injected into readers so tests can fix "now".

#include <cstdint>
#include <functional>

namespace teleop::dds {

using StampClock = std::function<std::uint64_t()>;

/// CLOCK_REALTIME in ns. Real-time safe (vDSO).
[[nodiscard]] std::uint64_t RealtimeNowNs() noexcept;

}  // namespace teleop::dds

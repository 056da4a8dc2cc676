#include "teleop/can/can_frame.hpp"

#include <algorithm>
#include <array>
#include <cstdio>

#include "teleop/can/can_port.hpp"

namespace teleop::can {

bool CanFrame::IsValid() const noexcept {
  return dlc <= kMaxDlc && id <= (extended ? kMaxExtendedId : kMaxStandardId);
}

bool SameContent(const CanFrame& a, const CanFrame& b) noexcept {
  if (a.id != b.id || a.extended != b.extended || a.dlc != b.dlc || a.dlc > CanFrame::kMaxDlc) {
    return false;
  }
  return std::equal(a.data.begin(), a.data.begin() + a.dlc, b.data.begin());
}

std::string ToCandumpString(const CanFrame& frame) {
  std::array<char, 16> id_text{};
  std::snprintf(id_text.data(), id_text.size(), frame.extended ? "%08X#" : "%03X#",
                static_cast<unsigned>(frame.id));
  std::string text = id_text.data();
  const std::size_t count = std::min<std::size_t>(frame.dlc, CanFrame::kMaxDlc);
  for (std::size_t i = 0; i < count; ++i) {
    std::array<char, 4> byte_text{};
    std::snprintf(byte_text.data(), byte_text.size(), "%02X", static_cast<unsigned>(frame.data[i]));
    text += byte_text.data();
  }
  return text;
}

std::string_view ToString(CanStatus status) noexcept {
  switch (status) {
    case CanStatus::kOk: return "ok";
    case CanStatus::kTimeout: return "timeout";
    case CanStatus::kWouldBlock: return "would-block";
    case CanStatus::kBusOff: return "bus-off";
    case CanStatus::kErrorPassive: return "error-passive";
    case CanStatus::kClosed: return "closed";
    case CanStatus::kIoError: return "io-error";
    case CanStatus::kInvalidFrame: return "invalid-frame";
  }
  return "unknown";
}

std::string_view ToString(CanBusState state) noexcept {
  switch (state) {
    case CanBusState::kErrorActive: return "error-active";
    case CanBusState::kErrorWarning: return "error-warning";
    case CanBusState::kErrorPassive: return "error-passive";
    case CanBusState::kBusOff: return "bus-off";
  }
  return "unknown";
}

bool Passes(const CanFilter& filter, const CanFrame& frame) noexcept {
  return frame.extended == filter.extended && (frame.id & filter.mask) == (filter.id & filter.mask);
}

bool PassesAny(std::span<const CanFilter> filters, const CanFrame& frame) noexcept {
  return std::any_of(filters.begin(), filters.end(),
                     [&frame](const CanFilter& filter) { return Passes(filter, frame); });
}

std::span<const CanFilter> CanPort::AcceptAll() noexcept {
  static constexpr std::array<CanFilter, 2> kAll{CanFilter{0, 0, false}, CanFilter{0, 0, true}};
  return kAll;
}

}  // namespace teleop::can

#include "teleop/master/hw/can_adc_potentiometers.hpp"

#include <algorithm>
#include <cmath>

#include "teleop/canopen/cob_id.hpp"
#include "teleop/core/setup_error.hpp"

namespace teleop::master::hw {
namespace {

// CiA 401's predefined mapping: analogue inputs 1..4 in TPDO2, 5..8 in TPDO3.
constexpr int kFirstPdo = 2;
constexpr std::size_t kChannelsInFirstPdo = 4;

std::uint16_t FullScale(const CanAdcConfig& config) noexcept {
  return static_cast<std::uint16_t>((1U << config.adc_bits) - 1U);
}

}  // namespace

std::array<std::uint16_t, kLegCount> ToAdcCounts(
    const CanAdcConfig& config, const PotentiometerReading& reading) noexcept {
  std::array<std::uint16_t, kLegCount> counts{};
  const double full_scale = FullScale(config);
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (!reading.valid[i]) {
      counts[i] = 0;  // an open wire reads at the rail
      continue;
    }
    const double fraction = (reading.lengths_m[static_cast<int>(i)] - config.min_length_m) /
                            (config.max_length_m - config.min_length_m);
    counts[i] = static_cast<std::uint16_t>(std::clamp(std::round(fraction * full_scale), 0.0,
                                                      full_scale));
  }
  return counts;
}

void SendAdcPdos(const CanAdcConfig& config,
                 const std::array<std::uint16_t, kLegCount>& counts,
                 canopen::FrameSink& out) noexcept {
  for (int part = 0; part < 2; ++part) {
    can::CanFrame frame;
    frame.id = canopen::TpdoCobId(kFirstPdo + part, config.node_id);
    const std::size_t first = part == 0 ? 0 : kChannelsInFirstPdo;
    const std::size_t last = part == 0 ? kChannelsInFirstPdo : counts.size();
    frame.dlc = static_cast<std::uint8_t>(2 * (last - first));
    for (std::size_t i = first; i < last; ++i) {
      frame.data[2 * (i - first)] = static_cast<std::uint8_t>(counts[i] & 0xFF);
      frame.data[2 * (i - first) + 1] = static_cast<std::uint8_t>(counts[i] >> 8);
    }
    out.Push(frame);
  }
}

CanAdcPotentiometers::CanAdcPotentiometers(const CanAdcConfig& config, can::CanPort& port)
    : config_(config), port_(&port) {
  if (!canopen::IsValidNodeId(config.node_id) || config.adc_bits < 2 || config.adc_bits > 15 ||
      !(config.min_length_m < config.max_length_m) || config.stale_after_reads < 1) {
    throw SetupError(
        "CANopen ADC potentiometers: node id 1..127, 2..15 ADC bits, min length below max "
        "length and a positive staleness are required");
  }
  const std::array<can::CanFilter, 2> filters = {
      can::CanFilter::Standard(canopen::TpdoCobId(kFirstPdo, config.node_id)),
      can::CanFilter::Standard(canopen::TpdoCobId(kFirstPdo + 1, config.node_id))};
  if (port.SetReceiveFilters(filters) != can::CanStatus::kOk) {
    throw SetupError("CANopen ADC potentiometers: cannot set the receive filters of " +
                     std::string(port.name()));
  }
}

void CanAdcPotentiometers::Read(PotentiometerReading& out) noexcept {
  ++reads_since_update_;
  can::CanFrame frame;
  for (int i = 0; i < 64; ++i) {
    const can::CanStatus status = port_->Receive(frame, std::chrono::nanoseconds::zero());
    if (status != can::CanStatus::kOk) {
      if (status == can::CanStatus::kBusOff || status == can::CanStatus::kErrorPassive) {
        continue;
      }
      break;
    }
    const bool first = frame.id == canopen::TpdoCobId(kFirstPdo, config_.node_id);
    const std::size_t begin = first ? 0 : kChannelsInFirstPdo;
    const std::size_t end = first ? kChannelsInFirstPdo : counts_.size();
    if (frame.extended || frame.dlc < 2 * (end - begin)) {
      continue;  // CiA 301: a PDO shorter than its mapping is not processed
    }
    for (std::size_t c = begin; c < end; ++c) {
      counts_[c] = static_cast<std::uint16_t>(frame.data[2 * (c - begin)] |
                                              frame.data[2 * (c - begin) + 1] << 8);
    }
    part_seen_[first ? 0 : 1] = true;
    if (part_seen_[0] && part_seen_[1]) {
      part_seen_ = {};
      reads_since_update_ = 0;
      ++readings_;
    }
  }
  const bool fresh = readings_ > 0 && reads_since_update_ <= config_.stale_after_reads;
  const std::uint16_t full_scale = FullScale(config_);
  for (std::size_t c = 0; c < counts_.size(); ++c) {
    const std::uint16_t count = counts_[c];
    out.valid[c] = fresh && count > 0 && count < full_scale;
    out.lengths_m[static_cast<int>(c)] =
        config_.min_length_m + (config_.max_length_m - config_.min_length_m) *
                                   static_cast<double>(count) / full_scale;
  }
}

}  // namespace teleop::master::hw

#pragma once
/// @file
/// The six potentiometers read by a CANopen analogue input module (a CiA 401 device) on one
/// of the drives' buses, behind the same Potentiometers interface as the simulation.
///
/// The module is used in CiA 401's predefined mapping, configured by the site beforehand (the
/// master configures nothing on it): analogue inputs 0x6401 sub 1..4 (INTEGER16, the ADC's raw
/// count) in TPDO2 (COB-ID 0x280 + node) and sub 5..6 in TPDO3 (0x380 + node), both sent at
/// every SYNC (transmission type 1). A raw count maps linearly onto the potentiometer
/// hexapod's [min, max] length over the ADC's range; a count at either rail is an open or
/// shorted wire and reads invalid, as do all channels when no complete pair of PDOs has
/// arrived for `stale_after_reads` reads.

#include <array>
#include <cstdint>

#include "teleop/can/can_port.hpp"
#include "teleop/canopen/frame_sink.hpp"
#include "teleop/canopen/nmt.hpp"
#include "teleop/master/hw/potentiometers.hpp"

namespace teleop::master::hw {

struct CanAdcConfig {
  canopen::NodeId node_id = 7;
  /// The ADC's resolution: counts 0 .. 2^bits - 1 over [min_length_m, max_length_m].
  int adc_bits = 12;
  double min_length_m = 0.65;
  double max_length_m = 0.95;
  /// Reads without a fresh complete reading before every channel reads invalid.
  int stale_after_reads = 3;
};

/// The raw count of a reading as the module sends it (rails for invalid channels). Pure.
[[nodiscard]] std::array<std::uint16_t, kLegCount> ToAdcCounts(
    const CanAdcConfig& config, const PotentiometerReading& reading) noexcept;
/// The two PDOs of a module that read `counts` (the emulator's side). Real-time safe.
void SendAdcPdos(const CanAdcConfig& config,
                 const std::array<std::uint16_t, kLegCount>& counts,
                 canopen::FrameSink& out) noexcept;

class CanAdcPotentiometers final : public Potentiometers {
 public:
  /// `port` (outlives this object, used by it alone) gets receive filters for the module's
  /// two PDOs. Throws SetupError for an invalid configuration.
  CanAdcPotentiometers(const CanAdcConfig& config, can::CanPort& port);

  /// Takes the PDOs received since the last call. Real-time safe.
  void Read(PotentiometerReading& out) noexcept override;
  /// Complete readings received so far.
  [[nodiscard]] std::uint64_t readings() const noexcept { return readings_; }

 private:
  CanAdcConfig config_;
  can::CanPort* port_;
  std::array<std::uint16_t, kLegCount> counts_{};
  std::array<bool, 2> part_seen_{};
  int reads_since_update_ = 0;
  std::uint64_t readings_ = 0;
};

}  // namespace teleop::master::hw

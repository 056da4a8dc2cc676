#pragma once
/// @file
/// Six emulated CiA 402 drives around the simulated platform's physics, so that the whole
/// platform runs through real CANopen frames: the drives take their commands from the bus
/// (RPDOs, SDOs, NMT) and the platform's legs move by them; the drives report the platform's
/// encoders and limit switches back (TPDOs).
///
/// Coupling, per Advance():
/// - the platform's power stages are on while all six drives are in operation enabled (the
///   simulation switches its six legs together; a drive that leaves operation enabled
///   brakes every leg, which is what the master's parking would ask for anyway);
/// - leg rate command = (target velocity 0x60FF + velocity offset 0x60B1) x encoder
///   resolution; force feed-forward = torque offset 0x60B2 / 1000 x rated thrust;
/// - position actual 0x6064 and velocity actual 0x606C from the platform's encoder, in
///   increments; digital inputs 0x60FD bit 0 / bit 1 from the short / long limit switch;
/// - a leg the simulation trips (SimulatedFault::kDriveFault) becomes a drive fault with EMCY
///   0x2310 (continuous over current).

#include <array>
#include <chrono>
#include <memory>
#include <vector>

#include "teleop/can/can_port.hpp"
#include "teleop/canopen/drive_emulator.hpp"
#include "teleop/master/hw/simulated_platform.hpp"

namespace teleop::master::hw {

struct CanopenPlatformEmulatorConfig {
  std::array<canopen::NodeId, kLegCount> node_ids{1, 2, 3, 4, 5, 6};
  /// Leg travel per encoder increment (m); must match the master's.
  double encoder_resolution_m = 1e-6;
  /// The leg force at the rated torque (N), the scale of the torque offset.
  double rated_thrust_n = 180.0;
};

class CanopenPlatformEmulator {
 public:
  /// `platform` is stepped by this object from now on; `ports[leg]` is leg's drive's node on
  /// the bus (non-null). Both must outlive it.
  CanopenPlatformEmulator(SimulatedPlatform& platform, const CanopenPlatformEmulatorConfig& config,
                          const std::array<can::CanPort*, kLegCount>& ports);

  /// Powers the six drives on (boot-up messages).
  void PowerOn(std::chrono::nanoseconds now);
  /// Takes the frames waiting on every drive's port, answers them, and produces what is due
  /// (heartbeats).
  void Receive(std::chrono::nanoseconds now);
  /// Advances the physics by `dt_s` with the drives' commands and updates their actual values.
  void Advance(double dt_s);

  /// Digital inputs (0x60FD) of leg `leg`'s drive that read on whatever the platform's
  /// switches say: an injected limit switch. Bit 0 the short end, bit 1 the long end.
  void ForceDigitalInputs(std::size_t leg, std::uint32_t inputs) noexcept {
    forced_inputs_[leg] = inputs;
  }

  [[nodiscard]] canopen::Cia402DriveEmulator& drive(std::size_t leg) noexcept {
    return *drives_[leg];
  }
  [[nodiscard]] canopen::FrameSink& sink(std::size_t leg) noexcept { return *sinks_[leg]; }

 private:
  SimulatedPlatform* platform_;
  CanopenPlatformEmulatorConfig config_;
  std::array<can::CanPort*, kLegCount> ports_;
  std::vector<std::unique_ptr<canopen::Cia402DriveEmulator>> drives_;
  std::vector<std::unique_ptr<canopen::CanPortSink>> sinks_;
  bool platform_enabled_ = false;
  LegDriveFeedbacks feedback_{};
  std::array<std::uint32_t, kLegCount> forced_inputs_{};
};

}  // namespace teleop::master::hw

#pragma once
/// @file
/// The six linear potentiometers of the measurement hexapod (thesis 4.1-4.2), connected
/// directly between base and platform beside the actuated legs.

#include <array>

#include "teleop/kinematics/hexapod.hpp"

namespace teleop::master::hw {

/// One reading of all six potentiometers.
struct PotentiometerReading {
  /// Pin-to-pin lengths of the potentiometer hexapod (m), as converted from the ADC.
  kinematics::LegLengths lengths_m = kinematics::LegLengths::Zero();
  /// Whether each channel read a plausible value (an open wire reads at a rail: invalid).
  std::array<bool, kLegCount> valid{};
};

/// The potentiometers. Real-time safe: non-blocking, allocation-free, noexcept.
class Potentiometers {
 public:
  virtual ~Potentiometers() = default;
  virtual void Read(PotentiometerReading& out) noexcept = 0;

  /// The lengths the potentiometers should read as commanded (m), given before each Read():
  /// while the platform is driven, the commanded pose through the potentiometer hexapod's
  /// inverse kinematics; while the drives hold, the lengths last read (nothing moves). It is
  /// what lets an implementation tell a frozen channel (a value that stays put) from a
  /// platform at rest: a channel is frozen only while its commanded length moves. The
  /// default ignores it; so does the simulation, whose faults are injected. Real-time safe.
  virtual void SetCommandedLengths(const kinematics::LegLengths& lengths_m) noexcept {
    (void)lengths_m;
  }

 protected:
  Potentiometers() = default;
  Potentiometers(const Potentiometers&) = default;
  Potentiometers& operator=(const Potentiometers&) = default;
};

}  // namespace teleop::master::hw

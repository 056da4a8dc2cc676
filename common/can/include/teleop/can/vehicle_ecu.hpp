#pragma once
/// @file
/// The nodes on the vehicle's CAN bus (vehicle_protocol.hpp describes what they exchange). A
/// header of its own so that code that only names a node (the slave's safety supervisor) does
/// not take in the whole protocol.

#include <array>
#include <cstdint>

namespace teleop::can {

/// The nodes on the vehicle bus. The value is the node id used in the heartbeat (0x700 + id)
/// and fault (0x080 + id) frame ids.
enum class Ecu : std::uint8_t {
  kSlave = 1,     ///< The slave computer: the commander of the actuator ECUs.
  kSteering = 2,  ///< Steering motor controller on the rack and pinion.
  kBrake = 3,     ///< Brake motor controller pulling the drum-brake cable.
  kDrive = 4,     ///< Traction motor controller (accelerator, direction, battery).
  kSensor = 5,    ///< Range sensors (forward laser, four ultrasonic) and wheel speeds.
  kImu = 6,       ///< Inertial measurement unit.
};
inline constexpr std::array<Ecu, 6> kAllEcus{Ecu::kSlave, Ecu::kSteering, Ecu::kBrake,
                                              Ecu::kDrive, Ecu::kSensor, Ecu::kImu};

}  // namespace teleop::can

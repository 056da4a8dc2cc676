#pragma once
/// @file
/// Writes a message table as a DBC file (the de-facto CAN database format read by candump
/// viewers, cantools, canmatrix, SavvyCAN, ...). deploy/can/vehicle.dbc is this function's
/// output for VehicleMessages(), printed by `teleop-can-dbc`. Not real-time safe (allocates).

#include <span>
#include <string>

#include "teleop/can/vehicle_protocol.hpp"

namespace teleop::can {

/// The DBC text of `messages`: nodes, messages, signals with scaling, ranges and units, value
/// tables, comments, and the attributes GenMsgCycleTime, GenMsgSendType, TeleopTimeoutMs,
/// TeleopDataId and TeleopMaxDeltaCounter. Deterministic: the same table gives the same bytes.
[[nodiscard]] std::string WriteDbc(std::span<const MessageSpec> messages);

}  // namespace teleop::can

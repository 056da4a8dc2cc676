#pragma once
// The messages as JSON (field names as in the IDL, SI units in the names), and a flat
// human-readable rendering of the same.

#include <nlohmann/json.hpp>

#include <string>

#include "teleop/dds/reader.hpp"
#include "teleop/messages/driver_controls.hpp"
#include "teleop/messages/health.hpp"
#include "teleop/messages/platform_state.hpp"
#include "teleop/messages/ranges.hpp"
#include "teleop/messages/vehicle_state.hpp"

namespace teleop::spy {

nlohmann::json ToJson(const messages::DriverControls& m);
nlohmann::json ToJson(const messages::EmergencyStop& m);
nlohmann::json ToJson(const messages::VehicleState& m);
nlohmann::json ToJson(const messages::Ranges& m);
nlohmann::json ToJson(const messages::PlatformState& m);
nlohmann::json ToJson(const messages::Health& m);

/// The sample plus the reader's view: {"topic", "verdict", "reception_stamp_ns", "sample"}.
template <class Msg>
nlohmann::json ToJson(std::string_view topic, const dds::Received<Msg>& received) {
  return {{"topic", topic},
          {"verdict", dds::ToString(received.verdict)},
          {"reception_stamp_ns", received.reception_stamp_ns},
          {"sample", ToJson(received.message)}};
}

/// "a.b[2]: value" lines, one per leaf.
std::string ToText(const nlohmann::json& value);

}  // namespace teleop::spy

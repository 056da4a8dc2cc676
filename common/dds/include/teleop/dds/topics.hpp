#pragma once
/// @file
/// The topics of the contract: names, wire type names and the QoS profile of each side.

#include <array>
#include <optional>
#include <string_view>

#include "teleop/messages/driver_controls.hpp"
#include "teleop/messages/health.hpp"
#include "teleop/messages/platform_state.hpp"
#include "teleop/messages/ranges.hpp"
#include "teleop/messages/vehicle_state.hpp"

namespace teleop::dds {

/// One topic: its DDS name ("teleop/<short_name>"), the IDL type name, and the names of the
/// writer and reader profiles in the profiles file ("<short_name>.writer" / ".reader").
struct TopicInfo {
  std::string_view short_name;
  std::string_view topic_name;
  std::string_view type_name;
  std::string_view writer_profile;
  std::string_view reader_profile;
};

enum class TopicId { kDriverControls, kEmergencyStop, kVehicleState, kRanges, kPlatformState,
                     kHealth };

inline constexpr std::array<TopicInfo, 6> kTopics{{
    {"driver_controls", "teleop/driver_controls", "teleop::msg::DriverControls",
     "driver_controls.writer", "driver_controls.reader"},
    {"emergency_stop", "teleop/emergency_stop", "teleop::msg::EmergencyStop",
     "emergency_stop.writer", "emergency_stop.reader"},
    {"vehicle_state", "teleop/vehicle_state", "teleop::msg::VehicleState",
     "vehicle_state.writer", "vehicle_state.reader"},
    {"ranges", "teleop/ranges", "teleop::msg::Ranges", "ranges.writer", "ranges.reader"},
    {"platform_state", "teleop/platform_state", "teleop::msg::PlatformState",
     "platform_state.writer", "platform_state.reader"},
    {"health", "teleop/health", "teleop::msg::Health", "health.writer", "health.reader"},
}};

[[nodiscard]] constexpr const TopicInfo& Info(TopicId id) noexcept {
  return kTopics[static_cast<std::size_t>(id)];
}

/// The topic a message type travels on.
template <class Msg>
struct TopicOf;
template <>
struct TopicOf<messages::DriverControls> {
  static constexpr TopicId kId = TopicId::kDriverControls;
};
template <>
struct TopicOf<messages::EmergencyStop> {
  static constexpr TopicId kId = TopicId::kEmergencyStop;
};
template <>
struct TopicOf<messages::VehicleState> {
  static constexpr TopicId kId = TopicId::kVehicleState;
};
template <>
struct TopicOf<messages::Ranges> {
  static constexpr TopicId kId = TopicId::kRanges;
};
template <>
struct TopicOf<messages::PlatformState> {
  static constexpr TopicId kId = TopicId::kPlatformState;
};
template <>
struct TopicOf<messages::Health> {
  static constexpr TopicId kId = TopicId::kHealth;
};

/// Finds a topic by its short name ("vehicle_state") or full name ("teleop/vehicle_state").
[[nodiscard]] std::optional<TopicId> FindTopic(std::string_view name) noexcept;

}  // namespace teleop::dds

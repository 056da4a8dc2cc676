#pragma once
// The JSON Schema of a channel, derived from an example of its JSON messages: the message
// JSON (spy/src/message_json) is the single description of each field, so the schema cannot
// drift from what the server sends.

#include <nlohmann/json.hpp>

#include <string>

namespace teleop::view {

/// A JSON Schema (draft 2020-12 keywords) whose properties, types and array items follow
/// `example`: objects list every key as required, arrays take the schema of their first
/// element, numbers are "number" (NaN and infinities travel as null, so numbers may be null).
/// `title` names the schema.
[[nodiscard]] nlohmann::json SchemaOf(const nlohmann::json& example, const std::string& title = {});

}  // namespace teleop::view

#include "teleop/view/json_schema.hpp"

namespace teleop::view {

nlohmann::json SchemaOf(const nlohmann::json& example, const std::string& title) {
  using nlohmann::json;
  json schema = json::object();
  if (!title.empty()) schema["title"] = title;
  switch (example.type()) {
    case json::value_t::object: {
      schema["type"] = "object";
      json properties = json::object();
      json required = json::array();
      for (const auto& [key, value] : example.items()) {
        properties[key] = SchemaOf(value);
        required.push_back(key);
      }
      schema["properties"] = std::move(properties);
      schema["required"] = std::move(required);
      break;
    }
    case json::value_t::array:
      schema["type"] = "array";
      if (!example.empty()) {
        schema["items"] = SchemaOf(example.front());
      }
      break;
    case json::value_t::string: schema["type"] = "string"; break;
    case json::value_t::boolean: schema["type"] = "boolean"; break;
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: schema["type"] = "integer"; break;
    // A message's double fields: dumped NaN and infinities are null on the wire.
    case json::value_t::number_float: schema["type"] = json::array({"number", "null"}); break;
    default: schema["type"] = "null"; break;
  }
  return schema;
}

}  // namespace teleop::view

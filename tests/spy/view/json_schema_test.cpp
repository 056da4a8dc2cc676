// A channel's JSON Schema follows an example message: types, required keys, array items.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "teleop/view/json_schema.hpp"

namespace teleop::view {
namespace {

using nlohmann::json;

TEST(JsonSchema, FollowsTheExampleFieldByField) {
  const json example = {{"speed_mps", 0.0},
                        {"sequence_number", 7U},
                        {"mode", "driving"},
                        {"valid", true},
                        {"force_mps2", {0.0, 0.0, 0.0}},
                        {"pose", {{"x_m", 0.0}}}};
  const json schema = SchemaOf(example, "Example");
  EXPECT_EQ(schema["title"], "Example");
  EXPECT_EQ(schema["type"], "object");
  EXPECT_EQ(schema["required"].size(), example.size());
  const auto& p = schema["properties"];
  EXPECT_EQ(p["speed_mps"]["type"], json::array({"number", "null"}));
  EXPECT_EQ(p["sequence_number"]["type"], "integer");
  EXPECT_EQ(p["mode"]["type"], "string");
  EXPECT_EQ(p["valid"]["type"], "boolean");
  EXPECT_EQ(p["force_mps2"]["type"], "array");
  EXPECT_EQ(p["force_mps2"]["items"]["type"], json::array({"number", "null"}));
  EXPECT_EQ(p["pose"]["properties"]["x_m"]["type"], json::array({"number", "null"}));
  EXPECT_EQ(p["pose"]["required"], json::array({"x_m"}));
}

TEST(JsonSchema, AnEmptyArrayHasNoItems) {
  const json schema = SchemaOf(json::array());
  EXPECT_EQ(schema["type"], "array");
  EXPECT_FALSE(schema.contains("items"));
  EXPECT_FALSE(schema.contains("title"));
}

}  // namespace
}  // namespace teleop::view

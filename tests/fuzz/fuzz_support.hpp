#pragma once
// What the fuzz targets share: the input as text, the checks of what every configuration
// loader and every JSON Lines command promises for any input.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "teleop/core/config_reader.hpp"
#include "teleop/core/demand.hpp"

namespace teleop::fuzz {

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) noexcept {
  return {reinterpret_cast<const char*>(data), size};
}

/// Parses `text` with a configuration loader `parse(text, source_name)` and checks what every
/// loader promises: a typed configuration, or a teleop::ConfigError that names the file (any
/// other exception escapes and libFuzzer reports it).
template <class Parse>
void CheckConfigLoader(std::string_view text, const Parse& parse) {
  constexpr const char* kSourceName = "fuzz.yaml";
  try {
    static_cast<void>(parse(text, kSourceName));
  } catch (const ConfigError& error) {
    TELEOP_DEMAND(error.file() == kSourceName, "a configuration error does not name the file");
    TELEOP_DEMAND(error.line() >= 0, "a configuration error has a negative line");
  }
}

/// Feeds `text` to a JSON Lines command `run(in, out)` and checks what every such command
/// promises: one output line per non-blank input line, each a JSON object, and a tally that
/// does not count more lines than there are.
template <class Run>
void CheckJsonLinesCommand(std::string_view text, const Run& run) {
  std::istringstream in{std::string{text}};
  std::ostringstream out;
  const auto tally = run(in, out);

  int requests = 0;
  {
    std::istringstream lines{std::string{text}};
    std::string line;
    while (std::getline(lines, line)) {
      if (line.find_first_not_of(" \t\n\v\f\r") != std::string::npos) ++requests;
    }
  }
  int answers = 0;
  std::istringstream written{out.str()};
  std::string line;
  while (std::getline(written, line)) {
    ++answers;
    const nlohmann::json answer = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    TELEOP_DEMAND(answer.is_object(), "an answer line is not a JSON object");
  }
  TELEOP_DEMAND(answers == requests, "not one answer line per request line");
  TELEOP_DEMAND(tally.failed_lines >= 0 && tally.failed_lines <= requests,
                "the tally counts more failed lines than there are");
  TELEOP_DEMAND(tally.negative_answers >= 0 &&
                    tally.negative_answers + tally.failed_lines <= requests,
                "the tally counts more answers than there are");
}

}  // namespace teleop::fuzz

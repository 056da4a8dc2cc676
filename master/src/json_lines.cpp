#include "json_lines.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <string>

namespace teleop::master {

int ProcessJsonLines(std::istream& in, std::ostream& out, const LineHandler& handler) {
  int failed_lines = 0;
  int line_number = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++line_number;
    if (std::all_of(line.begin(), line.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; })) {
      continue;
    }
    const std::string where = "line " + std::to_string(line_number) + ": ";
    try {
      const nlohmann::json input = nlohmann::json::parse(line);
      if (!input.is_object()) {
        throw LineError("expected a JSON object");
      }
      WriteJsonLine(out, handler(input));
    } catch (const nlohmann::json::exception& error) {
      // Not JSON, or JSON it cannot hold (a number like 1e999 overflows a double).
      ++failed_lines;
      // nlohmann's message starts with its own "[json.exception.parse_error.101] " tag.
      std::string message = error.what();
      if (const auto bracket = message.find("] "); bracket != std::string::npos) {
        message.erase(0, bracket + 2);
      }
      WriteJsonLine(out, {{"error", where + "not valid JSON: " + message}});
    } catch (const LineError& error) {
      ++failed_lines;
      WriteJsonLine(out, {{"error", where + error.what()}});
    }
  }
  return failed_lines;
}

void WriteJsonLine(std::ostream& out, const nlohmann::json& value) {
  // nlohmann::json prints doubles in their shortest round-trip form.
  out << value.dump() << '\n' << std::flush;
}

template <int N>
Eigen::Matrix<double, N, 1> ReadVector(const nlohmann::json& object, std::string_view key) {
  const auto member = object.find(key);
  if (member == object.end()) {
    throw LineError("missing \"" + std::string{key} + "\"");
  }
  if (!member->is_array() || member->size() != static_cast<std::size_t>(N)) {
    throw LineError("\"" + std::string{key} + "\" must be an array of " + std::to_string(N) +
                    " numbers");
  }
  Eigen::Matrix<double, N, 1> vector;
  for (int i = 0; i < N; ++i) {
    const nlohmann::json& element = (*member)[static_cast<std::size_t>(i)];
    if (!element.is_number()) {
      throw LineError("\"" + std::string{key} + "\"[" + std::to_string(i) + "] is not a number");
    }
    const double value = element.get<double>();
    if (!std::isfinite(value)) {
      throw LineError("\"" + std::string{key} + "\"[" + std::to_string(i) + "] is not finite");
    }
    vector[i] = value;
  }
  return vector;
}

template <int N>
std::optional<Eigen::Matrix<double, N, 1>> ReadOptionalVector(const nlohmann::json& object,
                                                              std::string_view key) {
  if (!object.contains(key)) {
    return std::nullopt;
  }
  return ReadVector<N>(object, key);
}

template Eigen::Matrix<double, 6, 1> ReadVector<6>(const nlohmann::json&, std::string_view);
template std::optional<Eigen::Matrix<double, 6, 1>> ReadOptionalVector<6>(const nlohmann::json&,
                                                                          std::string_view);

nlohmann::json ToJsonArray(const Eigen::Matrix<double, 6, 1>& vector) {
  nlohmann::json array = nlohmann::json::array();
  for (int i = 0; i < vector.size(); ++i) {
    array.push_back(vector[i]);
  }
  return array;
}

void CheckMembers(const nlohmann::json& object, std::initializer_list<std::string_view> allowed) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw LineError("unknown member \"" + key + "\"");
    }
  }
}

}  // namespace teleop::master

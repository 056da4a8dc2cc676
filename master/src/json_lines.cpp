#include "teleop/master/json_lines.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace teleop::master {

namespace {

// nlohmann::json keeps the last of two members with one name; a request that names a member
// twice is ambiguous, so the parse stops at the second.
nlohmann::json ParseWithoutDuplicateMembers(const std::string& line) {
  std::vector<std::set<std::string>> keys_per_object;
  const nlohmann::json::parser_callback_t reject_duplicates =
      [&keys_per_object](int /*depth*/, nlohmann::json::parse_event_t event,
                         nlohmann::json& parsed) {
        using Event = nlohmann::json::parse_event_t;
        if (event == Event::object_start) {
          keys_per_object.emplace_back();
        } else if (event == Event::object_end) {
          keys_per_object.pop_back();
        } else if (event == Event::key && !keys_per_object.back().insert(parsed.get<std::string>()).second) {
          throw LineError("member \"" + parsed.get<std::string>() + "\" given twice");
        }
        return true;
      };
  return nlohmann::json::parse(line, reject_duplicates);
}

// The path of the first number in `value` that is not finite ("legs[2]"), or empty.
std::string FirstNonFinite(const nlohmann::json& value, const std::string& path) {
  if (value.is_number_float()) {
    return std::isfinite(value.get<double>()) ? std::string{} : path;
  }
  if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      std::string found = FirstNonFinite(value[i], path + "[" + std::to_string(i) + "]");
      if (!found.empty()) return found;
    }
  } else if (value.is_object()) {
    for (const auto& [key, member] : value.items()) {
      std::string found = FirstNonFinite(member, path.empty() ? key : path + "." + key);
      if (!found.empty()) return found;
    }
  }
  return {};
}

}  // namespace

LinesTally ProcessJsonLines(std::istream& in, std::ostream& out, const LineHandler& handler,
                            const AnswerIsNo& is_no) {
  LinesTally tally;
  int line_number = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++line_number;
    if (std::all_of(line.begin(), line.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; })) {
      continue;
    }
    const std::string where = "line " + std::to_string(line_number) + ": ";
    try {
      const nlohmann::json input = ParseWithoutDuplicateMembers(line);
      if (!input.is_object()) {
        throw LineError("expected a JSON object");
      }
      const nlohmann::json answer = handler(input);
      if (const std::string bad = FirstNonFinite(answer, ""); !bad.empty()) {
        throw LineError("the answer's " + bad +
                        " is not finite: the input is outside what the platform can be");
      }
      if (is_no && is_no(answer)) ++tally.negative_answers;
      WriteJsonLine(out, answer);
    } catch (const nlohmann::json::exception& error) {
      // Not JSON, not UTF-8, or JSON it cannot hold (a number like 1e999 overflows a double).
      ++tally.failed_lines;
      // nlohmann's message starts with its own "[json.exception.parse_error.101] " tag.
      std::string message = error.what();
      if (const auto bracket = message.find("] "); bracket != std::string::npos) {
        message.erase(0, bracket + 2);
      }
      WriteJsonLine(out, {{"error", where + "not valid JSON: " + message}});
    } catch (const LineError& error) {
      ++tally.failed_lines;
      WriteJsonLine(out, {{"error", where + error.what()}});
    }
  }
  return tally;
}

void WriteJsonLine(std::ostream& out, const nlohmann::json& value) {
  // nlohmann::json prints doubles in their shortest round-trip form. An error message may
  // quote the input's bytes: those that are not UTF-8 are printed as U+FFFD, so that the
  // output stays JSON.
  out << value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n'
      << std::flush;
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

#pragma once
// JSON Lines plumbing shared by the master's stream sub-commands (ik, fk, dynamics, ...): one
// JSON object in per line, one out per line, a bad line answered with an error object and
// processing going on.

#include <functional>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string_view>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace teleop::master {

/// What a line handler throws for bad input; the message becomes `{"error":"line N: ..."}`.
class LineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Turns one input object into one output object; throws LineError for bad input.
using LineHandler = std::function<nlohmann::json(const nlohmann::json& input)>;

/// Whether an answer says "no" (a pose out of reach, lengths with no pose): such a line is
/// answered, not failed, but the command's exit status tells.
using AnswerIsNo = std::function<bool(const nlohmann::json& answer)>;

/// What a stream of lines came to.
struct LinesTally {
  int failed_lines = 0;      ///< malformed input, or an answer that is not finite
  int negative_answers = 0;  ///< answered, and the answer was "no"
};

/// Reads `in` line by line (blank lines are skipped), parses each as JSON, calls `handler`
/// and writes its result as one line. A line that is not valid UTF-8, not a JSON object, has
/// a member twice, makes the handler throw LineError, or gets an answer holding a number that
/// is not finite (JSON would print null) gets one `{"error":"line N: ..."}` line instead, and
/// the lines after it are processed as usual. Output is flushed per line so that the command
/// can sit in a pipe.
LinesTally ProcessJsonLines(std::istream& in, std::ostream& out, const LineHandler& handler,
                            const AnswerIsNo& is_no = nullptr);

/// Writes `value` as one line with full round-trip precision of every double.
void WriteJsonLine(std::ostream& out, const nlohmann::json& value);

/// The member `key` of `object` as `N` finite numbers; LineError when it is missing, not an
/// array, of another length, or holds anything but finite numbers.
template <int N>
Eigen::Matrix<double, N, 1> ReadVector(const nlohmann::json& object, std::string_view key);

/// The same for an optional member: nullopt when absent.
template <int N>
std::optional<Eigen::Matrix<double, N, 1>> ReadOptionalVector(const nlohmann::json& object,
                                                              std::string_view key);

/// A JSON array of the vector's elements.
nlohmann::json ToJsonArray(const Eigen::Matrix<double, 6, 1>& vector);

/// Rejects members of `object` other than `allowed` (a misspelt "gues" must not be ignored).
void CheckMembers(const nlohmann::json& object, std::initializer_list<std::string_view> allowed);

extern template Eigen::Matrix<double, 6, 1> ReadVector<6>(const nlohmann::json&,
                                                          std::string_view);
extern template std::optional<Eigen::Matrix<double, 6, 1>> ReadOptionalVector<6>(
    const nlohmann::json&, std::string_view);

}  // namespace teleop::master

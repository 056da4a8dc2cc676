#pragma once
/// @file
/// Reading YAML configuration into typed structs, once, at start-up (error tier 2: bad setup
/// throws ConfigError, a SetupError that main() reports before exiting kExitSetupError).
///
/// A ConfigMap hands out the values of one YAML mapping by key, each checked for its type and
/// range, and remembers which keys were read: Finish() then rejects any key nobody asked for,
/// so a misspelt key is an error rather than a silently ignored setting. Every error names the
/// file, the line and the full key path ("platform.yaml:12: actuators.radius_m: ...").
/// Not real-time safe: configuration is read before the loops start.

#include <cstddef>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "teleop/core/setup_error.hpp"

namespace teleop {

/// A configuration error with the place it was found: "FILE:LINE: KEY: WHAT".
class ConfigError : public SetupError {
 public:
  ConfigError(std::string file, int line, std::string key, const std::string& what);
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  /// 1-based line, or 0 when the error is not tied to a line (an unreadable file).
  [[nodiscard]] int line() const noexcept { return line_; }
  /// Full key path, e.g. "actuators.radius_m"; empty for the whole file.
  [[nodiscard]] const std::string& key() const noexcept { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// The admissible range of a number. Non-finite values are always rejected.
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  [[nodiscard]] static NumberRange Any() noexcept { return {}; }
  [[nodiscard]] static NumberRange Positive() noexcept {
    return {0.0, std::numeric_limits<double>::infinity(), true, false};
  }
  [[nodiscard]] static NumberRange NonNegative() noexcept {
    return {0.0, std::numeric_limits<double>::infinity(), false, false};
  }
  [[nodiscard]] static NumberRange Closed(double lo, double hi) noexcept {
    return {lo, hi, false, false};
  }
  [[nodiscard]] bool Contains(double value) const noexcept;
  /// "in (0, inf)", "in [0.5, 2]", ...
  [[nodiscard]] std::string Describe() const;
};

/// One YAML mapping of a configuration file.
class ConfigMap {
 public:
  /// Parses a file whose top level is a mapping. Throws ConfigError (unreadable file, YAML
  /// syntax error with its line, a top level that is not a mapping, a duplicate key).
  [[nodiscard]] static ConfigMap LoadFile(const std::filesystem::path& path);
  /// The same for text in memory; `source_name` stands for the file name in errors.
  [[nodiscard]] static ConfigMap LoadString(std::string_view yaml_text, std::string source_name);

  ConfigMap(ConfigMap&&) noexcept;
  ConfigMap& operator=(ConfigMap&&) noexcept;
  ConfigMap(const ConfigMap&) = delete;
  ConfigMap& operator=(const ConfigMap&) = delete;
  ~ConfigMap();

  [[nodiscard]] bool Has(std::string_view key) const;

  /// A finite number within `range`.
  [[nodiscard]] double Number(std::string_view key, NumberRange range = {});
  /// A sequence of exactly `count` finite numbers, each within `range`.
  [[nodiscard]] std::vector<double> Numbers(std::string_view key, std::size_t count,
                                            NumberRange range = {});
  /// A whole number within [min, max].
  [[nodiscard]] long long Integer(std::string_view key, long long min, long long max);
  [[nodiscard]] bool Boolean(std::string_view key);
  [[nodiscard]] std::string String(std::string_view key);
  /// A string that must be one of `allowed`.
  [[nodiscard]] std::string Choice(std::string_view key, const std::vector<std::string>& allowed);
  /// A nested mapping.
  [[nodiscard]] ConfigMap Map(std::string_view key);

  /// Throws ConfigError for the first key of this mapping that was never read.
  void Finish() const;

  /// Throws a ConfigError at `key` of this mapping (its line, or the mapping's own line when
  /// the key is absent): for rules that relate several values.
  [[noreturn]] void Fail(std::string_view key, const std::string& message) const;

  /// The file this mapping came from, as named in errors.
  [[nodiscard]] const std::string& source_name() const noexcept;

 private:
  struct Impl;
  explicit ConfigMap(std::unique_ptr<Impl> impl) noexcept;
  std::unique_ptr<Impl> impl_;
};

}  // namespace teleop

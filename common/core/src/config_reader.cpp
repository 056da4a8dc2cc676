#include "teleop/core/config_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace teleop {
namespace {

std::string FormatError(const std::string& file, int line, const std::string& key,
                        const std::string& what) {
  std::ostringstream out;
  out << file;
  if (line > 0) {
    out << ':' << line;
  }
  out << ": ";
  if (!key.empty()) {
    out << key << ": ";
  }
  out << what;
  return out.str();
}

int LineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// yaml-cpp converts "true" or "0x10" to a double without complaint; a configuration number is
// written as a plain decimal, so check the scalar's text before converting it.
bool LooksLikeDecimalNumber(const std::string& text) {
  if (text.empty()) {
    return false;
  }
  return std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E';
  });
}

// Edits (insert, delete, replace, swap of neighbours) between two keys, a few letters long.
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1,
                          d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

// Whether `written` looks like a misspelling of `meant`: a third of its letters at most.
bool LooksLikeMisspelling(std::string_view written, std::string_view meant) {
  const std::size_t distance = EditDistance(written, meant);
  return distance > 0 && distance <= std::max<std::size_t>(1, meant.size() / 3);
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string key, const std::string& what)
    : SetupError(FormatError(file, line, key, what)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

bool NumberRange::Contains(double value) const noexcept {
  if (!std::isfinite(value)) {
    return false;
  }
  const bool above_min = min_exclusive ? value > min : value >= min;
  const bool below_max = max_exclusive ? value < max : value <= max;
  return above_min && below_max;
}

std::string NumberRange::Describe() const {
  std::string text = "in ";
  text += min_exclusive || std::isinf(min) ? '(' : '[';
  text += std::isinf(min) ? "-inf" : FormatNumber(min);
  text += ", ";
  text += std::isinf(max) ? "inf" : FormatNumber(max);
  text += max_exclusive || std::isinf(max) ? ')' : ']';
  return text;
}

struct ConfigMap::Impl {
  std::string source_name;
  std::string path;  // key path of this mapping, "" for the top level
  YAML::Node node;
  std::set<std::string, std::less<>> read_keys;

  [[nodiscard]] std::string FullKey(std::string_view key) const {
    return path.empty() ? std::string{key} : path + "." + std::string{key};
  }

  [[noreturn]] void FailAt(const YAML::Node& at, std::string_view key,
                           const std::string& message) const {
    throw ConfigError(source_name, LineOf(at), FullKey(key), message);
  }

  // The node of a key that must be present; marks the key as read.
  YAML::Node Require(std::string_view key) {
    read_keys.emplace(key);
    const YAML::Node value = node[std::string{key}];
    if (!value.IsDefined()) {
      // A misspelt key is what a missing one usually is: name the key that is there instead.
      for (const auto& entry : node) {
        const std::string written = entry.first.Scalar();
        if (!read_keys.contains(written) && LooksLikeMisspelling(written, key)) {
          FailAt(entry.first, written,
                 "unknown key (did you mean '" + std::string{key} + "'? it is missing)");
        }
      }
      FailAt(node, key, "missing key");
    }
    if (value.IsNull()) {
      FailAt(value, key, "has no value");
    }
    return value;
  }

  double ToNumber(const YAML::Node& value, std::string_view key, const NumberRange& range) const {
    if (!value.IsScalar() || !LooksLikeDecimalNumber(value.Scalar())) {
      FailAt(value, key, "expected a number, got '" + Describe(value) + "'");
    }
    double number = 0.0;
    try {
      number = value.as<double>();
    } catch (const YAML::Exception&) {
      FailAt(value, key, "expected a number, got '" + value.Scalar() + "'");
    }
    if (!std::isfinite(number)) {
      FailAt(value, key, "must be finite, got '" + value.Scalar() + "'");
    }
    if (!range.Contains(number)) {
      FailAt(value, key, "value " + value.Scalar() + " out of range: must be " + range.Describe());
    }
    return number;
  }

  static std::string Describe(const YAML::Node& value) {
    if (value.IsScalar()) {
      return value.Scalar();
    }
    if (value.IsSequence()) {
      return "a sequence";
    }
    if (value.IsMap()) {
      return "a mapping";
    }
    return "nothing";
  }

  // Rejects duplicate keys, which yaml-cpp would otherwise keep silently (the first one wins).
  void CheckKeysUnique() const {
    std::set<std::string, std::less<>> seen;
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      if (!seen.insert(key).second) {
        throw ConfigError(source_name, LineOf(entry.first), FullKey(key), "duplicate key");
      }
    }
  }
};

ConfigMap::ConfigMap(std::unique_ptr<Impl> impl) noexcept : impl_(std::move(impl)) {}
ConfigMap::ConfigMap(ConfigMap&&) noexcept = default;
ConfigMap& ConfigMap::operator=(ConfigMap&&) noexcept = default;
ConfigMap::~ConfigMap() = default;

ConfigMap ConfigMap::LoadFile(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) {
    throw ConfigError(path.string(), 0, "", "cannot open the configuration file");
  }
  std::ostringstream text;
  text << file.rdbuf();
  return LoadString(text.str(), path.string());
}

ConfigMap ConfigMap::LoadString(std::string_view yaml_text, std::string source_name) {
  auto impl = std::make_unique<Impl>();
  impl->source_name = std::move(source_name);
  try {
    impl->node = YAML::Load(std::string{yaml_text});
  } catch (const YAML::Exception& error) {
    throw ConfigError(impl->source_name, error.mark.line >= 0 ? error.mark.line + 1 : 0, "",
                      "YAML syntax error: " + error.msg);
  }
  if (!impl->node.IsMap()) {
    throw ConfigError(impl->source_name, LineOf(impl->node), "",
                      "the top level must be a mapping of keys to values");
  }
  impl->CheckKeysUnique();
  return ConfigMap{std::move(impl)};
}

bool ConfigMap::Has(std::string_view key) const {
  return impl_->node[std::string{key}].IsDefined();
}

double ConfigMap::Number(std::string_view key, NumberRange range) {
  const YAML::Node value = impl_->Require(key);
  return impl_->ToNumber(value, key, range);
}

std::vector<double> ConfigMap::Numbers(std::string_view key, std::size_t count,
                                       NumberRange range) {
  const YAML::Node value = impl_->Require(key);
  if (!value.IsSequence()) {
    impl_->FailAt(value, key,
                  "expected a sequence of " + std::to_string(count) + " numbers, got '" +
                      Impl::Describe(value) + "'");
  }
  if (value.size() != count) {
    impl_->FailAt(value, key,
                  "expected " + std::to_string(count) + " numbers, got " +
                      std::to_string(value.size()));
  }
  std::vector<double> numbers;
  numbers.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::string element_key = std::string{key} + "[" + std::to_string(i) + "]";
    numbers.push_back(impl_->ToNumber(value[i], element_key, range));
  }
  return numbers;
}

long long ConfigMap::Integer(std::string_view key, long long min, long long max) {
  const YAML::Node value = impl_->Require(key);
  const std::string text = value.IsScalar() ? value.Scalar() : "";
  const bool digits_only =
      !text.empty() && std::all_of(text.begin() + (text[0] == '-' ? 1 : 0), text.end(),
                                   [](char c) { return c >= '0' && c <= '9'; });
  if (!digits_only || text == "-") {
    impl_->FailAt(value, key, "expected a whole number, got '" + Impl::Describe(value) + "'");
  }
  long long number = 0;
  try {
    number = value.as<long long>();
  } catch (const YAML::Exception&) {
    impl_->FailAt(value, key, "expected a whole number, got '" + text + "'");
  }
  if (number < min || number > max) {
    impl_->FailAt(value, key,
                  "value " + text + " out of range: must be in [" + std::to_string(min) + ", " +
                      std::to_string(max) + "]");
  }
  return number;
}

bool ConfigMap::Boolean(std::string_view key) {
  const YAML::Node value = impl_->Require(key);
  if (value.IsScalar() && value.Scalar() == "true") {
    return true;
  }
  if (value.IsScalar() && value.Scalar() == "false") {
    return false;
  }
  impl_->FailAt(value, key, "expected true or false, got '" + Impl::Describe(value) + "'");
}

std::string ConfigMap::String(std::string_view key) {
  const YAML::Node value = impl_->Require(key);
  if (!value.IsScalar()) {
    impl_->FailAt(value, key, "expected a string, got " + Impl::Describe(value));
  }
  return value.Scalar();
}

std::string ConfigMap::Choice(std::string_view key, const std::vector<std::string>& allowed) {
  std::string text = String(key);
  if (std::find(allowed.begin(), allowed.end(), text) == allowed.end()) {
    std::string list;
    for (const auto& option : allowed) {
      list += (list.empty() ? "" : ", ") + option;
    }
    impl_->FailAt(impl_->node[std::string{key}], key,
                  "'" + text + "' is not one of: " + list);
  }
  return text;
}

ConfigMap ConfigMap::Map(std::string_view key) {
  const YAML::Node value = impl_->Require(key);
  if (!value.IsMap()) {
    impl_->FailAt(value, key, "expected a mapping, got '" + Impl::Describe(value) + "'");
  }
  auto child = std::make_unique<Impl>();
  child->source_name = impl_->source_name;
  child->path = impl_->FullKey(key);
  child->node = value;
  child->CheckKeysUnique();
  return ConfigMap{std::move(child)};
}

void ConfigMap::Finish() const {
  for (const auto& entry : impl_->node) {
    const std::string key = entry.first.Scalar();
    if (!impl_->read_keys.contains(key)) {
      std::string nearest;
      std::size_t nearest_distance = 0;
      for (const std::string& known : impl_->read_keys) {
        const std::size_t distance = EditDistance(key, known);
        if (LooksLikeMisspelling(key, known) && (nearest.empty() || distance < nearest_distance)) {
          nearest = known;
          nearest_distance = distance;
        }
      }
      impl_->FailAt(entry.first, key,
                    nearest.empty() ? std::string{"unknown key"}
                                    : "unknown key (did you mean '" + nearest + "'?)");
    }
  }
}

void ConfigMap::Fail(std::string_view key, const std::string& message) const {
  const YAML::Node value = impl_->node[std::string{key}];
  impl_->FailAt(value.IsDefined() ? value : impl_->node, key, message);
}

const std::string& ConfigMap::source_name() const noexcept { return impl_->source_name; }

}  // namespace teleop

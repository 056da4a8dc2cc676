#pragma once
// For the tests of the configuration loaders: the ConfigError that a load throws, and what
// every loader promises of it (the file, the 1-based line and the key, and a message that
// begins "file:line: key").

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "teleop/core/config_reader.hpp"

namespace teleop::test {

/// The ConfigError that `load` throws. When it throws none, a test failure, and in its place
/// an error of no file, line 0, no key and the message "accepted".
inline ConfigError ConfigErrorOf(const std::function<void()>& load) {
  try {
    load();
  } catch (const ConfigError& error) {
    return error;
  }
  ADD_FAILURE() << "accepted: no ConfigError";
  return ConfigError("", 0, "", "accepted");
}

/// Expects `load` to throw a ConfigError of `file` at `line` naming `key`, and saying so.
inline void ExpectConfigError(const std::function<void()>& load, const std::string& file, int line,
                              const std::string& key) {
  const ConfigError error = ConfigErrorOf(load);
  EXPECT_EQ(error.file(), file) << error.what();
  EXPECT_EQ(error.line(), line) << error.what();
  EXPECT_EQ(error.key(), key) << error.what();
  EXPECT_NE(std::string{error.what()}.find(file + ":" + std::to_string(line) + ": " + key),
            std::string::npos)
      << error.what();
}

}  // namespace teleop::test

// Where the binaries find their default files: the environment override, and the source tree
// for a binary of the build tree (this test's executable is one). The installed case, a binary
// outside the build tree, is tests/deploy/install_test.sh.

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "teleop/core/default_paths.hpp"

namespace teleop {
namespace {

// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(DefaultPaths, BuildTreeBinaryReadsTheSourceTree) {
  ScopedEnv unset{"TELEOP_CONFIG_DIR", ""};
  EXPECT_EQ(DefaultConfigPath("platform.yaml"),
            std::filesystem::path{TELEOP_SOURCE_DIR} / "deploy/config/platform.yaml");
  EXPECT_EQ(DefaultDeployDir("TELEOP_TEST_UNSET_DIR", TELEOP_SOURCE_DIR "/deploy/dds", "dds"),
            std::filesystem::path{TELEOP_SOURCE_DIR} / "deploy/dds");
}

TEST(DefaultPaths, EnvironmentOverridesBoth) {
  ScopedEnv dir{"TELEOP_CONFIG_DIR", "/opt/site/teleop"};
  EXPECT_EQ(DefaultConfigPath("slave.yaml"), std::filesystem::path{"/opt/site/teleop/slave.yaml"});
}

TEST(DefaultPaths, MissingSourceTreeFallsBackToTheInstalledCopy) {
  ScopedEnv unset{"TELEOP_TEST_UNSET_DIR", ""};
  const std::filesystem::path dir =
      DefaultDeployDir("TELEOP_TEST_UNSET_DIR", "/nonexistent/teleop/deploy/dds", "dds");
  EXPECT_NE(dir, std::filesystem::path{"/nonexistent/teleop/deploy/dds"});
  EXPECT_EQ(dir.filename(), "dds");
  EXPECT_EQ(dir.parent_path().filename(), "teleop");
}

}  // namespace
}  // namespace teleop

// teleop-master: the simulator side. Sub-commands are wired here; each one's work lives in
// its own file. Exit status: 0 success, 1 some input lines failed, 2 bad setup (configuration,
// files), as CLI11 says for bad command lines.

#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "kinematics_commands.hpp"
#include "teleop/core/default_paths.hpp"
#include "teleop/master/platform_config.hpp"

namespace {

constexpr int kExitLinesFailed = 1;
constexpr int kExitSetupError = 2;

int LinesStatus(int failed_lines) { return failed_lines == 0 ? 0 : kExitLinesFailed; }

}  // namespace

int main(int argc, char** argv) {
  using teleop::master::PlatformConfig;

  CLI::App app{"teleop-master: the driving simulator's side of teleop (Stewart platform, "
               "motion cues, operator input)"};
  app.require_subcommand(1);

  std::string config_option;
  const auto add_config_option = [&config_option](CLI::App* command) {
    command->add_option("--config", config_option,
                        "platform configuration file (default: deploy/config/platform.yaml of "
                        "the source tree, or the installed copy)");
  };
  const auto load_config = [&config_option]() -> PlatformConfig {
    const std::filesystem::path path = config_option.empty()
                                           ? teleop::DefaultConfigPath("platform.yaml")
                                           : std::filesystem::path{config_option};
    return teleop::master::LoadPlatformConfig(path);
  };

  int status = 0;

  CLI::App* kinematics = app.add_subcommand(
      "kinematics", "kinematics of the platform on JSON Lines (stdin -> stdout, SI units)");
  kinematics->require_subcommand(1);

  CLI::App* ik = kinematics->add_subcommand(
      "ik", R"(inverse kinematics: {"pose":[x,y,z,roll,pitch,yaw]} -> {"legs":[6],"reachable":b})");
  add_config_option(ik);
  ik->callback([&] {
    status = LinesStatus(
        teleop::master::RunInverseKinematicsCommand(load_config(), std::cin, std::cout));
  });

  CLI::App* fk = kinematics->add_subcommand(
      "fk", R"(forward kinematics: {"legs":[6]} [+ "guess":[6], "sensor":true] -> {"pose":[6],...})");
  add_config_option(fk);
  fk->callback([&] {
    status = LinesStatus(
        teleop::master::RunForwardKinematicsCommand(load_config(), std::cin, std::cout));
  });

  CLI::App* workspace = kinematics->add_subcommand(
      "workspace", "largest single-axis excursions within the leg limits, beside Table 2");
  add_config_option(workspace);
  bool workspace_table = false;
  workspace->add_flag("--table", workspace_table, "print a table for people instead of JSON");
  workspace->callback(
      [&] { teleop::master::RunWorkspaceCommand(load_config(), workspace_table, std::cout); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const std::exception& error) {
    std::cerr << "teleop-master: error: " << error.what() << '\n';
    return kExitSetupError;
  }
  return status;
}

// teleop-master: the simulator side. Sub-commands are wired here; each one's work lives in
// its own file. Exit status: 0 success, 1 some input lines failed, 2 bad setup (configuration,
// files), as CLI11 says for bad command lines.

#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "kinematics_commands.hpp"
#include "teleop/master/platform_run.hpp"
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

  CLI::App* run = app.add_subcommand(
      "run", "the thesis' chapter-5 tests on the simulated platform: home, follow a motion, park");
  add_config_option(run);
  teleop::master::RunOptions run_options;
  run->add_option("--motion", run_options.motion, "y-sine | roll-sine | circle | step")
      ->capture_default_str();
  run->add_option("--feedback", run_options.feedback, "encoder | pot")->capture_default_str();
  run->add_option("--duration", run_options.duration_s, "seconds following the motion")
      ->capture_default_str();
  run->add_option("--out", run_options.out_dir, "run folder for the CSV and the PNG plots");
  run->add_option("--y-amplitude", run_options.y_amplitude_m, "y-sine amplitude (m)")
      ->capture_default_str();
  run->add_option("--y-frequency", run_options.y_frequency_hz, "y-sine frequency (Hz)")
      ->capture_default_str();
  run->add_option("--roll-amplitude", run_options.roll_amplitude_rad, "roll-sine amplitude (rad)")
      ->capture_default_str();
  run->add_option("--roll-frequency", run_options.roll_frequency_hz, "roll-sine frequency (Hz)")
      ->capture_default_str();
  run->add_option("--circle-diameter", run_options.circle_diameter_m, "circle diameter (m)")
      ->capture_default_str();
  run->add_option("--circle-period", run_options.circle_period_s, "circle period (s)")
      ->capture_default_str();
  run->add_option("--step-height", run_options.step_height_m, "step in z (m)")
      ->capture_default_str();
  run->add_flag("--ideal-sensors", run_options.ideal_sensors,
                "potentiometers without noise, hysteresis, dead band or quantisation");
  run->add_option("--fault", run_options.fault,
                  "inject: none | stuck-leg | encoder-stop | pot-dropout | pot-jump | "
                  "drive-fault | stale-setpoint")
      ->capture_default_str();
  run->add_option("--fault-time", run_options.fault_time_s, "seconds after engaging")
      ->capture_default_str();
  run->add_option("--fault-leg", run_options.fault_leg, "leg or channel 0..5")
      ->capture_default_str();
  run->callback([&] {
    status = teleop::master::RunRunCommand(load_config(), run_options, std::cout);
  });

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

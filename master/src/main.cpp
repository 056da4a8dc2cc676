// teleop-master: the simulator side. Sub-commands are wired here; each one's work lives in
// its own file. Exit status: 0 success, 1 some input lines failed, 2 bad setup (configuration,
// files), as CLI11 says for bad command lines; the kinematics commands 3 when every line was
// answered and some answer was "no" (a pose out of reach, lengths without a pose), analyze 3
// when the drives cannot follow a motion; 6 when an output (a file, standard output) could not
// be written in full. Every status per command: docs/exit-statuses.md.

#include <exception>
#include <initializer_list>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "teleop/master/analyze_command.hpp"
#include "teleop/master/control_channel.hpp"
#include "teleop/master/drive_command.hpp"
#include "teleop/master/dynamics_command.hpp"
#include "teleop/master/kinematics_commands.hpp"
#include "teleop/dds/cli_options.hpp"
#include "teleop/master/platform_run.hpp"
#include "teleop/core/default_paths.hpp"
#include "teleop/core/output_file.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_hardware.hpp"
#include "teleop/core/version.hpp"

namespace {

// Also the status of an error that is neither a bad setup nor a failed output.
constexpr int kExitLinesFailed = 1;
constexpr int kExitSomeAnswerNo = 3;

int LinesStatus(const teleop::master::LinesTally& tally) {
  if (tally.failed_lines > 0) return kExitLinesFailed;
  return tally.negative_answers > 0 ? kExitSomeAnswerNo : 0;
}

}  // namespace

int main(int argc, char** argv) {
  using teleop::master::PlatformConfig;

  CLI::App app{"teleop-master: the driving simulator's side of teleop (Stewart platform, "
               "motion cues, operator input)"};
  app.set_version_flag("--version", teleop::VersionLine("teleop-master"));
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
  ik->footer("Exit status: 0 every line answered and every pose within reach; 1 some line "
             "failed (an error line each); 2 bad setup; 3 every line answered, some pose out "
             "of reach (its \"limits\" name the legs).");
  ik->callback([&] {
    status = LinesStatus(
        teleop::master::RunInverseKinematicsCommand(load_config(), std::cin, std::cout));
  });

  CLI::App* fk = kinematics->add_subcommand(
      "fk", R"(forward kinematics: {"legs":[6]} [+ "guess":[6], "sensor":true] -> {"pose":[6],...})");
  add_config_option(fk);
  fk->footer("Exit status: 0 every line answered and solved; 1 some line failed (an error "
             "line each); 2 bad setup; 3 every line answered, some lengths without a pose "
             "(their \"reason\" says why).");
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

  CLI::App* dynamics = kinematics->add_subcommand(
      "dynamics", R"(inverse dynamics: {"pose":[6],"twist":[6],"accel":[6]} [+ "wrench":[6]] -> {"forces":[6]})");
  add_config_option(dynamics);
  dynamics->callback([&] {
    status = LinesStatus(
        teleop::master::RunDynamicsCommand(load_config(), std::cin, std::cout));
  });

  CLI::App* analyze = app.add_subcommand(
      "analyze", "actuator forces of the test motions and the Table 2 envelope against the "
                 "drives: table, CSV and PNG plots");
  add_config_option(analyze);
  teleop::master::AnalyzeOptions analyze_options;
  analyze
      ->add_option("--motion", analyze_options.motion,
                   "y-sine | roll-sine | circle | envelope-x|y|z|roll|pitch|yaw | envelope | all")
      ->capture_default_str();
  analyze->add_option("--out", analyze_options.output_dir, "folder for the CSV files and plots")
      ->capture_default_str();
  analyze->add_option("--cycles", analyze_options.cycles, "periods of the sines and the circle")
      ->capture_default_str();
  analyze->add_option("--rate", analyze_options.sample_rate_hz, "samples per second")
      ->capture_default_str();
  analyze->add_option("--y-amplitude", analyze_options.y_amplitude_m, "y-sine amplitude (m)")
      ->capture_default_str();
  analyze->add_option("--y-frequency", analyze_options.y_frequency_hz, "y-sine frequency (Hz)")
      ->capture_default_str();
  analyze
      ->add_option("--roll-amplitude", analyze_options.roll_amplitude_rad,
                   "roll-sine amplitude (rad)")
      ->capture_default_str();
  analyze
      ->add_option("--roll-frequency", analyze_options.roll_frequency_hz,
                   "roll-sine frequency (Hz)")
      ->capture_default_str();
  analyze
      ->add_option("--circle-diameter", analyze_options.circle_diameter_m, "circle diameter (m)")
      ->capture_default_str();
  analyze->add_option("--circle-period", analyze_options.circle_period_s, "circle period (s)")
      ->capture_default_str();
  analyze
      ->add_option("--payload-kg", analyze_options.payload_kg,
                   "a rigid point mass on the platform (a seated operator)")
      ->capture_default_str();
  analyze
      ->add_option("--payload-height", analyze_options.payload_height_m,
                   "the payload's height above the platform centre (m)")
      ->capture_default_str();
  analyze
      ->add_option("--gnuplot", analyze_options.gnuplot,
                   "gnuplot program for the PNG plots; empty: no plots")
      ->capture_default_str();
  analyze->footer("Exit status: 0 the drives can follow every motion; 1 some motion met a "
                  "singular pose (samples skipped); 2 bad setup (configuration, a bad option, "
                  "--out not writable); 3 every motion analysed, the drives cannot follow some "
                  "(its table says EXCEEDED); 6 an output could not be written in full (a full "
                  "disk, a closed standard output); 100 and up a bad command line.");
  analyze->callback([&] {
    status = teleop::master::RunAnalyzeCommand(load_config(), analyze_options, std::cout);
  });

  CLI::App* run = app.add_subcommand(
      "run", "the thesis' chapter-5 tests on the platform's hardware (hardware.yaml: the "
             "simulated platform, or CiA 402 drives on CANopen): home, follow a motion, park");
  add_config_option(run);
  std::string hardware_option;
  const auto add_hardware_option = [&hardware_option](CLI::App* command) {
    command->add_option("--hardware", hardware_option,
                        "hardware configuration: drives simulated | canopen, potentiometers "
                        "simulated | canopen_adc | iio (default: hardware.yaml of deploy/config "
                        "in the source tree, or the installed copy)");
  };
  const auto load_hardware = [&hardware_option] {
    return teleop::master::LoadPlatformHardwareConfig(
        hardware_option.empty() ? teleop::DefaultConfigPath("hardware.yaml")
                                : std::filesystem::path{hardware_option});
  };
  add_hardware_option(run);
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
  run->add_option("--priority", run_options.fifo_priority,
                  "SCHED_FIFO priority of the real-time loop on the CANopen drives (0: none)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  run->footer(
      "Exit status: 0 homed, engaged and parked (without --fault: with no fault latched); 1 it "
      "did not; 2 bad setup (configuration, a CAN interface, a drive that does not boot or "
      "refuses its configuration, a bus plan over its load limit, --out not writable); 6 the run "
      "folder could not be written in full (a full disk: the run goes on to park); 100 and up a "
      "bad command line.");
  run->callback([&] {
    const teleop::master::PlatformConfig config = load_config();
    status = teleop::master::RunRunCommand(config, load_hardware(), run_options, std::cout);
  });

  CLI::App* drive = app.add_subcommand(
      "drive", "the live master: the platform (hardware.yaml) on the real-time loop, moved by "
               "motion cues from the vehicle state on DDS once the operator engages it; "
               "publishes platform state and health");
  add_config_option(drive);
  add_hardware_option(drive);
  teleop::master::DriveOptions drive_options;
  teleop::dds::CliOptions drive_dds;
  teleop::dds::AddCliOptions(*drive, drive_dds, "master");
  std::optional<std::string> drive_control_socket;
  drive->add_option("--control-socket", drive_control_socket,
                    "the local control socket for `teleop-master estop|reset` (default: "
                    "$XDG_RUNTIME_DIR/teleop/master.sock, else /run/teleop/master.sock; "
                    "none: no control channel)");
  drive->add_option("--duration", drive_options.duration_s,
                    "seconds from the start until parking (homing included); 0: until SIGINT "
                    "or SIGTERM")
      ->capture_default_str();
  drive->add_option("--driver-scenario", drive_options.driver_scenario,
                    "publish the driver controls of this scenario's timeline (the scripted "
                    "operator) at 100 Hz while engaged")
      ->check(CLI::ExistingFile);
  std::optional<std::string> operator_input;
  CLI::Option* operator_input_option =
      drive->add_option("--operator-input", operator_input,
                        "the operator at the wheel and pedals (evdev): their mapping file "
                        "(no value: operator.yaml beside platform.yaml); driver controls at "
                        "100 Hz while engaged, the safe stop while a device is lost")
          ->expected(0, 1);
  drive->add_option("--vehicle-id", drive_options.vehicle_id,
                    "the vehicle whose state drives the cues")
      ->capture_default_str();
  drive->add_option("--platform-id", drive_options.platform_id,
                    "key of the published platform state and health")
      ->capture_default_str();
  drive->add_option("--stale-after", drive_options.vehicle_state_timeout_s,
                    "a vehicle state older than this (s) is stale: the cue washes out")
      ->capture_default_str();
  drive->add_option("--priority", drive_options.fifo_priority,
                    "SCHED_FIFO priority of the platform loop (0: none; the operator's stream "
                    "and the DDS threads run 10 below it)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  drive->add_flag("--engage", drive_options.engage_at_start,
                  "the operator's word at start: home, then engage (and end on a platform "
                  "fault); without it the platform stays parked until `teleop-master home` or "
                  "`engage`");
  drive->add_flag("--ideal-sensors", drive_options.ideal_sensors,
                  "potentiometers without noise, hysteresis, dead band or quantisation");
  drive->add_option("--park-after-vehicle-loss", drive_options.park_after_vehicle_loss_s,
                    "once a vehicle state was seen: with none fresh for this long (s, 0.1..600) "
                    "the vehicle is lost: stop the operator, park, exit 3")
      ->capture_default_str();
  std::string drive_out_dir;
  drive->add_option("--out", drive_out_dir,
                    "run folder: platform.csv, master_summary.json, plots.gp, cue_and_pose.png, "
                    "leg_lengths.png, tracking_error.png (checked before anything moves; a "
                    "folder that exists is kept: the run gets a new, timestamped name)");
  drive->add_option("--gnuplot", drive_options.gnuplot,
                    "gnuplot program for the run folder's plots (missing: the plots are "
                    "skipped, the CSV and the summary written)")
      ->capture_default_str();
  drive->footer(
      "Exit status (first that holds; the last line says which):\n"
      "  0 with --engage: homed, engaged and parked without a fault after --duration or\n"
      "    SIGINT/SIGTERM (without --engage: at rest without a fault, parked if homed), and\n"
      "    the vehicle stopped only as commanded (dead-man, the master's emergency stop) or\n"
      "    to protect itself (obstacle)\n"
      "  1 it did not: homing failed, a platform fault, not parked, plots failed\n"
      "  2 bad setup (configuration, hardware.yaml, a CAN interface or IIO device, profiles,\n"
      "    --out not writable, --control-socket taken)\n"
      "  3 the vehicle was lost (--park-after-vehicle-loss) and the platform parked\n"
      "  5 with an operator: no vehicle state ever arrived\n"
      "  6 the run folder (--out) could not be written in full (a full disk; the drive went\n"
      "    on and parked, the error line names the file)\n"
      "  4 with an operator: the vehicle stopped for something the operator did not command\n"
      "    (link_loss, loop_stall, fault, an emergency stop the master did not engage)\n"
      "  100 and up a bad command line");
  drive->callback([&] {
    drive_options.profiles_file = drive_dds.profiles_file;
    drive_options.profile = drive_dds.profile;
    drive_options.domain_id = drive_dds.domain_id;
    drive_options.interface_address = drive_dds.interface_address;
    drive_options.initial_peers = drive_dds.peers;
    drive_options.discovery_server = drive_dds.discovery_server;
    drive_options.security_dir = drive_dds.security_dir;
    drive_options.partition = drive_dds.partition;
    if (drive_control_socket) drive_options.control_socket = *drive_control_socket;
    drive_options.out_dir = drive_out_dir;
    if (operator_input_option->count() > 0) {
      if (operator_input && !operator_input->empty()) {
        drive_options.operator_config = *operator_input;
      } else {
        drive_options.operator_config =
            config_option.empty()
                ? teleop::DefaultConfigPath("operator.yaml")
                : std::filesystem::path{config_option}.parent_path() / "operator.yaml";
      }
    }
    const teleop::master::PlatformConfig config = load_config();
    drive_options.hardware = load_hardware();
    status = teleop::master::RunDriveCommand(config, drive_options, std::cout);
  });

  // The terminal's commands to a running drive (control_channel.hpp).
  std::string control_socket;
  const auto add_control_socket = [&control_socket](CLI::App* command) {
    command->add_option("--control-socket", control_socket,
                        "the drive's control socket (default: $XDG_RUNTIME_DIR/teleop/"
                        "master.sock, else /run/teleop/master.sock)");
    command->footer(
        "Exit status: 0 the drive did it; 1 the drive refused (the answer says why); 3 no "
        "drive answered (not running, or another --control-socket).");
  };
  const auto send = [&control_socket, &status](teleop::master::ControlCommand command) {
    const std::filesystem::path path = control_socket.empty()
                                           ? teleop::master::DefaultControlSocketPath()
                                           : std::filesystem::path{control_socket};
    const auto answer = teleop::master::SendControlCommand(path, command);
    if (answer) {
      std::cout << "teleop-master: " << *answer << '\n';
      status = 0;
      return;
    }
    std::cerr << "teleop-master: error: " << answer.error() << '\n';
    const bool nobody = answer.error().starts_with("no teleop-master drive") ||
                        answer.error().starts_with("no answer");
    status = nobody ? 3 : 1;
  };
  using teleop::master::ControlCommand;
  struct TerminalCommand {
    const char* name;
    ControlCommand command;
    const char* help;
  };
  // Each a sub-command of `parent` that sends its command to the running drive.
  const auto add_terminal_commands = [&add_control_socket, &send](
                                         CLI::App* parent,
                                         std::initializer_list<TerminalCommand> commands) {
    for (const TerminalCommand& c : commands) {
      CLI::App* sub = parent->add_subcommand(c.name, c.help);
      add_control_socket(sub);
      const ControlCommand command = c.command;
      sub->callback([&send, command] { send(command); });
    }
  };
  CLI::App* estop = app.add_subcommand(
      "estop", "the master's emergency stop in a running `teleop-master drive`, from a terminal");
  estop->require_subcommand(1);
  add_terminal_commands(
      estop,
      {{"engage", ControlCommand::kEstopEngage,
        "engage the master's emergency stop (the vehicle brakes at once and latches)"},
       {"release", ControlCommand::kEstopRelease,
        "release the terminal's emergency stop (the vehicle stays stopped until a reset)"},
       {"status", ControlCommand::kEstopStatus,
        "say whether the master's emergency stop is engaged, and by whom"},
       {"reset", ControlCommand::kReset, "as `teleop-master reset`"}});
  // The platform in a running drive: the operator's word.
  add_terminal_commands(
      &app,
      {{"home", ControlCommand::kHome,
        "home the platform of a running drive (the potentiometers give the leg lengths) and "
        "park it at home"},
       {"engage", ControlCommand::kEngage,
        "engage the platform of a running drive: it follows the motion cues (homing first when "
        "not homed); refused while a fault is latched"},
       {"park", ControlCommand::kPark, "park the platform of a running drive at home"},
       {"status", ControlCommand::kStatus,
        "print the platform's state in a running drive (mode, latched faults)"}});
  add_terminal_commands(
      &app, {{"reset", ControlCommand::kReset,
              "clear the platform's latched faults (once parked) and ask the vehicle, through a "
              "running drive's operator, to clear a latched stop (reset_request for 0.5 s; the "
              "master's own stop must be released)"}});

  try {
    app.parse(argc, argv);
    // An answer that did not reach standard output (`> /dev/full`, a closed pipe) is no answer.
    teleop::CheckStandardOutput();
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const teleop::OutputError& error) {
    std::cerr << "teleop-master: error: " << error.what() << '\n';
    return teleop::kExitOutputFailed;
  } catch (const teleop::SetupError& error) {
    return teleop::ReportSetupError("teleop-master", error);
  } catch (const std::exception& error) {
    std::cerr << "teleop-master: error: " << error.what() << '\n';
    return kExitLinesFailed;
  }
  return status;
}

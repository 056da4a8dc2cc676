// teleop-slave: the vehicle's side of teleop. Runs the 200 Hz cycle (SlaveController) on a
// PeriodicLoop against the vehicle's CAN bus (--can IFACE, SocketCAN) or against the ECU
// emulator in-process on the in-process bus (--sim, the default). The driver controls come from
// the scenario's timeline (a scripted driver) or, with --dds, from the master. Ends after
// --duration (default: the scenario's) or on SIGINT/SIGTERM; a real vehicle (--can with --dds)
// needs no scenario and then runs until a signal. Exit status: 0 after a run, 2 for a bad setup
// (configuration, scenario, interface, an output that cannot be created), 6 when an output
// failed during the run (--log, --can-log, --summary: a full disk; the vehicle runs on and
// the lost rows are counted) and CLI11's for a bad command line (docs/exit-statuses.md).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "imu_watch.hpp"
#include "teleop/slave/dds_link.hpp"
#include "step_log.hpp"
#include "teleop/can/candump_log.hpp"
#include "teleop/can/in_process_can_bus.hpp"
#include "teleop/can/socket_can_port.hpp"
#include "teleop/core/config_reader.hpp"
#include "teleop/core/default_paths.hpp"
#include "teleop/core/fresh_path.hpp"
#include "teleop/core/latest_value.hpp"
#include "teleop/core/output_file.hpp"
#include "teleop/core/periodic_loop.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/core/wall_clock.hpp"
#include "teleop/core/wakeup.hpp"
#include "teleop/dds/cli_options.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/core/run_until.hpp"
#include "teleop/slave/sim/scripted_driver.hpp"
#include "teleop/slave/sim/vehicle_emulator.hpp"
#include "teleop/slave/slave_config.hpp"
#include "teleop/slave/slave_controller.hpp"
#include "teleop/vehicle/scenario.hpp"
#include "teleop/vehicle/vehicle_config.hpp"
#include "teleop/core/version.hpp"

namespace {

struct Options {
  std::string config;
  std::optional<std::string> can_interface;  // set: SocketCAN; "" = the config's
  bool sim = false;
  std::string scenario;
  std::string vehicle_config;
  std::optional<double> duration_s;
  std::string log;
  std::string can_log;
  std::string summary;
  std::optional<double> link_loss_at_s;
  std::vector<std::string> faults;
  std::uint64_t seed = 1;
  int priority = 80;
  bool dds = false;
  teleop::dds::CliOptions dds_options;
  std::uint32_t vehicle_id = 1;
};

// Why the command line needs a --scenario, or "" when it needs none: only a real vehicle
// (--can with --dds) runs without one.
std::string MissingScenario(const Options& options) {
  if (!options.scenario.empty()) return {};
  if (!options.dds) {
    return "--scenario is required without --dds: its timeline is the driver";
  }
  if (!options.can_interface) {
    return "--scenario is required with --sim: it is the simulated vehicle's world (a real "
           "vehicle runs with --can IFACE --dds and no scenario)";
  }
  if (options.link_loss_at_s) {
    return "--link-loss-at needs --scenario: it stops the scenario's scripted driver";
  }
  return {};
}

// The monotonic clock (s); real-time safe.
// Where an output goes: `requested`, or a new timestamped name when that exists (a restart
// never overwrites the previous run's files), said on standard output.
std::filesystem::path OutputPath(const std::string& requested, const char* option) {
  std::error_code error;
  if (std::filesystem::is_directory(requested, error)) {
    throw teleop::SetupError(std::string{option} + " " + requested + " is a folder: give a file");
  }
  const std::filesystem::path path = teleop::FreshPath(requested, std::chrono::system_clock::now());
  if (path != std::filesystem::path{requested}) {
    std::cout << "teleop-slave: " << option << ' ' << requested << " exists: writing "
              << path.string() << " instead" << std::endl;
  }
  return path;
}

double SteadySeconds() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

int Run(const Options& options) {
  using namespace teleop;
  const std::filesystem::path config_path = options.config.empty()
                                                ? DefaultConfigPath("slave.yaml")
                                                : std::filesystem::path{options.config};
  const slave::SlaveConfig config = slave::LoadSlaveConfig(config_path);
  // The scenario is the scripted driver's timeline and, with --sim, the world. A real vehicle
  // (--can with --dds) needs none: the master drives it and its world is real (main() checks).
  std::optional<vehicle::Scenario> scenario;
  if (!options.scenario.empty()) scenario = vehicle::LoadScenario(options.scenario);
  // With neither a scenario nor --duration the run lasts until SIGINT / SIGTERM (a service).
  const double duration_s = options.duration_s.value_or(
      scenario ? scenario->duration_s : std::numeric_limits<double>::infinity());

  // Every option is checked before the bus is touched.
  if (!options.faults.empty() && options.can_interface) {
    throw SetupError("--fault needs --sim (the emulator runs elsewhere)");
  }
  const std::vector<slave::sim::InjectedFault> faults = slave::sim::ParseFaults(options.faults);

  std::optional<slave::sim::ScriptedDriverSource> driver;
  if (scenario) {
    slave::sim::ScriptedDriverOptions driver_options;
    driver_options.link_loss_at_s = options.link_loss_at_s;
    driver.emplace(*scenario, driver_options);
  }

  // The bus: SocketCAN, or the in-process bus with the emulated ECUs on it.
  std::unique_ptr<can::CanPort> slave_port;
  std::shared_ptr<can::InProcessCanBus> bus;
  std::optional<can::InProcessCanPort> ecu_port;
  std::optional<slave::sim::VehicleEmulator> emulator;
  if (options.can_interface) {
    const std::string name =
        options.can_interface->empty() ? config.can_interface : *options.can_interface;
    // The slave reads every frame on the bus (unknown ones are counted): room for about 4000
    // frames, a second of a saturated 500 kbit/s bus, so that a stalled moment or a flood
    // does not push out the ECUs' frames.
    can::SocketCanOptions socket_options;
    socket_options.receive_buffer_bytes = 4 << 20;
    slave_port = std::make_unique<can::SocketCanPort>(name, socket_options);
  } else {
    bus = can::InProcessCanBus::Create();
    slave_port = std::make_unique<can::InProcessCanPort>(bus->Attach("slave"));
    ecu_port.emplace(bus->Attach("ecus"));
    slave::sim::EmulatorOptions emulator_options;
    emulator_options.vehicle = vehicle::LoadVehicleConfig(
        options.vehicle_config.empty() ? DefaultConfigPath("vehicle.yaml")
                                       : std::filesystem::path{options.vehicle_config});
    emulator_options.seed = options.seed;
    emulator_options.timeout_scale = config.can.timeout_scale;
    emulator.emplace(emulator_options, *scenario, *ecu_port);
  }
  // Every frame of the bus in candump's log format, written off the loop thread. SocketCAN's
  // received frames keep the kernel's stamps (the ones candump prints); the in-process bus is
  // logged as interface "sim" (replay it with canplayer -I FILE vcan0=sim).
  std::optional<can::CandumpLog> can_log;
  std::optional<can::LoggingCanPort> logging_port;
  if (!options.can_log.empty()) {
    can_log.emplace(OutputPath(options.can_log, "--can-log"),
                    emulator ? std::string{"sim"} : std::string(slave_port->name()), 16384,
                    &can::SystemWallClock, &std::cerr);
    logging_port.emplace(*slave_port, *can_log, !emulator);
  }
  can::CanPort& bus_port = logging_port ? static_cast<can::CanPort&>(*logging_port) : *slave_port;
  for (const slave::sim::InjectedFault& fault : faults) emulator->AddFault(fault);
  // Over DDS: driver controls from the master instead of the scenario's timeline, and the
  // vehicle state, ranges and health published for it.
  std::optional<dds::Participant> participant;
  std::optional<slave::DdsDriverControlsSource> dds_driver;
  // Posted by the DDS readers' callbacks: a fresh sample wakes the loop between its cycles.
  Wakeup arrival;
  std::optional<slave::SlavePublisher> publisher;
  slave::DriverControlsSource* driver_source = driver ? &*driver : nullptr;
  if (options.dds) {
    dds::ParticipantOptions participant_options =
        dds::ToParticipantOptions(options.dds_options, "teleop-slave", "slave");
    participant_options.thread_priority = FeederPriority(options.priority);
    participant.emplace(participant_options);
    // The ECUs' start-up grace is the stations' too: their stop must be known before arming.
    dds_driver.emplace(*participant, options.vehicle_id, config.supervisor.max_command_age_s,
                       config.can.startup_grace_s, &arrival);
    driver_source = &*dds_driver;
    publisher.emplace(*participant, options.vehicle_id, &*dds_driver,
                      FeederPriority(options.priority));
    if (!publisher->warning().empty()) {
      std::cerr << "teleop-slave: warning: " << publisher->warning() << '\n';
    }
  }
  slave::SlaveController controller(config, bus_port, *driver_source);

  // Every output is created before the run (a path that cannot be written is a bad setup
  // found now, not after the run), so that one run's files also share a timestamp.
  std::optional<OutputFile> summary;
  if (!options.summary.empty()) summary.emplace(OutputPath(options.summary, "--summary"), "--summary");
  std::optional<OutputFile> csv;
  if (!options.log.empty()) csv.emplace(OutputPath(options.log, "--log"), "--log");
  slave::StepLog log(csv ? &*csv : nullptr, std::cout, std::cerr);

  const auto period = std::chrono::nanoseconds{
      static_cast<std::int64_t>(std::llround(1e9 / config.loop_rate_hz))};
  // The loop thread: emulated ECUs (in-process), then the slave's cycle, then the hand-off.
  const auto cycle = [&](double now_s) {
    if (emulator) emulator->Step(now_s);
    // The clock around the step, for the summary's time from a command to its CAN frame.
    const double step_start_s = SteadySeconds();
    const slave::SlaveStepResult& result = controller.Step(now_s);
    log.Push(result, step_start_s, SteadySeconds(), UnixTimeNow());
    if (publisher) publisher->Offer(result);
  };
  PeriodicLoop loop(period, cycle, options.priority, options.priority > 0);
  // A real vehicle for a master: each IMU frame wakes the loop for a cycle at once, so that
  // its vehicle state does not wait for the next one (the simulated ECUs step inside the
  // cycles, so their frames are read in the cycle that made them).
  std::optional<slave::ImuWatch> imu_watch;
  if (dds_driver && !emulator) {
    imu_watch.emplace(std::string(slave_port->name()), arrival, options.priority);
    if (!imu_watch->priority_warning().empty()) {
      std::cerr << "teleop-slave: warning: SCHED_FIFO not granted ("
                << imu_watch->priority_warning() << "): the IMU watch runs at normal priority\n";
    }
  }
  if (dds_driver) {
    // Between cycles, on the loop thread: a fresh command to the actuator frames at once, and
    // a fresh IMU frame to the vehicle state.
    loop.SetWakeHandler(arrival, [&](double now_s) {
      if (imu_watch && imu_watch->TakeArrival()) {
        cycle(now_s);
        return controller.next_wake_s();
      }
      const double step_start_s = SteadySeconds();
      if (const slave::SlaveStepResult* result = controller.OnInput(now_s)) {
        log.Push(*result, step_start_s, SteadySeconds(), UnixTimeNow());
        if (publisher) publisher->Offer(*result);
      }
      return controller.next_wake_s();
    });
  }
  std::cout << "teleop-slave: " << (emulator ? "simulated vehicle (in-process bus)"
                                             : "CAN interface " + std::string(slave_port->name()))
            << (scenario ? ", scenario " + scenario->name : std::string{", no scenario"}) << ", ";
  if (std::isfinite(duration_s)) {
    std::cout << duration_s << " s";
  } else {
    std::cout << "until SIGINT/SIGTERM";
  }
  std::cout << " at " << config.loop_rate_hz << " Hz" << std::endl;
  // Frames that queued while the process set up (seconds on a slow start: the DDS
  // participant, the outputs) describe the vehicle as it was then: the first cycle starts
  // from a drained socket. Bounded, as a cycle's read is, against a babbling node.
  std::uint64_t discarded_at_start = 0;
  for (can::CanFrame frame; discarded_at_start < 65536; ++discarded_at_start) {
    const can::CanStatus status = bus_port.Receive(frame, std::chrono::nanoseconds{0});
    if (status == can::CanStatus::kWouldBlock || status == can::CanStatus::kClosed ||
        status == can::CanStatus::kIoError) {
      break;
    }
  }
  if (discarded_at_start > 0) {
    std::cout << "teleop-slave: " << discarded_at_start
              << " CAN frames queued during start-up discarded" << std::endl;
  }
  const LoopSetup setup = loop.Start();
  if (!setup.warning.empty()) std::cerr << "teleop-slave: warning: " << setup.warning << '\n';
  // The main thread only waits for the end of the run (or a signal); the loop keeps its own
  // deadlines.
  if (teleop::WaitForEndOfRun(duration_s)) {
    std::cout << "teleop-slave: stopped by a signal" << std::endl;
  }
  loop.Stop();
  if (imu_watch) imu_watch->Stop();
  log.Stop();
  if (can_log) can_log->Stop();

  const slave::SlaveStepResult& last = controller.last();
  const slave::EdgeDrops drops = dds_driver ? dds_driver->Drops() : slave::EdgeDrops{};
  const LoopStatistics stats = loop.Statistics();
  const slave::VehicleIoCounters& io = controller.io().counters();
  char line[700];
  std::snprintf(line, sizeof line,
                "teleop-slave: end t=%.3f s mode=%s stop_cause=%s faults=%s speed_mps=%.3f "
                "steering_rad=%.4f cable_m=%.4f rejected=%llu foreign_writers=%zu\n"
                "teleop-slave: can frames_received=%llu usable=%llu e2e_errors=%llu "
                "repeated=%llu stale=%llu wrong_sequence=%llu sent=%llu send_failures=%llu "
                "sent_at_once=%llu held_by_spacing=%llu\n"
                "teleop-slave: loop cycles=%llu overruns=%llu cycle_max_s=%.6f wakes=%llu "
                "log_dropped=%llu states_dropped=%llu\n",
                last.now_s - log.origin_s(), ToString(last.supervisor.mode),
                ToString(last.supervisor.stop_cause),
                slave::FaultNames(last.supervisor.latched_faults).c_str(), last.speed_mps,
                last.measured.steering.road_wheel_angle_rad, last.measured.brake.cable_position_m,
                static_cast<unsigned long long>(last.supervisor.RejectedTotal() + drops.wrong_vehicle +
                                                drops.queue_full),
                last.supervisor.foreign_writer_count,
                static_cast<unsigned long long>(io.frames_received),
                static_cast<unsigned long long>(io.frames_usable),
                static_cast<unsigned long long>(io.e2e_errors),
                static_cast<unsigned long long>(io.e2e_repeated),
                static_cast<unsigned long long>(io.e2e_stale),
                static_cast<unsigned long long>(io.e2e_wrong_sequence),
                static_cast<unsigned long long>(io.frames_sent),
                static_cast<unsigned long long>(io.send_failures),
                static_cast<unsigned long long>(io.command_frames_at_once),
                static_cast<unsigned long long>(io.command_frames_held),
                static_cast<unsigned long long>(stats.cycles),
                static_cast<unsigned long long>(stats.overruns), stats.cycle_max_s,
                static_cast<unsigned long long>(stats.wakes),
                static_cast<unsigned long long>(log.dropped()),
                static_cast<unsigned long long>(publisher ? publisher->dropped() : 0));
  std::cout << line;
  if (imu_watch) {
    std::cout << "teleop-slave: imu_watch frames=" << imu_watch->frames() << '\n';
  }
  if (emulator) {
    const vehicle::VehicleState& v = emulator->state();
    std::snprintf(line, sizeof line, "teleop-slave: vehicle x_m=%.3f y_m=%.3f yaw_rad=%.3f speed_mps=%.3f\n",
                  v.x_W_m, v.y_W_m, v.yaw_WV_rad, v.speed_mps);
    std::cout << line;
  }
  int status = 0;
  if (csv && csv->failed()) {
    std::cerr << "teleop-slave: error: " << csv->error() << ": " << csv->lost_rows()
              << " rows lost\n";
    status = kExitOutputFailed;
  }
  if (can_log) {
    std::cout << "teleop-slave: can log " << can_log->path().string()
              << " frames=" << can_log->written() << " dropped=" << can_log->dropped() << '\n';
    if (!can_log->ok()) {
      std::cerr << "teleop-slave: error: " << can_log->error() << ": " << can_log->lost()
                << " frames lost\n";
      status = kExitOutputFailed;
    }
  }
  if (summary) {
    try {
      summary->Write(log.summary().ToJson(log.dropped(), drops,
                                          {controller.io().counters(), bus_port.counters()}));
      summary->Close();
      std::cout << "teleop-slave: summary in " << summary->path().string() << '\n';
    } catch (const OutputError& error) {
      std::cerr << "teleop-slave: error: " << error.what() << '\n';
      status = kExitOutputFailed;
    }
  }
  std::cout.flush();
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"teleop-slave: the vehicle's side of teleop (200 Hz actuator loops on CAN, "
               "safety supervisor)"};
  app.set_version_flag("--version", teleop::VersionLine("teleop-slave"));
  Options options;
  app.add_option("--config", options.config,
                 "slave configuration file (default: deploy/config/slave.yaml of the source "
                 "tree, or the installed copy)");
  CLI::Option* can = app.add_option("--can", options.can_interface,
                                    "run on this SocketCAN interface (no name: the config's)")
                         ->expected(0, 1);
  CLI::Option* sim =
      app.add_flag("--sim", options.sim, "run the ECU emulator in-process (the default)");
  can->excludes(sim);
  app.add_option("--scenario", options.scenario,
                 "scenario file: the driver's timeline and, with --sim, the world (required "
                 "unless --can and --dds run a real vehicle)")
      ->check(CLI::ExistingFile);
  app.add_option("--vehicle-config", options.vehicle_config,
                 "vehicle configuration for --sim (default: vehicle.yaml beside slave.yaml)");
  app.add_option("--duration", options.duration_s,
                 "run time in s (default: the scenario's; without a scenario until SIGINT or "
                 "SIGTERM)")
      ->check(CLI::PositiveNumber);
  app.add_option("--log", options.log,
                 "CSV of every cycle's decoded CAN values and commands (a file that exists "
                 "is kept: the log gets a new, timestamped name)");
  app.add_option("--can-log", options.can_log,
                 "every CAN frame of the bus in candump's log format (canplayer replays it; "
                 "an existing file is kept, as with --log)");
  app.add_option("--summary", options.summary,
                 "JSON summary of the run at its end: distance, top speed, every stop and why, "
                 "operator -> vehicle latency, rejected commands, faults, final mode");
  app.add_option("--link-loss-at", options.link_loss_at_s,
                 "the scripted driver stops sending at this scenario time (s)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--fault", options.faults,
                 "with --sim: inject a fault (stop:ID, crc:ID, counter:ID, stall, "
                 "garbage:laser|ultrasonic|imu|wheels, each optionally @TIME_S)");
  app.add_option("--seed", options.seed, "seed of the emulated sensors' noise");
  app.add_option("--priority", options.priority,
                 "SCHED_FIFO priority of the loop (0: none); the DDS threads run 10 below it")
      ->check(CLI::Range(0, 99));
  app.add_flag("--dds", options.dds,
               "take the driver controls from the master over DDS (instead of the scenario's "
               "timeline) and publish vehicle state, ranges and health");
  teleop::dds::AddCliOptions(app, options.dds_options, "slave");
  app.add_option("--vehicle-id", options.vehicle_id, "this vehicle's key on the DDS topics")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  // Before any thread starts, so that every thread leaves SIGINT / SIGTERM to the main one.
  teleop::BlockTerminationSignals();
  if (can->count() > 0 && !options.can_interface) options.can_interface = std::string{};
  if (const std::string missing = MissingScenario(options); !missing.empty()) {
    return app.exit(CLI::RequiredError(missing, CLI::ExitCodes::RequiredError));
  }
  try {
    return Run(options);
  } catch (const teleop::SetupError& error) {
    return teleop::ReportSetupError("teleop-slave", error);
  } catch (const std::exception& error) {
    std::cerr << "teleop-slave: error: " << error.what() << '\n';
    return 1;
  }
}

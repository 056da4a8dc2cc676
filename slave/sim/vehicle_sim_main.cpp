// teleop-vehicle-sim: the simulated vehicle as its own process on a SocketCAN interface, the
// CAN peer of teleop-slave --can (tests in user-mode Linux run the two on vcan0). Steps the
// ECU emulator at 200 Hz on a PeriodicLoop and ends by itself after --duration. Exit status:
// 0 after a run, 2 for a bad setup, CLI11's for a bad command line.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "teleop/can/socket_can_port.hpp"
#include "teleop/core/default_paths.hpp"
#include "teleop/core/periodic_loop.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/slave/config_bounds.hpp"
#include "teleop/core/run_until.hpp"
#include "teleop/slave/sim/vehicle_emulator.hpp"
#include "teleop/vehicle/scenario.hpp"
#include "teleop/vehicle/vehicle_config.hpp"
#include "teleop/core/version.hpp"

namespace {

struct Options {
  std::string can_interface;
  std::string scenario;
  std::string vehicle_config;
  std::vector<std::string> faults;
  std::optional<double> duration_s;
  std::uint64_t seed = 1;
  double timeout_scale = 1.0;
  int priority = 80;
};

int Run(const Options& options) {
  using namespace teleop;
  const vehicle::Scenario scenario = vehicle::LoadScenario(options.scenario);
  slave::sim::EmulatorOptions emulator_options;
  emulator_options.vehicle = vehicle::LoadVehicleConfig(
      options.vehicle_config.empty() ? DefaultConfigPath("vehicle.yaml")
                                     : std::filesystem::path{options.vehicle_config});
  emulator_options.seed = options.seed;
  emulator_options.timeout_scale = options.timeout_scale;
  // Every option is checked before the bus is touched.
  const std::vector<slave::sim::InjectedFault> faults = slave::sim::ParseFaults(options.faults);
  can::SocketCanPort port(options.can_interface);
  slave::sim::VehicleEmulator emulator(emulator_options, scenario, port);
  for (const slave::sim::InjectedFault& fault : faults) emulator.AddFault(fault);
  const double duration_s = options.duration_s.value_or(scenario.duration_s);
  PeriodicLoop loop(std::chrono::milliseconds{5}, [&](double now_s) { emulator.Step(now_s); },
                    options.priority, options.priority > 0);
  std::cout << "teleop-vehicle-sim: on " << port.name() << ", scenario " << scenario.name << ", "
            << duration_s << " s" << std::endl;
  const LoopSetup setup = loop.Start();
  if (!setup.warning.empty()) std::cerr << "teleop-vehicle-sim: warning: " << setup.warning << '\n';
  if (teleop::WaitForEndOfRun(duration_s)) {
    std::cout << "teleop-vehicle-sim: stopped by a signal" << std::endl;
  }
  loop.Stop();

  const vehicle::VehicleState& v = emulator.state();
  const slave::sim::EmulatorCounters& c = emulator.counters();
  const LoopStatistics stats = loop.Statistics();
  char line[600];
  std::snprintf(line, sizeof line,
                "teleop-vehicle-sim: end t=%.3f s x_m=%.3f y_m=%.3f yaw_rad=%.3f speed_mps=%.3f "
                "cable_m=%.4f\nteleop-vehicle-sim: frames_sent=%llu send_failures=%llu "
                "commands_usable=%llu command_errors=%llu e2e_fault=%d%d%d\n"
                "teleop-vehicle-sim: loop cycles=%llu overruns=%llu cycle_max_s=%.6f "
                "start_lateness_max_s=%.6f\n",
                emulator.scenario_time_s(), v.x_W_m, v.y_W_m, v.yaw_WV_rad, v.speed_mps,
                v.brake_cable_position_m, static_cast<unsigned long long>(c.frames_sent),
                static_cast<unsigned long long>(c.send_failures),
                static_cast<unsigned long long>(c.commands_usable),
                static_cast<unsigned long long>(c.command_errors),
                emulator.command_state(0).e2e_fault ? 1 : 0,
                emulator.command_state(1).e2e_fault ? 1 : 0,
                emulator.command_state(2).e2e_fault ? 1 : 0,
                static_cast<unsigned long long>(stats.cycles),
                static_cast<unsigned long long>(stats.overruns), stats.cycle_max_s,
                stats.start_lateness_max_s);
  std::cout << line << std::flush;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"teleop-vehicle-sim: the simulated vehicle's ECUs on a SocketCAN interface"};
  app.set_version_flag("--version", teleop::VersionLine("teleop-vehicle-sim"));
  Options options;
  app.add_option("--can", options.can_interface, "SocketCAN interface (e.g. vcan0)")->required();
  app.add_option("--scenario", options.scenario, "scenario file (world, start, faults)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--vehicle-config", options.vehicle_config,
                 "vehicle configuration (default: deploy/config/vehicle.yaml or the installed copy)");
  app.add_option("--fault", options.faults,
                 "inject a fault: stop:ID, crc:ID, counter:ID, stall, "
                 "garbage:laser|ultrasonic|imu|wheels, each optionally @TIME_S");
  app.add_option("--duration", options.duration_s, "run time in s (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", options.seed, "seed of the sensors' noise");
  app.add_option("--timeout-scale", options.timeout_scale,
                 "command timeouts x this (as the slave's can.timeout_scale)")
      ->check(CLI::Range(1.0, teleop::slave::bounds::kMaxCanTimeoutScale));
  app.add_option("--priority", options.priority, "SCHED_FIFO priority of the loop (0: none)")
      ->check(CLI::Range(0, 99));
  CLI11_PARSE(app, argc, argv);
  // Before any thread starts, so that every thread leaves SIGINT / SIGTERM to the main one.
  teleop::BlockTerminationSignals();
  try {
    return Run(options);
  } catch (const teleop::SetupError& error) {
    return teleop::ReportSetupError("teleop-vehicle-sim", error);
  } catch (const std::exception& error) {
    std::cerr << "teleop-vehicle-sim: error: " << error.what() << '\n';
    return 1;
  }
}

// teleop-drive-emulator: six emulated CiA 402 servo drives around the simulated platform's
// physics, and the analogue input module that reads its potentiometers, as their own process
// on SocketCAN: the CAN peer of `teleop-master run` with `drives: canopen` (tests in user-mode
// Linux run the two on vcan0). Node ids, interfaces and the ADC module come from the same
// hardware.yaml as the master's; the platform from platform.yaml. Faults can be injected, each
// at a time after the six drives are first in operation enabled. Exit status: 0 after a run
// (its --duration, or SIGINT / SIGTERM), 2 for a bad setup, CLI11's for a bad command line.

#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "teleop/can/in_process_can_bus.hpp"
#include "teleop/can/socket_can_port.hpp"
#include "teleop/canopen/cia402.hpp"
#include "teleop/canopen/cob_id.hpp"
#include "teleop/core/default_paths.hpp"
#include "teleop/core/realtime_priority.hpp"
#include "teleop/core/run_until.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/master/hw/can_adc_potentiometers.hpp"
#include "teleop/master/hw/canopen_platform_emulator.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_hardware.hpp"
#include "teleop/master/platform_setup.hpp"
#include "teleop/core/version.hpp"

namespace {

using namespace teleop;

enum class FaultKind : std::uint8_t { kDriveFault, kFollowingError, kHeartbeat, kSdoAbort, kLimit };

struct Fault {
  FaultKind kind = FaultKind::kDriveFault;
  std::size_t leg = 0;           // 0..5
  std::uint16_t error_code = 0x2310;
  canopen::ObjectAddress object{};
  std::uint32_t inputs = 0;      // limit switch bits
  double at_s = 0.0;             // after the six drives are first enabled
  bool done = false;
};

unsigned long ParseNumber(const std::string& text, const std::string& spec, int base) {
  std::string digits = text;
  if (base == 16 && digits.rfind("0x", 0) == 0) {
    digits = digits.substr(2);
  }
  unsigned long value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value, base);
  if (digits.empty() || error != std::errc{} || end != digits.data() + digits.size()) {
    throw teleop::SetupError("--fault " + spec + ": '" + text + "' is not a number");
  }
  return value;
}

// KIND:LEG[:ARG...][@TIME_S]
Fault ParseFault(const std::string& spec) {
  std::string body = spec;
  Fault fault;
  if (const auto at = spec.find('@'); at != std::string::npos) {
    body = spec.substr(0, at);
    const std::string time = spec.substr(at + 1);
    const char* const last = time.data() + time.size();
    const auto [end, error] = std::from_chars(time.data(), last, fault.at_s);
    if (time.empty() || error != std::errc{} || end != last || !(fault.at_s >= 0.0) ||
        fault.at_s > 3600.0) {
      throw teleop::SetupError("--fault " + spec + ": the time after @ must be 0..3600 s");
    }
  }
  std::vector<std::string> parts;
  for (std::size_t begin = 0;;) {
    const auto colon = body.find(':', begin);
    parts.push_back(body.substr(begin, colon - begin));
    if (colon == std::string::npos) break;
    begin = colon + 1;
  }
  if (parts.size() < 2) {
    throw teleop::SetupError("--fault " + spec + ": KIND:LEG[:ARG][@TIME_S] expected");
  }
  const unsigned long leg = ParseNumber(parts[1], spec, 10);
  if (leg < 1 || leg > kLegCount) {
    throw teleop::SetupError("--fault " + spec + ": the leg is 1..6");
  }
  fault.leg = leg - 1;
  const std::string& kind = parts[0];
  const auto expect_args = [&](std::size_t min, std::size_t max) {
    if (parts.size() < 2 + min || parts.size() > 2 + max) {
      throw teleop::SetupError("--fault " + spec + ": wrong number of arguments for " + kind);
    }
  };
  if (kind == "drive-fault") {
    expect_args(0, 1);
    fault.kind = FaultKind::kDriveFault;
    if (parts.size() == 3) {
      const unsigned long code = ParseNumber(parts[2], spec, 16);
      if (code == 0 || code > 0xFFFF) {
        throw teleop::SetupError("--fault " + spec + ": the error code is 0x0001..0xFFFF");
      }
      fault.error_code = static_cast<std::uint16_t>(code);
    }
  } else if (kind == "following-error") {
    expect_args(0, 0);
    fault.kind = FaultKind::kFollowingError;
  } else if (kind == "heartbeat") {
    expect_args(0, 0);
    fault.kind = FaultKind::kHeartbeat;
  } else if (kind == "sdo-abort") {
    expect_args(1, 2);
    fault.kind = FaultKind::kSdoAbort;
    const unsigned long index = ParseNumber(parts[2], spec, 16);
    const unsigned long sub = parts.size() == 4 ? ParseNumber(parts[3], spec, 16) : 0;
    if (index > 0xFFFF || sub > 0xFF) {
      throw teleop::SetupError("--fault " + spec + ": index 0..0xFFFF, sub-index 0..0xFF");
    }
    fault.object = {static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub)};
  } else if (kind == "limit-switch") {
    expect_args(1, 1);
    fault.kind = FaultKind::kLimit;
    if (parts[2] == "min") {
      fault.inputs = 1U << 0;
    } else if (parts[2] == "max") {
      fault.inputs = 1U << 1;
    } else {
      throw teleop::SetupError("--fault " + spec + ": the limit switch is min or max");
    }
  } else {
    throw teleop::SetupError("--fault " + spec +
                             ": unknown kind (drive-fault, following-error, heartbeat, "
                             "sdo-abort, limit-switch)");
  }
  return fault;
}

std::chrono::nanoseconds MonotonicNow() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return std::chrono::seconds{now.tv_sec} + std::chrono::nanoseconds{now.tv_nsec};
}

// Receive filters of one drive's socket: what a CiA 402 slave listens to.
std::vector<can::CanFilter> DriveFilters(canopen::NodeId node) {
  std::vector<can::CanFilter> filters = {can::CanFilter::Standard(0x000),
                                         can::CanFilter::Standard(canopen::kSyncCobId),
                                         can::CanFilter::Standard(0x600 + node)};
  for (int pdo = 1; pdo <= 4; ++pdo) {
    filters.push_back(can::CanFilter::Standard(canopen::RpdoCobId(pdo, node)));
  }
  return filters;
}

struct Options {
  std::string config;
  std::string hardware;
  std::vector<std::string> faults;
  double duration_s = 0.0;
  bool ideal_sensors = false;
  int priority = 80;
};

int Run(const Options& options) {
  const master::PlatformConfig config = master::LoadPlatformConfig(
      options.config.empty() ? DefaultConfigPath("platform.yaml") : std::filesystem::path{options.config});
  const master::PlatformHardwareConfig hardware = master::LoadPlatformHardwareConfig(
      options.hardware.empty() ? DefaultConfigPath("hardware.yaml")
                               : std::filesystem::path{options.hardware});
  std::vector<Fault> faults;
  for (const std::string& spec : options.faults) {
    faults.push_back(ParseFault(spec));
  }

  // The platform rests 50 mm below home with its drives off, as `run` expects it.
  kinematics::PoseVector rest = config.home;
  rest[2] -= 0.05;
  master::hw::SimulatedPlatform platform(
      master::MakeSimulatedPlatformConfig(config, rest, options.ideal_sensors));

  // One SocketCAN socket per interface, bridged to an in-process bus per interface on which
  // each emulated node has its own port with a CANopen slave's receive filters. One socket
  // rather than seven keeps the system calls per SYNC few, which a user-mode Linux guest
  // (where each one is slow) needs to keep up.
  struct Bus {
    std::unique_ptr<can::SocketCanPort> socket;
    std::shared_ptr<can::InProcessCanBus> bus;
    std::unique_ptr<can::InProcessCanPort> bridge;
  };
  std::vector<Bus> buses;
  for (const std::string& name : hardware.can_interfaces) {
    Bus bus;
    bus.socket = std::make_unique<can::SocketCanPort>(name);
    bus.bus = can::InProcessCanBus::Create();
    bus.bridge = std::make_unique<can::InProcessCanPort>(bus.bus->Attach("bridge " + name, 4096));
    buses.push_back(std::move(bus));
  }
  std::vector<std::unique_ptr<can::InProcessCanPort>> node_ports;
  std::array<can::CanPort*, kLegCount> drive_ports{};
  master::hw::CanopenPlatformEmulatorConfig emulator_config;
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    const auto& drive = hardware.canopen.drives[leg];
    emulator_config.node_ids[leg] = drive.node_id;
    node_ports.push_back(std::make_unique<can::InProcessCanPort>(
        buses[drive.bus].bus->Attach("drive " + std::to_string(leg + 1), 1024)));
    const std::vector<can::CanFilter> filters = DriveFilters(drive.node_id);
    if (node_ports.back()->SetReceiveFilters(filters) != can::CanStatus::kOk) {
      throw teleop::SetupError("cannot set the receive filters of drive " + std::to_string(leg + 1));
    }
    drive_ports[leg] = node_ports.back().get();
  }
  emulator_config.encoder_resolution_m = config.encoder.LegResolution_m(config.drive);
  emulator_config.rated_thrust_n = config.drive.RatedThrust_n();
  master::hw::CanopenPlatformEmulator emulator(platform, emulator_config, drive_ports);

  master::hw::CanAdcConfig adc = hardware.adc;
  adc.adc_bits = config.potentiometer_sensing.adc_bits;
  adc.min_length_m = config.potentiometers.min_length_m;
  adc.max_length_m = config.potentiometers.max_length_m;
  can::InProcessCanPort adc_port = buses[hardware.adc_bus].bus->Attach("adc", 1024);
  const std::array<can::CanFilter, 1> sync_only = {can::CanFilter::Standard(canopen::kSyncCobId)};
  if (adc_port.SetReceiveFilters(sync_only) != can::CanStatus::kOk) {
    throw teleop::SetupError("cannot set the receive filters of the ADC module");
  }
  canopen::CanPortSink adc_sink(adc_port);

  emulator.PowerOn(MonotonicNow());
  for (const Fault& fault : faults) {
    if (fault.kind == FaultKind::kSdoAbort) {
      // The master's configuration write of this object is refused.
      emulator.drive(fault.leg).FailSdoWrite(fault.object, canopen::sdo_abort::kCannotStore);
    }
  }
  if (const std::string refusal = SetFifoPriority(pthread_self(), options.priority);
      !refusal.empty()) {
    std::cerr << "teleop-drive-emulator: warning: SCHED_FIFO " << options.priority
              << " refused (" << refusal << "); running at normal priority\n";
  }

  // SIGINT / SIGTERM (blocked in every thread) end the run through this flag.
  const TerminationSignalWatch signals;
  const std::atomic<bool>& stop = signals.stop_requested();

  std::cout << "teleop-drive-emulator: on";
  for (const std::string& name : hardware.can_interfaces) std::cout << ' ' << name;
  std::cout << ", drives at nodes";
  for (const auto& drive : hardware.canopen.drives) std::cout << ' ' << static_cast<int>(drive.node_id);
  std::cout << ", potentiometer ADC at node " << static_cast<int>(adc.node_id) << ", "
            << faults.size() << " faults to inject" << std::endl;

  // The loop, driven by the bus: wait for frames (at most 5 ms, so that heartbeats go out on
  // time) and pass them to the nodes. The physics runs on the bus's time: at each SYNC it
  // first advances by one communication cycle period (0x1006 as the master wrote it) under
  // the commands the drives took at the previous SYNC, then the drives take the new RPDOs and
  // answer with the actual values at this SYNC, and the ADC module with the potentiometers.
  // A loaded host then stretches the run instead of changing the plant's time step.
  std::optional<std::chrono::nanoseconds> enabled_at;
  const std::chrono::nanoseconds start = MonotonicNow();
  const auto end = start + std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::duration<double>(options.duration_s));
  const double configured_period_s =
      std::chrono::duration<double>(hardware.canopen.sync_period).count();
  std::uint64_t syncs = 0;
  std::uint64_t frames_in = 0;
  std::uint64_t frames_out = 0;
  std::uint64_t send_failures = 0;
  master::hw::PotentiometerReading reading;
  while (!stop.load() && (options.duration_s <= 0.0 || MonotonicNow() < end)) {
    for (std::size_t b = 0; b < buses.size(); ++b) {
      can::CanFrame frame;
      // Only the first bus waits; with two, the second is polled right after.
      auto timeout = b == 0 ? std::chrono::nanoseconds{std::chrono::milliseconds{5}}
                            : std::chrono::nanoseconds::zero();
      while (buses[b].socket->Receive(frame, timeout) == can::CanStatus::kOk) {
        timeout = std::chrono::nanoseconds::zero();
        ++frames_in;
        if (frame.id == canopen::kSyncCobId && !frame.extended && b == 0) {
          emulator.Receive(MonotonicNow());  // the RPDOs before this SYNC wait for it
          const std::uint32_t period_us =
              emulator.drive(0).Value({canopen::cia301_object::kCommunicationCyclePeriod, 0})
                  .value_or(0);
          emulator.Advance(period_us > 0 ? period_us * 1e-6 : configured_period_s);
        }
        (void)buses[b].bridge->Send(frame);
      }
    }
    const std::chrono::nanoseconds now = MonotonicNow();
    emulator.Receive(now);
    can::CanFrame frame;
    while (adc_port.Receive(frame, std::chrono::nanoseconds::zero()) == can::CanStatus::kOk) {
      platform.Read(reading);
      master::hw::SendAdcPdos(adc, master::hw::ToAdcCounts(adc, reading), adc_sink);
      ++syncs;
    }
    for (Bus& bus : buses) {
      while (bus.bridge->Receive(frame, std::chrono::nanoseconds::zero()) == can::CanStatus::kOk) {
        if (bus.socket->Send(frame) == can::CanStatus::kOk) {
          ++frames_out;
        } else {
          ++send_failures;
        }
      }
    }

    bool all_enabled = true;
    for (std::size_t leg = 0; leg < kLegCount; ++leg) {
      all_enabled = all_enabled &&
                    emulator.drive(leg).power_state() == canopen::PowerState::kOperationEnabled;
    }
    if (all_enabled && !enabled_at) {
      enabled_at = now;
    }
    if (!enabled_at) {
      continue;
    }
    const double since_enabled_s = std::chrono::duration<double>(now - *enabled_at).count();
    for (Fault& fault : faults) {
      if (fault.done || fault.kind == FaultKind::kSdoAbort || since_enabled_s < fault.at_s) {
        continue;
      }
      fault.done = true;
      canopen::Cia402DriveEmulator& drive = emulator.drive(fault.leg);
      switch (fault.kind) {
        case FaultKind::kDriveFault: drive.InjectFault(fault.error_code, emulator.sink(fault.leg)); break;
        case FaultKind::kFollowingError: drive.InjectFollowingError(emulator.sink(fault.leg)); break;
        case FaultKind::kHeartbeat: drive.SilenceHeartbeat(true); break;
        case FaultKind::kLimit: emulator.ForceDigitalInputs(fault.leg, fault.inputs); break;
        case FaultKind::kSdoAbort: break;
      }
      std::cout << "teleop-drive-emulator: injected " << options.faults[static_cast<std::size_t>(&fault - faults.data())]
                << " at " << since_enabled_s << " s after the drives were enabled" << std::endl;
    }
  }
  const bool signalled = stop.load();

  const kinematics::PoseVector& pose = platform.true_pose();
  char line[400];
  std::snprintf(line, sizeof line,
                "teleop-drive-emulator: end%s: true pose x_m=%.5f y_m=%.5f z_m=%.5f, %llu SYNCs "
                "answered, frames in=%llu out=%llu send_failures=%llu\n",
                signalled ? " (signal)" : "", pose[0], pose[1], pose[2],
                static_cast<unsigned long long>(syncs), static_cast<unsigned long long>(frames_in),
                static_cast<unsigned long long>(frames_out),
                static_cast<unsigned long long>(send_failures));
  std::cout << line;
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    std::cout << "teleop-drive-emulator: drive " << leg + 1 << " (node "
              << static_cast<int>(emulator.drive(leg).node_id()) << "): "
              << canopen::ToString(emulator.drive(leg).power_state()) << '\n';
  }
  std::cout << std::flush;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"teleop-drive-emulator: six emulated CiA 402 servo drives around the simulated "
               "Stewart platform, and the ADC module of its potentiometers, on SocketCAN"};
  app.set_version_flag("--version", teleop::VersionLine("teleop-drive-emulator"));
  Options options;
  app.add_option("--config", options.config,
                 "platform configuration (default: deploy/config/platform.yaml or the installed copy)");
  app.add_option("--hardware", options.hardware,
                 "hardware configuration: interfaces and node ids (default: hardware.yaml beside "
                 "platform.yaml's default)");
  app.add_option("--fault", options.faults,
                 "inject, LEG 1..6, each optionally @TIME_S after the six drives are first "
                 "enabled: drive-fault:LEG[:CODE] (EMCY CODE, hex, default 2310), "
                 "following-error:LEG (EMCY 8611), heartbeat:LEG (the heartbeat stops), "
                 "sdo-abort:LEG:INDEX[:SUB] (hex; the master's write of it is refused, abort "
                 "0x08000020), limit-switch:LEG:min|max");
  app.add_option("--duration", options.duration_s, "run time in s (0: until SIGINT or SIGTERM)")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  app.add_flag("--ideal-sensors", options.ideal_sensors,
               "potentiometers without noise, hysteresis, dead band or quantisation");
  app.add_option("--priority", options.priority, "SCHED_FIFO priority of the loop (0: none)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.footer("Exit status: 0 after a run, 2 bad setup (configuration, CAN interface, a fault "
             "option), 100 and up a bad command line.");
  CLI11_PARSE(app, argc, argv);
  // Before any thread starts, so that every thread leaves SIGINT / SIGTERM to the watch.
  BlockTerminationSignals();
  try {
    return Run(options);
  } catch (const teleop::SetupError& error) {
    return teleop::ReportSetupError("teleop-drive-emulator", error);
  } catch (const std::exception& error) {
    std::cerr << "teleop-drive-emulator: error: " << error.what() << '\n';
    return 1;
  }
}

#include "teleop/master/drive_command.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <expected>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <thread>

#include "teleop/master/control_channel.hpp"
#include "teleop/master/dds_link.hpp"
#include "teleop/master/drive_loop.hpp"
#include "teleop/master/drive_record.hpp"
#include "drive_summary.hpp"
#include "teleop/master/drive_supervisor.hpp"
#include "teleop/master/estop_publisher.hpp"
#include "teleop/master/operator_publisher.hpp"
#include "platform_word.hpp"
#include "teleop/core/latest_value.hpp"
#include "teleop/core/periodic_loop.hpp"
#include "teleop/core/run_until.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/master/hw/operator_input.hpp"
#include "teleop/master/hw/scripted_driver.hpp"
#include "teleop/master/platform_rig.hpp"
#include "teleop/messages/vehicle_state.hpp"
#include "teleop/vehicle/scenario.hpp"

namespace teleop::master {

namespace {

using Clock = std::chrono::steady_clock;

// Loop statistics scan two histograms of 20000 bins: read them at this rate, not every tick.
constexpr int kStatisticsEveryTicks = 25;

double MonotonicNowS() noexcept {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

std::string Hex(std::uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%x", value);
  return text;
}

// "vehicle 1: mode stopping, stop cause link_loss at 12.34 s, 3.21 m/s, latched faults 0x0"
std::string DescribeChange(std::uint32_t vehicle_id, const VehicleModeChange& change) {
  char text[256];
  std::snprintf(text, sizeof text,
                "vehicle %u: mode %s%s%s, stop cause %s at %.2f s, %.2f m/s, latched faults %s",
                vehicle_id, change.from_mode ? messages::ToString(*change.from_mode) : "",
                change.from_mode ? " -> " : "", messages::ToString(change.mode),
                messages::ToString(change.cause), change.t_s, change.speed_mps,
                Hex(change.latched_faults).c_str());
  std::string line = text;
  if (change.stop) {
    line += std::string{"; a stop ("} + ToString(change.stop->owner) +
            (change.stop->after_operator ? ", after the operator's end)" : ")");
  }
  return line;
}

void CheckOptions(const DriveOptions& options) {
  if (!options.driver_scenario.empty() && !options.operator_config.empty()) {
    throw SetupError(
        "--driver-scenario and --operator-input both name the operator: give one");
  }
  if (!(options.duration_s >= 0.0) || options.duration_s > 86400.0) {
    throw SetupError("--duration must be in [0, 86400] s (0: until stopped)");
  }
  if (!(options.vehicle_state_timeout_s > 0.0) || options.vehicle_state_timeout_s > 10.0) {
    throw SetupError("the vehicle-state timeout must be in (0, 10] s");
  }
  if (!(options.platform_state_rate_hz >= 10.0) || options.platform_state_rate_hz > 200.0) {
    throw SetupError("the platform-state rate must be in [10, 200] Hz");
  }
  if (options.fifo_priority < 0 || options.fifo_priority > 99) {
    throw SetupError("the SCHED_FIFO priority must be in [0, 99]");
  }
  if (!(options.park_after_vehicle_loss_s >= 0.1) || options.park_after_vehicle_loss_s > 600.0) {
    throw SetupError("--park-after-vehicle-loss must be in [0.1, 600] s");
  }
  if (options.ideal_sensors &&
      options.hardware.potentiometers != PotentiometersKind::kSimulated) {
    throw SetupError(
        "--ideal-sensors is a setting of the simulated potentiometers; hardware.yaml chooses "
        "real ones");
  }
}

}  // namespace

namespace {

// The operator from the options: the scripted driver of a scenario, the evdev wheel and
// pedals, or none.
void MakeOperator(std::optional<OperatorPublisher>& driver, dds::Participant& participant,
                  const DriveOptions& options, SharedOperatorStop& operator_stop,
                  std::ostream& log) {
  const int priority = FeederPriority(options.fifo_priority);
  if (!options.driver_scenario.empty()) {
    driver.emplace(participant,
                   std::make_unique<hw::ScriptedDriver>(
                       vehicle::LoadScenario(options.driver_scenario).timeline,
                       hw::ScriptInterpolation::kStep),
                   options.vehicle_id, priority, operator_stop);
  } else if (!options.operator_config.empty()) {
    // The devices are opened now; one that is missing is "lost" until it appears.
    auto input = std::make_unique<hw::EvdevOperatorInput>(
        hw::LoadOperatorInputConfig(options.operator_config), MonotonicNowS());
    log << "teleop-master drive: operator input: " << input->Describe() << std::endl;
    driver.emplace(participant, std::move(input), options.vehicle_id, priority, operator_stop);
  }
}

// The terminal's way in: `teleop-master home|engage|park|status`,
// `teleop-master estop engage|release|status`, `teleop-master reset`.
void OpenControlChannel(std::optional<ControlServer>& control, const DriveOptions& options,
                        SharedOperatorStop& operator_stop, PlatformWord& word,
                        bool has_operator, std::ostream& log) {
  const std::filesystem::path control_path =
      options.control_socket.value_or(DefaultControlSocketPath());
  if (control_path == "none") return;
  try {
    control.emplace(control_path, [&operator_stop, &word, has_operator](
                                      ControlCommand command)
                                      -> std::expected<std::string, std::string> {
      const double now_s = MonotonicNowS();
      switch (command) {
        case ControlCommand::kHome:
        case ControlCommand::kEngage:
        case ControlCommand::kPark:
        case ControlCommand::kStatus: return word.Run(command, now_s);
        case ControlCommand::kReset: {
          // The platform's latched faults and the vehicle's latched stop, each if there.
          const std::optional<std::string> platform = word.Reset();
          auto vehicle = operator_stop.Run(command, now_s, has_operator);
          if (!platform) return vehicle;
          if (vehicle) return *platform + "; " + *vehicle;
          return has_operator ? *platform + "; the vehicle's reset refused: " + vehicle.error()
                              : *platform;
        }
        case ControlCommand::kEstopEngage:
        case ControlCommand::kEstopRelease:
        case ControlCommand::kEstopStatus: break;
      }
      return operator_stop.Run(command, now_s, has_operator);
    });
    log << "teleop-master drive: control socket " << control_path.string() << std::endl;
  } catch (const SetupError& error) {
    if (options.control_socket) throw;  // asked for by name: bad setup
    log << "teleop-master drive: warning: no control socket (" << error.what()
        << "); give --control-socket PATH" << std::endl;
  }
}

// The supervisor's log lines for what a tick decided.
void LogEnd(std::ostream& log, const DriveOptions& options, DriveEndReason end,
            const LoopSnapshot& snapshot) {
  if (end == DriveEndReason::kVehicleLost) {
    log << "teleop-master drive: vehicle lost: no fresh state from vehicle " << options.vehicle_id
        << " for " << snapshot.vehicle_stale_s << " s (--park-after-vehicle-loss "
        << options.park_after_vehicle_loss_s << "): stopping the operator and parking"
        << std::endl;
  } else if (end == DriveEndReason::kSignal) {
    log << "teleop-master drive: stop requested: the platform is "
        << PlatformModeName(snapshot.mode)
        << (snapshot.mode == PlatformMode::kEngaged || snapshot.mode == PlatformMode::kParking
                ? "; parking to home under the parking limits before exiting"
                : "; nothing moves, exiting")
        << std::endl;
  }
}

void LogGap(std::ostream& log, const DriveOptions& options, const VehicleStateGap& gap) {
  char text[200];
  if (gap.open) {
    std::snprintf(text, sizeof text,
                  "vehicle %u: vehicle state missing: none fresh for %.3f s (--stale-after "
                  "%.3f s): the cue washes out",
                  options.vehicle_id, gap.duration_s, options.vehicle_state_timeout_s);
  } else {
    std::snprintf(text, sizeof text, "vehicle %u: vehicle state back after %.3f s",
                  options.vehicle_id, gap.duration_s);
  }
  log << "teleop-master drive: " << text << std::endl;
}

}  // namespace

DriveSummary RunDrive(const PlatformConfig& base_config, const DriveOptions& options,
                      const std::atomic<bool>& stop, std::ostream& log) {
  CheckOptions(options);
  const PlatformConfig config = ConfigForHardware(base_config, options.hardware);
  const double period_s = config.controller.period_s;

  // The run folder is checked before anything else: an unwritable folder fails now, not after
  // a drive whose record is lost (a missing gnuplot only skips the plots).
  std::optional<DriveRecord> record;
  if (!options.out_dir.empty()) {
    record.emplace(FreshRunFolder(options.out_dir, log), options.gnuplot, config, log);
  }

  // DDS first: a missing profiles file or an unknown profile fails before anything moves.
  dds::Participant participant{MasterParticipantOptions(options)};
  const auto drive_start = Clock::now();
  if (record) record->SetDriveStart(drive_start);

  // The master's emergency stop, station "master" on the topic: released until the operator
  // engages it; written on change and every 0.5 s by its own thread.
  EstopPublisher estop_publisher{participant, options.vehicle_id, "master", false, "released"};
  SharedOperatorStop operator_stop{estop_publisher};
  // Set when the drive ends its operator's stream: the slave then rightly stops for the
  // silence, which is no stop of the drive's.
  std::atomic<bool> operator_ended{false};

  LatestValue<VehicleSample> vehicle_in;
  LatestValue<LoopSnapshot> snapshots;
  VehicleStateLink vehicle{participant,    options.vehicle_id, vehicle_in,
                           operator_stop,  operator_ended,     drive_start};
  PlatformStateLink platform_link{participant, options.platform_id, period_s};

  std::optional<OperatorPublisher> driver;
  MakeOperator(driver, participant, options, operator_stop, log);
  std::optional<hw::InputFault> last_input_fault;

  // The platform's hardware: opened and, on CANopen, brought to operational before the loop
  // starts (bad setup throws here, before anything moves). It powers up resting 50 mm below
  // home (legs shortened), as the simulated platform sits when off.
  kinematics::PoseVector rest_pose = config.home;
  rest_pose[2] -= 0.05;
  PlatformRig rig{config, options.hardware, rest_pose, options.ideal_sensors};
  rig.Start(log);
  auto drive_loop = std::make_unique<DriveLoop>(config, options, rig.drives(),
                                                rig.potentiometers(), rig.enable_grace_cycles(),
                                                vehicle_in, snapshots);
  PlatformWord word{drive_loop->controller()};

  std::optional<ControlServer> control;
  OpenControlChannel(control, options, operator_stop, word, driver.has_value(), log);
  VehicleStateGapWatch gap_watch{options.vehicle_state_timeout_s};
  const auto log_changes = [&] {
    for (const VehicleModeChange& change : vehicle.TakeChanges()) {
      log << "teleop-master drive: " << DescribeChange(options.vehicle_id, change) << std::endl;
    }
  };

  // The rig ends each cycle: the simulated plant steps by one period on the loop's time base
  // whatever its jitter, or the CANopen drives get their RPDOs and the SYNC.
  PeriodicLoop loop{std::chrono::nanoseconds{std::llround(period_s * 1e9)},
                    [&drive_loop, &rig](double now_s) {
                      drive_loop->Cycle(now_s);
                      rig.FinishCycle();
                    },
                    options.fifo_priority, options.lock_memory};

  DriveSummary summary;
  if (options.engage_at_start) {
    word.EngageAtStart(MonotonicNowS());
    log << "teleop-master drive: --engage: homing, then engaging" << std::endl;
  } else {
    log << "teleop-master drive: parked until the operator's word (teleop-master home|engage)"
        << std::endl;
  }
  const LoopSetup setup = loop.Start();
  summary.realtime_priority = setup.realtime_priority;
  summary.memory_locked = setup.memory_locked;
  summary.setup_warning = setup.warning;
  if (!setup.warning.empty()) {
    log << "teleop-master drive: warning: " << setup.warning << std::endl;
  }

  // The supervisor: fixed ticks on the monotonic clock; DriveSupervisor decides, this thread
  // publishes, logs and carries out what it decided.
  DriveSupervisor supervisor{options};
  const auto start = Clock::now();
  const auto tick = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / options.platform_state_rate_hz));
  auto next_tick = start;
  LoopSnapshot snapshot;
  LoopStatistics statistics;
  PlatformMode last_mode = PlatformMode::kOff;
  std::uint32_t last_faults = kFaultNone;
  std::uint64_t last_vehicle_samples = 0;
  int tick_count = 0;

  const auto publish = [&](const LoopSnapshot& s) {
    if (platform_link.Publish(s, statistics, driver && driver->fault())) {
      ++summary.platform_states_published;
    }
    if (s.mode != last_mode || s.faults != last_faults) {
      log << "teleop-master drive: " << PlatformModeName(s.mode)
          << ", faults: " << FaultList(s.faults)
          << std::endl;  // flushed: whoever watches the log sees the mode change now
      last_mode = s.mode;
      last_faults = s.faults;
    }
  };

  while (!supervisor.done()) {
    next_tick += tick;
    std::this_thread::sleep_until(next_tick);
    if (tick_count++ % kStatisticsEveryTicks == 0) {
      statistics = loop.Statistics();
    }
    if (!snapshots.Read(snapshot)) {
      continue;  // the loop has not run a cycle yet
    }
    publish(snapshot);
    if (record) {
      record->Append(snapshot, driver ? driver->LastPublished() : std::nullopt);
    }
    // The operator's input lost or back (a wheel unplugged and replugged): said once each way.
    if (driver && driver->published() > 0 && driver->fault() != last_input_fault) {
      last_input_fault = driver->fault();
      log << "teleop-master drive: operator input "
          << (last_input_fault ? std::string{"lost ("} +
                                     std::string{hw::ToString(*last_input_fault)} +
                                     "): publishing the safe stop"
                               : std::string{"valid"})
          << std::endl;
    }
    log_changes();
    const double tick_t_s = std::chrono::duration<double>(Clock::now() - drive_start).count();
    if (const std::optional<VehicleStateGap> gap =
            gap_watch.Tick(tick_t_s, snapshot.vehicle_samples > 0, snapshot.vehicle_stale_s)) {
      LogGap(log, options, *gap);
    }
    if (last_vehicle_samples == 0 && snapshot.vehicle_samples > 0) {
      log << "teleop-master drive: vehicle " << options.vehicle_id << ": first vehicle state"
          << std::endl;
    }
    last_vehicle_samples = snapshot.vehicle_samples;

    word.Observe(snapshot, supervisor.ending(), MonotonicNowS());
    const SupervisorActions actions =
        supervisor.Tick({.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count(),
                         .stop_requested = stop.load(),
                         .cycle = snapshot.cycle,
                         .mode = snapshot.mode,
                         .faults = snapshot.faults,
                         .vehicle_samples = snapshot.vehicle_samples,
                         .vehicle_stale_s = snapshot.vehicle_stale_s,
                         .cue_engagement = snapshot.cue_engagement,
                         .pending_word_s = word.PendingSeconds()});
    if (actions.start_operator && driver) {
      if (const std::string warning = driver->Start(); !warning.empty()) {
        log << "teleop-master drive: warning: " << warning << std::endl;
      }
    }
    if (actions.end) LogEnd(log, options, *actions.end, snapshot);
    if (actions.park) {
      operator_ended.store(true);
      if (driver) {
        driver->Stop();  // the operator leaves: the vehicle sees its controls end
      }
      drive_loop->controller().RequestPark();
    }
    if (actions.done) {
      char text[200];
      std::snprintf(text, sizeof text, "%s after %.2f s of parking (mode %s, faults: %s)",
                    actions.at_rest ? "at rest" : "parking did not finish", actions.parking_s,
                    PlatformModeName(snapshot.mode), FaultList(snapshot.faults).c_str());
      log << "teleop-master drive: " << text << std::endl;
    }
  }
  loop.Stop();

  snapshots.Read(snapshot);
  statistics = loop.Statistics();
  publish(snapshot);
  if (record) {
    record->Append(snapshot, driver ? driver->LastPublished() : std::nullopt);
  }
  summary.homed = supervisor.homed();
  summary.engaged = supervisor.engaged();
  summary.end_reason = supervisor.end_reason();
  summary.stopped_by_request = summary.end_reason == DriveEndReason::kSignal;
  summary.parked_at_end = snapshot.mode == PlatformMode::kParked;
  summary.faults = snapshot.faults;
  summary.cycles = statistics.cycles;
  summary.overruns = statistics.overruns;
  summary.cycle_median_s = statistics.cycle_median_s;
  summary.cycle_max_s = statistics.cycle_max_s;
  summary.start_lateness_p99_s = statistics.start_lateness_p99_s;
  summary.vehicle_samples = vehicle.received();
  summary.cue_active_s = snapshot.cue_active_s;
  summary.driver_controls_published = driver ? driver->published() : 0;
  summary.driver_realtime_priority = driver && driver->realtime();
  summary.operator_input_invalid_samples = driver ? driver->invalid() : 0;
  // The loop thread has been joined: its totals are this thread's to read now.
  const DriveTotals& totals = drive_loop->totals();
  summary.tracking_error_rms_m = TranslationErrorRms_m(totals);
  summary.tracking_error_max_m = totals.translation_error_max_m;
  summary.tracking_error_rms_rad = RotationErrorRms_rad(totals);
  summary.tracking_error_max_rad = totals.rotation_error_max_rad;
  summary.cue_age_p50_s = CueAgeQuantile_s(totals, 0.5);
  summary.cue_age_p99_s = CueAgeQuantile_s(totals, 0.99);
  summary.cue_age_max_s = totals.cue_age_max_s;
  log_changes();
  VehicleStateLink::Stops stops = vehicle.StopsSoFar();
  summary.vehicle_stops = std::move(stops.stops);
  summary.vehicle_mode_changes = stops.changes;
  summary.vehicle_final_mode = stops.mode;
  summary.vehicle_state_gaps = gap_watch.gaps();
  summary.had_operator = driver.has_value();
  summary.estop_engagements = operator_stop.engagements();
  summary.estop_samples_written = estop_publisher.written();
  summary.estop_engaged_at_end = operator_stop.engaged();
  summary.verdict = supervisor.Verdict({.mode = snapshot.mode,
                                        .faults = snapshot.faults,
                                        .home_asked = word.home_asked(),
                                        .had_operator = summary.had_operator,
                                        .vehicle_states = summary.vehicle_samples,
                                        .first_uncommanded = stops.first_uncommanded});
  if (record) {
    summary.run_folder = record->dir();
    summary.plots_skipped = record->plots_skipped();
    summary.plot_error = record->Finish(summary);
    if (record->output_failed()) {
      summary.verdict = {kExitOutputFailed,
                         "the run folder could not be written in full: " + summary.plot_error};
    } else if (!summary.plot_error.empty()) {
      summary.verdict = {kDriveExitFailed, "the run folder's plots failed"};
    }
  }
  return summary;
}

int RunDriveCommand(const PlatformConfig& config, const DriveOptions& options, std::ostream& out) {
  DriveSummary summary;
  {
    // Blocks SIGINT and SIGTERM before RunDrive starts any thread: they end the drive through
    // the watch's flag (park, then return), in whichever thread they arrive.
    const TerminationSignalWatch signals;
    summary = RunDrive(config, options, signals.stop_requested(), out);
  }
  PrintDriveSummary(options, summary, out);
  return summary.verdict.status;
}

}  // namespace teleop::master

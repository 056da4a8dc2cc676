#pragma once
// `teleop-master drive`: the master's live process. The platform hardware.yaml chooses (the
// simulated platform, or CiA 402 drives on CANopen; potentiometers simulated, on a CANopen
// ADC or Linux IIO; platform_rig.hpp) on the real-time loop (1 kHz on the simulation, the
// SYNC period on CANopen), driven by motion cues from the vehicle state on DDS.
//
// The platform moves only on the operator's word: the drive starts parked (not homed) and
// homes, engages and parks when told (`teleop-master home|engage|park` on the control
// channel, or --engage at start: home, then engage). Stopping (SIGINT, SIGTERM) parks first.
//
// Threads:
// - the loop thread (PeriodicLoop, 1 kHz, SCHED_FIFO where permitted) runs DriveLoop::Cycle
//   (drive_loop.hpp): newest vehicle state (from a LatestValue) -> age check -> IMU cue ->
//   classical washout -> pose request -> PlatformController::Step ->
//   PlatformRig::FinishCycle (the plant's step, or the SYNC) -> a snapshot into a
//   LatestValue. It never touches DDS, never
//   allocates, locks or logs after the start.
// - Fast DDS's threads: the vehicle-state reader's callback writes each valid sample, with
//   its arrival time, into the loop's LatestValue (serialised by a mutex among themselves,
//   never against the loop).
// - with an operator (a driver scenario's hw::ScriptedDriver, or the evdev wheel and pedals),
//   a second PeriodicLoop at 100 Hz (operator_publisher.hpp) samples the input through
//   hw::DriverControlsGenerator right before it writes the stamped driver controls; it asks
//   for SCHED_FIFO ten below the loop's priority (a warning where not granted).
// - the master's emergency stop (estop_publisher.hpp): its own thread writes station
//   "master" on teleop/emergency_stop on every change and every 0.5 s; the operator's thread
//   and the control channel's thread (control_channel.hpp: `teleop-master estop|reset`) decide
//   it together (operator_stop.hpp), under one lock that neither the loop nor DDS ever holds.
// - the vehicle-state callback also records every change of the vehicle's mode and stop cause
//   (vehicle_watch.hpp), which the supervisor logs; it never logs on the DDS thread.
// - the control channel's thread answers `home|engage|park|status` from the supervisor's last
//   snapshot and asks the controller (its requests are atomic) under one lock with that word.
// - the calling thread, the supervisor (its decisions: DriveSupervisor, drive_supervisor.hpp;
//   its DDS: dds_link.hpp): carries out the operator's word, publishes platform state (50 Hz)
//   and the health heartbeat (on change, and every 0.5 s by its own thread) from the loop's
//   snapshots and PeriodicLoop::Statistics, writes the run folder (drive_record.hpp) at the
//   same ticks, stops after the duration, on request, on a platform fault or when the vehicle
//   is lost (no fresh vehicle state for park_after_vehicle_loss_s once one was seen), parks,
//   and sums up (DriveTotals of the loop, read once its thread is joined).
//
// The cue: the vehicle's IMU (specific force and angular rate in V) through the classical
// washout (common/cueing) within Table 2. A vehicle state older than the bound (by its
// source stamp at arrival plus the time since), or none at all, is no cue: the washout fades
// out to home. The washout is fed no cue unless the platform is engaged, so it engages at home
// and fades in.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_controller.hpp"
#include "teleop/master/platform_hardware.hpp"
#include "teleop/master/vehicle_watch.hpp"

namespace teleop::master {

struct DriveOptions {
  /// DDS: the profiles file, the participant profile (loopback by default: nothing leaves the
  /// host) and the domain. An empty profiles file means dds::DefaultProfilesPath().
  std::filesystem::path profiles_file;
  std::string profile = "loopback";
  std::uint32_t domain_id = 42;  // dds::kDefaultDomainId (this header stays free of DDS)
  /// For the LAN profiles: the IPv4 address of this host's interface (replaces the profile's
  /// whitelist) and the peers' addresses (replace its initial peers). Empty: the profile's.
  std::string interface_address;
  std::vector<std::string> initial_peers;
  std::string discovery_server;  ///< IP[:PORT] for the discovery-client profile
  /// For a secured profile: the master identity's credentials folder. Empty: its default.
  std::filesystem::path security_dir;
  /// The DDS partition of every writer and reader (vehicle_N); nullopt: TELEOP_DDS_PARTITION,
  /// else the default partition.
  std::optional<std::string> partition;
  /// Seconds from the start until parking begins (homing included); 0: until stopped.
  double duration_s = 0.0;
  /// The vehicle whose state drives the cues (the key of its samples).
  std::uint32_t vehicle_id = 1;
  /// The key of the platform state and of the health heartbeat.
  std::uint32_t platform_id = 1;
  /// A vehicle state older than this is stale: the cue washes out (s).
  double vehicle_state_timeout_s = 0.1;
  /// How often platform state is published (Hz, 50..100 by the topic's deadline).
  double platform_state_rate_hz = 50.0;
  /// SCHED_FIFO priority tried for the loop (0: leave the scheduler alone) and mlockall.
  int fifo_priority = 80;
  bool lock_memory = true;
  /// Potentiometers without noise, hysteresis, dead band or quantisation.
  bool ideal_sensors = false;
  /// When set, the operator is the scripted driver of this scenario's timeline: its driver
  /// controls are published at 100 Hz from the moment the platform engages until parking.
  std::filesystem::path driver_scenario;
  /// When set (and no driver scenario is), the operator is at the wheel and pedals: evdev
  /// devices mapped by this operator.yaml. The same 100 Hz stream, from the moment the
  /// platform engages; while a device is lost (unplugged) the samples are the safe stop
  /// (dead-man released, full brake), so the vehicle stops at once.
  std::filesystem::path operator_config;
  /// Once a vehicle state has been seen: when none has been fresh for longer than this (s),
  /// the vehicle is lost: the operator stops, the platform parks, the drive ends.
  double park_after_vehicle_loss_s = 2.0;
  /// The run folder (platform.csv, PNG plots, master_summary.json); empty: none.
  std::filesystem::path out_dir;
  /// gnuplot for the run folder's plots (a name on PATH, or a path); must exist with out_dir.
  std::string gnuplot = "gnuplot";
  /// The local control channel (control_channel.hpp) for `teleop-master estop|reset`. Unset:
  /// DefaultControlSocketPath(), and a drive that cannot bind it runs without one (a
  /// warning); set: that path, and failing to bind it is bad setup; "none": no channel.
  std::optional<std::filesystem::path> control_socket;
  /// The platform's hardware (hardware.yaml, platform_hardware.hpp); default: the simulation.
  PlatformHardwareConfig hardware;
  /// The operator's word at start (--engage): home, then engage, and end the drive on a
  /// platform fault. Without it the platform stays parked until `teleop-master home` or
  /// `engage`, and a fault latches and parks while the drive goes on (refusing to engage
  /// until `teleop-master reset`).
  bool engage_at_start = false;
};

/// Why a drive ended, as master_summary.json's "end_reason" names it.
enum class DriveEndReason {
  kDuration,      ///< "duration": --duration passed
  kSignal,        ///< "signal": SIGINT or SIGTERM (or the caller's stop flag)
  kVehicleLost,   ///< "vehicle_lost": no fresh vehicle state for --park-after-vehicle-loss
  kFault,         ///< "fault": the platform latched a fault while engaged
  kHomingFailed,  ///< "homing_failed": it never engaged (a fault or the settle timeout)
};
[[nodiscard]] const char* EndReasonName(DriveEndReason reason) noexcept;
/// How the summary's first line says it ("duration over", "stopped by signal", ...).
[[nodiscard]] const char* EndReasonPhrase(DriveEndReason reason) noexcept;
/// The platform mode as the log and platform.csv name it ("engaged", ...).
[[nodiscard]] const char* PlatformModeName(PlatformMode mode) noexcept;
/// Latched fault bits by name, comma-separated ("none" for kFaultNone).
[[nodiscard]] std::string FaultList(std::uint32_t faults);

/// Homing and parking each end well within this (s, from the start and from the park
/// request), or the drive gives up on them.
inline constexpr double kDriveSettleTimeout_s = 30.0;

/// Within this time (s) after the master's emergency stop was released, a vehicle that
/// reports an emergency stop still reports the operator's (the release reaches it later).
inline constexpr double kOperatorStopWindow_s = 2.0;

struct DriveSummary {
  bool homed = false;
  bool engaged = false;
  bool parked_at_end = false;
  bool stopped_by_request = false;  ///< a signal (or the caller) ended it, not the duration
  DriveEndReason end_reason = DriveEndReason::kDuration;
  std::uint32_t faults = 0;
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  double cycle_median_s = 0.0;
  double cycle_max_s = 0.0;
  double start_lateness_p99_s = 0.0;
  std::uint64_t vehicle_samples = 0;   ///< valid vehicle states the reader delivered
  double cue_active_s = 0.0;           ///< loop time with a fresh cue while engaged
  /// Commanded vs encoder pose over the engaged cycles (translation m, rotation rad).
  double tracking_error_rms_m = 0.0;
  double tracking_error_max_m = 0.0;
  double tracking_error_rms_rad = 0.0;
  double tracking_error_max_rad = 0.0;
  /// The vehicle-state age (source stamp to this cycle) over the cycles that used a cue: the
  /// vehicle -> platform latency (s).
  double cue_age_p50_s = 0.0;
  double cue_age_p99_s = 0.0;
  double cue_age_max_s = 0.0;
  std::uint64_t platform_states_published = 0;
  std::uint64_t driver_controls_published = 0;
  bool realtime_priority = false;
  bool memory_locked = false;
  std::string setup_warning;
  bool driver_realtime_priority = false;  ///< the operator's publisher thread got SCHED_FIFO
  /// Driver-controls samples published as the safe stop because the input was lost or gave
  /// values out of range.
  std::uint64_t operator_input_invalid_samples = 0;
  std::string plot_error;                 ///< why the run folder's plots failed; empty: fine
  std::filesystem::path run_folder;       ///< where --out wrote (a new name if it existed)
  std::string plots_skipped;              ///< why the plots were not made (gnuplot missing)
  /// An operator drove (a driver scenario or the wheel and pedals).
  bool had_operator = false;
  /// The vehicle's stops as its states told them (vehicle_watch.hpp), and the stretches
  /// without a fresh vehicle state.
  std::vector<VehicleStop> vehicle_stops;
  std::vector<VehicleStateGap> vehicle_state_gaps;
  std::uint64_t vehicle_mode_changes = 0;
  std::optional<messages::SupervisorMode> vehicle_final_mode;
  /// The master's emergency stop: times engaged, samples written on the topic, its last word.
  std::uint64_t estop_engagements = 0;
  std::uint64_t estop_samples_written = 0;
  bool estop_engaged_at_end = false;
  /// The exit status and why (DecideDriveExit), as the last line says it.
  DriveVerdict verdict;
};

/// Runs the live process until `options.duration_s` has passed or `stop` becomes true, then
/// parks and returns. Log lines (setup warnings, mode changes) go to `log`. Throws
/// SetupError (bad options; dds::SetupError: a missing profiles file, an unknown profile)
/// before anything moves.
[[nodiscard]] DriveSummary RunDrive(const PlatformConfig& config, const DriveOptions& options,
                                    const std::atomic<bool>& stop, std::ostream& log);

/// The command: stops cleanly on SIGINT and SIGTERM (park, then return), prints a summary
/// and, last, "drive: exit N: WHY". Returns the exit status of DecideDriveExit.
int RunDriveCommand(const PlatformConfig& config, const DriveOptions& options, std::ostream& out);

}  // namespace teleop::master

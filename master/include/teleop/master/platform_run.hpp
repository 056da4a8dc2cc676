#pragma once
/// @file
/// `teleop-master run`: the thesis' chapter-5 experiments. Homes the platform, engages,
/// follows a test motion for a while, optionally injects a fault, parks, and measures how well
/// the pose was tracked. On the simulated drives it runs in simulated time (as fast as it
/// computes); on the CANopen drives (hardware.yaml) in real time, one cycle per SYNC period
/// on absolute monotonic deadlines. The controller is exactly the one of the live loop.

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_hardware.hpp"

namespace teleop::master {

struct RunOptions {
  std::string motion = "circle";    ///< y-sine | roll-sine | circle | step
  std::string feedback = "encoder"; ///< encoder | pot
  double duration_s = 20.0;         ///< time following the motion
  /// Sine amplitude (m for y-sine, rad for roll-sine) and frequency; step height (m, in z).
  double y_amplitude_m = 0.05;
  double y_frequency_hz = 0.5;
  double roll_amplitude_rad = 0.17453292519943295;  // 10 deg
  double roll_frequency_hz = 0.25;
  double circle_diameter_m = 0.2;
  double circle_period_s = 10.0;
  double step_height_m = 0.01;
  /// Potentiometer noise, hysteresis, dead band and quantisation off.
  bool ideal_sensors = false;
  /// none | stuck-leg | encoder-stop | pot-dropout | pot-jump | drive-fault | stale-setpoint
  std::string fault = "none";
  double fault_time_s = 2.0;  ///< after engaging
  int fault_leg = 0;          ///< 0..5
  /// Where the CSV and plots go; empty writes nothing.
  std::filesystem::path out_dir;
  std::string gnuplot = "gnuplot";
  /// SCHED_FIFO priority of the real-time run on the CANopen drives (0: none).
  int fifo_priority = 80;
};

struct RunSummary {
  /// The run folder written (--out, or a new name beside it when that held an earlier run).
  std::filesystem::path out_dir;
  bool homed = false;
  bool engaged = false;
  bool parked_at_end = false;
  std::uint32_t faults = 0;
  /// Tracking while following the motion: the simulated platform's true pose against the
  /// commanded (limited) pose, and each measurement against the truth.
  double rms_position_error_m = 0.0;
  double max_position_error_m = 0.0;
  double rms_rotation_error_rad = 0.0;
  double max_rotation_error_rad = 0.0;
  double rms_encoder_pose_error_m = 0.0;
  double rms_potentiometer_pose_error_m = 0.0;
  double max_potentiometer_pose_error_m = 0.0;
  /// From the injected fault to parked (s); negative when no fault was injected or it never
  /// parked.
  double fault_to_parked_s = -1.0;
  /// The shortest and longest true leg lengths of the whole run (m).
  double min_leg_length_m = 0.0;
  double max_leg_length_m = 0.0;
  std::uint64_t cycles = 0;
  std::string plot_error;  ///< why plots are missing, empty when they were made
  /// What of the run folder could not be written (a full disk: the CSV, plots.gp), with its
  /// path and the reason; empty when everything was written.
  std::string output_error;
  /// What the tracking figures compare with the command: the simulation's true pose, or, on
  /// the CANopen drives, the encoder pose (the truth is in another process).
  std::string tracking_reference = "true pose";
  /// The loop on the CANopen drives: its period (the SYNC period), overruns (cycles that ended
  /// after the next deadline; missed deadlines are skipped) and the latest start of a cycle
  /// after its deadline. Zero in simulated time.
  double loop_period_s = 0.0;
  std::uint64_t overruns = 0;
  double start_lateness_max_s = 0.0;
  /// What the CANopen drives say is wrong with them at the end, one entry per faulty drive
  /// ("drive 2 (node 2): EMCY 0x8611 following error ...").
  std::vector<std::string> hardware_faults;
  /// When a fault first latched: seconds after the start, and CLOCK_REALTIME seconds since the
  /// Unix epoch (for a test that kills a process at a known time); negative when none did.
  double first_fault_s = -1.0;
  double first_fault_unix_s = -1.0;
};

/// Runs one experiment on the simulated platform. Throws SetupError for unknown option
/// values.
[[nodiscard]] RunSummary RunPlatformExperiment(const PlatformConfig& config,
                                               const RunOptions& options);

/// Runs one experiment on the hardware `hardware` chooses: the simulated platform as above, or
/// the CANopen drives on SocketCAN in real time. Throws SetupError for unknown option
/// values and its subtypes hw::CanopenSetupError / can::CanSetupError for a bus plan that does not
/// fit, a missing interface, a drive that does not boot or refuses its configuration.
[[nodiscard]] RunSummary RunPlatformExperiment(const PlatformConfig& config,
                                               const PlatformHardwareConfig& hardware,
                                               const RunOptions& options, std::ostream& log);

/// The command: runs, writes the run folder, prints the summary. Returns the exit status (6,
/// kExitOutputFailed, when the run folder could not be written in full).
int RunRunCommand(const PlatformConfig& config, const PlatformHardwareConfig& hardware,
                  const RunOptions& options, std::ostream& out);

}  // namespace teleop::master

#pragma once
// The run folder of `teleop-master drive --out`, written by the supervisor thread (never by
// the loop): platform.csv, one row per supervisor tick from the loop's newest snapshot; at the
// end master_summary.json and, when gnuplot is installed, the PNG plots (cue_and_pose.png,
// leg_lengths.png, tracking_error.png; without gnuplot they are skipped with one line saying
// so, and gnuplot plots.gp makes them later).
//
// platform.csv columns: t_s (loop time since the first snapshot), unix_time_s (the wall clock,
// s since the epoch to the microsecond, to line the file up with the slave's CSV), mode (a
// name), latched_faults (the bit mask), cue_fresh (0/1), cue_engagement, vehicle_age_ms, the
// cue input the washout was given (specific_force_{x,y,z}_mps2, angular_rate_{x,y,z}_radps, in
// V; these seven are empty before the first vehicle state),
// cmd_/enc_/pot_ pose (x_m, y_m, z_m, roll_rad, pitch_rad, yaw_rad, in A),
// leg_cmd1..6_m, leg_enc1..6_m, and the operator's driver controls as last published
// (requested_throttle_fraction, requested_brake_fraction, requested_steering_angle_rad,
// requested_gear (0 park, 1 reverse, 2 neutral, 3 drive, as in the IDL), requested_enable (the
// dead-man switch, 0/1), requested_emergency_stop (0/1); empty before the first, or without an
// operator).

#include <chrono>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "teleop/master/drive_command.hpp"
#include "teleop/master/drive_loop.hpp"
#include "teleop/core/output_file.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/messages/driver_controls.hpp"

namespace teleop::master {

/// The run folder to write for `--out requested`: `requested` when nothing is there, else a new
/// timestamped name beside it (FreshPath: a restart never overwrites a run), said on `log`.
[[nodiscard]] std::filesystem::path FreshRunFolder(const std::filesystem::path& requested,
                                                   std::ostream& log);

class DriveRecord {
 public:
  /// Creates `dir` if needed and opens dir/platform.csv with its header. Throws
  /// SetupError with a sentence naming the problem (the folder or the file not
  /// writable): call it before anything moves. A missing `gnuplot` (GnuplotMissing) is said on
  /// `log` now and the plots are skipped at the end. `config` gives the home pose (the zero of
  /// the pose plots) and the legs' stroke (drawn on the leg plot).
  DriveRecord(std::filesystem::path dir, std::string gnuplot, const PlatformConfig& config,
              std::ostream& log);

  /// The drive's start on the loop's clock (CLOCK_MONOTONIC, the steady clock), the origin of
  /// the summary's times: lets the plots mark the vehicle's stops on the CSV's time base.
  void SetDriveStart(std::chrono::steady_clock::time_point start) noexcept;

  /// One row from `snapshot` and the driver controls last published (`requested`, none
  /// without an operator or before its first sample), unless it is the same cycle as the
  /// previous row's (a supervisor catching up on late ticks). Supervisor thread; not real-time.
  void Append(const LoopSnapshot& snapshot,
              const std::optional<messages::DriverControls>& requested = std::nullopt);

  /// Closes platform.csv, writes master_summary.json and the plots (skipped without gnuplot).
  /// Returns an empty string, or what failed: writing the CSV, the summary or plots.gp (with
  /// the path and the reason; output_failed() is then true), or gnuplot (the summary is
  /// written whenever it can be).
  [[nodiscard]] std::string Finish(const DriveSummary& summary);
  /// Whether a file of the folder could not be written in full (a full disk), as opposed to
  /// gnuplot failing.
  [[nodiscard]] bool output_failed() const noexcept { return output_failed_; }

  [[nodiscard]] const std::filesystem::path& dir() const noexcept { return dir_; }
  /// Why the plots are skipped (gnuplot missing), or empty.
  [[nodiscard]] const std::string& plots_skipped() const noexcept { return plots_skipped_; }

 private:
  std::string WritePlotScript(const DriveSummary& summary) const;

  std::filesystem::path dir_;
  std::string gnuplot_;
  std::string plots_skipped_;
  kinematics::PoseVector home_;
  double leg_min_m_;
  double leg_max_m_;
  std::ostream& log_;
  std::optional<OutputFile> csv_file_;
  bool csv_failure_reported_ = false;
  bool output_failed_ = false;
  bool have_start_ = false;
  double start_s_ = 0.0;
  double last_now_s_ = 0.0;
  std::optional<double> drive_start_s_;  // on CLOCK_MONOTONIC
  bool have_vehicle_ = false;  // some row had a vehicle state (and so a cue input)
  bool have_homed_ = false;    // some row was past 'off' (the leg lengths are known)
  bool have_engaged_ = false;  // some row was engaged (tracking error has points)
};

/// master_summary.json's text for `summary` (an object with exactly the keys docs/master.md
/// lists).
[[nodiscard]] std::string MasterSummaryJson(const DriveSummary& summary);

}  // namespace teleop::master

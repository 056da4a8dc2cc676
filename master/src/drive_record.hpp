#pragma once
// The run folder of `teleop-master drive --out DIR`, written by the supervisor thread (never by
// the loop): platform.csv, one row per supervisor tick from the loop's newest snapshot; at the
// end master_summary.json and the PNG plots through gnuplot (cue_and_pose.png,
// leg_lengths.png, tracking_error.png).
//
// platform.csv columns: t_s (loop time since the first snapshot), mode (a name), latched_faults
// (the bit mask), cue_fresh (0/1), cue_engagement, vehicle_age_ms, the cue input the washout
// was given (specific_force_{x,y,z}_mps2, angular_rate_{x,y,z}_radps, in V; these seven are
// empty before the first vehicle state),
// cmd_/enc_/pot_ pose (x_m, y_m, z_m, roll_rad, pitch_rad, yaw_rad, in A),
// leg_cmd1..6_m, leg_enc1..6_m.

#include <filesystem>
#include <fstream>
#include <string>

#include "drive_command.hpp"
#include "drive_loop.hpp"
#include "teleop/kinematics/hexapod.hpp"

namespace teleop::master {

class DriveRecord {
 public:
  /// Checks `gnuplot` (GnuplotMissing), creates `dir` if needed and opens dir/platform.csv
  /// with its header. Throws std::runtime_error with a sentence naming the problem (gnuplot
  /// missing, the folder or the file not writable): call it before anything moves. `home` is
  /// the platform's home pose, the zero of the pose plots.
  DriveRecord(std::filesystem::path dir, std::string gnuplot, const kinematics::PoseVector& home);

  /// One row from `snapshot`, unless it is the same cycle as the previous row's (a supervisor
  /// catching up on late ticks). Supervisor thread; not real-time.
  void Append(const LoopSnapshot& snapshot);

  /// Closes platform.csv, writes master_summary.json and the plots. Returns an empty string,
  /// or what failed: writing the CSV or the summary, or the plots (the summary is written
  /// whenever it can be).
  [[nodiscard]] std::string Finish(const DriveSummary& summary);

  [[nodiscard]] const std::filesystem::path& dir() const noexcept { return dir_; }

 private:
  std::filesystem::path dir_;
  std::string gnuplot_;
  kinematics::PoseVector home_;
  std::ofstream csv_;
  bool have_start_ = false;
  double start_s_ = 0.0;
  double last_now_s_ = 0.0;
  bool have_vehicle_ = false;  // some row had a vehicle state (and so a cue input)
};

/// master_summary.json's text for `summary` (an object with exactly the keys the README
/// lists).
[[nodiscard]] std::string MasterSummaryJson(const DriveSummary& summary);

}  // namespace teleop::master

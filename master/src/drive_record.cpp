#include "teleop/master/drive_record.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "gnuplot.hpp"
#include "teleop/core/fresh_path.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/core/units.hpp"
#include "teleop/core/wall_clock.hpp"
#include "teleop/master/platform_controller.hpp"

namespace teleop::master {
namespace {

// 1-based column numbers of platform.csv, as gnuplot counts them.
constexpr int kModeColumn = 3;
constexpr int kCueFreshColumn = 5;
constexpr int kCueForceColumn = 8;  // x, y, z
constexpr int kCueRateColumn = 11;  // x, y, z
constexpr int kPoseColumn = 14;     // commanded, encoder, potentiometer: 6 each
constexpr int kLegColumn = 32;      // commanded, encoder: 6 each

int PoseColumn(int group, int axis) { return kPoseColumn + 6 * group + axis; }
int LegColumn(int group, int leg) { return kLegColumn + 6 * group + leg; }

template <std::size_t N>
void WriteArray(std::ostream& out, const std::array<double, N>& values) {
  for (const double value : values) {
    out << ',' << value;
  }
}

std::vector<std::string> FaultNames(std::uint32_t faults) {
  std::vector<std::string> names;
  for (std::uint32_t bit = 1; bit != 0 && bit <= faults; bit <<= 1) {
    if ((faults & bit) != 0) {
      names.emplace_back(FaultName(bit));
    }
  }
  return names;
}

std::string Quoted(const std::filesystem::path& path) {
  // gnuplot's single-quoted strings take everything literally but a single quote.
  std::string text = std::filesystem::absolute(path).string();
  std::string quoted = "'";
  for (const char c : text) {
    quoted += c == '\'' ? std::string{"''"} : std::string{c};
  }
  return quoted + "'";
}

// The loop's clock (CLOCK_MONOTONIC) now, in s.
double MonotonicSeconds() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::filesystem::path FreshRunFolder(const std::filesystem::path& requested, std::ostream& log) {
  const std::filesystem::path dir = FreshPath(requested, std::chrono::system_clock::now());
  if (dir != requested) {
    log << "teleop-master drive: run folder " << requested.string() << " exists: writing "
        << dir.string() << " instead" << std::endl;
  }
  return dir;
}

DriveRecord::DriveRecord(std::filesystem::path dir, std::string gnuplot,
                         const PlatformConfig& config, std::ostream& log)
    : dir_(std::move(dir)),
      gnuplot_(std::move(gnuplot)),
      home_(config.home),
      leg_min_m_(config.actuators.min_length_m),
      leg_max_m_(config.actuators.max_length_m),
      log_(log) {
  plots_skipped_ = GnuplotMissing(gnuplot_);
  CreateOutputFolder(dir_, "run folder", "--out");
  csv_file_.emplace(dir_ / "platform.csv", "--out");
  if (!plots_skipped_.empty()) {
    log_ << "teleop-master drive: plots skipped: " << plots_skipped_
         << " (--gnuplot); the CSV and the summary are written" << std::endl;
  }
  std::ostream& csv = csv_file_->stream();
  csv.precision(10);
  csv << "t_s,unix_time_s,mode,latched_faults,cue_fresh,cue_engagement,vehicle_age_ms";
  for (const char* axis : {"x", "y", "z"}) {
    csv << ",specific_force_" << axis << "_mps2";
  }
  for (const char* axis : {"x", "y", "z"}) {
    csv << ",angular_rate_" << axis << "_radps";
  }
  for (const char* group : {"cmd", "enc", "pot"}) {
    for (const char* axis : {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"}) {
      csv << ',' << group << '_' << axis;
    }
  }
  for (const char* group : {"leg_cmd", "leg_enc"}) {
    for (int leg = 1; leg <= 6; ++leg) {
      csv << ',' << group << leg << "_m";
    }
  }
  csv << ",requested_throttle_fraction,requested_brake_fraction,requested_steering_angle_rad,"
         "requested_gear,requested_enable,requested_emergency_stop\n";
  // A file system that takes nothing (full already) fails now, before anything moves: a bad
  // setup like a folder that cannot be written.
  if (!csv_file_->TryFlush()) throw SetupError(csv_file_->error());
}

void DriveRecord::SetDriveStart(std::chrono::steady_clock::time_point start) noexcept {
  drive_start_s_ = std::chrono::duration<double>(start.time_since_epoch()).count();
}

void DriveRecord::Append(const LoopSnapshot& snapshot,
                         const std::optional<messages::DriverControls>& requested) {
  if (!have_start_) {
    have_start_ = true;
    start_s_ = snapshot.now_s;
  } else if (snapshot.now_s == last_now_s_) {
    return;  // a late supervisor catching up on its ticks: no newer cycle, no new row
  }
  last_now_s_ = snapshot.now_s;
  have_vehicle_ = have_vehicle_ || snapshot.vehicle_samples > 0;
  have_homed_ = have_homed_ || snapshot.mode != PlatformMode::kOff;
  have_engaged_ = have_engaged_ || snapshot.mode == PlatformMode::kEngaged;
  // The snapshot's time is on CLOCK_MONOTONIC; the wall clock's offset from it is read now, so
  // that a step of the wall clock (NTP) shows from then on.
  const double unix_offset_s =
      std::chrono::duration<double>(UnixTimeNow()).count() - MonotonicSeconds();
  char unix_time[32];
  FormatUnixTime(std::chrono::duration_cast<std::chrono::nanoseconds>(
                     std::chrono::duration<double>(snapshot.now_s + unix_offset_s)),
                 unix_time);
  std::ostream& csv = csv_file_->stream();
  csv << snapshot.now_s - start_s_ << ',' << unix_time << ',' << PlatformModeName(snapshot.mode)
       << ',' << snapshot.faults << ',' << (snapshot.cue_fresh ? 1 : 0) << ',' << snapshot.cue_engagement
       << ',';
  if (std::isfinite(snapshot.vehicle_age_s)) {
    csv << snapshot.vehicle_age_s * 1e3;
  }
  if (snapshot.vehicle_samples > 0) {
    WriteArray(csv, snapshot.cue_specific_force_V_mps2);
    WriteArray(csv, snapshot.cue_angular_rate_V_radps);
  } else {
    csv << ",,,,,,";  // no vehicle state yet: no cue input, rather than a made-up zero
  }
  WriteArray(csv, snapshot.X_AB_commanded);
  WriteArray(csv, snapshot.X_AB_encoder);
  WriteArray(csv, snapshot.X_AB_potentiometer);
  WriteArray(csv, snapshot.leg_length_commanded_m);
  WriteArray(csv, snapshot.leg_length_encoder_m);
  if (requested) {
    csv << ',' << requested->throttle_fraction << ',' << requested->brake_fraction << ','
         << requested->steering_angle_rad << ',' << static_cast<int>(requested->gear) << ','
         << (requested->enable ? 1 : 0) << ',' << (requested->emergency_stop ? 1 : 0);
  } else {
    csv << ",,,,,,";
  }
  csv << '\n';
  if (csv_file_->failed() && !csv_failure_reported_) {
    log_ << "teleop-master drive: warning: " << csv_file_->error()
         << "; the drive goes on, later rows are counted as lost" << std::endl;
    csv_failure_reported_ = true;
  }
}

std::string MasterSummaryJson(const DriveSummary& summary) {
  nlohmann::json stops = nlohmann::json::array();
  for (const VehicleStop& stop : summary.vehicle_stops) {
    stops.push_back({{"t_s", stop.t_s},
                     {"mode", messages::ToString(stop.mode)},
                     {"cause", messages::ToString(stop.cause)},
                     {"speed_mps", stop.speed_mps},
                     {"latched_faults", stop.latched_faults},
                     {"owner", ToString(stop.owner)},
                     {"after_operator", stop.after_operator}});
  }
  nlohmann::json gaps = nlohmann::json::array();
  for (const VehicleStateGap& gap : summary.vehicle_state_gaps) {
    gaps.push_back({{"t_s", gap.t_s}, {"duration_s", gap.duration_s}, {"open", gap.open}});
  }
  nlohmann::json json = {
      {"tracking_error_rms_mm", summary.tracking_error_rms_m * 1e3},
      {"tracking_error_max_mm", summary.tracking_error_max_m * 1e3},
      {"tracking_error_rms_mrad", summary.tracking_error_rms_rad * 1e3},
      {"tracking_error_max_mrad", summary.tracking_error_max_rad * 1e3},
      {"cue_age_ms",
       {{"p50", summary.cue_age_p50_s * 1e3},
        {"p99", summary.cue_age_p99_s * 1e3},
        {"max", summary.cue_age_max_s * 1e3}}},
      {"vehicle_states_received", summary.vehicle_samples},
      {"cue_active_s", summary.cue_active_s},
      {"end_reason", EndReasonName(summary.end_reason)},
      {"latched_faults", FaultNames(summary.faults)},
      {"parked_at_end", summary.parked_at_end},
      {"loop",
       {{"cycles", summary.cycles},
        {"overruns", summary.overruns},
        {"cycle_max_us", summary.cycle_max_s * 1e6}}},
      {"vehicle_stops", stops},
      {"vehicle_state_gaps", gaps},
      {"vehicle_mode_changes", summary.vehicle_mode_changes},
      {"vehicle_final_mode", summary.vehicle_final_mode
                                 ? messages::ToString(*summary.vehicle_final_mode)
                                 : "none"},
      {"emergency_stop",
       {{"engagements", summary.estop_engagements},
        {"samples_written", summary.estop_samples_written},
        {"engaged_at_end", summary.estop_engaged_at_end}}},
      {"exit_status", summary.verdict.status},
      {"exit_reason", summary.verdict.reason},
  };
  return json.dump(2) + "\n";
}

std::string DriveRecord::Finish(const DriveSummary& summary) {
  std::string csv_failure;
  if (!csv_file_->TryClose()) {
    csv_failure =
        csv_file_->error() + ": " + std::to_string(csv_file_->lost_rows()) + " rows lost";
  }
  // One file of the folder, created, written and closed; a failure's sentence, or "".
  const auto write = [](const std::filesystem::path& path, const std::string& text) {
    try {
      OutputFile file(path, path.filename().string());
      file.Write(text);
      file.Close();
      return std::string{};
    } catch (const std::exception& error) {
      return std::string{error.what()};
    }
  };
  const std::string summary_failure = write(dir_ / "master_summary.json", MasterSummaryJson(summary));
  if (!csv_failure.empty() || !summary_failure.empty()) {
    output_failed_ = true;
    return csv_failure.empty() ? summary_failure : csv_failure;
  }
  // The script is written either way: with gnuplot installed later, `gnuplot plots.gp` in the
  // folder makes the plots.
  const std::filesystem::path script_path = dir_ / "plots.gp";
  if (std::string failure = write(script_path, WritePlotScript(summary)); !failure.empty()) {
    output_failed_ = true;
    return failure;
  }
  if (!plots_skipped_.empty()) {
    log_ << "teleop-master drive: plots skipped (" << plots_skipped_ << "): "
         << (dir_ / "platform.csv").string() << " and master_summary.json written" << std::endl;
    return {};
  }
  return RunGnuplot(gnuplot_, script_path);
}

std::string DriveRecord::WritePlotScript(const DriveSummary& summary) const {
  std::ostringstream script;
  const std::string csv = Quoted(dir_ / "platform.csv");
  const auto output = [&](const char* name) { return Quoted(dir_ / name); };
  const auto home = [&](int axis) { return std::to_string(home_[axis]); };
  const std::string mode = "strcol(" + std::to_string(kModeColumn) + ")";
  const double deg = RadToDeg(1.0);
  script << "# Generated by teleop-master drive\n"
         << "set datafile separator ','\nset key outside right\nset grid\n";

  // The vehicle's stops as red vertical lines with their cause, on every time plot. The
  // summary counts from the drive's start, the CSV from its first row.
  if (drive_start_s_ && have_start_) {
    int index = 0;
    for (const VehicleStop& stop : summary.vehicle_stops) {
      const double t_s = stop.t_s + *drive_start_s_ - start_s_;
      // Labels step down so that stops close together stay readable.
      const double label_y = 0.95 - 0.08 * (index++ % 4);
      script << "set arrow from " << t_s << ", graph 0 to " << t_s
             << ", graph 1 nohead front lw 1.5 dt 2 lc rgb 'red'\n"
             << "set label 'vehicle stop: " << messages::ToString(stop.cause) << "' at "
             << t_s << ", graph " << label_y << " left offset 0.5,0 front tc rgb 'red'\n";
    }
  }
  // The same plot area on every panel of a page, whatever its key, so that times line up.
  const char* margins = "set lmargin at screen 0.08\nset rmargin at screen 0.76\n";
  const char* no_margins = "unset lmargin\nunset rmargin\n";

  // The cue the washout was given, then what the platform was told and did. cue_fresh (0/1)
  // has its own axis on the right. It always has points: gnuplot fails on a plot with none at
  // all (a run that never saw a vehicle state).
  const char* no_vehicle = have_vehicle_ ? "" : " (no vehicle state received)";
  const std::string fresh = "'' skip 1 using 1:" + std::to_string(kCueFreshColumn) +
                            " axes x1y2 with steps lc rgb 'gray40' title 'cue fresh (right)'";
  script << "set terminal pngcairo noenhanced size 1200,1400\nset output "
         << output("cue_and_pose.png")
         << "\nset multiplot layout 4,1 title 'motion cue and platform pose'\n"         << margins
         << "set xlabel 'time (s)'\nset ylabel 'specific force (m/s2)'\n"
         << "set y2range [-0.1:1.1]\nset y2tics ('0' 0, '1' 1)\nset y2label 'cue fresh'\n"
         << "set ytics nomirror\n"
         // Without a vehicle state the cue columns are empty: a fixed range, as gnuplot cannot
         // autoscale an axis without points.
         << (have_vehicle_ ? "" : "set yrange [-1:1]\n")
         << "set title 'cue input: specific force in V (z less g); used while cue_fresh"
         << no_vehicle << "'\n"
         << "plot " << csv << " skip 1 using 1:" << kCueForceColumn
         << " with lines title 'x', '' skip 1 using 1:" << kCueForceColumn + 1
         << " with lines title 'y', '' skip 1 using 1:($" << kCueForceColumn + 2
         << "-9.80665) with lines title 'z - g', " << fresh << "\n"
         << "set title 'cue input: angular rate in V" << no_vehicle
         << "'\nset ylabel 'angular rate (deg/s)'\nplot " << csv;
  for (int axis = 0; axis < 3; ++axis) {
    script << (axis ? ", ''" : "") << " skip 1 using 1:($" << kCueRateColumn + axis << "*" << deg
           << ") with lines title '" << "xyz"[axis] << "'";
  }
  script << ", " << fresh << "\nunset y2tics\nunset y2label\nset ytics mirror\nset autoscale y\n";
  script << "set title 'platform position from home: commanded (solid) and encoder (dashed)'"
         << "\nset ylabel 'position (mm)'\nplot " << csv;
  for (int axis = 0; axis < 3; ++axis) {
    script << (axis ? ", ''" : "") << " skip 1 using 1:(($" << PoseColumn(0, axis) << "-"
           << home(axis) << ")*1000) with lines lc " << axis + 1 << " title '"
           << "xyz"[axis] << " commanded', '' skip 1 using 1:(($" << PoseColumn(1, axis) << "-"
           << home(axis) << ")*1000) with lines dt 2 lc " << axis + 1 << " title '"
           << "xyz"[axis] << " encoder'";
  }
  const char* angles[] = {"roll", "pitch", "yaw"};
  script << "\nset title 'platform orientation from home: commanded (solid) and encoder "
            "(dashed)'\nset ylabel 'angle (deg)'\nplot "
         << csv;
  for (int axis = 3; axis < 6; ++axis) {
    script << (axis > 3 ? ", ''" : "") << " skip 1 using 1:(($" << PoseColumn(0, axis) << "-"
           << home(axis) << ")*" << deg << ") with lines lc " << axis - 2 << " title '"
           << angles[axis - 3] << " commanded', '' skip 1 using 1:(($" << PoseColumn(1, axis)
           << "-" << home(axis) << ")*" << deg << ") with lines dt 2 lc " << axis - 2
           << " title '" << angles[axis - 3] << " encoder'";
  }
  script << "\nunset multiplot\n" << no_margins;

  // Leg lengths: over the whole stroke with its limits (rows before homing, mode off, and the
  // drives' unreferenced lengths before homing finds them, off the stroke, are left out),
  // then the engaged motion from home, scaled to it.
  const double stroke_mm = (leg_max_m_ - leg_min_m_) * 1e3;
  const std::string low_mm = std::to_string(leg_min_m_ * 1e3 - 0.05 * stroke_mm);
  const std::string high_mm = std::to_string(leg_max_m_ * 1e3 + 0.05 * stroke_mm);
  const auto legs = [&](const std::string& keep, const std::string& offset_mm) {
    std::string text;
    for (int leg = 0; leg < 6; ++leg) {
      for (int group = 0; group < 2; ++group) {
        const std::string mm = "$" + std::to_string(LegColumn(group, leg)) + "*1000";
        text += std::string(leg || group ? ", ''" : "") + " skip 1 using 1:(" + keep + " && " +
                mm + " >= " + low_mm + " && " + mm + " <= " + high_mm + " ? " + mm + offset_mm +
                " : NaN) with lines " + (group ? "dt 2 " : "") + "lc " +
                std::to_string(leg + 1) + " title 'leg " + std::to_string(leg + 1) +
                (group ? " encoder'" : " commanded'");
      }
    }
    return text;
  };
  script << "set terminal pngcairo noenhanced size 1200,1100\nset output "
         << output("leg_lengths.png")
         << "\nset multiplot layout 2,1 title 'leg lengths: commanded (solid) and encoder "
            "(dashed)'\nset xlabel 'time (s)'\nset ylabel 'leg length (mm)'\n"         << margins
         << "set title 'over the stroke (black: its limits, " << leg_min_m_ * 1e3 << " and "
         << leg_max_m_ * 1e3 << " mm); from homing on'\n"
         << "set yrange [" << low_mm << ":" << high_mm << "]\n"
         << "plot " << (have_homed_ ? csv + legs(mode + " ne 'off'", "") + ", " : std::string{})
         << leg_min_m_ * 1e3 << " with lines lw 2 lc rgb 'black' title 'stroke limits"
         << (have_homed_ ? "" : " (never homed: no leg lengths)") << "', " << leg_max_m_ * 1e3
         << " with lines lw 2 lc rgb 'black' notitle\n"
         << "set autoscale y\nset title 'while engaged, from the home length (scaled to the "
            "motion)'\nset ylabel 'leg length - home (mm)'\n";
  // Each leg's home length is its mid-stroke (PlatformConfig::home). gnuplot fails on a plot
  // without any point: a run that never engaged gets its axis and says so.
  const double home_leg_mm = 0.5 * (leg_min_m_ + leg_max_m_) * 1e3;
  const char* never_engaged = "set yrange [-1:1]\nplot 0 with lines lc rgb 'gray' title 'never engaged'\n";
  if (have_engaged_) {
    script << "plot " << csv << legs(mode + " eq 'engaged'", "-" + std::to_string(home_leg_mm))
           << "\n";
  } else {
    script << never_engaged;
  }
  script << "unset multiplot\n" << no_margins;

  // Per tick, as platform.csv holds it; the summary's figures are over every engaged cycle
  // and measure rotation as the angle of the relative rotation.
  const auto distance = [&](int first_column) {
    std::string sum;
    for (int axis = 0; axis < 3; ++axis) {
      sum += (axis ? "+" : "") + std::string{"($"} +
             std::to_string(PoseColumn(0, first_column + axis)) + "-$" +
             std::to_string(PoseColumn(1, first_column + axis)) + ")**2";
    }
    // Engaged rows only: homing and parking are not tracking.
    return "(" + mode + " eq 'engaged' ? sqrt(" + sum + ") : NaN)";
  };
  script << "set terminal pngcairo noenhanced size 1200,700\nset output "
         << output("tracking_error.png")
         << "\nset title 'tracking error while engaged: commanded vs encoder pose (rotation: "
            "norm of the roll, pitch, yaw differences)'\nset ylabel 'translation (mm)'\n"
         << "set y2label 'rotation (mrad)'\nset y2tics\nset autoscale y2\nset ytics nomirror\n";
  if (have_engaged_) {
    script << "plot " << csv << " skip 1 using 1:(" << distance(0)
           << "*1000) with lines title 'translation (mm)', '' skip 1 using 1:(" << distance(3)
           << "*1000) axes x1y2 with lines title 'rotation (mrad)'\n";
  } else {
    script << never_engaged;
  }
  return script.str();
}

}  // namespace teleop::master

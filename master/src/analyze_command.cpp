#include "teleop/master/analyze_command.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include "gnuplot.hpp"
#include "teleop/core/fresh_path.hpp"
#include "teleop/core/output_file.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/core/units.hpp"
#include "teleop/dynamics/inverse_dynamics.hpp"
#include "teleop/dynamics/pose_rates.hpp"
#include "teleop/master/dynamics_model.hpp"

namespace teleop::master {
namespace {

using kinematics::PoseVector;
using kinematics::Vector6d;

constexpr std::array<const char*, 6> kAxisNames{"x", "y", "z", "roll", "pitch", "yaw"};
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The pose and its first two time derivatives at one instant.
struct PoseState {
  PoseVector pose = PoseVector::Zero();
  Vector6d rate = Vector6d::Zero();
  Vector6d accel = Vector6d::Zero();
};

struct Motion {
  std::string name;
  std::string description;
  double duration_s = 0.0;
  std::function<PoseState(double)> at;
};

__attribute__((format(printf, 1, 2))) std::string Format(const char* format, ...) {
  std::array<char, 512> buffer{};
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(buffer.data(), buffer.size(), format, args);
  va_end(args);
  return buffer.data();
}

void Require(bool condition, const std::string& message) {
  if (!condition) {
    throw SetupError(message);
  }
}

Motion SineMotion(const PoseVector& home, int axis, double amplitude, double frequency_hz,
                  double cycles, std::string name, std::string description) {
  Require(std::isfinite(amplitude) && amplitude >= 0.0, name + ": amplitude must be >= 0");
  Require(std::isfinite(frequency_hz) && frequency_hz > 0.0, name + ": frequency must be > 0");
  const double omega = kTwoPi * frequency_hz;
  Motion motion{std::move(name), std::move(description), cycles / frequency_hz, {}};
  motion.at = [home, axis, amplitude, omega](double t) {
    PoseState state;
    state.pose = home;
    state.pose[axis] += amplitude * std::sin(omega * t);
    state.rate[axis] = amplitude * omega * std::cos(omega * t);
    state.accel[axis] = -amplitude * omega * omega * std::sin(omega * t);
    return state;
  };
  return motion;
}

Motion CircleMotion(const PoseVector& home, double diameter_m, double period_s, double cycles) {
  Require(std::isfinite(diameter_m) && diameter_m >= 0.0, "circle: diameter must be >= 0");
  Require(std::isfinite(period_s) && period_s > 0.0, "circle: period must be > 0");
  const double radius = 0.5 * diameter_m;
  const double omega = kTwoPi / period_s;
  Motion motion{"circle",
                Format("circle of %.0f mm diameter in the x-y plane, period %g s", diameter_m * 1e3,
                       period_s),
                cycles * period_s,
                {}};
  motion.at = [home, radius, omega](double t) {
    PoseState state;
    const double c = std::cos(omega * t);
    const double s = std::sin(omega * t);
    state.pose = home;
    state.pose[0] += radius * c;
    state.pose[1] += radius * s;
    state.rate[0] = -radius * omega * s;
    state.rate[1] = radius * omega * c;
    state.accel[0] = -radius * omega * omega * c;
    state.accel[1] = -radius * omega * omega * s;
    return state;
  };
  return motion;
}

// A rest-to-rest move of `length` (signed) with a trapezoidal speed profile: accelerate at
// `accel` up to `speed`, cruise, decelerate at `accel` (a triangle when too short to cruise).
struct TrapezoidMove {
  double start = 0.0;
  double length = 0.0;
  double accel = 0.0;
  double accel_time_s = 0.0;
  double cruise_time_s = 0.0;
  double peak_speed = 0.0;
  [[nodiscard]] double Duration() const { return 2.0 * accel_time_s + cruise_time_s; }

  static TrapezoidMove Make(double start, double length, double speed, double accel) {
    TrapezoidMove move{start, length, accel, 0.0, 0.0, 0.0};
    const double distance = std::abs(length);
    if (distance >= speed * speed / accel) {
      move.accel_time_s = speed / accel;
      move.peak_speed = speed;
      move.cruise_time_s = (distance - speed * speed / accel) / speed;
    } else {
      move.accel_time_s = std::sqrt(distance / accel);
      move.peak_speed = accel * move.accel_time_s;
    }
    return move;
  }

  // Position, speed and acceleration `t` after the move's start.
  [[nodiscard]] std::array<double, 3> At(double t) const {
    const double sign = length < 0.0 ? -1.0 : 1.0;
    const double distance = std::abs(length);
    double s = distance;
    double v = 0.0;
    double a = 0.0;
    if (t < accel_time_s) {
      s = 0.5 * accel * t * t;
      v = accel * t;
      a = accel;
    } else if (t < accel_time_s + cruise_time_s) {
      s = 0.5 * accel * accel_time_s * accel_time_s + peak_speed * (t - accel_time_s);
      v = peak_speed;
    } else if (t < Duration()) {
      const double left = Duration() - t;
      s = distance - 0.5 * accel * left * left;
      v = accel * left;
      a = -accel;
    }
    return {start + sign * s, sign * v, sign * a};
  }
};

// Table 2 on one axis: home -> +D -> -D -> home, each move at the axis' top speed and
// acceleration, so that the motion reaches all three limits of the table.
Motion EnvelopeMotion(const PlatformConfig& config, int axis) {
  const control::AxisLimits& limits = config.envelope.axes[static_cast<std::size_t>(axis)];
  const double home = config.home[axis];
  const double D = limits.displacement;
  const std::array<TrapezoidMove, 3> moves{
      TrapezoidMove::Make(home, D, limits.velocity, limits.acceleration),
      TrapezoidMove::Make(home + D, -2.0 * D, limits.velocity, limits.acceleration),
      TrapezoidMove::Make(home - D, D, limits.velocity, limits.acceleration)};
  double duration = 0.0;
  for (const TrapezoidMove& move : moves) {
    duration += move.Duration();
  }
  const bool rotation = axis >= 3;
  const double scale = rotation ? RadToDeg(1.0) : 1e3;
  const char* unit = rotation ? "deg" : "mm";
  Motion motion{
      std::string{"envelope-"} + kAxisNames[static_cast<std::size_t>(axis)],
      Format("Table 2 %s: 0 -> +%g -> -%g -> 0 %s at %g %s/s and %g %s/s^2 (trapezoidal speed)",
             kAxisNames[static_cast<std::size_t>(axis)], D * scale, D * scale, unit,
             limits.velocity * scale, unit, limits.acceleration * scale, unit),
      duration,
      {}};
  motion.at = [home_pose = config.home, axis, moves](double t) {
    PoseState state;
    state.pose = home_pose;
    double start = 0.0;
    for (std::size_t k = 0; k < moves.size(); ++k) {
      const double end = start + moves[k].Duration();
      if (t < end || k + 1 == moves.size()) {
        const std::array<double, 3> p = moves[k].At(t - start);
        state.pose[axis] = p[0];
        state.rate[axis] = p[1];
        state.accel[axis] = p[2];
        break;
      }
      start = end;
    }
    return state;
  };
  return motion;
}

std::vector<Motion> SelectMotions(const PlatformConfig& config, const AnalyzeOptions& options) {
  Require(std::isfinite(options.cycles) && options.cycles > 0.0, "--cycles must be > 0");
  const auto y_sine = [&] {
    return SineMotion(config.home, 1, options.y_amplitude_m, options.y_frequency_hz,
                      options.cycles, "y-sine",
                      Format("y sine, amplitude %g mm, %g Hz", options.y_amplitude_m * 1e3,
                             options.y_frequency_hz));
  };
  const auto roll_sine = [&] {
    return SineMotion(config.home, 3, options.roll_amplitude_rad, options.roll_frequency_hz,
                      options.cycles, "roll-sine",
                      Format("roll sine, amplitude %g deg, %g Hz",
                             RadToDeg(options.roll_amplitude_rad), options.roll_frequency_hz));
  };
  const auto circle = [&] {
    return CircleMotion(config.home, options.circle_diameter_m, options.circle_period_s,
                        options.cycles);
  };
  std::vector<Motion> motions;
  const std::string& name = options.motion;
  const bool all = name == "all";
  if (all || name == "y-sine") motions.push_back(y_sine());
  if (all || name == "roll-sine") motions.push_back(roll_sine());
  if (all || name == "circle") motions.push_back(circle());
  for (int axis = 0; axis < 6; ++axis) {
    const std::string axis_name =
        std::string{"envelope-"} + kAxisNames[static_cast<std::size_t>(axis)];
    if (all || name == "envelope" || name == axis_name) {
      motions.push_back(EnvelopeMotion(config, axis));
    }
  }
  if (motions.empty()) {
    std::string known;
    for (const std::string& motion_name : MotionNames()) {
      known += (known.empty() ? "" : ", ") + motion_name;
    }
    throw SetupError("unknown motion \"" + name + "\" (known: " + known + ")");
  }
  return motions;
}

struct LegStats {
  double peak_force_n = 0.0;  // largest |tau|
  double sum_squared_force = 0.0;
  double peak_speed_mps = 0.0;
  double peak_power_W = 0.0;  // largest |tau d_dot|
  double min_length_m = std::numeric_limits<double>::infinity();
  double max_length_m = -std::numeric_limits<double>::infinity();
};

struct MotionStats {
  std::array<LegStats, kLegCount> legs{};
  int samples = 0;
  int singular_samples = 0;
  bool within_stroke = true;
  double peak_total_power_W = -std::numeric_limits<double>::infinity();
  double min_total_power_W = std::numeric_limits<double>::infinity();
  [[nodiscard]] double RmsForce(int leg) const {
    return std::sqrt(legs[static_cast<std::size_t>(leg)].sum_squared_force / samples);
  }
  [[nodiscard]] double PeakForce() const {
    double peak = 0.0;
    for (const LegStats& leg : legs) peak = std::max(peak, leg.peak_force_n);
    return peak;
  }
  [[nodiscard]] double PeakRms() const {
    double peak = 0.0;
    for (int i = 0; i < kLegCount; ++i) peak = std::max(peak, RmsForce(i));
    return peak;
  }
  [[nodiscard]] double PeakSpeed() const {
    double peak = 0.0;
    for (const LegStats& leg : legs) peak = std::max(peak, leg.peak_speed_mps);
    return peak;
  }
  [[nodiscard]] double PeakLegPower() const {
    double peak = 0.0;
    for (const LegStats& leg : legs) peak = std::max(peak, leg.peak_power_W);
    return peak;
  }
};

// Runs inverse dynamics along the motion, writes the time series and returns the statistics.
MotionStats Analyze(const dynamics::PlatformModel& model, const Motion& motion,
                    double sample_rate_hz, const std::filesystem::path& csv_path) {
  OutputFile csv_file(csv_path, "--out");
  std::ostream& csv = csv_file.stream();
  csv << "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad";
  for (const char* column : {"length", "speed", "force", "power"}) {
    for (int i = 1; i <= kLegCount; ++i) {
      const char* unit = column[0] == 'l' ? "m" : column[0] == 's' ? "mps" : column[0] == 'f' ? "N" : "W";
      csv << ',' << column << i << '_' << unit;
    }
  }
  csv << '\n';

  MotionStats stats;
  dynamics::InverseDynamicsWorkspace workspace;
  dynamics::InverseDynamicsResult result;
  const auto sample_count = static_cast<int>(std::floor(motion.duration_s * sample_rate_hz + 1e-9)) + 1;
  for (int k = 0; k < sample_count; ++k) {
    const double t = k / sample_rate_hz;
    const PoseState state = motion.at(t);
    Vector6d V;
    Vector6d A;
    dynamics::PoseRatesToMotion(state.pose, state.rate, state.accel, V, A);
    if (dynamics::SolveInverseDynamics(model, state.pose, V, A, workspace, result) !=
        dynamics::DynamicsStatus::kOk) {
      ++stats.singular_samples;
      continue;
    }
    ++stats.samples;
    stats.within_stroke = stats.within_stroke && workspace.legs.reachable;
    const Vector6d power = result.actuator_force_n.cwiseProduct(result.leg_rates_mps);
    stats.peak_total_power_W = std::max(stats.peak_total_power_W, power.sum());
    stats.min_total_power_W = std::min(stats.min_total_power_W, power.sum());
    for (int i = 0; i < kLegCount; ++i) {
      LegStats& leg = stats.legs[static_cast<std::size_t>(i)];
      const double force = result.actuator_force_n[i];
      leg.peak_force_n = std::max(leg.peak_force_n, std::abs(force));
      leg.sum_squared_force += force * force;
      leg.peak_speed_mps = std::max(leg.peak_speed_mps, std::abs(result.leg_rates_mps[i]));
      leg.peak_power_W = std::max(leg.peak_power_W, std::abs(power[i]));
      leg.min_length_m = std::min(leg.min_length_m, result.leg_lengths_m[i]);
      leg.max_length_m = std::max(leg.max_length_m, result.leg_lengths_m[i]);
    }
    csv << Format("%.6f", t);
    for (int j = 0; j < 6; ++j) csv << Format(",%.12g", state.pose[j]);
    const std::array<const Vector6d*, 4> columns{&result.leg_lengths_m, &result.leg_rates_mps,
                                                 &result.actuator_force_n, &power};
    for (const Vector6d* column : columns) {
      for (int i = 0; i < kLegCount; ++i) csv << Format(",%.12g", (*column)[i]);
    }
    csv << '\n';
  }
  csv_file.Close();
  return stats;
}

std::filesystem::path WritePlotScript(const Motion& motion, const std::filesystem::path& dir,
                                      const Drive& drive, const std::string& load) {
  const std::filesystem::path script = dir / (motion.name + "_forces.gp");
  OutputFile script_file(script, "--out");
  std::ostream& file = script_file.stream();
  // Paths relative to the script's directory are not what gnuplot uses (it uses its working
  // directory), so the script names the files in full.
  const std::string csv = std::filesystem::absolute(dir / (motion.name + ".csv")).string();
  const std::string png = std::filesystem::absolute(dir / (motion.name + "_forces.png")).string();
  file << "# Generated by teleop-master analyze: the six actuator forces of " << motion.name
       << ".\n"
       << "set terminal pngcairo size 1100,650 noenhanced\n"
       << "set output '" << png << "'\n"
       << "set datafile separator ','\n"
       // Double quotes: gnuplot expands the \n in them to a line break.
       << "set title \"" << motion.description << "\\n" << load
       << Format("; drives: rated thrust %.0f N, peak %.0f N", drive.RatedThrust_n(),
                 drive.PeakThrust_n())
       << "\"\n"
       << "set xlabel 'time (s)'\nset ylabel 'actuator force (N), + pushes the legs apart'\n"
       << "set grid\nset key outside right\n"
       // Columns: t, 6 pose, 6 lengths, 6 speeds, then the 6 forces from column 20.
       << "plot for [i=1:6] '" << csv
       // Mirror-image legs often carry the same force: dashes keep both lines visible.
       << "' using 1:(column(19+i)) skip 1 with lines lw 2 dt i title sprintf('leg %d', i)\n";
  script_file.Close();
  return script;
}

const char* Verdict(bool ok) { return ok ? "ok" : "EXCEEDED"; }

}  // namespace

std::vector<std::string> MotionNames() {
  std::vector<std::string> names{"y-sine", "roll-sine", "circle"};
  for (const char* axis : kAxisNames) {
    names.push_back(std::string{"envelope-"} + axis);
  }
  names.emplace_back("envelope");
  names.emplace_back("all");
  return names;
}

int RunAnalyzeCommand(const PlatformConfig& config, const AnalyzeOptions& options,
                      std::ostream& out) {
  Require(std::isfinite(options.sample_rate_hz) && options.sample_rate_hz > 0.0,
          "--rate must be > 0");
  Require(std::isfinite(options.payload_kg) && options.payload_kg >= 0.0,
          "--payload-kg must be >= 0");
  Require(std::isfinite(options.payload_height_m), "--payload-height must be finite");
  const std::vector<Motion> motions = SelectMotions(config, options);

  dynamics::PlatformModel model = MakeDynamicsModel(config);
  dynamics::AddRigidPayload(model, options.payload_kg, {0.0, 0.0, options.payload_height_m},
                            Eigen::Matrix3d::Zero());

  CreateOutputFolder(options.output_dir, "output folder", "--out");
  OutputFile summary_file(options.output_dir / "summary.csv", "--out");
  std::ostream& summary = summary_file.stream();
  summary << "motion,duration_s,samples,singular_samples,peak_force_n,peak_rms_force_n,"
             "peak_leg_speed_mps,peak_leg_power_W,peak_total_power_W,within_stroke,"
             "peak_thrust_n,rated_thrust_n,top_leg_speed_mps,peak_ok,rms_ok,speed_ok,can_follow\n";

  const Drive& drive = config.drive;
  const double peak_thrust = drive.PeakThrust_n();
  const double rated_thrust = drive.RatedThrust_n();
  const double top_speed = drive.top_leg_speed_mps;
  std::string load = Format("platform %g kg", config.platform.mass_kg);
  if (options.payload_kg > 0.0) {
    load += Format(" + payload %g kg at %g m above the platform centre", options.payload_kg,
                   options.payload_height_m);
  }
  out << "Inverse dynamics at " << Format("%g", options.sample_rate_hz) << " Hz; " << load
      << Format("; drives: rated thrust %.1f N, peak %.1f N, top leg speed %.3f m/s\n",
                rated_thrust, peak_thrust, top_speed);

  int status = 0;
  bool some_motion_exceeds = false;
  bool gnuplot_missing_reported = false;
  for (const Motion& motion : motions) {
    const MotionStats stats =
        Analyze(model, motion, options.sample_rate_hz, options.output_dir / (motion.name + ".csv"));
    out << "\n== " << motion.name << ": " << motion.description
        << Format(", %.3f s, %d samples\n", motion.duration_s, stats.samples + stats.singular_samples);
    if (stats.singular_samples > 0) {
      out << Format("   %d samples at singular poses were skipped\n", stats.singular_samples);
      status = 1;
    }
    if (stats.samples == 0) {
      continue;
    }
    out << "leg   peak |F| N   RMS F N   peak |v| m/s   peak |P| W   length min..max m\n";
    for (int i = 0; i < kLegCount; ++i) {
      const LegStats& leg = stats.legs[static_cast<std::size_t>(i)];
      out << Format("%-3d  %10.2f  %9.2f  %13.4f  %11.2f   %.4f..%.4f\n", i + 1, leg.peak_force_n,
                    stats.RmsForce(i), leg.peak_speed_mps, leg.peak_power_W, leg.min_length_m,
                    leg.max_length_m);
    }
    const bool peak_ok = stats.PeakForce() <= peak_thrust;
    const bool rms_ok = stats.PeakRms() <= rated_thrust;
    const bool speed_ok = stats.PeakSpeed() <= top_speed;
    const bool can_follow = peak_ok && rms_ok && speed_ok && stats.within_stroke;
    some_motion_exceeds = some_motion_exceeds || !can_follow;
    out << Format("peak force  %8.2f N    vs peak thrust  %7.1f N    %s\n", stats.PeakForce(),
                  peak_thrust, Verdict(peak_ok))
        << Format("RMS force   %8.2f N    vs rated thrust %7.1f N    %s\n", stats.PeakRms(),
                  rated_thrust, Verdict(rms_ok))
        << Format("leg speed   %8.4f m/s  vs top leg speed %6.3f m/s  %s\n", stats.PeakSpeed(),
                  top_speed, Verdict(speed_ok))
        << Format("legs within stroke [%.3f, %.3f] m: %s\n", config.actuators.min_length_m,
                  config.actuators.max_length_m, stats.within_stroke ? "yes" : "NO")
        << Format("mechanical power: peak per leg %.2f W; all legs %.2f W delivered, %.2f W "
                  "absorbed at most\n",
                  stats.PeakLegPower(), stats.peak_total_power_W,
                  std::max(0.0, -stats.min_total_power_W))
        << "=> the drives " << (can_follow ? "can" : "CANNOT") << " follow this motion\n";
    summary << motion.name << Format(",%.6f,%d,%d,%.6f,%.6f,%.6f,%.6f,%.6f,", motion.duration_s,
                                     stats.samples, stats.singular_samples, stats.PeakForce(),
                                     stats.PeakRms(), stats.PeakSpeed(), stats.PeakLegPower(),
                                     stats.peak_total_power_W)
            << (stats.within_stroke ? "true" : "false")
            << Format(",%.6f,%.6f,%.6f,", peak_thrust, rated_thrust, top_speed)
            << (peak_ok ? "true" : "false") << ',' << (rms_ok ? "true" : "false") << ','
            << (speed_ok ? "true" : "false") << ',' << (can_follow ? "true" : "false") << '\n';

    if (!options.gnuplot.empty() && !gnuplot_missing_reported) {
      const std::filesystem::path script = WritePlotScript(motion, options.output_dir, drive, load);
      const std::string plot_error = RunGnuplot(options.gnuplot, script);
      if (plot_error.empty()) {
        out << "plot: " << (options.output_dir / (motion.name + "_forces.png")).string() << '\n';
      } else {
        out << "no plot: " << plot_error << "; the CSV files are written\n";
        gnuplot_missing_reported = true;
      }
    }
  }
  summary_file.Close();
  out << "\nCSV: " << options.output_dir.string() << "/summary.csv and <motion>.csv\n";
  // The answer "no" in the status too, unless some motion could not even be analysed.
  if (status == 0 && some_motion_exceeds) status = kAnalyzeExitCannotFollow;
  return status;
}

}  // namespace teleop::master

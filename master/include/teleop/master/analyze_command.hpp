#pragma once
// `teleop-master analyze --motion NAME`: the actuator forces of the thesis' test motions
// (chapter 5) and of the Table 2 envelope, by inverse dynamics, against what the drives of the
// configuration can give.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "teleop/master/platform_config.hpp"

namespace teleop::master {

/// Motion parameters and outputs. Defaults are the ones common/dynamics/README.md documents;
/// the test motions default to the same parameters as `teleop-master run` (RunOptions).
struct AnalyzeOptions {
  /// One of MotionNames(): y-sine, roll-sine, circle, envelope-x ... envelope-yaw, envelope
  /// (the six envelope axes) or all.
  std::string motion = "all";
  /// Where the CSV files, the gnuplot scripts and the PNG plots go (created if missing).
  std::filesystem::path output_dir = "analysis";
  double sample_rate_hz = 1000.0;
  /// Periods of each periodic motion (sines, circle).
  double cycles = 2.0;
  /// y(t) = amplitude sin(2 pi f t) about home.
  double y_amplitude_m = 0.05;
  double y_frequency_hz = 0.5;
  /// roll(t) = amplitude sin(2 pi f t) about home.
  double roll_amplitude_rad = 0.17453292519943295;  // 10 deg
  double roll_frequency_hz = 0.25;
  /// x = r cos(2 pi t / T), y = r sin(2 pi t / T) about home, r = diameter / 2.
  double circle_diameter_m = 0.2;
  double circle_period_s = 10.0;
  /// A rigid point mass riding on the platform (a seated operator), at this height above B's
  /// origin along B's z axis; 0 kg for the bare platform of Table 1.
  double payload_kg = 0.0;
  double payload_height_m = 0.3;
  /// Make the PNG plots with this gnuplot executable (looked up in PATH); empty: no plots.
  std::string gnuplot = "gnuplot";
};

/// The names accepted by AnalyzeOptions::motion.
[[nodiscard]] std::vector<std::string> MotionNames();

/// Runs the analysis: for each motion a table on `out`, `<motion>.csv` (the time series),
/// `<motion>_forces.gp` and `<motion>_forces.png` (the six leg forces over time) in the output
/// directory, and `summary.csv` with one row per motion. Throws SetupError for an unknown
/// motion, a bad parameter or a file that cannot be created, OutputError when one cannot be written in full (a full disk). A missing
/// gnuplot is reported on `out`; the CSV files are still written. Returns 0 when the drives
/// can follow every motion, 1 when some motion met a singular pose, else
/// kAnalyzeExitCannotFollow (3) when the drives cannot follow some motion.
inline constexpr int kAnalyzeExitCannotFollow = 3;

int RunAnalyzeCommand(const PlatformConfig& config, const AnalyzeOptions& options,
                      std::ostream& out);

}  // namespace teleop::master

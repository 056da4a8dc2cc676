#include "teleop/master/platform_run.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <stdexcept>

#include <pthread.h>
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "gnuplot.hpp"
#include "teleop/core/fresh_path.hpp"
#include "teleop/core/output_file.hpp"
#include "teleop/core/realtime_priority.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/core/units.hpp"
#include "teleop/master/hw/can_adc_potentiometers.hpp"
#include "teleop/master/hw/canopen_leg_drives.hpp"
#include "teleop/master/hw/simulated_platform.hpp"
#include "teleop/master/platform_controller.hpp"
#include "teleop/master/platform_rig.hpp"
#include "teleop/master/platform_setup.hpp"

namespace teleop::master {
namespace {

using kinematics::PoseVector;

constexpr double kSettleTimeout_s = 30.0;
constexpr double kCircleApproach_s = 2.0;

// The test motions of thesis chapter 5 (and the step of Fig. 4.10), about home, at time t
// after engaging.
PoseVector TestMotionPose(const RunOptions& options, const PoseVector& home, double t_s) {
  PoseVector pose = home;
  if (options.motion == "y-sine") {
    pose[1] += options.y_amplitude_m * std::sin(2 * std::numbers::pi * options.y_frequency_hz * t_s);
  } else if (options.motion == "roll-sine") {
    pose[3] += options.roll_amplitude_rad *
               std::sin(2 * std::numbers::pi * options.roll_frequency_hz * t_s);
  } else if (options.motion == "circle") {
    // The circle is centred on home, inside Table 2's +-125 mm. It is entered from home by a
    // smooth move out to its start point (radius, 0) over kCircleApproach_s, then drawn
    // counter-clockwise.
    const double radius_m = 0.5 * options.circle_diameter_m;
    if (t_s < kCircleApproach_s) {
      pose[0] += radius_m * 0.5 * (1.0 - std::cos(std::numbers::pi * t_s / kCircleApproach_s));
    } else {
      const double angle = 2 * std::numbers::pi * (t_s - kCircleApproach_s) / options.circle_period_s;
      pose[0] += radius_m * std::cos(angle);
      pose[1] += radius_m * std::sin(angle);
    }
  } else if (options.motion == "step") {
    pose[2] += t_s >= 0.5 ? options.step_height_m : 0.0;
  } else {
    throw SetupError("unknown motion '" + options.motion +
                     "' (y-sine, roll-sine, circle, step)");
  }
  return pose;
}

void InjectFault(const RunOptions& options, hw::SimulatedPlatform& plant) {
  const int leg = options.fault_leg;
  if (options.fault == "stuck-leg") {
    plant.InjectFault(hw::SimulatedFault::kStuckLeg, leg);
  } else if (options.fault == "encoder-stop") {
    plant.InjectFault(hw::SimulatedFault::kEncoderStopped, leg);
  } else if (options.fault == "pot-dropout") {
    plant.InjectFault(hw::SimulatedFault::kPotentiometerDropout, leg);
  } else if (options.fault == "pot-jump") {
    plant.InjectFault(hw::SimulatedFault::kPotentiometerJump, leg, 0.02);
  } else if (options.fault == "drive-fault") {
    plant.InjectFault(hw::SimulatedFault::kDriveFault, leg);
  }
}

void CheckOptions(const RunOptions& options) {
  (void)TestMotionPose(options, PoseVector::Zero(), 0.0);
  const std::array<std::string, 7> faults{"none",        "stuck-leg",   "encoder-stop",
                                          "pot-dropout", "pot-jump",    "drive-fault",
                                          "stale-setpoint"};
  if (std::find(faults.begin(), faults.end(), options.fault) == faults.end()) {
    throw SetupError("unknown fault '" + options.fault + "'");
  }
  if (options.feedback != "encoder" && options.feedback != "pot") {
    throw SetupError("unknown feedback '" + options.feedback + "' (encoder, pot)");
  }
  if (!(options.duration_s > 0.0) || options.duration_s > 3600.0) {
    throw SetupError("--duration must be in (0, 3600] s");
  }
  if (options.fault_leg < 0 || options.fault_leg > 5) {
    throw SetupError("--fault-leg must be 0..5");
  }
}

void WriteVector(std::ostream& csv, const kinematics::Vector6d& vector) {
  for (int i = 0; i < 6; ++i) {
    csv << ',' << vector[i];
  }
}

void WriteCsvHeader(std::ostream& csv) {
  csv << "t_s,mode,faults";
  const char* axes[6] = {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"};
  for (const char* group : {"cmd", "enc", "pot", "true"}) {
    for (const char* axis : axes) {
      csv << ',' << group << '_' << axis;
    }
  }
  for (const char* group : {"leg_cmd", "leg_enc", "leg_pot"}) {
    for (int i = 1; i <= 6; ++i) {
      csv << ',' << group << i << "_m";
    }
  }
  for (int i = 1; i <= 6; ++i) {
    csv << ",vel_cmd" << i << "_mps";
  }
  for (int i = 1; i <= 6; ++i) {
    csv << ",force_ff" << i << "_n";
  }
  csv << '\n';
}

// Column numbers (1-based, as gnuplot counts) of the CSV above.
int PoseColumn(int group, int axis) { return 4 + 6 * group + axis; }
int LegColumn(int group, int leg) { return 28 + 6 * group + leg; }

std::string WritePlots(const RunOptions& options, const std::filesystem::path& dir,
                       const std::filesystem::path& csv_path) {
  const std::filesystem::path script_path = dir / "plots.gp";
  OutputFile script_file(script_path, "plots.gp");
  std::ostream& script = script_file.stream();
  const std::string csv = std::filesystem::absolute(csv_path).string();
  const std::string out = std::filesystem::absolute(dir).string();
  script << "# Generated by teleop-master run (" << options.motion << ", " << options.feedback
         << " feedback)\n"
         << "set datafile separator ','\nset terminal pngcairo size 1000,600\n"
         << "set key outside right\nset grid\nset xlabel 'time (s)'\n";
  // Each moving axis: commanded, encoder, potentiometer (thesis Fig. 5.1-5.8 style).
  struct Axis {
    int index;
    const char* name;
    double scale;
    const char* unit;
  };
  std::vector<Axis> axes;
  if (options.motion == "y-sine") {
    axes = {{1, "y", 1000, "mm"}};
  } else if (options.motion == "roll-sine") {
    axes = {{3, "roll", RadToDeg(1.0), "deg"}};
  } else if (options.motion == "circle") {
    axes = {{0, "x", 1000, "mm"}, {1, "y", 1000, "mm"}};
  } else {
    axes = {{2, "z", 1000, "mm"}};
  }
  for (const Axis& axis : axes) {
    script << "set output '" << out << "/pose_" << axis.name << ".png'\n"
           << "set title '" << options.motion << ": " << axis.name << " commanded and measured ("
           << options.feedback << " feedback)'\nset ylabel '" << axis.name << " (" << axis.unit
           << ")'\n"
           << "plot '" << csv << "' skip 1 using 1:($" << PoseColumn(0, axis.index) << "*"
           << axis.scale << ") with lines title 'commanded', '' skip 1 using 1:($"
           << PoseColumn(1, axis.index) << "*" << axis.scale
           << ") with lines title 'encoder', '' skip 1 using 1:($" << PoseColumn(2, axis.index)
           << "*" << axis.scale << ") with lines title 'potentiometers'\n";
  }
  // Position error of each measurement and of the truth against the command.
  const auto error = [](int group) {
    std::string e = "sqrt(";
    for (int axis = 0; axis < 3; ++axis) {
      const std::string d = "($" + std::to_string(PoseColumn(group, axis)) + "-$" +
                            std::to_string(PoseColumn(0, axis)) + ")";
      e += (axis ? "+" : "") + d + "**2";
    }
    return e + ")*1000";
  };
  script << "set output '" << out << "/error.png'\nset title '" << options.motion
         << ": position error against the command'\nset ylabel 'error (mm)'\n"
         << "plot '" << csv << "' skip 1 using 1:(" << error(3)
         << ") with lines title 'true pose', '' skip 1 using 1:(" << error(1)
         << ") with lines title 'encoder pose', '' skip 1 using 1:(" << error(2)
         << ") with lines title 'potentiometer pose'\n";
  if (options.motion == "circle") {
    script << "set output '" << out << "/circle_xy.png'\nset size ratio -1\n"
           << "set title 'circle: x-y trace'\nset xlabel 'x (mm)'\nset ylabel 'y (mm)'\n"
           // The noisy potentiometer trace first, so that the others stay visible on it.
           << "plot '" << csv << "' skip 1 using ($" << PoseColumn(2, 0) << "*1000):($"
           << PoseColumn(2, 1) << "*1000) with lines title 'potentiometers', '' skip 1 using ($"
           << PoseColumn(1, 0) << "*1000):($" << PoseColumn(1, 1)
           << "*1000) with lines title 'encoder', '' skip 1 using ($" << PoseColumn(0, 0)
           << "*1000):($" << PoseColumn(0, 1) << "*1000) with lines title 'commanded'\n"
           << "set size noratio\nset xlabel 'time (s)'\n";
  }
  if (options.motion == "step") {
    script << "set output '" << out << "/step_leg1.png'\nset title 'step: leg 1 closed loop'\n"
           << "set ylabel 'leg 1 length (mm)'\nplot '" << csv << "' skip 1 using 1:($"
           << LegColumn(0, 0) << "*1000) with lines title 'setpoint', '' skip 1 using 1:($"
           << LegColumn(1, 0) << "*1000) with lines title 'encoder'\n";
  }
  script_file.Close();
  return RunGnuplot(options.gnuplot, script_path);
}


// What an experiment runs on: the rig's interfaces, and who moves time on.
class ExperimentRig {
 public:
  explicit ExperimentRig(PlatformRig& rig) : rig_(rig) {}
  virtual ~ExperimentRig() = default;
  ExperimentRig(const ExperimentRig&) = delete;
  ExperimentRig& operator=(const ExperimentRig&) = delete;
  hw::LegDrives& drives() noexcept { return rig_.drives(); }
  hw::Potentiometers& potentiometers() noexcept { return rig_.potentiometers(); }
  /// Ends a controller cycle at loop time `t_s` (the rig's FinishCycle, then the pacing).
  /// Returns the next cycle's loop time (s).
  virtual double EndCycle(double t_s) noexcept = 0;
  /// Consecutive cycles that ended after their deadline (0 in simulated time).
  [[nodiscard]] virtual int overrun_streak() const noexcept { return 0; }
  [[nodiscard]] int enable_grace_cycles() const noexcept { return rig_.enable_grace_cycles(); }
  /// The truth of the pose and legs at the controller's last read, where there is one.
  [[nodiscard]] bool has_truth() const noexcept { return rig_.simulation() != nullptr; }
  [[nodiscard]] PoseVector TruePose() const noexcept { return rig_.simulation()->true_pose(); }
  [[nodiscard]] kinematics::LegLengths TrueLegLengths() const noexcept {
    return rig_.simulation()->true_leg_lengths_m();
  }
  void InjectFault(const RunOptions& options) {
    if (rig_.simulation() != nullptr) {
      master::InjectFault(options, *rig_.simulation());
    }
  }

 protected:
  PlatformRig& rig_;
};

// Simulated time: each cycle advances the plant by a period, as fast as it computes.
class SimulatedTime final : public ExperimentRig {
 public:
  using ExperimentRig::ExperimentRig;
  double EndCycle(double t_s) noexcept override {
    rig_.FinishCycle();
    return t_s + rig_.period_s();
  }
};

// Real time on real hardware: each cycle ends with the rig's FinishCycle (on CANopen the
// RPDOs and the SYNC), then sleeps to the next absolute deadline on CLOCK_MONOTONIC. A late
// cycle counts an overrun and the deadlines it missed are skipped.
class RealTime final : public ExperimentRig {
 public:
  explicit RealTime(PlatformRig& rig)
      : ExperimentRig(rig),
        period_(std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::duration<double>(rig.period_s()))),
        next_deadline_(Now()) {}

  double EndCycle(double t_s) noexcept override {
    rig_.FinishCycle();
    next_deadline_ += period_;
    auto now = Now();
    if (now > next_deadline_) {
      ++overruns_;
      ++streak_;
      // Skip the deadlines already missed rather than run them back to back.
      const auto behind = (now - next_deadline_) / period_;
      next_deadline_ += (behind + 1) * period_;
    } else {
      streak_ = 0;
    }
    timespec deadline{};
    deadline.tv_sec = static_cast<time_t>(next_deadline_.count() / 1'000'000'000);
    deadline.tv_nsec = static_cast<long>(next_deadline_.count() % 1'000'000'000);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
    }
    lateness_max_ = std::max(lateness_max_, Now() - next_deadline_);
    // Loop time counts SYNC periods, the time of the drives and of the emulator's physics: a
    // late cycle is counted above, and the motion goes on from where the platform is.
    return t_s + rig_.period_s();
  }
  [[nodiscard]] int overrun_streak() const noexcept override { return streak_; }
  [[nodiscard]] std::uint64_t overruns() const noexcept { return overruns_; }
  [[nodiscard]] double lateness_max_s() const noexcept {
    return std::chrono::duration<double>(lateness_max_).count();
  }

 private:
  static std::chrono::nanoseconds Now() noexcept {
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    return std::chrono::seconds{now.tv_sec} + std::chrono::nanoseconds{now.tv_nsec};
  }

  std::chrono::nanoseconds period_;
  std::chrono::nanoseconds next_deadline_;
  std::uint64_t overruns_ = 0;
  int streak_ = 0;
  std::chrono::nanoseconds lateness_max_{0};
};

// SCHED_FIFO and locked memory for the real-time run, or a warning saying what was refused.
std::string RequestRealtime(int priority) {
  std::string warning;
  if (priority > 0) {
    if (const std::string refusal = SetFifoPriority(pthread_self(), priority); !refusal.empty()) {
      warning += "SCHED_FIFO " + std::to_string(priority) + " refused (" + refusal + "); ";
    }
    if (const std::string refusal = LockProcessMemory(); !refusal.empty()) {
      warning += "mlockall refused (" + refusal + "); ";
    }
  }
  return warning;
}

// `log`, when given, gets a line when the platform has homed and engages (between two
// cycles: a real-time run's observers learn when the motion starts). A CSV that fails (a full
// disk) does not stop the platform: the run goes on to park, says so once on `warnings`,
// and summary.output_error says what was lost.
RunSummary RunExperiment(const PlatformConfig& config, const RunOptions& options,
                         ExperimentRig& rig, double first_cycle_s, std::ostream* log,
                         std::ostream& warnings) {
  PlatformControllerConfig controller_config = MakeControllerConfig(config);
  controller_config.safety.enable_grace_cycles = rig.enable_grace_cycles();
  PlatformController controller(controller_config, rig.drives(), rig.potentiometers());

  std::optional<OutputFile> csv_file;
  std::filesystem::path csv_path;
  if (!options.out_dir.empty()) {
    CreateOutputFolder(options.out_dir, "run folder", "--out");
    csv_path = options.out_dir / (options.motion + ".csv");
    csv_file.emplace(csv_path, "--out");
    csv_file->stream().precision(10);
    WriteCsvHeader(csv_file->stream());
  }
  bool csv_failure_reported = false;

  RunSummary summary;
  summary.out_dir = options.out_dir;
  if (!rig.has_truth()) {
    summary.tracking_reference = "encoder pose";
  }
  bool legs_seen = false;
  double t_s = first_cycle_s;
  // The truth at the instant the controller reads its sensors, which is what its commanded
  // pose and measurements of that cycle are compared with. Without a simulation it is the
  // encoder pose of that read.
  PoseVector truth = rig.has_truth() ? rig.TruePose() : config.home;
  const auto step = [&](bool record) {
    if (rig.has_truth()) {
      truth = rig.TruePose();
    }
    controller.Step(t_s);
    const PlatformStatus& status = controller.status();
    if (!rig.has_truth()) {
      truth = status.X_AB_encoder;
    }
    if (status.faults != kFaultNone && summary.first_fault_s < 0.0) {
      summary.first_fault_s = t_s;
    }
    t_s = rig.EndCycle(t_s);
    controller.ReportOverrunStreak(rig.overrun_streak(), config.controller.overrun_streak_limit);
    const kinematics::LegLengths legs =
        rig.has_truth() ? rig.TrueLegLengths() : status.leg_length_encoder_m;
    // Without a simulation the legs are known once homing has related the encoders to them.
    if (rig.has_truth() || status.mode != PlatformMode::kOff) {
      if (!legs_seen && (rig.has_truth() || status.mode != PlatformMode::kHoming)) {
        summary.min_leg_length_m = legs.minCoeff();
        summary.max_leg_length_m = legs.maxCoeff();
        legs_seen = true;
      } else if (legs_seen) {
        summary.min_leg_length_m = std::min(summary.min_leg_length_m, legs.minCoeff());
        summary.max_leg_length_m = std::max(summary.max_leg_length_m, legs.maxCoeff());
      }
    }
    if (record && csv_file) {
      std::ostream& csv = csv_file->stream();
      csv << t_s << ',' << static_cast<int>(status.mode) << ',' << status.faults;
      WriteVector(csv, status.X_AB_commanded);
      WriteVector(csv, status.X_AB_encoder);
      WriteVector(csv, status.X_AB_potentiometer);
      WriteVector(csv, truth);
      WriteVector(csv, status.leg_length_commanded_m);
      WriteVector(csv, status.leg_length_encoder_m);
      WriteVector(csv, status.potentiometer_length_m);
      WriteVector(csv, status.velocity_commands_mps);
      WriteVector(csv, status.actuator_force_n);
      csv << '\n';
      if (csv_file->failed() && !csv_failure_reported) {
        warnings << "teleop-master run: warning: " << csv_file->error()
                 << "; the run goes on to park, later rows are counted as lost" << std::endl;
        csv_failure_reported = true;
      }
    }
  };
  if (rig.has_truth()) {
    summary.min_leg_length_m = rig.TrueLegLengths().minCoeff();
    summary.max_leg_length_m = rig.TrueLegLengths().maxCoeff();
    legs_seen = true;
  }

  // Home, and park at home.
  controller.RequestStart();
  const double home_start_s = t_s;
  while (t_s - home_start_s < kSettleTimeout_s &&
         !(controller.status().mode == PlatformMode::kParked && controller.status().cycle > 1)) {
    step(false);
  }
  summary.homed = controller.status().mode == PlatformMode::kParked &&
                  controller.status().faults == kFaultNone;
  if (!summary.homed) {
    summary.faults = controller.status().faults;
    summary.cycles = controller.status().cycle;
    return summary;
  }

  // Follow the motion.
  controller.RequestEngage();
  if (log != nullptr) {
    *log << "teleop-master: homed and parked at " << t_s << " s, engaging" << std::endl;
  }
  const double t0_s = t_s;
  double position_error_sum = 0.0;
  double rotation_error_sum = 0.0;
  double encoder_error_sum = 0.0;
  double pot_error_sum = 0.0;
  long samples = 0;
  bool fault_injected = false;
  double fault_time_s = -1.0;
  const bool inject = options.fault != "none";
  while (t_s - t0_s < options.duration_s) {
    const double motion_t_s = t_s - t0_s;
    if (inject && !fault_injected && motion_t_s >= options.fault_time_s) {
      rig.InjectFault(options);
      fault_injected = true;
      fault_time_s = t_s;
    }
    const bool source_alive = !(fault_injected && options.fault == "stale-setpoint");
    if (source_alive) {
      controller.SetPoseRequest(TestMotionPose(options, config.home, motion_t_s), t_s);
    }
    step(true);
    const PlatformStatus& status = controller.status();
    if (status.mode == PlatformMode::kEngaged) {
      summary.engaged = true;
      const double position_error_m = (truth.head<3>() - status.X_AB_commanded.head<3>()).norm();
      const double rotation_error_rad =
          (truth.tail<3>() - status.X_AB_commanded.tail<3>()).cwiseAbs().maxCoeff();
      const double pot_error_m = (status.X_AB_potentiometer.head<3>() - truth.head<3>()).norm();
      position_error_sum += position_error_m * position_error_m;
      rotation_error_sum += rotation_error_rad * rotation_error_rad;
      encoder_error_sum += (status.X_AB_encoder.head<3>() - truth.head<3>()).squaredNorm();
      pot_error_sum += pot_error_m * pot_error_m;
      summary.max_position_error_m = std::max(summary.max_position_error_m, position_error_m);
      summary.max_rotation_error_rad = std::max(summary.max_rotation_error_rad, rotation_error_rad);
      summary.max_potentiometer_pose_error_m =
          std::max(summary.max_potentiometer_pose_error_m, pot_error_m);
      ++samples;
    }
    // A fault ends the motion once the platform has come to rest (held, or parked at home).
    if (status.faults != kFaultNone && status.mode == PlatformMode::kParked) {
      break;
    }
  }
  if (samples > 0) {
    const auto n = static_cast<double>(samples);
    summary.rms_position_error_m = std::sqrt(position_error_sum / n);
    summary.rms_rotation_error_rad = std::sqrt(rotation_error_sum / n);
    summary.rms_encoder_pose_error_m = std::sqrt(encoder_error_sum / n);
    summary.rms_potentiometer_pose_error_m = std::sqrt(pot_error_sum / n);
  }

  // Park.
  controller.RequestPark();
  const double park_start_s = t_s;
  while (t_s - park_start_s < kSettleTimeout_s && controller.status().mode != PlatformMode::kParked) {
    step(true);
  }
  summary.parked_at_end = controller.status().mode == PlatformMode::kParked;
  if (fault_injected && summary.parked_at_end) {
    summary.fault_to_parked_s = t_s - fault_time_s;
  }
  summary.faults = controller.status().faults;
  summary.cycles = controller.status().cycle;
  if (csv_file) {
    if (!csv_file->TryClose()) {
      summary.output_error =
          csv_file->error() + ": " + std::to_string(csv_file->lost_rows()) + " rows lost";
      return summary;
    }
    try {
      summary.plot_error = WritePlots(options, options.out_dir, csv_path);
    } catch (const std::exception& error) {
      // Creating or writing plots.gp: the run is over, its folder incomplete.
      summary.output_error = error.what();
    }
  }
  return summary;
}

}  // namespace

RunSummary RunPlatformExperiment(const PlatformConfig& config, const RunOptions& options) {
  std::ostringstream log;
  return RunPlatformExperiment(config, PlatformHardwareConfig{}, options, log);
}

RunSummary RunPlatformExperiment(const PlatformConfig& base_config,
                                 const PlatformHardwareConfig& hardware,
                                 const RunOptions& options_in, std::ostream& log) {
  CheckOptions(options_in);
  // A run folder that holds an earlier run is kept: this run goes to a new, timestamped one.
  // An empty folder (one made for the run, as mktemp -d does) has nothing to lose.
  RunOptions options = options_in;
  if (!options.out_dir.empty()) {
    std::error_code error;
    const bool holds_files = std::filesystem::exists(options.out_dir, error) &&
                             !std::filesystem::is_empty(options.out_dir, error);
    if (holds_files) {
      options.out_dir = FreshPath(options.out_dir, std::chrono::system_clock::now());
      log << "teleop-master run: run folder " << options_in.out_dir.string()
                << " holds an earlier run: writing " << options.out_dir.string() << " instead"
                << std::endl;
    }
  }
  const bool simulated = hardware.drives == DrivesKind::kSimulated;
  if (!simulated && options.fault != "none") {
    throw SetupError(
        "--fault injects into the simulated platform; on the CANopen drives faults come from the "
        "drives (teleop-drive-emulator --fault)");
  }
  if (!simulated && options.ideal_sensors) {
    throw SetupError(
        "--ideal-sensors is a setting of the simulated potentiometers (teleop-drive-emulator "
        "--ideal-sensors)");
  }
  PlatformConfig config = ConfigForHardware(base_config, hardware);
  config.controller.potentiometer_feedback = options.feedback == "pot";
  // The platform powers up resting 50 mm below home (legs shortened), as it sits when off.
  PoseVector rest = config.home;
  rest[2] -= 0.05;
  PlatformRig rig(config, hardware, rest, options.ideal_sensors);
  if (simulated) {
    // On the simulated drives the run is in simulated time (as fast as it computes).
    rig.Start(log);
    SimulatedTime time(rig);
    return RunExperiment(config, options, time, 0.0, nullptr, log);
  }
  if (const std::string warning = RequestRealtime(options.fifo_priority); !warning.empty()) {
    log << "teleop-master: warning: " << warning << "the loop runs at normal priority"
        << std::endl;
  }
  rig.Start(log);
  // Loop time 0 is now: the first cycle's deadline.
  RealTime time(rig);
  const double unix_at_start_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  RunSummary summary = RunExperiment(config, options, time, 0.0, &log, log);
  summary.loop_period_s = rig.period_s();
  summary.overruns = time.overruns();
  summary.start_lateness_max_s = time.lateness_max_s();
  summary.hardware_faults = rig.Faults();
  if (summary.first_fault_s >= 0.0) {
    summary.first_fault_unix_s = unix_at_start_s + summary.first_fault_s;
  }
  return summary;
}

int RunRunCommand(const PlatformConfig& config, const PlatformHardwareConfig& hardware,
                  const RunOptions& options, std::ostream& out) {
  const RunSummary summary = RunPlatformExperiment(config, hardware, options, out);
  out << "motion " << options.motion << ", " << options.feedback << " feedback, "
      << options.duration_s << " s" << (options.fault != "none" ? ", fault " + options.fault : "")
      << (hardware.drives == DrivesKind::kCanopen ? ", canopen drives" : ", simulated drives")
      << "\n";
  out << "  homed: " << (summary.homed ? "yes" : "no")
      << ", engaged: " << (summary.engaged ? "yes" : "no")
      << ", parked at the end: " << (summary.parked_at_end ? "yes" : "no") << "\n";
  out << "  tracking (" << summary.tracking_reference << " vs command): position RMS "
      << summary.rms_position_error_m * 1000 << " mm, max " << summary.max_position_error_m * 1000
      << " mm; rotation RMS " << RadToDeg(summary.rms_rotation_error_rad) << " deg, max "
      << RadToDeg(summary.max_rotation_error_rad) << " deg\n";
  if (summary.tracking_reference == "true pose") {
    out << "  measurement (vs true pose): encoder RMS " << summary.rms_encoder_pose_error_m * 1000
        << " mm; potentiometers RMS " << summary.rms_potentiometer_pose_error_m * 1000
        << " mm, max " << summary.max_potentiometer_pose_error_m * 1000 << " mm\n";
  } else {
    out << "  potentiometers vs encoder pose: RMS " << summary.rms_potentiometer_pose_error_m * 1000
        << " mm, max " << summary.max_potentiometer_pose_error_m * 1000 << " mm\n";
  }
  out << "  leg lengths stayed in [" << summary.min_leg_length_m << ", "
      << summary.max_leg_length_m << "] m\n";
  if (summary.loop_period_s > 0.0) {
    out << "  loop: period " << summary.loop_period_s * 1000 << " ms (the SYNC period), "
        << summary.cycles << " cycles, " << summary.overruns << " overruns, start lateness max "
        << summary.start_lateness_max_s * 1000 << " ms\n";
  }
  out << "  latched faults:";
  if (summary.faults == kFaultNone) {
    out << " none";
  }
  for (std::uint32_t bit = 1; bit != 0 && bit <= summary.faults; bit <<= 1) {
    if ((summary.faults & bit) != 0) {
      out << " [" << FaultName(bit) << "]";
    }
  }
  out << "\n";
  for (const std::string& fault : summary.hardware_faults) {
    out << "  drive fault: " << fault << "\n";
  }
  if (summary.first_fault_s >= 0.0) {
    char line[160];
    std::snprintf(line, sizeof line, "  first fault at %.3f s (unix time %.3f)\n",
                  summary.first_fault_s, summary.first_fault_unix_s);
    out << line;
  }
  if (summary.fault_to_parked_s >= 0) {
    out << "  fault to parked: " << summary.fault_to_parked_s << " s\n";
  }
  if (!options.out_dir.empty()) {
    out << "  run folder: " << summary.out_dir.string() << "\n";
    if (!summary.plot_error.empty()) {
      out << "  no plots: " << summary.plot_error << "\n";
    }
    if (!summary.output_error.empty()) {
      out << "  output failed: " << summary.output_error << "\n";
    }
  }
  out << std::flush;
  if (!summary.output_error.empty()) {
    std::cerr << "teleop-master run: error: " << summary.output_error << '\n';
    return kExitOutputFailed;
  }
  const bool ok = summary.homed && summary.engaged && summary.parked_at_end &&
                  (options.fault != "none" || summary.faults == kFaultNone);
  return ok ? 0 : 1;
}

}  // namespace teleop::master

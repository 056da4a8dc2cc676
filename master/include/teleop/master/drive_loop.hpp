#pragma once
// The loop thread's part of `teleop-master drive`: one cycle of the cue path and the platform
// controller on the hardware's interfaces (hw::LegDrives, hw::Potentiometers), with its
// hand-offs to other threads. It owns no hardware: whoever made the rig (PlatformRig) ends
// each cycle with its FinishCycle(), which steps the simulated plant or sends the SYNC.
//
// Per cycle: newest vehicle state (from a LatestValue) -> age check -> IMU cue -> classical
// washout (common/cueing, within Table 2) -> pose request -> PlatformController::Step ->
// a snapshot into a LatestValue. A vehicle state older than the
// bound (its source stamp at arrival plus the time since), or none at all, is no cue: the
// washout fades out to home. The washout is fed no cue unless the platform is engaged, so it
// engages at home and fades in. Cycle() is real-time safe: no allocation, lock, log or DDS.
// It also sums up the run in fixed storage (DriveTotals: tracking error, a cue-age
// histogram), which the supervisor reads once the loop has stopped.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "teleop/master/drive_command.hpp"
#include "teleop/core/latest_value.hpp"
#include "teleop/cueing/washout.hpp"
#include "teleop/master/hw/leg_drives.hpp"
#include "teleop/master/hw/potentiometers.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_controller.hpp"
#include "teleop/messages/vehicle_state.hpp"

namespace teleop::master {

/// A vehicle state as the loop sees it: the sample, its age on arrival and when it arrived.
struct VehicleSample {
  messages::VehicleState state;
  /// Its age on arrival (ns), judged by the master's clock alone (dds::Received::age_ns):
  /// the vehicle's clock may differ from the master's by any offset.
  std::int64_t age_on_arrival_ns = 0;
  std::int64_t received_monotonic_ns = 0;  ///< CLOCK_MONOTONIC, the loop's clock
};

using Array6 = std::array<double, 6>;
using Array3 = std::array<double, 3>;

/// What the loop hands out after every cycle: PlatformStatus without its Eigen members (which
/// are not trivially copyable), plus the cue path's state.
struct LoopSnapshot {
  PlatformMode mode = PlatformMode::kOff;
  std::uint32_t faults = kFaultNone;
  std::uint64_t cycle = 0;
  double now_s = 0.0;
  Array6 X_AB_commanded{};
  Array6 X_AB_encoder{};
  Array6 X_AB_potentiometer{};
  Array6 leg_length_commanded_m{};
  Array6 leg_length_encoder_m{};
  Array6 potentiometer_length_m{};
  Array6 actuator_force_n{};
  int fk_iterations = 0;
  double fk_residual_m2 = 0.0;
  bool cue_fresh = false;       ///< the washout used a cue this cycle
  double cue_engagement = 0.0;  ///< 1 engaged, 0 faded out
  /// The cue input the washout was given this cycle (the newest vehicle state's IMU, in V;
  /// zeros before the first one): used when `cue_fresh`, ignored otherwise.
  Array3 cue_specific_force_V_mps2{};
  Array3 cue_angular_rate_V_radps{};
  double vehicle_age_s = std::numeric_limits<double>::infinity();
  /// How long no vehicle state has passed the age check: since the last cycle one did, or,
  /// when none ever did, since the first arrived. 0 before any vehicle state (s).
  double vehicle_stale_s = 0.0;
  std::uint64_t vehicle_samples = 0;  ///< vehicle states taken so far
  double cue_active_s = 0.0;          ///< loop time with a cue used
};

/// Bins of the cue-age histogram: 10 us wide up to 0.5 s; the last bin collects anything
/// older (only with `--stale-after` above 0.5 s).
inline constexpr std::size_t kCueAgeBins = 50000;
inline constexpr double kCueAgeBin_s = 10e-6;

/// What the loop sums up over the whole run, for the end summary: per cycle, in fixed storage
/// (no allocation). Tracking error is commanded vs encoder pose (translation: the distance of
/// the positions; rotation: the angle of the relative rotation) over engaged cycles; cue age
/// is the vehicle-state age over the cycles whose cue the washout used, counted once a newer
/// state has arrived: the last state's cycles before it goes stale, when the vehicle stops or
/// is lost, are its silence, not latency, and are left out.
struct DriveTotals {
  std::uint64_t engaged_cycles = 0;
  double translation_error_sq_sum_m2 = 0.0;
  double translation_error_max_m = 0.0;
  double rotation_error_sq_sum_rad2 = 0.0;
  double rotation_error_max_rad = 0.0;
  std::uint64_t cue_cycles = 0;
  double cue_age_max_s = 0.0;
  std::array<std::uint32_t, kCueAgeBins> cue_age_histogram{};
};

/// RMS of the sums over the engaged cycles (0 when there were none). Not for the loop thread.
[[nodiscard]] double TranslationErrorRms_m(const DriveTotals& totals) noexcept;
[[nodiscard]] double RotationErrorRms_rad(const DriveTotals& totals) noexcept;
/// The `q` quantile (0..1) of the cue age (s), nearest rank over the histogram
/// (teleop/core/quantile.hpp: the upper edge of the quantile's bin, at most the largest age);
/// 0 when no cycle had a cue. Not for the loop thread: it scans the histogram.
[[nodiscard]] double CueAgeQuantile_s(const DriveTotals& totals, double q) noexcept;

/// Everything the loop thread owns. Built before the loop starts (not real-time).
class DriveLoop {
 public:
  /// The controller on `drives` and `potentiometers` (which outlive the loop), whose drives
  /// may take `enable_grace_cycles` to report enabled (PlatformRig::enable_grace_cycles).
  /// Throws SetupError on an unusable configuration.
  DriveLoop(const PlatformConfig& config, const DriveOptions& options, hw::LegDrives& drives,
            hw::Potentiometers& potentiometers, int enable_grace_cycles,
            LatestValue<VehicleSample>& vehicle_in, LatestValue<LoopSnapshot>& snapshot_out);

  /// Its Request* calls may come from any thread.
  [[nodiscard]] PlatformController& controller() noexcept { return controller_; }

  /// One cycle at loop time `now_s` (s, CLOCK_MONOTONIC). Loop thread only. Real-time safe.
  void Cycle(double now_s) noexcept;

  /// The run's totals. Read them only while no cycle runs (before the loop starts or after
  /// PeriodicLoop::Stop() joined its thread): they are plain data of the loop thread.
  [[nodiscard]] const DriveTotals& totals() const noexcept { return totals_; }

 private:
  void Accumulate(const PlatformStatus& status, bool cue_used, double age_s) noexcept;
  void CommitCueAges() noexcept;

  PlatformController controller_;
  cueing::Washout washout_;
  cueing::WashoutState washout_state_;
  double period_s_;
  double vehicle_timeout_s_;
  int overrun_streak_limit_;
  LatestValue<VehicleSample>& vehicle_in_;
  LatestValue<LoopSnapshot>& snapshot_out_;
  VehicleSample vehicle_{};
  bool have_vehicle_ = false;
  std::uint64_t vehicle_samples_ = 0;
  std::uint64_t cycles_ = 0;
  double last_now_s_ = 0.0;
  int overrun_streak_ = 0;
  double cue_active_s_ = 0.0;
  double fresh_last_s_ = 0.0;  // loop time of the last cycle whose vehicle state was fresh
  LoopSnapshot snapshot_{};
  DriveTotals totals_{};
  // The ages of the cycles that used the current vehicle state, until a newer one arrives:
  // at most the stale bound's worth of cycles (sized before the loop starts).
  std::vector<double> pending_ages_s_;
  std::size_t pending_count_ = 0;
};

}  // namespace teleop::master

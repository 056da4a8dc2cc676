#pragma once
// The loop thread's part of `teleop-master drive`: one 1 kHz cycle of the cue path, the
// platform controller and the simulated platform, with its hand-offs to other threads.
//
// Per cycle: newest vehicle state (from a LatestValue) -> age check -> IMU cue -> classical
// washout (common/cueing, within Table 2) -> pose request -> PlatformController::Step ->
// SimulatedPlatform::Advance -> a snapshot into a LatestValue. A vehicle state older than the
// bound (its source stamp at arrival plus the time since), or none at all, is no cue: the
// washout fades out to home. The washout is fed no cue unless the platform is engaged, so it
// engages at home and fades in. Cycle() is real-time safe: no allocation, lock, log or DDS.

#include <array>
#include <cstdint>
#include <limits>

#include "drive_command.hpp"
#include "teleop/core/latest_value.hpp"
#include "teleop/cueing/washout.hpp"
#include "teleop/master/hw/simulated_platform.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_controller.hpp"
#include "teleop/messages/vehicle_state.hpp"

namespace teleop::master {

/// A vehicle state as the loop sees it: the sample, and when it arrived on both clocks.
struct VehicleSample {
  messages::VehicleState state;
  std::uint64_t reception_stamp_ns = 0;    ///< CLOCK_REALTIME, as the source stamp
  std::int64_t received_monotonic_ns = 0;  ///< CLOCK_MONOTONIC, the loop's clock
};

using Array6 = std::array<double, 6>;

/// What the loop hands out after every cycle: PlatformStatus without its Eigen members (which
/// are not trivially copyable), plus the cue path's state.
struct LoopSnapshot {
  PlatformMode mode = PlatformMode::kOff;
  std::uint32_t faults = kFaultNone;
  std::uint64_t cycle = 0;
  double now_s = 0.0;
  Array6 commanded_pose{};
  Array6 encoder_pose{};
  Array6 potentiometer_pose{};
  Array6 commanded_legs_m{};
  Array6 encoder_legs_m{};
  Array6 potentiometer_legs_m{};
  Array6 feedforward_forces_N{};
  int fk_iterations = 0;
  double fk_residual_m2 = 0.0;
  bool cue_fresh = false;       ///< the washout used a cue this cycle
  double cue_engagement = 0.0;  ///< 1 engaged, 0 faded out
  double vehicle_age_s = std::numeric_limits<double>::infinity();
  std::uint64_t vehicle_samples = 0;  ///< vehicle states taken so far
  double cue_active_s = 0.0;          ///< loop time with a cue used
};

/// Everything the loop thread owns. Built before the loop starts (not real-time).
class DriveLoop {
 public:
  /// The simulated platform powers up resting 50 mm below home. Throws std::invalid_argument
  /// on an unusable configuration.
  DriveLoop(const PlatformConfig& config, const DriveOptions& options,
            LatestValue<VehicleSample>& vehicle_in, LatestValue<LoopSnapshot>& snapshot_out);

  /// Its Request* calls may come from any thread.
  [[nodiscard]] PlatformController& controller() noexcept { return controller_; }

  /// One cycle at loop time `now_s` (s, CLOCK_MONOTONIC). Loop thread only. Real-time safe.
  void Cycle(double now_s) noexcept;

 private:
  hw::SimulatedPlatform plant_;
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
  LoopSnapshot snapshot_{};
};

}  // namespace teleop::master

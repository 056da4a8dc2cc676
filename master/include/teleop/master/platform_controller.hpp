#pragma once
/// @file
/// The platform controller (thesis chapters 4 and 5): one cycle of the master's 1 kHz loop,
/// read -> forward kinematics -> setpoint -> inverse kinematics -> PID -> write, and the
/// state machine that homes, engages, parks and latches faults.
///
/// Per cycle (Step), in this order:
/// 1. Read the six drives and the six potentiometers.
/// 2. Estimate: encoder leg lengths (travel + the offset found by homing) -> forward kinematics
///    on the actuator hexapod -> encoder pose; potentiometer lengths -> forward kinematics on
///    the measurement hexapod -> potentiometer pose. Each solve is tracked
///    (kinematics::ForwardKinematicsTracker: started from the pose extrapolated from the last
///    three); a failed solve is repeated from the last pose, then from home. The trackers
///    restart from the measured pose whenever the motion is interrupted (homing, a latched
///    fault, the drives switched on), so that no stale extrapolation carries over.
/// 3. Requests (start, reset, engage, park) change the mode.
/// 4. Safety checks (PlatformSafety: this cycle's readings and estimates against the setpoints
///    last sent); a fault latches until Reset() and holds or parks the platform.
/// 5. Compute: the pose request (the setpoint source while engaged, home while parking) ->
///    motion limits (Table 2; reduced limits while parking) -> pose setpoint -> inverse
///    kinematics -> leg setpoints, their rates as velocity feed-forward, and optionally the
///    inverse-dynamics forces as force feed-forward; per leg a position PID around the leg
///    length, on the selected feedback: the encoder leg lengths, or the potentiometer pose
///    through inverse kinematics (thesis 5.1 (a) and (b)).
/// 6. Write, once, at the end: the drives' power (on, off, quick stop) when it changes this
///    cycle, then the six commands (zero while the platform is held).
/// Nothing here allocates, blocks, logs or throws after construction: Step() is real-time safe.
///
/// Faults and their reaction:
/// - quick stop (every drive on its own quick-stop ramp, then held; hw::LegDrives::QuickStop):
///   a drive fault (a tripped drive, a lost heartbeat, a drive that does not enable): the
///   controller can no longer move the legs together, so it does not park;
/// - hold in place (all drives off, brakes on): a limit switch, a leg at its
///   soft limit, a leg not following its setpoint, encoder and potentiometer poses
///   disagreeing (a slipping coupling or a broken joint: neither measurement can be trusted
///   to move on), the encoder forward kinematics failing;
/// - park to home under the reduced limits on the encoder measurement: a stale setpoint
///   source, potentiometer readings invalid or their forward kinematics failing, an overrun
///   streak reported by the loop.

#include <array>
#include <atomic>
#include <cstdint>

#include "teleop/control/motion_limiter.hpp"
#include "teleop/control/pid.hpp"
#include "teleop/dynamics/inverse_dynamics.hpp"
#include "teleop/kinematics/forward_kinematics.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"
#include "teleop/master/hw/leg_drives.hpp"
#include "teleop/master/hw/potentiometers.hpp"
#include "teleop/master/platform_safety.hpp"

namespace teleop::master {

enum class PlatformMode : std::uint8_t {
  kOff,       ///< drives off, leg lengths unknown
  kHoming,    ///< averaging the potentiometers to find the leg lengths
  kParked,    ///< stationary (at home, or held in place after a fault)
  kEngaged,   ///< following the setpoint source
  kParking,   ///< moving to home under the reduced limits
};

enum class FeedbackSource : std::uint8_t { kEncoder, kPotentiometer };

struct PlatformControllerConfig {
  kinematics::Hexapod actuators;
  kinematics::Hexapod potentiometers;
  dynamics::PlatformModel dynamics_model;
  kinematics::PoseVector home = kinematics::PoseVector::Zero();
  double period_s = 0.001;
  /// Leg position loop: metres of leg error -> leg velocity command (m/s).
  control::PidGains leg_pid;
  bool dynamics_feedforward = true;
  FeedbackSource feedback = FeedbackSource::kEncoder;
  /// Table 2 limits while engaged, and the reduced ones used to park.
  control::MotionLimiterConfig limits;
  control::MotionLimiterConfig parking_limits;
  /// The safety checks' limits (PlatformSafetyConfig: soft-limit margin, following error,
  /// disagreement, debounce, setpoint timeout, enable grace). Their leg lengths are the
  /// actuators': the controller sets `min_length_m` and `max_length_m` from `actuators`.
  PlatformSafetyConfig safety;
  /// Cycles of potentiometer readings averaged by homing.
  int homing_cycles = 200;
  /// Parked counts as arrived at home within this distance (m) and angle (rad).
  double home_tolerance_m = 0.0005;
  double home_tolerance_rad = 0.002;
};

/// Everything the controller knows after a cycle. Plain data, copied out for publishing.
struct PlatformStatus {
  PlatformMode mode = PlatformMode::kOff;
  std::uint32_t faults = kFaultNone;
  std::uint64_t cycle = 0;
  FeedbackSource feedback = FeedbackSource::kEncoder;
  kinematics::PoseVector X_AB_commanded = kinematics::PoseVector::Zero();
  kinematics::PoseVector X_AB_encoder = kinematics::PoseVector::Zero();
  kinematics::PoseVector X_AB_potentiometer = kinematics::PoseVector::Zero();
  int potentiometer_fk_iterations = 0;
  double potentiometer_fk_residual_m2 = 0.0;
  kinematics::LegLengths leg_length_commanded_m = kinematics::LegLengths::Zero();
  kinematics::LegLengths leg_length_encoder_m = kinematics::LegLengths::Zero();
  /// The actuator leg lengths implied by the potentiometer pose (IK of it).
  kinematics::LegLengths potentiometer_length_m = kinematics::LegLengths::Zero();
  kinematics::Vector6d velocity_commands_mps = kinematics::Vector6d::Zero();
  kinematics::Vector6d actuator_force_n = kinematics::Vector6d::Zero();
};

class PlatformController {
 public:
  /// Preconditions: the config's PID gains and limiter configs are valid (the loader checks).
  PlatformController(const PlatformControllerConfig& config, hw::LegDrives& drives,
                     hw::Potentiometers& potentiometers);

  /// Requests, each taking effect at the next Step(); callable from any thread.
  void RequestStart() noexcept;   ///< off -> homing -> parked at home
  void RequestEngage() noexcept;  ///< homed, parked at home without faults -> engaged
  void RequestPark() noexcept;    ///< engaged -> parking -> parked at home
  /// Clears latched faults when parked; then parks at home (or, when homing never found
  /// the leg lengths, goes back to off, to be homed again).
  void RequestReset() noexcept;

  /// The pose the setpoint source asks for (m, rad) and when it was produced (s, on the
  /// loop's clock). Loop thread only.
  void SetPoseRequest(const kinematics::PoseVector& X_AB, double source_time_s) noexcept;

  /// Reports the loop's overrun streak; at `limit` or more consecutive overruns the
  /// overrun fault latches. Loop thread only.
  void ReportOverrunStreak(int consecutive_overruns, int limit) noexcept;

  /// One control cycle at loop time `now_s` (s). Real-time safe.
  void Step(double now_s) noexcept;

  [[nodiscard]] const PlatformStatus& status() const noexcept { return status_; }

 private:
  /// What the drives are told about their power stages at the end of a cycle.
  enum class DrivePower : std::uint8_t { kKeep, kOn, kOff, kQuickStop };

  void MeasureEncoders() noexcept;
  void MeasurePotentiometers() noexcept;
  void RestartTrackers() noexcept;
  void RunHoming() noexcept;
  void CheckSafety(double now_s) noexcept;
  void WriteDrives() noexcept;
  void Latch(std::uint32_t faults, bool hold_in_place) noexcept;
  void Track(const kinematics::PoseVector& request, const control::MotionLimiterConfig& limits) noexcept;
  void HoldDrives() noexcept;
  void StartLimiterAt(const kinematics::PoseVector& pose) noexcept;
  void EnableLegPids() noexcept;
  void EnableDrives() noexcept;
  [[nodiscard]] bool AtHome() const noexcept;

  PlatformControllerConfig config_;
  hw::LegDrives& drives_;
  hw::Potentiometers& potentiometers_;
  PlatformStatus status_;

  std::atomic<bool> start_requested_{false};
  std::atomic<bool> engage_requested_{false};
  std::atomic<bool> park_requested_{false};
  std::atomic<bool> reset_requested_{false};

  hw::LegDriveFeedbacks feedback_{};
  hw::LegDriveCommands commands_{};
  DrivePower drive_power_ = DrivePower::kKeep;
  kinematics::ForwardKinematicsTracker encoder_tracker_;
  kinematics::ForwardKinematicsTracker pot_tracker_;
  PlatformSafety safety_;
  hw::PotentiometerReading pot_reading_;
  kinematics::LegLengths encoder_offset_m_ = kinematics::LegLengths::Zero();
  bool encoder_fk_ok_ = true;
  bool pot_fk_ok_ = true;
  bool pots_valid_ = true;

  kinematics::PoseVector request_ = kinematics::PoseVector::Zero();
  double request_time_s_ = 0.0;
  bool have_request_ = false;

  control::MotionLimiterState limiter_;
  std::array<control::PidState, kLegCount> pids_{};
  kinematics::LegSolution setpoint_legs_;
  kinematics::LegSolution pot_legs_;
  kinematics::LegSolution commanded_pot_legs_;
  kinematics::LegLengths previous_leg_setpoints_m_ = kinematics::LegLengths::Zero();
  kinematics::PoseVector previous_velocity_ = kinematics::PoseVector::Zero();
  dynamics::InverseDynamicsWorkspace dynamics_workspace_;
  dynamics::InverseDynamicsResult dynamics_result_;

  int homing_count_ = 0;
  kinematics::LegLengths homing_sum_m_ = kinematics::LegLengths::Zero();
  kinematics::Vector6d homing_travel_sum_m_ = kinematics::Vector6d::Zero();

  bool overrun_latched_request_ = false;
  bool homed_ = false;
  // The drives were quick-stopped and hold on their ramp: not switched off under it.
  bool quick_stopped_ = false;
  // Cycles since the drives were switched on: their feedback shows it from the next read.
  int cycles_since_enable_ = 0;
};

}  // namespace teleop::master

#pragma once
/// @file
/// The platform's safety checks as one pure unit: a tick of measured values in, a verdict of
/// fault bits out. The controller reads and estimates first, asks this unit, reacts to the
/// verdict, and only then computes and writes the drive commands of the cycle.
///
/// Rules (each checked every tick while the platform is driven):
/// - a drive that reports a fault, or that is not enabled once its enable grace has passed:
///   kFaultDrive (at once);
/// - a leg at its minimum or maximum limit switch: kFaultLimitSwitch (at once);
/// - an encoder leg length inside the soft-limit margin at either end of [min, max]:
///   kFaultSoftLimit (at once);
/// - a leg further than the following limit from its setpoint, on the feedback in use:
///   kFaultFollowing (debounced);
/// - the encoder forward kinematics failed: kFaultEncoderKinematics (debounced);
/// - encoder and potentiometer poses disagree, when the potentiometers are usable:
///   kFaultMeasurementDisagree (debounced);
/// these hold the platform in place. Parking it is enough for:
/// - potentiometers invalid or their forward kinematics failed: kFaultPotentiometer
///   (debounced);
/// - engaged with no setpoint, or one older than the timeout: kFaultStaleSetpoint (at once);
/// - an overrun streak reported by the loop: kFaultOverrun (at once).
/// "Debounced": latched after `fault_debounce_cycles` consecutive failing ticks.
/// Real-time safe: no allocation, no IO, no exceptions.

#include <cstdint>

#include "teleop/kinematics/hexapod.hpp"
#include "teleop/master/hw/leg_drives.hpp"

namespace teleop::master {

/// Latched fault bits.
enum PlatformFault : std::uint32_t {
  kFaultNone = 0,
  kFaultDrive = 1u << 0,                 ///< a drive tripped
  kFaultLimitSwitch = 1u << 1,           ///< a leg reached a hard-limit switch
  kFaultSoftLimit = 1u << 2,             ///< a leg outside its soft limits
  kFaultFollowing = 1u << 3,             ///< a leg not following its setpoint
  kFaultMeasurementDisagree = 1u << 4,   ///< encoder and potentiometer poses disagree
  kFaultEncoderKinematics = 1u << 5,     ///< forward kinematics of the encoder lengths failed
  kFaultPotentiometer = 1u << 6,         ///< a potentiometer invalid, or its FK failed
  kFaultStaleSetpoint = 1u << 7,         ///< the setpoint source went quiet while engaged
  kFaultOverrun = 1u << 8,               ///< the loop overran its period too often in a row
  kFaultHoming = 1u << 9,                ///< homing could not establish the leg lengths
};

/// A short name of one fault bit ("drive", "limit switch", ...), "" for none.
[[nodiscard]] const char* FaultName(std::uint32_t fault_bit) noexcept;

/// The limits the checks apply. Lengths and distances in m, angles in rad, times in s.
struct PlatformSafetyConfig {
  double min_length_m = 0.0;  ///< the actuated legs' shortest length
  double max_length_m = 0.0;  ///< the actuated legs' longest length
  /// A leg must stay this far inside [min_length_m, max_length_m] (m, >= 0).
  double soft_limit_margin_m = 0.002;
  double max_following_error_m = 0.005;
  double max_disagreement_m = 0.003;
  double max_disagreement_rad = 0.01;
  int fault_debounce_cycles = 5;
  double setpoint_timeout_s = 0.1;
  /// Cycles after switching the drives on during which a drive may still report disabled.
  int enable_grace_cycles = 1;
};

/// What one tick of the checks looks at: this cycle's readings and estimates.
struct PlatformSafetyTick {
  hw::LegDriveFeedbacks drives{};
  /// Cycles since the drives were last switched on.
  int cycles_since_enable = 0;
  kinematics::LegLengths leg_length_encoder_m = kinematics::LegLengths::Zero();
  /// The leg lengths of the feedback in use (encoder or potentiometer pose through IK).
  kinematics::LegLengths feedback_legs_m = kinematics::LegLengths::Zero();
  /// The leg setpoints last sent to the drives.
  kinematics::LegLengths setpoint_legs_m = kinematics::LegLengths::Zero();
  kinematics::PoseVector X_AB_encoder = kinematics::PoseVector::Zero();
  kinematics::PoseVector X_AB_potentiometer = kinematics::PoseVector::Zero();
  bool encoder_fk_ok = true;
  /// Every potentiometer valid and their forward kinematics converged.
  bool potentiometers_ok = true;
  /// Following a setpoint source (engaged), which then must be fresh.
  bool engaged = false;
  bool have_setpoint = false;
  double setpoint_age_s = 0.0;
  bool overrun_streak = false;
};

/// The faults found in one tick, split by reaction.
struct PlatformSafetyVerdict {
  std::uint32_t hold = 0;  ///< PlatformFault bits that hold the platform in place
  std::uint32_t park = 0;  ///< PlatformFault bits that park it at home
  [[nodiscard]] bool ok() const noexcept { return hold == 0 && park == 0; }
};

/// Whether two poses are within `tolerance_m` in position (Euclidean) and `tolerance_rad` on
/// every rotation axis. Real-time safe.
[[nodiscard]] bool PosesAgree(const kinematics::PoseVector& a, const kinematics::PoseVector& b,
                              double tolerance_m, double tolerance_rad) noexcept;

/// The checks, with their debounce counters as the only state.
class PlatformSafety {
 public:
  explicit PlatformSafety(const PlatformSafetyConfig& config) noexcept : config_(config) {}

  /// One tick. Real-time safe.
  [[nodiscard]] PlatformSafetyVerdict Check(const PlatformSafetyTick& tick) noexcept;

  /// Forgets the failing streaks (after a reset of the latched faults).
  void Reset() noexcept;

 private:
  bool Debounced(int& counter, bool failing) const noexcept;

  PlatformSafetyConfig config_;
  int following_count_ = 0;
  int disagree_count_ = 0;
  int encoder_fk_count_ = 0;
  int potentiometer_count_ = 0;
};

}  // namespace teleop::master

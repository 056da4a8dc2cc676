#include "teleop/master/platform_safety.hpp"

#include <cmath>

namespace teleop::master {

using kinematics::PoseVector;

const char* FaultName(std::uint32_t fault_bit) noexcept {
  switch (fault_bit) {
    case kFaultDrive: return "drive";
    case kFaultLimitSwitch: return "limit switch";
    case kFaultSoftLimit: return "soft limit";
    case kFaultFollowing: return "following error";
    case kFaultMeasurementDisagree: return "encoder/potentiometer disagreement";
    case kFaultEncoderKinematics: return "encoder forward kinematics";
    case kFaultPotentiometer: return "potentiometer";
    case kFaultStaleSetpoint: return "stale setpoint";
    case kFaultOverrun: return "overrun streak";
    case kFaultHoming: return "homing";
    default: return "";
  }
}

bool PosesAgree(const PoseVector& a, const PoseVector& b, double tolerance_m,
                double tolerance_rad) noexcept {
  return (a.head<3>() - b.head<3>()).norm() <= tolerance_m &&
         (a.tail<3>() - b.tail<3>()).cwiseAbs().maxCoeff() <= tolerance_rad;
}

bool PlatformSafety::Debounced(int& counter, bool failing) const noexcept {
  counter = failing ? counter + 1 : 0;
  return counter >= config_.fault_debounce_cycles;
}

void PlatformSafety::Reset() noexcept {
  following_count_ = disagree_count_ = encoder_fk_count_ = potentiometer_count_ = 0;
}

PlatformSafetyVerdict PlatformSafety::Check(const PlatformSafetyTick& tick) noexcept {
  bool drive_fault = false;
  bool limit_switch = false;
  bool soft_limit = false;
  bool not_following = false;
  const double shortest_m = config_.min_length_m + config_.soft_limit_margin_m;
  const double longest_m = config_.max_length_m - config_.soft_limit_margin_m;
  // A drive's trip stays in its feedback until the drive has been enabled again (a CiA 402
  // fault until its fault reset), and the feedback of the cycle that enables it was read
  // before: within the enable grace a tripped or not yet enabled drive is one on its way on.
  // A tripped drive gives no torque (its brake holds the leg), so the grace moves nothing.
  const bool past_enable_grace = tick.cycles_since_enable > config_.enable_grace_cycles;
  for (int i = 0; i < kLegCount; ++i) {
    const hw::LegDriveFeedback& drive = tick.drives[static_cast<std::size_t>(i)];
    drive_fault = drive_fault || (past_enable_grace && (drive.fault || !drive.enabled));
    limit_switch = limit_switch || drive.at_min_switch || drive.at_max_switch;
    // Written so that a NaN length fails the check too.
    const double length_m = tick.leg_length_encoder_m[i];
    soft_limit = soft_limit || !(length_m >= shortest_m && length_m <= longest_m);
    not_following = not_following || !(std::abs(tick.setpoint_legs_m[i] - tick.feedback_legs_m[i]) <=
                                       config_.max_following_error_m);
  }
  PlatformSafetyVerdict verdict;
  verdict.hold |= drive_fault ? kFaultDrive : kFaultNone;
  verdict.hold |= limit_switch ? kFaultLimitSwitch : kFaultNone;
  verdict.hold |= soft_limit ? kFaultSoftLimit : kFaultNone;
  verdict.hold |= Debounced(following_count_, not_following) ? kFaultFollowing : kFaultNone;
  verdict.hold |=
      Debounced(encoder_fk_count_, !tick.encoder_fk_ok) ? kFaultEncoderKinematics : kFaultNone;
  const bool disagree =
      tick.potentiometers_ok && !PosesAgree(tick.X_AB_encoder, tick.X_AB_potentiometer,
                                            config_.max_disagreement_m,
                                            config_.max_disagreement_rad);
  verdict.hold |= Debounced(disagree_count_, disagree) ? kFaultMeasurementDisagree : kFaultNone;

  verdict.park |=
      Debounced(potentiometer_count_, !tick.potentiometers_ok) ? kFaultPotentiometer : kFaultNone;
  verdict.park |= tick.engaged && (!tick.have_setpoint ||
                                   !(tick.setpoint_age_s <= config_.setpoint_timeout_s))
                      ? kFaultStaleSetpoint
                      : kFaultNone;
  verdict.park |= tick.overrun_streak ? kFaultOverrun : kFaultNone;
  return verdict;
}

}  // namespace teleop::master

// The platform's safety checks, rule by rule: given a tick that passes every check, when one
// reading crosses one limit, then exactly that fault is in the verdict, with its reaction.

#include <limits>

#include <gtest/gtest.h>

#include "teleop/master/platform_safety.hpp"

namespace teleop::master {
namespace {

constexpr double kMin_m = 0.698;
constexpr double kMax_m = 0.948;
constexpr double kMid_m = 0.5 * (kMin_m + kMax_m);

PlatformSafetyConfig Config() {
  PlatformSafetyConfig config;
  config.min_length_m = kMin_m;
  config.max_length_m = kMax_m;
  config.soft_limit_margin_m = 0.002;
  config.max_following_error_m = 0.005;
  config.max_disagreement_m = 0.003;
  config.max_disagreement_rad = 0.01;
  config.fault_debounce_cycles = 5;
  config.setpoint_timeout_s = 0.1;
  config.enable_grace_cycles = 1;
  return config;
}

// Engaged, every leg at mid-stroke on its setpoint, drives enabled, measurements agreeing.
PlatformSafetyTick GoodTick() {
  PlatformSafetyTick tick;
  for (hw::LegDriveFeedback& drive : tick.drives) {
    drive.enabled = true;
  }
  tick.cycles_since_enable = 100;
  tick.leg_length_encoder_m.setConstant(kMid_m);
  tick.feedback_legs_m.setConstant(kMid_m);
  tick.setpoint_legs_m.setConstant(kMid_m);
  tick.X_AB_encoder << 0.0, 0.0, 0.81, 0.0, 0.0, 0.0;
  tick.X_AB_potentiometer = tick.X_AB_encoder;
  tick.engaged = true;
  tick.have_setpoint = true;
  tick.setpoint_age_s = 0.001;
  return tick;
}

// The verdict after `ticks` identical ticks from fresh counters.
PlatformSafetyVerdict CheckRepeatedly(const PlatformSafetyTick& tick, int ticks) {
  PlatformSafety safety{Config()};
  PlatformSafetyVerdict verdict;
  for (int i = 0; i < ticks; ++i) {
    verdict = safety.Check(tick);
  }
  return verdict;
}

TEST(PlatformSafety, AGoodTickPassesEveryCheck) {
  EXPECT_TRUE(CheckRepeatedly(GoodTick(), 50).ok());
}

TEST(PlatformSafety, ALegInsideTheSoftLimitMarginHolds) {
  // Given a leg 1 mm inside the 2 mm margin at either end, when checked, then it holds.
  for (const double length_m : {kMin_m + 0.001, kMax_m - 0.001}) {
    PlatformSafetyTick tick = GoodTick();
    tick.leg_length_encoder_m[3] = length_m;
    tick.feedback_legs_m[3] = length_m;
    tick.setpoint_legs_m[3] = length_m;
    const PlatformSafetyVerdict verdict = CheckRepeatedly(tick, 1);
    EXPECT_EQ(verdict.hold, kFaultSoftLimit) << length_m;
    EXPECT_EQ(verdict.park, kFaultNone) << length_m;
  }
}

TEST(PlatformSafety, ALegJustOutsideTheMarginPasses) {
  // 3 mm from either end, 1 mm outside the margin: fine. A margin applied outward of
  // [min, max] would pass the legs above too, and this one either way.
  for (const double length_m : {kMin_m + 0.003, kMax_m - 0.003}) {
    PlatformSafetyTick tick = GoodTick();
    tick.leg_length_encoder_m[0] = length_m;
    tick.feedback_legs_m[0] = length_m;
    tick.setpoint_legs_m[0] = length_m;
    EXPECT_TRUE(CheckRepeatedly(tick, 1).ok()) << length_m;
  }
}

TEST(PlatformSafety, ANonFiniteLegLengthHolds) {
  PlatformSafetyTick tick = GoodTick();
  tick.leg_length_encoder_m[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(CheckRepeatedly(tick, 1).hold & kFaultSoftLimit, 0u);
}

TEST(PlatformSafety, ATrippedLimitSwitchAtEitherEndHoldsAtOnce) {
  for (const bool max_end : {false, true}) {
    PlatformSafetyTick tick = GoodTick();
    (max_end ? tick.drives[5].at_max_switch : tick.drives[5].at_min_switch) = true;
    const PlatformSafetyVerdict verdict = CheckRepeatedly(tick, 1);
    EXPECT_EQ(verdict.hold, kFaultLimitSwitch) << (max_end ? "max" : "min");
    EXPECT_EQ(verdict.park, kFaultNone);
  }
}

TEST(PlatformSafety, ADriveFaultOrADriveNotEnabledAfterItsGraceHolds) {
  PlatformSafetyTick tripped = GoodTick();
  tripped.drives[1].fault = true;
  EXPECT_EQ(CheckRepeatedly(tripped, 1).hold, kFaultDrive);
  // Just enabled: the trip read before the enable is the one the enable clears.
  tripped.cycles_since_enable = 1;
  EXPECT_TRUE(CheckRepeatedly(tripped, 1).ok());
  tripped.cycles_since_enable = 2;
  EXPECT_EQ(CheckRepeatedly(tripped, 1).hold, kFaultDrive);

  PlatformSafetyTick not_enabled = GoodTick();
  not_enabled.drives[4].enabled = false;
  not_enabled.cycles_since_enable = 1;  // within the grace: still switching on
  EXPECT_TRUE(CheckRepeatedly(not_enabled, 1).ok());
  not_enabled.cycles_since_enable = 2;
  EXPECT_EQ(CheckRepeatedly(not_enabled, 1).hold, kFaultDrive);
}

TEST(PlatformSafety, AFollowingErrorHoldsAfterTheDebounce) {
  PlatformSafetyTick tick = GoodTick();
  tick.setpoint_legs_m[2] = kMid_m + 0.006;
  EXPECT_TRUE(CheckRepeatedly(tick, 4).ok());
  EXPECT_EQ(CheckRepeatedly(tick, 5).hold, kFaultFollowing);
  // Within the limit: never.
  tick.setpoint_legs_m[2] = kMid_m + 0.004;
  EXPECT_TRUE(CheckRepeatedly(tick, 50).ok());
}

TEST(PlatformSafety, TheFollowingErrorIsOnTheFeedbackInUse) {
  // The potentiometer legs are the feedback: they are off, the encoder legs are not.
  PlatformSafetyTick tick = GoodTick();
  tick.feedback_legs_m[1] = kMid_m - 0.006;
  EXPECT_EQ(CheckRepeatedly(tick, 5).hold, kFaultFollowing);
}

TEST(PlatformSafety, AFailingStreakRestartsWhenACheckPassesOnce) {
  PlatformSafety safety{Config()};
  PlatformSafetyTick failing = GoodTick();
  failing.setpoint_legs_m[0] = kMid_m + 0.01;
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(safety.Check(failing).ok());
  }
  EXPECT_TRUE(safety.Check(GoodTick()).ok());
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(safety.Check(failing).ok());
  }
  EXPECT_EQ(safety.Check(failing).hold, kFaultFollowing);
  safety.Reset();
  EXPECT_TRUE(safety.Check(failing).ok());
}

TEST(PlatformSafety, EncoderForwardKinematicsFailingHoldsAfterTheDebounce) {
  PlatformSafetyTick tick = GoodTick();
  tick.encoder_fk_ok = false;
  EXPECT_TRUE(CheckRepeatedly(tick, 4).ok());
  EXPECT_EQ(CheckRepeatedly(tick, 5).hold, kFaultEncoderKinematics);
}

TEST(PlatformSafety, DisagreeingMeasurementsHoldInPositionOrRotation) {
  PlatformSafetyTick moved = GoodTick();
  moved.X_AB_potentiometer[1] += 0.004;
  EXPECT_EQ(CheckRepeatedly(moved, 5).hold, kFaultMeasurementDisagree);
  PlatformSafetyTick turned = GoodTick();
  turned.X_AB_potentiometer[5] -= 0.02;
  EXPECT_EQ(CheckRepeatedly(turned, 5).hold, kFaultMeasurementDisagree);
  PlatformSafetyTick close = GoodTick();
  close.X_AB_potentiometer[0] += 0.002;
  close.X_AB_potentiometer[3] += 0.009;
  EXPECT_TRUE(CheckRepeatedly(close, 50).ok());
}

TEST(PlatformSafety, UnusablePotentiometersParkInsteadOfDisagreeing) {
  PlatformSafetyTick tick = GoodTick();
  tick.potentiometers_ok = false;
  tick.X_AB_potentiometer[1] += 0.1;  // a stale pose is not compared
  EXPECT_TRUE(CheckRepeatedly(tick, 4).ok());
  const PlatformSafetyVerdict verdict = CheckRepeatedly(tick, 5);
  EXPECT_EQ(verdict.hold, kFaultNone);
  EXPECT_EQ(verdict.park, kFaultPotentiometer);
}

TEST(PlatformSafety, AStaleOrMissingSetpointParksOnlyWhileEngaged) {
  PlatformSafetyTick stale = GoodTick();
  stale.setpoint_age_s = 0.1;
  EXPECT_TRUE(CheckRepeatedly(stale, 1).ok());
  stale.setpoint_age_s = 0.101;
  EXPECT_EQ(CheckRepeatedly(stale, 1).park, kFaultStaleSetpoint);
  stale.setpoint_age_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CheckRepeatedly(stale, 1).park, kFaultStaleSetpoint);
  PlatformSafetyTick missing = GoodTick();
  missing.have_setpoint = false;
  EXPECT_EQ(CheckRepeatedly(missing, 1).park, kFaultStaleSetpoint);
  // Parking home needs no source.
  missing.engaged = false;
  stale.engaged = false;
  EXPECT_TRUE(CheckRepeatedly(missing, 1).ok());
  EXPECT_TRUE(CheckRepeatedly(stale, 1).ok());
}

TEST(PlatformSafety, AnOverrunStreakParks) {
  PlatformSafetyTick tick = GoodTick();
  tick.overrun_streak = true;
  const PlatformSafetyVerdict verdict = CheckRepeatedly(tick, 1);
  EXPECT_EQ(verdict.hold, kFaultNone);
  EXPECT_EQ(verdict.park, kFaultOverrun);
}

TEST(PlatformSafety, FaultNamesAreDistinct) {
  for (std::uint32_t a = 1; a <= kFaultHoming; a <<= 1) {
    EXPECT_STRNE(FaultName(a), "") << a;
    for (std::uint32_t b = a << 1; b <= kFaultHoming; b <<= 1) {
      EXPECT_STRNE(FaultName(a), FaultName(b));
    }
  }
  EXPECT_STREQ(FaultName(kFaultNone), "");
}

}  // namespace
}  // namespace teleop::master

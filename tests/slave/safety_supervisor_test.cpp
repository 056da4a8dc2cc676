#include "teleop/slave/safety_supervisor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include <gtest/gtest.h>

namespace teleop::slave {
namespace {

using messages::Gear;
using messages::StopCause;
using messages::SupervisorMode;

constexpr double kStep_s = 0.005;  // the slave's 200 Hz
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Drives a supervisor step by step on a simulated clock. Time is an integer step count, so
// that "100 ms" is exactly 20 steps and never a rounding question.
class Supervisor : public ::testing::Test {
 protected:
  Supervisor() : supervisor_(config_) {}

  [[nodiscard]] double Now() const { return 1000.0 + static_cast<double>(step_) * kStep_s; }

  // A command made now, with the next sequence number.
  DriverCommand Command(double throttle, double brake, double steering_rad = 0.0,
                        Gear gear = Gear::kDrive, bool enable = true) {
    DriverCommand command;
    command.sequence_number = ++sequence_;
    command.source_time_s = Now();
    command.throttle_fraction = throttle;
    command.brake_fraction = brake;
    command.steering_angle_rad = steering_rad;
    command.gear = gear;
    command.enable = enable;
    return command;
  }
  DriverCommand SafeFirst(Gear gear = Gear::kDrive) { return Command(0.0, 0.5, 0.0, gear); }

  // One step with the current inputs, then the clock moves on.
  SupervisorOutput StepWith(std::optional<DriverCommand> command = std::nullopt) {
    input_.now_s = Now();
    step_commands_.clear();
    if (command) step_commands_.push_back(*command);
    input_.commands = step_commands_;
    last_ = supervisor_.Step(input_);
    ++step_;
    input_.reset_request = false;  // a press, not a level
    return last_;
  }

  // `steps` steps with a fresh copy of `pattern` every other step (the master's 100 Hz).
  SupervisorOutput Drive(const DriverCommand& pattern, int steps) {
    for (int k = 0; k < steps; ++k) {
      if (k % 2 == 0) {
        DriverCommand command = pattern;
        command.sequence_number = ++sequence_;
        command.source_time_s = Now();
        StepWith(command);
      } else {
        StepWith();
      }
    }
    return last_;
  }

  // Given: driving at `speed_mps` with `throttle`.
  void GivenDriving(double speed_mps = 3.0, double throttle = 0.4, double steering_rad = 0.0,
                    Gear gear = Gear::kDrive) {
    input_.speed_mps = 0.0;
    ASSERT_EQ(StepWith(SafeFirst(gear)).mode, SupervisorMode::kDriving);
    input_.speed_mps = speed_mps;
    Drive(Command(throttle, 0.0, steering_rad, gear), 4);
    ASSERT_EQ(last_.mode, SupervisorMode::kDriving);
    ASSERT_EQ(last_.demand.throttle_fraction, throttle);
  }

  // Decelerates the simulated vehicle at the demanded rate (maximum braking reaching 3 m/s^2)
  // until it stands still, checking that no throttle is passed on. With `pattern` the master
  // keeps sending it at 100 Hz meanwhile; without, the link stays silent.
  void BrakeToStandstill(std::optional<DriverCommand> pattern = std::nullopt) {
    constexpr double kMaxBrake_mps2 = 3.0;
    for (int k = 0; k < 2000 && input_.speed_mps != 0.0; ++k) {
      if (pattern && k % 2 == 0) {
        DriverCommand command = *pattern;
        command.sequence_number = ++sequence_;
        command.source_time_s = Now();
        StepWith(command);
      } else {
        StepWith();
      }
      const BrakeDemand& brake = last_.demand.brake;
      const double decel = brake.mode == BrakeMode::kDeceleration ? brake.deceleration_mps2
                                                                  : kMaxBrake_mps2 * brake.fraction;
      const double v = std::abs(input_.speed_mps) - decel * kStep_s;
      input_.speed_mps = v > 0.0 ? std::copysign(v, input_.speed_mps) : 0.0;
      ASSERT_EQ(last_.demand.throttle_fraction, 0.0);
    }
    ASSERT_EQ(input_.speed_mps, 0.0);
    StepWith();
  }

  static bool IsHold(const SupervisorOutput& out, double hold_fraction = 0.6) {
    return out.demand.brake.mode == BrakeMode::kFraction &&
           out.demand.brake.fraction == hold_fraction;
  }
  static bool IsMaximumBrake(const SupervisorOutput& out) {
    return out.demand.brake.mode == BrakeMode::kFraction && out.demand.brake.fraction == 1.0;
  }

  SafetySupervisorConfig config_;
  SafetySupervisor supervisor_;
  SupervisorInput input_;
  std::vector<DriverCommand> step_commands_;
  SupervisorOutput last_;
  std::int64_t step_ = 0;
  std::uint64_t sequence_ = 0;
};

// --- Config ----------------------------------------------------------------------------------

TEST(SafetySupervisorConfig, DefaultsAreTheIssuesAndValid) {
  const SafetySupervisorConfig config;
  EXPECT_EQ(SafetySupervisorConfigError(config), "");
  EXPECT_DOUBLE_EQ(config.link_loss_timeout_s, 0.100);
  EXPECT_DOUBLE_EQ(config.controlled_stop_deceleration_mps2, 2.5);
  EXPECT_DOUBLE_EQ(config.max_command_age_s, 0.100);
  EXPECT_EQ(config.max_consecutive_e2e_errors, 3U);
}

TEST(SafetySupervisorConfig, ErrorNamesTheBadField) {
  auto error_of = [](auto mutate) {
    SafetySupervisorConfig config;
    mutate(config);
    return SafetySupervisorConfigError(config);
  };
  EXPECT_NE(error_of([](auto& c) { c.link_loss_timeout_s = 0.0; }).find("link_loss_timeout_s"),
            std::string::npos);
  EXPECT_NE(error_of([](auto& c) { c.controlled_stop_deceleration_mps2 = kNaN; })
                .find("controlled_stop_deceleration_mps2"),
            std::string::npos);
  EXPECT_NE(error_of([](auto& c) { c.max_consecutive_e2e_errors = 0; })
                .find("max_consecutive_e2e_errors"),
            std::string::npos);
  EXPECT_NE(error_of([](auto& c) { c.arm_min_brake_fraction = 0.0; }).find("arm_min_brake"),
            std::string::npos);
  EXPECT_NE(error_of([](auto& c) { c.hold_brake_fraction = 1.5; }).find("hold_brake_fraction"),
            std::string::npos);
  EXPECT_NE(error_of([](auto& c) { c.obstacle_margin_m = -1.0; }).find("obstacle_margin_m"),
            std::string::npos);
}

// --- Boot and arming -------------------------------------------------------------------------

TEST_F(Supervisor, GivenBoot_WhenNoCommand_ThenStandbyWithBrakeHeldAndNoThrottle) {
  for (int k = 0; k < 100; ++k) {
    const SupervisorOutput out = StepWith();
    EXPECT_EQ(out.mode, SupervisorMode::kStandby);
    EXPECT_TRUE(IsHold(out));
    EXPECT_EQ(out.demand.throttle_fraction, 0.0);
    EXPECT_FALSE(out.demand.steering_active);
    EXPECT_EQ(out.demand.gear, Gear::kPark);
    EXPECT_EQ(out.latched_faults, 0U);
    EXPECT_FALSE(out.link_ok);
  }
}

TEST_F(Supervisor, GivenStandby_WhenSafeFirstCommand_ThenDrivesAndAppliesCommands) {
  const SupervisorOutput armed = StepWith(SafeFirst());
  EXPECT_EQ(armed.mode, SupervisorMode::kDriving);
  EXPECT_TRUE(armed.accepted_command.has_value());
  EXPECT_EQ(armed.demand.brake.fraction, 0.5);  // the operator's pedal
  const SupervisorOutput out = StepWith(Command(0.3, 0.0, 0.1));
  EXPECT_EQ(out.mode, SupervisorMode::kDriving);
  EXPECT_EQ(out.demand.throttle_fraction, 0.3);
  EXPECT_EQ(out.demand.brake.mode, BrakeMode::kFraction);
  EXPECT_EQ(out.demand.brake.fraction, 0.0);
  EXPECT_EQ(out.demand.steering_angle_rad, 0.1);
  EXPECT_TRUE(out.demand.steering_active);
  EXPECT_EQ(out.demand.gear, Gear::kDrive);
}

TEST_F(Supervisor, GivenStandby_WhenEnableWithThrottlePressed_ThenRefused) {
  const SupervisorOutput out = StepWith(Command(0.2, 0.5));
  EXPECT_FALSE(out.accepted_command.has_value());
  EXPECT_EQ(out.command_rejection, Rejection::kNotArmed);  // no one commands yet
  EXPECT_EQ(out.mode, SupervisorMode::kStandby);
  EXPECT_EQ(out.demand.throttle_fraction, 0.0);
  EXPECT_EQ(out.refused_arm_count, 1U);
  // Holding the throttle does not arm later either.
  EXPECT_EQ(Drive(Command(0.2, 0.5), 20).mode, SupervisorMode::kStandby);
}

TEST_F(Supervisor, GivenStandby_WhenEnableWithoutBrakePressed_ThenRefused) {
  EXPECT_EQ(StepWith(Command(0.0, 0.1)).mode, SupervisorMode::kStandby);
  EXPECT_EQ(last_.refused_arm_count, 1U);
}

TEST_F(Supervisor, GivenStandby_WhenSafeCommandWithoutEnable_ThenStaysInStandby) {
  EXPECT_EQ(StepWith(Command(0.0, 0.5, 0.0, Gear::kDrive, false)).mode, SupervisorMode::kStandby);
  EXPECT_EQ(last_.refused_arm_count, 0U);
}

TEST_F(Supervisor, GivenStandby_WhenSafeFirstCommandCarriesEmergencyStop_ThenEmergencyStop) {
  DriverCommand command = SafeFirst();
  command.emergency_stop = true;
  const SupervisorOutput out = StepWith(command);
  EXPECT_EQ(out.mode, SupervisorMode::kEmergencyStop);
  // A command that carries the stop is no safe first command: its writer does not become the
  // commander, and the refused arming is counted.
  EXPECT_FALSE(out.accepted_command.has_value());
  EXPECT_EQ(out.command_rejection, Rejection::kNotArmed);
  EXPECT_EQ(out.refused_arm_count, 1U);
}

TEST_F(Supervisor, GivenStandby_WhenSafeFirstCommandIsTooOld_ThenRefused) {
  DriverCommand command = SafeFirst();
  command.source_time_s -= 0.2;
  const SupervisorOutput out = StepWith(command);
  EXPECT_EQ(out.mode, SupervisorMode::kStandby);
  EXPECT_EQ(out.command_rejection, Rejection::kTooOld);
}

// --- Link loss -------------------------------------------------------------------------------

TEST_F(Supervisor, GivenDriving_WhenNoCommandFor100ms_ThenBrakesAt2p5AndHolds) {
  GivenDriving(4.0, 0.4, 0.2);
  // The last command arrived two steps ago at most; 100 ms after it the link is lost.
  const DriverCommand last = Command(0.4, 0.0, 0.2);
  StepWith(last);  // t = 0
  for (int k = 1; k <= 19; ++k) {  // t = 5 .. 95 ms: still within the timeout
    ASSERT_EQ(StepWith().mode, SupervisorMode::kDriving) << k;
    ASSERT_EQ(last_.demand.throttle_fraction, 0.4);
  }
  StepWith();                                // t = 100 ms: the boundary, either way
  const SupervisorOutput lost = StepWith();  // t = 105 ms
  EXPECT_FALSE(lost.link_ok);
  EXPECT_EQ(lost.mode, SupervisorMode::kStopping);
  EXPECT_EQ(lost.stop_cause, StopCause::kLinkLoss);
  EXPECT_EQ(lost.demand.throttle_fraction, 0.0);
  EXPECT_EQ(lost.demand.brake.mode, BrakeMode::kDeceleration);
  EXPECT_DOUBLE_EQ(lost.demand.brake.deceleration_mps2, 2.5);
  EXPECT_EQ(lost.demand.steering_angle_rad, 0.2);  // held
  BrakeToStandstill();
  EXPECT_EQ(last_.mode, SupervisorMode::kStopping);
  EXPECT_TRUE(IsHold(last_));
  EXPECT_EQ(last_.demand.steering_angle_rad, 0.2);
  // And it keeps holding.
  for (int k = 0; k < 400; ++k) ASSERT_TRUE(IsHold(StepWith()));
}

TEST_F(Supervisor, GivenDriving_WhenCommandsAreLateButWithinTimeout_ThenKeepsDriving) {
  GivenDriving();
  // A command every 95 ms: slow, but never 100 ms without one.
  for (int n = 0; n < 20; ++n) {
    StepWith(Command(0.4, 0.0));
    for (int k = 0; k < 18; ++k) ASSERT_EQ(StepWith().mode, SupervisorMode::kDriving);
  }
}

TEST(SupervisorConfigured, GivenLinkLossTimeoutOf50ms_WhenNoCommandFor55ms_ThenStops) {
  SafetySupervisorConfig config;
  config.link_loss_timeout_s = 0.050;
  config.controlled_stop_deceleration_mps2 = 1.5;
  SafetySupervisor supervisor(config);
  SupervisorInput input;
  input.now_s = 10.0;
  DriverCommand command;
  command.sequence_number = 1;
  command.source_time_s = 10.0;
  command.brake_fraction = 0.5;
  command.gear = Gear::kDrive;
  command.enable = true;
  input.commands = std::span<const DriverCommand>{&command, 1};
  ASSERT_EQ(supervisor.Step(input).mode, SupervisorMode::kDriving);
  input.commands = {};
  input.speed_mps = 2.0;
  input.now_s = 10.045;
  EXPECT_EQ(supervisor.Step(input).mode, SupervisorMode::kDriving);
  input.now_s = 10.055;
  const SupervisorOutput out = supervisor.Step(input);
  EXPECT_EQ(out.mode, SupervisorMode::kStopping);
  EXPECT_DOUBLE_EQ(out.demand.brake.deceleration_mps2, 1.5);
}

TEST_F(Supervisor, GivenLinkLossStop_WhenCommandsResumeWithThrottle_ThenStaysStopped) {
  GivenDriving(3.0, 0.4);
  for (int k = 0; k < 21; ++k) StepWith();
  ASSERT_EQ(last_.mode, SupervisorMode::kStopping);
  // The link comes back with the operator still on the throttle: no resumption.
  const SupervisorOutput out = Drive(Command(0.4, 0.0), 200);
  EXPECT_TRUE(out.link_ok);
  EXPECT_EQ(out.mode, SupervisorMode::kStopping);
  EXPECT_EQ(out.demand.throttle_fraction, 0.0);
  EXPECT_GT(out.refused_arm_count, 0U);
}

TEST_F(Supervisor, GivenLinkLossStop_WhenFreshSafeFirstCommand_ThenDrivesAgain) {
  GivenDriving(3.0, 0.4);
  for (int k = 0; k < 21; ++k) StepWith();
  ASSERT_EQ(last_.mode, SupervisorMode::kStopping);
  BrakeToStandstill();
  EXPECT_EQ(StepWith(SafeFirst()).mode, SupervisorMode::kDriving);
  EXPECT_EQ(StepWith(Command(0.3, 0.0)).demand.throttle_fraction, 0.3);
}

TEST_F(Supervisor, GivenDriving_WhenOnlyRejectedCommandsArrive_ThenLinkLossStop) {
  GivenDriving();
  DriverCommand stale = Command(0.4, 0.0);
  for (int k = 0; k < 30; ++k) {
    stale.source_time_s = Now() - 0.5;  // always too old
    ++stale.sequence_number;
    StepWith(stale);
  }
  EXPECT_EQ(last_.mode, SupervisorMode::kStopping);
  EXPECT_EQ(last_.stop_cause, StopCause::kLinkLoss);
  EXPECT_GE(last_.Rejected(Rejection::kTooOld), 30U);
}

TEST_F(Supervisor, GivenDriving_WhenDeadManReleased_ThenControlledStopAndHold) {
  GivenDriving(3.0, 0.4, -0.1);
  const SupervisorOutput out = StepWith(Command(0.4, 0.0, -0.1, Gear::kDrive, false));
  EXPECT_EQ(out.mode, SupervisorMode::kStopping);
  EXPECT_EQ(out.stop_cause, StopCause::kDeadManReleased);
  EXPECT_EQ(out.demand.throttle_fraction, 0.0);
  EXPECT_EQ(out.demand.brake.mode, BrakeMode::kDeceleration);
  BrakeToStandstill();
  EXPECT_TRUE(IsHold(last_));
}

// --- Emergency stop --------------------------------------------------------------------------

TEST_F(Supervisor, GivenDriving_WhenMasterEmergencyStop_ThenMaximumBrakeAtOnceAndLatched) {
  GivenDriving(3.0, 0.4, 0.15);
  DriverCommand command = Command(0.4, 0.0, 0.15);
  command.emergency_stop = true;
  const SupervisorOutput out = StepWith(command);
  EXPECT_EQ(out.mode, SupervisorMode::kEmergencyStop);
  EXPECT_TRUE(IsMaximumBrake(out));
  EXPECT_EQ(out.demand.throttle_fraction, 0.0);
  EXPECT_EQ(out.demand.steering_angle_rad, 0.15);
  EXPECT_NE(out.latched_faults & fault::kEmergencyStopCommand, 0U);
  // Released and driven again: still stopped at maximum brake, standing or not.
  Drive(Command(0.4, 0.0, 0.15), 50);
  EXPECT_EQ(last_.mode, SupervisorMode::kEmergencyStop);
  input_.speed_mps = 0.0;
  EXPECT_TRUE(IsMaximumBrake(StepWith(SafeFirst())));
  EXPECT_EQ(last_.mode, SupervisorMode::kEmergencyStop);
}

TEST_F(Supervisor, GivenDriving_WhenLocalEmergencyStop_ThenMaximumBrakeAtOnceAndLatched) {
  GivenDriving();
  input_.local_emergency_stop = true;
  const SupervisorOutput out = StepWith(Command(0.4, 0.0));
  EXPECT_EQ(out.mode, SupervisorMode::kEmergencyStop);
  EXPECT_TRUE(IsMaximumBrake(out));
  EXPECT_NE(out.latched_faults & fault::kEmergencyStopLocal, 0U);
  input_.local_emergency_stop = false;
  EXPECT_EQ(Drive(Command(0.0, 0.5), 20).mode, SupervisorMode::kEmergencyStop);
}

TEST_F(Supervisor, GivenDriving_WhenEmergencyStopTopicEngaged_ThenMaximumBrake) {
  GivenDriving();
  input_.remote_emergency_stop = true;
  const SupervisorOutput out = StepWith();
  EXPECT_EQ(out.mode, SupervisorMode::kEmergencyStop);
  EXPECT_NE(out.latched_faults & fault::kEmergencyStopRemote, 0U);
}

TEST_F(Supervisor, GivenEmergencyStopTopicEngaged_WhenEveryStationReleases_ThenStaysLatchedUntilAReset) {
  GivenDriving();
  input_.remote_emergency_stop = true;
  StepWith(Command(0.0, 0.5));
  BrakeToStandstill(Command(0.0, 0.5));
  input_.remote_emergency_stop = false;  // every station released
  // The operator's safe first commands, at standstill and for a second: no reset, no driving.
  const SupervisorOutput released = Drive(SafeFirst(), 200);
  EXPECT_EQ(released.mode, SupervisorMode::kEmergencyStop);
  EXPECT_NE(released.latched_faults & fault::kEmergencyStopRemote, 0U);
  EXPECT_TRUE(IsMaximumBrake(released));
  EXPECT_EQ(released.demand.throttle_fraction, 0.0);
  // The reset returns to standby, and only the next safe first command drives.
  DriverCommand reset = SafeFirst();
  reset.reset_request = true;
  EXPECT_EQ(StepWith(reset).mode, SupervisorMode::kStandby);
  EXPECT_EQ(StepWith(SafeFirst()).mode, SupervisorMode::kDriving);
}

TEST_F(Supervisor, GivenDriving_WhenRejectedCommandCarriesEmergencyStop_ThenStillStops) {
  GivenDriving();
  DriverCommand command = Command(kNaN, 0.0);
  command.emergency_stop = true;
  const SupervisorOutput out = StepWith(command);
  EXPECT_EQ(out.command_rejection, Rejection::kNotFinite);
  EXPECT_EQ(out.mode, SupervisorMode::kEmergencyStop);
}

TEST_F(Supervisor, GivenEmergencyStop_WhenResetWhileStillEngaged_ThenRefused) {
  GivenDriving();
  input_.local_emergency_stop = true;
  StepWith();
  input_.speed_mps = 0.0;
  input_.reset_request = true;
  const SupervisorOutput out = StepWith();
  EXPECT_EQ(out.mode, SupervisorMode::kEmergencyStop);
  EXPECT_EQ(out.refused_reset_count, 1U);
}

TEST_F(Supervisor, GivenEmergencyStop_WhenResetWhileMoving_ThenRefused) {
  GivenDriving();
  input_.local_emergency_stop = true;
  StepWith();
  input_.local_emergency_stop = false;
  input_.reset_request = true;  // still at 3 m/s
  EXPECT_EQ(StepWith().mode, SupervisorMode::kEmergencyStop);
  EXPECT_EQ(last_.refused_reset_count, 1U);
}

TEST_F(Supervisor, GivenEmergencyStop_WhenReleasedResetAndFreshSafeCommand_ThenDrives) {
  GivenDriving();
  DriverCommand command = Command(0.4, 0.0);
  command.emergency_stop = true;
  StepWith(command);
  BrakeToStandstill();
  // The master releases its stop; a reset at standstill returns to standby, not to driving.
  StepWith(Command(0.0, 0.5));
  ASSERT_EQ(last_.mode, SupervisorMode::kEmergencyStop);
  input_.reset_request = true;
  const SupervisorOutput reset = StepWith(SafeFirst());
  EXPECT_EQ(reset.mode, SupervisorMode::kStandby);  // not armed in the reset step itself
  EXPECT_EQ(reset.latched_faults, 0U);
  EXPECT_TRUE(IsHold(reset));
  EXPECT_EQ(StepWith(SafeFirst()).mode, SupervisorMode::kDriving);
}

// --- Obstacles -------------------------------------------------------------------------------

// At 3 m/s with the defaults: 3 * 0.2 + 9 / (2 * 3) + 0.5 = 2.6 m.
constexpr double kStoppingDistanceAt3mps_m = 2.6;

// The obstacle stop brakes with everything until the vehicle stands: a vehicle still creeping
// just above the standstill speed is moving, one just below it is held.
TEST_F(Supervisor, GivenObstacleStop_WhenCreepingJustAboveStandstill_ThenFullBrakeUntilBelowIt) {
  GivenDriving(3.0, 0.4);
  input_.ranges.laser = {true, 1.0};
  ASSERT_EQ(StepWith(Command(0.4, 0.0)).mode, SupervisorMode::kObstacleStop);
  input_.speed_mps = 2.0 * config_.standstill_speed_mps;
  EXPECT_TRUE(IsMaximumBrake(StepWith()));
  input_.speed_mps = 0.5 * config_.standstill_speed_mps;
  EXPECT_TRUE(IsHold(StepWith()));
}

TEST_F(Supervisor, GivenDrivingForward_WhenLaserRangeBelowStoppingDistance_ThenBrakesRegardlessOfThrottle) {
  GivenDriving(3.0, 0.6);
  input_.ranges.laser = {true, kStoppingDistanceAt3mps_m + 0.01};
  EXPECT_EQ(Drive(Command(0.6, 0.0), 4).mode, SupervisorMode::kDriving);
  input_.ranges.laser = {true, kStoppingDistanceAt3mps_m - 0.01};
  const SupervisorOutput out = StepWith(Command(0.6, 0.0, 0.05));
  EXPECT_TRUE(out.obstacle_in_path);
  EXPECT_EQ(out.mode, SupervisorMode::kObstacleStop);
  EXPECT_EQ(out.demand.throttle_fraction, 0.0);
  EXPECT_TRUE(IsMaximumBrake(out));
  EXPECT_EQ(out.demand.steering_angle_rad, 0.05);  // the operator may still steer
  EXPECT_EQ(out.latched_faults, 0U);
}

TEST_F(Supervisor, GivenDrivingForward_WhenFrontUltrasonicShort_ThenObstacleStop) {
  GivenDriving(1.0, 0.3);
  input_.ranges.ultrasonic[static_cast<std::size_t>(Ultrasonic::kFrontRight)] = {true, 0.7};
  EXPECT_EQ(StepWith().mode, SupervisorMode::kObstacleStop);
}

TEST_F(Supervisor, GivenObstacleStop_WhenWayClearButThrottleHeld_ThenStaysStopped) {
  GivenDriving(3.0, 0.6);
  input_.ranges.laser = {true, 2.0};
  StepWith(Command(0.6, 0.0));
  ASSERT_EQ(last_.mode, SupervisorMode::kObstacleStop);
  BrakeToStandstill(Command(0.6, 0.0));
  EXPECT_TRUE(IsHold(last_));
  input_.ranges.laser = {true, 10.0};
  EXPECT_EQ(Drive(Command(0.6, 0.0), 50).mode, SupervisorMode::kObstacleStop);
  EXPECT_EQ(last_.demand.throttle_fraction, 0.0);
}

TEST_F(Supervisor, GivenObstacleStop_WhenThrottleReleasedButStillBlocked_ThenStaysStopped) {
  GivenDriving(3.0, 0.6);
  input_.ranges.laser = {true, 2.0};
  StepWith(Command(0.6, 0.0));
  BrakeToStandstill(Command(0.6, 0.0));
  input_.ranges.laser = {true, 0.3};  // within the 0.5 m margin even at rest
  EXPECT_EQ(Drive(Command(0.0, 0.0), 50).mode, SupervisorMode::kObstacleStop);
  // Just beyond the margin but inside the hysteresis: still blocked.
  input_.ranges.laser = {true, 0.55};
  EXPECT_EQ(Drive(Command(0.0, 0.0), 10).mode, SupervisorMode::kObstacleStop);
}

TEST_F(Supervisor, GivenObstacleStop_WhenClearAndThrottleReleased_ThenDrivesAgain) {
  GivenDriving(3.0, 0.6);
  input_.ranges.laser = {true, 2.0};
  StepWith(Command(0.6, 0.0));
  BrakeToStandstill(Command(0.6, 0.0));
  input_.ranges.laser = {true, 10.0};
  EXPECT_EQ(StepWith(Command(0.0, 0.0)).mode, SupervisorMode::kDriving);
  EXPECT_EQ(StepWith(Command(0.2, 0.0)).demand.throttle_fraction, 0.2);
}

TEST_F(Supervisor, GivenReverseGear_WhenRearUltrasonicShort_ThenObstacleStop) {
  GivenDriving(-1.0, 0.3, 0.0, Gear::kReverse);
  input_.ranges.ultrasonic[static_cast<std::size_t>(Ultrasonic::kRearLeft)] = {true, 0.6};
  EXPECT_EQ(StepWith(Command(0.3, 0.0, 0.0, Gear::kReverse)).mode, SupervisorMode::kObstacleStop);
}

TEST_F(Supervisor, GivenReverseGear_WhenFrontRangesShort_ThenIgnored) {
  GivenDriving(-1.0, 0.3, 0.0, Gear::kReverse);
  input_.ranges.laser = {true, 0.2};
  input_.ranges.ultrasonic[static_cast<std::size_t>(Ultrasonic::kFrontLeft)] = {true, 0.2};
  input_.ranges.ultrasonic[static_cast<std::size_t>(Ultrasonic::kFrontRight)] = {true, 0.2};
  EXPECT_EQ(Drive(Command(0.3, 0.0, 0.0, Gear::kReverse), 10).mode, SupervisorMode::kDriving);
}

TEST_F(Supervisor, GivenForwardGear_WhenRearUltrasonicShort_ThenIgnored) {
  GivenDriving(2.0, 0.3);
  input_.ranges.ultrasonic[static_cast<std::size_t>(Ultrasonic::kRearRight)] = {true, 0.2};
  EXPECT_EQ(Drive(Command(0.3, 0.0), 10).mode, SupervisorMode::kDriving);
}

TEST_F(Supervisor, GivenDriveGearRollingBackwards_WhenRearUltrasonicShort_ThenObstacleStop) {
  GivenDriving(-0.8, 0.0);
  input_.ranges.ultrasonic[static_cast<std::size_t>(Ultrasonic::kRearRight)] = {true, 0.6};
  EXPECT_EQ(StepWith().mode, SupervisorMode::kObstacleStop);
}

TEST_F(Supervisor, GivenObstacleStopInFront_WhenReverseSelectedAndThrottleReleased_ThenDrivesAway) {
  GivenDriving(3.0, 0.6);
  input_.ranges.laser = {true, 2.0};
  StepWith(Command(0.6, 0.0));
  BrakeToStandstill(Command(0.6, 0.0));
  input_.ranges.laser = {true, 0.3};
  EXPECT_EQ(StepWith(Command(0.0, 0.0, 0.0, Gear::kReverse)).mode, SupervisorMode::kDriving);
  EXPECT_EQ(last_.demand.gear, Gear::kReverse);
}

TEST_F(Supervisor, GivenDriving_WhenRangeInvalid_ThenIgnoredButNaNValidRangeBlocks) {
  GivenDriving(3.0, 0.5);
  input_.ranges.laser = {false, 0.1};
  EXPECT_EQ(Drive(Command(0.5, 0.0), 10).mode, SupervisorMode::kDriving);
  input_.ranges.laser = {true, kNaN};
  EXPECT_EQ(StepWith().mode, SupervisorMode::kObstacleStop);
}

TEST_F(Supervisor, GivenLinkLossStop_WhenObstacleAppears_ThenMaximumBrake) {
  GivenDriving(3.0, 0.4);
  for (int k = 0; k < 21; ++k) StepWith();
  ASSERT_EQ(last_.demand.brake.mode, BrakeMode::kDeceleration);
  input_.ranges.laser = {true, 1.0};
  EXPECT_TRUE(IsMaximumBrake(StepWith()));
  EXPECT_EQ(last_.mode, SupervisorMode::kStopping);
}

// --- CAN faults ------------------------------------------------------------------------------

TEST_F(Supervisor, GivenDriving_WhenFeedbackFrameTimesOut_ThenFaultStopLatched) {
  GivenDriving(3.0, 0.4, 0.1);
  input_.can.of(can::Ecu::kSteering).feedback_timeout = true;
  const SupervisorOutput out = StepWith(Command(0.4, 0.0, 0.1));
  EXPECT_EQ(out.mode, SupervisorMode::kFaultStop);
  EXPECT_TRUE(IsMaximumBrake(out));
  EXPECT_EQ(out.demand.throttle_fraction, 0.0);
  EXPECT_EQ(out.demand.steering_angle_rad, 0.1);
  EXPECT_EQ(out.latched_faults, fault::FeedbackTimeout(can::Ecu::kSteering));
  // The frame comes back: the fault stays latched.
  input_.can.of(can::Ecu::kSteering).feedback_timeout = false;
  EXPECT_EQ(Drive(Command(0.4, 0.0, 0.1), 40).mode, SupervisorMode::kFaultStop);
  EXPECT_EQ(last_.latched_faults, fault::FeedbackTimeout(can::Ecu::kSteering));
}

TEST_F(Supervisor, GivenDriving_WhenE2eErrorsReachThreeInARow_ThenFaultStop) {
  GivenDriving();
  EcuHealth& brake = input_.can.of(can::Ecu::kBrake);
  brake.consecutive_e2e_errors = 2;
  EXPECT_EQ(StepWith().mode, SupervisorMode::kDriving);
  brake.consecutive_e2e_errors = 3;
  EXPECT_EQ(StepWith().mode, SupervisorMode::kFaultStop);
  EXPECT_EQ(last_.latched_faults, fault::E2eErrors(can::Ecu::kBrake));
}

TEST_F(Supervisor, GivenDriving_WhenBusOff_ThenFaultStop) {
  GivenDriving();
  input_.can.bus_off = true;
  EXPECT_EQ(StepWith().mode, SupervisorMode::kFaultStop);
  EXPECT_EQ(last_.latched_faults, fault::kBusOff);
}

TEST_F(Supervisor, GivenDriving_WhenActuatorDoesNotFollow_ThenFaultStop) {
  GivenDriving();
  input_.can.of(can::Ecu::kDrive).tracking_error = true;
  EXPECT_EQ(StepWith().mode, SupervisorMode::kFaultStop);
  EXPECT_EQ(last_.latched_faults, fault::TrackingError(can::Ecu::kDrive));
}

TEST_F(Supervisor, GivenDriving_WhenEcuReportsFatalFault_ThenFaultStop) {
  GivenDriving();
  input_.can.of(can::Ecu::kBrake).reports_fault = true;
  EXPECT_EQ(StepWith().mode, SupervisorMode::kFaultStop);
  EXPECT_EQ(last_.latched_faults, fault::EcuReported(can::Ecu::kBrake));
}

TEST(SupervisedEcus, AreEveryNodeOfTheBusButTheSlaveInNodeIdOrder) {
  std::vector<can::Ecu> others;
  for (const can::Ecu ecu : can::kAllEcus) {
    if (ecu != can::Ecu::kSlave) others.push_back(ecu);
  }
  EXPECT_EQ(std::vector<can::Ecu>(kSupervisedEcus.begin(), kSupervisedEcus.end()), others);
  for (std::size_t i = 0; i < kSupervisedEcus.size(); ++i) {
    EXPECT_EQ(SupervisedIndex(kSupervisedEcus[i]), i);
  }
}

TEST(SupervisorFaultBits, PerEcuBitsKeepTheirDocumentedPlaces) {
  // Bits 8..12, 13..17, 18..22 and 23..27, steering first and the IMU last: the layout that
  // the Health message's readers decode.
  EXPECT_EQ(fault::FeedbackTimeout(can::Ecu::kSteering), 1U << 8);
  EXPECT_EQ(fault::FeedbackTimeout(can::Ecu::kImu), 1U << 12);
  EXPECT_EQ(fault::E2eErrors(can::Ecu::kBrake), 1U << 14);
  EXPECT_EQ(fault::TrackingError(can::Ecu::kDrive), 1U << 20);
  EXPECT_EQ(fault::EcuReported(can::Ecu::kSensor), 1U << 26);
  EXPECT_EQ(fault::EcuReported(can::Ecu::kImu), 1U << 27);
}

TEST(SupervisorFaultBits, AreDistinctAndFitInThirtyTwoBits) {
  std::uint32_t seen = fault::kAnyEmergencyStop | fault::kBusOff | fault::kSpeedInvalid |
                       fault::kClockInvalid;
  for (const can::Ecu ecu : kSupervisedEcus) {
    for (std::uint32_t bit : {fault::FeedbackTimeout(ecu), fault::E2eErrors(ecu),
                              fault::TrackingError(ecu), fault::EcuReported(ecu)}) {
      EXPECT_NE(bit, 0U);
      EXPECT_EQ(seen & bit, 0U) << "bit reused: " << bit;
      seen |= bit;
    }
  }
}

TEST_F(Supervisor, GivenDriving_WhenSpeedIsNaN_ThenFaultStop) {
  GivenDriving();
  input_.speed_mps = kNaN;
  const SupervisorOutput out = StepWith();
  EXPECT_EQ(out.mode, SupervisorMode::kFaultStop);
  EXPECT_EQ(out.latched_faults, fault::kSpeedInvalid);
  EXPECT_TRUE(IsMaximumBrake(out));
}

// A speed that is not a number is never taken for slow or for standing still: the facing
// range at 3 m is in the path of a vehicle of unknown speed, and the fault stop brakes with
// everything until a real speed says the vehicle stands.
TEST_F(Supervisor, GivenDriving_WhenSpeedIsNaN_ThenARangeAheadIsInThePathAndTheBrakeStaysFull) {
  GivenDriving();
  input_.ranges.laser = {true, 3.0};
  input_.speed_mps = kNaN;
  for (int i = 0; i < 5; ++i) {
    const SupervisorOutput out = StepWith();
    EXPECT_TRUE(out.obstacle_in_path) << i;
    EXPECT_TRUE(IsMaximumBrake(out)) << i;
  }
}

TEST_F(Supervisor, GivenDriving_WhenClockIsNaN_ThenFaultStop) {
  GivenDriving();
  step_commands_.clear();
  input_.commands = step_commands_;
  input_.now_s = kNaN;
  const SupervisorOutput out = supervisor_.Step(input_);
  EXPECT_EQ(out.mode, SupervisorMode::kFaultStop);
  EXPECT_EQ(out.latched_faults & fault::kClockInvalid, fault::kClockInvalid);
}

TEST_F(Supervisor, GivenDriving_WhenClockRunsBackwards_ThenFaultStop) {
  GivenDriving();
  step_ -= 10;
  EXPECT_EQ(StepWith().mode, SupervisorMode::kFaultStop);
  EXPECT_EQ(last_.latched_faults, fault::kClockInvalid);
}

TEST_F(Supervisor, GivenFaultStop_WhenResetWhileFaultActive_ThenRefused) {
  GivenDriving();
  input_.can.bus_off = true;
  StepWith();
  input_.speed_mps = 0.0;
  input_.reset_request = true;
  EXPECT_EQ(StepWith().mode, SupervisorMode::kFaultStop);
  EXPECT_EQ(last_.refused_reset_count, 1U);
}

TEST_F(Supervisor, GivenFaultStop_WhenSafeCommandWithoutReset_ThenStaysStopped) {
  GivenDriving();
  input_.can.bus_off = true;
  StepWith();
  input_.can.bus_off = false;
  BrakeToStandstill();
  EXPECT_EQ(StepWith(SafeFirst()).mode, SupervisorMode::kFaultStop);
}

TEST_F(Supervisor, GivenFaultStop_WhenResetAfterClearAndFreshSafeCommand_ThenDrives) {
  GivenDriving();
  input_.can.bus_off = true;
  StepWith();
  input_.can.bus_off = false;
  BrakeToStandstill();
  // A safe command before the reset does not count for re-arming after it.
  StepWith(SafeFirst());
  input_.reset_request = true;
  EXPECT_EQ(StepWith().mode, SupervisorMode::kStandby);
  EXPECT_EQ(last_.latched_faults, 0U);
  EXPECT_EQ(Drive(Command(0.0, 0.0, 0.0, Gear::kDrive, false), 4).mode, SupervisorMode::kStandby);
  EXPECT_EQ(StepWith(SafeFirst()).mode, SupervisorMode::kDriving);
}

// --- Command validation ----------------------------------------------------------------------

TEST_F(Supervisor, GivenDriving_WhenSequenceIsReplayed_ThenRejectedAndCounted) {
  GivenDriving(3.0, 0.4);
  const DriverCommand command = Command(0.4, 0.0);
  EXPECT_TRUE(StepWith(command).accepted_command.has_value());
  DriverCommand replay = command;
  replay.throttle_fraction = 0.9;
  const SupervisorOutput out = StepWith(replay);
  EXPECT_FALSE(out.accepted_command.has_value());
  EXPECT_EQ(out.command_rejection, Rejection::kReplayed);
  EXPECT_EQ(out.Rejected(Rejection::kReplayed), 1U);
  EXPECT_EQ(out.demand.throttle_fraction, 0.4);  // the previous command stays applied
}

TEST_F(Supervisor, GivenDriving_WhenSequenceGoesBackwards_ThenRejectedAndCounted) {
  GivenDriving(3.0, 0.4);
  DriverCommand old = Command(0.9, 0.0);
  old.sequence_number -= 3;
  const SupervisorOutput out = StepWith(old);
  EXPECT_EQ(out.command_rejection, Rejection::kOutOfOrder);
  EXPECT_EQ(out.Rejected(Rejection::kOutOfOrder), 1U);
  EXPECT_EQ(out.demand.throttle_fraction, 0.4);
  // A gap forwards is fine (lost samples).
  sequence_ += 10;
  EXPECT_TRUE(StepWith(Command(0.5, 0.0)).accepted_command.has_value());
}

TEST_F(Supervisor, GivenDriving_WhenCommandOlderThanBound_ThenRejectedAndCounted) {
  GivenDriving(3.0, 0.4);
  DriverCommand command = Command(0.9, 0.0);
  command.source_time_s = Now() - 0.099;  // within the bound: accepted
  EXPECT_TRUE(StepWith(command).accepted_command.has_value());
  command = Command(0.9, 0.0);
  command.source_time_s = Now() - 0.101;
  const SupervisorOutput out = StepWith(command);
  EXPECT_EQ(out.command_rejection, Rejection::kTooOld);
  EXPECT_EQ(out.Rejected(Rejection::kTooOld), 1U);
}

TEST_F(Supervisor, GivenDriving_WhenCommandFromTheFuture_ThenRejected) {
  GivenDriving();
  DriverCommand command = Command(0.9, 0.0);
  command.source_time_s = Now() + 0.5;
  EXPECT_EQ(StepWith(command).command_rejection, Rejection::kFromTheFuture);
}

// The bounds probed just past them, both sides: a sequence number one behind the last, and a
// stamp just beyond the allowed lead.
TEST_F(Supervisor, GivenDriving_WhenSequenceIsOneBehindTheLast_ThenRejectedAsOutOfOrder) {
  GivenDriving(3.0, 0.4);
  DriverCommand behind = Command(0.9, 0.0);
  behind.sequence_number -= 2;  // Command() has taken the next number: the last is one behind it
  const SupervisorOutput out = StepWith(behind);
  EXPECT_EQ(out.command_rejection, Rejection::kOutOfOrder);
  EXPECT_EQ(out.demand.throttle_fraction, 0.4);
}

TEST_F(Supervisor, GivenDriving_WhenCommandLeadsJustPastTheBound_ThenRejected) {
  GivenDriving();
  DriverCommand within = Command(0.5, 0.0);
  within.source_time_s = Now() + 0.9 * config_.max_command_lead_s;
  EXPECT_TRUE(StepWith(within).accepted_command.has_value());
  DriverCommand beyond = Command(0.5, 0.0);
  beyond.source_time_s = Now() + 1.1 * config_.max_command_lead_s;
  EXPECT_EQ(StepWith(beyond).command_rejection, Rejection::kFromTheFuture);
}

TEST_F(Supervisor, GivenDriving_WhenAnyFieldIsNotFinite_ThenRejectedAndCounted) {
  GivenDriving(3.0, 0.4);
  for (int field = 0; field < 4; ++field) {
    DriverCommand command = Command(0.4, 0.0);
    if (field == 0) command.throttle_fraction = kNaN;
    if (field == 1) command.brake_fraction = std::numeric_limits<double>::infinity();
    if (field == 2) command.steering_angle_rad = kNaN;
    if (field == 3) command.source_time_s = kNaN;
    const SupervisorOutput out = StepWith(command);
    EXPECT_EQ(out.command_rejection, Rejection::kNotFinite) << field;
    EXPECT_EQ(out.demand.throttle_fraction, 0.4);
    EXPECT_TRUE(std::isfinite(out.demand.steering_angle_rad));
  }
  EXPECT_EQ(last_.Rejected(Rejection::kNotFinite), 4U);
}

TEST_F(Supervisor, GivenDriving_WhenFieldOutOfRange_ThenRejected) {
  GivenDriving();
  EXPECT_EQ(StepWith(Command(1.5, 0.0)).command_rejection, Rejection::kOutOfRange);
  EXPECT_EQ(StepWith(Command(0.2, -0.1)).command_rejection, Rejection::kOutOfRange);
  EXPECT_EQ(StepWith(Command(0.2, 0.0, 0.6)).command_rejection, Rejection::kOutOfRange);
  DriverCommand command = Command(0.2, 0.0);
  command.gear = static_cast<Gear>(7);
  EXPECT_EQ(StepWith(command).command_rejection, Rejection::kOutOfRange);
  EXPECT_EQ(last_.Rejected(Rejection::kOutOfRange), 4U);
}

TEST_F(Supervisor, GivenEmergencyStopReset_WhenMasterRestartsItsSequence_ThenAccepted) {
  GivenDriving();
  input_.local_emergency_stop = true;
  StepWith();
  input_.local_emergency_stop = false;
  BrakeToStandstill();
  input_.reset_request = true;
  StepWith();
  ASSERT_EQ(last_.mode, SupervisorMode::kStandby);
  sequence_ = 0;  // the master restarted
  EXPECT_EQ(StepWith(SafeFirst()).mode, SupervisorMode::kDriving);
}

// --- One commander -----------------------------------------------------------------------------

constexpr WriterId kMaster{{0x01, 0x0f, 0xaa}};
constexpr WriterId kStranger{{0x01, 0x0f, 0xbb}};
constexpr WriterId kNewMaster{{0x01, 0x0f, 0xcc}};

DriverCommand From(const WriterId& writer, DriverCommand command) {
  command.writer = writer;
  return command;
}

TEST_F(Supervisor, GivenDriving_WhenAnotherWriterSendsFullThrottleAtHigherSequences_ThenIgnoredAndCounted) {
  GivenDriving(3.0, 0.4, 0.1);  // the test fixture's writer commands
  for (int k = 0; k < 20; ++k) {
    // The stranger writes every step with sequence numbers far above the commander's.
    DriverCommand takeover = From(kStranger, Command(0.95, 0.0, -0.5));
    takeover.sequence_number = 1'000'000 + static_cast<std::uint64_t>(k);
    const std::array<DriverCommand, 2> both{takeover, Command(0.4, 0.0, 0.1)};
    input_.now_s = Now();
    input_.commands = both;
    last_ = supervisor_.Step(input_);
    ++step_;
    ASSERT_EQ(last_.mode, SupervisorMode::kDriving);
    ASSERT_EQ(last_.demand.throttle_fraction, 0.4);
    ASSERT_EQ(last_.demand.steering_angle_rad, 0.1);
  }
  EXPECT_EQ(last_.Rejected(Rejection::kNotCommander), 20U);
  ASSERT_EQ(last_.foreign_writer_count, 1U);
  EXPECT_EQ(last_.foreign_writers[0].writer, kStranger);
  EXPECT_EQ(last_.foreign_writers[0].rejected, 20U);
  ASSERT_TRUE(last_.commander.has_value());
  EXPECT_EQ(*last_.commander, WriterId{});
}

TEST_F(Supervisor, GivenDriving_WhenAnotherWriterSendsTheLargestSequenceNumber_ThenTheCommanderIsStillObeyed) {
  GivenDriving();
  DriverCommand lockout = From(kStranger, SafeFirst());
  lockout.sequence_number = UINT64_MAX;
  EXPECT_EQ(StepWith(lockout).command_rejection, Rejection::kNotCommander);
  const SupervisorOutput out = StepWith(Command(0.3, 0.0));
  EXPECT_TRUE(out.accepted_command.has_value());
  EXPECT_EQ(out.demand.throttle_fraction, 0.3);
}

TEST_F(Supervisor, GivenStandby_WhenAStrangerSendsTheFirstSafeFirstCommand_ThenItCommandsAndNoOneElse) {
  ASSERT_EQ(StepWith(From(kStranger, SafeFirst())).mode, SupervisorMode::kDriving);
  const SupervisorOutput out = StepWith(From(kMaster, SafeFirst()));
  EXPECT_EQ(out.command_rejection, Rejection::kNotCommander);
  EXPECT_EQ(*out.commander, kStranger);
}

TEST_F(Supervisor, GivenArmingInhibited_WhenASafeFirstCommandArrives_ThenRefusedUntilItIsLifted) {
  input_.arming_inhibited = true;  // just started: a station's stop may still be on its way
  const SupervisorOutput early = StepWith(SafeFirst());
  EXPECT_EQ(early.mode, SupervisorMode::kStandby);
  EXPECT_EQ(early.command_rejection, Rejection::kNotArmed);
  EXPECT_FALSE(early.commander.has_value());
  input_.arming_inhibited = false;
  EXPECT_EQ(StepWith(SafeFirst()).mode, SupervisorMode::kDriving);
}

TEST_F(Supervisor, GivenStandby_WhenWritersSendValidCommandsThatDoNotArm_ThenNoOneCommands) {
  const SupervisorOutput out = StepWith(From(kMaster, Command(0.0, 0.5, 0.0, Gear::kPark, false)));
  EXPECT_EQ(out.command_rejection, Rejection::kNotArmed);
  EXPECT_FALSE(out.commander.has_value());
  EXPECT_EQ(out.Rejected(Rejection::kNotArmed), 1U);
  EXPECT_EQ(out.refused_arm_count, 0U);  // it did not ask to drive
}

TEST_F(Supervisor, GivenCommanderLostWhileMoving_WhenAnotherWriterSendsASafeFirstCommand_ThenRefusedUntilStandstill) {
  GivenDriving(3.0);
  for (int k = 0; k < 21; ++k) StepWith();  // the commander falls silent: link loss
  ASSERT_EQ(last_.mode, SupervisorMode::kStopping);
  EXPECT_EQ(StepWith(From(kNewMaster, SafeFirst())).command_rejection, Rejection::kNotCommander);
  EXPECT_EQ(last_.mode, SupervisorMode::kStopping);
  BrakeToStandstill();
  // Now the role is vacant: the new writer takes over with a safe first command of its own.
  const SupervisorOutput out = StepWith(From(kNewMaster, SafeFirst()));
  EXPECT_EQ(out.mode, SupervisorMode::kDriving);
  EXPECT_EQ(*out.commander, kNewMaster);
}

TEST_F(Supervisor, GivenCommanderAlive_WhenStandingStillAndAnotherWriterSendsASafeFirstCommand_ThenRefused) {
  GivenDriving(0.0, 0.0);
  Drive(Command(0.0, 0.5, 0.0, Gear::kDrive, false), 10);  // dead-man released, still talking
  ASSERT_EQ(last_.mode, SupervisorMode::kStopping);
  EXPECT_EQ(StepWith(From(kNewMaster, SafeFirst())).command_rejection, Rejection::kNotCommander);
  EXPECT_EQ(last_.mode, SupervisorMode::kStopping);
}

TEST_F(Supervisor, GivenDriving_WhenAStrangersSampleCarriesTheEmergencyStop_ThenEmergencyStop) {
  GivenDriving();
  DriverCommand stop = From(kStranger, Command(kNaN, 0.0));
  stop.emergency_stop = true;
  stop.source_time_s -= 0.3;  // stale too
  const SupervisorOutput out = StepWith(stop);
  EXPECT_EQ(out.mode, SupervisorMode::kEmergencyStop);
  EXPECT_EQ(out.stop_cause, StopCause::kEmergencyStop);
  EXPECT_NE(out.latched_faults & fault::kEmergencyStopCommand, 0U);
}

TEST_F(Supervisor, GivenDriving_WhenTheCommandersInvalidSampleCarriesTheEmergencyStop_ThenEmergencyStop) {
  for (const auto& spoil : std::array<void (*)(DriverCommand&), 4>{
           [](DriverCommand& c) { c.throttle_fraction = kNaN; },
           [](DriverCommand& c) { c.source_time_s -= 0.3; },
           [](DriverCommand& c) { c.source_time_s += 0.3; },
           [](DriverCommand& c) { c.sequence_number = 1; }}) {
    SafetySupervisor supervisor{config_};
    DriverCommand first = SafeFirst();
    SupervisorInput input;
    input.now_s = Now();
    input.commands = std::span<const DriverCommand>{&first, 1};
    ASSERT_EQ(supervisor.Step(input).mode, SupervisorMode::kDriving);
    ++step_;
    DriverCommand stop = Command(0.4, 0.0);
    stop.emergency_stop = true;
    spoil(stop);
    input.now_s = Now();
    input.commands = std::span<const DriverCommand>{&stop, 1};
    const SupervisorOutput out = supervisor.Step(input);
    EXPECT_TRUE(out.command_rejection.has_value());
    EXPECT_EQ(out.mode, SupervisorMode::kEmergencyStop);
  }
}

TEST_F(Supervisor, GivenEmergencyStop_WhenAStrangerRequestsAReset_ThenRefusedAndOnlyTheCommanderResets) {
  GivenDriving(0.0, 0.0);
  input_.remote_emergency_stop = true;
  StepWith(Command(0.0, 0.5));
  input_.remote_emergency_stop = false;  // every station released
  DriverCommand reset = From(kStranger, Command(0.0, 0.5, 0.0, Gear::kDrive, false));
  reset.reset_request = true;
  EXPECT_EQ(StepWith(reset).mode, SupervisorMode::kEmergencyStop);
  DriverCommand mine = Command(0.0, 0.5, 0.0, Gear::kDrive, false);
  mine.reset_request = true;
  EXPECT_EQ(StepWith(mine).mode, SupervisorMode::kStandby);
  // A reset request is not a safe first command; a fresh one after it arms.
  DriverCommand still_resetting = SafeFirst();
  still_resetting.reset_request = true;
  EXPECT_EQ(StepWith(still_resetting).mode, SupervisorMode::kStandby);
  EXPECT_EQ(StepWith(SafeFirst()).mode, SupervisorMode::kDriving);
}

TEST_F(Supervisor, GivenEmergencyStopOnTheTopic_WhenTheCommanderRequestsAReset_ThenRefusedUntilReleased) {
  GivenDriving(0.0, 0.0);
  input_.remote_emergency_stop = true;
  DriverCommand reset = Command(0.0, 0.5, 0.0, Gear::kDrive, false);
  reset.reset_request = true;
  for (int k = 0; k < 10; ++k) {
    reset.sequence_number = ++sequence_;
    reset.source_time_s = Now();
    ASSERT_EQ(StepWith(reset).mode, SupervisorMode::kEmergencyStop);
  }
  EXPECT_GT(last_.refused_reset_count, 0U);
}

TEST_F(Supervisor, GivenDriving_WhenAStepComesLaterThanTheLinkLossTime_ThenStopsForALoopStallAndDoesNotDriveOn) {
  GivenDriving(2.6, 0.4);
  step_ += 400;  // the process was stopped for 2 s; the master went on sending
  const SupervisorOutput resumed = StepWith(Command(0.4, 0.0));
  EXPECT_EQ(resumed.mode, SupervisorMode::kStopping);
  EXPECT_EQ(resumed.stop_cause, StopCause::kLoopStall);
  EXPECT_EQ(resumed.demand.throttle_fraction, 0.0);
  // The operator's ordinary commands do not re-arm: only a safe first command does.
  EXPECT_EQ(Drive(Command(0.4, 0.0), 20).mode, SupervisorMode::kStopping);
}

TEST_F(Supervisor, EveryStopModeSaysItsCause) {
  GivenDriving(3.0);
  input_.ranges.laser = {true, 1.0};
  EXPECT_EQ(StepWith(Command(0.4, 0.0)).stop_cause, StopCause::kObstacle);
  input_.ranges.laser = {};
  input_.can.bus_off = true;
  EXPECT_EQ(StepWith(Command(0.0, 0.0)).stop_cause, StopCause::kFault);
  input_.local_emergency_stop = true;
  EXPECT_EQ(StepWith(Command(0.0, 0.0)).stop_cause, StopCause::kEmergencyStop);
}

TEST_F(Supervisor, GivenManyForeignWriters_ThenTheFirstEightAreToldApartAndTheRestCountedTogether) {
  GivenDriving();
  for (std::uint8_t w = 0; w < 12; ++w) {
    WriterId writer{};
    writer[15] = static_cast<std::uint8_t>(w + 1);
    StepWith(From(writer, Command(0.9, 0.0)));
    StepWith(Command(0.4, 0.0));
  }
  EXPECT_EQ(last_.foreign_writer_count, kMaxForeignWriters);
  EXPECT_EQ(last_.foreign_rejected_other, 12U - kMaxForeignWriters);
  EXPECT_EQ(last_.mode, SupervisorMode::kDriving);
}

// --- Never resumes by itself -----------------------------------------------------------------

// Random seeded inputs: whatever happens, throttle is only ever passed on in driving mode, and
// driving is only ever entered from a stop by a safe first command accepted in that step (or
// from an obstacle stop with the throttle released).
TEST(SupervisorProperty, StopsNeverResumeByThemselves) {
  const SafetySupervisorConfig config;
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int driving_steps = 0;
  int arms = 0;
  for (int run = 0; run < 50; ++run) {
    SafetySupervisor supervisor(config);
    SupervisorMode previous = SupervisorMode::kStandby;
    std::optional<DriverCommand> last_accepted;
    std::uint64_t sequence = 0;
    double speed_mps = 0.0;
    for (int k = 0; k < 4000; ++k) {
      SupervisorInput input;
      input.now_s = k * kStep_s;
      std::optional<DriverCommand> sent;
      if (unit(rng) < 0.45) {
        DriverCommand command;
        sequence += unit(rng) < 0.05 ? 0U : 1U;
        command.sequence_number = sequence;
        command.source_time_s = input.now_s - (unit(rng) < 0.05 ? 0.5 : 0.01);
        command.throttle_fraction = unit(rng) < 0.5 ? 0.0 : unit(rng);
        command.brake_fraction = unit(rng) < 0.5 ? 0.0 : unit(rng);
        command.steering_angle_rad = 0.5 * (unit(rng) - 0.5);
        command.gear = unit(rng) < 0.8 ? Gear::kDrive : Gear::kReverse;
        command.enable = unit(rng) < 0.9;
        command.emergency_stop = unit(rng) < 0.002;
        sent = command;
      }
      if (sent) input.commands = std::span<const DriverCommand>{&*sent, 1};
      input.local_emergency_stop = unit(rng) < 0.001;
      input.reset_request = unit(rng) < 0.01;
      input.can.bus_off = unit(rng) < 0.001;
      speed_mps = std::clamp(speed_mps + 0.1 * (unit(rng) - 0.5), -2.0, 5.0);
      if (unit(rng) < 0.02) speed_mps = 0.0;
      input.speed_mps = speed_mps;
      const double laser_range_m = 20.0 * unit(rng);
      input.ranges.laser = {unit(rng) < 0.5, laser_range_m};
      const SupervisorOutput out = supervisor.Step(input);
      if (out.accepted_command.has_value()) last_accepted = sent;
      if (out.demand.throttle_fraction > 0.0) {
        ASSERT_EQ(out.mode, SupervisorMode::kDriving);
      }
      if (out.mode == SupervisorMode::kDriving && previous != SupervisorMode::kDriving) {
        ASSERT_TRUE(last_accepted.has_value());
        ASSERT_LE(last_accepted->throttle_fraction, config.arm_max_throttle_fraction);
        if (previous != SupervisorMode::kObstacleStop) {
          ASSERT_TRUE(out.accepted_command.has_value()) << "run " << run << " step " << k;
          ASSERT_GE(sent->brake_fraction, config.arm_min_brake_fraction);
          ASSERT_TRUE(sent->enable);
        }
      }
      if (previous == SupervisorMode::kEmergencyStop || previous == SupervisorMode::kFaultStop) {
        ASSERT_NE(out.mode, SupervisorMode::kDriving) << "latched stop left without reset";
      }
      ASSERT_TRUE(std::isfinite(out.demand.steering_angle_rad));
      if (out.mode == SupervisorMode::kDriving) ++driving_steps;
      if (out.mode == SupervisorMode::kDriving && previous != SupervisorMode::kDriving) ++arms;
      previous = out.mode;
    }
  }
  // The sequences do exercise driving and re-arming, so the assertions above had work to do.
  EXPECT_GT(driving_steps, 1000);
  EXPECT_GT(arms, 50);
}

}  // namespace
}  // namespace teleop::slave

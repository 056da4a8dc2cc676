// The platform controller's state machine and its real-time promise, on the simulated platform.

#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "fake_iio_sysfs.hpp"

#include "teleop/can/in_process_can_bus.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"
#include "teleop/master/hw/canopen_leg_drives.hpp"
#include "teleop/master/hw/canopen_platform_emulator.hpp"
#include "teleop/master/hw/iio_potentiometers.hpp"
#include "teleop/master/hw/simulated_platform.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_controller.hpp"
#include "teleop/master/platform_setup.hpp"


namespace teleop::master {
namespace {

struct Rig {
  PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  hw::SimulatedPlatform plant;
  PlatformController controller;
  double t_s = 0.0;

  Rig()
      : plant(MakeSimulatedPlatformConfig(config, RestPose(config))),
        controller(MakeControllerConfig(config), plant, plant) {}

  static kinematics::PoseVector RestPose(const PlatformConfig& config) {
    kinematics::PoseVector rest = config.home;
    rest[2] -= 0.03;
    return rest;
  }
  void Step() {
    controller.Step(t_s);
    plant.Advance(config.controller.period_s);
    t_s += config.controller.period_s;
  }
  // Steps until the mode is `mode` or `limit_s` of simulated time passed.
  bool RunUntil(PlatformMode mode, double limit_s = 20.0) {
    const double end_s = t_s + limit_s;
    while (t_s < end_s) {
      Step();
      if (controller.status().mode == mode && controller.status().cycle > 1) {
        return true;
      }
    }
    return false;
  }
};

TEST(PlatformController, BootsOffHomesAndParksAtHome) {
  Rig rig;
  rig.Step();
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kOff);
  rig.controller.RequestEngage();  // refused: not homed
  rig.Step();
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kOff);
  rig.controller.RequestStart();
  rig.Step();
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kHoming);
  ASSERT_TRUE(rig.RunUntil(PlatformMode::kParked));
  EXPECT_EQ(rig.controller.status().faults, kFaultNone);
  EXPECT_NEAR((rig.plant.true_pose() - rig.config.home).head<3>().norm(), 0.0, 0.5e-3);
}

TEST(PlatformController, EngageNeedsAHomedFaultFreePlatformAndAFreshSource) {
  Rig rig;
  rig.controller.RequestStart();
  ASSERT_TRUE(rig.RunUntil(PlatformMode::kParked));
  rig.controller.RequestEngage();
  rig.Step();
  ASSERT_EQ(rig.controller.status().mode, PlatformMode::kEngaged);
  // No setpoint ever arrives: after the timeout the source is stale and the platform parks.
  ASSERT_TRUE(rig.RunUntil(PlatformMode::kParked, 5.0));
  EXPECT_NE(rig.controller.status().faults & kFaultStaleSetpoint, 0u);
  // Latched: engaging is refused until a reset.
  rig.controller.RequestEngage();
  rig.Step();
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kParked);
  rig.controller.RequestReset();
  rig.Step();
  EXPECT_EQ(rig.controller.status().faults, kFaultNone);
  rig.controller.RequestEngage();
  rig.Step();
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kEngaged);
}

TEST(PlatformController, OverrunStreakParksTheEngagedPlatform) {
  Rig rig;
  rig.controller.RequestStart();
  ASSERT_TRUE(rig.RunUntil(PlatformMode::kParked));
  rig.controller.RequestEngage();
  rig.Step();
  rig.controller.SetPoseRequest(rig.config.home, rig.t_s);
  rig.controller.ReportOverrunStreak(3, 10);  // below the limit: nothing
  rig.Step();
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kEngaged);
  rig.controller.SetPoseRequest(rig.config.home, rig.t_s);
  rig.controller.ReportOverrunStreak(10, 10);
  rig.Step();
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kParking);
  EXPECT_NE(rig.controller.status().faults & kFaultOverrun, 0u);
}

TEST(PlatformController, NonFiniteSetpointDoesNotMoveThePlatform) {
  Rig rig;
  rig.controller.RequestStart();
  ASSERT_TRUE(rig.RunUntil(PlatformMode::kParked));
  rig.controller.RequestEngage();
  kinematics::PoseVector bad = rig.config.home;
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 500; ++i) {
    rig.controller.SetPoseRequest(bad, rig.t_s);
    rig.Step();
  }
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kEngaged);
  EXPECT_TRUE(rig.controller.status().X_AB_commanded.allFinite());
  EXPECT_NEAR((rig.plant.true_pose() - rig.config.home).head<3>().norm(), 0.0, 0.5e-3);
}

// Forwards the simulated potentiometers' readings and keeps what the controller commands,
// beside the reading returned last before it.
class RecordingPotentiometers final : public hw::Potentiometers {
 public:
  explicit RecordingPotentiometers(hw::Potentiometers& inner) : inner_(inner) {}
  void Read(hw::PotentiometerReading& out) noexcept override {
    inner_.Read(out);
    returned_m_ = out.lengths_m;
  }
  void SetCommandedLengths(const kinematics::LegLengths& lengths_m) noexcept override {
    commanded_m = lengths_m;
    read_before_m = returned_m_;
    ++calls;
  }
  kinematics::LegLengths commanded_m = kinematics::LegLengths::Zero();
  kinematics::LegLengths read_before_m = kinematics::LegLengths::Zero();
  int calls = 0;

 private:
  hw::Potentiometers& inner_;
  kinematics::LegLengths returned_m_ = kinematics::LegLengths::Zero();
};

TEST(PlatformController, GivesThePotentiometersTheLengthsOfThePoseLastCommanded) {
  const PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  kinematics::PoseVector rest = config.home;
  rest[2] -= 0.03;
  hw::SimulatedPlatform plant{MakeSimulatedPlatformConfig(config, rest)};
  RecordingPotentiometers pots{plant};
  PlatformController controller{MakeControllerConfig(config), plant, pots};
  double t_s = 0.0;
  double largest_jump_m = 0.0;
  int holding_cycles = 0;
  kinematics::LegLengths previous_m = kinematics::LegLengths::Zero();
  // One cycle. While the drives hold, the lengths given are those read the cycle before
  // (nothing is commanded to move); while the limiter drives, those of its pose.
  const auto step = [&] {
    const PlatformMode mode_before = controller.status().mode;
    const kinematics::PoseVector commanded_before = controller.status().X_AB_commanded;
    const int calls_before = pots.calls;
    controller.Step(t_s);
    plant.Advance(config.controller.period_s);
    t_s += config.controller.period_s;
    // The first cycle has read nothing yet, so it gives nothing.
    ASSERT_EQ(pots.calls, calls_before + (controller.status().cycle > 1 ? 1 : 0));
    if (pots.calls == 0) return;
    if (mode_before == PlatformMode::kEngaged) {
      kinematics::LegSolution expected;
      kinematics::SolveInverseKinematics(config.potentiometers, commanded_before, expected);
      ASSERT_LT((pots.commanded_m - expected.lengths_m).cwiseAbs().maxCoeff(), 1e-12);
    } else if (mode_before != PlatformMode::kParking) {
      ASSERT_EQ(pots.commanded_m, pots.read_before_m);
      ++holding_cycles;
    }
    if (pots.calls > 1) {
      largest_jump_m =
          std::max(largest_jump_m, (pots.commanded_m - previous_m).cwiseAbs().maxCoeff());
    }
    previous_m = pots.commanded_m;
  };
  controller.RequestStart();
  for (int i = 0; i < 10000 && controller.status().mode != PlatformMode::kParked; ++i) step();
  ASSERT_EQ(controller.status().mode, PlatformMode::kParked);
  EXPECT_GT(holding_cycles, 100);  // off and homing
  controller.RequestEngage();
  step();
  ASSERT_EQ(controller.status().mode, PlatformMode::kEngaged);
  kinematics::PoseVector target = config.home;
  target[1] += 0.02;
  for (int i = 0; i < 300; ++i) {
    controller.SetPoseRequest(target, t_s);
    step();
  }
  EXPECT_GT((previous_m - pots.read_before_m).cwiseAbs().maxCoeff(), 0.0);
  // Homing 30 mm below home, parking up, tracking: the lengths given never jump by what
  // would read as a frozen channel's travel (the sample's frozen_travel_m is 10 mm).
  EXPECT_LT(largest_jump_m, 0.003);
}

// The controller on the IIO potentiometers of the sample configuration, over a fake sysfs
// tree whose codes follow the simulated platform's true potentiometer lengths: homing,
// parking and tracking raise no fault; a channel that freezes while the platform moves is
// named, and parks the platform.
TEST(PlatformController, AFrozenIioPotentiometerWhileTrackingIsNamedAndParks) {
  const PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  kinematics::PoseVector rest = config.home;
  rest[2] -= 0.03;
  hw::SimulatedPlatform plant{MakeSimulatedPlatformConfig(config, rest)};
  hw::test_support::FakeIio iio;
  const std::unique_ptr<hw::IioPotentiometers> pots = hw::MakeIioPotentiometers(
      TELEOP_SOURCE_DIR "/deploy/config/potentiometers_iio.yaml", iio.root());
  PlatformController controller{MakeControllerConfig(config), plant, *pots};
  constexpr int kFrozenLeg = 2;
  bool frozen = false;
  double t_s = 0.0;
  const auto step = [&] {
    const kinematics::LegLengths lengths_m = plant.TruePotentiometerLengths();
    for (int i = 0; i < kLegCount; ++i) {
      if (frozen && i == kFrozenLeg) continue;
      iio.SetRaw(i, std::lround(pots->RawOfLength(i, lengths_m[i])));
    }
    kinematics::PoseVector target = config.home;
    target[1] += 0.03 * std::sin(2.0 * M_PI * 0.5 * t_s);
    target[3] += 0.05 * std::sin(2.0 * M_PI * 0.25 * t_s);
    controller.SetPoseRequest(target, t_s);
    controller.Step(t_s);
    plant.Advance(config.controller.period_s);
    t_s += config.controller.period_s;
  };
  controller.RequestStart();
  for (int i = 0; i < 10000 && controller.status().mode != PlatformMode::kParked; ++i) step();
  ASSERT_EQ(controller.status().mode, PlatformMode::kParked);
  ASSERT_EQ(controller.status().faults, kFaultNone) << pots->DescribeFaults();
  controller.RequestEngage();
  for (int i = 0; i < 2000; ++i) step();
  ASSERT_EQ(controller.status().mode, PlatformMode::kEngaged) << pots->DescribeFaults();
  ASSERT_EQ(controller.status().faults, kFaultNone) << pots->DescribeFaults();
  ASSERT_EQ(pots->DescribeFaults(), "");

  frozen = true;
  for (int i = 0; i < 2000 && controller.status().faults == kFaultNone; ++i) step();
  EXPECT_NE(controller.status().faults & kFaultPotentiometer, 0u)
      << "faults " << controller.status().faults;
  EXPECT_EQ(controller.status().faults & kFaultMeasurementDisagree, 0u);
  EXPECT_EQ(pots->first_fault(kFrozenLeg).status, hw::IioChannelStatus::kFrozen);
  const std::string report = pots->DescribeFaults();
  EXPECT_NE(report.find("leg 3 (device '0-0052' at " + iio.Device(2).string() +
                        ", channel in_voltage_raw): frozen"),
            std::string::npos) << report;
  EXPECT_EQ(report.find("leg 1 "), std::string::npos) << report;
}

TEST(PlatformController, AStepOfTheLoopDoesNotAllocate) {
  Rig rig;
  rig.controller.RequestStart();
  ASSERT_TRUE(rig.RunUntil(PlatformMode::kParked));
  rig.controller.RequestEngage();
  rig.Step();
  const long before = teleop::testing::AllocationCount();
  for (int i = 0; i < 5000; ++i) {  // 5 s of following a moving setpoint
    kinematics::PoseVector request = rig.config.home;
    request[1] += 0.05 * std::sin(rig.t_s);
    request[3] += 0.1 * std::sin(2 * rig.t_s);
    rig.controller.SetPoseRequest(request, rig.t_s);
    rig.Step();
  }
  const long after = teleop::testing::AllocationCount();
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kEngaged);
  EXPECT_EQ(after - before, 0) << "allocations over 5000 cycles of controller and plant";
}

// Homes and engages the platform, then drives it 20 mm along y from home for 2 s.
void EngageAndMoveAway(Rig& rig, kinematics::PoseVector& target) {
  rig.controller.RequestStart();
  ASSERT_TRUE(rig.RunUntil(PlatformMode::kParked));
  rig.controller.RequestEngage();
  rig.Step();
  ASSERT_EQ(rig.controller.status().mode, PlatformMode::kEngaged);
  target = rig.config.home;
  target[1] += 0.02;
  for (int i = 0; i < 2000; ++i) {
    rig.controller.SetPoseRequest(target, rig.t_s);
    rig.Step();
  }
  ASSERT_EQ(rig.controller.status().mode, PlatformMode::kEngaged);
  ASSERT_GT((rig.plant.true_pose() - rig.config.home).head<3>().norm(), 0.015);
}

// Engaged away from home, one drive trips: the drive fault latches and holds the platform there.
void TripADriveAwayFromHome(Rig& rig) {
  kinematics::PoseVector target;
  ASSERT_NO_FATAL_FAILURE(EngageAndMoveAway(rig, target));
  rig.plant.InjectFault(hw::SimulatedFault::kDriveFault, 2);
  for (int i = 0; i < 500 && (rig.controller.status().faults & kFaultDrive) == 0; ++i) {
    rig.controller.SetPoseRequest(target, rig.t_s);
    rig.Step();
  }
  ASSERT_NE(rig.controller.status().faults & kFaultDrive, 0u);
  ASSERT_EQ(rig.controller.status().mode, PlatformMode::kParked);
}

// After a reset away from home: the platform goes home (parking), is parked there without a
// fault, and engages again at the next request.
void ExpectGoesHomeFaultFreeAndEngagesAgain(Rig& rig) {
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kParking);
  ASSERT_TRUE(rig.RunUntil(PlatformMode::kParked));
  EXPECT_EQ(rig.controller.status().faults, kFaultNone);
  EXPECT_NEAR((rig.plant.true_pose() - rig.config.home).head<3>().norm(), 0.0, 0.5e-3);
  rig.controller.RequestEngage();
  rig.Step();
  EXPECT_EQ(rig.controller.status().mode, PlatformMode::kEngaged);
}

// A fault that holds the platform where it is, away from home; then a reset and an engage in
// the same cycle: the engage is refused (engaging starts from home only), the platform goes
// home by itself, and there it engages again.
TEST(PlatformController, AnEngageAwayFromHomeIsRefusedAndThePlatformGoesHomeFirst) {
  Rig rig;
  ASSERT_NO_FATAL_FAILURE(TripADriveAwayFromHome(rig));
  ASSERT_GT((rig.plant.true_pose() - rig.config.home).head<3>().norm(), 0.015);
  rig.controller.RequestReset();
  rig.controller.RequestEngage();
  rig.Step();
  ASSERT_NO_FATAL_FAILURE(ExpectGoesHomeFaultFreeAndEngagesAgain(rig));
}

// The simulated drives with encoders that did not start counting at zero: each leg's count
// carries its own offset (a drive's position register holds whatever it held at power-up).
class OffsetEncoderDrives final : public hw::LegDrives {
 public:
  OffsetEncoderDrives(hw::LegDrives& inner, const kinematics::LegLengths& offsets_m)
      : inner_(inner), offsets_m_(offsets_m) {}
  void Enable(bool on) noexcept override { inner_.Enable(on); }
  void Read(hw::LegDriveFeedbacks& out) noexcept override {
    inner_.Read(out);
    for (int i = 0; i < kLegCount; ++i) {
      out[static_cast<std::size_t>(i)].encoder_travel_m += offsets_m_[i];
    }
  }
  void Write(const hw::LegDriveCommands& commands) noexcept override { inner_.Write(commands); }
  void QuickStop() noexcept override { inner_.QuickStop(); }

 private:
  hw::LegDrives& inner_;
  kinematics::LegLengths offsets_m_;
};

// Homing relates the encoder counts to the leg lengths read by the potentiometers, wherever
// the counts started: with encoders 0.1 m to -0.25 m off, the encoder legs after homing are
// the true leg lengths, and the platform parks at home and tracks a pose.
TEST(PlatformController, HomingFindsTheLegLengthsWhereverTheEncodersStartedCounting) {
  const PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  kinematics::PoseVector rest = config.home;
  rest[2] -= 0.03;
  hw::SimulatedPlatform plant{MakeSimulatedPlatformConfig(config, rest)};
  kinematics::LegLengths offsets_m;
  offsets_m << 0.1, -0.25, 0.05, -0.05, 0.2, -0.1;
  OffsetEncoderDrives drives{plant, offsets_m};
  PlatformController controller{MakeControllerConfig(config), drives, plant};
  double t_s = 0.0;
  kinematics::PoseVector target = config.home;
  const auto step = [&] {
    controller.SetPoseRequest(target, t_s);
    controller.Step(t_s);
    plant.Advance(config.controller.period_s);
    t_s += config.controller.period_s;
  };
  controller.RequestStart();
  for (int i = 0; i < 20000 && controller.status().mode != PlatformMode::kParked; ++i) step();
  ASSERT_EQ(controller.status().mode, PlatformMode::kParked);
  ASSERT_EQ(controller.status().faults, kFaultNone);
  EXPECT_NEAR((plant.true_pose() - config.home).head<3>().norm(), 0.0, 0.5e-3);
  EXPECT_LT((controller.status().leg_length_encoder_m - plant.true_leg_lengths_m()).cwiseAbs().maxCoeff(),
            2e-3);
  controller.RequestEngage();
  target[1] += 0.02;
  for (int i = 0; i < 2000; ++i) step();
  EXPECT_EQ(controller.status().mode, PlatformMode::kEngaged);
  EXPECT_NEAR((plant.true_pose() - target).head<3>().norm(), 0.0, 1e-3);
}

// Given a drive that tripped away from home (the simulated drive, as a CiA 402 one, reports
// its trip until it is enabled again), when the operator resets, then the reset clears the
// fault (the enable that follows clears the trip: the feedback read before it is not a new
// trip), the platform goes home and engages again.
TEST(PlatformController, AResetClearsADriveTripThatTheDrivesHoldUntilEnabled) {
  Rig rig;
  ASSERT_NO_FATAL_FAILURE(TripADriveAwayFromHome(rig));
  for (int i = 0; i < 10; ++i) rig.Step();  // the trip stays while the drives are off
  ASSERT_NE(rig.controller.status().faults & kFaultDrive, 0u);
  rig.controller.RequestReset();
  rig.Step();
  ASSERT_NO_FATAL_FAILURE(ExpectGoesHomeFaultFreeAndEngagesAgain(rig));
}

// Given the controller on six CiA 402 drives over the in-process CAN bus (emulated around the
// simulated platform's physics, at the drives' 4 ms SYNC period) homed and engaged, when one
// drive trips (its EMCY, a CiA 402 fault), then the drive fault latches and every other drive
// is quick-stopped by its controlword (CiA 402 "quick stop active", held there) rather than
// parked or dropped onto its brake; the tripped one stays in its fault.
TEST(PlatformController, ADriveFaultOnCanopenQuickStopsTheOtherDrives) {
  using std::chrono::milliseconds;
  using std::chrono::nanoseconds;
  PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  const hw::CanopenLegDrivesConfig drives_config{};
  config.controller.period_s = std::chrono::duration<double>(drives_config.sync_period).count();
  kinematics::PoseVector rest = config.home;
  rest[2] -= 0.02;
  hw::SimulatedPlatform plant{MakeSimulatedPlatformConfig(config, rest, true)};
  nanoseconds now{milliseconds{1000}};
  auto bus = can::InProcessCanBus::Create({.clock = [&now] { return now; }});
  can::InProcessCanPort master_port = bus->Attach("master", 1024);
  std::array<std::unique_ptr<can::InProcessCanPort>, kLegCount> drive_ports;
  std::array<can::CanPort*, kLegCount> ports{};
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    drive_ports[leg] = std::make_unique<can::InProcessCanPort>(
        bus->Attach("drive" + std::to_string(leg + 1), 1024));
    ports[leg] = drive_ports[leg].get();
  }
  hw::CanopenPlatformEmulatorConfig emulator_config;
  emulator_config.encoder_resolution_m = drives_config.encoder_resolution_m;
  emulator_config.rated_thrust_n = drives_config.rated_thrust_n;
  hw::CanopenPlatformEmulator emulator{plant, emulator_config, ports};
  emulator.PowerOn(now);
  can::CanPort* master = &master_port;
  hw::CanopenLegDrives drives{drives_config, std::span<can::CanPort* const>(&master, 1),
                              [&now] { return now; }};
  for (int step = 0; step < 2000 && !drives.ready(); ++step) {
    (void)drives.StepStartup();
    emulator.Receive(now);
    now += milliseconds{1};
  }
  ASSERT_TRUE(drives.ready());

  PlatformControllerConfig controller_config = MakeControllerConfig(config);
  controller_config.safety.enable_grace_cycles = 25;  // the power state machine's walk, 0.1 s
  PlatformController controller{controller_config, drives, plant};
  double t_s = 0.0;
  const auto cycle = [&] {
    controller.SetPoseRequest(config.home, t_s);
    controller.Step(t_s);
    drives.FinishCycle();
    emulator.Receive(now);
    emulator.Advance(config.controller.period_s);
    now += drives_config.sync_period;
    emulator.Receive(now);
    t_s += config.controller.period_s;
  };
  const auto run_until = [&](PlatformMode mode) {
    for (int i = 0; i < 10000; ++i) {
      cycle();
      if (controller.status().mode == mode && controller.status().cycle > 1) return true;
    }
    return false;
  };
  controller.RequestStart();
  ASSERT_TRUE(run_until(PlatformMode::kParked)) << controller.status().faults;
  ASSERT_EQ(controller.status().faults, kFaultNone);
  controller.RequestEngage();
  ASSERT_TRUE(run_until(PlatformMode::kEngaged));
  for (int i = 0; i < 50; ++i) cycle();
  ASSERT_EQ(controller.status().mode, PlatformMode::kEngaged) << controller.status().faults;
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    ASSERT_EQ(emulator.drive(leg).power_state(), canopen::PowerState::kOperationEnabled) << leg;
  }

  plant.InjectFault(hw::SimulatedFault::kDriveFault, 2);
  for (int i = 0; i < 500 && (controller.status().faults & kFaultDrive) == 0; ++i) cycle();
  ASSERT_NE(controller.status().faults & kFaultDrive, 0U);
  // A while later (0.4 s): the others are still held on their quick stop, not disabled.
  for (int i = 0; i < 100; ++i) cycle();
  EXPECT_EQ(controller.status().mode, PlatformMode::kParked);
  EXPECT_EQ(emulator.drive(2).power_state(), canopen::PowerState::kFault);
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    if (leg == 2) continue;
    EXPECT_EQ(emulator.drive(leg).power_state(), canopen::PowerState::kQuickStopActive) << leg;
    EXPECT_EQ(drives.status(leg).power_state, canopen::PowerState::kQuickStopActive) << leg;
  }
}

}  // namespace
}  // namespace teleop::master

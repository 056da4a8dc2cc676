// The whole platform through CANopen frames: the master's CanopenLegDrives on one in-process
// bus with six emulated CiA 402 drives around the simulated platform's rigid-body physics
// (the thesis platform of shared reference values, built here by hand so that the test needs
// no configuration loader).
#include "teleop/master/hw/canopen_platform_emulator.hpp"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <numbers>

#include "teleop/can/in_process_can_bus.hpp"
#include "teleop/dynamics/inverse_dynamics.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"
#include "teleop/master/hw/canopen_leg_drives.hpp"
#include "thesis_platform.hpp"

namespace teleop::master::hw {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

constexpr double kHomeZ_m = kinematics::testing::kReferenceHomeHeight_m;

kinematics::PoseVector Home() {
  kinematics::PoseVector pose = kinematics::PoseVector::Zero();
  pose[2] = kHomeZ_m;
  return pose;
}

// The thesis platform (Table 1 and the stated assumptions), with ideal sensors.
SimulatedPlatformConfig ThesisPlatform() {
  SimulatedPlatformConfig config;
  config.model.hexapod = kinematics::testing::ReferenceActuators();
  config.model.platform_mass_kg = 5.0;
  config.model.I_BBcm_B = Eigen::Vector3d(0.05127, 0.05466, 0.1046).asDiagonal();
  config.model.leg = {1.0, 1.0, 0.25, 0.25, 0.01, 0.01};
  config.potentiometers.hexapod = kinematics::testing::ReferencePotentiometers();
  config.potentiometers.noise_enabled = false;
  config.potentiometers.hysteresis_enabled = false;
  config.potentiometers.dead_band_enabled = false;
  config.potentiometers.quantisation_enabled = false;
  config.peak_thrust_n = 540.0;
  config.top_leg_speed_mps = 0.5;
  config.encoder_resolution_m = 1e-6;
  config.initial_pose = Home();
  return config;
}

class CanopenPlatformEmulatorTest : public ::testing::Test {
 protected:
  CanopenPlatformEmulatorTest() {
    std::array<can::CanPort*, kLegCount> ports{};
    for (std::size_t leg = 0; leg < kLegCount; ++leg) {
      drive_ports_[leg] = std::make_unique<can::InProcessCanPort>(
          bus_->Attach("drive" + std::to_string(leg + 1), 1024));
      ports[leg] = drive_ports_[leg].get();
    }
    emulator_ = std::make_unique<CanopenPlatformEmulator>(platform_, CanopenPlatformEmulatorConfig{},
                                                          ports);
    emulator_->PowerOn(now_);
    can::CanPort* master = &master_port_;
    drives_ = std::make_unique<CanopenLegDrives>(CanopenLegDrivesConfig{},
                                                 std::span<can::CanPort* const>(&master, 1),
                                                 [this] { return now_; });
    // The static load of each leg at home, as the controller's dynamics feed-forward gives it.
    dynamics::InverseDynamicsWorkspace workspace;
    dynamics::InverseDynamicsResult result;
    EXPECT_EQ(dynamics::SolveInverseDynamics(ThesisPlatform().model, Home(),
                                             kinematics::Vector6d::Zero(),
                                             kinematics::Vector6d::Zero(), workspace, result),
              dynamics::DynamicsStatus::kOk);
    for (std::size_t leg = 0; leg < kLegCount; ++leg) {
      static_load_n_[leg] = result.actuator_force_n[static_cast<int>(leg)];
    }
  }

  void StartUpAndEnable() {
    for (int step = 0; step < 1000 && !drives_->ready(); ++step) {
      (void)drives_->StepStartup();
      emulator_->Receive(now_);
      now_ += milliseconds{1};
    }
    ASSERT_TRUE(drives_->ready());
    drives_->Enable(true);
    for (int i = 0; i < 10; ++i) {
      Cycle(0.0);
    }
    for (const LegDriveFeedback& feedback : feedback_) {
      ASSERT_TRUE(feedback.enabled);
    }
  }
  // One 4 ms cycle: read, command every leg at `velocity_mps` with its static load as
  // feed-forward, SYNC; the drives answer and the physics advances.
  void Cycle(double velocity_mps) {
    drives_->Read(feedback_);
    LegDriveCommands commands{};
    for (std::size_t leg = 0; leg < kLegCount; ++leg) {
      commands[leg] = {velocity_mps, static_load_n_[leg]};
    }
    drives_->Write(commands);
    emulator_->Receive(now_);
    const nanoseconds period = CanopenLegDrivesConfig{}.sync_period;
    emulator_->Advance(std::chrono::duration<double>(period).count());
    now_ += period;
    emulator_->Receive(now_);
  }

  nanoseconds now_{milliseconds{1000}};
  std::shared_ptr<can::InProcessCanBus> bus_ =
      can::InProcessCanBus::Create({.clock = [this] { return now_; }});
  can::InProcessCanPort master_port_ = bus_->Attach("master", 1024);
  std::array<std::unique_ptr<can::InProcessCanPort>, kLegCount> drive_ports_;
  SimulatedPlatform platform_{ThesisPlatform()};
  std::unique_ptr<CanopenPlatformEmulator> emulator_;
  std::unique_ptr<CanopenLegDrives> drives_;
  std::array<double, kLegCount> static_load_n_{};
  LegDriveFeedbacks feedback_{};
};

TEST_F(CanopenPlatformEmulatorTest, TheLegsMoveAsCommandedOverCanAndReportTheirEncoders) {
  StartUpAndEnable();
  const kinematics::LegLengths start_m = platform_.true_leg_lengths_m();
  const double start_z_m = platform_.true_pose()[2];
  const LegDriveFeedbacks start_feedback = feedback_;
  for (int i = 0; i < 100; ++i) {
    Cycle(0.01);  // 10 mm/s for 0.4 s: a heave of about 4 mm
  }
  for (int i = 0; i < 25; ++i) {
    Cycle(0.0);
  }
  const kinematics::LegLengths moved_m = platform_.true_leg_lengths_m() - start_m;
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    const int i = static_cast<int>(leg);
    EXPECT_NEAR(moved_m[i], 0.004, 0.0001) << "leg " << leg + 1;
    // The encoder as the drives report it over TPDO1: the truth, to a few increments.
    EXPECT_NEAR(feedback_[leg].encoder_travel_m - start_feedback[leg].encoder_travel_m, moved_m[i],
                5e-6)
        << "leg " << leg + 1;
    EXPECT_FALSE(feedback_[leg].fault);
  }
  // All legs equally longer: a pure heave, dz = dl * l / z.
  EXPECT_NEAR(platform_.true_pose()[2] - start_z_m, 0.004 * 0.823 / kHomeZ_m, 0.0003);
}

TEST_F(CanopenPlatformEmulatorTest, ALegTrippedInTheSimulationIsADriveFaultWithItsEmcy) {
  StartUpAndEnable();
  platform_.InjectFault(SimulatedFault::kDriveFault, 2);
  for (int i = 0; i < 3; ++i) {
    Cycle(0.0);
  }
  EXPECT_TRUE(feedback_[2].fault);
  EXPECT_FALSE(feedback_[2].enabled);
  EXPECT_EQ(drives_->DescribeFault(2),
            "drive 3 (node 3): EMCY 0x2310 continuous over current (current), error register 0x03");
  EXPECT_EQ(emulator_->drive(2).power_state(), canopen::PowerState::kFault);
  // With one drive out, every leg holds by its brake.
  const kinematics::LegLengths held_m = platform_.true_leg_lengths_m();
  for (int i = 0; i < 10; ++i) {
    Cycle(0.01);
  }
  EXPECT_LT((platform_.true_leg_lengths_m() - held_m).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace teleop::master::hw

// The leg drives on CANopen against six emulated CiA 402 drives on the in-process CAN bus,
// with a simulated clock: start-up and configuration by SDO, the power state machine through
// PDOs, motion, and each injected fault as the controller sees it.
#include "teleop/master/hw/canopen_leg_drives.hpp"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "teleop/can/in_process_can_bus.hpp"
#include "teleop/canopen/drive_emulator.hpp"

namespace teleop::master::hw {
namespace {

using canopen::Cia402DriveEmulator;
using canopen::NmtState;
using canopen::PowerState;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

constexpr std::array<canopen::NodeId, kLegCount> kNodes = {11, 12, 13, 14, 15, 16};

class CanopenLegDrivesTest : public ::testing::Test {
 protected:
  // Builds the drives on `bus_count` buses (legs split evenly) and powers the emulators on.
  void Build(std::size_t bus_count = 1) {
    for (std::size_t bus = 0; bus < bus_count; ++bus) {
      buses_.push_back(can::InProcessCanBus::Create({.clock = [this] { return now_; }}));
      master_ports_.push_back(std::make_unique<can::InProcessCanPort>(
          buses_.back()->Attach("bus" + std::to_string(bus), 1024)));
      ports_.push_back(master_ports_.back().get());
    }
    for (std::size_t leg = 0; leg < kLegCount; ++leg) {
      const std::size_t bus = leg * bus_count / kLegCount;
      config_.drives[leg] = {kNodes[leg], bus};
      emulators_.push_back(std::make_unique<Cia402DriveEmulator>(canopen::DriveEmulatorConfig{
          .node_id = kNodes[leg], .device_name = "leg " + std::to_string(leg + 1)}));
      drive_ports_.push_back(std::make_unique<can::InProcessCanPort>(
          buses_[bus]->Attach("drive" + std::to_string(leg + 1))));
      sinks_.push_back(std::make_unique<canopen::CanPortSink>(*drive_ports_.back()));
      emulators_.back()->PowerOn(now_, *sinks_.back());
    }
    drives_ = std::make_unique<CanopenLegDrives>(config_, ports_, [this] { return now_; });
  }
  // Lets every emulated drive take its frames and produce what is due.
  void PumpDrives() {
    for (std::size_t leg = 0; leg < emulators_.size(); ++leg) {
      can::CanFrame frame;
      while (drive_ports_[leg]->Receive(frame, nanoseconds::zero()) == can::CanStatus::kOk) {
        emulators_[leg]->OnFrame(frame, now_, *sinks_[leg]);
      }
      emulators_[leg]->Poll(now_, *sinks_[leg]);
    }
  }
  void StartUp() {
    for (int step = 0; step < 1000; ++step) {
      if (drives_->StepStartup() == CanopenLegDrives::StartupState::kReady) {
        return;
      }
      PumpDrives();
      now_ += milliseconds{1};
    }
    FAIL() << "the start-up did not finish";
  }
  // One control cycle at the SYNC period.
  void Cycle(const LegDriveCommands& commands = {}) {
    drives_->Read(feedback_);
    drives_->Write(commands);
    PumpDrives();
    for (auto& emulator : emulators_) {
      emulator->AdvanceMotion(std::chrono::duration<double>(config_.sync_period).count());
    }
    now_ += config_.sync_period;
    PumpDrives();
  }
  bool AllEnabled() const {
    return std::all_of(feedback_.begin(), feedback_.end(),
                       [](const LegDriveFeedback& feedback) { return feedback.enabled; });
  }
  void EnableAll() {
    drives_->Enable(true);
    for (int i = 0; i < 10 && !AllEnabled(); ++i) {
      Cycle();
    }
    ASSERT_TRUE(AllEnabled());
  }
  // Runs cycles until leg `leg` reports a fault; returns how many it took (or 1000).
  int CyclesUntilFault(std::size_t leg) {
    for (int i = 1; i < 1000; ++i) {
      Cycle();
      if (feedback_[leg].fault) {
        return i;
      }
    }
    return 1000;
  }

  nanoseconds now_{milliseconds{10'000}};
  CanopenLegDrivesConfig config_;
  std::vector<std::shared_ptr<can::InProcessCanBus>> buses_;
  std::vector<std::unique_ptr<can::InProcessCanPort>> master_ports_;
  std::vector<can::CanPort*> ports_;
  std::vector<std::unique_ptr<Cia402DriveEmulator>> emulators_;
  std::vector<std::unique_ptr<can::InProcessCanPort>> drive_ports_;
  std::vector<std::unique_ptr<canopen::CanPortSink>> sinks_;
  std::unique_ptr<CanopenLegDrives> drives_;
  LegDriveFeedbacks feedback_{};
};

TEST_F(CanopenLegDrivesTest, StartUpConfiguresEveryDriveBySdo) {
  Build();
  StartUp();
  EXPECT_TRUE(drives_->ready());
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    const Cia402DriveEmulator& drive = *emulators_[leg];
    EXPECT_EQ(drive.nmt_state(), NmtState::kOperational);
    EXPECT_EQ(drive.mode_of_operation(), 9);
    EXPECT_EQ(drive.heartbeat_producer_time_ms(), 10);
    EXPECT_EQ(drive.Value({0x1006, 0}), 4000U);  // SYNC period in us
    EXPECT_EQ(drive.Value({0x1005, 0}), 0x80U);
    EXPECT_EQ(drive.Value({0x1400, 1}), 0x200U + kNodes[leg]);
    EXPECT_EQ(drive.Value({0x1400, 2}), 1U);
    EXPECT_EQ(drive.Value({0x1600, 0}), 3U);
    EXPECT_EQ(drive.Value({0x1600, 1}), 0x60400010U);
    EXPECT_EQ(drive.Value({0x1600, 2}), 0x60FF0020U);
    EXPECT_EQ(drive.Value({0x1600, 3}), 0x60B20010U);
    EXPECT_EQ(drive.Value({0x1A00, 1}), 0x60410010U);
    EXPECT_EQ(drive.Value({0x1A00, 2}), 0x60640020U);
    EXPECT_EQ(drive.Value({0x1A01, 1}), 0x606C0020U);
    EXPECT_EQ(drive.Value({0x1A01, 2}), 0x60FD0020U);
    EXPECT_EQ(drive.Value({0x1801, 1}), 0x280U + kNodes[leg]);
    EXPECT_EQ(drive.Value({0x1401, 1}), 0x80000300U + kNodes[leg]);  // unused: off
    EXPECT_EQ(drive.Value({0x1802, 1}), 0x80000380U + kNodes[leg]);
    EXPECT_EQ(drive.power_state(), PowerState::kSwitchOnDisabled);  // not enabled by start-up
  }
}

TEST_F(CanopenLegDrivesTest, EnableRunsThePowerStateMachineAndTheLegsMove) {
  Build();
  StartUp();
  Cycle();
  EXPECT_FALSE(feedback_[0].enabled);
  EnableAll();
  LegDriveCommands commands{};
  for (LegDriveCommand& command : commands) {
    command.velocity_mps = 0.01;
    command.force_feedforward_n = 90.0;
  }
  const double start_m = feedback_[0].encoder_travel_m;
  for (int i = 0; i < 100; ++i) {
    Cycle(commands);
  }
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    EXPECT_EQ(emulators_[leg]->target_velocity(), 10'000);  // 0.01 m/s at 1 um per count
    EXPECT_EQ(emulators_[leg]->torque_offset(), 500);       // 90 N of 180 N rated
    // 100 cycles of 4 ms at 10 mm/s, less the cycle the command waits for its SYNC and the
    // cycle the feedback waits for the next.
    EXPECT_NEAR(feedback_[leg].encoder_travel_m - start_m, 0.004 - 2 * 0.00004, 1e-9);
    EXPECT_NEAR(feedback_[leg].encoder_velocity_mps, 0.01, 1e-12);
  }
  drives_->Enable(false);
  for (int i = 0; i < 5; ++i) {
    Cycle(commands);
  }
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    EXPECT_FALSE(feedback_[leg].enabled);
    EXPECT_EQ(emulators_[leg]->power_state(), PowerState::kReadyToSwitchOn);
    EXPECT_EQ(emulators_[leg]->target_velocity(), 0);  // a disabled drive is sent no motion
  }
}

TEST_F(CanopenLegDrivesTest, OneCycleOnTheWireIsTheStandardFrames) {
  Build();
  can::InProcessCanPort spy = buses_[0]->Attach("spy", 4096);  // as candump would listen
  StartUp();
  EnableAll();
  LegDriveCommands commands{};
  commands[0] = {0.001, 18.0};  // 1000 counts/s, 100 per mille of 180 N
  Cycle(commands);
  can::CanFrame frame;
  while (spy.Receive(frame, nanoseconds::zero()) == can::CanStatus::kOk) {
  }
  Cycle(commands);
  std::vector<std::string> wire;
  while (spy.Receive(frame, nanoseconds::zero()) == can::CanStatus::kOk) {
    wire.push_back(ToCandumpString(frame));
  }
  // RPDO1 of each drive (controlword 0x000F, target velocity, torque offset), the SYNC, then
  // each drive's TPDO1 (statusword 0x0237: operation enabled, voltage, remote; position) and
  // TPDO2 (velocity actual, digital inputs).
  ASSERT_GE(wire.size(), 19U);
  EXPECT_EQ(wire[0], "20B#0F00E80300006400");
  for (std::size_t leg = 1; leg < kLegCount; ++leg) {
    const auto id = static_cast<std::uint32_t>(0x20B + leg);
    EXPECT_EQ(wire[leg], ToCandumpString(canopen::MakeFrame(id, {0x0F, 0, 0, 0, 0, 0, 0, 0})));
  }
  EXPECT_EQ(wire[6], "080#");
  EXPECT_EQ(wire[7].substr(0, 8), "18B#3702");
  EXPECT_EQ(wire[8], "28B#E803000000000000");
  EXPECT_EQ(wire[9], "18C#370200000000");
  EXPECT_EQ(wire[10], "28C#0000000000000000");
}

TEST_F(CanopenLegDrivesTest, ADriveFaultLatchesWithItsEmcyUntilEnabledAgain) {
  Build();
  StartUp();
  EnableAll();
  emulators_[1]->InjectFault(0x2310, *sinks_[1]);
  EXPECT_LE(CyclesUntilFault(1), 2);
  EXPECT_FALSE(feedback_[1].enabled);
  EXPECT_TRUE(feedback_[0].enabled);
  for (int i = 0; i < 10; ++i) {
    Cycle();
  }
  EXPECT_TRUE(feedback_[1].fault);  // latched: no automatic reset
  EXPECT_EQ(emulators_[1]->power_state(), PowerState::kFault);
  EXPECT_EQ(drives_->DescribeFault(1),
            "drive 2 (node 12): EMCY 0x2310 continuous over current (current), error register "
            "0x03");
  EXPECT_EQ(drives_->DescribeFault(0), "");
  EnableAll();  // the operator's enable resets it
  EXPECT_FALSE(feedback_[1].fault);
  EXPECT_EQ(drives_->DescribeFault(1), "");
}

TEST_F(CanopenLegDrivesTest, AFollowingErrorIsNamed) {
  Build();
  StartUp();
  EnableAll();
  emulators_[2]->InjectFollowingError(*sinks_[2]);
  EXPECT_LE(CyclesUntilFault(2), 2);
  EXPECT_EQ(drives_->DescribeFault(2),
            "drive 3 (node 13): EMCY 0x8611 following error (monitoring), error register 0x21");
}

TEST_F(CanopenLegDrivesTest, ASilentDriveIsAHeartbeatFaultWithinItsBound) {
  Build();
  StartUp();
  EnableAll();
  emulators_[3]->SilenceHeartbeat(true);
  const int cycles = CyclesUntilFault(3);
  // The consumer time (25 ms) after the last heartbeat, which came at most one producer
  // period (10 ms) before: 35 ms, 9 cycles of 4 ms.
  EXPECT_LE(cycles, 9);
  EXPECT_EQ(drives_->DescribeFault(3), "drive 4 heartbeat lost");
  EXPECT_FALSE(feedback_[3].enabled);
  EXPECT_FALSE(feedback_[2].fault);
}

TEST_F(CanopenLegDrivesTest, BusOffIsAFaultOfEveryDriveOnThatBus) {
  config_.sync_period = milliseconds{2};
  Build(2);
  StartUp();
  EnableAll();
  master_ports_[1]->InjectBusState(can::CanBusState::kBusOff);
  Cycle();
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    EXPECT_EQ(feedback_[leg].fault, leg >= 3) << "leg " << leg + 1;
  }
  EXPECT_EQ(drives_->DescribeFault(4), "drive 5 (node 15): bus 1 (bus1) is bus-off");
}

TEST_F(CanopenLegDrivesTest, LimitSwitchesComeFromTheDigitalInputs) {
  Build();
  StartUp();
  EnableAll();
  emulators_[4]->SetDigitalInputs(0x2);
  emulators_[5]->SetDigitalInputs(0x1);
  Cycle();
  Cycle();
  EXPECT_TRUE(feedback_[4].at_max_switch);
  EXPECT_FALSE(feedback_[4].at_min_switch);
  EXPECT_TRUE(feedback_[5].at_min_switch);
  EXPECT_FALSE(feedback_[0].at_min_switch || feedback_[0].at_max_switch);
}

TEST_F(CanopenLegDrivesTest, QuickStopHoldsEveryDrive) {
  Build();
  StartUp();
  EnableAll();
  drives_->QuickStop();
  Cycle();
  Cycle();
  for (const auto& emulator : emulators_) {
    EXPECT_EQ(emulator->power_state(), PowerState::kQuickStopActive);
  }
}

TEST_F(CanopenLegDrivesTest, AnSdoAbortAtConfigurationIsAStartupErrorNamingDriveAndObject) {
  Build();
  emulators_[2]->FailSdoWrite({0x6060, 0}, 0x06090030);
  try {
    StartUp();
    FAIL() << "the start-up succeeded";
  } catch (const CanopenSetupError& error) {
    EXPECT_STREQ(error.what(),
                 "drive 3 (node 13): download 0x6060:00 to node 13: aborted by the server: "
                 "0x06090030 Invalid value for parameter (download only)");
  }
}

TEST_F(CanopenLegDrivesTest, AWrongNodeIdIsAStartupErrorNamingTheDrive) {
  Build();
  config_.drives[5].node_id = 20;  // no drive answers to 20
  drives_ = std::make_unique<CanopenLegDrives>(config_, ports_, [this] { return now_; });
  try {
    for (int step = 0; step < 3000; ++step) {
      drives_->StepStartup();
      PumpDrives();
      now_ += milliseconds{1};
    }
    FAIL() << "the start-up did not fail";
  } catch (const CanopenSetupError& error) {
    EXPECT_STREQ(error.what(),
                 "drive 6 (node 20) on bus 0 (bus0): no boot-up within 2000 ms of NMT reset "
                 "communication (a wrong node id, no power, or another bus)");
  }
}

TEST_F(CanopenLegDrivesTest, ABusPlanAboveTheLimitIsRefusedWithWhatWouldFit) {
  config_.sync_period = milliseconds{1};
  try {
    Build();
    FAIL() << "the plan was accepted";
  } catch (const CanopenSetupError& error) {
    // 55 + 6 x (135 + 115 + 135) = 2365 bits per ms, heartbeats 6 x 65 bits per 10 ms:
    // 2404 bits per ms. Shortest period: 2365 / (0.7 x 1e6 - 39000) s = 3.578 ms.
    EXPECT_STREQ(error.what(),
                 "bus 0 (bus0, 6 drives): CAN bus load 240.4 % (worst case with bit stuffing: "
                 "2404 bits per 1 ms SYNC period at 1000 kbit/s) is above the limit of 70 %; it "
                 "would fit with a SYNC period of 3.578 ms or longer, or the drives split over 4 "
                 "buses (no standard bitrate up to 1000 kbit/s is enough)");
  }
}

TEST_F(CanopenLegDrivesTest, TwoBusesCarryThreeDrivesEachAtAShorterPeriod) {
  config_.sync_period = milliseconds{2};
  Build(2);
  StartUp();
  EnableAll();
  LegDriveCommands commands{};
  commands[0].velocity_mps = 0.02;
  commands[5].velocity_mps = -0.02;
  for (int i = 0; i < 50; ++i) {
    Cycle(commands);
  }
  EXPECT_NEAR(feedback_[0].encoder_velocity_mps, 0.02, 1e-12);
  EXPECT_NEAR(feedback_[5].encoder_velocity_mps, -0.02, 1e-12);
  EXPECT_EQ(emulators_[2]->target_velocity(), 0);
}

TEST_F(CanopenLegDrivesTest, ReadAndWriteDoNotAllocate) {
  Build();
  StartUp();
  EnableAll();
  emulators_[1]->InjectFault(0x2310, *sinks_[1]);  // the fault path too
  emulators_[3]->SilenceHeartbeat(true);
  LegDriveCommands commands{};
  commands[0].velocity_mps = 0.01;
  long allocations = 0;
  for (int i = 0; i < 50; ++i) {
    const long before = testing::AllocationCount();
    drives_->Read(feedback_);
    drives_->Write(commands);
    allocations += testing::AllocationCount() - before;
    PumpDrives();
    now_ += config_.sync_period;
    PumpDrives();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(feedback_[1].fault);
  EXPECT_TRUE(feedback_[3].fault);
}

}  // namespace
}  // namespace teleop::master::hw

// The slave's event-driven paths in simulated time: a fresh driver command between two cycles
// (SlaveController::OnInput) against the ECU emulator on the in-process bus, with an observer
// port that sees every frame stamped with the simulated time. Given / When / Then.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "can_decode.hpp"
#include "teleop/can/in_process_can_bus.hpp"
#include "teleop/can/vehicle_protocol.hpp"
#include "teleop/slave/driver_controls_source.hpp"
#include "teleop/slave/sim/vehicle_emulator.hpp"
#include "teleop/slave/slave_config.hpp"
#include "teleop/slave/slave_controller.hpp"
#include "teleop/vehicle/scenario.hpp"

namespace teleop::slave {
namespace {

using messages::Gear;
using messages::StopCause;
using messages::SupervisorMode;

namespace id = can::message_id;
constexpr double kPeriod_s = 0.005;

constexpr const char* kWorld = R"(name: test
duration_s: 60
start: {x_m: 0, y_m: 0, yaw_deg: 0}
obstacles: {}
timeline:
  event_1: {time_s: 0, enable: false, gear: park, throttle_fraction: 0, brake_fraction: 0,
            steering_angle_deg: 0}
)";

struct Frame {
  std::uint32_t id = 0;
  double t_s = 0.0;
  can::CanFrame frame;
};

// The slave with a manual driver, the emulated ECUs and an observer on one bus whose clock is
// the simulated time.
class Rig {
 public:
  Rig()
      : config_(LoadSlaveConfig(TELEOP_SLAVE_YAML)),
        scenario_(vehicle::ParseScenario(kWorld, "test.yaml")),
        bus_(can::InProcessCanBus::Create({[this] {
          return std::chrono::nanoseconds{std::llround(now_s_ * 1e9)};
        }})),
        slave_port_(bus_->Attach("slave")),
        ecu_port_(bus_->Attach("ecus")),
        observer_(bus_->Attach("observer", 1 << 16)),
        emulator_({}, scenario_, ecu_port_),
        controller_(config_, slave_port_, driver_) {}

  // One cycle at k * period: the ECUs, then the slave.
  const SlaveStepResult& Cycle() {
    now_s_ = kPeriod_s * static_cast<double>(cycles_++);
    emulator_.Step(now_s_);
    const SlaveStepResult& result = controller_.Step(now_s_);
    Observe();
    return result;
  }
  [[nodiscard]] double next_cycle_s() const { return kPeriod_s * static_cast<double>(cycles_); }

  // A command from the operator, taken between cycles at `t_s` (made 0.2 ms before it).
  const SlaveStepResult* Command(double t_s, double brake_fraction, bool enable = true) {
    ReceivedDriverControls sample;
    sample.controls.header.sequence_number = ++sequence_;
    sample.controls.enable = enable;
    sample.controls.gear = Gear::kDrive;
    sample.controls.brake_fraction = brake_fraction;
    sample.writer[0] = 7;
    sample.source_time_s = t_s - 0.0002;
    sample.receive_time_s = t_s;
    return Put(sample, t_s);
  }
  // `sample` taken between cycles at `t_s`.
  const SlaveStepResult* Put(const ReceivedDriverControls& sample, double t_s) {
    last_sample_ = sample;
    driver_.Put(sample);
    return Wake(t_s);
  }
  [[nodiscard]] const ReceivedDriverControls& last_sample() const { return last_sample_; }
  // The loop's wake-up at `t_s` (between cycles).
  const SlaveStepResult* Wake(double t_s) {
    now_s_ = t_s;
    const SlaveStepResult* result = controller_.OnInput(t_s);
    Observe();
    return result;
  }

  // Cycles (and the wake-ups the controller asks for) up to `until_s`.
  void RunUntil(double until_s) {
    while (next_cycle_s() <= until_s + 1e-9) {
      const double wake_s = controller_.next_wake_s();
      if (wake_s < next_cycle_s()) Wake(wake_s);
      Cycle();
    }
  }

  // Armed and driving: periodic commands at 100 Hz between cycles until `until_s`.
  void Drive(double until_s, double brake_fraction = 0.3) {
    while (next_cycle_s() <= until_s + 1e-9) {
      Cycle();
      if (cycles_ % 2 == 0) Command(now_s_ + 0.0013, brake_fraction);
    }
  }

  [[nodiscard]] std::vector<Frame> FramesOf(std::uint32_t frame_id, double from_s = 0.0) const {
    std::vector<Frame> out;
    for (const Frame& f : frames_) {
      if (f.id == frame_id && f.t_s >= from_s) out.push_back(f);
    }
    return out;
  }
  void SetRemoteEmergencyStop(bool engaged) { driver_.SetRemoteEmergencyStop(engaged); }
  [[nodiscard]] const SlaveController& controller() const { return controller_; }
  [[nodiscard]] const SlaveConfig& config() const { return config_; }
  [[nodiscard]] double now_s() const { return now_s_; }

 private:
  void Observe() {
    can::CanFrame frame;
    while (observer_.Receive(frame, std::chrono::nanoseconds{0}) == can::CanStatus::kOk) {
      frames_.push_back({frame.id, 1e-9 * static_cast<double>(frame.receive_time.count()), frame});
    }
  }

  double now_s_ = 0.0;
  std::uint64_t cycles_ = 0;
  std::uint64_t sequence_ = 0;
  SlaveConfig config_;
  vehicle::Scenario scenario_;
  std::shared_ptr<can::InProcessCanBus> bus_;
  can::InProcessCanPort slave_port_;
  can::InProcessCanPort ecu_port_;
  can::InProcessCanPort observer_;
  ManualDriverControlsSource driver_;
  sim::VehicleEmulator emulator_;
  SlaveController controller_;
  std::vector<Frame> frames_;
  ReceivedDriverControls last_sample_;
};

double CablePosition(const Frame& f) {
  const auto decoded = test::DecodeInAnyEpoch<can::BrakeCommand>(f.frame);
  return decoded ? decoded->message.cable_position_m : -1.0;
}

TEST(SlaveCommandPath, AFreshCommandsFramesGoOutAtOnceNotAtTheNextCycle) {
  // Given a vehicle armed and driving with the brake at 0.3.
  Rig rig;
  rig.Drive(2.0);
  ASSERT_EQ(rig.controller().last().supervisor.mode, SupervisorMode::kDriving);
  // When a command for more brake arrives 2 ms after a cycle.
  rig.Cycle();
  const double arrival_s = rig.now_s() + 0.002;
  const SlaveStepResult* result = rig.Command(arrival_s, 0.8);
  // Then the supervisor accepted it in that step and every actuator frame went out then,
  // 3 ms before the next cycle, with the new brake demand.
  ASSERT_NE(result, nullptr);
  EXPECT_TRUE(result->on_input);
  ASSERT_TRUE(result->supervisor.accepted_command);
  for (const std::uint32_t frame_id : {id::kBrakeCommand, id::kSteeringCommand, id::kDriveCommand}) {
    const std::vector<Frame> frames = rig.FramesOf(frame_id, arrival_s);
    ASSERT_FALSE(frames.empty()) << frame_id;
    EXPECT_DOUBLE_EQ(frames.front().t_s, arrival_s) << frame_id;
  }
  const std::vector<Frame> before = rig.FramesOf(id::kBrakeCommand, 1.9);
  const std::vector<Frame> brake = rig.FramesOf(id::kBrakeCommand, arrival_s);
  EXPECT_GT(CablePosition(brake.front()), CablePosition(before.front()) + 0.01);
}

TEST(SlaveCommandPath, ABurstOfCommandsKeepsTheMinimumSpacingPerIdAndSendsTheLastOne) {
  // Given a vehicle armed and driving.
  Rig rig;
  rig.Drive(2.0);
  ASSERT_EQ(rig.controller().last().supervisor.mode, SupervisorMode::kDriving);
  const double spacing_s = rig.config().can.command_min_spacing_s;
  ASSERT_GT(spacing_s, 0.0);
  // When a burst of 200 commands comes at random moments 0.05 to 0.3 ms apart (seeded),
  // the last one asking for full brake, with the cycles and the wake-ups the slave asks for.
  const double burst_start_s = rig.next_cycle_s();
  std::mt19937 random(42);
  std::uniform_real_distribution<double> gap_s(0.00005, 0.0003);
  double t_s = burst_start_s + 0.0001;
  double final_command_s = t_s;
  for (int i = 0; i < 200; ++i) {
    while (rig.next_cycle_s() <= t_s) {
      if (rig.controller().next_wake_s() < rig.next_cycle_s()) {
        rig.Wake(std::max(rig.controller().next_wake_s(), rig.now_s()));
      }
      rig.Cycle();
    }
    if (rig.controller().next_wake_s() <= t_s) rig.Wake(rig.controller().next_wake_s());
    rig.Command(t_s, i == 199 ? 1.0 : 0.3 + 0.001 * (i % 50));
    final_command_s = t_s;
    t_s += gap_s(random);
  }
  const double last_command_s = final_command_s;
  rig.RunUntil(last_command_s + 0.05);
  // Then no two frames of an actuator id are closer than the spacing, the burst sent more
  // frames than the refresh alone would, and the last command's brake went out within the
  // spacing of its arrival.
  for (const std::uint32_t frame_id : {id::kBrakeCommand, id::kSteeringCommand, id::kDriveCommand}) {
    const std::vector<Frame> frames = rig.FramesOf(frame_id, burst_start_s - 0.02);
    ASSERT_GE(frames.size(), 2U);
    for (std::size_t k = 1; k < frames.size(); ++k) {
      EXPECT_GE(frames[k].t_s - frames[k - 1].t_s, spacing_s - 1e-6)
          << "id " << frame_id << " at " << frames[k].t_s;
    }
    const double burst_s = last_command_s - burst_start_s;
    const std::size_t in_burst = static_cast<std::size_t>(std::count_if(
        frames.begin(), frames.end(),
        [&](const Frame& f) { return f.t_s >= burst_start_s && f.t_s <= last_command_s; }));
    EXPECT_GT(static_cast<double>(in_burst), 2.0 * burst_s / 0.010) << frame_id;
    EXPECT_LE(static_cast<double>(in_burst), burst_s / spacing_s + 1.0) << frame_id;
  }
  const std::vector<Frame> after = rig.FramesOf(id::kBrakeCommand, last_command_s);
  ASSERT_FALSE(after.empty());
  const auto full = std::find_if(after.begin(), after.end(), [&](const Frame& f) {
    return CablePosition(f) > 0.9 * rig.config().brake.full_stroke_m;
  });
  ASSERT_NE(full, after.end());
  EXPECT_LE(full->t_s, last_command_s + spacing_s + 1e-6);
}

TEST(SlaveCommandPath, ThePeriodicRefreshStaysAndLinkLossStopsWhenCommandsStop) {
  // Given a vehicle armed and driving, its commands between cycles.
  Rig rig;
  rig.Drive(2.0);
  ASSERT_EQ(rig.controller().last().supervisor.mode, SupervisorMode::kDriving);
  const double last_command_s = rig.now_s();
  // When the commands stop and the cycles run on for a second.
  std::optional<double> stop_s;
  while (rig.next_cycle_s() <= last_command_s + 1.0) {
    const SlaveStepResult& r = rig.Cycle();
    if (!stop_s && r.supervisor.mode == SupervisorMode::kStopping) stop_s = r.now_s;
  }
  // Then the supervisor stopped for link loss within its timeout as it always has, and every
  // actuator id and the heartbeat kept coming at their cycle (the refresh).
  ASSERT_TRUE(stop_s);
  EXPECT_LE(*stop_s - last_command_s, rig.config().supervisor.link_loss_timeout_s + 2 * kPeriod_s);
  EXPECT_EQ(rig.controller().last().supervisor.stop_cause, StopCause::kLinkLoss);
  for (const std::uint32_t frame_id : {id::kBrakeCommand, id::kSteeringCommand, id::kDriveCommand,
                                       id::Heartbeat(can::Ecu::kSlave)}) {
    const double cycle_s =
        std::chrono::duration<double>(can::FindMessage(frame_id)->cycle).count();
    const std::vector<Frame> frames = rig.FramesOf(frame_id, last_command_s + 0.02);
    EXPECT_NEAR(static_cast<double>(frames.size()), 0.98 / cycle_s, 1.0) << frame_id;
    // Each gap is the cycle, or after a fresh frame (the stop's own) one loop period more.
    for (std::size_t k = 1; k < frames.size(); ++k) {
      EXPECT_GE(frames[k].t_s - frames[k - 1].t_s, cycle_s - 1e-6) << frame_id;
      EXPECT_LE(frames[k].t_s - frames[k - 1].t_s, cycle_s + kPeriod_s + 1e-6) << frame_id;
    }
  }
}

TEST(SlaveCommandPath, BetweenCyclesAReplayedCommandSendsNothingAndAnEmergencyStopBrakesAtOnce) {
  // Given a vehicle armed and driving, its last command taken between cycles.
  Rig rig;
  rig.Drive(2.0);
  rig.Cycle();
  const double t_s = rig.now_s() + 0.001;
  ASSERT_NE(rig.Command(t_s, 0.3), nullptr);
  // When the same sample (its sequence number again) arrives 2 ms later asking for more brake.
  ReceivedDriverControls replay = rig.last_sample();
  replay.controls.brake_fraction = 0.9;
  replay.receive_time_s = t_s + 0.002;
  replay.source_time_s = t_s + 0.0018;
  const SlaveStepResult* replayed = rig.Put(replay, t_s + 0.002);
  // Then the supervisor rejected it in that step and no frame went out for it.
  ASSERT_NE(replayed, nullptr);
  EXPECT_FALSE(replayed->supervisor.accepted_command);
  EXPECT_EQ(replayed->supervisor.mode, SupervisorMode::kDriving);
  EXPECT_TRUE(rig.FramesOf(id::kBrakeCommand, t_s + 0.0015).empty());
  // When a station's emergency stop engages between cycles.
  rig.Cycle();
  const double stop_at_s = rig.now_s() + 0.001;
  rig.SetRemoteEmergencyStop(true);
  const SlaveStepResult* stop = rig.Wake(stop_at_s);
  // Then the emergency brake frame went out in that step.
  ASSERT_NE(stop, nullptr);
  EXPECT_EQ(stop->supervisor.mode, SupervisorMode::kEmergencyStop);
  const std::vector<Frame> brake = rig.FramesOf(id::kBrakeCommand, stop_at_s);
  ASSERT_FALSE(brake.empty());
  EXPECT_DOUBLE_EQ(brake.front().t_s, stop_at_s);
  const auto decoded = test::DecodeInAnyEpoch<can::BrakeCommand>(brake.front().frame);
  ASSERT_TRUE(decoded);
  EXPECT_TRUE(decoded->message.emergency_brake);
}

TEST(SlaveCommandPath, EachDecodedImuFrameIsOneNewVehicleStateNoneRepeatedOrSkipped) {
  // Given a vehicle armed and driving, with commands between the cycles.
  Rig rig;
  rig.Drive(1.0);
  // When it drives on for 3 s, counting the steps that say "new IMU frame".
  std::uint64_t new_states = 0;
  std::uint64_t new_states_between_cycles = 0;
  std::map<std::array<double, 3>, int> states_of_values;
  const double from_s = rig.next_cycle_s();
  const auto count = [&](const SlaveStepResult& r) {
    if (!r.new_imu_frame) return;
    ++new_states;
    if (r.on_input) ++new_states_between_cycles;
    ++states_of_values[r.vehicle_state.specific_force_V_mps2];
  };
  while (rig.next_cycle_s() <= from_s + 3.0) {
    count(rig.Cycle());
    if (const SlaveStepResult* r = rig.Command(rig.now_s() + 0.0017, 0.3)) count(*r);
  }
  // Then there was one new state per IMU frame on the bus (100 Hz), each with its own values.
  const std::vector<Frame> imu = rig.FramesOf(id::kImuSpecificForce, from_s);
  EXPECT_NEAR(static_cast<double>(imu.size()), 300.0, 2.0);
  EXPECT_EQ(new_states, imu.size());
  EXPECT_EQ(new_states_between_cycles, 0U);  // the emulator sends in its cycle
  for (const auto& [values, n] : states_of_values) EXPECT_EQ(n, 1);
}

TEST(SlaveCommandPath, TheFirstNewVehicleStateCarriesAMeasuredImuFrame) {
  // Given a slave just started: the IMU's first frame only sets the counter's reference.
  Rig rig;
  // When the first step says "new IMU frame", its state carries a measurement: gravity, not
  // the zero specific force of nothing measured yet (free fall to the master's cueing).
  for (int cycle = 0; cycle < 200; ++cycle) {
    const SlaveStepResult& result = rig.Cycle();
    if (!result.new_imu_frame) continue;
    EXPECT_GT(result.vehicle_state.specific_force_V_mps2[2], 9.0) << "cycle " << cycle;
    return;
  }
  FAIL() << "no IMU frame in 200 cycles";
}

}  // namespace
}  // namespace teleop::slave

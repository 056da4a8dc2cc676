// The slave's 200 Hz cycle against the ECU emulator on the in-process bus, in simulated time:
// both Step functions are driven directly with injected time, so every run is deterministic
// and bounded. Each test reads Given (scenario, faults) / When (the run) / Then (assertions).

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>
#include <memory>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "teleop/can/in_process_can_bus.hpp"
#include "teleop/can/vehicle_protocol.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/slave/sim/scripted_driver.hpp"
#include "teleop/slave/config_bounds.hpp"
#include "teleop/slave/sim/vehicle_emulator.hpp"
#include "teleop/slave/slave_config.hpp"
#include "teleop/slave/slave_controller.hpp"
#include "teleop/vehicle/scenario.hpp"

namespace teleop::slave {
namespace {

using messages::StopCause;
using messages::SupervisorMode;

constexpr double kPeriod_s = 0.005;

// Armed at 0 s (foot on the brake), drive off at 0.5 s.
constexpr const char* kArmAndGo = R"(
timeline:
  event_1: {time_s: 0, enable: true, gear: drive, throttle_fraction: 0, brake_fraction: 0.4,
            steering_angle_deg: 0}
  event_2: {time_s: 0.5, brake_fraction: 0, throttle_fraction: 0.5}
)";

std::string Scenario(const std::string& obstacles, const std::string& timeline_tail) {
  return std::string("name: test\nduration_s: 60\nstart: {x_m: 0, y_m: 0, yaw_deg: 0}\n") +
         "obstacles: " + obstacles + "\n" + kArmAndGo + timeline_tail;
}

// The slave, the emulated vehicle and an extra node (an attacker or a recorder) on one bus.
class Rig {
 public:
  explicit Rig(const std::string& scenario_text, sim::ScriptedDriverOptions driver_options = {},
               sim::EmulatorOptions emulator_options = {})
      : config_(LoadSlaveConfig(TELEOP_SLAVE_YAML)),
        scenario_(vehicle::ParseScenario(scenario_text, "test.yaml")),
        bus_(can::InProcessCanBus::Create({[this] { return Nanoseconds(); }})),
        slave_port_(bus_->Attach("slave")),
        ecu_port_(bus_->Attach("ecus")),
        other_port_(bus_->Attach("other", 4096)),
        driver_(scenario_, driver_options),
        emulator_(emulator_options, scenario_, ecu_port_),
        controller_(config_, slave_port_, driver_) {}

  void AddFault(const std::string& text) {
    const auto fault = sim::ParseFault(text);
    ASSERT_TRUE(fault) << fault.error();
    emulator_.AddFault(*fault);
  }

  // One cycle: the ECUs, then the slave (which thus sees frames sent in the same cycle).
  const SlaveStepResult& StepOnce() {
    now_s_ = kPeriod_s * static_cast<double>(steps_++);
    emulator_.Step(now_s_);
    return controller_.Step(now_s_);
  }

  // One cycle of the ECUs alone: the slave has gone silent.
  void StepEcusOnly() {
    now_s_ = kPeriod_s * static_cast<double>(steps_++);
    emulator_.Step(now_s_);
  }

  // Runs until `until_s`, calling `each` after every cycle.
  template <class Each>
  void RunUntil(double until_s, Each each) {
    while (now_s_ + kPeriod_s <= until_s + 1e-9) each(StepOnce());
  }
  void RunUntil(double until_s) {
    RunUntil(until_s, [](const SlaveStepResult&) {});
  }

  // The first time (s) `mode` is reached while running to `until_s`, if it is.
  std::optional<double> RunUntilMode(double until_s, SupervisorMode mode) {
    std::optional<double> reached;
    RunUntil(until_s, [&](const SlaveStepResult& r) {
      if (!reached && r.supervisor.mode == mode) reached = r.now_s;
    });
    return reached;
  }

  [[nodiscard]] double now_s() const { return now_s_; }
  [[nodiscard]] const vehicle::VehicleState& vehicle() const { return emulator_.state(); }
  [[nodiscard]] const SlaveStepResult& last() const { return controller_.last(); }
  [[nodiscard]] const SlaveController& controller() const { return controller_; }
  [[nodiscard]] const sim::VehicleEmulator& emulator() const { return emulator_; }
  can::InProcessCanPort& other() { return other_port_; }
  can::InProcessCanPort& slave_port() { return slave_port_; }

 private:
  std::chrono::nanoseconds Nanoseconds() const {
    return std::chrono::nanoseconds{static_cast<std::int64_t>(std::llround(now_s_ * 1e9))};
  }

  double now_s_ = 0.0;
  std::uint64_t steps_ = 0;
  SlaveConfig config_;
  vehicle::Scenario scenario_;
  std::shared_ptr<can::InProcessCanBus> bus_;
  can::InProcessCanPort slave_port_;
  can::InProcessCanPort ecu_port_;
  can::InProcessCanPort other_port_;
  sim::ScriptedDriverSource driver_;
  sim::VehicleEmulator emulator_;
  SlaveController controller_;
};

TEST(SlaveVehicle, AcceleratesWithARateLimitedThrottle) {
  // Given an armed vehicle and a driver who opens the throttle to 0.5 at 0.5 s.
  Rig rig(Scenario("{}", ""));
  double previous = 0.0;
  double max_rise = 0.0;
  // When it runs for 6 s.
  rig.RunUntil(6.0, [&](const SlaveStepResult& r) {
    max_rise = std::max(max_rise, r.applied_throttle_fraction - previous);
    previous = r.applied_throttle_fraction;
  });
  // Then it drives, the throttle opened no faster than its limit and the vehicle sped up.
  EXPECT_EQ(rig.last().supervisor.mode, SupervisorMode::kDriving);
  EXPECT_EQ(rig.last().supervisor.latched_faults, 0U);
  EXPECT_NEAR(rig.last().applied_throttle_fraction, 0.5, 1e-9);
  EXPECT_LE(max_rise, rig.controller().config().throttle.rise_rate_per_s * kPeriod_s + 1e-9);
  EXPECT_GT(rig.vehicle().speed_mps, 2.0);
  // The slave's speed (from the wheel-speed frames) agrees with the physics.
  EXPECT_NEAR(rig.last().speed_mps, rig.vehicle().speed_mps, 0.1);
  EXPECT_EQ(rig.controller().io().counters().e2e_errors, 0U);
  EXPECT_GT(rig.last().vehicle_state.battery_current_a, 1.0);
}

TEST(SlaveVehicle, SteersToTheCommandedAngleDespiteAnEcuZeroOffset) {
  // Given a steering ECU whose zero is off by 0.03 rad and a driver who steers 15 deg left.
  sim::EmulatorOptions emulator;
  emulator.steering_zero_offset_rad = 0.03;
  Rig rig(Scenario("{}", "  event_3: {time_s: 2, steering_angle_deg: 15}\n"), {}, emulator);
  // When it runs for 6 s.
  rig.RunUntil(6.0);
  // Then the road wheels stand at 15 deg: the slave's loop trimmed the ECU's offset out.
  const double target_rad = 15.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(rig.vehicle().road_wheel_angle_rad, target_rad, 0.003);
  EXPECT_NEAR(rig.last().commands.steering.road_wheel_angle_rad, target_rad - 0.03, 0.005);
  EXPECT_GT(rig.vehicle().yaw_rate_radps, 0.1);  // turning left
  EXPECT_EQ(rig.last().supervisor.mode, SupervisorMode::kDriving);
  EXPECT_GT(rig.last().vehicle_state.angular_rate_V_radps[2], 0.1);
}

TEST(SlaveVehicle, BrakesToAStandstill) {
  // Given a driver who accelerates, then brakes at half pedal from 5 s, on a stretched cable.
  sim::EmulatorOptions emulator;
  emulator.brake_cable_offset_m = -0.002;
  Rig rig(Scenario("{}", "  event_3: {time_s: 5, throttle_fraction: 0, brake_fraction: 0.5}\n"),
          {}, emulator);
  rig.RunUntil(5.0);
  const double speed_at_brake = rig.vehicle().speed_mps;
  ASSERT_GT(speed_at_brake, 2.0);
  // When it runs on for 5 s.
  rig.RunUntil(10.0);
  // Then the vehicle stands still, still in the operator's hands, and the cable stands where
  // the pedal asks (the slave's loop made up the stretch).
  EXPECT_LT(std::abs(rig.vehicle().speed_mps), 0.01);
  EXPECT_EQ(rig.last().supervisor.mode, SupervisorMode::kDriving);
  const BrakeConfig& brake = rig.controller().config().brake;
  const double setpoint_m = brake.cable_slack_m + 0.5 * (brake.full_stroke_m - brake.cable_slack_m);
  EXPECT_NEAR(rig.last().brake_cable_setpoint_m, setpoint_m, 1e-12);
  EXPECT_NEAR(rig.vehicle().brake_cable_position_m, setpoint_m, 2e-4);
}

TEST(SlaveVehicle, StopsForAnObstacleTheDriverIgnores) {
  // Given a pole 20 m ahead and a driver who keeps the throttle open.
  Rig rig(Scenario("\n  obstacle_1: {shape: circle, center_m: [20, 0], radius_m: 0.3}", ""));
  // When it runs for 20 s.
  const std::optional<double> stop_s = rig.RunUntilMode(20.0, SupervisorMode::kObstacleStop);
  // Then the supervisor stopped the vehicle short of the pole and holds it there.
  ASSERT_TRUE(stop_s);
  EXPECT_EQ(rig.last().supervisor.mode, SupervisorMode::kObstacleStop);
  EXPECT_LT(std::abs(rig.vehicle().speed_mps), 0.01);
  const double front_x_m = rig.vehicle().x_W_m + 1.95;  // the front bumper (laser mount)
  EXPECT_LT(front_x_m, 20.0 - 0.3);
  EXPECT_GT(front_x_m, 20.0 - 0.3 - 3.0);  // not absurdly early either
  EXPECT_EQ(rig.last().applied_throttle_fraction, 0.0);
  EXPECT_TRUE(rig.last().ranges.laser_valid);
}

// The IMU frames the emulator sends, as the slave decodes them into its vehicle state, over
// the first 8 s; the vehicle drives east from x = 0 with the throttle at 0.5.
struct ImuSwing {
  double f_z_max = -1e9, f_z_min = 1e9, pitch_rate_abs = 0.0, roll_rate_abs = 0.0;
  double x_at_end_m = 0.0;
};

ImuSwing DriveOver(const std::string& bumps) {
  Rig rig(Scenario("{}" + bumps, ""));
  ImuSwing swing;
  rig.RunUntil(8.0, [&](const SlaveStepResult& r) {
    if (r.now_s < 1.0) return;  // the first IMU frames
    const auto& f = r.vehicle_state.specific_force_V_mps2;
    const auto& w = r.vehicle_state.angular_rate_V_radps;
    swing.f_z_max = std::max(swing.f_z_max, f[2]);
    swing.f_z_min = std::min(swing.f_z_min, f[2]);
    swing.pitch_rate_abs = std::max(swing.pitch_rate_abs, std::abs(w[1]));
    swing.roll_rate_abs = std::max(swing.roll_rate_abs, std::abs(w[0]));
  });
  swing.x_at_end_m = rig.vehicle().x_W_m;
  return swing;
}

TEST(SlaveVehicle, TheImuFramesCarryTheBumpsHeaveAndPitch) {
  // Given the thesis' bump (1 m long, 5 cm high) across the lane 8 m ahead, and the same road
  // without it.
  const ImuSwing bump = DriveOver(
      "\nbumps:\n  bump_1: {from_m: [8, -2.5], to_m: [8, 2.5], length_m: 1.0, height_m: 0.05}");
  const ImuSwing left = DriveOver(
      "\nbumps:\n  bump_1: {from_m: [8, -2.5], to_m: [8, 2.5], length_m: 1.0, height_m: 0.05, "
      "side: left}");
  const ImuSwing flat = DriveOver("");
  // When the vehicle drives over it (it passes 8 m well within the 8 s).
  ASSERT_GT(bump.x_at_end_m, 12.0);
  // Then the IMU frames show the heave (the vertical specific force swinging around g) and
  // the pitch rate; the one-sided bump rolls as well; the flat road shows neither beyond the
  // sensor's noise and bias (0.02 m/s^2 and 0.002 rad/s sigma, 0.03 m/s^2 and 0.0005 rad/s).
  constexpr double kG = 9.80665;
  EXPECT_GT(bump.f_z_max, kG + 1.0);
  EXPECT_LT(bump.f_z_min, kG - 0.5);
  EXPECT_GT(bump.pitch_rate_abs, 0.1);
  EXPECT_LT(bump.roll_rate_abs, 0.02);
  EXPECT_GT(left.roll_rate_abs, 0.1);
  EXPECT_LT(flat.f_z_max, kG + 0.2);
  EXPECT_GT(flat.f_z_min, kG - 0.2);
  EXPECT_LT(flat.pitch_rate_abs, 0.02);
  EXPECT_LT(flat.roll_rate_abs, 0.02);
}

// The vehicle state's roll and pitch (the slave's estimate from the IMU frames) against the
// simulated body's ride over the first 8 s; the vehicle drives east from x = 0 with the
// throttle at 0.5 and crosses a bump at 8 m.
struct AttitudeTrack {
  double model_pitch_abs = 0.0, model_roll_abs = 0.0;
  double pitch_error_abs = 0.0, roll_error_abs = 0.0;
  double x_at_end_m = 0.0;
};

AttitudeTrack TrackAttitude(const std::string& bumps) {
  Rig rig(Scenario("{}" + bumps, ""));
  AttitudeTrack track;
  rig.RunUntil(8.0, [&](const SlaveStepResult& r) {
    // The ride model's coordinates: [heave, pitch (nose down), roll (left side up), ...].
    const double model_pitch_rad = rig.emulator().ride().body.position[1];
    const double model_roll_rad = rig.emulator().ride().body.position[2];
    track.model_pitch_abs = std::max(track.model_pitch_abs, std::abs(model_pitch_rad));
    track.model_roll_abs = std::max(track.model_roll_abs, std::abs(model_roll_rad));
    track.pitch_error_abs =
        std::max(track.pitch_error_abs, std::abs(r.vehicle_state.pitch_rad - model_pitch_rad));
    track.roll_error_abs =
        std::max(track.roll_error_abs, std::abs(r.vehicle_state.roll_rad - model_roll_rad));
  });
  track.x_at_end_m = rig.vehicle().x_W_m;
  return track;
}

TEST(SlaveVehicle, TheVehicleStatesRollAndPitchFollowTheBodysRide) {
  // Given the thesis' bump under the left wheels only (it pitches and rolls the body), and
  // the same road without it (accelerating from standstill to about 4 m/s: the IMU's x axis
  // reads that acceleration, which is not a tilt).
  const AttitudeTrack left = TrackAttitude(
      "\nbumps:\n  bump_1: {from_m: [8, -2.5], to_m: [8, 2.5], length_m: 1.0, height_m: 0.05, "
      "side: left}");
  const AttitudeTrack flat = TrackAttitude("");
  ASSERT_GT(left.x_at_end_m, 12.0);
  // Then on the flat road the model stays level and the estimate within what the sensor's
  // biases leave (0.02 m/s^2 and 0.015 m/s^2 against g: 2 mrad; the gyro's 1 mrad/s over the
  // 1 s levelling: 1 mrad); over the bump the model pitches and rolls by tens of milliradians
  // and the estimate follows it within a tenth of that beyond the same bias (the IMU frames
  // are up to 10 ms old).
  EXPECT_EQ(flat.model_pitch_abs, 0.0);
  EXPECT_EQ(flat.model_roll_abs, 0.0);
  EXPECT_LT(flat.pitch_error_abs, 0.005);
  EXPECT_LT(flat.roll_error_abs, 0.005);
  EXPECT_GT(left.model_pitch_abs, 0.01);
  EXPECT_GT(left.model_roll_abs, 0.01);
  EXPECT_LT(left.pitch_error_abs, flat.pitch_error_abs + 0.1 * left.model_pitch_abs);
  EXPECT_LT(left.roll_error_abs, flat.roll_error_abs + 0.1 * left.model_roll_abs);
}

// The demo's scenario (deploy/scenarios/demo.yaml) through the slave's real cycle in
// simulated time, as `teleop-slave --sim --scenario deploy/scenarios/demo.yaml` drives it:
// drive off, a left turn of about 90 deg onto the road north, the bump, the parked van the
// supervisor stops for while the driver keeps the throttle open (and no stop before it), then
// the operator's emergency stop. TELEOP_TRACE=1 prints the run every 0.5 s.
TEST(SlaveVehicle, TheDemoTurnsCrossesTheBumpAndStopsForTheVanThenTheEmergencyStop) {
  const std::filesystem::path demo =
      std::filesystem::path{TELEOP_SLAVE_YAML}.parent_path().parent_path() / "scenarios" /
      "demo.yaml";
  std::ifstream in(demo);
  ASSERT_TRUE(in.good()) << demo;
  std::stringstream text;
  text << in.rdbuf();
  Rig rig(text.str());
  const vehicle::Scenario scenario = vehicle::ParseScenario(text.str(), demo.string());
  ASSERT_EQ(scenario.world.bumps.size(), 1U);
  const vehicle::RoadBump& bump = scenario.world.bumps[0];
  const bool trace = std::getenv("TELEOP_TRACE") != nullptr;

  struct Stop {
    double t_s;
    SupervisorMode mode;
    double x_m, y_m, speed_mps;
  };
  std::vector<Stop> stops;
  SupervisorMode previous = SupervisorMode::kStandby;
  double max_yaw_rad = 0.0, bump_speed_mps = 0.0, f_z_max = 0.0, pitch_rate_abs = 0.0;
  double top_speed_mps = 0.0;
  rig.RunUntil(scenario.duration_s, [&](const SlaveStepResult& r) {
    const vehicle::VehicleState& v = rig.vehicle();
    max_yaw_rad = std::max(max_yaw_rad, v.yaw_WV_rad);
    top_speed_mps = std::max(top_speed_mps, v.speed_mps);
    const SupervisorMode mode = r.supervisor.mode;
    if (mode != previous && mode != SupervisorMode::kDriving) {
      stops.push_back({r.now_s, mode, v.x_W_m, v.y_W_m, v.speed_mps});
    }
    previous = mode;
    // The bump lies across the road north: the rear axle crosses its crest line.
    if (std::abs(v.y_W_m - bump.p_WoA_W_m.y()) < 0.05) bump_speed_mps = v.speed_mps;
    if (std::abs(v.y_W_m - bump.p_WoA_W_m.y()) < 4.0) {
      f_z_max = std::max(f_z_max, r.vehicle_state.specific_force_V_mps2[2]);
      pitch_rate_abs = std::max(pitch_rate_abs, std::abs(r.vehicle_state.angular_rate_V_radps[1]));
    }
    if (trace && std::fmod(r.now_s + 1e-9, 0.5) < kPeriod_s) {
      const auto range = [&r](std::size_t i) {
        return r.ranges.ultrasonic_valid[i] ? r.ranges.ultrasonic_range_m[i] : -1.0;
      };
      std::printf("t=%5.2f %-15s x=%6.2f y=%6.2f yaw=%6.1f deg v=%4.2f laser=%5.2f "
                  "ultrasonic front %5.2f %5.2f\n",
                  r.now_s, ToString(mode), v.x_W_m, v.y_W_m,
                  v.yaw_WV_rad * 180.0 / std::numbers::pi, v.speed_mps,
                  r.ranges.laser_valid ? r.ranges.laser_range_m : -1.0, range(0), range(1));
    }
  });
  for (const Stop& stop : stops) {
    std::printf("stop at %.2f s: %s at (%.2f, %.2f), %.2f m/s\n", stop.t_s, ToString(stop.mode),
                stop.x_m, stop.y_m, stop.speed_mps);
  }
  std::printf("demo: turn %.1f deg, bump crossed at %.2f m/s (f_z up to %.2f m/s^2, pitch rate "
              "%.2f rad/s), top speed %.2f m/s\n",
              max_yaw_rad * 180.0 / std::numbers::pi, bump_speed_mps, f_z_max, pitch_rate_abs,
              top_speed_mps);
  // The turn is about 90 deg.
  EXPECT_NEAR(max_yaw_rad, std::numbers::pi / 2.0, 0.1);
  // The bump is crossed at speed and felt.
  EXPECT_GT(bump_speed_mps, 1.5);
  EXPECT_GT(f_z_max, 9.80665 + 1.0);
  EXPECT_GT(pitch_rate_abs, 0.1);
  // Exactly two stops: the van (the obstacle stop, moving, in the lane short of the van's rear
  // at y = 27.5 m; the laser sits 1.95 m ahead of V), then the emergency stop.
  ASSERT_EQ(stops.size(), 2U);
  EXPECT_EQ(stops[0].mode, SupervisorMode::kObstacleStop);
  EXPECT_GT(stops[0].speed_mps, 1.5);
  EXPECT_GT(stops[0].y_m, 15.0);
  EXPECT_EQ(stops[1].mode, SupervisorMode::kEmergencyStop);
  EXPECT_EQ(rig.last().supervisor.mode, SupervisorMode::kEmergencyStop);
  EXPECT_LT(rig.vehicle().y_W_m + 1.95, 27.5);
  EXPECT_GT(rig.vehicle().x_W_m, 4.6 + 0.6);
  EXPECT_LT(rig.vehicle().x_W_m, 11.6 - 0.6);
  EXPECT_LT(std::abs(rig.vehicle().speed_mps), 0.01);
}

TEST(SlaveVehicle, LinkLossStopsUnderControlAndHolds) {
  // Given a driver whose samples stop at 5 s.
  sim::ScriptedDriverOptions driver;
  driver.link_loss_at_s = 5.0;
  Rig rig(Scenario("{}", ""), driver);
  rig.RunUntil(5.0);
  ASSERT_GT(rig.vehicle().speed_mps, 2.0);
  const double speed_at_loss = rig.vehicle().speed_mps;
  // When it runs on.
  std::optional<double> stop_s;
  std::optional<double> standstill_s;
  rig.RunUntil(12.0, [&](const SlaveStepResult& r) {
    if (!stop_s && r.supervisor.mode == SupervisorMode::kStopping) stop_s = r.now_s;
    if (!standstill_s && std::abs(rig.vehicle().speed_mps) < 0.01) standstill_s = r.now_s;
  });
  // Then the supervisor noticed within the link-loss timeout, stopped at about the controlled
  // deceleration (2.5 m/s^2), and holds the brake; it is not a fault.
  ASSERT_TRUE(stop_s);
  EXPECT_LT(*stop_s - 5.0, 0.1 + 2 * kPeriod_s);
  ASSERT_TRUE(standstill_s);
  const double mean_deceleration = speed_at_loss / (*standstill_s - *stop_s);
  EXPECT_NEAR(mean_deceleration, 2.5, 0.5);
  EXPECT_EQ(rig.last().supervisor.mode, SupervisorMode::kStopping);
  EXPECT_EQ(rig.last().supervisor.stop_cause, StopCause::kLinkLoss);
  EXPECT_EQ(rig.last().supervisor.latched_faults, 0U);
  EXPECT_GT(rig.vehicle().brake_cable_position_m, 0.02);  // the hold
}

TEST(SlaveVehicle, ACorruptedFeedbackCrcIsAFaultStopAfterThreeFrames) {
  // Given a steering ECU whose feedback CRC goes bad at 3 s.
  Rig rig(Scenario("{}", ""));
  rig.AddFault("crc:0x181@3");
  // When it runs.
  const std::optional<double> fault_s = rig.RunUntilMode(6.0, SupervisorMode::kFaultStop);
  // Then the third bad frame in a row (10 ms apart) latched a fault stop with full brake.
  ASSERT_TRUE(fault_s);
  EXPECT_NEAR(*fault_s, 3.0 + 0.02, 0.011);
  EXPECT_NE(rig.last().supervisor.latched_faults & fault::E2eErrors(can::Ecu::kSteering), 0U);
  EXPECT_TRUE(rig.last().commands.brake.emergency_brake);
  EXPECT_LT(std::abs(rig.vehicle().speed_mps), 0.01);
}

TEST(SlaveVehicle, AStuckCounterIsAFaultStop) {
  Rig rig(Scenario("{}", ""));
  rig.AddFault("counter:0x185@3");
  const std::optional<double> fault_s = rig.RunUntilMode(6.0, SupervisorMode::kFaultStop);
  ASSERT_TRUE(fault_s);
  EXPECT_NE(rig.last().supervisor.latched_faults & fault::E2eErrors(can::Ecu::kSensor), 0U);
  // A stuck counter over changing wheel speeds: a repeat when the bytes stay, a conflict when
  // they change, then a counter already seen in the epoch; three of them latch the fault.
  const VehicleIoCounters& counters = rig.controller().io().counters();
  EXPECT_GE(counters.e2e_repeated + counters.e2e_conflicts + counters.e2e_stale, 3U);
}

TEST(SlaveVehicle, ReplayedFramesAreAFaultStop) {
  // Given a node on the bus that records the wheel speeds and replays the last one 3 times.
  Rig rig(Scenario("{}", ""));
  const std::array filters{can::CanFilter::Standard(can::message_id::kWheelSpeeds)};
  ASSERT_EQ(rig.other().SetReceiveFilters(filters), can::CanStatus::kOk);
  rig.RunUntil(3.0);
  ASSERT_EQ(rig.last().supervisor.mode, SupervisorMode::kDriving);
  can::CanFrame frame;
  can::CanFrame last;
  while (rig.other().Receive(frame, std::chrono::nanoseconds{0}) == can::CanStatus::kOk) last = frame;
  ASSERT_EQ(last.id, can::message_id::kWheelSpeeds);
  // When the replays reach the slave between two genuine frames.
  for (int i = 0; i < 3; ++i) ASSERT_EQ(rig.other().Send(last), can::CanStatus::kOk);
  rig.StepOnce();
  // Then: three repeated counters in a row are a fault stop.
  EXPECT_EQ(rig.last().supervisor.mode, SupervisorMode::kFaultStop);
  EXPECT_NE(rig.last().supervisor.latched_faults & fault::E2eErrors(can::Ecu::kSensor), 0U);
}

TEST(SlaveVehicle, TwoReplayedFramesAreToleratedButCounted) {
  Rig rig(Scenario("{}", ""));
  const std::array filters{can::CanFilter::Standard(can::message_id::kWheelSpeeds)};
  ASSERT_EQ(rig.other().SetReceiveFilters(filters), can::CanStatus::kOk);
  rig.RunUntil(3.0);
  can::CanFrame frame;
  can::CanFrame last;
  while (rig.other().Receive(frame, std::chrono::nanoseconds{0}) == can::CanStatus::kOk) last = frame;
  for (int i = 0; i < 2; ++i) ASSERT_EQ(rig.other().Send(last), can::CanStatus::kOk);
  rig.RunUntil(4.0);
  EXPECT_EQ(rig.last().supervisor.mode, SupervisorMode::kDriving);
  EXPECT_EQ(rig.controller().io().counters().e2e_repeated, 2U);
}

TEST(SlaveVehicle, ACaptureReplayedBesideTheSensorIsNotTakenAndIsAFaultStop) {
  // Given a node that captured the wheel speeds while the vehicle stood (0 m/s) ...
  Rig rig(Scenario("{}", ""));
  const std::array filters{can::CanFilter::Standard(can::message_id::kWheelSpeeds)};
  ASSERT_EQ(rig.other().SetReceiveFilters(filters), can::CanStatus::kOk);
  rig.RunUntil(0.4);
  std::vector<can::CanFrame> capture;
  can::CanFrame frame;
  while (rig.other().Receive(frame, std::chrono::nanoseconds{0}) == can::CanStatus::kOk) {
    capture.push_back(frame);
  }
  ASSERT_GE(capture.size(), 30U);
  rig.RunUntil(3.0);
  ASSERT_EQ(rig.last().supervisor.mode, SupervisorMode::kDriving);
  ASSERT_GT(rig.last().measured.wheel_speeds.front_left_mps, 1.0);
  // When it replays the capture at the sensor's rate, beside the genuine sensor, while the
  // vehicle drives at over 1 m/s.
  int standing_still_taken = 0;
  std::optional<double> fault_s;
  for (std::size_t i = 0; i < capture.size() && !fault_s; ++i) {
    ASSERT_EQ(rig.other().Send(capture[i]), can::CanStatus::kOk);
    rig.StepOnce();
    if (rig.last().measured.wheel_speeds.front_left_mps < 0.5) ++standing_still_taken;
    rig.StepOnce();
    if (rig.last().measured.wheel_speeds.front_left_mps < 0.5) ++standing_still_taken;
    if (rig.last().supervisor.mode == SupervisorMode::kFaultStop) fault_s = rig.now_s();
  }
  // Then no replayed speed was taken as the vehicle's: each copy failed its CRC, its epoch long
  // over. The failures between the genuine frames added up to an E2E fault of the sensor ECU
  // within the replay's first 100 ms: a fault stop.
  EXPECT_EQ(standing_still_taken, 0);
  ASSERT_TRUE(fault_s);
  EXPECT_LT(*fault_s, 3.1);
  EXPECT_NE(rig.last().supervisor.latched_faults & fault::E2eErrors(can::Ecu::kSensor), 0U);
  const VehicleIoCounters& counters = rig.controller().io().counters();
  EXPECT_GE(counters.e2e_wrong_crc, 5U);
  EXPECT_EQ(counters.e2e_conflicts + counters.e2e_wrong_sequence + counters.e2e_stale, 0U);
  EXPECT_TRUE(rig.last().commands.brake.emergency_brake);
}

TEST(SlaveVehicle, UnknownIdsAndASecondCommanderAreCountedAndIgnored) {
  Rig rig(Scenario("{}", ""));
  rig.RunUntil(2.0);
  // Given frames the slave has no use for: unknown standard and extended ids, and a steering
  // command from another node.
  can::CanFrame unknown;
  unknown.id = 0x123;
  unknown.dlc = 8;
  can::CanFrame extended = unknown;
  extended.id = 0x185;  // the wheel speeds' id, but extended: another frame altogether
  extended.extended = true;
  const auto command = can::Encode(can::SteeringCommand{true, 0.5, 2.0}, 0, 0);
  ASSERT_TRUE(command);
  for (int i = 0; i < 50; ++i) {
    ASSERT_EQ(rig.other().Send(unknown), can::CanStatus::kOk);
    ASSERT_EQ(rig.other().Send(extended), can::CanStatus::kOk);
    rig.StepOnce();
  }
  // Then the unknown ones are counted and change nothing.
  const VehicleIoCounters& counters = rig.controller().io().counters();
  EXPECT_EQ(counters.unknown_ids, 100U);
  EXPECT_EQ(counters.e2e_errors + counters.e2e_conflicts + counters.e2e_wrong_sequence, 0U);
  EXPECT_EQ(rig.last().supervisor.mode, SupervisorMode::kDriving);
  // And the second commander's frames are counted by the slave; the steering ECU, which sees
  // them beside the slave's, latches its command E2E fault and the slave stops.
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(rig.other().Send(*command), can::CanStatus::kOk);
    rig.StepOnce();
  }
  EXPECT_EQ(counters.not_for_slave, 10U);
  const std::optional<double> stop_s = rig.RunUntilMode(3.0, SupervisorMode::kFaultStop);
  EXPECT_TRUE(stop_s);
}

TEST(SlaveVehicle, CorruptFaultFramesFromANodeAreAFaultStop) {
  // Given a node that sends three steering fault reports with a wrong CRC (the steering ECU
  // sends none while it is healthy, so no good frame comes between them).
  Rig rig(Scenario("{}", ""));
  rig.RunUntil(3.0);
  can::CanFrame corrupt;
  corrupt.id = can::message_id::Fault(can::Ecu::kSteering);
  corrupt.dlc = 8;
  corrupt.data = {0x00, 0x01, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 3; ++i) ASSERT_EQ(rig.other().Send(corrupt), can::CanStatus::kOk);
  rig.StepOnce();
  EXPECT_EQ(rig.last().supervisor.mode, SupervisorMode::kFaultStop);
  EXPECT_NE(rig.last().supervisor.latched_faults & fault::E2eErrors(can::Ecu::kSteering), 0U);
}

TEST(SlaveVehicle, AFeedbackFrameThatStopsIsATimeoutFault) {
  // Given a brake ECU whose feedback stops at 3 s.
  Rig rig(Scenario("{}", ""));
  rig.AddFault("stop:0x182@3");
  const std::optional<double> fault_s = rig.RunUntilMode(6.0, SupervisorMode::kFaultStop);
  // Then the protocol's 50 ms timeout latched a feedback-timeout fault stop.
  ASSERT_TRUE(fault_s);
  EXPECT_NEAR(*fault_s - 3.0, 0.05, 0.011);
  EXPECT_EQ(rig.last().supervisor.latched_faults, fault::FeedbackTimeout(can::Ecu::kBrake));
  EXPECT_FALSE(rig.last().can_health.of(can::Ecu::kBrake).tracking_error);
  EXPECT_LT(std::abs(rig.vehicle().speed_mps), 0.01);
}

TEST(SlaveVehicle, AStalledSteeringMotorIsATrackingFault) {
  // Given a steering motor that stalls at 2 s and a driver who steers at 3 s.
  Rig rig(Scenario("{}", "  event_3: {time_s: 3, steering_angle_deg: 20}\n"));
  rig.AddFault("stall@2");
  const std::optional<double> fault_s = rig.RunUntilMode(8.0, SupervisorMode::kFaultStop);
  ASSERT_TRUE(fault_s);
  EXPECT_GT(*fault_s, 3.0);
  EXPECT_NE(rig.last().supervisor.latched_faults & fault::TrackingError(can::Ecu::kSteering), 0U);
  EXPECT_LT(std::abs(rig.vehicle().road_wheel_angle_rad), 0.01);
}

TEST(SlaveVehicle, CorruptCommandsMakeTheEcuReportAFatalFault) {
  // Given a node that sends three steering commands with a wrong CRC.
  Rig rig(Scenario("{}", ""));
  rig.RunUntil(3.0);
  can::CanFrame corrupt;
  corrupt.id = can::message_id::kSteeringCommand;
  corrupt.dlc = 5;
  corrupt.data = {0x00, 0x11, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 3; ++i) ASSERT_EQ(rig.other().Send(corrupt), can::CanStatus::kOk);
  // When the ECUs and the slave run on.
  const std::optional<double> fault_s = rig.RunUntilMode(4.0, SupervisorMode::kFaultStop);
  // Then the steering ECU latched its own fault, reported it, and the slave stopped.
  ASSERT_TRUE(fault_s);
  EXPECT_TRUE(rig.emulator().command_state(0).e2e_fault);
  EXPECT_NE(rig.last().supervisor.latched_faults & fault::EcuReported(can::Ecu::kSteering), 0U);
}

TEST(SlaveVehicle, BusOffIsAFaultStop) {
  // Given a vehicle driving, when the slave's controller goes bus-off.
  Rig rig(Scenario("{}", ""));
  rig.RunUntil(3.0);
  ASSERT_EQ(rig.last().supervisor.mode, SupervisorMode::kDriving);
  rig.slave_port().InjectBusState(can::CanBusState::kBusOff);
  rig.StepOnce();
  // Then the supervisor latches a bus-off fault stop at once.
  EXPECT_EQ(rig.last().supervisor.mode, SupervisorMode::kFaultStop);
  EXPECT_NE(rig.last().supervisor.latched_faults & fault::kBusOff, 0U);
  EXPECT_TRUE(rig.last().can_health.bus_off);
}

TEST(SlaveVehicle, EcusGoToTheirSafeStateWhenTheSlaveFallsSilent) {
  // Given a vehicle driving at speed.
  Rig rig(Scenario("{}", ""));
  rig.RunUntil(4.0);
  ASSERT_GT(rig.vehicle().speed_mps, 1.5);
  // When the slave sends nothing more for 3 s.
  for (int k = 0; k < 600; ++k) rig.StepEcusOnly();
  // Then every actuator ECU timed out: the brake pulled the cable fully and stopped the vehicle,
  // the drive cut its torque, and none latched a fatal fault (a timeout clears with the next
  // good command).
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(rig.emulator().command_state(i).timed_out) << i;
    EXPECT_FALSE(rig.emulator().command_state(i).e2e_fault) << i;
  }
  EXPECT_NEAR(rig.vehicle().brake_cable_position_m, 0.05, 1e-6);
  EXPECT_LT(std::abs(rig.vehicle().speed_mps), 0.01);
  EXPECT_LE(rig.vehicle().motor_torque_Nm, 0.0);
}

TEST(SlaveVehicle, GarbageFromTheLaserStopsTheVehicle) {
  // A laser that reads uniform garbage over its range reports obstacles that are not there;
  // the supervisor cannot tell, and stopping is the safe side.
  Rig rig(Scenario("{}", ""));
  rig.AddFault("garbage:laser@3");
  rig.RunUntil(12.0);
  EXPECT_LT(std::abs(rig.vehicle().speed_mps), 0.01);
  EXPECT_EQ(rig.last().supervisor.mode, SupervisorMode::kObstacleStop);
}

TEST(SlaveVehicle, NoEcusMeansTimeoutsAfterTheStartupGrace) {
  // Given a slave alone on the bus.
  const SlaveConfig config = LoadSlaveConfig(TELEOP_SLAVE_YAML);
  auto bus = can::InProcessCanBus::Create();
  can::InProcessCanPort port = bus->Attach("slave");
  ManualDriverControlsSource driver;
  SlaveController controller(config, port, driver);
  // When it runs through the grace and past the longest timeout.
  std::uint32_t faults_at_grace = 0;
  for (int k = 0; k <= 400; ++k) {
    const double t = kPeriod_s * k;
    controller.Step(t);
    if (t <= config.can.startup_grace_s) faults_at_grace = controller.last().supervisor.latched_faults;
  }
  // Then there was no fault within the grace, and every ECU timed out after it.
  EXPECT_EQ(faults_at_grace, 0U);
  for (std::size_t i = 0; i < kEcuCount; ++i) {
    EXPECT_TRUE(controller.last().can_health.ecus[i].feedback_timeout) << i;
  }
  EXPECT_EQ(controller.last().supervisor.mode, SupervisorMode::kFaultStop);
  EXPECT_FALSE(controller.last().commands.steering.enable);  // never drives a motor blind
  EXPECT_TRUE(controller.last().commands.brake.emergency_brake);
}


// The actuator commands of a stand-in for the slave, sent on the bus with their own alive
// counters: the ECUs' command timeout is the emulator's alone, whatever the slave does.
class Commander {
 public:
  explicit Commander(can::InProcessCanPort& port) : port_(port) {}

  // Driving at 0.3 throttle, or (`braking`) with the emergency brake and no throttle.
  void SendDriving(bool braking = false) {
    can::SteeringCommand steering;
    steering.enable = true;
    steering.road_wheel_angle_rad = 0.1;
    steering.max_rate_radps = 0.6;
    can::BrakeCommand brake;
    brake.enable = true;
    brake.cable_position_m = 0.0;
    brake.emergency_brake = braking;
    can::DriveCommand drive;
    drive.enable = true;
    drive.direction = DriveDirection::kForward;
    drive.accelerator = braking ? 0.0 : 0.3;
    drive.speed_limit_mps = 5.5;
    Send(steering, 0);
    Send(brake, 1);
    Send(drive, 2);
  }

  // The last frames sent, once more: what a replaying attacker or a stuck sender sends.
  void Replay() {
    for (const can::CanFrame& frame : last_) ASSERT_EQ(port_.Send(frame), can::CanStatus::kOk);
  }

 private:
  template <class Message>
  void Send(const Message& message, std::size_t freshness_slot) {
    const can::FreshnessSender::Stamp stamp = freshness_.Next(freshness_slot);
    const auto frame = can::Encode(message, stamp.counter, stamp.epoch);
    ASSERT_TRUE(frame.has_value());
    ASSERT_EQ(port_.Send(*frame), can::CanStatus::kOk);
    last_[next_last_++ % last_.size()] = *frame;
  }

  can::InProcessCanPort& port_;
  can::FreshnessSender freshness_{0};
  std::array<can::CanFrame, 3> last_{};
  std::size_t next_last_ = 0;
};

TEST(VehicleEmulatorEcus, EachEcuGoesToItsSafeStateWithinItsTimeoutAndFollowsValidCommandsAgain) {
  // Given the emulated vehicle driving off under a commander's frames (every 10 ms, the
  // commands' cycle), stepped every 5 ms in simulated time.
  const vehicle::Scenario scenario = vehicle::ParseScenario(
      "name: ecus\nduration_s: 60\nstart: {x_m: 0, y_m: 0, yaw_deg: 0}\nobstacles: {}\n",
      "ecus.yaml");
  double now_s = 0.0;
  auto bus = can::InProcessCanBus::Create({[&now_s] {
    return std::chrono::nanoseconds{static_cast<std::int64_t>(std::llround(now_s * 1e9))};
  }});
  can::InProcessCanPort ecu_port = bus->Attach("ecus");
  can::InProcessCanPort commander_port = bus->Attach("commander");
  const std::array<can::CanFilter, 1> nothing{can::CanFilter::Standard(0x7FF)};
  ASSERT_EQ(commander_port.SetReceiveFilters(nothing), can::CanStatus::kOk);
  const sim::EmulatorOptions options;
  sim::VehicleEmulator emulator(options, scenario, ecu_port);
  Commander commander(commander_port);
  std::int64_t step = 0;
  auto step_to = [&](double until_s, bool commanding) {
    while (kPeriod_s * static_cast<double>(step) <= until_s + 1e-9) {
      now_s = kPeriod_s * static_cast<double>(step);
      if (commanding && step % 2 == 0) commander.SendDriving();
      emulator.Step(now_s);
      ++step;
    }
  };
  step_to(2.0, true);
  ASSERT_GT(emulator.state().speed_mps, 0.5);
  ASSERT_NEAR(emulator.applied_inputs().throttle, 0.3, 1e-9);
  ASSERT_EQ(emulator.applied_inputs().brake_cable_setpoint_m, 0.0);
  const std::array<std::uint32_t, 3> command_ids{can::message_id::kSteeringCommand,
                                                 can::message_id::kBrakeCommand,
                                                 can::message_id::kDriveCommand};
  std::array<double, 3> timeout_s{};
  std::array<double, 3> last_usable_s{};
  for (std::size_t i = 0; i < 3; ++i) {
    timeout_s[i] = std::chrono::duration<double>(can::FindMessage(command_ids[i])->timeout).count();
    ASSERT_GT(timeout_s[i], 0.0);
    last_usable_s[i] = emulator.command_state(i).last_usable_s;
    ASSERT_FALSE(emulator.command_state(i).timed_out);
  }

  // When the commander falls silent (one replay of its last frames aside: no valid command).
  std::array<std::optional<double>, 3> timed_out_at;
  bool replayed = false;
  double angle_at_timeout_rad = 0.0;
  while (now_s < 4.0) {
    now_s = kPeriod_s * static_cast<double>(step++);
    if (!replayed && now_s > 2.03) {
      commander.Replay();
      replayed = true;
    }
    emulator.Step(now_s);
    for (std::size_t i = 0; i < 3; ++i) {
      const bool timed_out = emulator.command_state(i).timed_out;
      // Then no ECU gives up early, and each does within its timeout (one step late at most).
      if (now_s - last_usable_s[i] <= timeout_s[i]) {
        EXPECT_FALSE(timed_out) << i << " at " << now_s;
      } else {
        EXPECT_TRUE(timed_out) << i << " at " << now_s;
      }
      if (timed_out && !timed_out_at[i]) {
        timed_out_at[i] = now_s;
        EXPECT_LE(now_s, last_usable_s[i] + timeout_s[i] + kPeriod_s + 1e-9) << i;
      }
      EXPECT_FALSE(emulator.command_state(i).e2e_fault) << i;
    }
    if (timed_out_at[2] && *timed_out_at[2] == now_s) {
      // The drive's safe state: no throttle, neutral.
      EXPECT_EQ(emulator.applied_inputs().throttle, 0.0);
      EXPECT_EQ(emulator.applied_inputs().direction, DriveDirection::kNeutral);
    }
    if (timed_out_at[1] && *timed_out_at[1] == now_s) {
      // The brake's: the cable pulled to its full travel.
      EXPECT_EQ(emulator.applied_inputs().brake_cable_setpoint_m,
                options.vehicle.model.brake.cable_full_travel_m);
    }
    if (timed_out_at[0] && *timed_out_at[0] == now_s) {
      angle_at_timeout_rad = emulator.state().road_wheel_angle_rad;
    }
  }
  for (std::size_t i = 0; i < 3; ++i) ASSERT_TRUE(timed_out_at[i].has_value()) << i;
  EXPECT_TRUE(replayed);
  // The vehicle stood still with the brake applied, the throttle closed and the steering held.
  EXPECT_LT(std::abs(emulator.state().speed_mps), 0.01);
  EXPECT_NEAR(emulator.state().brake_cable_position_m,
              options.vehicle.model.brake.cable_full_travel_m, 1e-6);
  EXPECT_EQ(emulator.applied_inputs().throttle, 0.0);
  EXPECT_NEAR(emulator.state().road_wheel_angle_rad, angle_at_timeout_rad, 0.02);
  EXPECT_LT(std::abs(emulator.state().road_wheel_angle_rad - 0.1), 0.1);

  // When valid commands come again (their counters go on from the last valid frame), from the
  // next step on which the commander sends.
  const double resumed_s = kPeriod_s * static_cast<double>(step + step % 2);
  step_to(resumed_s + 0.01, true);
  // Then the ECUs, which forgot the commander's epoch when it fell silent (it may have
  // restarted in another), find it from the first four frames and take the next frame of each
  // command as its counter's reference: nothing is followed before ...
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(emulator.command_state(i).timed_out) << i;
  EXPECT_EQ(emulator.applied_inputs().throttle, 0.0);
  // ... and each ECU follows them from the third frame on.
  step_to(resumed_s + 0.02, true);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_FALSE(emulator.command_state(i).timed_out) << i;
  EXPECT_NEAR(emulator.applied_inputs().throttle, 0.3, 1e-9);
  EXPECT_EQ(emulator.applied_inputs().direction, DriveDirection::kForward);
  EXPECT_EQ(emulator.applied_inputs().brake_cable_setpoint_m, 0.0);
  EXPECT_NEAR(emulator.applied_inputs().road_wheel_angle_setpoint_rad, 0.1, 1e-9);
  step_to(resumed_s + 3.0, true);
  EXPECT_GT(emulator.state().speed_mps, 0.5);
}


// The deceleration the supervisor may at most assume for maximum braking
// (bounds::kMaxBrakeDeceleration_mps2) is what the vehicle's brakes reach: the emulated thesis
// vehicle (the shipped vehicle.yaml) braking with its cable at full travel decelerates at least
// that much, and not much more (the bound is the brakes' figure, not a loose one).
TEST(SlaveConfigBounds, TheVehicleReachesTheLargestBrakeDecelerationTheSupervisorMayAssume) {
  const vehicle::Scenario scenario = vehicle::ParseScenario(
      "name: brake\nduration_s: 60\nstart: {x_m: 0, y_m: 0, yaw_deg: 0}\nobstacles: {}\n",
      "brake.yaml");
  auto bus = can::InProcessCanBus::Create();
  can::InProcessCanPort ecu_port = bus->Attach("ecus");
  can::InProcessCanPort commander_port = bus->Attach("commander");
  const std::array<can::CanFilter, 1> nothing{can::CanFilter::Standard(0x7FF)};
  ASSERT_EQ(commander_port.SetReceiveFilters(nothing), can::CanStatus::kOk);
  const sim::EmulatorOptions options;
  sim::VehicleEmulator emulator(options, scenario, ecu_port);
  Commander commander(commander_port);
  const double full_travel_m = options.vehicle.model.brake.cable_full_travel_m;
  std::optional<double> t_full_s;
  double v_full_mps = 0.0;
  double decel_mps2 = 0.0;
  for (std::int64_t step = 0; step < 4000; ++step) {
    const double now_s = kPeriod_s * static_cast<double>(step);
    const bool braking = now_s >= 15.0;
    if (step % 2 == 0) commander.SendDriving(braking);
    emulator.Step(now_s);
    const vehicle::VehicleState& state = emulator.state();
    if (braking && !t_full_s && state.brake_cable_position_m >= full_travel_m - 1e-9) {
      t_full_s = now_s;
      v_full_mps = state.speed_mps;
    }
    if (t_full_s && state.speed_mps < 0.5) {
      decel_mps2 = (v_full_mps - state.speed_mps) / (now_s - *t_full_s);
      break;
    }
  }
  ASSERT_TRUE(t_full_s.has_value());
  ASSERT_GT(v_full_mps, 1.5);
  EXPECT_GE(decel_mps2, bounds::kMaxBrakeDeceleration_mps2) << "from " << v_full_mps << " m/s";
  EXPECT_LE(decel_mps2, 1.1 * bounds::kMaxBrakeDeceleration_mps2)
      << "from " << v_full_mps << " m/s";
}

// The command line's faults: each one parsed, or the first bad one as a setup error naming it.
TEST(ParseFaultsTest, EveryFaultOrTheFirstBadOneAsASetupError) {
  const std::vector<sim::InjectedFault> faults = sim::ParseFaults({"stall", "garbage:imu@2.5"});
  ASSERT_EQ(faults.size(), 2U);
  EXPECT_EQ(faults[0].kind, sim::FaultKind::kStallSteering);
  EXPECT_EQ(faults[0].from_s, 0.0);
  EXPECT_EQ(faults[1].kind, sim::FaultKind::kGarbageSensor);
  EXPECT_EQ(faults[1].sensor, sim::GarbageSensor::kImu);
  EXPECT_EQ(faults[1].from_s, 2.5);
  for (const std::string bad : {"garbage:nose", "stall@", "stall@-1", "stall@2s", "stall@nan"}) {
    try {
      (void)sim::ParseFaults({"stall", bad});
      ADD_FAILURE() << bad << " was taken";
    } catch (const SetupError& error) {
      EXPECT_NE(std::string{error.what()}.find("'" + bad + "'"), std::string::npos)
          << error.what();
    }
  }
}

}  // namespace
}  // namespace teleop::slave

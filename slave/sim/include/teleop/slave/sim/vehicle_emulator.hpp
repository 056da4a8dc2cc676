#pragma once
/// @file
/// The simulated vehicle behind the CAN protocol: an emulator of the steering,
/// brake, drive, sensor and IMU ECUs that speaks the vehicle protocol on a CanPort. It
/// receives the slave's actuator commands (checking E2E and timeouts as the real ECUs would),
/// steps common/vehicle's physics and sends feedback, battery, wheel speeds, IMU, laser,
/// ultrasonic ranges, heartbeats and fault reports at the protocol's cycle times.
///
/// The ECUs' own reactions, as a drive-by-wire ECU's (OSCC, Dataspeed): an actuator ECU whose
/// command times out (after it had one) or fails E2E `max_consecutive_command_errors` times in
/// a row (can::E2eErrorScore: good frames between take back half an error each) goes to its
/// safe state (steering holds where it is, the drive cuts its throttle and
/// selects neutral, the brake pulls the cable fully) and reports it; an E2E failure is fatal
/// and latched, a timeout is degraded and clears with the next good command (the slave's
/// supervisor, not the ECU, is what keeps the vehicle from driving off again without a re-arm).
/// Each ECU's timeout is its command message's `timeout` in the protocol table (50 ms for
/// SteeringCommand, BrakeCommand and DriveCommand; TeleopTimeoutMs in the DBC), times
/// EmulatorOptions::timeout_scale; a frame counts only if it decodes and passes its E2E check
/// (a replayed or corrupted frame does not refresh it). Before its first command an ECU is
/// idle: the brake released, no throttle, steering where it is.
///
/// Faults can be injected from a time on: a frame that stops, a corrupted CRC, a stuck alive
/// counter, a stalled steering motor, a sensor that reads garbage; the scenario's timeline may
/// inject the latter two as well.
///
/// Real-time safety: Step() is noexcept and allocation-free. Construction is not.

#include <array>
#include <cstdint>
#include <expected>
#include <string>
#include <string_view>
#include <vector>

#include "teleop/can/can_port.hpp"
#include "teleop/can/e2e.hpp"
#include "teleop/can/vehicle_protocol.hpp"
#include "teleop/vehicle/noise_source.hpp"
#include "teleop/vehicle/scenario.hpp"
#include "teleop/vehicle/vehicle_config.hpp"

namespace teleop::slave::sim {

enum class FaultKind : std::uint8_t {
  kStopFrame,      ///< the message is no longer sent
  kCorruptCrc,     ///< the message's CRC byte is wrong
  kStuckCounter,   ///< the message's alive counter stops advancing
  kStallSteering,  ///< the steering motor stalls
  kGarbageSensor,  ///< a sensor reads garbage (full-scale random values, flagged valid)
};

enum class GarbageSensor : std::uint8_t { kLaser, kUltrasonic, kImu, kWheelSpeeds };

/// One injected fault, active from `from_s` (scenario time: since the emulator's first Step).
struct InjectedFault {
  FaultKind kind = FaultKind::kStopFrame;
  std::uint32_t message_id = 0;  ///< for the three frame faults
  GarbageSensor sensor = GarbageSensor::kLaser;  ///< for kGarbageSensor
  double from_s = 0.0;
};

/// Parses a fault given on a command line: `stop:ID`, `crc:ID`, `counter:ID` (ID a message id
/// the emulator sends, hex with 0x or decimal), `stall`, `garbage:laser|ultrasonic|imu|wheels`,
/// each optionally followed by `@TIME_S`. An error message names what is wrong.
[[nodiscard]] std::expected<InjectedFault, std::string> ParseFault(std::string_view text);
/// ParseFault of every `--fault` of a command line; throws SetupError with the first error.
[[nodiscard]] std::vector<InjectedFault> ParseFaults(const std::vector<std::string>& texts);

struct EmulatorOptions {
  vehicle::VehicleConfig vehicle;
  /// The physics is stepped in steps of at most this.
  double physics_step_s = 0.005;
  std::uint64_t seed = 1;
  /// A mis-set zero of the steering ECU: it holds command + this.
  double steering_zero_offset_rad = 0.0;
  /// A stretched brake cable: the brake ECU holds command + this (when the command is > 0).
  double brake_cable_offset_m = 0.0;
  std::uint32_t max_consecutive_command_errors = 3;
  /// Command timeouts (the protocol's) are multiplied by this (>= 1), as on the slave.
  double timeout_scale = 1.0;
};

struct EmulatorCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t send_failures = 0;
  std::uint64_t commands_usable = 0;
  std::uint64_t command_errors = 0;  ///< E2E or decode failures of commands
  std::uint64_t frames_ignored = 0;
};

/// The actuator ECUs' view of the slave's commands.
struct EcuCommandState {
  bool ever_usable = false;
  double last_usable_s = 0.0;
  can::E2eErrorScore e2e_errors;
  bool timed_out = false;
  bool e2e_fault = false;  ///< latched
};

class VehicleEmulator {
 public:
  static constexpr std::size_t kMaxFaults = 16;

  /// `scenario` and `port` must outlive the emulator. Sets `port`'s receive filters to the
  /// commands and the slave's heartbeat and fault report. Throws can::CanSetupError.
  VehicleEmulator(const EmulatorOptions& options, const vehicle::Scenario& scenario,
                  can::CanPort& port);

  /// Adds a fault (at most kMaxFaults; more abort). Not real-time safe in spirit: call before
  /// running.
  void AddFault(const InjectedFault& fault);

  /// Advances to `now_s` (monotonic, s): reads the commands, steps the physics, sends what
  /// is due. The first call sets the scenario's time zero. Real-time safe.
  void Step(double now_s) noexcept;

  [[nodiscard]] const vehicle::VehicleState& state() const noexcept { return state_; }
  /// The body's ride over the scenario's bumps (at rest on flat road), which the IMU feels.
  [[nodiscard]] const vehicle::RideOnRoad& ride() const noexcept { return ride_; }
  [[nodiscard]] const EmulatorCounters& counters() const noexcept { return counters_; }
  /// Steering, brake, drive, in that order.
  [[nodiscard]] const EcuCommandState& command_state(std::size_t actuator) const noexcept {
    return commands_[actuator];
  }
  /// What the ECUs applied to the physics in the last Step: each actuator's command, or its
  /// safe state.
  [[nodiscard]] const vehicle::ActuatorInputs& applied_inputs() const noexcept { return inputs_; }
  /// Scenario time of the last Step.
  [[nodiscard]] double scenario_time_s() const noexcept { return scenario_time_s_; }

 private:
  struct Tx {
    std::uint32_t id = 0;
    can::Ecu ecu = can::Ecu::kSteering;  ///< the sending node
    std::size_t freshness_slot = 0;      ///< the message's number in its node's FreshnessSender
    double cycle_s = 0.0;
    double next_due_s = 0.0;
    can::FreshnessSender::Stamp last_stamp;
    bool sent_once = false;
  };
  struct FaultReportState {
    std::uint32_t active = 0;
    can::FaultSeverity severity = can::FaultSeverity::kNone;
    double next_due_s = 0.0;
    bool changed = false;
    Tx tx;
  };
  static constexpr std::size_t kTxCount = 14;  // 9 data messages, 5 heartbeats
  static constexpr std::size_t kActuators = 3;

  void ReadCommands(double now_s) noexcept;
  void UpdateCommandHealth(double now_s) noexcept;
  vehicle::ActuatorInputs Inputs(const vehicle::ScriptState& script) const noexcept;
  void SendDue(double now_s, const vehicle::SensorFaults& sensor_faults) noexcept;
  void SendFaultReports(double now_s) noexcept;
  template <class Message>
  void Send(Tx& tx, const Message& message, double t_s) noexcept;
  [[nodiscard]] bool Active(FaultKind kind, std::uint32_t id, double t_s) const noexcept;
  [[nodiscard]] can::EcuState HeartbeatState(can::Ecu ecu) const noexcept;

  EmulatorOptions options_;
  const vehicle::Scenario& scenario_;
  can::CanPort& port_;
  vehicle::VehicleState state_;
  vehicle::RideOnRoad ride_;
  std::array<InjectedFault, kMaxFaults> faults_{};
  std::size_t fault_count_ = 0;

  can::SteeringCommand steering_command_;
  can::BrakeCommand brake_command_;
  can::DriveCommand drive_command_;
  std::array<EcuCommandState, kActuators> commands_{};
  std::array<can::E2eReceiver, kActuators> command_e2e_;
  can::FreshnessReceiver slave_freshness_;  ///< the slave's epoch, as the ECUs follow it
  std::array<double, kActuators> command_timeout_s_{};

  std::array<Tx, kTxCount> tx_{};
  std::array<FaultReportState, 5> fault_reports_{};  // steering, brake, drive, sensor, imu
  /// Each ECU's freshness, by node id (index 0 and the slave's unused).
  std::array<can::FreshnessSender, 7> freshness_;
  vehicle::ActuatorInputs inputs_;
  can::ImuAngularRate imu_rate_;
  vehicle::NoiseSource imu_noise_;
  vehicle::NoiseSource wheel_noise_;
  vehicle::NoiseSource range_noise_;
  EmulatorCounters counters_;

  bool started_ = false;
  double start_s_ = 0.0;
  double last_s_ = 0.0;
  double scenario_time_s_ = 0.0;
};

}  // namespace teleop::slave::sim

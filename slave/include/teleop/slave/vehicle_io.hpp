#pragma once
/// @file
/// VehicleIo: the slave's side of the vehicle's CAN bus. It owns no socket: it talks
/// through a CanPort& (SocketCAN on the vehicle, the in-process bus in tests and the simulated
/// run), so the control code cannot tell them apart.
///
/// - Read(now_s) drains every frame that is waiting (the port receives every id, so that
///   unknown ids are counted), decodes each through the protocol's
///   codecs and one E2eReceiver per message, and keeps the latest usable value of each;
///   it tracks per-message timeouts (the protocol table's), E2E errors in a row and bus-off,
///   and condenses them into the supervisor's CanHealth.
/// - Write(now_s, commands) sends the actuator commands and the slave's heartbeat, each at its
///   cycle time from the protocol table, with alive counters and CRC.
/// - WriteCommands(now_s, commands, fresh) sends the actuator commands at once, between two
///   cycles, for a fresh driver command. Every frame of an actuator id keeps at least
///   command_min_spacing_s from the one before it, so that a burst of commands cannot flood
///   the bus: a frame the spacing holds back is pending and goes out as soon as the spacing
///   allows (NextPendingSend_s says when). An actuator frame restarts its id's refresh
///   cycle, so that the periodic frames are the refresh of the ECUs' timeouts when no fresh
///   command comes, not extra frames beside the fresh ones.
///
/// Time: `now_s` is the loop's monotonic time. Timeouts are measured against the step in
/// which a frame was read, not the frame's kernel stamp (CLOCK_REALTIME, another time base);
/// the loop reads every step, so the two differ by at most one period.
///
/// Real-time safety: Read() and Write() are noexcept, allocation-free and never block (the
/// port is polled with a zero timeout). The constructor sets the port's receive filters and
/// is not real-time safe.

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>

#include "teleop/can/can_port.hpp"
#include "teleop/can/vehicle_protocol.hpp"
#include "teleop/slave/safety_supervisor.hpp"

namespace teleop::slave {

/// What the slave sends.
struct ActuatorCommands {
  can::SteeringCommand steering;
  can::BrakeCommand brake;
  can::DriveCommand drive;
  can::EcuState slave_state = can::EcuState::kInit;  ///< for the heartbeat
};

/// The latest usable value of every message the slave receives; `has_*` is false until the
/// first usable frame (the value is then the default).
struct MeasuredVehicle {
  can::SteeringFeedback steering;
  can::BrakeFeedback brake;
  can::DriveFeedback drive;
  can::BatteryStatus battery;
  WheelSpeeds wheel_speeds;
  can::ImuSpecificForce imu_specific_force;
  can::ImuAngularRate imu_angular_rate;
  can::LaserRange laser;
  can::UltrasonicRanges ultrasonic;
  bool has_steering = false;
  bool has_brake = false;
  bool has_drive = false;
  bool has_wheel_speeds = false;
  bool has_imu = false;
  /// Usable ImuSpecificForce frames decoded so far: a change says a new IMU frame.
  std::uint64_t imu_frames = 0;
  /// When the newest of them was received (CanFrame::receive_time: the kernel's stamp on
  /// CLOCK_REALTIME on a real bus).
  std::chrono::nanoseconds imu_receive_time{0};
};

/// Settings of the CAN layer (part of the slave's YAML).
struct VehicleIoConfig {
  /// Until a message's first usable frame, its timeout counts from the first Read() plus
  /// this grace: the ECUs may boot after the slave.
  double startup_grace_s = 1.0;
  /// Every protocol timeout is multiplied by this (>= 1): room for a slow host (user-mode
  /// Linux in the tests); 1 on the vehicle.
  double timeout_scale = 1.0;
  /// The least time between two frames of one actuator command id (s, >= 0).
  double command_min_spacing_s = 0.001;
};

/// The messages the slave receives.
inline constexpr std::size_t kSlaveReceivedMessages = 19;

/// What became of one received message's frames.
struct MessageInputCounts {
  std::uint32_t id = 0;
  std::uint64_t received = 0;  ///< frames of the id with the message's length or not
  std::uint64_t used = 0;      ///< taken as new data
  std::uint64_t crc = 0;       ///< failed the CRC in every epoch they may carry
};

/// Counters since construction, for the log, the run's summary and tests.
struct VehicleIoCounters {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_usable = 0;
  /// Frames of the slave's messages whose length, CRC or counter value was bad: the sum of
  /// the next three.
  std::uint64_t e2e_errors = 0;
  std::uint64_t e2e_wrong_length = 0;
  std::uint64_t e2e_wrong_crc = 0;
  std::uint64_t e2e_invalid_counter = 0;  ///< counter 15
  std::uint64_t e2e_repeated = 0;  ///< the last frame again (stuck sender or replay)
  std::uint64_t e2e_conflicts = 0;  ///< the last counter with other bytes (a second sender)
  /// A counter already seen in the ECU's epoch: a copy of an earlier frame of the epoch. (A
  /// copy of a frame of an earlier epoch fails its CRC: e2e_wrong_crc.)
  std::uint64_t e2e_stale = 0;
  std::uint64_t e2e_wrong_sequence = 0;  ///< a counter jump beyond the message's rule, or back
  std::uint64_t e2e_initial = 0;  ///< first frames after start, a timeout or a conflict (not used)
  /// Frames read while their ECU's epoch was still being found (after start, or after its
  /// heartbeat timed out).
  std::uint64_t e2e_synchronising = 0;
  /// Times an ECU's epoch was found: once per ECU at start, again after each timeout of its
  /// heartbeat.
  std::uint64_t epoch_synchronisations = 0;
  std::uint64_t timeouts = 0;  ///< times a monitored message went quiet for its timeout
  std::uint64_t out_of_range = 0;
  /// Frames whose id is not in the protocol table (or extended frames): another bus's traffic,
  /// a misconfigured node or a flood.
  std::uint64_t unknown_ids = 0;
  /// Frames of the table that the slave is not a receiver of, other than its own: a second
  /// node sending the slave's commands or heartbeat.
  std::uint64_t not_for_slave = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t send_failures = 0;
  std::uint64_t encode_failures = 0;  ///< a command value outside its signal's range
  std::uint64_t command_frames_at_once = 0;  ///< actuator frames sent by WriteCommands
  std::uint64_t command_frames_held = 0;     ///< fresh frames the spacing held back a while
  /// Per received message, in VehicleIo's receive order.
  std::array<MessageInputCounts, kSlaveReceivedMessages> by_message{};
};

/// The slave's CAN layer. Holds a reference to `port`, which must outlive it.
class VehicleIo {
 public:
  /// Sets `port` to receive every frame (throws can::CanSetupError when the port refuses):
  /// frames that are not the slave's are counted and dropped in Read().
  VehicleIo(can::CanPort& port, const VehicleIoConfig& config);

  /// Drains the port and updates the measured values and the health. Real-time safe.
  void Read(double now_s) noexcept;

  /// Sends each command whose cycle is due at `now_s` or that is pending (all of them with
  /// `fresh`: a fresh command), within the spacing, and the heartbeat when due. Real-time safe.
  void Write(double now_s, const ActuatorCommands& commands, bool fresh = false) noexcept;
  /// Between cycles: with `fresh`, sends the actuator commands now (each id within the
  /// spacing, else pending); without, sends only the pending ones the spacing now allows.
  /// Never the heartbeat. Real-time safe.
  void WriteCommands(double now_s, const ActuatorCommands& commands, bool fresh) noexcept;
  /// When the earliest pending actuator frame may go out (s, the loop's time base), or
  /// +infinity when none is pending.
  [[nodiscard]] double NextPendingSend_s() const noexcept;

  [[nodiscard]] const MeasuredVehicle& measured() const noexcept { return measured_; }
  /// The CAN health for the supervisor (tracking_error is left false: the actuator loops set
  /// it).
  [[nodiscard]] const CanHealth& health() const noexcept { return health_; }
  [[nodiscard]] const VehicleIoCounters& counters() const noexcept { return counters_; }

  /// Index of a message in the receive table (kReceivedCount entries), for tests.
  static constexpr std::size_t kReceivedCount = kSlaveReceivedMessages;

 private:
  struct Received {
    std::uint32_t id = 0;
    can::Ecu ecu = can::Ecu::kSteering;
    double timeout_s = 0.0;  ///< 0: not monitored
    can::E2eReceiver e2e{1};
    double last_usable_s = 0.0;
    bool ever_usable = false;
    can::E2eErrorScore e2e_errors;
    bool ecu_reports_fatal = false;  ///< from this heartbeat or fault report
    bool timed_out = false;
  };
  struct Sent {
    std::uint32_t id = 0;
    std::size_t freshness_slot = 0;  ///< the message's number in the slave's FreshnessSender
    double cycle_s = 0.0;
    double next_due_s = 0.0;
    bool ever_sent = false;
    double last_sent_s = 0.0;
    bool pending = false;  ///< a fresh command the spacing has held back
  };

  void Handle(const can::CanFrame& frame, double now_s) noexcept;
  /// Decodes and checks a received frame into `out`; true when its data was taken.
  template <class Message>
  bool Accept(Received& entry, const can::CanFrame& frame, double now_s, Message& out,
              bool* has) noexcept;
  void UpdateHealth(double now_s) noexcept;
  [[nodiscard]] can::FreshnessReceiver& FreshnessOf(can::Ecu ecu) noexcept;
  /// Forgets `ecu`'s epoch and its messages' counter references (its heartbeat timed out).
  void Resynchronise(can::Ecu ecu) noexcept;
  template <class Message>
  void SendDue(Sent& entry, double now_s, const Message& message) noexcept;
  template <class Message>
  void Send(Sent& entry, const Message& message) noexcept;
  template <class Message>
  bool SendCommand(Sent& entry, double now_s, const Message& message, bool due) noexcept;
  [[nodiscard]] bool SpacingAllows(const Sent& entry, double now_s) const noexcept;

  can::CanPort& port_;
  VehicleIoConfig config_;
  std::array<Received, kReceivedCount> received_{};
  /// Each ECU's epoch as this receiver follows it, by node id.
  std::array<can::FreshnessReceiver, 7> freshness_{};
  std::array<Sent, 4> sent_{};
  can::FreshnessSender sent_freshness_;
  MeasuredVehicle measured_;
  CanHealth health_;
  VehicleIoCounters counters_;
  bool started_ = false;
  double start_s_ = 0.0;
  bool bus_off_ = false;
  bool scheduled_ = false;
  double last_write_s_ = 0.0;
};

}  // namespace teleop::slave

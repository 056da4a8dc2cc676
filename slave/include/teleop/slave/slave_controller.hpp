#pragma once
/// @file
/// The slave's 200 Hz cycle: CAN in -> latest driver controls -> safety supervisor
/// -> throttle rate limit, brake and steering loops -> CAN out; and the vehicle state and
/// ranges for publishing.
///
/// The actuator ECUs on this bus hold position setpoints (SteeringCommand, BrakeCommand) with
/// their own motor current loops. The slave closes the outer position loops on the measured
/// road-wheel angle and cable position (the PID with anti-windup of common/control, the
/// setpoint fed forward), so that an ECU's steady-state offset (a mis-set zero, a stretched
/// cable) is trimmed out, and it compares setpoint and measurement to detect an actuator that
/// does not follow (a stalled motor) for the supervisor.
///
/// Fresh commands do not wait for the cycle: OnInput() runs between two cycles when the
/// driver-controls source has something new (a DDS callback wakes the loop thread), lets the
/// supervisor judge it with every rule of a cycle (sequence, age, replay, e-stop, link loss)
/// and sends the actuator frames at once when it accepted a command or changed mode. Both run
/// on the loop thread, never at the same time.
///
/// Real-time safety: Step() and OnInput() are noexcept, allocation-free, reads no clock (time is an input)
/// and does not block. Construction is not real-time safe.

#include <array>
#include <cstdint>

#include "teleop/can/can_port.hpp"
#include "teleop/control/pid.hpp"
#include "teleop/messages/ranges.hpp"
#include "teleop/messages/vehicle_state.hpp"
#include "teleop/slave/attitude_estimator.hpp"
#include "teleop/slave/driver_controls_source.hpp"
#include "teleop/slave/safety_supervisor.hpp"
#include "teleop/slave/slave_config.hpp"
#include "teleop/slave/vehicle_io.hpp"

namespace teleop::slave {

/// One cycle's result: what was decided and sent, and what to publish.
struct SlaveStepResult {
  double now_s = 0.0;
  SupervisorOutput supervisor;
  ActuatorCommands commands;
  /// The loops' setpoints this cycle (before the position loops).
  double applied_throttle_fraction = 0.0;
  double steering_setpoint_rad = 0.0;
  double brake_fraction = 0.0;
  double brake_cable_setpoint_m = 0.0;
  double speed_mps = 0.0;
  double deceleration_mps2 = 0.0;  ///< measured, positive slowing down
  messages::VehicleState vehicle_state;
  messages::Ranges ranges;
  CanHealth can_health;  ///< with the actuator loops' tracking errors
  MeasuredVehicle measured;  ///< the decoded CAN values this cycle saw (for the log)
  /// This step decoded a new IMU frame (ImuSpecificForce): the vehicle state has new motion.
  bool new_imu_frame = false;
  /// This step was OnInput() (a fresh input between cycles), not a cycle.
  bool on_input = false;
};

class SlaveController {
 public:
  /// `config` is a loaded SlaveConfig (validated); `port` and `driver` must outlive this.
  /// Sets `port`'s receive filters.
  SlaveController(const SlaveConfig& config, can::CanPort& port, DriverControlsSource& driver);

  /// One cycle at monotonic time `now_s` (s). Real-time safe.
  const SlaveStepResult& Step(double now_s) noexcept;

  /// Between cycles, at monotonic time `now_s` (s): takes what the source has; when that is
  /// new (a sample, an emergency-stop change), steps the supervisor and the actuator loops
  /// on the last cycle's CAN values (the bus is read by the cycles) and sends the actuator
  /// frames at once if a command was accepted or the mode changed.
  /// Returns nullptr when there was nothing new (then it only sends frames the spacing held
  /// back). next_wake_s() says when held-back frames may go. Real-time safe.
  const SlaveStepResult* OnInput(double now_s) noexcept;
  /// When OnInput() should run again for frames the spacing held back (s), or +infinity.
  [[nodiscard]] double next_wake_s() const noexcept { return io_.NextPendingSend_s(); }

  [[nodiscard]] const SlaveStepResult& last() const noexcept { return result_; }
  [[nodiscard]] const VehicleIo& io() const noexcept { return io_; }
  [[nodiscard]] const SlaveConfig& config() const noexcept { return config_; }

 private:
  struct Tracking {
    double over_s = 0.0;
    bool error = false;
    void Update(bool over, double dt_s, double limit_s) noexcept;
  };

  double SpeedEstimate() const noexcept;
  void UpdateThrottle(const SupervisorOutput& out, double dt_s) noexcept;
  void UpdateBrake(const SupervisorOutput& out, double dt_s) noexcept;
  void UpdateSteering(const SupervisorOutput& out, double dt_s) noexcept;
  void FillOutputs(double now_s, double dt_s) noexcept;
  double StepTime(double now_s) noexcept;
  void Decide(double now_s, double dt_s) noexcept;
  [[nodiscard]] bool Fresh(messages::SupervisorMode mode_before) const noexcept;

  SlaveConfig config_;
  VehicleIo io_;
  DriverControlsSource& driver_;
  SafetySupervisor supervisor_;
  SlaveStepResult result_;
  DriverInputs inputs_;
  std::array<DriverCommand, kMaxCommandsPerStep> commands_{};

  double period_s_;
  bool has_last_now_ = false;
  double last_now_s_ = 0.0;
  double throttle_fraction_ = 0.0;
  double steering_setpoint_rad_ = 0.0;
  bool steering_initialised_ = false;
  control::PidState steering_pid_;
  control::PidState cable_pid_;
  control::PidState deceleration_pid_;
  double brake_fraction_ = 0.0;
  Tracking steering_tracking_;
  Tracking brake_tracking_;
  std::uint64_t steps_ = 0;
  std::uint64_t last_command_sequence_ = 0;
  double last_command_source_time_s_ = 0.0;
  double yaw_rad_ = 0.0;
  AttitudeEstimator attitude_;
  std::uint64_t imu_frames_seen_ = 0;
  bool remote_stop_seen_ = false;
};

}  // namespace teleop::slave

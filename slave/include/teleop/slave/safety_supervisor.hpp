#pragma once
/// @file
/// The slave's safety supervisor: a small pure state machine with latched faults between the
/// operator's driver commands and the vehicle's actuators.
///
/// Rules (each one a Given/When/Then test in tests/slave/safety_supervisor_test.cpp):
/// - One commander: the vehicle obeys exactly one writer of driver commands at a time, the
///   first that sends a *safe first command* while no one commands: a valid command that
///   arrives in that very step with enable set, the throttle released, the brake pressed and
///   no reset request. Commands of every other writer are rejected (kNotCommander, counted per
///   writer); before anyone commands, valid commands that are not a safe first command are
///   counted as kNotArmed. The commander is lost when it sent no valid command for
///   `link_loss_timeout_s`; only once it is lost *and* the vehicle stands still (not driving)
///   may another writer take over, with a safe first command of its own. Sequence numbers are
///   checked for the commander alone, so nothing another writer sends can lock it out.
/// - It boots in standby with the brake held and drives only after a safe first command, and
///   not while its input says that the e-stop state cannot be known yet (just started). It
///   never resumes driving by itself after any stop.
/// - A stalled loop (a step later than `loop_stall_timeout_s` after the previous one: the
///   process was stopped or starved) while driving: a controlled stop (kLoopStall), as for
///   link loss: whatever the vehicle did meanwhile was not supervised.
/// - Link loss (no valid command for `link_loss_timeout_s`) or a released dead-man switch
///   while driving: throttle to zero, steering held, a controlled stop at
///   `controlled_stop_deceleration_mps2`, then hold. Re-arming needs a fresh safe first
///   command; no reset is needed (the stop is not a fault).
/// - Emergency stop (from the master's command, the master's emergency-stop topic, or the
///   local input): maximum brake at once, latched.
/// - Obstacle: a valid range facing the direction of travel shorter than the stopping
///   distance at the current speed plus a margin -> maximum brake whatever the throttle,
///   until the way is clear and the throttle has been released.
/// - CAN faults (a feedback timeout, `max_consecutive_e2e_errors` counter/CRC errors in a row,
///   where a good frame between takes back half an error (can::E2eErrorScore),
///   bus-off, an actuator not following its setpoint, an ECU reporting a fatal fault), a
///   non-finite speed or a clock going backwards -> fault stop with maximum brake, latched.
/// - Latched stops (emergency, fault) clear only on an explicit reset request at standstill
///   with every cause gone (every emergency stop released); that leads to standby, from which a
///   safe first command arriving after the reset re-arms. A reset request comes from the
///   commander's command (or, while no one commands, from any valid command) or from the local
///   input on the vehicle.
/// - A command that is not finite, out of range, replayed, out of order, too old or from the
///   future is rejected and counted by reason; it neither drives nor refreshes the link. An
///   emergency-stop flag is honoured in every command, whoever sent it and whatever else is
///   wrong with it: stopping is always allowed, only moving needs a valid command.
///
/// Brake demand semantics (see BrakeDemand): the supervisor asks either for a brake fraction
/// (the operator's pedal, the standstill hold, or maximum), which the brake loop turns into a
/// cable position directly, or for a target deceleration (the controlled stop), which the
/// brake loop closes on the measured deceleration. At standstill a deceleration demand turns
/// into the hold fraction, so "stop at 2.5 m/s^2, then hold" needs no extra logic downstream.
///
/// Real-time safety: Step() is `noexcept`, allocation-free, reads no clock (time is an input)
/// and does no IO. Construction and the config check are not real-time safe.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "teleop/can/vehicle_ecu.hpp"
#include "teleop/core/demand.hpp"
#include "teleop/core/vehicle_signals.hpp"
#include "teleop/messages/driver_controls.hpp"
#include "teleop/messages/vehicle_state.hpp"

namespace teleop::slave {

/// Who sent a command: the sending DDS writer's GUID (16 bytes), or any fixed value for a
/// local source. Compared only for equality.
using WriterId = std::array<std::uint8_t, 16>;

/// One driver command as received (validated here, not before).
struct DriverCommand {
  WriterId writer{};
  std::uint64_t sequence_number = 0;  ///< +1 per sample from its writer
  /// When the master made the command, in the time base of SupervisorInput::now_s (s). The
  /// DDS adapter converts the sample's UTC source stamp with the offset between the slave's
  /// realtime and monotonic clocks at reception; the hosts must be time-synchronised.
  double source_time_s = 0.0;
  double throttle_fraction = 0.0;   ///< accelerator pedal, [0, 1]
  double brake_fraction = 0.0;      ///< brake pedal, [0, 1]
  double steering_angle_rad = 0.0;  ///< road-wheel angle, positive left
  messages::Gear gear = messages::Gear::kPark;
  bool enable = false;          ///< dead-man switch held
  bool emergency_stop = false;  ///< the operator's emergency stop
  bool reset_request = false;   ///< the operator asks to clear a latched stop
  /// Set when the adapter in front found the sample invalid in a way its fields can no longer
  /// show (an unknown enumerator decoded as a default, a non-finite value it replaced).
  bool invalid_at_edge = false;
};

/// The ECUs on the vehicle's CAN bus whose health the supervisor watches: every node but the
/// slave itself, in node-id order. CanHealth::ecus and the per-ECU fault bits follow it.
inline constexpr std::array<can::Ecu, 5> kSupervisedEcus{can::Ecu::kSteering, can::Ecu::kBrake,
                                                         can::Ecu::kDrive, can::Ecu::kSensor,
                                                         can::Ecu::kImu};
inline constexpr std::size_t kEcuCount = kSupervisedEcus.size();

/// The position of `ecu` in kSupervisedEcus. The slave watches no health of its own: asking
/// for can::Ecu::kSlave is a bug (a violated precondition aborts).
[[nodiscard]] constexpr std::size_t SupervisedIndex(can::Ecu ecu) noexcept {
  TELEOP_DEMAND(ecu != can::Ecu::kSlave, "the slave is not a supervised ECU");
  return static_cast<std::size_t>(ecu) - static_cast<std::size_t>(can::Ecu::kSteering);
}

/// One ECU's health as the slave's CAN layer sees it.
struct EcuHealth {
  bool feedback_timeout = false;  ///< one of its frames is overdue beyond its timeout
  std::uint32_t consecutive_e2e_errors = 0;  ///< counter or CRC errors in a row, 0 after a good frame
  /// An actuator (steering, brake, drive) does not follow its setpoint; the actuator loop
  /// that compares setpoint and feedback sets it.
  bool tracking_error = false;
  /// The ECU itself reports a fatal fault (its FaultReport or a heartbeat in state kFault).
  bool reports_fault = false;
};

struct CanHealth {
  std::array<EcuHealth, kEcuCount> ecus{};  ///< indexed by SupervisedIndex()
  bool bus_off = false;

  [[nodiscard]] EcuHealth& of(can::Ecu ecu) noexcept { return ecus[SupervisedIndex(ecu)]; }
  [[nodiscard]] const EcuHealth& of(can::Ecu ecu) const noexcept {
    return ecus[SupervisedIndex(ecu)];
  }
};

/// Everything the supervisor sees in one step (200 Hz).
struct SupervisorInput {
  /// Monotonic time of this step (s). Must not go backwards (that latches a fault).
  double now_s = 0.0;
  /// The driver commands that arrived since the last step, oldest first, from any writer.
  std::span<const DriverCommand> commands;
  /// The emergency-stop topic: some station's stop is engaged. Independent of commands.
  bool remote_emergency_stop = false;
  /// Whether a stop is engaged cannot be known yet (the slave has just started): no safe
  /// first command arms.
  bool arming_inhibited = false;
  /// The local emergency-stop input on the vehicle.
  bool local_emergency_stop = false;
  /// The local reset input on the vehicle (a press, not a level); the commander's reset comes
  /// in its command.
  bool reset_request = false;
  double speed_mps = 0.0;  ///< longitudinal speed, positive forward
  RangeReadings ranges;
  CanHealth can;
};

/// Latched fault bits (SupervisorOutput::latched_faults), fitting the Health message's
/// 32-bit `latched_faults`. Per-ECU faults are the base bit shifted by SupervisedIndex().
namespace fault {
inline constexpr std::uint32_t kEmergencyStopCommand = 1U << 0;  ///< in a driver command
inline constexpr std::uint32_t kEmergencyStopRemote = 1U << 1;   ///< the e-stop topic
inline constexpr std::uint32_t kEmergencyStopLocal = 1U << 2;
inline constexpr std::uint32_t kBusOff = 1U << 3;
inline constexpr std::uint32_t kSpeedInvalid = 1U << 4;
inline constexpr std::uint32_t kClockInvalid = 1U << 5;
inline constexpr std::uint32_t kFeedbackTimeoutBase = 1U << 8;   ///< bits 8..12
inline constexpr std::uint32_t kE2eErrorsBase = 1U << 13;        ///< bits 13..17
inline constexpr std::uint32_t kTrackingErrorBase = 1U << 18;    ///< bits 18..22
inline constexpr std::uint32_t kEcuReportedBase = 1U << 23;      ///< bits 23..27
inline constexpr std::uint32_t kAnyEmergencyStop =
    kEmergencyStopCommand | kEmergencyStopRemote | kEmergencyStopLocal;
[[nodiscard]] constexpr std::uint32_t FeedbackTimeout(can::Ecu ecu) noexcept {
  return kFeedbackTimeoutBase << SupervisedIndex(ecu);
}
[[nodiscard]] constexpr std::uint32_t E2eErrors(can::Ecu ecu) noexcept {
  return kE2eErrorsBase << SupervisedIndex(ecu);
}
[[nodiscard]] constexpr std::uint32_t TrackingError(can::Ecu ecu) noexcept {
  return kTrackingErrorBase << SupervisedIndex(ecu);
}
[[nodiscard]] constexpr std::uint32_t EcuReported(can::Ecu ecu) noexcept {
  return kEcuReportedBase << SupervisedIndex(ecu);
}
}  // namespace fault

/// How the brake is to be applied.
enum class BrakeMode : std::uint8_t {
  kFraction,      ///< `fraction` of full brake (the operator's pedal, the hold, or 1 = maximum)
  kDeceleration,  ///< close the loop on the measured deceleration to `deceleration_mps2`
};

/// The brake demand. With kFraction the brake loop maps `fraction` to a cable position; with
/// kDeceleration it adjusts the cable until the vehicle decelerates at `deceleration_mps2`
/// (> 0), and the supervisor switches to the hold fraction once the vehicle stands still.
struct BrakeDemand {
  BrakeMode mode = BrakeMode::kFraction;
  double fraction = 0.0;           ///< [0, 1], with kFraction
  double deceleration_mps2 = 0.0;  ///< > 0, with kDeceleration
};

/// What the actuators are to do this step.
struct ActuatorDemand {
  double throttle_fraction = 0.0;  ///< [0, 1]; non-zero only while driving
  BrakeDemand brake;
  /// Road-wheel angle (rad). On any stop it is held at the last applied command's angle.
  double steering_angle_rad = 0.0;
  /// False until the first command is applied: the steering loop then holds where it is.
  bool steering_active = false;
  /// The last applied command's gear; park until then.
  messages::Gear gear = messages::Gear::kPark;
};

/// Why commands were rejected, counted since construction.
enum class Rejection : std::size_t {
  kNotFinite,     ///< a NaN or infinite field
  kOutOfRange,    ///< throttle or brake outside [0, 1], steering beyond its limit, bad gear
  kReplayed,      ///< the same sequence number as the commander's last accepted command
  kOutOfOrder,    ///< a sequence number below the commander's last accepted one
  kTooOld,        ///< older than `max_command_age_s`
  kFromTheFuture, ///< newer than now by more than `max_command_lead_s`
  kNotCommander,  ///< from a writer other than the commander
  kNotArmed,      ///< valid, but no one commands and it is not a safe first command
};
inline constexpr std::size_t kRejectionCount = 8;
[[nodiscard]] const char* ToString(Rejection reason) noexcept;

/// Commands rejected from one writer that is not the commander.
struct ForeignWriter {
  WriterId writer{};
  std::uint64_t rejected = 0;
};
/// How many foreign writers are told apart; the commands of any more are counted together.
inline constexpr std::size_t kMaxForeignWriters = 8;

struct SupervisorOutput {
  messages::SupervisorMode mode = messages::SupervisorMode::kStandby;
  messages::StopCause stop_cause = messages::StopCause::kNone;
  std::uint32_t latched_faults = 0;
  ActuatorDemand demand;
  /// The newest command of this step that was accepted, and why the last rejected one was.
  std::optional<DriverCommand> accepted_command;
  std::optional<Rejection> command_rejection;
  /// The writer the vehicle obeys, if any.
  std::optional<WriterId> commander;
  /// Writers whose commands were rejected as kNotCommander, in the order they were first seen.
  std::array<ForeignWriter, kMaxForeignWriters> foreign_writers{};
  std::size_t foreign_writer_count = 0;
  /// kNotCommander rejections of writers beyond kMaxForeignWriters.
  std::uint64_t foreign_rejected_other = 0;
  bool link_ok = false;            ///< a valid command within `link_loss_timeout_s`
  bool obstacle_in_path = false;   ///< a facing range is within the stopping distance
  std::uint64_t refused_arm_count = 0;    ///< enable requests that were not safe first commands
  std::uint64_t refused_reset_count = 0;  ///< reset requests while a cause remained or moving
  std::array<std::uint64_t, kRejectionCount> rejected_counts{};  ///< by Rejection

  [[nodiscard]] std::uint64_t Rejected(Rejection reason) const noexcept {
    return rejected_counts[static_cast<std::size_t>(reason)];
  }
  [[nodiscard]] std::uint64_t RejectedTotal() const noexcept {
    std::uint64_t total = 0;
    for (const std::uint64_t count : rejected_counts) total += count;
    return total;
  }
};

/// Configuration (part of the slave's YAML), SI units. Defaults are the shipped slave.yaml's.
/// Every field has a hard bound that configuration cannot loosen, in config_bounds.hpp
/// (bounds::SupervisorSettings() and the rules of bounds::FindSupervisorSettingError()).
struct SafetySupervisorConfig {
  double link_loss_timeout_s = 0.100;
  /// A step later than this after the previous one is a stalled loop: the vehicle went
  /// unsupervised that long (the process was stopped, starved or hung). Longer than a
  /// scheduling hiccup of a loaded computer, short enough that the vehicle does not drive on
  /// blind; the slave's configuration multiplies it by `can.timeout_scale` (1 on a vehicle).
  double loop_stall_timeout_s = 0.250;
  double controlled_stop_deceleration_mps2 = 2.5;
  /// Deceleration that maximum braking is assumed to reach at least (for the stopping
  /// distance); an assumption for the thesis vehicle (350 kg, cable-pulled drum brakes).
  double max_brake_deceleration_mps2 = 3.0;
  double obstacle_margin_m = 0.5;
  /// From a range reading to the brake biting: sensor, CAN, this loop, the cable actuator.
  double obstacle_reaction_time_s = 0.2;
  /// A blocked path counts as clear only at this much beyond the stopping distance.
  double obstacle_clear_hysteresis_m = 0.1;
  double max_command_age_s = 0.100;
  /// How far a command's source time may lie ahead of now (clock offset tolerance).
  double max_command_lead_s = 0.020;
  std::uint32_t max_consecutive_e2e_errors = 3;
  /// A safe first command has throttle at most this and brake at least that.
  double arm_max_throttle_fraction = 0.02;
  double arm_min_brake_fraction = 0.2;
  /// Brake fraction that holds the vehicle at standstill (booted, after a stop).
  double hold_brake_fraction = 0.6;
  /// Below this speed magnitude the vehicle counts as standing still.
  double standstill_speed_mps = 0.05;
  /// Largest steering command accepted (the thesis vehicle's ~30.7 deg road-wheel angle); at
  /// most what the CAN protocol's SteeringCommand carries.
  double max_steering_angle_rad = 0.536;
};

/// An empty string when `config` is usable (every field within its bound of config_bounds.hpp
/// and their rules kept), otherwise one sentence that starts with the first bad field's name.
/// Not real-time safe.
[[nodiscard]] std::string SafetySupervisorConfigError(const SafetySupervisorConfig& config);

/// The supervisor. Holds its state; Step() is the only thing a control loop calls.
class SafetySupervisor {
 public:
  /// `config` must have passed SafetySupervisorConfigError() (a violated precondition aborts).
  explicit SafetySupervisor(const SafetySupervisorConfig& config);

  /// One step: validate the command, update latches and mode, return the demands.
  /// Real-time safe.
  [[nodiscard]] SupervisorOutput Step(const SupervisorInput& input) noexcept;

  [[nodiscard]] const SafetySupervisorConfig& config() const noexcept { return config_; }

 private:
  [[nodiscard]] std::optional<Rejection> Validate(const DriverCommand& command, double now_s,
                                                  bool from_commander) const noexcept;
  [[nodiscard]] bool CommanderLost(double now_s) const noexcept;
  void CountForeign(const WriterId& writer) noexcept;
  [[nodiscard]] bool IsSafeFirstCommand(const DriverCommand& command) const noexcept;
  [[nodiscard]] bool ObstacleInPath(const SupervisorInput& input, messages::Gear gear,
                                    double clearance_m) const noexcept;
  [[nodiscard]] std::uint32_t ActiveFaults(const SupervisorInput& input) const noexcept;
  [[nodiscard]] ActuatorDemand Demand(double speed_mps, bool obstacle_in_path) const noexcept;

  SafetySupervisorConfig config_;
  messages::SupervisorMode mode_ = messages::SupervisorMode::kStandby;
  messages::StopCause stop_cause_ = messages::StopCause::kNone;
  std::uint32_t latched_faults_ = 0;
  std::optional<WriterId> commander_;
  std::optional<std::uint64_t> last_sequence_;  ///< the commander's
  std::optional<double> last_valid_command_time_s_;
  std::optional<double> last_now_s_;
  std::optional<double> last_step_s_;
  /// The last accepted command and the last one applied while driving.
  std::optional<DriverCommand> latest_;
  std::optional<DriverCommand> applied_;
  bool estop_in_valid_command_ = false;
  std::uint64_t refused_arm_count_ = 0;
  std::uint64_t refused_reset_count_ = 0;
  std::array<std::uint64_t, kRejectionCount> rejected_counts_{};
  std::array<ForeignWriter, kMaxForeignWriters> foreign_writers_{};
  std::size_t foreign_writer_count_ = 0;
  std::uint64_t foreign_rejected_other_ = 0;
};

}  // namespace teleop::slave

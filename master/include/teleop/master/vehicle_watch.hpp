#pragma once
// What the master sees the vehicle do, and how `teleop-master drive` ends because of it: every
// change of the slave supervisor's mode and stop cause (from VehicleState), the list of the
// vehicle's stops with who caused them, the gaps in its vehicle-state stream, and the drive's
// exit status. Pure: states and times in, records and decisions out.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "teleop/messages/vehicle_state.hpp"

namespace teleop::master {

/// Who a vehicle stop is owed to, for the exit status.
enum class StopOwner : std::uint8_t {
  kOperator,     ///< "operator": the dead-man released, or the master's own emergency stop
  kProtective,   ///< "protective": an obstacle, the vehicle protecting itself as designed
  kUncommanded,  ///< "uncommanded": link loss, a stalled loop, a fault, another's e-stop
};
[[nodiscard]] const char* ToString(StopOwner owner) noexcept;

/// The owner of a stop for `cause`, given whether the master's operator had the emergency stop
/// engaged when (or just before) the vehicle reported it.
[[nodiscard]] StopOwner OwnerOf(messages::StopCause cause, bool operator_estop) noexcept;

/// One entry of the vehicle into a stop (or a new cause while stopped).
struct VehicleStop {
  double t_s = 0.0;  ///< since the drive started (s)
  messages::SupervisorMode mode = messages::SupervisorMode::kStandby;
  messages::StopCause cause = messages::StopCause::kNone;
  double speed_mps = 0.0;
  std::uint32_t latched_faults = 0;
  StopOwner owner = StopOwner::kUncommanded;
  /// Seen after the master ended its operator's stream (the end of the drive): listed, but
  /// it says nothing about the drive (the slave rightly stops for the silence).
  bool after_operator = false;
};

/// A change of mode or stop cause, to be logged.
struct VehicleModeChange {
  double t_s = 0.0;
  std::optional<messages::SupervisorMode> from_mode;  ///< none for the first state
  messages::SupervisorMode mode = messages::SupervisorMode::kStandby;
  messages::StopCause cause = messages::StopCause::kNone;
  double speed_mps = 0.0;
  std::uint32_t latched_faults = 0;
  std::optional<VehicleStop> stop;  ///< set when the change is an entry into a stop
};

/// A stretch without a fresh vehicle state longer than the vehicle-state timeout.
struct VehicleStateGap {
  double t_s = 0.0;         ///< when the last fresh state was (s since the drive started)
  double duration_s = 0.0;  ///< how long none was fresh (so far, while open)
  bool open = true;         ///< the state has not come back (yet)
};

/// The modes in which the vehicle is stopping or stopped.
[[nodiscard]] bool IsStopMode(messages::SupervisorMode mode) noexcept;

/// The vehicle's mode changes and stops, as its states arrive (one thread at a time).
class VehicleStopLog {
 public:
  /// One vehicle state at `t_s`. `operator_estop`: the master's stop engaged then or just
  /// before; `after_operator`: the operator's stream has ended. Returns the change when the
  /// mode or the stop cause differ from the previous state's (or for the first state).
  std::optional<VehicleModeChange> Observe(const messages::VehicleState& state, double t_s,
                                           bool operator_estop, bool after_operator);
  [[nodiscard]] const std::vector<VehicleStop>& stops() const noexcept { return stops_; }
  /// The first stop the operator did not command (nor the vehicle's own protection) while the
  /// operator drove, if any.
  [[nodiscard]] std::optional<VehicleStop> FirstUncommanded() const;
  [[nodiscard]] std::uint64_t changes() const noexcept { return changes_; }
  [[nodiscard]] std::optional<messages::SupervisorMode> mode() const noexcept { return mode_; }

 private:
  std::optional<messages::SupervisorMode> mode_;
  messages::StopCause cause_ = messages::StopCause::kNone;
  std::vector<VehicleStop> stops_;
  std::uint64_t changes_ = 0;
};

/// Watches the age of the newest fresh vehicle state, tick by tick: a gap opens when it
/// exceeds the vehicle-state timeout (and a vehicle state was seen before), closes when a fresh
/// one is back.
class VehicleStateGapWatch {
 public:
  explicit VehicleStateGapWatch(double timeout_s) noexcept : timeout_s_{timeout_s} {}
  /// At `t_s` the newest fresh state is `stale_s` old (`seen`: any state so far). Returns the
  /// gap when one opens or closes at this tick.
  std::optional<VehicleStateGap> Tick(double t_s, bool seen, double stale_s);
  [[nodiscard]] const std::vector<VehicleStateGap>& gaps() const noexcept { return gaps_; }

 private:
  double timeout_s_;
  std::vector<VehicleStateGap> gaps_;
};

/// The facts `teleop-master drive`'s exit status is decided from.
struct DriveOutcome {
  /// At rest at the end without a platform fault (with --engage: homed, engaged and parked),
  /// and the run folder was written.
  bool platform_ok = true;
  bool vehicle_lost = false;
  /// An operator (--driver-scenario or --operator-input) drove: without one the master only
  /// follows the vehicle, commands nothing, and its stops are no concern of the exit status.
  bool had_operator = false;
  std::uint64_t vehicle_states = 0;
  std::optional<VehicleStop> first_uncommanded;
};

/// `teleop-master drive`'s exit statuses (2 is bad setup, from main(); 100 and up CLI11's).
inline constexpr int kDriveExitOk = 0;
inline constexpr int kDriveExitFailed = 1;
inline constexpr int kDriveExitVehicleLost = 3;
inline constexpr int kDriveExitVehicleStopped = 4;
inline constexpr int kDriveExitNoVehicle = 5;

struct DriveVerdict {
  int status = kDriveExitOk;
  std::string reason;  ///< the last line says it
};

/// The decision table, first match wins: 1 the platform did not home, engage and park without
/// a fault (or the plots failed); 3 the vehicle was lost; 5 an operator drove but no vehicle
/// state ever arrived; 4 the vehicle stopped for something the operator did not command (link
/// loss, a stalled loop, a fault, an emergency stop the master did not engage); else 0.
[[nodiscard]] DriveVerdict DecideDriveExit(const DriveOutcome& outcome);

}  // namespace teleop::master

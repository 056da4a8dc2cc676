#pragma once
// teleop-master drive's DDS side (app wiring: the loop never sees DDS), beside the slave's
// (slave/src/dds_link.hpp): the participant from the drive's options, the vehicle state in
// (the reader's callback hands each valid sample to the loop's LatestValue and watches the
// vehicle's mode and stops), platform state and health out from the supervisor's thread.
// The operator's driver controls and the emergency stop have their own writers
// (operator_publisher.hpp, estop_publisher.hpp).

#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <vector>

#include "teleop/master/drive_command.hpp"
#include "teleop/master/drive_loop.hpp"
#include "teleop/master/operator_publisher.hpp"
#include "teleop/core/latest_value.hpp"
#include "teleop/core/periodic_loop.hpp"
#include "teleop/dds/health_publisher.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/messages/platform_state.hpp"
#include "teleop/messages/vehicle_state.hpp"
#include "teleop/master/vehicle_watch.hpp"

namespace teleop::master {

/// The master's participant: the drive's DDS options (profile, domain, LAN addresses,
/// security, partition), its threads at the feeder priority below the loop's. Throws
/// dds::SetupError for a profiles file that does not exist.
[[nodiscard]] dds::ParticipantOptions MasterParticipantOptions(const DriveOptions& options);

/// The vehicle's state, key `vehicle_id`: each valid sample, stamped with its arrival, into
/// `vehicle_in` (the loop's), and every change of the vehicle's mode and stop cause recorded
/// for the supervisor to log (never logged on a DDS thread).
class VehicleStateLink {
 public:
  /// `operator_stop` tells whether a vehicle's emergency stop is the operator's;
  /// `operator_ended` is set once the drive ended its operator's stream (the slave then
  /// rightly stops for the silence); `drive_start` is the time origin of the stops' times.
  VehicleStateLink(dds::Participant& participant, std::uint32_t vehicle_id,
                   LatestValue<VehicleSample>& vehicle_in, const SharedOperatorStop& operator_stop,
                   const std::atomic<bool>& operator_ended,
                   std::chrono::steady_clock::time_point drive_start);

  /// The changes of mode and stop cause since the last call, oldest first.
  [[nodiscard]] std::deque<VehicleModeChange> TakeChanges();
  /// Every valid state the reader delivered (the loop takes only the newest of those that
  /// arrive within one of its cycles).
  [[nodiscard]] std::uint64_t received() const;
  /// The vehicle's stops and changes so far (VehicleStopLog's).
  struct Stops {
    std::vector<VehicleStop> stops;
    std::uint64_t changes = 0;
    std::optional<messages::SupervisorMode> mode;
    std::optional<VehicleStop> first_uncommanded;
  };
  [[nodiscard]] Stops StopsSoFar() const;

 private:
  LatestValue<VehicleSample>& vehicle_in_;
  const SharedOperatorStop& operator_stop_;
  const std::atomic<bool>& operator_ended_;
  std::chrono::steady_clock::time_point drive_start_;
  // Fast DDS may call the reader back from more than one thread (UDP and shared memory);
  // LatestValue wants one writer, so they take turns here. The loop never takes this lock.
  mutable std::mutex mutex_;
  std::uint64_t received_ = 0;                  // guarded by mutex_
  VehicleStopLog stop_log_;                     // guarded by mutex_
  std::deque<VehicleModeChange> pending_;       // guarded by mutex_
  dds::Reader<messages::VehicleState> reader_;  // last: its callback uses the members above
};

/// Platform state (key `platform_id`) and the master's health heartbeat (on change, and every
/// 0.5 s by its own thread), from the loop's snapshots.
class PlatformStateLink {
 public:
  PlatformStateLink(dds::Participant& participant, std::uint32_t platform_id, double period_s);

  /// Publishes the snapshot's platform state and updates the health: its mode and faults, and
  /// `operator_input_lost` among the active faults. Returns whether the state was written.
  bool Publish(const LoopSnapshot& snapshot, const LoopStatistics& statistics,
               bool operator_input_lost);

 private:
  std::uint32_t platform_id_;
  double period_s_;
  dds::Writer<messages::PlatformState> writer_;
  dds::HealthPublisher health_;
};

}  // namespace teleop::master

#pragma once
// teleop-slave's DDS side (app wiring: the control code never sees DDS): driver controls in
// through the DriverControlsSource seam, vehicle state, ranges and health out from a publisher
// thread. The loop thread only calls TakeLatest (lock-free) and hands its results over through
// a LatestValue; it never touches Fast DDS.

#include <atomic>
#include <cstdint>
#include <optional>
#include <thread>

#include "teleop/core/latest_value.hpp"
#include "teleop/dds/health_publisher.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/messages/ranges.hpp"
#include "teleop/messages/vehicle_state.hpp"
#include "teleop/slave/driver_controls_source.hpp"
#include "teleop/slave/safety_supervisor.hpp"

namespace teleop::slave {

/// Driver controls from the master over DDS, for one vehicle id.
class DdsDriverControlsSource final : public DriverControlsSource {
 public:
  DdsDriverControlsSource(dds::Participant& participant, std::uint32_t vehicle_id);
  /// The newest valid sample since the last call; its UTC source and reception stamps are
  /// moved into the loop's monotonic time base by the offset between the two clocks now.
  /// Real-time safe (lock-free queue).
  [[nodiscard]] std::optional<ReceivedDriverControls> TakeLatest(double now_s) noexcept override;

 private:
  dds::Reader<messages::DriverControls> reader_;
};

/// What the loop hands to the publisher thread each cycle.
struct SlaveOutputs {
  messages::VehicleState vehicle_state;
  messages::Ranges ranges;
  SupervisorMode mode = SupervisorMode::kStandby;
  std::uint32_t latched_faults = 0;
};

/// Publishes vehicle state at 100 Hz and ranges at 20 Hz from the newest outputs, and health.
class SlavePublisher {
 public:
  SlavePublisher(dds::Participant& participant, std::uint32_t vehicle_id,
                 LatestValue<SlaveOutputs>& outputs);
  ~SlavePublisher();
  SlavePublisher(const SlavePublisher&) = delete;
  SlavePublisher& operator=(const SlavePublisher&) = delete;

 private:
  void Run();

  std::uint32_t vehicle_id_;
  LatestValue<SlaveOutputs>& outputs_;
  dds::Writer<messages::VehicleState> vehicle_state_writer_;
  dds::Writer<messages::Ranges> ranges_writer_;
  dds::HealthPublisher health_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace teleop::slave

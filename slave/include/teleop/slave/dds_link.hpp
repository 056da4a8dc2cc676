#pragma once
// teleop-slave's DDS side (app wiring: the control code never sees DDS): driver controls from
// every writer and the emergency-stop topic in through the DriverControlsSource seam (the
// supervisor decides whom to obey), vehicle state, ranges and health out from a publisher
// thread. The loop thread only calls Take (lock-free queues) and hands its results over
// through a queue and a LatestValue; it never touches Fast DDS. Both directions are event
// driven: an arriving sample posts the loop's Wakeup, and each new IMU frame wakes the
// publisher, which publishes its vehicle state at once.

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>

#include "teleop/slave/run_summary.hpp"
#include "teleop/core/latest_value.hpp"
#include "teleop/core/spsc_queue.hpp"
#include "teleop/core/wakeup.hpp"
#include "teleop/dds/health_publisher.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/messages/ranges.hpp"
#include "teleop/messages/vehicle_state.hpp"
#include "teleop/slave/driver_controls_source.hpp"
#include "teleop/slave/safety_supervisor.hpp"
#include "teleop/slave/slave_controller.hpp"

namespace teleop::slave {

/// Driver controls and emergency stops over DDS, for one vehicle id.
class DdsDriverControlsSource final : public DriverControlsSource {
 public:
  /// `max_command_age_s`: samples later than that (judged per writer by this host's clock)
  /// are stale; the supervisor judges them again at the step that takes them.
  /// `arming_grace_s`: for this long after the first Take nothing arms, so that the stations'
  /// last word (transient local, delivered once discovery has matched them) arrives first.
  /// `arrival`, if given, is posted on Fast DDS's thread after each sample is queued (driver
  /// controls and emergency stops): the loop takes it at once; it must outlive this.
  DdsDriverControlsSource(dds::Participant& participant, std::uint32_t vehicle_id,
                          double max_command_age_s, double arming_grace_s,
                          Wakeup* arrival = nullptr);
  /// Every sample that decoded since the last call (valid or not: the supervisor judges them
  /// and honours an emergency-stop flag in any of them), with times moved into the loop's
  /// monotonic time base, and whether any station's emergency stop is engaged. Real-time safe.
  void Take(double now_s, DriverInputs& inputs) noexcept override;

  /// Samples the reader dropped before the loop saw them. Takes a short lock: call it from a
  /// supervisory thread.
  [[nodiscard]] EdgeDrops Drops() const noexcept;

 private:
  /// The last word of each station on the emergency-stop topic. A station whose writer is
  /// gone keeps its last word: a stop engaged by a station that then crashed stays engaged
  /// until that station (restarted under the same name) releases it.
  struct Station {
    messages::BoundedString<32> name;
    bool engaged = false;
  };
  static constexpr std::size_t kMaxStations = 16;
  void UpdateStations() noexcept;

  dds::Reader<messages::DriverControls> reader_;
  dds::Reader<messages::EmergencyStop> stop_reader_;
  std::array<Station, kMaxStations> stations_{};
  std::size_t station_count_ = 0;
  double arming_grace_s_;
  std::optional<double> first_take_s_;
  /// A stop engaged by a station beyond kMaxStations: nothing can tell its release apart, so
  /// it holds (safe) until the slave restarts.
  bool untracked_station_engaged_ = false;
};

/// What the loop hands to the publisher thread.
struct SlaveOutputs {
  messages::VehicleState vehicle_state;
  messages::Ranges ranges;
  messages::SupervisorMode mode = messages::SupervisorMode::kStandby;
  std::uint32_t latched_faults = 0;
  std::uint64_t rejected_commands = 0;  ///< by the supervisor
  std::uint32_t foreign_writers = 0;
};

/// The outputs of a slave step for the publisher.
[[nodiscard]] SlaveOutputs OutputsOf(const SlaveStepResult& result) noexcept;

/// Publishes one vehicle state per new IMU frame as soon as the loop hands it over, ranges at
/// 20 Hz from the newest outputs, and health. Without IMU frames (an IMU fault) the newest
/// vehicle state still goes out at 20 Hz, so that the master sees the mode and the stops.
class SlavePublisher {
 public:
  /// `source`, if given, adds the samples its reader dropped to the health's rejections.
  /// `priority`: SCHED_FIFO priority of the publisher thread (0: normal scheduling).
  SlavePublisher(dds::Participant& participant, std::uint32_t vehicle_id,
                 const DdsDriverControlsSource* source, int priority);
  ~SlavePublisher();
  SlavePublisher(const SlavePublisher&) = delete;
  SlavePublisher& operator=(const SlavePublisher&) = delete;

  /// From the loop thread after each step: `result`'s vehicle state is queued for publishing
  /// when it carries a new IMU frame (and the publisher woken), the rest kept as the newest.
  /// Real-time safe (no allocation, no lock, no DDS).
  void Offer(const SlaveStepResult& result) noexcept;
  /// Vehicle states the queue had no room for (the publisher thread starved).
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(); }
  /// What went wrong setting up the thread ("" when nothing), for the caller to log.
  [[nodiscard]] const std::string& warning() const noexcept { return warning_; }

 private:
  void Run();

  std::uint32_t vehicle_id_;
  const DdsDriverControlsSource* source_;
  dds::Writer<messages::VehicleState> vehicle_state_writer_;
  dds::Writer<messages::Ranges> ranges_writer_;
  dds::HealthPublisher health_;
  LatestValue<SlaveOutputs> newest_;
  SpscQueue<messages::VehicleState> states_{32};
  Wakeup wakeup_;
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<bool> stop_{false};
  std::string warning_;
  std::thread thread_;
};

}  // namespace teleop::slave

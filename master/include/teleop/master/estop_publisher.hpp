#pragma once
// One station's word on the emergency-stop topic (teleop/emergency_stop, reliable and
// transient local, one instance per (vehicle id, station)): written at once on every change
// and every 0.5 s in between (the contract's "on change and at least 2 Hz"), by its own thread,
// so that neither a 1 kHz loop nor an operator's 100 Hz stream waits for a reliable write.
// Used by `teleop-master drive` (station "master") and by teleop-estop.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "teleop/dds/participant.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/messages/driver_controls.hpp"

namespace teleop::master {

/// The period of the repeated writes between changes.
inline constexpr std::chrono::milliseconds kEstopRepeatPeriod{500};

class EstopPublisher {
 public:
  /// Starts publishing `engaged` for `station` of `vehicle_id` at once. Throws dds::SetupError
  /// when the writer cannot be made. The participant must outlive this.
  EstopPublisher(dds::Participant& participant, std::uint32_t vehicle_id, std::string station,
                 bool engaged, std::string reason);
  ~EstopPublisher();
  EstopPublisher(const EstopPublisher&) = delete;
  EstopPublisher& operator=(const EstopPublisher&) = delete;

  /// The station's word from now on; a change is written at once. Thread-safe, never blocks
  /// on DDS.
  void Set(bool engaged, std::string reason);
  [[nodiscard]] bool engaged() const;
  [[nodiscard]] std::uint64_t written() const;
  [[nodiscard]] int MatchedReaders() const noexcept { return writer_.MatchedReaders(); }

 private:
  void Run();

  dds::Writer<messages::EmergencyStop> writer_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  messages::EmergencyStop message_;  // guarded by mutex_
  bool dirty_ = true;                // guarded by mutex_
  bool stop_ = false;                // guarded by mutex_
  std::uint64_t written_ = 0;        // guarded by mutex_
  std::thread thread_;
};

}  // namespace teleop::master

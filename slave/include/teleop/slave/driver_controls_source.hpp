#pragma once
/// @file
/// The seam through which the slave's loop gets the operator's driver controls. The DDS
/// reader will implement it; until then a scripted driver (slave/sim) and tests do.

#include <optional>

#include "teleop/messages/driver_controls.hpp"

namespace teleop::slave {

/// One driver-controls sample as the loop sees it. Times are in the loop's monotonic time
/// base (s): the adapter converts the sample's UTC source stamp (see SupervisorInput).
struct ReceivedDriverControls {
  messages::DriverControls controls;
  double source_time_s = 0.0;   ///< when the master made it
  double receive_time_s = 0.0;  ///< when it reached this process
};

/// Where driver controls come from.
class DriverControlsSource {
 public:
  virtual ~DriverControlsSource() = default;
  /// The newest sample that arrived since the last call, or nothing. `now_s` is the loop's
  /// time (a simulated source makes its samples from it; a network source ignores it).
  /// Real-time safe: no allocation, no blocking (a network source only try-locks).
  [[nodiscard]] virtual std::optional<ReceivedDriverControls> TakeLatest(double now_s) noexcept = 0;

 protected:
  DriverControlsSource() = default;
  DriverControlsSource(const DriverControlsSource&) = default;
  DriverControlsSource& operator=(const DriverControlsSource&) = default;
};

/// A source that hands out what a test put in: each Put() is taken once.
class ManualDriverControlsSource final : public DriverControlsSource {
 public:
  void Put(const ReceivedDriverControls& sample) noexcept { pending_ = sample; }
  [[nodiscard]] std::optional<ReceivedDriverControls> TakeLatest(double /*now_s*/) noexcept override {
    std::optional<ReceivedDriverControls> out = pending_;
    pending_.reset();
    return out;
  }

 private:
  std::optional<ReceivedDriverControls> pending_;
};

}  // namespace teleop::slave

#pragma once
/// @file
/// The six leg drives of the platform as the controller sees them: servo drives in velocity
/// mode on ball screws, each with a motor encoder and limit switches at both ends of the
/// stroke. One simulated implementation (SimulatedPlatform) and, later, one on CAN; the
/// controller cannot tell them apart (ros2_control's read() / write()).

#include <array>
#include <cstdint>

#include "teleop/kinematics/hexapod.hpp"

namespace teleop::master::hw {

/// What one drive reports each cycle. Plain values: no simulation type leaks through.
struct LegDriveFeedback {
  /// Leg travel counted by the motor encoder since the drive powered up (m), in whole
  /// encoder counts (1 um for the thesis platform). Homing relates it to the leg length.
  double encoder_travel_m = 0.0;
  /// Leg rate from the encoder (m/s).
  double encoder_velocity_mps = 0.0;
  /// The power stage is on and following commands.
  bool enabled = false;
  /// The drive has tripped (over-current, following error, internal fault); it stays off
  /// until Enable() is called again.
  bool fault = false;
  /// Limit switches at the short and long ends of the stroke.
  bool at_min_switch = false;
  bool at_max_switch = false;
};

/// What the controller asks of one drive each cycle.
struct LegDriveCommand {
  /// Leg rate setpoint of the drive's velocity loop (m/s).
  double velocity_mps = 0.0;
  /// Force feed-forward along the leg (N, positive pushing the leg longer), added by the
  /// drive as torque feed-forward; 0 when unused.
  double force_feedforward_n = 0.0;
};

using LegDriveFeedbacks = std::array<LegDriveFeedback, kLegCount>;
using LegDriveCommands = std::array<LegDriveCommand, kLegCount>;

/// The six drives. Real-time safe: every call is non-blocking, allocation-free and noexcept.
class LegDrives {
 public:
  virtual ~LegDrives() = default;
  /// Switches all six power stages on (and clears a tripped drive) or off. A disabled drive
  /// holds its leg by its brake.
  virtual void Enable(bool on) noexcept = 0;
  /// The latest feedback of every drive.
  virtual void Read(LegDriveFeedbacks& out) noexcept = 0;
  /// Sends one command to every drive (ignored by disabled drives).
  virtual void Write(const LegDriveCommands& commands) noexcept = 0;
  /// Stops every drive on its own quick-stop ramp and holds it there until Enable(true):
  /// for faults after which the controller cannot move the legs any more. Drives without a
  /// ramp of their own (the simulation) switch off and hold by their brakes.
  virtual void QuickStop() noexcept { Enable(false); }

 protected:
  LegDrives() = default;
  LegDrives(const LegDrives&) = default;
  LegDrives& operator=(const LegDrives&) = default;
};

}  // namespace teleop::master::hw

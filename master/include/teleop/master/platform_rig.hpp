#pragma once
/// @file
/// The platform's hardware as hardware.yaml chooses it, built once for `teleop-master run`
/// and `teleop-master drive`: the leg drives (the simulated platform, or six CiA 402 drives
/// on SocketCAN) and the potentiometers (the simulation's, a CANopen ADC module, or Linux
/// IIO ADCs). The controller takes its two interfaces; whoever owns the rig ends every cycle
/// with FinishCycle(), which steps the simulated plant by one period or sends the CANopen
/// RPDOs and SYNC, so that neither the controller nor the loop owns a simulation.

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "teleop/kinematics/hexapod.hpp"
#include "teleop/master/hw/leg_drives.hpp"
#include "teleop/master/hw/potentiometers.hpp"
#include "teleop/master/hw/simulated_platform.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_hardware.hpp"

namespace teleop::master {

/// The platform configuration for the loop on `hardware`: on the CANopen drives the loop's
/// period is the SYNC period (the PID, the motion limits and the feed-forward's derivative
/// all use it). Not real-time.
[[nodiscard]] PlatformConfig ConfigForHardware(const PlatformConfig& config,
                                               const PlatformHardwareConfig& hardware);

class PlatformRig {
 public:
  /// Opens the hardware: the simulated platform resting at `rest_pose` (potentiometers ideal
  /// with `ideal_sensors`), the CAN interfaces, the IIO channels. `config` is the one
  /// ConfigForHardware() gave. Throws can::CanSetupError, hw::CanopenSetupError (a bus plan
  /// over its limit), hw::IioSetupError (a missing device or channel, naming its path) or
  /// SetupError (an unreachable rest pose, the CANopen ADC without CANopen drives).
  PlatformRig(const PlatformConfig& config, const PlatformHardwareConfig& hardware,
              const kinematics::PoseVector& rest_pose, bool ideal_sensors);
  ~PlatformRig();
  PlatformRig(const PlatformRig&) = delete;
  PlatformRig& operator=(const PlatformRig&) = delete;

  /// Brings the CANopen drives to operational, then runs cycles until every potentiometer
  /// reads valid (within 2 s). Nothing to do on the simulation. Blocks; throws
  /// hw::CanopenSetupError naming the drive, its node and the object, or naming the
  /// potentiometers that never read valid.
  void Start(std::ostream& log);

  [[nodiscard]] hw::LegDrives& drives() noexcept { return *drives_; }
  [[nodiscard]] hw::Potentiometers& potentiometers() noexcept { return *potentiometers_; }
  /// Ends a controller cycle: steps the simulated plant by one period and sends the CANopen
  /// drives' RPDOs and SYNC. Real-time safe.
  void FinishCycle() noexcept;

  /// The simulated plant, or nullptr on real drives: its truth and its fault injection.
  [[nodiscard]] hw::SimulatedPlatform* simulation() noexcept { return plant_.get(); }
  [[nodiscard]] const hw::SimulatedPlatform* simulation() const noexcept { return plant_.get(); }
  /// The CANopen drives, or nullptr on the simulation.
  [[nodiscard]] hw::CanopenLegDrives* canopen() noexcept { return canopen_.get(); }
  /// The loop period (s): the controller's on the simulation, the SYNC period on CANopen.
  [[nodiscard]] double period_s() const noexcept { return period_s_; }
  /// Cycles the drives may take to report enabled after Enable(true).
  [[nodiscard]] int enable_grace_cycles() const noexcept;
  /// What the real hardware says is wrong, one line per faulty drive or channel. Allocates.
  [[nodiscard]] std::vector<std::string> Faults() const;

 private:
  struct Can;
  double period_s_;
  PotentiometersKind potentiometers_kind_;
  std::unique_ptr<hw::SimulatedPlatform> plant_;
  std::unique_ptr<Can> can_;
  std::unique_ptr<hw::CanopenLegDrives> canopen_;
  std::unique_ptr<hw::Potentiometers> external_potentiometers_;
  hw::IioPotentiometers* iio_ = nullptr;  // external_potentiometers_ when they are IIO
  hw::LegDrives* drives_ = nullptr;
  hw::Potentiometers* potentiometers_ = nullptr;
  std::string potentiometers_name_;
};

}  // namespace teleop::master

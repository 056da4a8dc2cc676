#pragma once
/// @file
/// The six leg drives as CiA 402 servo drives on CANopen, on one or two CAN buses, behind the
/// same LegDrives interface as the simulation.
///
/// Each drive runs in cyclic synchronous velocity mode (9). Per SYNC period the master sends,
/// for every drive, RPDO1 (controlword 0x6040, target velocity 0x60FF, torque offset 0x60B2),
/// then a SYNC on every bus; each drive answers the SYNC with TPDO1 (statusword 0x6041,
/// position actual 0x6064) and TPDO2 (velocity actual 0x606C, digital inputs 0x60FD), which
/// the next Read() takes. Heartbeats are consumed (a silent drive is a fault after the
/// consumer time), EMCY frames are kept per drive, and the CiA 402 power state machine is run
/// per drive by canopen::Cia402Master.
///
/// Start-up (StepStartup, or Start for main()): the bus plan is checked (in the constructor),
/// NMT reset communication to each drive and its boot-up awaited, then each drive is
/// configured by SDO (device type checked for CiA 402, mode 9 written and read back through
/// 0x6061, the PDOs mapped by CiA 301's procedure with transmission type 1 and the unused ones
/// switched off, SYNC COB-ID 0x1005 and period 0x1006, heartbeat producer time 0x1017), then
/// NMT start and the operational heartbeat awaited. Any failure is a CanopenSetupError
/// naming the drive, its node and the object.
///
/// Units: the drives count encoder increments; position is increments and velocity
/// increments per second (their default velocity unit), converted with
/// `encoder_resolution_m`. The torque offset is in thousandths of the rated torque, which the
/// ball screw turns into `rated_thrust_n`.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "teleop/can/can_port.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/canopen/cia402.hpp"
#include "teleop/canopen/emcy.hpp"
#include "teleop/canopen/frame_sink.hpp"
#include "teleop/canopen/nmt.hpp"
#include "teleop/canopen/pdo.hpp"
#include "teleop/canopen/sdo.hpp"
#include "teleop/master/hw/leg_drives.hpp"

namespace teleop::master::hw {

/// A bad CANopen setup: a bus plan above its load limit, a drive that does not boot, an SDO
/// abort while configuring. The message names the drive, its node id and the object.
class CanopenSetupError : public SetupError {
 public:
  using SetupError::SetupError;
};

struct CanopenLegDriveConfig {
  canopen::NodeId node_id = 1;
  /// Index of the bus (the CanPort given to the constructor) the drive is on.
  std::size_t bus = 0;
};

/// Frames of other nodes every SYNC period on one bus (an ADC module's PDOs), which the bus
/// plan counts beside the drives'.
struct CanopenOtherTraffic {
  std::size_t bus = 0;
  unsigned dlc = 8;
  unsigned frames_per_sync = 0;
};

struct CanopenLegDrivesConfig {
  /// Leg i's drive. Node ids must be distinct.
  std::array<CanopenLegDriveConfig, kLegCount> drives{
      {{1, 0}, {2, 0}, {3, 0}, {4, 0}, {5, 0}, {6, 0}}};
  /// The SYNC period, which is the control loop's period (Write() sends one SYNC).
  std::chrono::nanoseconds sync_period{std::chrono::milliseconds{4}};
  std::uint32_t bitrate_bps = 1'000'000;
  /// The highest worst-case bus load accepted, 0..1.
  double max_bus_load = 0.70;
  /// The drives' heartbeat producer time (0x1017) and the master's consumer time; the
  /// consumer time must be longer than the producer time.
  std::chrono::milliseconds heartbeat_period{10};
  std::chrono::milliseconds heartbeat_timeout{25};
  /// How long an SDO response, a boot-up and the operational heartbeat may take.
  std::chrono::milliseconds sdo_timeout{100};
  std::chrono::milliseconds boot_timeout{2000};
  /// Leg travel per encoder increment (m): 10 mm lead / 10000 increments per revolution.
  double encoder_resolution_m = 1e-6;
  /// The leg force at the motor's rated torque (N): the scale of the torque offset 0x60B2.
  double rated_thrust_n = 180.0;
  /// Other synchronous traffic on the buses, for the bus plan.
  std::vector<CanopenOtherTraffic> other_traffic;
};

/// What the master knows of one drive, for the platform's status and logs.
struct CanopenDriveStatus {
  canopen::NodeId node_id = 0;
  std::optional<canopen::NmtState> nmt_state;
  canopen::PowerState power_state = canopen::PowerState::kUnknown;
  std::uint16_t statusword = 0;
  std::uint32_t digital_inputs = 0;
  bool heartbeat_lost = false;
  /// The drive's bus went bus-off: nothing reaches it (a fault while it lasts).
  bool bus_off = false;
  /// The last EMCY with an error (code not 0x0000) since the last Enable(true).
  std::optional<canopen::Emcy> emcy;
};

class CanopenLegDrives final : public LegDrives {
 public:
  using Clock = std::function<std::chrono::nanoseconds()>;

  /// `buses`: the CAN ports the drives are on (non-null, each used by this object only);
  /// `clock`: monotonic time, injected. Throws CanopenSetupError on an invalid configuration
  /// or a bus plan above the load limit (the message gives the load and what would fit).
  CanopenLegDrives(const CanopenLegDrivesConfig& config, std::span<can::CanPort* const> buses,
                   Clock clock);

  enum class StartupState : std::uint8_t { kBusy, kReady };
  /// One step of the start-up: takes the frames received, sends what is due. kReady once
  /// every drive is operational; throws CanopenSetupError on a failure. Not real-time safe.
  StartupState StepStartup();
  /// The whole start-up, for main(): StepStartup every millisecond until ready. Blocks.
  void Start();
  [[nodiscard]] bool ready() const noexcept { return phase_ == Phase::kRunning; }

  void Enable(bool on) noexcept override;
  void Read(LegDriveFeedbacks& out) noexcept override;
  void Write(const LegDriveCommands& commands) noexcept override;
  /// Ends a control cycle: when Write() was not called since the last FinishCycle() (the
  /// controller holds the drives), sends the RPDOs with zero commands and the SYNC anyway,
  /// so that the drives get their controlword and report their feedback every period.
  /// Real-time safe.
  void FinishCycle() noexcept;
  /// Stops every drive on its quick-stop ramp (CiA 402 controlword quick stop, the drive's
  /// 0x605A option) and holds it (until Enable(true)).
  void QuickStop() noexcept override;

  [[nodiscard]] const CanopenDriveStatus& status(std::size_t leg) const noexcept {
    return status_[leg];
  }
  /// What is wrong with leg `leg`'s drive, empty when nothing is: "drive 2 (node 2): EMCY
  /// 0x8611 following error (monitoring), error register 0x21", "drive 4 heartbeat lost",
  /// "drive 1 (node 1): bus 0 (can0) is bus-off", "drive 1 (node 1): fault". Allocates: not
  /// for the loop thread.
  [[nodiscard]] std::string DescribeFault(std::size_t leg) const;
  [[nodiscard]] std::uint64_t syncs_sent() const noexcept { return syncs_sent_; }
  /// Frames a port refused to send (a full queue, bus-off).
  [[nodiscard]] std::uint64_t frames_refused() const noexcept;

 private:
  enum class Phase : std::uint8_t { kIdle, kBooting, kConfiguring, kStarting, kRunning };
  enum SdoTag : std::uint32_t { kNoCheck = 0, kDeviceType = 1, kModeDisplay = 2 };

  void Drain(std::chrono::nanoseconds now) noexcept;
  void OnFrame(const can::CanFrame& frame, std::chrono::nanoseconds now) noexcept;
  void QueueConfiguration(std::size_t leg);
  std::string DriveName(std::size_t leg) const;
  canopen::FrameSink& SinkOf(std::size_t leg) noexcept { return sinks_[config_.drives[leg].bus]; }

  CanopenLegDrivesConfig config_;
  std::vector<can::CanPort*> buses_;
  std::vector<canopen::CanPortSink> sinks_;
  Clock clock_;
  Phase phase_ = Phase::kIdle;
  std::chrono::nanoseconds phase_deadline_{0};
  canopen::NmtMaster nmt_;
  std::vector<canopen::SdoClient> sdo_;
  std::array<canopen::Cia402Master, kLegCount> cia402_{};
  std::array<CanopenDriveStatus, kLegCount> status_{};
  std::array<std::int32_t, kLegCount> position_counts_{};
  std::array<std::int32_t, kLegCount> velocity_counts_per_s_{};
  std::array<bool, kLegCount> boot_seen_{};
  canopen::PdoMapping rpdo1_;
  canopen::PdoMapping tpdo1_;
  canopen::PdoMapping tpdo2_;
  std::uint64_t syncs_sent_ = 0;
  bool written_this_cycle_ = false;
};

}  // namespace teleop::master::hw

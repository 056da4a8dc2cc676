#include "teleop/master/hw/canopen_leg_drives.hpp"

#include <algorithm>
#include <cmath>
#include <thread>
#include <utility>

#include "teleop/canopen/bus_load.hpp"
#include "teleop/canopen/cob_id.hpp"
#include "teleop/canopen/sync.hpp"

namespace teleop::master::hw {

namespace {

using canopen::NmtCommand;
using canopen::NmtState;
using canopen::ObjectAddress;
namespace o301 = canopen::cia301_object;
namespace o402 = canopen::cia402_object;

constexpr std::uint32_t kCia402Profile = 402;
constexpr std::uint32_t kDigitalInputNegativeLimit = 1U << 0;
constexpr std::uint32_t kDigitalInputPositiveLimit = 1U << 1;

std::int32_t ClampToInt32(double value) {
  return static_cast<std::int32_t>(std::clamp(std::round(value), -2147483647.0, 2147483647.0));
}

}  // namespace

CanopenLegDrives::CanopenLegDrives(const CanopenLegDrivesConfig& config,
                                   std::span<can::CanPort* const> buses, Clock clock)
    : config_(config), buses_(buses.begin(), buses.end()), clock_(std::move(clock)) {
  if (buses_.empty() || std::any_of(buses_.begin(), buses_.end(),
                                    [](const can::CanPort* port) { return port == nullptr; })) {
    throw CanopenSetupError("CANopen leg drives need at least one CAN port");
  }
  if (!clock_) {
    throw CanopenSetupError("CANopen leg drives need a clock");
  }
  if (config.sync_period.count() <= 0 || config.heartbeat_period.count() <= 0 ||
      config.heartbeat_timeout <= config.heartbeat_period || config.sdo_timeout.count() <= 0 ||
      config.boot_timeout.count() <= 0 || !(config.encoder_resolution_m > 0.0) ||
      !(config.rated_thrust_n > 0.0) || !(config.max_bus_load > 0.0 && config.max_bus_load <= 1.0)) {
    throw CanopenSetupError(
        "CANopen leg drives: periods and timeouts must be positive, the heartbeat consumer time "
        "longer than the producer time, the encoder resolution and rated thrust positive and "
        "the load limit in (0, 1]");
  }
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    const CanopenLegDriveConfig& drive = config.drives[leg];
    if (!canopen::IsValidNodeId(drive.node_id)) {
      throw CanopenSetupError(DriveName(leg) + ": node id " + std::to_string(drive.node_id) +
                              " is outside 1..127");
    }
    if (drive.bus >= buses_.size()) {
      throw CanopenSetupError(DriveName(leg) + ": bus " + std::to_string(drive.bus) +
                              " was not given (" + std::to_string(buses_.size()) + " buses)");
    }
    for (std::size_t other = 0; other < leg; ++other) {
      if (config.drives[other].node_id == drive.node_id) {
        throw CanopenSetupError(DriveName(leg) + " has the node id of drive " +
                                std::to_string(other + 1));
      }
    }
  }
  // The bus plan, per bus: a SYNC, per drive RPDO1 (8 bytes), TPDO1 (6), TPDO2 (8) every
  // period, and a heartbeat (1 byte) every heartbeat period.
  for (std::size_t bus = 0; bus < buses_.size(); ++bus) {
    const auto drives = static_cast<unsigned>(std::count_if(
        config.drives.begin(), config.drives.end(),
        [bus](const CanopenLegDriveConfig& drive) { return drive.bus == bus; }));
    std::vector<canopen::BusPlanEntry> entries = {
        {"SYNC", 0, 1, {}},
        {"RPDO1", 8, drives, {}},
        {"TPDO1", 6, drives, {}},
        {"TPDO2", 8, drives, {}},
        {"heartbeat", 1, drives, config.heartbeat_period},
    };
    for (const CanopenOtherTraffic& other : config.other_traffic) {
      if (other.bus == bus && other.frames_per_sync > 0) {
        entries.push_back({"other PDO", other.dlc, other.frames_per_sync, {}});
      }
    }
    const canopen::BusLoadReport report = canopen::CheckBusPlan({.bitrate_bps = config.bitrate_bps,
                                                                 .sync_period = config.sync_period,
                                                                 .max_load = config.max_bus_load,
                                                                 .entries = entries});
    if (!report.fits) {
      throw CanopenSetupError("bus " + std::to_string(bus) + " (" +
                              std::string(buses_[bus]->name()) + ", " + std::to_string(drives) +
                              " drives): " + report.message);
    }
  }
  sinks_.reserve(buses_.size());
  for (can::CanPort* port : buses_) {
    sinks_.emplace_back(*port);
  }
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    const canopen::NodeId node = config.drives[leg].node_id;
    nmt_.AddNode(node, config.heartbeat_timeout, "drive " + std::to_string(leg + 1));
    sdo_.emplace_back(node, config.sdo_timeout);
    status_[leg].node_id = node;
  }
  rpdo1_.Add({o402::kControlword, 0}, 16).Add({o402::kTargetVelocity, 0}, 32).Add(
      {o402::kTorqueOffset, 0}, 16);
  tpdo1_.Add({o402::kStatusword, 0}, 16).Add({o402::kPositionActual, 0}, 32);
  tpdo2_.Add({o402::kVelocityActual, 0}, 32).Add({o402::kDigitalInputs, 0}, 32);
}

std::string CanopenLegDrives::DriveName(std::size_t leg) const {
  return "drive " + std::to_string(leg + 1) + " (node " +
         std::to_string(config_.drives[leg].node_id) + ")";
}

void CanopenLegDrives::QueueConfiguration(std::size_t leg) {
  canopen::SdoClient& sdo = sdo_[leg];
  const canopen::NodeId node = config_.drives[leg].node_id;
  sdo.Upload({o301::kDeviceType, 0}, kDeviceType);
  sdo.DownloadValue({o402::kModesOfOperation, 0},
                    static_cast<std::uint8_t>(canopen::OperationMode::kCyclicSynchronousVelocity),
                    1);
  // CiA 301's procedure for each PDO: invalid, mapping cleared, entries, count, valid.
  auto map = [&](std::uint16_t comm, std::uint16_t mapping_index, std::uint32_t cob_id,
                 const canopen::PdoMapping& mapping) {
    sdo.DownloadValue({comm, 1}, canopen::pdo_comm::kCobIdInvalid | cob_id, 4);
    sdo.DownloadValue({comm, 2}, canopen::pdo_comm::kSynchronousEverySync, 1);
    sdo.DownloadValue({mapping_index, 0}, 0, 1);
    for (std::size_t i = 0; i < mapping.count; ++i) {
      sdo.DownloadValue({mapping_index, static_cast<std::uint8_t>(i + 1)},
                        mapping.entries[i].ToMappingValue(), 4);
    }
    sdo.DownloadValue({mapping_index, 0}, static_cast<std::uint32_t>(mapping.count), 1);
    sdo.DownloadValue({comm, 1}, cob_id, 4);
  };
  map(o301::kRpdoCommunication, o301::kRpdoMapping, canopen::RpdoCobId(1, node), rpdo1_);
  map(o301::kTpdoCommunication, o301::kTpdoMapping, canopen::TpdoCobId(1, node), tpdo1_);
  map(static_cast<std::uint16_t>(o301::kTpdoCommunication + 1),
      static_cast<std::uint16_t>(o301::kTpdoMapping + 1), canopen::TpdoCobId(2, node), tpdo2_);
  // The PDOs not used are switched off, so that the bus carries what the plan counted.
  for (int n = 2; n <= 4; ++n) {
    sdo.DownloadValue({static_cast<std::uint16_t>(o301::kRpdoCommunication + n - 1), 1},
                      canopen::pdo_comm::kCobIdInvalid | canopen::RpdoCobId(n, node), 4);
  }
  for (int n = 3; n <= 4; ++n) {
    sdo.DownloadValue({static_cast<std::uint16_t>(o301::kTpdoCommunication + n - 1), 1},
                      canopen::pdo_comm::kCobIdInvalid | canopen::TpdoCobId(n, node), 4);
  }
  sdo.DownloadValue({o301::kCobIdSync, 0}, canopen::kSyncCobId, 4);
  sdo.DownloadValue({o301::kCommunicationCyclePeriod, 0},
                    static_cast<std::uint32_t>(
                        std::chrono::duration_cast<std::chrono::microseconds>(config_.sync_period)
                            .count()),
                    4);
  sdo.DownloadValue({o301::kProducerHeartbeatTime, 0},
                    static_cast<std::uint32_t>(config_.heartbeat_period.count()), 2);
  sdo.Upload({o402::kModesOfOperationDisplay, 0}, kModeDisplay);
}

CanopenLegDrives::StartupState CanopenLegDrives::StepStartup() {
  const std::chrono::nanoseconds now = clock_();
  switch (phase_) {
    case Phase::kIdle:
      boot_seen_ = {};
      for (std::size_t leg = 0; leg < kLegCount; ++leg) {
        canopen::NmtMaster::Send(NmtCommand::kResetCommunication, config_.drives[leg].node_id,
                                 SinkOf(leg));
      }
      phase_ = Phase::kBooting;
      phase_deadline_ = now + config_.boot_timeout;
      return StartupState::kBusy;
    case Phase::kBooting: {
      Drain(now);
      if (std::all_of(boot_seen_.begin(), boot_seen_.end(), [](bool seen) { return seen; })) {
        for (std::size_t leg = 0; leg < kLegCount; ++leg) {
          QueueConfiguration(leg);
          sdo_[leg].Poll(now, SinkOf(leg));
        }
        phase_ = Phase::kConfiguring;
        return StartupState::kBusy;
      }
      if (now >= phase_deadline_) {
        for (std::size_t leg = 0; leg < kLegCount; ++leg) {
          if (!boot_seen_[leg]) {
            throw CanopenSetupError(
                DriveName(leg) + " on bus " + std::to_string(config_.drives[leg].bus) + " (" +
                std::string(buses_[config_.drives[leg].bus]->name()) + "): no boot-up within " +
                std::to_string(config_.boot_timeout.count()) +
                " ms of NMT reset communication (a wrong node id, no power, or another bus)");
          }
        }
      }
      return StartupState::kBusy;
    }
    case Phase::kConfiguring: {
      Drain(now);
      bool all_idle = true;
      for (std::size_t leg = 0; leg < kLegCount; ++leg) {
        sdo_[leg].Poll(now, SinkOf(leg));
        for (const canopen::SdoResult& result : sdo_[leg].TakeResults()) {
          if (!result.ok()) {
            throw CanopenSetupError(DriveName(leg) + ": " +
                                    result.Describe(config_.drives[leg].node_id));
          }
          std::uint32_t value = 0;
          for (std::size_t i = 0; i < std::min<std::size_t>(4, result.data.size()); ++i) {
            value |= static_cast<std::uint32_t>(result.data[i]) << (8 * i);
          }
          if (result.tag == kDeviceType && (value & 0xFFFF) != kCia402Profile) {
            throw CanopenSetupError(DriveName(leg) + ": device type 0x1000 reads " +
                                    std::to_string(value & 0xFFFF) +
                                    " as its profile, not 402 (not a CiA 402 drive)");
          }
          if (result.tag == kModeDisplay &&
              static_cast<std::int8_t>(value) !=
                  static_cast<std::int8_t>(canopen::OperationMode::kCyclicSynchronousVelocity)) {
            throw CanopenSetupError(DriveName(leg) + ": modes of operation display 0x6061 reads " +
                                    std::to_string(static_cast<std::int8_t>(value)) +
                                    " after mode 9 (cyclic synchronous velocity) was written");
          }
        }
        all_idle = all_idle && sdo_[leg].idle();
      }
      if (all_idle) {
        for (std::size_t leg = 0; leg < kLegCount; ++leg) {
          canopen::NmtMaster::Send(NmtCommand::kStart, config_.drives[leg].node_id, SinkOf(leg));
        }
        phase_ = Phase::kStarting;
        phase_deadline_ = now + config_.boot_timeout;
      }
      return StartupState::kBusy;
    }
    case Phase::kStarting:
      Drain(now);
      if (nmt_.AllIn(NmtState::kOperational)) {
        // The consumer watched each node from its boot-up, before its heartbeat was switched
        // on; what it saw then is not a fault of the running drive.
        nmt_.StartMonitoring(now);
        nmt_.ClearFaults();
        phase_ = Phase::kRunning;
        Drain(now);
        return StartupState::kReady;
      }
      if (now >= phase_deadline_) {
        for (std::size_t leg = 0; leg < kLegCount; ++leg) {
          if (status_[leg].nmt_state != NmtState::kOperational) {
            throw CanopenSetupError(DriveName(leg) + ": no operational heartbeat within " +
                                    std::to_string(config_.boot_timeout.count()) +
                                    " ms of NMT start");
          }
        }
      }
      return StartupState::kBusy;
    case Phase::kRunning:
      return StartupState::kReady;
  }
  return StartupState::kBusy;
}

void CanopenLegDrives::Start() {
  while (StepStartup() != StartupState::kReady) {
    std::this_thread::sleep_for(std::chrono::milliseconds{1});
  }
}

void CanopenLegDrives::Drain(std::chrono::nanoseconds now) noexcept {
  for (can::CanPort* port : buses_) {
    can::CanFrame frame;
    // Bounded, so that a babbling bus cannot hold the loop: more than a period's worth of
    // frames is left for the next cycle.
    for (int i = 0; i < 256; ++i) {
      const can::CanStatus status = port->Receive(frame, std::chrono::nanoseconds::zero());
      if (status == can::CanStatus::kOk) {
        OnFrame(frame, now);
      } else if (status != can::CanStatus::kBusOff && status != can::CanStatus::kErrorPassive) {
        break;
      }
    }
  }
  nmt_.Update(now);
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    const auto health = nmt_.health(config_.drives[leg].node_id);
    status_[leg].nmt_state = health->state;
    status_[leg].heartbeat_lost = health->heartbeat_lost;
    status_[leg].bus_off = buses_[config_.drives[leg].bus]->bus_state() == can::CanBusState::kBusOff;
  }
}

void CanopenLegDrives::OnFrame(const can::CanFrame& frame, std::chrono::nanoseconds now) noexcept {
  if (frame.extended) {
    return;
  }
  if (nmt_.OnFrame(frame, now)) {
    if (const auto heartbeat = canopen::ParseHeartbeat(frame);
        heartbeat && heartbeat->state == NmtState::kBootUp) {
      for (std::size_t leg = 0; leg < kLegCount; ++leg) {
        if (config_.drives[leg].node_id == heartbeat->node) {
          boot_seen_[leg] = true;
        }
      }
    }
    return;
  }
  const auto parts = canopen::ClassifyCobId(frame.id);
  if (!parts) {
    return;
  }
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    if (config_.drives[leg].node_id != parts->node) {
      continue;
    }
    switch (parts->type) {
      case canopen::CobType::kSdoTx:
        if (phase_ == Phase::kConfiguring) {
          // Configuration only: the SDO client allocates.
          sdo_[leg].OnFrame(frame, now, SinkOf(leg));
        }
        return;
      case canopen::CobType::kEmcy:
        if (const auto emcy = canopen::ParseEmcy(frame); emcy && emcy->error_code != 0) {
          status_[leg].emcy = *emcy;
        }
        return;
      case canopen::CobType::kTpdo1: {
        std::array<std::uint32_t, 2> values{};
        if (canopen::UnpackPdo(frame, tpdo1_, values)) {
          status_[leg].statusword = static_cast<std::uint16_t>(values[0]);
          status_[leg].power_state = canopen::DecodeStatusword(status_[leg].statusword);
          position_counts_[leg] = canopen::SignExtend(values[1], 32);
        }
        return;
      }
      case canopen::CobType::kTpdo2: {
        std::array<std::uint32_t, 2> values{};
        if (canopen::UnpackPdo(frame, tpdo2_, values)) {
          velocity_counts_per_s_[leg] = canopen::SignExtend(values[0], 32);
          status_[leg].digital_inputs = values[1];
        }
        return;
      }
      default:
        return;
    }
  }
}

void CanopenLegDrives::Enable(bool on) noexcept {
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    cia402_[leg].SetTarget(on ? canopen::DriveTarget::kEnabled : canopen::DriveTarget::kDisabled);
    if (on) {
      status_[leg].emcy.reset();
    }
  }
  if (on) {
    nmt_.ClearFaults();
  }
}

void CanopenLegDrives::QuickStop() noexcept {
  for (canopen::Cia402Master& drive : cia402_) {
    drive.SetTarget(canopen::DriveTarget::kQuickStop);
  }
}

void CanopenLegDrives::Read(LegDriveFeedbacks& out) noexcept {
  if (phase_ == Phase::kRunning) {
    Drain(clock_());
  }
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    const CanopenDriveStatus& status = status_[leg];
    LegDriveFeedback& feedback = out[leg];
    feedback.encoder_travel_m =
        static_cast<double>(position_counts_[leg]) * config_.encoder_resolution_m;
    feedback.encoder_velocity_mps =
        static_cast<double>(velocity_counts_per_s_[leg]) * config_.encoder_resolution_m;
    feedback.fault = status.heartbeat_lost || status.bus_off || status.emcy.has_value() ||
                     cia402_[leg].faulted();
    feedback.enabled = !feedback.fault && phase_ == Phase::kRunning &&
                       status.power_state == canopen::PowerState::kOperationEnabled;
    feedback.at_min_switch = (status.digital_inputs & kDigitalInputNegativeLimit) != 0;
    feedback.at_max_switch = (status.digital_inputs & kDigitalInputPositiveLimit) != 0;
  }
}

void CanopenLegDrives::Write(const LegDriveCommands& commands) noexcept {
  if (phase_ != Phase::kRunning) {
    return;
  }
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    const std::uint16_t controlword = cia402_[leg].Next(status_[leg].statusword);
    const bool moving = controlword == canopen::controlword::kEnableOperation &&
                        status_[leg].power_state == canopen::PowerState::kOperationEnabled;
    const double velocity = moving ? commands[leg].velocity_mps / config_.encoder_resolution_m : 0.0;
    const double torque_per_mille =
        moving ? 1000.0 * commands[leg].force_feedforward_n / config_.rated_thrust_n : 0.0;
    const std::array<std::uint32_t, 3> values = {
        controlword, static_cast<std::uint32_t>(ClampToInt32(velocity)),
        static_cast<std::uint32_t>(static_cast<std::int16_t>(
            std::clamp(std::round(torque_per_mille), -32767.0, 32767.0)))};
    SinkOf(leg).Push(canopen::PackPdo(canopen::RpdoCobId(1, config_.drives[leg].node_id), rpdo1_,
                                      values));
  }
  // The SYNC after the RPDOs: the drives take this cycle's commands at it and sample the
  // feedback that the next Read() gets.
  for (canopen::CanPortSink& sink : sinks_) {
    sink.Push(canopen::SyncProducer::Frame());
  }
  ++syncs_sent_;
  written_this_cycle_ = true;
}

void CanopenLegDrives::FinishCycle() noexcept {
  if (!written_this_cycle_) {
    Write(LegDriveCommands{});
  }
  written_this_cycle_ = false;
}

std::string CanopenLegDrives::DescribeFault(std::size_t leg) const {
  const CanopenDriveStatus& status = status_[leg];
  if (status.heartbeat_lost) {
    return std::string(nmt_.FaultText(status.node_id));
  }
  if (status.bus_off) {
    const std::size_t bus = config_.drives[leg].bus;
    return DriveName(leg) + ": bus " + std::to_string(bus) + " (" +
           std::string(buses_[bus]->name()) + ") is bus-off";
  }
  if (status.emcy) {
    return DriveName(leg) + ": " + canopen::Describe(*status.emcy);
  }
  if (cia402_[leg].faulted()) {
    return DriveName(leg) + ": " + std::string(canopen::ToString(status.power_state));
  }
  return {};
}

std::uint64_t CanopenLegDrives::frames_refused() const noexcept {
  std::uint64_t refused = 0;
  for (const canopen::CanPortSink& sink : sinks_) {
    refused += sink.refused();
  }
  return refused;
}

}  // namespace teleop::master::hw

#include "teleop/slave/vehicle_io.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "teleop/core/demand.hpp"

namespace teleop::slave {
namespace {

namespace id = can::message_id;

// Frames may be stamped a little late against a cycle's deadline; this keeps "due" from
// slipping a whole loop period on floating-point noise.
constexpr double kDueTolerance_s = 1e-6;
// sent_[0, kActuatorIds) are the actuator commands, then the heartbeat.
constexpr std::size_t kActuatorIds = 3;
// Half a 200 Hz cycle: the refresh after a fresh frame comes at most this much later.
constexpr double kRefreshGraceAfterFresh_s = 0.0025;

double Seconds(std::chrono::milliseconds value) noexcept {
  return std::chrono::duration<double>(value).count();
}

}  // namespace

VehicleIo::VehicleIo(can::CanPort& port, const VehicleIoConfig& config)
    : port_(port), config_(config), sent_freshness_(can::RandomFirstEpoch()) {
  TELEOP_DEMAND(std::isfinite(config.startup_grace_s) && config.startup_grace_s >= 0.0,
                "VehicleIoConfig::startup_grace_s must be finite and >= 0");
  TELEOP_DEMAND(std::isfinite(config.timeout_scale) && config.timeout_scale >= 1.0,
                "VehicleIoConfig::timeout_scale must be finite and >= 1");
  TELEOP_DEMAND(std::isfinite(config.command_min_spacing_s) && config.command_min_spacing_s >= 0.0,
                "VehicleIoConfig::command_min_spacing_s must be finite and >= 0");
  const std::array<std::uint32_t, kReceivedCount> ids{
      id::kSteeringFeedback, id::kBrakeFeedback, id::kDriveFeedback, id::kBatteryStatus,
      id::kWheelSpeeds, id::kImuSpecificForce, id::kImuAngularRate, id::kLaserRange,
      id::kUltrasonicRanges,
      id::Heartbeat(can::Ecu::kSteering), id::Heartbeat(can::Ecu::kBrake),
      id::Heartbeat(can::Ecu::kDrive), id::Heartbeat(can::Ecu::kSensor),
      id::Heartbeat(can::Ecu::kImu),
      id::Fault(can::Ecu::kSteering), id::Fault(can::Ecu::kBrake), id::Fault(can::Ecu::kDrive),
      id::Fault(can::Ecu::kSensor), id::Fault(can::Ecu::kImu)};
  for (std::size_t i = 0; i < kReceivedCount; ++i) {
    const can::MessageSpec* spec = can::FindMessage(ids[i]);
    TELEOP_DEMAND(spec != nullptr, "VehicleIo: a received id is not in the protocol table");
    received_[i].id = ids[i];
    TELEOP_DEMAND(spec->sender != can::Ecu::kSlave,
                  "VehicleIo: the slave receives none of its own frames");
    received_[i].ecu = spec->sender;
    received_[i].timeout_s = Seconds(spec->timeout) * config.timeout_scale;
    received_[i].e2e = can::MakeE2eReceiver(ids[i]);
    counters_.by_message[i].id = ids[i];
  }
  const std::array<std::uint32_t, 4> sent_ids{id::kSteeringCommand, id::kBrakeCommand,
                                              id::kDriveCommand, id::Heartbeat(can::Ecu::kSlave)};
  for (std::size_t i = 0; i < sent_.size(); ++i) {
    const can::MessageSpec* spec = can::FindMessage(sent_ids[i]);
    TELEOP_DEMAND(spec != nullptr, "VehicleIo: a sent id is not in the protocol table");
    sent_[i].id = sent_ids[i];
    sent_[i].freshness_slot = i;
    sent_[i].cycle_s = Seconds(spec->cycle);
  }
  // Every frame is read, not only the slave's: what else is on the bus (unknown ids, a second
  // sender of the slave's own messages) is counted. The loop's bound on frames per step keeps
  // a flood from holding the loop.
  const can::CanStatus status = port_.SetReceiveFilters(can::CanPort::AcceptAll());
  if (status != can::CanStatus::kOk) {
    throw can::CanSetupError("cannot set the slave's receive filters on " +
                             std::string(port_.name()) + ": " +
                             std::string(can::ToString(status)));
  }
}

void VehicleIo::Read(double now_s) noexcept {
  if (!started_) {
    started_ = true;
    start_s_ = now_s;
  }
  can::CanFrame frame;
  // Bounded: a babbling node must not keep the loop here. 256 frames is more than a 5 ms
  // period can carry at 500 kbit/s (about 20).
  for (int n = 0; n < 256; ++n) {
    const can::CanStatus status = port_.Receive(frame, std::chrono::nanoseconds{0});
    if (status == can::CanStatus::kOk) {
      ++counters_.frames_received;
      Handle(frame, now_s);
    } else if (status == can::CanStatus::kBusOff) {
      bus_off_ = true;
    } else if (status == can::CanStatus::kErrorPassive || status == can::CanStatus::kTimeout) {
      continue;  // a state change reported, or an error frame: more may be waiting
    } else {
      break;  // kWouldBlock: drained; kClosed / kIoError: nothing more this step
    }
  }
  UpdateHealth(now_s);
}

template <class Message>
bool VehicleIo::Accept(Received& entry, const can::CanFrame& frame, double now_s, Message& out,
                       bool* has) noexcept {
  can::FreshnessReceiver& freshness = FreshnessOf(entry.ecu);
  const bool was_synchronised = freshness.synchronised();
  const can::Checked<Message> checked = can::DecodeChecked<Message>(frame, entry.e2e, freshness);
  if (!was_synchronised && freshness.synchronised()) ++counters_.epoch_synchronisations;
  MessageInputCounts& counts =
      counters_.by_message[static_cast<std::size_t>(&entry - received_.data())];
  ++counts.received;
  if (checked.usable()) {
    ++counts.used;
    out = checked.message;
    if (has != nullptr) *has = true;
    entry.last_usable_s = now_s;
    entry.ever_usable = true;
    entry.e2e_errors.Good();
    ++counters_.frames_usable;
    return true;
  }
  // The first frame after a start, a timeout or a conflict only sets the counter's reference,
  // and the frames that find the ECU's epoch only find it: neither new data nor an error.
  if (!checked.error && checked.e2e == can::E2eStatus::kInitial) {
    ++counters_.e2e_initial;
    return false;
  }
  if (checked.e2e == can::E2eStatus::kSynchronising) {
    ++counters_.e2e_synchronising;
    return false;
  }
  // Everything else counts against the sender: a corrupted frame, a stuck or replayed
  // counter, a value out of its signal's range, a copy of an earlier frame.
  entry.e2e_errors.Bad();
  if (checked.error == can::CodecError::kOutOfRange) {
    ++counters_.out_of_range;
    return false;
  }
  switch (checked.e2e) {
    case can::E2eStatus::kRepeated: ++counters_.e2e_repeated; return false;
    case can::E2eStatus::kConflict: ++counters_.e2e_conflicts; return false;
    case can::E2eStatus::kStale: ++counters_.e2e_stale; return false;
    case can::E2eStatus::kWrongSequence: ++counters_.e2e_wrong_sequence; return false;
    default: break;
  }
  ++counters_.e2e_errors;
  if (checked.error == can::CodecError::kWrongDlc) {
    ++counters_.e2e_wrong_length;
  } else if (checked.error == can::CodecError::kInvalidCounter) {
    ++counters_.e2e_invalid_counter;
  } else {
    ++counters_.e2e_wrong_crc;
    ++counts.crc;
  }
  return false;
}

void VehicleIo::Handle(const can::CanFrame& frame, double now_s) noexcept {
  Received* entry = nullptr;
  for (Received& candidate : received_) {
    if (candidate.id == frame.id && !frame.extended) {
      entry = &candidate;
      break;
    }
  }
  if (entry == nullptr) {
    if (!frame.extended && can::FindMessage(frame.id) != nullptr) {
      ++counters_.not_for_slave;
    } else {
      ++counters_.unknown_ids;
    }
    return;
  }
  switch (frame.id) {
    case id::kSteeringFeedback:
      Accept(*entry, frame, now_s, measured_.steering, &measured_.has_steering);
      return;
    case id::kBrakeFeedback:
      Accept(*entry, frame, now_s, measured_.brake, &measured_.has_brake);
      return;
    case id::kDriveFeedback:
      Accept(*entry, frame, now_s, measured_.drive, &measured_.has_drive);
      return;
    case id::kBatteryStatus:
      Accept(*entry, frame, now_s, measured_.battery, nullptr);
      return;
    case id::kWheelSpeeds:
      Accept(*entry, frame, now_s, measured_.wheel_speeds, &measured_.has_wheel_speeds);
      return;
    case id::kImuSpecificForce:
      // Counted only when its data was taken: a frame that only set the counter's reference
      // holds no measurement the vehicle state may carry.
      if (Accept(*entry, frame, now_s, measured_.imu_specific_force, &measured_.has_imu)) {
        ++measured_.imu_frames;
        measured_.imu_receive_time = frame.receive_time;
      }
      return;
    case id::kImuAngularRate:
      Accept(*entry, frame, now_s, measured_.imu_angular_rate, nullptr);
      return;
    case id::kLaserRange:
      Accept(*entry, frame, now_s, measured_.laser, nullptr);
      return;
    case id::kUltrasonicRanges:
      Accept(*entry, frame, now_s, measured_.ultrasonic, nullptr);
      return;
    default:
      break;
  }
  if (frame.id >= id::kHeartbeatBase) {
    can::Heartbeat heartbeat;
    if (Accept(*entry, frame, now_s, heartbeat, nullptr)) {
      entry->ecu_reports_fatal = heartbeat.state == can::EcuState::kFault;
    }
  } else {
    can::FaultReport report;
    if (Accept(*entry, frame, now_s, report, nullptr)) {
      entry->ecu_reports_fatal = report.severity == can::FaultSeverity::kFatal;
    }
  }
}

void VehicleIo::UpdateHealth(double now_s) noexcept {
  CanHealth health;
  for (Received& entry : received_) {
    EcuHealth& ecu = health.of(entry.ecu);
    if (entry.timeout_s > 0.0) {
      const double reference_s =
          entry.ever_usable ? entry.last_usable_s : start_s_ + config_.startup_grace_s;
      const bool timed_out = now_s - reference_s > entry.timeout_s;
      if (timed_out && !entry.timed_out) {
        ++counters_.timeouts;
        // Without its heartbeat the ECU is gone: it may come back restarted, in another epoch.
        if (entry.id == id::Heartbeat(entry.ecu)) Resynchronise(entry.ecu);
      }
      entry.timed_out = timed_out;
      if (timed_out) ecu.feedback_timeout = true;
    }
    ecu.consecutive_e2e_errors = std::max(ecu.consecutive_e2e_errors, entry.e2e_errors.errors());
    if (entry.ecu_reports_fatal) ecu.reports_fault = true;
  }
  health.bus_off = bus_off_ || port_.bus_state() == can::CanBusState::kBusOff;
  health_ = health;
}

can::FreshnessReceiver& VehicleIo::FreshnessOf(can::Ecu ecu) noexcept {
  return freshness_[static_cast<std::size_t>(ecu)];
}

void VehicleIo::Resynchronise(can::Ecu ecu) noexcept {
  FreshnessOf(ecu).Resynchronise();
  for (Received& entry : received_) {
    if (entry.ecu == ecu) entry.e2e.Reset();
  }
}

template <class Message>
void VehicleIo::Send(Sent& entry, const Message& message) noexcept {
  const can::FreshnessSender::Stamp stamp = sent_freshness_.Next(entry.freshness_slot);
  const std::expected<can::CanFrame, can::CodecError> frame =
      can::Encode(message, stamp.counter, stamp.epoch);
  if (!frame) {
    ++counters_.encode_failures;
    return;
  }
  const can::CanStatus status = port_.Send(*frame);
  if (status == can::CanStatus::kOk) {
    ++counters_.frames_sent;
  } else {
    ++counters_.send_failures;
    if (status == can::CanStatus::kBusOff) bus_off_ = true;
  }
}

template <class Message>
void VehicleIo::SendDue(Sent& entry, double now_s, const Message& message) noexcept {
  if (now_s + kDueTolerance_s < entry.next_due_s) return;
  // On schedule: the next deadline follows the last; after a stall, restart from now rather
  // than sending a burst of late frames.
  entry.next_due_s += entry.cycle_s;
  if (entry.next_due_s <= now_s) entry.next_due_s = now_s + entry.cycle_s;
  Send(entry, message);
}

bool VehicleIo::SpacingAllows(const Sent& entry, double now_s) const noexcept {
  return !entry.ever_sent ||
         now_s - entry.last_sent_s + kDueTolerance_s >= config_.command_min_spacing_s;
}

template <class Message>
bool VehicleIo::SendCommand(Sent& entry, double now_s, const Message& message, bool due) noexcept {
  if (!due && !entry.pending) return false;
  if (!SpacingAllows(entry, now_s)) {
    // A frame of this id went out within the spacing: it stands for the refresh, and a
    // pending fresh command waits until the spacing allows it.
    if (due) entry.next_due_s = entry.last_sent_s + entry.cycle_s;
    return false;
  }
  const bool fresh = entry.pending;
  entry.pending = false;
  entry.ever_sent = true;
  entry.last_sent_s = now_s;
  // The refresh counts from the newest frame. After a fresh frame it waits a little longer
  // than its cycle: the next fresh command, at the same rate with some jitter, then comes
  // first instead of finding the refresh just sent and waiting for the spacing.
  entry.next_due_s = now_s + entry.cycle_s + (fresh ? kRefreshGraceAfterFresh_s : 0.0);
  Send(entry, message);
  return true;
}

void VehicleIo::Write(double now_s, const ActuatorCommands& commands, bool fresh) noexcept {
  if (!started_) {
    started_ = true;
    start_s_ = now_s;
  }
  if (!scheduled_) {
    scheduled_ = true;
    for (Sent& entry : sent_) entry.next_due_s = now_s;
  }
  for (std::size_t i = 0; fresh && i < kActuatorIds; ++i) {
    if (!SpacingAllows(sent_[i], now_s)) ++counters_.command_frames_held;
    sent_[i].pending = true;
  }
  const auto due = [now_s](const Sent& entry) {
    return now_s + kDueTolerance_s >= entry.next_due_s;
  };
  (void)SendCommand(sent_[0], now_s, commands.steering, due(sent_[0]));
  (void)SendCommand(sent_[1], now_s, commands.brake, due(sent_[1]));
  (void)SendCommand(sent_[2], now_s, commands.drive, due(sent_[2]));
  can::Heartbeat heartbeat;
  heartbeat.ecu = can::Ecu::kSlave;
  heartbeat.state = commands.slave_state;
  heartbeat.uptime_s = std::clamp(std::floor(now_s - start_s_), 0.0, 65535.0);
  SendDue(sent_[3], now_s, heartbeat);
  last_write_s_ = now_s;
}

void VehicleIo::WriteCommands(double now_s, const ActuatorCommands& commands,
                              bool fresh) noexcept {
  if (!scheduled_) return;  // the first cycle sends first: it starts every id's schedule
  for (std::size_t i = 0; fresh && i < kActuatorIds; ++i) {
    if (!SpacingAllows(sent_[i], now_s)) ++counters_.command_frames_held;
    sent_[i].pending = true;
  }
  const std::array sent{SendCommand(sent_[0], now_s, commands.steering, false),
                        SendCommand(sent_[1], now_s, commands.brake, false),
                        SendCommand(sent_[2], now_s, commands.drive, false)};
  for (const bool one : sent) counters_.command_frames_at_once += one ? 1U : 0U;
}

double VehicleIo::NextPendingSend_s() const noexcept {
  double next_s = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < kActuatorIds; ++i) {
    if (sent_[i].pending) {
      next_s = std::min(next_s, sent_[i].last_sent_s + config_.command_min_spacing_s);
    }
  }
  return next_s;
}

}  // namespace teleop::slave

#include "teleop/slave/run_summary.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "step_log.hpp"
#include "teleop/can/vehicle_protocol.hpp"
#include "teleop/core/quantile.hpp"

namespace teleop::slave {
namespace {

using messages::SupervisorMode;

bool IsStop(SupervisorMode mode) noexcept {
  return mode == SupervisorMode::kStopping || mode == SupervisorMode::kObstacleStop ||
         mode == SupervisorMode::kEmergencyStop || mode == SupervisorMode::kFaultStop;
}

nlohmann::ordered_json ToJson(const LatencyStats& stats) {
  return {{"samples", stats.count},
          {"p50_ms", stats.p50_ms},
          {"p99_ms", stats.p99_ms},
          {"max_ms", stats.max_ms}};
}

// Each received message's frames, by the protocol's message name.
nlohmann::ordered_json ByMessage(const VehicleIoCounters& io) {
  nlohmann::ordered_json by_message = nlohmann::ordered_json::object();
  for (const MessageInputCounts& counts : io.by_message) {
    const can::MessageSpec* spec = can::FindMessage(counts.id);
    by_message[spec != nullptr ? std::string(spec->name) : std::to_string(counts.id)] = {
        {"received", counts.received}, {"used", counts.used}, {"crc", counts.crc}};
  }
  return by_message;
}

// The CAN input's counts: every frame the slave did not take as new data, by reason, and what
// the controller reported about the bus.
nlohmann::ordered_json ToJson(const CanInputCounts& can) {
  const VehicleIoCounters& io = can.io;
  const can::CanPortCounters& port = can.port;
  const can::CanErrorClassCounts& classes = port.error_classes;
  return {
      {"frames_received", io.frames_received},
      {"frames_used", io.frames_usable},
      {"e2e_rejected",
       {{"crc", io.e2e_wrong_crc},
        {"wrong_length", io.e2e_wrong_length},
        {"invalid_counter", io.e2e_invalid_counter},
        {"counter_repeated", io.e2e_repeated},
        {"counter_conflict", io.e2e_conflicts},
        {"counter_stale", io.e2e_stale},
        {"counter_jump", io.e2e_wrong_sequence},
        {"out_of_range", io.out_of_range},
        {"timeout", io.timeouts}}},
      {"by_message", ByMessage(io)},
      {"resynchronisations", io.e2e_initial},
      {"epoch_synchronising", io.e2e_synchronising},
      {"epoch_synchronisations", io.epoch_synchronisations},
      {"unknown_ids", io.unknown_ids},
      {"not_for_slave", io.not_for_slave},
      {"frames_dropped_by_receiver", port.dropped_frames},
      {"error_frames",
       {{"total", port.error_frames},
        {"controller", classes.controller},
        {"protocol", classes.protocol},
        {"no_ack", classes.no_ack},
        {"transceiver", classes.transceiver},
        {"bus_error", classes.bus_error},
        {"lost_arbitration", classes.lost_arbitration},
        {"tx_timeout", classes.tx_timeout},
        {"bus_off", classes.bus_off},
        {"restarted", classes.restarted}}},
      {"bus_state_changes",
       {{"warning", port.error_warning_events},
        {"passive", port.error_passive_events},
        {"bus_off", port.bus_off_events},
        {"restarted", port.restarts}}},
  };
}

}  // namespace

std::string WriterIdText(const WriterId& writer) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string text;
  text.reserve(33);
  for (std::size_t i = 0; i < writer.size(); ++i) {
    if (i == 12) text += '.';
    text += kHex[writer[i] >> 4];
    text += kHex[writer[i] & 0xF];
  }
  return text;
}

void LatencyHistogram::Add(double latency_s) noexcept {
  const double s = std::isfinite(latency_s) && latency_s > 0.0 ? latency_s : 0.0;
  ++counts_[HistogramBin(s, kBin_s, kBins)];
  ++count_;
  max_s_ = std::max(max_s_, s);
}

LatencyStats LatencyHistogram::Stats() const noexcept {
  LatencyStats stats;
  stats.count = count_;
  stats.p50_ms = HistogramQuantile(counts_, kBin_s, max_s_, 0.50) * 1e3;
  stats.p99_ms = HistogramQuantile(counts_, kBin_s, max_s_, 0.99) * 1e3;
  stats.max_ms = max_s_ * 1e3;
  return stats;
}

void RunSummary::Add(const StepRecord& record) {
  const SlaveStepResult& r = record.result;
  const SupervisorOutput& s = r.supervisor;
  if (!has_previous_) origin_s_ = r.now_s;
  const double t_s = r.now_s - origin_s_;
  const double speed_mps = std::isfinite(r.speed_mps) ? r.speed_mps : 0.0;
  // The distance is the integral of the slave's speed estimate over the cycles (each cycle's
  // speed held since the previous one), the same sum a reader of the CSV log makes.
  if (has_previous_) distance_m_ += std::abs(speed_mps) * (t_s - previous_t_s_);
  top_speed_mps_ = std::max(top_speed_mps_, std::abs(speed_mps));

  const bool entered_stop =
      IsStop(s.mode) && (!has_previous_ || s.mode != previous_mode_ ||
                         (s.mode == SupervisorMode::kStopping && s.stop_cause != previous_cause_));
  if (entered_stop) {
    StopEvent stop;
    stop.t_s = t_s;
    stop.cause = ToString(s.stop_cause);
    if (s.mode == SupervisorMode::kEmergencyStop || s.mode == SupervisorMode::kFaultStop) {
      const std::uint32_t fresh = s.latched_faults & ~previous_faults_;
      stop.detail = FaultNames(fresh != 0 ? fresh : s.latched_faults);
    }
    stop.speed_mps = speed_mps;
    stops_.push_back(std::move(stop));
  }
  ever_latched_ |= s.latched_faults;

  // The operator -> vehicle latency of each accepted command: from its source stamp (on the
  // loop's clock; on loopback the master's and the slave's clocks are one) to the step that
  // took it (a wake-up between cycles, or a cycle), and to the end of that step, when its CAN
  // command frames have been sent (a fresh command's frames go out in the step that took it,
  // unless the per-id spacing holds them back a moment).
  if (s.accepted_command) {
    ++commands_accepted_;
    const double applied_s = r.vehicle_state.last_command_age_s;
    const double in_slave_s = std::max(0.0, record.step_end_s - record.step_start_s);
    applied_latency_.Add(applied_s);
    frame_latency_.Add(applied_s + in_slave_s);
  }
  // The vehicle -> operator side: from an IMU frame's receive stamp (the kernel's, on the
  // wall clock) to the end of the step that decoded it, when its vehicle state is handed to
  // the publisher.
  if (r.new_imu_frame && r.measured.imu_receive_time.count() > 0) {
    imu_latency_.Add(std::chrono::duration<double>(record.unix_time - r.measured.imu_receive_time)
                         .count());
  }

  has_previous_ = true;
  previous_t_s_ = t_s;
  duration_s_ = t_s;
  previous_mode_ = s.mode;
  previous_cause_ = s.stop_cause;
  previous_faults_ = s.latched_faults;
  ++cycles_;
  last_ = r;
}

std::string RunSummary::ToJson(std::uint64_t dropped_records, const EdgeDrops& edge,
                               const CanInputCounts& can) const {
  nlohmann::ordered_json stops = nlohmann::ordered_json::array();
  for (const StopEvent& stop : stops_) {
    nlohmann::ordered_json entry{{"t_s", stop.t_s}, {"cause", stop.cause}, {"speed_mps", stop.speed_mps}};
    if (!stop.detail.empty()) entry["faults"] = stop.detail;
    stops.push_back(std::move(entry));
  }
  // Every sample the vehicle did not act on, by reason, whether the supervisor or the DDS
  // reader in front of it dropped it.
  const SupervisorOutput& supervisor = last_.supervisor;
  nlohmann::ordered_json rejected = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < kRejectionCount; ++i) {
    rejected[ToString(static_cast<Rejection>(i))] = supervisor.rejected_counts[i];
  }
  rejected["wrong_vehicle"] = edge.wrong_vehicle;
  rejected["queue_full"] = edge.queue_full;
  const std::uint64_t rejected_total =
      supervisor.RejectedTotal() + edge.wrong_vehicle + edge.queue_full;
  nlohmann::ordered_json foreign = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < supervisor.foreign_writer_count; ++i) {
    foreign.push_back({{"writer", WriterIdText(supervisor.foreign_writers[i].writer)},
                       {"rejected", supervisor.foreign_writers[i].rejected}});
  }
  if (supervisor.foreign_rejected_other > 0) {
    foreign.push_back({{"writer", "others"}, {"rejected", supervisor.foreign_rejected_other}});
  }
  const auto fault_list = [](std::uint32_t faults) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    if (faults == 0) return list;
    const std::string names = FaultNames(faults);
    std::size_t begin = 0;
    while (begin <= names.size()) {
      const std::size_t end = std::min(names.find(',', begin), names.size());
      list.push_back(names.substr(begin, end - begin));
      begin = end + 1;
    }
    return list;
  };
  nlohmann::ordered_json j{
      {"duration_s", duration_s_},
      {"cycles", cycles_},
      {"log_records_dropped", dropped_records},
      {"distance_m", distance_m_},
      {"top_speed_mps", top_speed_mps_},
      {"stops", std::move(stops)},
      {"operator_to_vehicle_latency",
       {{"commands_accepted", commands_accepted_},
        {"to_applying_cycle", slave::ToJson(applied_latency_.Stats())},
        {"to_can_command_frame", slave::ToJson(frame_latency_.Stats())}}},
      {"imu_frame_to_vehicle_state", slave::ToJson(imu_latency_.Stats())},
      {"rejected_commands", {{"total", rejected_total}, {"by_reason", std::move(rejected)}}},
      {"commander", supervisor.commander ? WriterIdText(*supervisor.commander) : "none"},
      {"foreign_writers", std::move(foreign)},
      {"refused_arm_requests", last_.supervisor.refused_arm_count},
      {"latched_faults", fault_list(last_.supervisor.latched_faults)},
      {"faults_latched_during_run", fault_list(ever_latched_)},
      {"final_mode", ToString(last_.supervisor.mode)},
      {"final_stop_cause", ToString(last_.supervisor.stop_cause)},
      {"final_speed_mps", last_.speed_mps},
      {"can_inputs", slave::ToJson(can)}};
  return j.dump(2) + "\n";
}

}  // namespace teleop::slave

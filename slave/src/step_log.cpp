#include "step_log.hpp"

#include <chrono>
#include <cstdio>

#include "teleop/core/wall_clock.hpp"

namespace teleop::slave {
namespace {

constexpr const char* kEcuNames[kEcuCount] = {"steering", "brake", "drive", "sensor", "imu"};

void AppendPerEcu(std::string& out, std::uint32_t faults, std::uint32_t base, const char* what) {
  for (std::size_t i = 0; i < kEcuCount; ++i) {
    if ((faults & (base << i)) != 0) {
      if (!out.empty()) out += ',';
      out += what;
      out += ':';
      out += kEcuNames[i];
    }
  }
}

}  // namespace

std::string FaultNames(std::uint32_t faults) {
  std::string out;
  const auto add = [&out, faults](std::uint32_t bit, const char* name) {
    if ((faults & bit) == 0) return;
    if (!out.empty()) out += ',';
    out += name;
  };
  add(fault::kEmergencyStopCommand, "estop_command");
  add(fault::kEmergencyStopRemote, "estop_remote");
  add(fault::kEmergencyStopLocal, "estop_local");
  add(fault::kBusOff, "bus_off");
  add(fault::kSpeedInvalid, "speed_invalid");
  add(fault::kClockInvalid, "clock_invalid");
  AppendPerEcu(out, faults, fault::kFeedbackTimeoutBase, "feedback_timeout");
  AppendPerEcu(out, faults, fault::kE2eErrorsBase, "e2e");
  AppendPerEcu(out, faults, fault::kTrackingErrorBase, "tracking");
  AppendPerEcu(out, faults, fault::kEcuReportedBase, "ecu_reported");
  return out.empty() ? "none" : out;
}

StepLog::StepLog(OutputFile* csv, std::ostream& events, std::ostream& warnings,
                 std::size_t capacity)
    : csv_(csv), events_(events), warnings_(warnings), ring_(capacity) {
  if (csv_ != nullptr) {
    // The decoded signal values carry the DBC's signal names (for the cross-check with
    // candump's log decoded by independent tools), prefixed by their message.
    // unix_time_s (the wall clock, s since the epoch, to the microsecond) lines this log up
    // with the master's platform.csv in PlotJuggler.
    WriteCsv("t_s,unix_time_s,mode,stop_cause,latched_faults,applied_throttle_fraction,"
             "steering_setpoint_rad,"
             "SteeringCommand.road_wheel_angle_rad,brake_fraction,brake_cable_setpoint_m,"
             "BrakeCommand.cable_position_m,BrakeCommand.emergency_brake,DriveCommand.accelerator,"
             "speed_mps,deceleration_mps2,"
             "SteeringFeedback.road_wheel_angle_rad,SteeringFeedback.motor_current_a,"
             "BrakeFeedback.cable_position_m,BrakeFeedback.motor_current_a,"
             "DriveFeedback.motor_speed_radps,DriveFeedback.motor_current_a,"
             "BatteryStatus.voltage_v,BatteryStatus.current_a,BatteryStatus.state_of_charge,"
             "WheelSpeeds.front_left_mps,WheelSpeeds.front_right_mps,"
             "WheelSpeeds.rear_left_mps,WheelSpeeds.rear_right_mps,"
             "ImuSpecificForce.f_x_mps2,ImuSpecificForce.f_y_mps2,ImuSpecificForce.f_z_mps2,"
             "ImuAngularRate.w_x_radps,ImuAngularRate.w_y_radps,ImuAngularRate.w_z_radps,"
             "LaserRange.forward_valid,LaserRange.forward_range_m,"
             "UltrasonicRanges.front_left_range_m,UltrasonicRanges.front_right_range_m,"
             "UltrasonicRanges.rear_left_range_m,UltrasonicRanges.rear_right_range_m\n");
  }
  thread_ = std::thread([this] { Run(); });
}

StepLog::~StepLog() { Stop(); }

void StepLog::Stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (csv_ != nullptr && !csv_->TryClose()) WriteCsv({});
  events_.flush();
}

void StepLog::WriteCsv(std::string_view row) {
  if (csv_->WriteRow(row) || csv_failure_reported_) return;
  // Once, at the failure: the run goes on (the log must not stop the vehicle).
  warnings_ << "teleop-slave: warning: " << csv_->error()
            << "; the vehicle runs on, later rows are counted as lost" << std::endl;
  csv_failure_reported_ = true;
}

void StepLog::Run() {
  StepRecord r;
  for (;;) {
    bool any = false;
    while (ring_.TryPop(r)) {
      any = true;
      Write(r);
    }
    if (!any) {
      // Rows reach the file while the run goes on, and a full disk is noticed within a tick.
      if (csv_ != nullptr && !csv_->TryFlush()) WriteCsv({});
      if (stop_.load()) return;
      // The log thread may wait: it is not the loop.
      std::this_thread::sleep_for(std::chrono::milliseconds{10});
    }
  }
}

// Who commands, each writer that is ignored (once, when it first is), and the rejections by
// reason at most once a second while they grow.
void StepLog::ReportCommandPath(const SupervisorOutput& s, double t_s) {
  if (s.commander != reported_commander_) {
    events_ << "t=" << t_s << " s: commander "
            << (s.commander ? "is writer " + WriterIdText(*s.commander) : std::string{"lost"})
            << '\n' << std::flush;
    reported_commander_ = s.commander;
  }
  for (; reported_foreign_ < s.foreign_writer_count; ++reported_foreign_) {
    events_ << "t=" << t_s << " s: ignoring driver controls from writer "
            << WriterIdText(s.foreign_writers[reported_foreign_].writer)
            << ": it is not the commander\n"
            << std::flush;
  }
  const std::uint64_t total = s.RejectedTotal();
  if (total != reported_rejections_ && t_s >= next_rejection_report_s_) {
    std::string line = "t=" + std::to_string(t_s) + " s: rejected commands";
    for (std::size_t i = 0; i < kRejectionCount; ++i) {
      if (s.rejected_counts[i] == 0) continue;
      line += ' ';
      line += ToString(static_cast<Rejection>(i));
      line += '=';
      line += std::to_string(s.rejected_counts[i]);
    }
    events_ << line << '\n' << std::flush;
    reported_rejections_ = total;
    next_rejection_report_s_ = t_s + 1.0;
  }
}

void StepLog::Write(const StepRecord& record) {
  summary_.Add(record);
  const SlaveStepResult& r = record.result;
  const SupervisorOutput& s = r.supervisor;
  if (!has_previous_) origin_s_ = r.now_s;
  const double t_s = r.now_s - origin_s_;
  if (!has_previous_ || s.mode != previous_mode_ || s.stop_cause != previous_cause_ ||
      s.latched_faults != previous_faults_) {
    char line[320];
    std::snprintf(line, sizeof line,
                  "t=%.3f s: mode %s, stop cause %s, faults %s, speed %.2f m/s\n", t_s,
                  ToString(s.mode), ToString(s.stop_cause),
                  FaultNames(s.latched_faults).c_str(), r.speed_mps);
    // Flushed at once: whoever watches the run (an operator, a test) sees changes as they
    // happen.
    events_ << line << std::flush;
    has_previous_ = true;
    previous_mode_ = s.mode;
    previous_cause_ = s.stop_cause;
    previous_faults_ = s.latched_faults;
  }
  ReportCommandPath(s, t_s);
  if (csv_ == nullptr) return;
  const MeasuredVehicle& m = r.measured;
  const auto range = [](const RangeReading& reading) { return reading.valid ? reading.range_m : -1.0; };
  char unix_time[32];
  FormatUnixTime(record.unix_time, unix_time);
  char row[1400];
  std::snprintf(
      row, sizeof row,
      "%.4f,%s,%s,%s,%u,%.5f,%.5f,%.5f,%.5f,%.6f,%.6f,%d,%.5f,%.4f,%.4f,"
      "%.5f,%.3f,%.6f,%.3f,%.3f,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,"
      "%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%d,%.4f,%.4f,%.4f,%.4f,%.4f\n",
      t_s, unix_time, ToString(s.mode), ToString(s.stop_cause), s.latched_faults,
      r.applied_throttle_fraction, r.steering_setpoint_rad,
      r.commands.steering.road_wheel_angle_rad, r.brake_fraction, r.brake_cable_setpoint_m,
      r.commands.brake.cable_position_m, r.commands.brake.emergency_brake ? 1 : 0,
      r.commands.drive.accelerator, r.speed_mps, r.deceleration_mps2,
      m.steering.road_wheel_angle_rad, m.steering.motor_current_a, m.brake.cable_position_m,
      m.brake.motor_current_a, m.drive.motor_speed_radps, m.drive.motor_current_a,
      m.battery.voltage_v, m.battery.current_a, m.battery.state_of_charge,
      m.wheel_speeds.front_left_mps, m.wheel_speeds.front_right_mps, m.wheel_speeds.rear_left_mps,
      m.wheel_speeds.rear_right_mps, m.imu_specific_force.f_x_mps2, m.imu_specific_force.f_y_mps2,
      m.imu_specific_force.f_z_mps2, m.imu_angular_rate.w_x_radps, m.imu_angular_rate.w_y_radps,
      m.imu_angular_rate.w_z_radps, m.laser.forward.valid ? 1 : 0, range(m.laser.forward),
      range(m.ultrasonic.front_left), range(m.ultrasonic.front_right),
      range(m.ultrasonic.rear_left), range(m.ultrasonic.rear_right));
  WriteCsv(row);
}

}  // namespace teleop::slave

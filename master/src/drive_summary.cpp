#include "drive_summary.hpp"

#include <cstdio>
#include <ostream>
#include <string>

#include "teleop/messages/vehicle_state.hpp"

namespace teleop::master {

const char* PlatformModeName(PlatformMode mode) noexcept {
  switch (mode) {
    case PlatformMode::kOff: return "off";
    case PlatformMode::kHoming: return "homing";
    case PlatformMode::kParked: return "parked";
    case PlatformMode::kEngaged: return "engaged";
    case PlatformMode::kParking: return "parking";
  }
  return "unknown";
}

namespace {

// Each end reason's name (master_summary.json, the log) and phrase (the summary), in one table.
struct EndReasonText {
  const char* name;
  const char* phrase;
};

EndReasonText TextOf(DriveEndReason reason) noexcept {
  switch (reason) {
    case DriveEndReason::kDuration: return {"duration", "duration over"};
    case DriveEndReason::kSignal: return {"signal", "stopped by signal"};
    case DriveEndReason::kVehicleLost: return {"vehicle_lost", "vehicle lost"};
    case DriveEndReason::kFault: return {"fault", "platform fault"};
    case DriveEndReason::kHomingFailed: return {"homing_failed", "homing failed"};
  }
  return {"unknown", "unknown end"};
}

}  // namespace

const char* EndReasonName(DriveEndReason reason) noexcept { return TextOf(reason).name; }

const char* EndReasonPhrase(DriveEndReason reason) noexcept { return TextOf(reason).phrase; }

std::string FaultList(std::uint32_t faults) {
  if (faults == kFaultNone) {
    return "none";
  }
  std::string list;
  for (std::uint32_t bit = 1; bit != 0 && bit <= faults; bit <<= 1) {
    if ((faults & bit) != 0) {
      list += std::string{list.empty() ? "" : ", "} + FaultName(bit);
    }
  }
  return list;
}

void PrintDriveSummary(const DriveOptions& options, const DriveSummary& summary,
                       std::ostream& out) {
  out << "drive: vehicle " << options.vehicle_id << " on DDS domain " << options.domain_id
      << " (profile " << options.profile << "), " << EndReasonPhrase(summary.end_reason)
      << " (end reason "
      << EndReasonName(summary.end_reason) << ")\n";
  out << "  homed: " << (summary.homed ? "yes" : "no")
      << ", engaged: " << (summary.engaged ? "yes" : "no")
      << ", parked at the end: " << (summary.parked_at_end ? "yes" : "no")
      << ", latched faults: " << FaultList(summary.faults) << "\n";
  out << "  vehicle states received: " << summary.vehicle_samples << ", cue active for "
      << summary.cue_active_s << " s; platform states published: "
      << summary.platform_states_published << "; driver controls published: "
      << summary.driver_controls_published << " (SCHED_FIFO "
      << (summary.driver_realtime_priority ? "yes" : "no") << "), "
      << summary.operator_input_invalid_samples << " of them the safe stop for a lost input\n";
  out << "  cue age (vehicle -> platform, over the cycles with a fresh cue): p50 "
      << summary.cue_age_p50_s * 1e3 << " ms, p99 " << summary.cue_age_p99_s * 1e3
      << " ms, max " << summary.cue_age_max_s * 1e3 << " ms\n";
  out << "  tracking error (commanded vs encoder pose, engaged): translation RMS "
      << summary.tracking_error_rms_m * 1e3 << " mm, max " << summary.tracking_error_max_m * 1e3
      << " mm; rotation RMS " << summary.tracking_error_rms_rad * 1e3 << " mrad, max "
      << summary.tracking_error_max_rad * 1e3 << " mrad\n";
  out << "  loop: " << summary.cycles << " cycles, " << summary.overruns
      << " overruns, cycle time median " << summary.cycle_median_s * 1e6 << " us, max "
      << summary.cycle_max_s * 1e6 << " us, start lateness p99 "
      << summary.start_lateness_p99_s * 1e6 << " us; SCHED_FIFO "
      << (summary.realtime_priority ? "yes" : "no") << ", memory locked "
      << (summary.memory_locked ? "yes" : "no") << "\n";
  if (!options.out_dir.empty()) {
    out << "  run folder: " << summary.run_folder.string() << " (platform.csv, master_summary.json"
        << (!summary.plot_error.empty()      ? "; plots failed: " + summary.plot_error + ")"
            : !summary.plots_skipped.empty() ? "; plots skipped: " + summary.plots_skipped + ")"
                                             : std::string{", cue_and_pose.png, leg_lengths.png, "
                                                           "tracking_error.png)"})
        << "\n";
  }
  out << "  vehicle stops: " << summary.vehicle_stops.size();
  for (const VehicleStop& stop : summary.vehicle_stops) {
    char text[200];
    std::snprintf(text, sizeof text, "\n    at %.2f s: %s (%s) at %.2f m/s, %s%s", stop.t_s,
                  messages::ToString(stop.cause), messages::ToString(stop.mode), stop.speed_mps,
                  ToString(stop.owner), stop.after_operator ? ", after the operator's end" : "");
    out << text;
  }
  out << "\n  vehicle state gaps (none fresh for longer than --stale-after): "
      << summary.vehicle_state_gaps.size() << "; the master's emergency stop engaged "
      << summary.estop_engagements << " times, "
      << (summary.estop_engaged_at_end ? "engaged" : "released") << " at the end\n";
  // The last line says how the drive ended, for the person and for scripts.
  out << "drive: exit " << summary.verdict.status << ": " << summary.verdict.reason << "\n";
  out.flush();
}

}  // namespace teleop::master

#pragma once
// The hand-off from the slave's loop thread to its log thread: the loop pushes each cycle's
// result into a fixed ring without blocking or allocating (a full ring drops the record and
// counts it); the log thread writes the CSV, reports mode changes and accumulates the run's
// summary (run_summary.hpp).

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <thread>

#include "teleop/slave/run_summary.hpp"
#include "teleop/core/output_file.hpp"
#include "teleop/core/spsc_queue.hpp"
#include "teleop/slave/slave_controller.hpp"

namespace teleop::slave {

/// Names of the latched fault bits, e.g. "feedback_timeout:brake,e2e:steering".
[[nodiscard]] std::string FaultNames(std::uint32_t faults);

/// The log thread: CSV rows to `csv` (if any), mode changes to `events`. A CSV that fails (a
/// full disk) never stops the vehicle: the log says so once on `warnings`, writes no more rows
/// and counts them (csv->lost_rows()).
class StepLog {
 public:
  StepLog(OutputFile* csv, std::ostream& events, std::ostream& warnings,
          std::size_t capacity = 8192);
  ~StepLog();
  StepLog(const StepLog&) = delete;
  StepLog& operator=(const StepLog&) = delete;

  /// From the loop thread, with the loop's clock read before and after the step (s) and the
  /// wall clock. Real-time safe.
  void Push(const SlaveStepResult& result, double step_start_s, double step_end_s,
            std::chrono::nanoseconds unix_time) noexcept {
    if (!ring_.TryPush(StepRecord{result, step_start_s, step_end_s, unix_time})) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  /// Writes what is left, joins the thread and closes the CSV (csv->failed() says whether
  /// all of it was written).
  void Stop();
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(); }
  /// The loop time of the first record (times in the log count from it); read after Stop().
  [[nodiscard]] double origin_s() const noexcept { return origin_s_; }
  /// The run's summary over every record written; read after Stop().
  [[nodiscard]] const RunSummary& summary() const noexcept { return summary_; }

 private:
  void Run();
  void Write(const StepRecord& record);
  void ReportCommandPath(const SupervisorOutput& s, double t_s);

  void WriteCsv(std::string_view row);

  OutputFile* csv_;
  std::ostream& events_;
  std::ostream& warnings_;
  bool csv_failure_reported_ = false;
  SpscQueue<StepRecord> ring_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> dropped_{0};
  bool has_previous_ = false;
  double origin_s_ = 0.0;
  messages::SupervisorMode previous_mode_ = messages::SupervisorMode::kStandby;
  messages::StopCause previous_cause_ = messages::StopCause::kNone;
  std::uint32_t previous_faults_ = 0;
  std::optional<WriterId> reported_commander_;
  std::size_t reported_foreign_ = 0;
  std::uint64_t reported_rejections_ = 0;
  double next_rejection_report_s_ = 0.0;
  RunSummary summary_;
  std::thread thread_;
};

}  // namespace teleop::slave

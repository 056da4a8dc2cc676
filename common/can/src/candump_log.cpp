#include "teleop/can/candump_log.hpp"

#include <array>
#include <atomic>
#include <cstdio>
#include <optional>
#include <thread>

#include "teleop/core/output_file.hpp"
#include "teleop/core/spsc_queue.hpp"
#include "teleop/core/wall_clock.hpp"

namespace teleop::can {

std::string CandumpLogLine(const CanFrame& frame, std::string_view interface_name,
                           std::chrono::nanoseconds unix_time, bool remote) {
  // candump pads the seconds to ten digits.
  std::array<char, 32> stamp{};
  const std::size_t length = FormatUnixTime(unix_time, stamp);
  std::string line = "(";
  line.append(length < 17 ? 17 - length : 0, '0');
  line.append(stamp.data(), length);
  line += ") ";
  line += interface_name;
  line += ' ';
  if (!remote) {
    line += ToCandumpString(frame);
    return line;
  }
  // candump prints a remote frame's id, 'R' and the requested DLC (when not zero), no data.
  CanFrame id_only = frame;
  id_only.dlc = 0;
  line += ToCandumpString(id_only);
  line += 'R';
  if (frame.dlc > 0 && frame.dlc <= CanFrame::kMaxDlc) {
    line += static_cast<char>('0' + frame.dlc);
  }
  return line;
}

std::chrono::nanoseconds SystemWallClock() noexcept { return UnixTimeNow(); }

namespace {

struct Stamped {
  CanFrame frame;
  std::chrono::nanoseconds unix_time{0};
};

}  // namespace

// Sent and received frames come through two queues, as a port's Send and Receive may run on
// two threads and each queue has one producer; the writer merges them in time order.
struct CandumpLog::Impl {
  Impl(const std::filesystem::path& file_path, std::string interface, std::size_t capacity,
       WallClock wall_clock, std::ostream* warnings_stream)
      : path(file_path),
        interface_name(std::move(interface)),
        clock(wall_clock),
        warnings(warnings_stream),
        sent(capacity),
        received(capacity) {}

  std::filesystem::path path;
  std::string interface_name;
  WallClock clock;
  std::ostream* warnings;
  SpscQueue<Stamped> sent;
  SpscQueue<Stamped> received;
  std::optional<OutputFile> file;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> dropped{0};
  std::atomic<std::uint64_t> given{0};  // lines handed to the file
  std::atomic<bool> ok{true};
  std::thread thread;

  void Write(const Stamped& item) {
    given.fetch_add(1, std::memory_order_relaxed);
    if (!file->WriteRow(CandumpLogLine(item.frame, interface_name, item.unix_time) + '\n')) {
      Failed();
    }
  }

  // Once, at the failure: the bus runs on without its log.
  void Failed() {
    if (!ok.exchange(false) || warnings == nullptr) return;
    *warnings << "warning: " << file->error() << "; the CAN log stops, later frames are "
              << "counted as lost" << std::endl;
  }

  // A frame is queued just after its Send or Receive returns, so once a held frame is this old
  // no older frame can still arrive on the other queue (a received frame's kernel stamp may
  // precede its Receive by the time it waited in the socket, well under this).
  static constexpr std::chrono::milliseconds kHoldBack{50};

  void Run() {
    std::optional<Stamped> next_sent;
    std::optional<Stamped> next_received;
    for (;;) {
      const bool stopping = stop.load();
      Stamped item;
      if (!next_sent && sent.TryPop(item)) next_sent = item;
      if (!next_received && received.TryPop(item)) next_received = item;
      if (next_sent && next_received) {
        std::optional<Stamped>& older =
            next_sent->unix_time <= next_received->unix_time ? next_sent : next_received;
        Write(*older);
        older.reset();
        continue;
      }
      if (next_sent || next_received) {
        // One queue is empty for now: its next frame may still be older than the held one.
        std::optional<Stamped>& only = next_sent ? next_sent : next_received;
        if (stopping || clock() - only->unix_time > kHoldBack) {
          Write(*only);
          only.reset();
        } else {
          std::this_thread::sleep_for(std::chrono::milliseconds{1});
        }
        continue;
      }
      if (stopping) break;
      if (!file->TryFlush()) Failed();
      // The writer may wait: it is not the loop.
      std::this_thread::sleep_for(std::chrono::milliseconds{10});
    }
    if (!file->TryClose()) Failed();
  }
};

CandumpLog::CandumpLog(const std::filesystem::path& path, std::string interface_name,
                       std::size_t capacity, WallClock clock, std::ostream* warnings)
    : impl_(std::make_unique<Impl>(path, std::move(interface_name), capacity, clock, warnings)) {
  try {
    impl_->file.emplace(path, "the CAN log");
  } catch (const SetupError& error) {
    throw CanSetupError(error.what());
  }
  impl_->thread = std::thread([this] { impl_->Run(); });
}

CandumpLog::~CandumpLog() { Stop(); }

void CandumpLog::Record(Direction direction, const CanFrame& frame,
                        std::chrono::nanoseconds unix_time) noexcept {
  SpscQueue<Stamped>& queue = direction == Direction::kSent ? impl_->sent : impl_->received;
  if (!queue.TryPush(Stamped{frame, unix_time})) {
    impl_->dropped.fetch_add(1, std::memory_order_relaxed);
  }
}

std::chrono::nanoseconds CandumpLog::Now() const noexcept { return impl_->clock(); }

void CandumpLog::Stop() {
  impl_->stop.store(true);
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::uint64_t CandumpLog::written() const noexcept {
  return impl_->given.load() - (impl_->ok.load() ? 0 : impl_->file->lost_rows());
}
std::uint64_t CandumpLog::dropped() const noexcept { return impl_->dropped.load(); }
bool CandumpLog::ok() const noexcept { return impl_->ok.load(); }
std::uint64_t CandumpLog::lost() const noexcept { return impl_->file->lost_rows(); }
std::string CandumpLog::error() const { return impl_->file->error(); }
const std::filesystem::path& CandumpLog::path() const noexcept { return impl_->path; }

LoggingCanPort::LoggingCanPort(CanPort& inner, CandumpLog& log,
                               bool received_frames_carry_unix_time)
    : inner_(inner), log_(log), received_frames_carry_unix_time_(received_frames_carry_unix_time) {}

CanStatus LoggingCanPort::Send(const CanFrame& frame) noexcept {
  const CanStatus status = inner_.Send(frame);
  if (status == CanStatus::kOk) log_.Record(CandumpLog::Direction::kSent, frame, log_.Now());
  return status;
}

CanStatus LoggingCanPort::Receive(CanFrame& frame, std::chrono::nanoseconds timeout) noexcept {
  const CanStatus status = inner_.Receive(frame, timeout);
  if (status == CanStatus::kOk) {
    const bool kernel_stamp = received_frames_carry_unix_time_ && frame.receive_time.count() != 0;
    log_.Record(CandumpLog::Direction::kReceived, frame,
                kernel_stamp ? frame.receive_time : log_.Now());
  }
  return status;
}

CanStatus LoggingCanPort::SetReceiveFilters(std::span<const CanFilter> filters) noexcept {
  return inner_.SetReceiveFilters(filters);
}
CanBusState LoggingCanPort::bus_state() const noexcept { return inner_.bus_state(); }
CanPortCounters LoggingCanPort::counters() const noexcept { return inner_.counters(); }
int LoggingCanPort::last_errno() const noexcept { return inner_.last_errno(); }
std::string_view LoggingCanPort::name() const noexcept { return inner_.name(); }

}  // namespace teleop::can

#pragma once
/// @file
/// Every frame of a bus in candump's log format (`candump -l`), which `canplayer` replays and
/// CAN tools (SavvyCAN, cantools, python-can) read with deploy/can/vehicle.dbc:
///
///     (1734541234.567890) can0 123#DEADBEEF
///
/// The loop thread hands frames over through a bounded queue (never blocking, never
/// allocating; a full queue drops the frame and counts it); a thread of the log's own writes
/// the file.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>

#include "teleop/can/can_frame.hpp"
#include "teleop/can/can_port.hpp"

namespace teleop::can {

/// One line of candump's log format without its newline: the Unix time in seconds with six
/// decimals in parentheses (ten digits before the point, as candump pads them), the interface,
/// the frame as "ID#DATA" (3 hex digits for an 11-bit id, 8 for a 29-bit one, upper-case data
/// bytes, none for DLC 0), or "ID#R" for a remote frame, followed by its DLC when not zero.
/// Allocates: for the log thread and tests, not the loop.
[[nodiscard]] std::string CandumpLogLine(const CanFrame& frame, std::string_view interface_name,
                                         std::chrono::nanoseconds unix_time,
                                         bool remote = false);

/// The wall clock the log stamps frames with (CLOCK_REALTIME, nanoseconds since the epoch).
using WallClock = std::chrono::nanoseconds (*)() noexcept;
[[nodiscard]] std::chrono::nanoseconds SystemWallClock() noexcept;

/// Writes the frames it is given to a file in candump's log format.
class CandumpLog {
 public:
  /// Creates `path` (the caller picks a fresh name) and starts the writer thread. Throws
  /// CanSetupError naming the file and the reason when it cannot be created. A write that
  /// fails later (a full disk) stops the writing, is said once on `warnings` (when given) and
  /// the frames after it are counted in lost().
  CandumpLog(const std::filesystem::path& path, std::string interface_name,
             std::size_t capacity = 16384, WallClock clock = &SystemWallClock,
             std::ostream* warnings = nullptr);
  ~CandumpLog();
  CandumpLog(const CandumpLog&) = delete;
  CandumpLog& operator=(const CandumpLog&) = delete;

  enum class Direction : std::uint8_t { kSent, kReceived };
  /// Queues `frame`, stamped `unix_time`. Real-time safe; drops (and counts) when full. One
  /// thread may record sent frames and another received ones (a port's Send and Receive).
  void Record(Direction direction, const CanFrame& frame,
              std::chrono::nanoseconds unix_time) noexcept;
  /// The log's clock, now. Real-time safe.
  [[nodiscard]] std::chrono::nanoseconds Now() const noexcept;
  /// Writes what is queued, flushes and joins the writer. Idempotent.
  void Stop();

  /// Frames in the file (while it runs: handed to it); exact after Stop().
  [[nodiscard]] std::uint64_t written() const noexcept;
  /// Frames lost to a full queue.
  [[nodiscard]] std::uint64_t dropped() const noexcept;
  /// False once a write to the file failed (a full disk): the lines after it are lost.
  [[nodiscard]] bool ok() const noexcept;
  /// Frames lost to a failed write; read after Stop().
  [[nodiscard]] std::uint64_t lost() const noexcept;
  /// The failure's sentence (path and reason), or ""; read after Stop().
  [[nodiscard]] std::string error() const;
  [[nodiscard]] const std::filesystem::path& path() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A port that passes everything through to `inner` and records each frame sent or received
/// successfully into `log`. Received frames keep the time their port stamped them with when
/// `received_frames_carry_unix_time` (SocketCAN's kernel stamps, the stamps candump prints);
/// otherwise, and for every sent frame, the log's clock stamps them.
class LoggingCanPort final : public CanPort {
 public:
  LoggingCanPort(CanPort& inner, CandumpLog& log, bool received_frames_carry_unix_time);

  CanStatus Send(const CanFrame& frame) noexcept override;
  CanStatus Receive(CanFrame& frame, std::chrono::nanoseconds timeout) noexcept override;
  CanStatus SetReceiveFilters(std::span<const CanFilter> filters) noexcept override;
  [[nodiscard]] CanBusState bus_state() const noexcept override;
  [[nodiscard]] CanPortCounters counters() const noexcept override;
  [[nodiscard]] int last_errno() const noexcept override;
  [[nodiscard]] std::string_view name() const noexcept override;

 private:
  CanPort& inner_;
  CandumpLog& log_;
  bool received_frames_carry_unix_time_;
};

}  // namespace teleop::can

#pragma once
/// @file
/// OutputFile: every file the project writes (CSV logs, summaries, plot scripts, recordings,
/// generated files) goes through one of these, so that a file that cannot be created, a write
/// that fails (a full disk, `/dev/full`) and a close that fails are each noticed when they
/// happen and reported with the file's path and the system's reason.
///
/// Two kinds of writer use it:
/// - an output whose loss ends the command: Write(), Check() and Close() throw OutputError;
///   the command's main() turns it into exit status kExitOutputFailed;
/// - a log that must not stop a running vehicle or platform: WriteRow() never throws; after
///   the first failure the log stops writing, counts every row it could not keep
///   (lost_rows()), and the caller says so once and exits kExitOutputFailed at the end.
///
/// Not for the real-time loop: writes may block in the kernel. Move-only owner of its
/// descriptor.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "teleop/core/setup_error.hpp"

namespace teleop {

/// Every binary's exit status when an output failed while it was written or closed (a full
/// disk, a closed standard output). An output that cannot be created before the work starts
/// is a bad setup instead (SetupError, exit status kExitSetupError).
inline constexpr int kExitOutputFailed = 6;

/// A write, flush or close of an output failed: what() names the file, the output and the
/// system's reason ("writing out/drive.csv (--log) failed: No space left on device").
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputFile {
 public:
  enum class Create : std::uint8_t {
    kReplace,    ///< a regular file there is truncated; a device or FIFO is written as it is
    kExclusive,  ///< the file must not exist (O_EXCL): a recording is never overwritten
  };

  /// Creates `path` for writing. `what` names the output in messages (an option such as
  /// "--log", or "plots.gp"). Throws SetupError "cannot create PATH (WHAT): REASON" (a bad
  /// setup: call it before the work starts where the work can be lost).
  OutputFile(std::filesystem::path path, std::string what, Create create = Create::kReplace);
  /// Closes the file; a failure here is lost (call Close() or TryClose() to see it).
  ~OutputFile();
  OutputFile(OutputFile&&) noexcept;
  OutputFile& operator=(OutputFile&&) noexcept;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// A buffered stream over the file for formatted output. A failed write latches failed();
  /// call Check() (or Close()) to turn it into an OutputError.
  [[nodiscard]] std::ostream& stream() noexcept;
  /// Appends `text`; throws OutputError at the first failure.
  void Write(std::string_view text);
  /// Throws OutputError when a write has failed.
  void Check() const;
  /// Flushes what is buffered to the kernel; throws OutputError on failure.
  void Flush();
  /// Flushes, syncs a regular file to its device (fsync) and closes; throws OutputError.
  /// Does nothing on a closed file.
  void Close();

  /// For a log that must not stop the run: appends `row` (one or more whole lines) and never
  /// throws. False once the file has failed: the row is counted in lost_rows().
  bool WriteRow(std::string_view row) noexcept;
  /// Flush() without throwing: false once the file has failed.
  bool TryFlush() noexcept;
  /// Close() without throwing: false when the file failed, now or before.
  bool TryClose() noexcept;

  /// Whether a write, flush or close has failed.
  [[nodiscard]] bool failed() const noexcept;
  /// The first failure's sentence (path, output, reason), or "".
  [[nodiscard]] const std::string& error() const noexcept;
  /// Lines given to the file that are not in it: the lines of a write that failed and of
  /// every write after it.
  [[nodiscard]] std::uint64_t lost_rows() const noexcept;
  [[nodiscard]] const std::filesystem::path& path() const noexcept;

 private:
  class Buffer;
  std::unique_ptr<Buffer> buffer_;
  std::unique_ptr<std::ostream> stream_;
};

/// Flushes standard output (std::cout and C's stdout) and throws OutputError "writing
/// standard output failed: REASON" when anything written to it was lost (`> /dev/full`, a
/// closed pipe). Call it before a command that prints its answer returns 0.
void CheckStandardOutput();

}  // namespace teleop

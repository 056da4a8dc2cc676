#include "teleop/core/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <streambuf>
#include <utility>
#include <vector>

#include "teleop/core/unique_fd.hpp"

namespace teleop {

// The stream's buffer over the descriptor: collects bytes, hands them to write(2) when full or
// flushed, and latches the first failure with its sentence.
class OutputFile::Buffer final : public std::streambuf {
 public:
  Buffer(std::filesystem::path path, std::string what, UniqueFd fd, bool regular)
      : path_(std::move(path)),
        what_(std::move(what)),
        fd_(std::move(fd)),
        regular_(regular),
        data_(kSize) {
    setp(data_.data(), data_.data() + data_.size());
  }

  // Hands the buffered bytes to the kernel; false once failed.
  bool Drain() noexcept {
    const char* next = pbase();
    const char* const end = pptr();
    if (failed_) {
      lost_rows_ += static_cast<std::uint64_t>(std::count(next, end, '\n'));
      setp(data_.data(), data_.data() + data_.size());
      return false;
    }
    while (next < end) {
      const ssize_t n = ::write(fd_.get(), next, static_cast<std::size_t>(end - next));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        Fail("writing", n < 0 ? errno : ENOSPC);
        lost_rows_ += static_cast<std::uint64_t>(std::count(next, end, '\n'));
        break;
      }
      next += n;
    }
    setp(data_.data(), data_.data() + data_.size());
    return !failed_;
  }

  bool CloseFile() noexcept {
    if (!fd_.valid()) return !failed_;
    Drain();
    if (!failed_ && regular_ && ::fsync(fd_.get()) != 0 && errno != EINVAL) {
      Fail("writing", errno);
    }
    const int error = fd_.Close();
    if (error != 0) Fail("closing", error);
    return !failed_;
  }

  void Fail(const char* action, int error) noexcept {
    if (failed_) return;
    failed_ = true;
    try {
      error_ = std::string{action} + " " + path_.string() + " (" + what_ + ") failed: " +
               std::strerror(error);
    } catch (...) {
      // Out of memory for the sentence: failed() still says so.
    }
  }

  void CountLost(std::string_view text) noexcept {
    lost_rows_ += static_cast<std::uint64_t>(std::count(text.begin(), text.end(), '\n'));
  }

  [[nodiscard]] bool open() const noexcept { return fd_.valid(); }
  [[nodiscard]] bool failed() const noexcept { return failed_; }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }
  [[nodiscard]] std::uint64_t lost_rows() const noexcept { return lost_rows_; }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 protected:
  int_type overflow(int_type c) override {
    Drain();
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
    return c;
  }
  // A failed file keeps accepting bytes (and counting their lines as lost): the stream's
  // user checks failed() where it matters instead of every insertion.
  int sync() override {
    Drain();
    return 0;
  }

 private:
  static constexpr std::size_t kSize = 64 * 1024;
  std::filesystem::path path_;
  std::string what_;
  UniqueFd fd_;
  bool regular_;
  std::vector<char> data_;
  bool failed_ = false;
  std::string error_;
  std::uint64_t lost_rows_ = 0;
};

OutputFile::OutputFile(std::filesystem::path path, std::string what, Create create) {
  int flags = O_WRONLY | O_CREAT | O_CLOEXEC;
  flags |= create == Create::kExclusive ? O_EXCL : O_TRUNC;
  int fd = -1;
  do {
    fd = ::open(path.c_str(), flags, 0666);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) {
    throw SetupError("cannot create " + path.string() + " (" + what +
                     "): " + std::strerror(errno));
  }
  UniqueFd owned{fd};
  struct stat info {};
  const bool regular = ::fstat(owned.get(), &info) == 0 && S_ISREG(info.st_mode);
  buffer_ = std::make_unique<Buffer>(std::move(path), std::move(what), std::move(owned), regular);
  stream_ = std::make_unique<std::ostream>(buffer_.get());
}

OutputFile::~OutputFile() {
  if (buffer_) buffer_->CloseFile();
}

OutputFile::OutputFile(OutputFile&&) noexcept = default;

OutputFile& OutputFile::operator=(OutputFile&& other) noexcept {
  if (this != &other) {
    if (buffer_) buffer_->CloseFile();
    buffer_ = std::move(other.buffer_);
    stream_ = std::move(other.stream_);
  }
  return *this;
}

std::ostream& OutputFile::stream() noexcept { return *stream_; }

void OutputFile::Write(std::string_view text) {
  WriteRow(text);
  Check();
}

void OutputFile::Check() const {
  if (buffer_->failed()) throw OutputError(buffer_->error());
}

void OutputFile::Flush() {
  TryFlush();
  Check();
}

void OutputFile::Close() {
  TryClose();
  Check();
}

bool OutputFile::WriteRow(std::string_view row) noexcept {
  if (buffer_->failed() || !buffer_->open()) {
    buffer_->CountLost(row);
    return false;
  }
  // sputn hands whole buffers to the kernel as they fill; a failure latches in the buffer.
  buffer_->sputn(row.data(), static_cast<std::streamsize>(row.size()));
  return !buffer_->failed();
}

bool OutputFile::TryFlush() noexcept { return buffer_->open() ? buffer_->Drain() : !failed(); }

bool OutputFile::TryClose() noexcept { return buffer_->CloseFile(); }

bool OutputFile::failed() const noexcept { return buffer_->failed(); }
const std::string& OutputFile::error() const noexcept { return buffer_->error(); }
std::uint64_t OutputFile::lost_rows() const noexcept { return buffer_->lost_rows(); }
const std::filesystem::path& OutputFile::path() const noexcept { return buffer_->path(); }

void CheckStandardOutput() {
  errno = 0;
  std::cout.flush();
  const bool stream_failed = !std::cout.good();
  const int flush_result = std::fflush(stdout);
  int error = errno;
  const bool lost = stream_failed || flush_result != 0 || std::ferror(stdout) != 0;
  if (lost && error == 0) {
    // The write that failed came earlier and its reason is gone: one byte more, to an output
    // that has lost some already, finds it out (a full device, a closed pipe).
    if (::write(STDOUT_FILENO, "\n", 1) < 0) error = errno;
  }
  if (lost) {
    throw OutputError(std::string{"writing standard output failed: "} +
                      (error != 0 ? std::strerror(error) : "a write was lost"));
  }
}

}  // namespace teleop

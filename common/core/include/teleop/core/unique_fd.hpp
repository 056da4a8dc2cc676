#pragma once
/// @file
/// UniqueFd: a POSIX file descriptor with one owner, closed once, in its destructor at the
/// latest (STYLE.md point 11). Move-only; a moved-from or default-constructed UniqueFd holds
/// no descriptor (-1). Every member is noexcept and allocation-free, so a loop may own and
/// use one.
///
/// Two rules for the descriptors it owns:
/// - Open them close-on-exec (O_CLOEXEC, SOCK_CLOEXEC, pipe2(O_CLOEXEC)). The master spawns
///   helper programs (gnuplot); a descriptor without the flag would stay open in the child
///   after this owner closed it, keeping a wheel, a CAN socket or a pipe's end alive.
/// - close(2) is never retried. On Linux the descriptor is released even when close fails
///   with EINTR, so a retry could close a descriptor another thread has just been given.

#include <unistd.h>

#include <cerrno>
#include <utility>

namespace teleop {

class UniqueFd {
 public:
  UniqueFd() noexcept = default;
  /// Takes ownership of `fd` (-1: none).
  explicit UniqueFd(int fd) noexcept : fd_{fd} {}
  UniqueFd(UniqueFd&& other) noexcept : fd_{std::exchange(other.fd_, -1)} {}
  UniqueFd& operator=(UniqueFd&& other) noexcept {
    if (this != &other) {
      Reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd() { Reset(); }

  /// The descriptor, still owned by this object (-1 when none).
  [[nodiscard]] int get() const noexcept { return fd_; }
  [[nodiscard]] bool valid() const noexcept { return fd_ >= 0; }
  /// Closes the descriptor held, if any, ignoring what close(2) reports.
  void Reset() noexcept { static_cast<void>(Close()); }
  /// Closes the descriptor held, if any: 0, or the errno close(2) reported (EIO, ENOSPC,
  /// EDQUOT: data written earlier may be lost). EINTR counts as closed (0). The object
  /// holds no descriptor afterwards either way.
  [[nodiscard]] int Close() noexcept {
    if (fd_ < 0) return 0;
    const int error = ::close(std::exchange(fd_, -1)) == 0 ? 0 : errno;
    return error == EINTR ? 0 : error;
  }
  /// Gives up ownership without closing.
  [[nodiscard]] int Release() noexcept { return std::exchange(fd_, -1); }

 private:
  int fd_ = -1;
};

}  // namespace teleop

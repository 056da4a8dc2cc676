#pragma once
// For the tests of the operator's evdev input: a FIFO that
// stands in for an /dev/input/event* node (EvdevOperatorInput opens it by path and reads
// `struct input_event` records from it as from a real node; with the raw ranges given in the
// mapping it needs no ioctl).

#include <fcntl.h>
#include <linux/input.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include "scratch_dir.hpp"
#include "input_events.hpp"
#include "teleop/core/unique_fd.hpp"

namespace teleop::master::hw::test_support {

namespace fs = std::filesystem;

// The writing end of a FIFO that stands in for an evdev node. It is opened O_RDWR so that it
// never blocks and the reader never sees end of file until Unplug() closes it.
class FakeDevice {
 public:
  explicit FakeDevice(fs::path path) : path_{std::move(path)} {
    if (::mkfifo(path_.c_str(), 0600) != 0) throw std::runtime_error("mkfifo failed");
    Plug();
  }
  ~FakeDevice() { Unplug(); }
  FakeDevice(const FakeDevice&) = delete;
  FakeDevice& operator=(const FakeDevice&) = delete;

  void Plug() {
    fd_ = UniqueFd{::open(path_.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC)};
    if (!fd_.valid()) throw std::runtime_error("cannot open the FIFO");
  }
  void Unplug() { fd_.Reset(); }
  void Event(std::uint16_t type, std::uint16_t code, std::int32_t value) {
    const input_event event = InputEvent(type, code, value);
    Write(&event, sizeof event);
  }
  void Abs(std::uint16_t code, std::int32_t value) { Event(EV_ABS, code, value); }
  void Key(std::uint16_t code, std::int32_t value) { Event(EV_KEY, code, value); }
  void Syn() { Event(EV_SYN, SYN_REPORT, 0); }
  void Press(std::uint16_t code) {
    Key(code, 1);
    Syn();
  }
  void Release(std::uint16_t code) {
    Key(code, 0);
    Syn();
  }
  void Write(const void* data, std::size_t size) {
    ASSERT_EQ(::write(fd_.get(), data, size), static_cast<ssize_t>(size));
  }
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  UniqueFd fd_;
};

}  // namespace teleop::master::hw::test_support

#pragma once
// A fake IIO sysfs tree in a temporary folder, for the tests of IioPotentiometers: six
// ADC121C-like devices iio:device0..5 named "0-0050".."0-0055" (as the kernel's ti-adc081c
// names them after bus and address), each with in_voltage_raw. The reader opens the files once
// and pread()s them, so rewriting a file in place is a new conversion result.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scratch_dir.hpp"
#include "fake_input_device.hpp"

namespace teleop::master::hw::test_support {

inline void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out{path, std::ios::trunc};
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

class FakeIio {
 public:
  FakeIio() {
    for (int i = 0; i < 6; ++i) {
      fs::create_directories(Device(i));
      WriteFile(Device(i) / "name", "0-005" + std::to_string(i) + "\n");
      SetRaw(i, 2048);
    }
  }
  [[nodiscard]] fs::path root() const { return dir_.Path(); }
  [[nodiscard]] fs::path Device(int i) const {
    return dir_.Path() / ("iio:device" + std::to_string(i));
  }
  void SetRaw(int i, long raw, const std::string& channel = "in_voltage_raw") const {
    WriteFile(Device(i) / channel, std::to_string(raw) + "\n");
  }

 private:
  test::ScratchDir dir_{"teleop_iio"};
};

}  // namespace teleop::master::hw::test_support

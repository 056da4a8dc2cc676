// The evdev event mapper (master/hw: EvdevOperatorInput) on a stream of input events from a
// pipe, the way it reads a device node: wheel, pedals and buttons of one device.
//   byte 0: the configuration: bits 0..2 invert steering, throttle, brake; bits 3..4 the raw
//           range (0..1023, -32768..32767, the whole int32 range, or none: the range must
//           come from the device, which a pipe cannot report); bits 5..6 the dead zone
//   then 8-byte records, one event each:
//     byte 0: bits 0..1 the type (EV_SYN, EV_KEY, EV_ABS, or bits 2..7 as a raw type);
//             bit 7 a Poll after this event
//     byte 1: the code: below 16, the n-th configured code of that type; else the raw code
//             (with byte 2 as its high byte)
//     bytes 4..7: the value (int32)
// Checked: while the device is open every Poll gives controls within the DriverControls
// ranges; after the writer closes the pipe the device is lost.

#include <fcntl.h>
#include <signal.h>
#include <linux/input-event-codes.h>
#include <linux/input.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "teleop/core/demand.hpp"
#include "teleop/master/hw/operator_input.hpp"

namespace {

using teleop::master::hw::ButtonConfig;
using teleop::master::hw::EvdevOperatorInput;
using teleop::master::hw::InputFault;
using teleop::master::hw::InputResult;
using teleop::master::hw::OperatorInputConfig;

constexpr std::size_t kRecordSize = 8;
constexpr std::array<std::uint16_t, 3> kAxisCodes{ABS_X, ABS_Y, ABS_Z};
constexpr std::array<std::uint16_t, 10> kButtonCodes{
    BTN_TRIGGER, BTN_THUMB, BTN_THUMB2, BTN_TOP, BTN_TOP2, BTN_PINKIE,
    BTN_BASE,    BTN_BASE2, BTN_BASE3,  BTN_BASE4};
constexpr std::array<std::uint16_t, 2> kSynCodes{SYN_REPORT, SYN_DROPPED};

// A pipe whose ends close themselves.
class Pipe {
 public:
  Pipe() { TELEOP_DEMAND(::pipe2(fds_.data(), O_CLOEXEC) == 0, "cannot make a pipe"); }
  ~Pipe() {
    CloseRead();
    CloseWrite();
  }
  Pipe(const Pipe&) = delete;
  Pipe& operator=(const Pipe&) = delete;
  [[nodiscard]] int read_fd() const noexcept { return fds_[0]; }
  [[nodiscard]] int write_fd() const noexcept { return fds_[1]; }
  void CloseRead() noexcept { Close(fds_[0]); }
  void CloseWrite() noexcept { Close(fds_[1]); }

 private:
  static void Close(int& fd) noexcept {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
  std::array<int, 2> fds_{-1, -1};
};

OperatorInputConfig ConfigOf(std::uint8_t flags, int read_fd) {
  OperatorInputConfig config;
  config.devices.push_back({"/proc/self/fd/" + std::to_string(read_fd), ""});
  config.max_road_wheel_angle_rad = 0.5;
  config.reopen_interval_s = 1e9;  // a lost pipe stays lost
  std::array<teleop::master::hw::AxisConfig*, 3> axes{&config.steering, &config.throttle,
                                                      &config.brake};
  constexpr std::array<double, 4> kDeadZones{0.0, 0.05, 0.25, 0.49};
  for (std::size_t i = 0; i < axes.size(); ++i) {
    auto& axis = *axes[i];
    axis.code = kAxisCodes[i];
    axis.inverted = (flags & (1U << i)) != 0;
    axis.dead_zone_fraction = kDeadZones[(flags >> 5U) & 0x3U];
    switch ((flags >> 3U) & 0x3U) {
      case 0: axis.raw_min = 0; axis.raw_max = 1023; break;
      case 1: axis.raw_min = -32768; axis.raw_max = 32767; break;
      case 2:
        axis.raw_min = std::numeric_limits<std::int32_t>::min();
        axis.raw_max = std::numeric_limits<std::int32_t>::max();
        break;
      default: break;  // from the device
    }
  }
  const auto button = [](std::size_t i) { return ButtonConfig{0, kButtonCodes[i]}; };
  config.enable = button(0);
  config.emergency_stop = button(1);
  config.emergency_stop_clear = button(2);
  config.reset = button(3);
  config.gear_up = button(4);
  config.gear_down = button(5);
  config.gear_park = button(6);
  config.gear_reverse = button(7);
  config.gear_neutral = button(8);
  config.gear_drive = button(9);
  return config;
}

input_event EventOf(const std::uint8_t* record) {
  input_event event{};
  const unsigned kind = record[0] & 0x3U;
  const bool table = record[1] < 16;
  const auto raw_code = static_cast<std::uint16_t>(record[1] | (record[2] << 8U));
  switch (kind) {
    case 0:
      event.type = EV_SYN;
      event.code = table ? kSynCodes[record[1] % kSynCodes.size()] : raw_code;
      break;
    case 1:
      event.type = EV_KEY;
      event.code = table ? kButtonCodes[record[1] % kButtonCodes.size()] : raw_code;
      break;
    case 2:
      event.type = EV_ABS;
      event.code = table ? kAxisCodes[record[1] % kAxisCodes.size()] : raw_code;
      break;
    default:
      event.type = static_cast<std::uint16_t>(record[0] >> 2U);
      event.code = raw_code;
      break;
  }
  std::memcpy(&event.value, record + 4, sizeof event.value);
  return event;
}

void CheckControls(const InputResult& result, double max_angle_rad) {
  if (!result) return;
  const auto& c = *result;
  TELEOP_DEMAND(std::isfinite(c.throttle_fraction) && c.throttle_fraction >= 0.0 &&
                    c.throttle_fraction <= 1.0,
                "throttle outside [0, 1]");
  TELEOP_DEMAND(std::isfinite(c.brake_fraction) && c.brake_fraction >= 0.0 &&
                    c.brake_fraction <= 1.0,
                "brake outside [0, 1]");
  TELEOP_DEMAND(std::isfinite(c.steering_angle_rad) &&
                    std::abs(c.steering_angle_rad) <= max_angle_rad,
                "steering beyond full lock");
  const auto gear = static_cast<int>(c.gear);
  TELEOP_DEMAND(gear >= 0 && gear <= static_cast<int>(teleop::messages::Gear::kDrive),
                "gear outside the enumeration");
}

// Inputs longer than this are skipped: their events would not fit in the pipe at once.
constexpr std::size_t kMaxInputSize = 16384;

}  // namespace

// A device that failed to open closes the pipe's last reader: writing then must not kill us.
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  ::signal(SIGPIPE, SIG_IGN);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0 || size > kMaxInputSize) return 0;
  Pipe pipe;
  const OperatorInputConfig config = ConfigOf(data[0], pipe.read_fd());
  const double max_angle_rad = config.max_road_wheel_angle_rad;
  double now_s = 0.0;
  EvdevOperatorInput input{config, now_s};
  pipe.CloseRead();  // the input holds its own descriptor of the pipe

  std::vector<input_event> pending;
  const auto deliver = [&] {
    if (!pending.empty() && input.DeviceStatus(0).open) {
      const auto bytes = static_cast<ssize_t>(pending.size() * sizeof(input_event));
      // The pipe holds far more than the largest input (-max_len) gives.
      TELEOP_DEMAND(::write(pipe.write_fd(), pending.data(), static_cast<std::size_t>(bytes)) ==
                        bytes,
                    "the pipe took fewer bytes");
    }
    pending.clear();
    now_s += 0.01;
    CheckControls(input.Poll(now_s), max_angle_rad);
  };
  for (std::size_t at = 1; at + kRecordSize <= size; at += kRecordSize) {
    pending.push_back(EventOf(data + at));
    if ((data[at] & 0x80U) != 0) deliver();
  }
  deliver();
  // Drains what is left (at most one batch of reads per Poll), then loses the device.
  for (int i = 0; i < 16; ++i) deliver();
  pipe.CloseWrite();
  now_s += 0.01;
  const InputResult lost = input.Poll(now_s);
  TELEOP_DEMAND(!lost && lost.error() == InputFault::kDeviceLost,
                "the input is not lost after its device closed");
  return 0;
}

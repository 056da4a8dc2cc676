// The evdev event mapper (master/hw: OperatorInputMapper) on a stream of input events of one
// device with wheel, pedals and buttons, as EvdevOperatorInput hands them over.
//   byte 0: the configuration: bits 0..2 invert steering, throttle, brake; bits 3..4 the raw
//           range (0..1023, -32768..32767, the whole int32 range, or none: the range comes
//           from the device's report at open); bits 5..6 the dead zone; bit 7 the device
//           reports nothing at open (so a range left to it refuses the open)
//   then 8-byte records, one event each:
//     byte 0: bits 0..1 the type (EV_SYN, EV_KEY, EV_ABS, or bits 2..7 as a raw type);
//             bit 7 the controls are read after this event
//     byte 1: the code: below 16, the n-th configured code of that type; else the raw code
//             (with byte 2 as its high byte)
//     bytes 4..7: the value (int32); after a resync request, the axes' re-read position
// Checked: the controls are always within the DriverControls ranges; an open refused leaves
// the device lost and its events without effect; losing the device releases the dead-man and
// the reset and keeps the stop latch.

#include <linux/input-event-codes.h>
#include <linux/input.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "teleop/core/demand.hpp"
#include "teleop/master/hw/operator_input_mapper.hpp"

namespace {

using teleop::master::hw::AxisReports;
using teleop::master::hw::ButtonConfig;
using teleop::master::hw::EventEffect;
using teleop::master::hw::OperatorInputConfig;
using teleop::master::hw::OperatorInputMapper;
using teleop::master::hw::OpenVerdict;

constexpr std::size_t kRecordSize = 8;
constexpr std::array<std::uint16_t, 3> kAxisCodes{ABS_X, ABS_Y, ABS_Z};
constexpr std::array<std::uint16_t, 10> kButtonCodes{
    BTN_TRIGGER, BTN_THUMB, BTN_THUMB2, BTN_TOP, BTN_TOP2, BTN_PINKIE,
    BTN_BASE,    BTN_BASE2, BTN_BASE3,  BTN_BASE4};
constexpr std::array<std::uint16_t, 2> kSynCodes{SYN_REPORT, SYN_DROPPED};

OperatorInputConfig ConfigOf(std::uint8_t flags) {
  OperatorInputConfig config;
  config.devices.push_back({"/dev/input/event0", ""});
  config.max_road_wheel_angle_rad = 0.5;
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

void CheckControls(const teleop::messages::DriverControls& c, double max_angle_rad) {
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

// Every axis at `value` in a range of -512..511, as a device reports it.
AxisReports ReportsAt(std::int32_t value) {
  AxisReports reports{};
  for (auto& report : reports) report = input_absinfo{value, -512, 511, 0, 0, 0};
  return reports;
}

// Inputs longer than this are skipped: they find nothing that shorter ones do not.
constexpr std::size_t kMaxInputSize = 16384;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0 || size > kMaxInputSize) return 0;
  const OperatorInputConfig config = ConfigOf(data[0]);
  const double max_angle_rad = config.max_road_wheel_angle_rad;
  const bool reports_nothing = (data[0] & 0x80U) != 0;
  const bool range_from_device = !config.steering.raw_min.has_value();
  OperatorInputMapper mapper{config};
  const OpenVerdict verdict =
      mapper.DeviceOpened(0, reports_nothing ? AxisReports{} : ReportsAt(0));
  TELEOP_DEMAND((verdict == OpenVerdict::kUsable) == (!reports_nothing || !range_from_device),
                "the open's verdict does not follow the reports");
  TELEOP_DEMAND(mapper.open(0) == (verdict == OpenVerdict::kUsable),
                "a refused open left the device open");
  const teleop::messages::DriverControls at_open = mapper.Controls();
  CheckControls(at_open, max_angle_rad);

  for (std::size_t at = 1; at + kRecordSize <= size; at += kRecordSize) {
    const input_event event = EventOf(data + at);
    if (mapper.Handle(0, event) == EventEffect::kResyncAxes) {
      mapper.Resync(0, ReportsAt(event.value));
    }
    if ((data[at] & 0x80U) != 0) CheckControls(mapper.Controls(), max_angle_rad);
  }
  const teleop::messages::DriverControls before_loss = mapper.Controls();
  CheckControls(before_loss, max_angle_rad);
  if (!mapper.open(0)) {
    // Nothing a device that never opened sent may change the controls.
    TELEOP_DEMAND(before_loss.throttle_fraction == at_open.throttle_fraction &&
                      before_loss.brake_fraction == at_open.brake_fraction &&
                      before_loss.steering_angle_rad == at_open.steering_angle_rad &&
                      before_loss.gear == at_open.gear && !before_loss.enable &&
                      !before_loss.emergency_stop,
                  "events of a device that is not open changed the controls");
  }
  mapper.DeviceLost(0);
  const teleop::messages::DriverControls lost = mapper.Controls();
  TELEOP_DEMAND(!lost.enable && !lost.reset_request, "a lost device still holds a button");
  TELEOP_DEMAND(lost.emergency_stop == before_loss.emergency_stop,
                "losing the device changed the stop latch");
  return 0;
}

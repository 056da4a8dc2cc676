// OperatorInputMapper, rule by rule: arrays of `struct input_event` in, driver controls out,
// no device and no descriptor anywhere.

#include <linux/input.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "input_events.hpp"

#include "teleop/core/units.hpp"
#include "teleop/master/hw/operator_input_mapper.hpp"

namespace teleop::master::hw {
namespace {

using messages::Gear;

// The button codes and the event builder shared with the evdev reader's tests.
using namespace test_support;  // NOLINT(google-build-using-namespace): test helpers only

constexpr std::uint16_t kPark = BTN_BASE;
constexpr std::uint16_t kReset = BTN_BASE2;
constexpr double kMaxAngle_rad = DegToRad(30.0);

input_event Event(std::uint16_t type, std::uint16_t code, std::int32_t value) {
  return InputEvent(type, code, value);
}
input_event Abs(std::uint16_t code, std::int32_t value) { return Event(EV_ABS, code, value); }
input_event Key(std::uint16_t code, std::int32_t value) { return Event(EV_KEY, code, value); }
input_event Syn() { return Event(EV_SYN, SYN_REPORT, 0); }
input_event Dropped() { return Event(EV_SYN, SYN_DROPPED, 0); }

// One device: steering ABS_X raw 0..1000 inverted with a 10 % dead zone, throttle ABS_Z
// 0..255 with 5 %, brake ABS_RZ 0..255 inverted without one; every button.
OperatorInputConfig TestConfig() {
  OperatorInputConfig config;
  config.devices.push_back({"/dev/input/event0", ""});
  config.steering = {0, ABS_X, 0, 1000, 0.1, true};
  config.throttle = {0, ABS_Z, 0, 255, 0.05, false};
  config.brake = {0, ABS_RZ, 0, 255, 0.0, true};
  config.max_road_wheel_angle_rad = kMaxAngle_rad;
  config.enable = {0, kEnableButton};
  config.emergency_stop = {0, kStopButton};
  config.emergency_stop_clear = {0, kClearButton};
  config.gear_up = ButtonConfig{0, kGearUpButton};
  config.gear_down = ButtonConfig{0, kGearDownButton};
  config.gear_drive = ButtonConfig{0, kDriveButton};
  config.gear_park = ButtonConfig{0, kPark};
  config.reset = ButtonConfig{0, kReset};
  return config;
}

// The effects of feeding `events` to device `device`, one per event.
std::vector<EventEffect> Feed(OperatorInputMapper& mapper, std::span<const input_event> events,
                              std::size_t device = 0) {
  std::vector<EventEffect> effects;
  for (const input_event& event : events) effects.push_back(mapper.Handle(device, event));
  return effects;
}

// A mapper with its one device opened, reporting nothing about its axes (as a pipe does).
OperatorInputMapper OpenedMapper(const OperatorInputConfig& config = TestConfig()) {
  OperatorInputMapper mapper{config};
  for (std::size_t i = 0; i < config.devices.size(); ++i) {
    EXPECT_EQ(mapper.DeviceOpened(i, AxisReports{}), OpenVerdict::kUsable);
  }
  return mapper;
}

void ExpectInRange(const messages::DriverControls& c) {
  EXPECT_TRUE(std::isfinite(c.throttle_fraction) && c.throttle_fraction >= 0.0 &&
              c.throttle_fraction <= 1.0)
      << c.throttle_fraction;
  EXPECT_TRUE(std::isfinite(c.brake_fraction) && c.brake_fraction >= 0.0 &&
              c.brake_fraction <= 1.0)
      << c.brake_fraction;
  EXPECT_TRUE(std::isfinite(c.steering_angle_rad) &&
              std::abs(c.steering_angle_rad) <= kMaxAngle_rad)
      << c.steering_angle_rad;
  EXPECT_LE(static_cast<int>(c.gear), static_cast<int>(Gear::kDrive));
}

TEST(OperatorInputMapper, BeforeAnyEventTheControlsRestReleasedCentredAndParked) {
  const OperatorInputMapper mapper = OpenedMapper();
  const messages::DriverControls c = mapper.Controls();
  EXPECT_EQ(c.throttle_fraction, 0.0);
  EXPECT_EQ(c.brake_fraction, 0.0);  // inverted: an axis without a reading rests released
  EXPECT_EQ(c.steering_angle_rad, 0.0);
  EXPECT_EQ(c.gear, Gear::kPark);
  EXPECT_FALSE(c.enable);
  EXPECT_FALSE(c.emergency_stop);
  EXPECT_FALSE(c.reset_request);
}

TEST(OperatorInputMapper, AxesMapThroughRangeDeadZoneAndInversion) {
  struct Case {
    std::int32_t steering_raw, throttle_raw, brake_raw;
    double steering_rad, throttle, brake;
  };
  const Case cases[] = {
      // Centre, released, released (the brake is inverted: raw max is released).
      {500, 0, 255, 0.0, 0.0, 0.0},
      // Inside the dead zones: 10 % of a half-travel of the wheel, 5 % of the throttle.
      {540, 12, 255, 0.0, 0.0, 0.0},
      {460, 12, 255, 0.0, 0.0, 0.0},
      // Just past them.
      {400, 13, 255, kMaxAngle_rad * (0.1 / 0.9), (13.0 / 255.0 - 0.05) / 0.95, 0.0},
      // Full: raw 0 is full left after inversion; full throttle; full brake.
      {0, 255, 0, kMaxAngle_rad, 1.0, 1.0},
      {1000, 255, 0, -kMaxAngle_rad, 1.0, 1.0},
      // A quarter of the travel to the right: centred -0.5, past the dead zone 0.4 / 0.9.
      {750, 128, 51, -kMaxAngle_rad * (0.4 / 0.9), (128.0 / 255.0 - 0.05) / 0.95,
       1.0 - 51.0 / 255.0},
      // Beyond the configured range either way: clamped.
      {-20, 300, -5, kMaxAngle_rad, 1.0, 1.0},
      {std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min(),
       std::numeric_limits<std::int32_t>::max(), -kMaxAngle_rad, 0.0, 0.0},
  };
  OperatorInputMapper mapper = OpenedMapper();
  for (const Case& k : cases) {
    const input_event frame[] = {Abs(ABS_X, k.steering_raw), Abs(ABS_Z, k.throttle_raw),
                                 Abs(ABS_RZ, k.brake_raw), Syn()};
    Feed(mapper, frame);
    const messages::DriverControls c = mapper.Controls();
    EXPECT_NEAR(c.steering_angle_rad, k.steering_rad, 1e-12) << k.steering_raw;
    EXPECT_NEAR(c.throttle_fraction, k.throttle, 1e-12) << k.throttle_raw;
    EXPECT_NEAR(c.brake_fraction, k.brake, 1e-12) << k.brake_raw;
  }
}

TEST(OperatorInputMapper, ChangesTakeEffectAtTheSynReportThatEndsTheirFrame) {
  OperatorInputMapper mapper = OpenedMapper();
  const input_event frame[] = {Abs(ABS_Z, 255), Key(kEnableButton, 1), Key(kGearUpButton, 1)};
  Feed(mapper, frame);
  EXPECT_EQ(mapper.Controls().throttle_fraction, 0.0);
  EXPECT_FALSE(mapper.Controls().enable);
  EXPECT_EQ(mapper.Controls().gear, Gear::kPark);
  // Other SYN codes do not end a frame.
  const input_event not_an_end[] = {Event(EV_SYN, SYN_CONFIG, 0),
                                    Event(EV_SYN, SYN_MT_REPORT, 0)};
  Feed(mapper, not_an_end);
  EXPECT_EQ(mapper.Controls().throttle_fraction, 0.0);
  const input_event end[] = {Syn()};
  EXPECT_EQ(Feed(mapper, end), std::vector<EventEffect>{EventEffect::kNone});
  EXPECT_EQ(mapper.Controls().throttle_fraction, 1.0);
  EXPECT_TRUE(mapper.Controls().enable);
  EXPECT_EQ(mapper.Controls().gear, Gear::kReverse);
  // The last value of an axis within a frame is the one that counts.
  const input_event twice[] = {Abs(ABS_Z, 0), Abs(ABS_Z, 255), Abs(ABS_Z, 0), Syn()};
  Feed(mapper, twice);
  EXPECT_EQ(mapper.Controls().throttle_fraction, 0.0);
}

TEST(OperatorInputMapper, SynDroppedDiscardsUpToTheNextSynReportAndAsksForTheAxes) {
  OperatorInputMapper mapper = OpenedMapper();
  const input_event setup[] = {Key(kEnableButton, 1), Key(kReset, 1), Abs(ABS_Z, 128), Syn()};
  Feed(mapper, setup);
  ASSERT_TRUE(mapper.Controls().enable);
  ASSERT_TRUE(mapper.Controls().reset_request);
  const input_event stream[] = {Abs(ABS_Z, 255), Dropped(), Abs(ABS_Z, 200), Key(kGearUpButton, 1),
                                Key(kEnableButton, 1), Syn()};
  const std::vector<EventEffect> expected{EventEffect::kNone, EventEffect::kDropped,
                                          EventEffect::kNone, EventEffect::kNone,
                                          EventEffect::kNone, EventEffect::kResyncAxes};
  EXPECT_EQ(Feed(mapper, stream), expected);
  messages::DriverControls c = mapper.Controls();
  EXPECT_FALSE(c.enable);          // its release may have been among the dropped events
  EXPECT_FALSE(c.reset_request);   // likewise
  EXPECT_EQ(c.gear, Gear::kPark);  // the press was in the discarded frame
  EXPECT_NEAR(c.throttle_fraction, (128.0 / 255.0 - 0.05) / 0.95, 1e-12);
  // The reader re-reads the axes; an axis without a report keeps its position.
  AxisReports reports{};
  input_absinfo throttle{};
  throttle.value = 255;
  reports[static_cast<std::size_t>(MappedAxis::kThrottle)] = throttle;
  mapper.Resync(0, reports);
  c = mapper.Controls();
  EXPECT_EQ(c.throttle_fraction, 1.0);
  EXPECT_EQ(c.brake_fraction, 0.0);
  // The next full frame counts again.
  const input_event next[] = {Abs(ABS_Z, 0), Key(kEnableButton, 1), Syn()};
  Feed(mapper, next);
  EXPECT_EQ(mapper.Controls().throttle_fraction, 0.0);
  EXPECT_TRUE(mapper.Controls().enable);
}

TEST(OperatorInputMapper, TheEmergencyStopLatchesAtOnceUntilClearedWhileNotHeld) {
  OperatorInputMapper mapper = OpenedMapper();
  struct Step {
    std::vector<input_event> events;
    bool latched;
  };
  const Step steps[] = {
      {{Key(kStopButton, 1)}, true},  // at once, before the end of its frame
      {{Syn()}, true},
      {{Key(kClearButton, 1), Syn(), Key(kClearButton, 0), Syn()}, true},  // the stop is still held
      {{Key(kStopButton, 0), Syn()}, true},                          // releasing it does not clear
      {{Key(kClearButton, 1)}, true},                                // a clear waits for its frame
      {{Syn()}, false},
      {{Key(kClearButton, 0), Syn()}, false},
      // A press inside a frame later dropped still latches: it is not lost with the frame.
      {{Dropped(), Key(kStopButton, 1), Key(kStopButton, 0), Syn()}, true},
  };
  for (std::size_t i = 0; i < std::size(steps); ++i) {
    Feed(mapper, steps[i].events);
    EXPECT_EQ(mapper.Controls().emergency_stop, steps[i].latched) << "step " << i;
  }
  // The latch holds across the loss and reopening of the device.
  mapper.DeviceLost(0);
  EXPECT_TRUE(mapper.Controls().emergency_stop);
  ASSERT_EQ(mapper.DeviceOpened(0, AxisReports{}), OpenVerdict::kUsable);
  EXPECT_TRUE(mapper.Controls().emergency_stop);
  // A stop button repeating (held through the reopening) counts as held: no clearing.
  const input_event repeating[] = {Key(kStopButton, 2), Syn(), Key(kClearButton, 1), Syn(),
                                   Key(kClearButton, 0), Syn()};
  Feed(mapper, repeating);
  EXPECT_TRUE(mapper.Controls().emergency_stop);
  const input_event clear[] = {Key(kStopButton, 0), Syn(), Key(kClearButton, 1), Syn()};
  Feed(mapper, clear);
  EXPECT_FALSE(mapper.Controls().emergency_stop);
}

TEST(OperatorInputMapper, GearButtonsStepToTheEndsAndSelect) {
  struct Step {
    std::uint16_t button;
    std::int32_t value;
    Gear gear;
  };
  const Step steps[] = {
      {kGearDownButton, 1, Gear::kPark},  // below park: stays
      {kGearDownButton, 0, Gear::kPark},
      {kGearUpButton, 1, Gear::kReverse},
      {kGearUpButton, 2, Gear::kReverse},  // autorepeat is no new press
      {kGearUpButton, 2, Gear::kReverse},
      {kGearUpButton, 0, Gear::kReverse},
      {kGearUpButton, 1, Gear::kNeutral},
      {kGearUpButton, 0, Gear::kNeutral},
      {kGearUpButton, 1, Gear::kDrive},
      {kGearUpButton, 0, Gear::kDrive},
      {kGearUpButton, 1, Gear::kDrive},  // above drive: stays
      {kGearUpButton, 0, Gear::kDrive},
      {kPark, 1, Gear::kPark},
      {kPark, 0, Gear::kPark},
      {kDriveButton, 1, Gear::kDrive},
      {kDriveButton, 0, Gear::kDrive},
      {kGearDownButton, 1, Gear::kNeutral},
  };
  OperatorInputMapper mapper = OpenedMapper();
  for (const Step& step : steps) {
    const input_event frame[] = {Key(step.button, step.value), Syn()};
    Feed(mapper, frame);
    EXPECT_EQ(mapper.Controls().gear, step.gear) << step.button << " " << step.value;
  }
}

TEST(OperatorInputMapper, TheDeadManAndTheResetHoldOnlyWhileHeldAndNotAcrossALoss) {
  OperatorInputMapper mapper = OpenedMapper();
  const input_event press[] = {Key(kEnableButton, 1), Key(kReset, 1), Syn()};
  Feed(mapper, press);
  EXPECT_TRUE(mapper.Controls().enable);
  EXPECT_TRUE(mapper.Controls().reset_request);
  const input_event repeat[] = {Key(kEnableButton, 2), Syn()};
  Feed(mapper, repeat);
  EXPECT_TRUE(mapper.Controls().enable);
  const input_event release[] = {Key(kReset, 0), Syn()};
  Feed(mapper, release);
  EXPECT_TRUE(mapper.Controls().enable);
  EXPECT_FALSE(mapper.Controls().reset_request);
  mapper.DeviceLost(0);
  EXPECT_FALSE(mapper.Controls().enable);
  EXPECT_FALSE(mapper.open(0));
  // While lost, events are ignored; after reopening, the held button needs a fresh press.
  const input_event held[] = {Key(kEnableButton, 2), Syn()};
  Feed(mapper, held);
  ASSERT_EQ(mapper.DeviceOpened(0, AxisReports{}), OpenVerdict::kUsable);
  EXPECT_FALSE(mapper.Controls().enable);
  Feed(mapper, held);  // autorepeat of a press from before the loss is no fresh press
  EXPECT_FALSE(mapper.Controls().enable);
  Feed(mapper, press);
  EXPECT_TRUE(mapper.Controls().enable);
  const input_event lost_frame[] = {Key(kEnableButton, 0)};
  Feed(mapper, lost_frame);
  mapper.DeviceLost(0);
  ASSERT_EQ(mapper.DeviceOpened(0, AxisReports{}), OpenVerdict::kUsable);
  const input_event only_end[] = {Syn()};
  Feed(mapper, only_end);  // the frame in progress at the loss is forgotten
  EXPECT_FALSE(mapper.Controls().enable);
}

TEST(OperatorInputMapper, RangesLeftToTheDeviceComeFromItsReportsAtOpen) {
  OperatorInputConfig config = TestConfig();
  config.steering.raw_min.reset();
  config.steering.raw_max.reset();
  OperatorInputMapper mapper{config};
  const auto steering = static_cast<std::size_t>(MappedAxis::kSteering);
  ASSERT_EQ(mapper.AxisCodeOn(0, MappedAxis::kSteering), std::optional<std::uint16_t>{ABS_X});
  EXPECT_EQ(mapper.AxisCodeOn(1, MappedAxis::kSteering), std::nullopt);

  struct Case {
    std::optional<input_absinfo> report;
    OpenVerdict verdict;
  };
  const Case refused[] = {
      {std::nullopt, OpenVerdict::kRangeNotReported},
      {input_absinfo{0, 100, 100, 0, 0, 0}, OpenVerdict::kRangeEmpty},
      {input_absinfo{0, 100, -100, 0, 0, 0}, OpenVerdict::kRangeEmpty},
  };
  for (const Case& k : refused) {
    AxisReports reports{};
    reports[steering] = k.report;
    EXPECT_EQ(mapper.DeviceOpened(0, reports), k.verdict);
    EXPECT_FALSE(mapper.open(0));
    const input_event frame[] = {Abs(ABS_Z, 255), Syn()};
    Feed(mapper, frame);  // a device not opened delivers nothing
    EXPECT_EQ(mapper.Controls().throttle_fraction, 0.0);
  }
  // -32768..32767 reported with the wheel a quarter turned left (inverted: below centre).
  AxisReports reports{};
  reports[steering] = input_absinfo{-16384, -32768, 32767, 0, 0, 0};
  ASSERT_EQ(mapper.DeviceOpened(0, reports), OpenVerdict::kUsable);
  const double centred = 1.0 - 2.0 * (-16384.0 + 32768.0) / 65535.0;
  EXPECT_NEAR(mapper.Controls().steering_angle_rad, kMaxAngle_rad * (centred - 0.1) / 0.9,
              1e-12);
  const input_event full_right[] = {Abs(ABS_X, 32767), Syn()};
  Feed(mapper, full_right);
  EXPECT_NEAR(mapper.Controls().steering_angle_rad, -kMaxAngle_rad, 1e-12);
  // A configured range wins over the device's report; the reported position still counts.
  reports[static_cast<std::size_t>(MappedAxis::kThrottle)] = input_absinfo{255, -5, 5, 0, 0, 0};
  ASSERT_EQ(mapper.DeviceOpened(0, reports), OpenVerdict::kUsable);
  EXPECT_EQ(mapper.Controls().throttle_fraction, 1.0);
}

TEST(OperatorInputMapper, UnknownCodesTypesAndGarbageValuesChangeNothing) {
  OperatorInputMapper mapper = OpenedMapper();
  const input_event setup[] = {Abs(ABS_X, 250), Abs(ABS_Z, 100), Key(kEnableButton, 1),
                               Key(kGearUpButton, 1), Syn()};
  Feed(mapper, setup);
  const messages::DriverControls before = mapper.Controls();
  const input_event garbage[] = {
      Abs(ABS_Y, 1000),          // an axis the mapping does not name
      Abs(ABS_MAX, -1),          // the last ABS code
      Event(EV_ABS, 0xffff, 5),  // beyond every ABS code
      Key(KEY_A, 1),             // a key the mapping does not name
      Key(kEnableButton, 0x7fffffff),  // key values other than 0, 1, 2
      Key(kEnableButton, -1),
      Key(kGearUpButton, 3),
      Key(kStopButton, 42),
      Event(EV_REL, REL_X, 10),  // types the mapper does not read
      Event(EV_MSC, MSC_SCAN, 90001),
      Event(EV_LED, LED_NUML, 1),
      Event(EV_FF, 0, 1),
      Event(0x1f, ABS_X, 0),  // no such type
      Event(0xffff, kEnableButton, 1),
      Event(EV_SYN, 0x7fff, 1),  // no such SYN code: no end of frame either
      Syn(),
  };
  Feed(mapper, garbage);
  const messages::DriverControls after = mapper.Controls();
  EXPECT_EQ(after.steering_angle_rad, before.steering_angle_rad);
  EXPECT_EQ(after.throttle_fraction, before.throttle_fraction);
  EXPECT_EQ(after.brake_fraction, before.brake_fraction);
  EXPECT_EQ(after.gear, before.gear);
  EXPECT_EQ(after.enable, before.enable);
  EXPECT_FALSE(after.emergency_stop);
}

TEST(OperatorInputMapper, EventsOfOneDeviceNeverMoveTheControlsOfAnother) {
  OperatorInputConfig config = TestConfig();
  config.devices.push_back({"/dev/input/event1", ""});
  config.throttle.device_index = 1;  // the pedals on a device of their own, same codes
  OperatorInputMapper mapper = OpenedMapper(config);
  const input_event wheel[] = {Abs(ABS_Z, 255), Abs(ABS_X, 0), Syn()};
  Feed(mapper, wheel, 0);
  EXPECT_EQ(mapper.Controls().throttle_fraction, 0.0);
  EXPECT_NEAR(mapper.Controls().steering_angle_rad, kMaxAngle_rad, 1e-12);
  const input_event pedals[] = {Abs(ABS_Z, 255), Abs(ABS_X, 1000), Key(kEnableButton, 1), Syn()};
  Feed(mapper, pedals, 1);
  EXPECT_EQ(mapper.Controls().throttle_fraction, 1.0);
  EXPECT_NEAR(mapper.Controls().steering_angle_rad, kMaxAngle_rad, 1e-12);
  EXPECT_FALSE(mapper.Controls().enable);  // the dead-man is on device 0
  // A frame of device 0 does not commit what device 1 has pending.
  const input_event pending[] = {Abs(ABS_Z, 0)};
  Feed(mapper, pending, 1);
  const input_event end[] = {Syn()};
  Feed(mapper, end, 0);
  EXPECT_EQ(mapper.Controls().throttle_fraction, 1.0);
}

// Any stream of events, however wrong, keeps the controls within the DriverControls ranges
// for every dead zone and range; seeded, so a failure repeats.
TEST(OperatorInputMapper, SeededRandomStreamsKeepTheControlsInRange) {
  std::mt19937 random{20260101U};
  const std::uint16_t types[] = {EV_SYN, EV_KEY, EV_ABS, EV_MSC, 0x1f};
  const std::uint16_t codes[] = {ABS_X,  ABS_Z,     ABS_RZ,  SYN_DROPPED, kEnableButton, kStopButton,
                                 kClearButton, kGearUpButton,   kGearDownButton, kDriveButton,    kPark,   kReset};
  const double dead_zones[] = {0.0, 0.25, 0.49};
  for (int run = 0; run < 30; ++run) {
    OperatorInputConfig config = TestConfig();
    const double dead_zone = dead_zones[run % 3];
    config.steering.dead_zone_fraction = dead_zone;
    config.throttle.dead_zone_fraction = dead_zone;
    config.brake.raw_min = std::numeric_limits<std::int32_t>::min();
    config.brake.raw_max = std::numeric_limits<std::int32_t>::max();
    OperatorInputMapper mapper = OpenedMapper(config);
    for (int i = 0; i < 2000; ++i) {
      const input_event event =
          Event(types[random() % std::size(types)], codes[random() % std::size(codes)],
                static_cast<std::int32_t>(random()));
      if (mapper.Handle(0, event) == EventEffect::kResyncAxes) {
        AxisReports reports{};
        reports[random() % kMappedAxisCount] =
            input_absinfo{static_cast<std::int32_t>(random()), 0, 0, 0, 0, 0};
        mapper.Resync(0, reports);
      }
      if (i % 50 == 0) ExpectInRange(mapper.Controls());
    }
    ExpectInRange(mapper.Controls());
  }
}

}  // namespace
}  // namespace teleop::master::hw

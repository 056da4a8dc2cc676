// EvdevOperatorInput fed real `struct input_event` records through named pipes (FIFOs), so
// that the reader opens them by path exactly as it opens /dev/input/event* nodes; and, where
// /dev/uinput works, through a real virtual input device.

#include <fcntl.h>
#include <linux/input.h>
#include <linux/uinput.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <utility>

#include "config_error.hpp"
#include "scratch_dir.hpp"
#include "allocation_counter.hpp"
#include "fake_input_device.hpp"
#include "input_events.hpp"

#include "teleop/core/config_reader.hpp"
#include "teleop/core/unique_fd.hpp"
#include "teleop/core/units.hpp"
#include "teleop/master/hw/operator_input.hpp"

namespace teleop::master::hw {
namespace {

namespace fs = std::filesystem;
using messages::Gear;
using test_support::FakeDevice;

using test_support::kClearButton;
using test_support::kDriveButton;
using test_support::kEnableButton;
using test_support::kGearDownButton;
using test_support::kGearUpButton;
using test_support::kStopButton;

constexpr double kMaxAngle_rad = DegToRad(30.0);  // max_road_wheel_angle_deg of the test configs
constexpr double kReopenInterval_s = 0.5;

// A config whose one device is `path`: steering raw 0..1000 inverted with a 10 % dead zone,
// throttle 0..255 with 5 %, brake 0..255 inverted without one.
std::string OneDeviceYaml(const fs::path& path, const std::string& extra_buttons = "",
                          const std::string& steering_range = "raw_min: 0, raw_max: 1000, ") {
  return "devices:\n"
         "  device_1: {path: \"" + path.string() + "\"}\n"
         "axes:\n"
         "  steering: {device: 1, code: 0, " + steering_range +
         "dead_zone_fraction: 0.1, inverted: true}\n"
         "  throttle: {device: 1, code: 2, raw_min: 0, raw_max: 255, dead_zone_fraction: 0.05,"
         " inverted: false}\n"
         "  brake: {device: 1, code: 5, raw_min: 0, raw_max: 255, dead_zone_fraction: 0,"
         " inverted: true}\n"
         "max_road_wheel_angle_deg: 30\n"
         "buttons:\n"
         "  enable: {device: 1, code: 288}\n"
         "  emergency_stop: {device: 1, code: 289}\n"
         "  emergency_stop_clear: {device: 1, code: 290}\n"
         "  gear_up: {device: 1, code: 291}\n"
         "  gear_down: {device: 1, code: 292}\n" + extra_buttons +
         "reopen_interval_s: 0.5\n";
}

class EvdevTest : public ::testing::Test {
 protected:
  EvdevTest() : device_{dir_.Path() / "event0"} {}

  EvdevOperatorInput MakeInput(const std::string& extra_buttons = "") {
    return EvdevOperatorInput{ParseOperatorInputConfig(OneDeviceYaml(device_.path(), extra_buttons),
                                                       "test.yaml"),
                              now_s_};
  }
  messages::DriverControls PollOk(EvdevOperatorInput& input) {
    const InputResult result = input.Poll(now_s_);
    EXPECT_TRUE(result.has_value()) << input.Describe();
    return result.value_or(messages::DriverControls{});
  }

  test::ScratchDir dir_{"teleop_opi"};
  FakeDevice device_;
  double now_s_ = 100.0;
};

TEST_F(EvdevTest, BeforeAnyEventTheControlsRestReleasedAndCentred) {
  EvdevOperatorInput input = MakeInput();
  const messages::DriverControls c = PollOk(input);
  EXPECT_EQ(c.throttle_fraction, 0.0);
  EXPECT_EQ(c.brake_fraction, 0.0);
  EXPECT_EQ(c.steering_angle_rad, 0.0);
  EXPECT_EQ(c.gear, Gear::kPark);
  EXPECT_FALSE(c.enable);
  EXPECT_FALSE(c.emergency_stop);
}

TEST_F(EvdevTest, SeededSweepStaysInRangeAndIsMonotonic) {
  EvdevOperatorInput input = MakeInput();
  std::mt19937 rng{7};
  std::uniform_int_distribution<std::int32_t> raw{-100, 1100};
  for (int i = 0; i < 500; ++i) {
    const std::int32_t a = raw(rng);
    const std::int32_t b = raw(rng);
    device_.Abs(ABS_X, a);
    device_.Abs(ABS_Z, a / 4);
    device_.Syn();
    const messages::DriverControls ca = PollOk(input);
    device_.Abs(ABS_X, b);
    device_.Abs(ABS_Z, b / 4);
    device_.Syn();
    const messages::DriverControls cb = PollOk(input);
    EXPECT_LE(std::abs(ca.steering_angle_rad), kMaxAngle_rad);
    EXPECT_GE(ca.throttle_fraction, 0.0);
    EXPECT_LE(ca.throttle_fraction, 1.0);
    // Inverted wheel: more raw is further right (a smaller angle); throttle grows with raw.
    if (a <= b) {
      EXPECT_GE(ca.steering_angle_rad, cb.steering_angle_rad);
      EXPECT_LE(ca.throttle_fraction, cb.throttle_fraction);
    }
  }
}

TEST_F(EvdevTest, ChangesTakeEffectAtTheEndOfTheirFrame) {
  EvdevOperatorInput input = MakeInput();
  device_.Abs(ABS_Z, 255);
  device_.Key(kEnableButton, 1);
  EXPECT_EQ(PollOk(input).throttle_fraction, 0.0);
  EXPECT_FALSE(PollOk(input).enable);
  device_.Syn();
  const messages::DriverControls c = PollOk(input);
  EXPECT_EQ(c.throttle_fraction, 1.0);
  EXPECT_TRUE(c.enable);
}

TEST_F(EvdevTest, RecordsSplitAcrossReadsAreReassembled) {
  EvdevOperatorInput input = MakeInput();
  input_event events[2]{};
  events[0].type = EV_ABS;
  events[0].code = ABS_Z;
  events[0].value = 255;
  events[1].type = EV_SYN;
  events[1].code = SYN_REPORT;
  const auto* bytes = reinterpret_cast<const char*>(events);
  device_.Write(bytes, 5);
  EXPECT_EQ(PollOk(input).throttle_fraction, 0.0);
  device_.Write(bytes + 5, sizeof events - 5);
  EXPECT_EQ(PollOk(input).throttle_fraction, 1.0);
}

TEST_F(EvdevTest, TheDeadManEnablesOnlyWhileHeld) {
  EvdevOperatorInput input = MakeInput();
  device_.Press(kEnableButton);
  EXPECT_TRUE(PollOk(input).enable);
  device_.Key(kEnableButton, 2);  // autorepeat: still held
  device_.Syn();
  EXPECT_TRUE(PollOk(input).enable);
  device_.Release(kEnableButton);
  EXPECT_FALSE(PollOk(input).enable);
}

// The optional reset button gives reset_request while held, and counts as released after
// events were dropped (a lost release must not hold a reset).
TEST_F(EvdevTest, TheResetButtonRequestsWhileHeld) {
  constexpr std::uint16_t kResetButton = BTN_BASE;
  EvdevOperatorInput input = MakeInput("  reset: {device: 1, code: 294}\n");
  EXPECT_FALSE(PollOk(input).reset_request);
  device_.Press(kResetButton);
  EXPECT_TRUE(PollOk(input).reset_request);
  device_.Release(kResetButton);
  EXPECT_FALSE(PollOk(input).reset_request);
  device_.Press(kResetButton);
  ASSERT_TRUE(PollOk(input).reset_request);
  device_.Event(EV_SYN, SYN_DROPPED, 0);
  device_.Syn();
  EXPECT_FALSE(PollOk(input).reset_request);
}

TEST_F(EvdevTest, TheEmergencyStopLatchesUntilClearedWhileNotHeld) {
  EvdevOperatorInput input = MakeInput();
  // A press latches at once, even before its frame ends.
  device_.Key(kStopButton, 1);
  EXPECT_TRUE(PollOk(input).emergency_stop);
  device_.Syn();
  device_.Release(kStopButton);
  EXPECT_TRUE(PollOk(input).emergency_stop);
  // Clearing while the stop is held does nothing.
  device_.Press(kStopButton);
  device_.Press(kClearButton);
  device_.Release(kClearButton);
  EXPECT_TRUE(PollOk(input).emergency_stop);
  device_.Release(kStopButton);
  EXPECT_TRUE(PollOk(input).emergency_stop);
  device_.Press(kClearButton);
  EXPECT_FALSE(PollOk(input).emergency_stop);
  device_.Release(kClearButton);
  EXPECT_FALSE(PollOk(input).emergency_stop);
}

TEST_F(EvdevTest, GearButtonsStepAndSelect) {
  EvdevOperatorInput input = MakeInput("  gear_drive: {device: 1, code: 293}\n");
  const auto tap = [&](std::uint16_t code) {
    device_.Press(code);
    device_.Release(code);
    return PollOk(input).gear;
  };
  EXPECT_EQ(tap(kGearDownButton), Gear::kPark);  // stays at the end
  EXPECT_EQ(tap(kGearUpButton), Gear::kReverse);
  EXPECT_EQ(tap(kGearUpButton), Gear::kNeutral);
  EXPECT_EQ(tap(kGearUpButton), Gear::kDrive);
  EXPECT_EQ(tap(kGearUpButton), Gear::kDrive);
  EXPECT_EQ(tap(kGearDownButton), Gear::kNeutral);
  EXPECT_EQ(tap(kDriveButton), Gear::kDrive);
  // A hold (autorepeat) is one step, not many.
  device_.Press(kGearDownButton);
  for (int i = 0; i < 5; ++i) {
    device_.Key(kGearDownButton, 2);
    device_.Syn();
  }
  device_.Release(kGearDownButton);
  EXPECT_EQ(PollOk(input).gear, Gear::kNeutral);
}

TEST_F(EvdevTest, SynDroppedDiscardsTheFrameAndReleasesTheDeadMan) {
  EvdevOperatorInput input = MakeInput();
  device_.Press(kEnableButton);
  ASSERT_TRUE(PollOk(input).enable);
  device_.Abs(ABS_Z, 255);
  device_.Event(EV_SYN, SYN_DROPPED, 0);
  device_.Abs(ABS_Z, 200);
  device_.Syn();
  const messages::DriverControls c = PollOk(input);
  EXPECT_FALSE(c.enable);
  EXPECT_EQ(c.throttle_fraction, 0.0);
  EXPECT_EQ(input.DeviceStatus(0).events_dropped, 1U);
  // The next full frame counts again.
  device_.Abs(ABS_Z, 255);
  device_.Syn();
  EXPECT_EQ(PollOk(input).throttle_fraction, 1.0);
}

TEST_F(EvdevTest, ClosingTheWriterIsDeviceLostAndStaysSafe) {
  EvdevOperatorInput input = MakeInput();
  device_.Press(kEnableButton);
  device_.Abs(ABS_Z, 255);
  device_.Syn();
  ASSERT_TRUE(PollOk(input).enable);
  device_.Unplug();
  for (int i = 0; i < 10; ++i) {
    now_s_ += 0.01;
    const InputResult result = input.Poll(now_s_);
    ASSERT_FALSE(result.has_value());
    EXPECT_EQ(result.error(), InputFault::kDeviceLost);
  }
  const InputDeviceStatus status = input.DeviceStatus(0);
  EXPECT_FALSE(status.open);
  EXPECT_EQ(status.times_lost, 1U);
  EXPECT_NE(input.Describe().find(device_.path().string()), std::string::npos);
  EXPECT_NE(input.Describe().find("lost"), std::string::npos);
}

TEST_F(EvdevTest, ALostDeviceIsReopenedAtABoundedRateAndNeedsAFreshDeadManPress) {
  EvdevOperatorInput input = MakeInput();
  device_.Press(kEnableButton);
  device_.Press(kStopButton);
  ASSERT_TRUE(PollOk(input).enable);
  device_.Unplug();
  ASSERT_FALSE(input.Poll(now_s_).has_value());
  const double lost_at_s = now_s_;
  const std::uint64_t attempts = input.DeviceStatus(0).open_attempts;
  // Each attempt at a FIFO without a writer opens it and reads end of file: lost again.
  // Polled at 100 Hz for 2 s, attempts happen once per reopen interval at most.
  for (int i = 0; i < 200; ++i) {
    now_s_ += 0.01;
    EXPECT_FALSE(input.Poll(now_s_).has_value());
  }
  const std::uint64_t made = input.DeviceStatus(0).open_attempts - attempts;
  EXPECT_GE(made, 3U);
  EXPECT_LE(made, static_cast<std::uint64_t>((now_s_ - lost_at_s) / kReopenInterval_s) + 1U);
  // Plugged in again: back within one interval, the stop still latched, the dead-man released
  // although it was held when the device went away.
  device_.Plug();
  bool back = false;
  for (int i = 0; i < 60 && !back; ++i) {
    now_s_ += 0.01;
    back = input.Poll(now_s_).has_value();
  }
  ASSERT_TRUE(back);
  messages::DriverControls c = PollOk(input);
  EXPECT_FALSE(c.enable);
  EXPECT_TRUE(c.emergency_stop);
  device_.Press(kEnableButton);
  c = PollOk(input);
  EXPECT_TRUE(c.enable);
}

TEST_F(EvdevTest, PollAllocatesNothingWhileReadingLosingAndReopeningByPath) {
  EvdevOperatorInput input = MakeInput();
  // Raw records, written without the helpers' assertions, so that nothing but Poll runs
  // between the counts.
  input_event frame[3]{};
  frame[0].type = EV_ABS;
  frame[0].code = ABS_Z;
  frame[1].type = EV_KEY;
  frame[1].code = kEnableButton;
  frame[2].type = EV_SYN;
  frame[2].code = SYN_REPORT;
  UniqueFd fifo{::open(device_.path().c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC)};
  ASSERT_TRUE(fifo.valid());
  device_.Unplug();  // the raw fd is the writer now
  long written_bytes = 0;
  bool all_ok = true;
  const long before = testing::AllocationCount();
  for (int i = 0; i < 1000; ++i) {
    frame[0].value = i % 256;
    frame[1].value = i % 2;
    written_bytes += ::write(fifo.get(), frame, sizeof frame);
    now_s_ += 0.01;
    all_ok = input.Poll(now_s_).has_value() && all_ok;
  }
  fifo.Reset();  // lost, then reopened (and lost again) every interval
  for (int i = 0; i < 200; ++i) {
    now_s_ += 0.01;
    all_ok = !input.Poll(now_s_).has_value() && all_ok;
  }
  const long allocations = testing::AllocationCount() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(all_ok);
  EXPECT_EQ(written_bytes, 1000L * static_cast<long>(sizeof frame));
  EXPECT_GE(input.DeviceStatus(0).open_attempts, 4U);
}

TEST(EvdevOperatorInput, ANonexistentDeviceIsLostFromTheStartNotAConstructionError) {
  test::ScratchDir dir{"teleop_opi"};
  const fs::path missing = dir.Path() / "no_such_event";
  const OperatorInputConfig config = ParseOperatorInputConfig(OneDeviceYaml(missing), "t.yaml");
  EvdevOperatorInput input{config, 0.0};
  const InputResult result = input.Poll(0.01);
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error(), InputFault::kDeviceLost);
  EXPECT_EQ(input.DeviceStatus(0).last_errno, ENOENT);
  EXPECT_EQ(input.DeviceStatus(0).times_lost, 0U);
  EXPECT_NE(input.Describe().find("No such file"), std::string::npos) << input.Describe();
  EXPECT_EQ(ToString(result.error()), "device lost");
}

TEST(EvdevOperatorInput, AReadErrorIsDeviceLost) {
  // A directory opens read-only but every read fails (EISDIR): a device whose reads fail.
  test::ScratchDir dir{"teleop_opi"};
  const OperatorInputConfig config = ParseOperatorInputConfig(OneDeviceYaml(dir.Path()), "t.yaml");
  EvdevOperatorInput input{config, 0.0};
  ASSERT_TRUE(input.DeviceStatus(0).open);
  EXPECT_FALSE(input.Poll(0.01).has_value());
  EXPECT_EQ(input.DeviceStatus(0).last_errno, EISDIR);
  EXPECT_EQ(input.DeviceStatus(0).times_lost, 1U);
}

TEST(EvdevOperatorInput, ARangeLeftToADeviceThatCannotReportItMeansNotOpened) {
  test::ScratchDir dir{"teleop_opi"};
  FakeDevice device{dir.Path() / "event0"};
  const OperatorInputConfig config =
      ParseOperatorInputConfig(OneDeviceYaml(device.path(), "", ""), "t.yaml");
  EXPECT_FALSE(config.steering.raw_min.has_value());
  EvdevOperatorInput input{config, 0.0};
  EXPECT_FALSE(input.Poll(0.01).has_value());
  EXPECT_EQ(input.DeviceStatus(0).last_errno, ENOTTY);  // EVIOCGABS on a FIFO
}

TEST(EvdevOperatorInput, LosingOneOfTwoDevicesLosesTheControls) {
  test::ScratchDir dir{"teleop_opi"};
  FakeDevice wheel{dir.Path() / "event0"};
  FakeDevice pedals{dir.Path() / "event1"};
  std::string yaml = OneDeviceYaml(wheel.path());
  yaml.replace(yaml.find("axes:"), 0, "  device_2: {path: \"" + pedals.path().string() + "\"}\n");
  const std::string on_wheel = "throttle: {device: 1";
  yaml.replace(yaml.find(on_wheel), on_wheel.size(), "throttle: {device: 2");
  EvdevOperatorInput input{ParseOperatorInputConfig(yaml, "t.yaml"), 0.0};
  pedals.Abs(ABS_Z, 255);
  pedals.Syn();
  wheel.Abs(ABS_Z, 0);  // the wheel's ABS_Z is not the throttle any more
  wheel.Syn();
  InputResult result = input.Poll(0.01);
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->throttle_fraction, 1.0);
  pedals.Unplug();
  result = input.Poll(0.02);
  EXPECT_FALSE(result.has_value());
  EXPECT_TRUE(input.DeviceStatus(0).open);
  EXPECT_FALSE(input.DeviceStatus(1).open);
}

TEST(EvdevOperatorInput, MovingTransfersTheDevicesAndTheDestructorClosesThem) {
  test::ScratchDir dir{"teleop_opi"};
  FakeDevice device{dir.Path() / "event0"};
  const OperatorInputConfig config = ParseOperatorInputConfig(OneDeviceYaml(device.path()), "t");
  const auto open_fds = [] {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator{"/proc/self/fd"}) ++n;
    return n;
  };
  const std::size_t before = open_fds();
  {
    EvdevOperatorInput first{config, 0.0};
    EXPECT_EQ(open_fds(), before + 1);
    EvdevOperatorInput second{std::move(first)};
    EXPECT_EQ(open_fds(), before + 1);
    device.Press(kEnableButton);
    const InputResult result = second.Poll(0.01);
    ASSERT_TRUE(result.has_value());
    EXPECT_TRUE(result->enable);
  }
  EXPECT_EQ(open_fds(), before);
}

// --- configuration ---------------------------------------------------------------------------

TEST(OperatorInputConfig, TheShippedFileLoadsWithoutAnyDevice) {
  const OperatorInputConfig config =
      LoadOperatorInputConfig(fs::path{TELEOP_SOURCE_DIR} / "deploy/config/operator.yaml");
  ASSERT_EQ(config.devices.size(), 1U);
  EXPECT_FALSE(config.devices[0].name.empty());
  EXPECT_TRUE(config.steering.inverted);
  EXPECT_NEAR(config.max_road_wheel_angle_rad, DegToRad(30.0), 1e-12);
  EXPECT_TRUE(config.gear_up.has_value());
  ASSERT_TRUE(config.reset.has_value());
  EXPECT_EQ(config.reset->code, BTN_PINKIE);
  EXPECT_DOUBLE_EQ(config.reopen_interval_s, 0.5);
  // By name, in a directory without devices: lost, no exception.
  OperatorInputConfig here = config;
  test::ScratchDir dir{"teleop_opi"};
  here.search_directory = dir.Path();
  EvdevOperatorInput input{here, 0.0};
  EXPECT_FALSE(input.Poll(0.0).has_value());
  EXPECT_EQ(input.DeviceStatus(0).last_errno, ENODEV);
}

// The error of a config that differs from the good one by one edit.
std::string Edited(const std::string& from, const std::string& to) {
  std::string yaml = OneDeviceYaml("/dev/null");
  const std::size_t at = yaml.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not found";
  if (at != std::string::npos) yaml.replace(at, from.size(), to);
  return yaml;
}
std::string ErrorOf(const std::string& from, const std::string& to) {
  const std::string yaml = Edited(from, to);
  return test::ConfigErrorOf([&] { (void)ParseOperatorInputConfig(yaml, "op.yaml"); }).what();
}

TEST(OperatorInputConfig, ErrorsNameTheFileLineAndKey) {
  const std::string unknown =
      ErrorOf("reopen_interval_s: 0.5", "reopen_interval_s: 0.5\nreopen_intervall_s: 1");
  EXPECT_NE(unknown.find("op.yaml:"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("reopen_intervall_s: unknown key"), std::string::npos) << unknown;
  EXPECT_NE(ErrorOf("reopen_interval_s: 0.5", "").find("reopen_interval_s"), std::string::npos);
  EXPECT_NE(ErrorOf("raw_min: 0, raw_max: 1000, ", "raw_min: 0, ").find("raw_max"),
            std::string::npos);
  EXPECT_NE(ErrorOf("raw_min: 0, raw_max: 1000", "raw_min: 10, raw_max: 10").find("raw_max"),
            std::string::npos);
  EXPECT_NE(ErrorOf("dead_zone_fraction: 0.1", "dead_zone_fraction: 0.5")
                .find("dead_zone_fraction"),
            std::string::npos);
  EXPECT_NE(ErrorOf("enable: {device: 1", "enable: {device: 2").find("device"),
            std::string::npos);
  EXPECT_NE(ErrorOf("  gear_down: {device: 1, code: 292}\n", "").find("gear_down"),
            std::string::npos);
  EXPECT_NE(ErrorOf("  gear_up: {device: 1, code: 291}\n  gear_down: {device: 1, code: 292}\n",
                    "")
                .find("no button selects a gear"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{path: \"/dev/null\"}", "{path: \"/dev/null\", name: x}").find("exactly one"),
            std::string::npos);
  EXPECT_NE(ErrorOf("code: 0,", "code: 4096,").find("code"), std::string::npos);
  EXPECT_NE(ErrorOf("max_road_wheel_angle_deg: ", "max_road_wheel_angle_deg: 60 #").find(
                "max_road_wheel_angle_deg"),
            std::string::npos);
  EXPECT_NO_THROW(
      (void)ParseOperatorInputConfig(Edited("reopen_interval_s", "reopen_interval_s"), "op.yaml"));
}

// The wheel's full lock is bounded by what a driver-controls sample may carry (0.55 rad,
// 31.51 deg), not by a wider figure of the operator's file.
TEST(OperatorInputConfig, FullLockIsBoundedByTheContractsSteeringRange) {
  EXPECT_NO_THROW((void)ParseOperatorInputConfig(
      Edited("max_road_wheel_angle_deg: 30", "max_road_wheel_angle_deg: 31.5"), "op.yaml"));
  const std::string error =
      ErrorOf("max_road_wheel_angle_deg: 30", "max_road_wheel_angle_deg: 31.6");
  EXPECT_EQ(error.rfind("op.yaml:7: max_road_wheel_angle_deg: value 31.6 out of range", 0), 0U)
      << error;
}

// --- a real virtual device -------------------------------------------------------------------

// A uinput device with a wheel, two pedals and the buttons, or the reason there is none.
class UinputDevice {
 public:
  UinputDevice() {
    fd_ = UniqueFd{::open("/dev/uinput", O_WRONLY | O_NONBLOCK | O_CLOEXEC)};
    if (!fd_.valid()) {
      reason_ = std::string{"/dev/uinput: "} + std::strerror(errno);
      return;
    }
    const int fd = fd_.get();
    bool ok = ::ioctl(fd, UI_SET_EVBIT, EV_KEY) == 0 && ::ioctl(fd, UI_SET_EVBIT, EV_ABS) == 0;
    for (int code : {BTN_TRIGGER, BTN_THUMB, BTN_THUMB2, BTN_TOP, BTN_TOP2}) {
      ok = ok && ::ioctl(fd, UI_SET_KEYBIT, code) == 0;
    }
    for (std::uint16_t code : {std::uint16_t{ABS_X}, std::uint16_t{ABS_Z}, std::uint16_t{ABS_RZ}}) {
      uinput_abs_setup abs{};
      abs.code = code;
      abs.absinfo.minimum = 0;
      abs.absinfo.maximum = code == ABS_X ? 1000 : 255;
      abs.absinfo.value = code == ABS_X ? 500 : (code == ABS_RZ ? 255 : 0);
      ok = ok && ::ioctl(fd, UI_SET_ABSBIT, code) == 0 && ::ioctl(fd, UI_ABS_SETUP, &abs) == 0;
    }
    uinput_setup setup{};
    setup.id.bustype = BUS_VIRTUAL;
    name_ = "teleop test wheel " + std::to_string(::getpid());
    std::memcpy(setup.name, name_.c_str(), name_.size() + 1);
    ok = ok && ::ioctl(fd, UI_DEV_SETUP, &setup) == 0 && ::ioctl(fd, UI_DEV_CREATE) == 0;
    if (!ok) {
      reason_ = std::string{"uinput setup: "} + std::strerror(errno);
      return;
    }
    // The event node of the new device: /sys/devices/virtual/input/inputN/eventM.
    std::array<char, 64> sysname{};
    if (::ioctl(fd, UI_GET_SYSNAME(sysname.size()), sysname.data()) < 0) {
      reason_ = std::string{"UI_GET_SYSNAME: "} + std::strerror(errno);
      return;
    }
    std::error_code error;
    for (const auto& entry :
         fs::directory_iterator{fs::path{"/sys/devices/virtual/input"} / sysname.data(), error}) {
      if (entry.path().filename().string().starts_with("event")) {
        node_ = fs::path{"/dev/input"} / entry.path().filename();
      }
    }
    // devtmpfs makes the node before UI_DEV_CREATE returns; a /dev without devtmpfs (a
    // container) never gets one.
    if (node_.empty() || !fs::exists(node_)) {
      reason_ = "the uinput device has no node under /dev/input (no devtmpfs?)";
    }
  }
  ~UinputDevice() {
    if (fd_.valid()) ::ioctl(fd_.get(), UI_DEV_DESTROY);
  }
  UinputDevice(const UinputDevice&) = delete;
  UinputDevice& operator=(const UinputDevice&) = delete;

  [[nodiscard]] const std::string& unavailable_reason() const { return reason_; }
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const fs::path& node() const { return node_; }
  void Emit(std::uint16_t type, std::uint16_t code, std::int32_t value) {
    const input_event event = test_support::InputEvent(type, code, value);
    ASSERT_EQ(::write(fd_.get(), &event, sizeof event), static_cast<ssize_t>(sizeof event));
  }
  void Destroy() {
    ::ioctl(fd_.get(), UI_DEV_DESTROY);
    fd_.Reset();
  }

 private:
  UniqueFd fd_;
  std::string reason_;
  std::string name_;
  fs::path node_;
};

TEST(EvdevOperatorInput, ARealUinputDeviceFoundByNameWithItsOwnRanges) {
  UinputDevice device;
  if (!device.unavailable_reason().empty()) {
    GTEST_SKIP() << "no usable uinput device here (" << device.unavailable_reason()
                 << "); the FIFO tests cover the reader";
  }
  std::string yaml = OneDeviceYaml("/unused", "", "");
  const std::string by_path = "{path: \"/unused\"}";
  yaml.replace(yaml.find(by_path), by_path.size(), "{name: \"" + device.name() + "\"}");
  // The pedals' ranges, too, from the device.
  const std::string range = "raw_min: 0, raw_max: 255, ";
  for (int i = 0; i < 2; ++i) yaml.erase(yaml.find(range), range.size());
  const OperatorInputConfig config = ParseOperatorInputConfig(yaml, "uinput.yaml");
  EvdevOperatorInput input{config, 0.0};
  ASSERT_TRUE(input.DeviceStatus(0).open) << input.Describe();
  // A second reader of the same node: evdev hands each event to every reader in the same
  // call, so once this one can read, so can the input's.
  UniqueFd watcher{::open(device.node().c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  ASSERT_TRUE(watcher.valid());
  device.Emit(EV_ABS, ABS_X, 0);
  device.Emit(EV_ABS, ABS_Z, 255);
  device.Emit(EV_KEY, BTN_TRIGGER, 1);
  device.Emit(EV_SYN, SYN_REPORT, 0);
  pollfd ready{watcher.get(), POLLIN, 0};
  ASSERT_EQ(::poll(&ready, 1, 5000), 1);
  watcher.Reset();
  const InputResult result = input.Poll(0.01);
  ASSERT_TRUE(result.has_value()) << input.Describe();
  EXPECT_TRUE(result->enable);
  EXPECT_NEAR(result->steering_angle_rad, kMaxAngle_rad, 1e-12);
  EXPECT_NEAR(result->throttle_fraction, 1.0, 1e-12);
  EXPECT_NEAR(result->brake_fraction, 0.0, 1e-12);  // device's value: raw 255, inverted 0..255
  // Unplugged: evdev fails the next read with ENODEV.
  device.Destroy();
  EXPECT_FALSE(input.Poll(0.02).has_value());
  EXPECT_EQ(input.DeviceStatus(0).last_errno, ENODEV);
}

}  // namespace
}  // namespace teleop::master::hw

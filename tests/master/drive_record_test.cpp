// The run folder of `teleop-master drive --out`: its setup errors, a restart that keeps the
// previous folder, platform.csv's columns (the wall clock, the operator's requested controls),
// master_summary.json's keys (a demo script reads them by name), the plots and a run without
// gnuplot.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scratch_dir.hpp"
#include "teleop/master/drive_record.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/master/platform_config.hpp"

namespace teleop::master {
namespace {

// A fresh folder of the test's own, removed afterwards.
class DriveRecordTest : public ::testing::Test {
 protected:
  DriveRecordTest() : config_(LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG)) {}

  test::ScratchDir scratch_{"drive_record_test"};
  const std::filesystem::path& root_ = scratch_.Path();
  PlatformConfig config_;
  std::ostringstream log_;
};

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <class F>
std::string ErrorOf(F make) {
  try {
    make();
  } catch (const SetupError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST_F(DriveRecordTest, AFolderThatCannotBeCreatedIsAClearError) {
  // A regular file where a parent folder should be: fails for every user, root included.
  std::ofstream{root_ / "a_file"} << "x";
  const std::filesystem::path dir = root_ / "a_file" / "run";
  const std::string error = ErrorOf([&] { DriveRecord record(dir, "gnuplot", config_, log_); });
  EXPECT_NE(error.find("cannot create the run folder " + dir.string()), std::string::npos)
      << error;
  EXPECT_NE(error.find("--out"), std::string::npos) << error;
}

TEST_F(DriveRecordTest, ACsvThatCannotBeWrittenIsAClearError) {
  // platform.csv on a full disk: /dev/full takes the open but fails every write.
  const std::filesystem::path dir = root_ / "run";
  std::filesystem::create_directories(dir);
  std::filesystem::create_symlink("/dev/full", dir / "platform.csv");
  const std::string error = ErrorOf([&] { DriveRecord record(dir, "gnuplot", config_, log_); });
  EXPECT_NE(error.find("writing " + (dir / "platform.csv").string() +
                       " (--out) failed: No space left on device"),
            std::string::npos)
      << error;
}

TEST_F(DriveRecordTest, ARunFolderThatExistsIsKeptAndTheRunGetsANewName) {
  const std::filesystem::path dir = root_ / "run";
  std::filesystem::create_directories(dir);
  std::ofstream{dir / "platform.csv"} << "the previous run";
  const std::filesystem::path fresh = FreshRunFolder(dir, log_);
  EXPECT_NE(fresh, dir);
  EXPECT_EQ(fresh.parent_path(), root_);
  EXPECT_EQ(fresh.filename().string().rfind("run-", 0), 0U) << fresh;
  EXPECT_NE(log_.str().find("run folder " + dir.string() + " exists: writing " + fresh.string()),
            std::string::npos)
      << log_.str();
  EXPECT_EQ(FreshRunFolder(root_ / "new", log_), root_ / "new");
  EXPECT_EQ(ReadFile(dir / "platform.csv"), "the previous run");
}

// One engaged row of the test's run: the platform at home, the legs at `leg_m`.
LoopSnapshot SnapshotAt(const PlatformConfig& config, double now_s, PlatformMode mode,
                        double leg_m) {
  LoopSnapshot snapshot;
  snapshot.now_s = now_s;
  snapshot.mode = mode;
  for (std::size_t i = 0; i < 6; ++i) {
    snapshot.X_AB_commanded[i] = config.home[static_cast<Eigen::Index>(i)];
    snapshot.X_AB_encoder[i] = config.home[static_cast<Eigen::Index>(i)];
    snapshot.leg_length_commanded_m[i] = leg_m;
    snapshot.leg_length_encoder_m[i] = leg_m;
  }
  return snapshot;
}

TEST_F(DriveRecordTest, ASummaryThatCannotBeWrittenIsAnOutputFailureNamingIt) {
  const std::filesystem::path dir = root_ / "run";
  std::filesystem::create_directories(dir);
  std::filesystem::create_symlink("/dev/full", dir / "master_summary.json");
  DriveRecord record(dir, (root_ / "no-such-gnuplot").string(), config_, log_);
  record.Append(SnapshotAt(config_, 10.0, PlatformMode::kEngaged, 0.8));
  const std::string error = record.Finish(DriveSummary{});
  EXPECT_TRUE(record.output_failed());
  EXPECT_NE(error.find("writing " + (dir / "master_summary.json").string()), std::string::npos)
      << error;
  EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
}

TEST_F(DriveRecordTest, WithoutGnuplotTheCsvAndTheSummaryAreWrittenAndThePlotsSkipped) {
  const std::filesystem::path dir = root_ / "run";
  DriveRecord record(dir, (root_ / "no-such-gnuplot").string(), config_, log_);
  EXPECT_NE(record.plots_skipped().find("no-such-gnuplot\" was not found"), std::string::npos)
      << record.plots_skipped();
  EXPECT_NE(log_.str().find("plots skipped"), std::string::npos) << log_.str();
  EXPECT_NE(log_.str().find("gnuplot-nox"), std::string::npos) << log_.str();
  for (int row = 0; row < 5; ++row) {
    record.Append(SnapshotAt(config_, 10.0 + 0.02 * row, PlatformMode::kEngaged, 0.8));
  }
  EXPECT_EQ(record.Finish(DriveSummary{}), "") << "a missing gnuplot is not a failed run";
  EXPECT_FALSE(record.output_failed());
  EXPECT_TRUE(std::filesystem::exists(dir / "platform.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "master_summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "plots.gp")) << "for gnuplot later";
  EXPECT_FALSE(std::filesystem::exists(dir / "leg_lengths.png"));
  const std::string on_path = DriveRecord(root_ / "run2", "teleop-no-such-gnuplot", config_, log_)
                                  .plots_skipped();
  EXPECT_NE(on_path.find("was not found"), std::string::npos) << on_path;
}

// The operator never gave the word: every row 'off', or homed and parked but never engaged.
// The plots are made all the same (gnuplot fails on a plot without a point), saying so.
TEST_F(DriveRecordTest, ARunThatNeverEngagedStillGetsItsPlots) {
  for (const PlatformMode last : {PlatformMode::kOff, PlatformMode::kParked}) {
    const std::filesystem::path dir =
        root_ / (last == PlatformMode::kOff ? "never-homed" : "never-engaged");
    DriveRecord record(dir, "gnuplot", config_, log_);
    LoopSnapshot snapshot;
    snapshot.now_s = 10.0;
    for (int row = 0; row < 20; ++row) {
      snapshot.mode = row < 10 ? PlatformMode::kOff : last;
      snapshot.leg_length_encoder_m.fill(0.823);
      snapshot.leg_length_commanded_m.fill(0.823);
      record.Append(snapshot, std::nullopt);
      snapshot.now_s += 0.02;
    }
    EXPECT_EQ(record.Finish(DriveSummary{}), "") << dir;
    for (const char* png : {"leg_lengths.png", "tracking_error.png", "cue_and_pose.png"}) {
      EXPECT_TRUE(std::filesystem::exists(dir / png)) << dir / png;
    }
    EXPECT_NE(ReadFile(dir / "plots.gp").find("never engaged"), std::string::npos);
  }
}

TEST_F(DriveRecordTest, WritesOneCsvRowPerSnapshotTheSummaryAndThePlots) {
  const std::filesystem::path dir = root_ / "run";
  DriveRecord record(dir, "gnuplot", config_, log_);
  const double wall_before_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  LoopSnapshot snapshot;
  snapshot.now_s = 500.0;
  for (std::size_t i = 0; i < 6; ++i) {
    snapshot.X_AB_commanded[i] = config_.home[static_cast<Eigen::Index>(i)];
    snapshot.X_AB_encoder[i] = config_.home[static_cast<Eigen::Index>(i)];
    snapshot.leg_length_commanded_m[i] = 0.823;
    snapshot.leg_length_encoder_m[i] = 0.823;
  }
  for (int row = 0; row < 50; ++row) {
    snapshot.mode = row < 10 ? PlatformMode::kHoming : PlatformMode::kEngaged;
    snapshot.cue_fresh = row >= 20;
    snapshot.vehicle_age_s = row < 20 ? std::numeric_limits<double>::infinity() : 0.004;
    snapshot.vehicle_samples = row < 20 ? 0 : static_cast<std::uint64_t>(row - 19);
    snapshot.cue_specific_force_V_mps2 = {0.01 * row, 0.0, 9.80665};
    snapshot.X_AB_commanded[1] = config_.home[1] + 1e-4 * row;
    // The operator publishes from row 5 on: the throttle rising, the dead-man held.
    std::optional<messages::DriverControls> requested;
    if (row >= 5) {
      requested.emplace();
      requested->throttle_fraction = 0.01 * row;
      requested->brake_fraction = 0.0;
      requested->steering_angle_rad = -0.125;
      requested->gear = messages::Gear::kDrive;
      requested->enable = true;
    }
    record.Append(snapshot, requested);
    record.Append(snapshot, requested);  // a late tick finds the same cycle again: no second row
    snapshot.now_s += 0.02;
  }
  DriveSummary summary;
  summary.end_reason = DriveEndReason::kVehicleLost;
  summary.parked_at_end = true;
  summary.faults = kFaultFollowing | kFaultOverrun;
  summary.tracking_error_rms_m = 0.5e-3;
  summary.cue_age_p99_s = 0.012;
  summary.vehicle_samples = 321;
  summary.cycles = 1000;
  VehicleStop stop;
  stop.t_s = 12.5;
  stop.mode = messages::SupervisorMode::kStopping;
  stop.cause = messages::StopCause::kLinkLoss;
  stop.speed_mps = 2.25;
  summary.vehicle_stops = {stop};
  summary.vehicle_state_gaps = {{.t_s = 14.0, .duration_s = 2.5, .open = true}};
  summary.vehicle_final_mode = messages::SupervisorMode::kStopping;
  summary.estop_engagements = 2;
  summary.verdict = {kDriveExitVehicleLost, "the vehicle was lost"};
  const std::string plot_error = record.Finish(summary);
  EXPECT_EQ(plot_error, "");

  std::istringstream csv(ReadFile(dir / "platform.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,unix_time_s,mode,latched_faults,cue_fresh,cue_engagement,vehicle_age_ms,"
                         "specific_force_x_mps2,specific_force_y_mps2,specific_force_z_mps2,"
                         "angular_rate_x_radps,angular_rate_y_radps,angular_rate_z_radps,"
                         "cmd_x_m,",
                         0),
            0U)
      << header;
  EXPECT_NE(header.find(",enc_yaw_rad,pot_x_m,"), std::string::npos) << header;
  EXPECT_NE(header.find(",leg_enc6_m,requested_throttle_fraction,requested_brake_fraction,"
                        "requested_steering_angle_rad,requested_gear,requested_enable,"
                        "requested_emergency_stop"),
            std::string::npos)
      << header;
  const auto columns = [](const std::string& line) {
    return 1 + std::count(line.begin(), line.end(), ',');
  };
  EXPECT_EQ(columns(header), 7 + 6 + 18 + 12 + 6);
  std::string line;
  int rows = 0;
  std::string first;
  std::string last;
  while (std::getline(csv, line)) {
    EXPECT_EQ(columns(line), columns(header)) << line;
    (rows == 0 ? first : last) = line;
    ++rows;
  }
  EXPECT_EQ(rows, 50);
  // Time from the first row; the wall clock beside it; no age or cue input before a vehicle
  // state; the age in ms after; no requested controls before the operator's first sample.
  const auto field = [](const std::string& text, std::size_t index) {
    std::stringstream stream(text);
    std::string value;
    for (std::size_t i = 0; i <= index; ++i) std::getline(stream, value, ',');
    return value;
  };
  EXPECT_EQ(field(first, 0), "0");
  EXPECT_EQ(field(first, 2), "homing");
  EXPECT_EQ(field(first, 3), "0");  // latched faults
  EXPECT_EQ(field(first, 4), "0");  // cue fresh
  for (std::size_t i = 6; i <= 12; ++i) EXPECT_EQ(field(first, i), "") << i;
  EXPECT_EQ(first.substr(first.size() - 6), ",,,,,,") << first;
  EXPECT_EQ(last.substr(last.find(",engaged,")).rfind(",engaged,0,1,0,4,0.49,0,9.80665,", 0), 0U)
      << last;
  EXPECT_EQ(field(last, 0), "0.98");
  const std::string requested = ",0.49,0,-0.125,3,1,0";  // throttle .. dead-man, e-stop
  EXPECT_EQ(last.substr(last.size() - requested.size()), requested) << last;
  const double first_unix_s = std::stod(field(first, 1));
  const double last_unix_s = std::stod(field(last, 1));
  const double wall_after_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  // The snapshots' times are made up (500 s on the loop's clock): the wall-clock column keeps
  // their spacing, and its offset is the loop clock's from the wall clock.
  EXPECT_NEAR(last_unix_s - first_unix_s, 0.98, 1e-3);
  const double monotonic_now_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  EXPECT_GE(first_unix_s, wall_before_s - monotonic_now_s + 500.0 - 1.0);
  EXPECT_LE(first_unix_s, wall_after_s - monotonic_now_s + 500.0 + 1.0);

  const nlohmann::json json = nlohmann::json::parse(ReadFile(dir / "master_summary.json"));
  std::set<std::string> keys;
  for (const auto& [key, value] : json.items()) {
    keys.insert(key);
  }
  EXPECT_EQ(keys, (std::set<std::string>{
                      "tracking_error_rms_mm", "tracking_error_max_mm", "tracking_error_rms_mrad",
                      "tracking_error_max_mrad", "cue_age_ms", "vehicle_states_received",
                      "cue_active_s", "end_reason", "latched_faults", "parked_at_end", "loop",
                      "vehicle_stops", "vehicle_state_gaps", "vehicle_mode_changes",
                      "vehicle_final_mode", "emergency_stop", "exit_status", "exit_reason"}));
  ASSERT_EQ(json["vehicle_stops"].size(), 1U);
  EXPECT_EQ(json["vehicle_stops"][0]["cause"], "link_loss");
  EXPECT_EQ(json["vehicle_stops"][0]["mode"], "stopping");
  EXPECT_EQ(json["vehicle_stops"][0]["owner"], "uncommanded");
  EXPECT_DOUBLE_EQ(json["vehicle_stops"][0]["t_s"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(json["vehicle_stops"][0]["speed_mps"].get<double>(), 2.25);
  EXPECT_EQ(json["vehicle_stops"][0]["after_operator"], false);
  EXPECT_DOUBLE_EQ(json["vehicle_state_gaps"][0]["duration_s"].get<double>(), 2.5);
  EXPECT_EQ(json["vehicle_final_mode"], "stopping");
  EXPECT_EQ(json["emergency_stop"]["engagements"].get<int>(), 2);
  EXPECT_EQ(json["exit_status"].get<int>(), 3);
  EXPECT_EQ(json["exit_reason"], "the vehicle was lost");
  EXPECT_DOUBLE_EQ(json["tracking_error_rms_mm"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(json["cue_age_ms"]["p99"].get<double>(), 12.0);
  EXPECT_TRUE(json["cue_age_ms"].contains("p50"));
  EXPECT_TRUE(json["cue_age_ms"].contains("max"));
  EXPECT_EQ(json["vehicle_states_received"].get<int>(), 321);
  EXPECT_EQ(json["end_reason"], "vehicle_lost");
  EXPECT_EQ(json["latched_faults"], (nlohmann::json{"following error", "overrun streak"}));
  EXPECT_EQ(json["parked_at_end"], true);
  EXPECT_EQ(json["loop"]["cycles"].get<int>(), 1000);
  EXPECT_TRUE(json["loop"].contains("overruns"));
  EXPECT_TRUE(json["loop"].contains("cycle_max_us"));

  for (const char* png : {"cue_and_pose.png", "leg_lengths.png", "tracking_error.png"}) {
    ASSERT_TRUE(std::filesystem::exists(dir / png)) << png;
    EXPECT_GT(std::filesystem::file_size(dir / png), 1000U) << png;
  }
}

TEST(EndReason, NamesAreTheOnesTheSummaryPromises) {
  EXPECT_STREQ(EndReasonName(DriveEndReason::kDuration), "duration");
  EXPECT_STREQ(EndReasonName(DriveEndReason::kSignal), "signal");
  EXPECT_STREQ(EndReasonName(DriveEndReason::kVehicleLost), "vehicle_lost");
  EXPECT_STREQ(EndReasonName(DriveEndReason::kFault), "fault");
  EXPECT_STREQ(EndReasonName(DriveEndReason::kHomingFailed), "homing_failed");
}

}  // namespace
}  // namespace teleop::master

// teleop-slave --summary, through the real binary with its simulated vehicle and the
// scenario's scripted driver (no DDS): the JSON parses, its distance is the integral of the
// speed the CSV log shows, and its stops name the right causes for a drive towards a pole
// (the supervisor's obstacle stop) followed by the operator's emergency stop; and a link loss
// and a fault stop are named as such. Also the run's logs: the CSV's wall-clock column, the
// bus in candump's log format (--can-log), and a restart that keeps the previous run's files.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <regex>
#include <set>

#include "can_decode.hpp"
#include "scratch_dir.hpp"
#include "subprocess.hpp"
#include "teleop/can/vehicle_protocol.hpp"

namespace {

// Armed at 0 s, throttle 0.5 from 0.5 s towards a pole 12 m ahead (the driver never brakes),
// the operator's emergency stop at 7.5 s, while the supervisor holds the vehicle short of it.
constexpr const char* kScenario = R"(name: summary
duration_s: 8.5
start: {x_m: 0, y_m: 0, yaw_deg: 0}
obstacles:
  obstacle_1: {shape: circle, center_m: [12, 0], radius_m: 0.3}
timeline:
  event_1: {time_s: 0, enable: true, gear: drive, throttle_fraction: 0, brake_fraction: 0.4,
            steering_angle_deg: 0}
  event_2: {time_s: 0.5, brake_fraction: 0, throttle_fraction: 0.5}
  event_3: {time_s: 7.5, emergency_stop: true}
)";

// Runs the binary to its end, within two minutes; its exit status, or -1. Its output goes to
// the test's.
int RunSlave(std::vector<std::string> args) {
  teleop::test::Subprocess slave{std::move(args)};
  const std::optional<int> code = slave.Wait(std::chrono::minutes{2});
  std::cout << slave.Out() << slave.Err();
  return code.value_or(-1);
}

// `folder`, once it holds the scenario above as summary.yaml.
const std::filesystem::path& WithScenario(const teleop::test::ScratchDir& folder) {
  std::ofstream(folder / "summary.yaml") << kScenario;
  return folder.Path();
}

// Runs the scenario for 4.5 s with the extra options (a link loss, a fault) and returns the
// --summary JSON; `name` keeps the test's files apart.
nlohmann::json SummaryOfShortRun(const std::string& name, std::vector<std::string> extra) {
  const teleop::test::ScratchDir folder{name};
  const std::filesystem::path dir = WithScenario(folder);
  const std::filesystem::path scenario = dir / "summary.yaml";
  const std::filesystem::path json = dir / "slave_summary.json";
  std::vector<std::string> args{TELEOP_SLAVE_BINARY, "--sim", "--scenario", scenario.string(),
                                "--duration", "4.5", "--summary", json.string(), "--priority",
                                "0"};
  args.insert(args.end(), extra.begin(), extra.end());
  EXPECT_EQ(RunSlave(args), 0);
  std::ifstream json_in(json);
  nlohmann::json summary = json_in.good() ? nlohmann::json::parse(json_in) : nlohmann::json{};
  return summary;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  return fields;
}

TEST(SlaveSummary, NamesTheObstacleAndTheEmergencyStopAndIntegratesTheSpeed) {
  const teleop::test::ScratchDir folder{"slave_summary_test"};
  const std::filesystem::path dir = WithScenario(folder);
  const std::filesystem::path scenario = dir / "summary.yaml";
  const std::filesystem::path csv = dir / "slave.csv";
  const std::filesystem::path json = dir / "slave_summary.json";

  // When the slave runs the scenario with --log and --summary.
  ASSERT_EQ(RunSlave({TELEOP_SLAVE_BINARY, "--sim", "--scenario", scenario.string(), "--log",
                      csv.string(), "--summary", json.string(), "--priority", "0"}),
            0);

  // Then the summary parses and has every part.
  std::ifstream json_in(json);
  ASSERT_TRUE(json_in.good());
  const nlohmann::json summary = nlohmann::json::parse(json_in);
  for (const char* key : {"distance_m", "top_speed_mps", "stops", "operator_to_vehicle_latency",
                          "rejected_commands", "latched_faults", "final_mode"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }

  // Its distance is the log's speed integral (each cycle's speed held since the previous).
  std::ifstream csv_in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(csv_in, line));
  const std::vector<std::string> header = SplitCsv(line);
  std::size_t t_col = header.size(), speed_col = header.size();
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "t_s") t_col = i;
    if (header[i] == "speed_mps") speed_col = i;
  }
  ASSERT_LT(t_col, header.size());
  ASSERT_LT(speed_col, header.size());
  double integral_m = 0.0, previous_t = 0.0, top_mps = 0.0;
  bool first = true;
  while (std::getline(csv_in, line)) {
    const std::vector<std::string> fields = SplitCsv(line);
    ASSERT_GT(fields.size(), std::max(t_col, speed_col));
    const double t = std::stod(fields[t_col]);
    const double speed = std::abs(std::stod(fields[speed_col]));
    if (!first) integral_m += speed * (t - previous_t);
    first = false;
    previous_t = t;
    top_mps = std::max(top_mps, speed);
  }
  const double distance_m = summary["distance_m"].get<double>();
  EXPECT_GT(distance_m, 3.0) << "it drove";
  EXPECT_NEAR(distance_m, integral_m, 0.002 * integral_m + 0.01);
  EXPECT_NEAR(summary["top_speed_mps"].get<double>(), top_mps, 0.001);

  // Two stops: the supervisor's for the pole while moving, then the emergency stop.
  const nlohmann::json& stops = summary["stops"];
  ASSERT_EQ(stops.size(), 2U) << stops.dump();
  EXPECT_EQ(stops[0]["cause"], "obstacle");
  EXPECT_GT(stops[0]["speed_mps"].get<double>(), 1.0);
  EXPECT_LT(stops[0]["t_s"].get<double>(), 7.5);
  EXPECT_EQ(stops[1]["cause"], "emergency_stop");
  EXPECT_EQ(stops[1]["faults"], "estop_command");
  EXPECT_NEAR(stops[1]["t_s"].get<double>(), 7.5, 0.05);
  EXPECT_LT(std::abs(stops[1]["speed_mps"].get<double>()), 0.05) << "already held";
  EXPECT_EQ(summary["final_mode"], "emergency_stop");
  EXPECT_EQ(summary["latched_faults"], nlohmann::json::array({"estop_command"}));
  EXPECT_EQ(summary["rejected_commands"]["total"], 0);
  // The scripted driver stamps its commands with the cycle's time: every accepted command has
  // a latency sample, the frame's no shorter than the cycle's.
  const nlohmann::json& latency = summary["operator_to_vehicle_latency"];
  EXPECT_GT(latency["commands_accepted"].get<int>(), 500);  // 100 Hz for 8.5 s
  EXPECT_EQ(latency["to_can_command_frame"]["samples"], latency["commands_accepted"]);
  EXPECT_GE(latency["to_can_command_frame"]["p50_ms"].get<double>(),
            latency["to_applying_cycle"]["p50_ms"].get<double>());
}

// The same drive, but the scripted driver falls silent at 3 s while the vehicle moves: one
// stop, for link loss, at speed.
TEST(SlaveSummary, NamesALinkLoss) {
  const nlohmann::json summary =
      SummaryOfShortRun("slave_summary_link_test", {"--link-loss-at", "3"});
  const nlohmann::json& stops = summary["stops"];
  ASSERT_EQ(stops.size(), 1U) << stops.dump();
  EXPECT_EQ(stops[0]["cause"], "link_loss");
  EXPECT_GT(stops[0]["t_s"].get<double>(), 3.0);
  EXPECT_LT(stops[0]["t_s"].get<double>(), 3.5);
  EXPECT_GT(stops[0]["speed_mps"].get<double>(), 0.5);
  EXPECT_EQ(summary["final_mode"], "stopping");
  EXPECT_EQ(summary["latched_faults"], nlohmann::json::array());
}

// The same drive with the brake ECU's feedback frame stopping at 3 s: a fault stop that names
// the fault.
TEST(SlaveSummary, NamesAFaultStopAndItsFault) {
  const nlohmann::json summary =
      SummaryOfShortRun("slave_summary_fault_test", {"--fault", "stop:0x182@3"});
  const nlohmann::json& stops = summary["stops"];
  ASSERT_EQ(stops.size(), 1U) << stops.dump();
  EXPECT_EQ(stops[0]["cause"], "fault");
  EXPECT_EQ(stops[0]["faults"], "feedback_timeout:brake");
  EXPECT_GT(stops[0]["t_s"].get<double>(), 3.0);
  EXPECT_GT(stops[0]["speed_mps"].get<double>(), 0.5);
  EXPECT_EQ(summary["final_mode"], "fault_stop");
  EXPECT_EQ(summary["latched_faults"], nlohmann::json::array({"feedback_timeout:brake"}));
  // The silent brake ECU's feedback is one timeout in the CAN input's counts; the clean
  // in-process bus has no rejected frame and no error frame.
  const nlohmann::json& can = summary["can_inputs"];
  EXPECT_GE(can["e2e_rejected"]["timeout"].get<int>(), 1) << can.dump();
  EXPECT_EQ(can["e2e_rejected"]["crc"], 0) << can.dump();
  EXPECT_EQ(can["e2e_rejected"]["counter_conflict"], 0) << can.dump();
  EXPECT_EQ(can["unknown_ids"], 0) << can.dump();
  EXPECT_EQ(can["error_frames"]["total"], 0) << can.dump();
  EXPECT_GT(can["frames_used"].get<int>(), 1000) << can.dump();
  // Per message: the brake feedback stopped at 3 s, the wheel speeds went on; every ECU's
  // epoch was found once, from the first frames.
  const nlohmann::json& by_message = can["by_message"];
  ASSERT_EQ(by_message.size(), 19U) << by_message.dump();
  EXPECT_GT(by_message["WheelSpeeds"]["used"].get<int>(), 400) << by_message.dump();
  EXPECT_EQ(by_message["WheelSpeeds"]["crc"], 0) << by_message.dump();
  EXPECT_LT(by_message["BrakeFeedback"]["used"].get<int>(),
            by_message["WheelSpeeds"]["used"].get<int>()) << by_message.dump();
  EXPECT_EQ(can["epoch_synchronisations"], 5) << can.dump();
}

}  // namespace

namespace {

double UnixSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A candump log line's frame: "(stamp) iface ID#DATA".
struct LoggedFrame {
  double stamp_s = 0.0;
  std::string interface_name;
  teleop::can::CanFrame frame;
};

std::optional<LoggedFrame> ParseCandumpLine(const std::string& line) {
  static const std::regex kLine(R"(^\((\d{10}\.\d{6})\) (\S+) ([0-9A-F]{3}|[0-9A-F]{8})#((?:[0-9A-F]{2}){0,8})$)");
  std::smatch match;
  if (!std::regex_match(line, match, kLine)) return std::nullopt;
  LoggedFrame logged;
  logged.stamp_s = std::stod(match[1].str());
  logged.interface_name = match[2].str();
  logged.frame.id = static_cast<std::uint32_t>(std::stoul(match[3].str(), nullptr, 16));
  logged.frame.extended = match[3].length() == 8;
  const std::string data = match[4].str();
  logged.frame.dlc = static_cast<std::uint8_t>(data.size() / 2);
  for (std::size_t i = 0; i < logged.frame.dlc; ++i) {
    logged.frame.data[i] = static_cast<std::uint8_t>(std::stoul(data.substr(2 * i, 2), nullptr, 16));
  }
  return logged;
}

std::size_t LineCount(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::size_t count = 0;
  for (std::string line; std::getline(in, line);) ++count;
  return count;
}

TEST(SlaveLogs, TheCanLogHoldsEveryFrameInCandumpsFormatAndTheCsvTheWallClock) {
  const teleop::test::ScratchDir folder{"slave_logs_test"};
  const std::filesystem::path dir = WithScenario(folder);
  const std::filesystem::path scenario = dir / "summary.yaml";
  const std::filesystem::path csv = dir / "slave.csv";
  const std::filesystem::path can_log = dir / "bus.log";

  // When the slave drives 2 s with --log and --can-log.
  const double before_s = UnixSeconds();
  ASSERT_EQ(RunSlave({TELEOP_SLAVE_BINARY, "--sim", "--scenario", scenario.string(), "--duration",
                      "2", "--log", csv.string(), "--can-log", can_log.string(), "--priority",
                      "0"}),
            0);
  const double after_s = UnixSeconds();

  // Then every line of the CAN log is a candump line of the in-process bus ("sim"), stamped
  // within the run, in time order; the slave's commands and the ECUs' feedback are both there
  // and each decodes with the protocol's codec.
  std::ifstream log_in(can_log);
  std::set<std::uint32_t> ids;
  std::size_t lines = 0, steering_commands = 0;
  double previous_s = 0.0;
  for (std::string line; std::getline(log_in, line);) {
    ++lines;
    const std::optional<LoggedFrame> logged = ParseCandumpLine(line);
    ASSERT_TRUE(logged.has_value()) << "not a candump log line: " << line;
    EXPECT_EQ(logged->interface_name, "sim");
    EXPECT_GE(logged->stamp_s, before_s - 1e-6);
    EXPECT_LE(logged->stamp_s, after_s);
    EXPECT_GE(logged->stamp_s, previous_s) << line;
    previous_s = logged->stamp_s;
    ids.insert(logged->frame.id);
    if (logged->frame.id == teleop::can::message_id::kSteeringCommand) {
      ++steering_commands;
      EXPECT_TRUE(teleop::test::DecodeInAnyEpoch<teleop::can::SteeringCommand>(logged->frame).has_value())
          << line;
    }
  }
  EXPECT_GT(lines, 100U);
  EXPECT_GT(steering_commands, 10U);
  for (const std::uint32_t id : {teleop::can::message_id::kSteeringCommand,
                                 teleop::can::message_id::kBrakeCommand,
                                 teleop::can::message_id::kSteeringFeedback,
                                 teleop::can::message_id::kWheelSpeeds}) {
    EXPECT_TRUE(ids.contains(id)) << "no frame of id 0x" << std::hex << id;
  }

  // And the CSV's unix_time_s is the wall clock within the run, never going back, and it
  // advances with t_s.
  std::ifstream csv_in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(csv_in, line));
  const std::vector<std::string> header = SplitCsv(line);
  ASSERT_GE(header.size(), 2U);
  EXPECT_EQ(header[0], "t_s");
  EXPECT_EQ(header[1], "unix_time_s");
  double first_unix_s = 0.0, last_unix_s = 0.0, last_t_s = 0.0;
  std::size_t rows = 0;
  while (std::getline(csv_in, line)) {
    const std::vector<std::string> fields = SplitCsv(line);
    ASSERT_GE(fields.size(), 2U);
    const double unix_s = std::stod(fields[1]);
    EXPECT_GE(unix_s, before_s - 1e-6);
    EXPECT_LE(unix_s, after_s);
    if (rows == 0) first_unix_s = unix_s;
    EXPECT_GE(unix_s, last_unix_s);
    last_unix_s = unix_s;
    last_t_s = std::stod(fields[0]);
    ++rows;
  }
  ASSERT_GT(rows, 100U);
  EXPECT_GT(last_unix_s - first_unix_s, 0.5 * last_t_s) << "the wall clock advances with t_s";

  // When the slave restarts with the same options, the first run's files are kept as they
  // were and the second run writes new ones beside them.
  const std::size_t csv_lines = LineCount(csv), can_lines = LineCount(can_log);
  ASSERT_EQ(RunSlave({TELEOP_SLAVE_BINARY, "--sim", "--scenario", scenario.string(), "--duration",
                      "0.5", "--log", csv.string(), "--can-log", can_log.string(), "--priority",
                      "0"}),
            0);
  EXPECT_EQ(LineCount(csv), csv_lines);
  EXPECT_EQ(LineCount(can_log), can_lines);
  std::size_t csv_files = 0, log_files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("slave") && name.ends_with(".csv")) ++csv_files;
    if (name.starts_with("bus") && name.ends_with(".log")) ++log_files;
  }
  EXPECT_EQ(csv_files, 2U);
  EXPECT_EQ(log_files, 2U);
}

}  // namespace

namespace {

// A CAN log or CSV that cannot be created (a missing folder, a folder given as the file) is bad
// setup: exit 2 before the run.
TEST(SlaveLogs, AnOutputThatCannotBeCreatedIsASetupError) {
  const teleop::test::ScratchDir folder{"slave_logs_setup_test"};
  const std::filesystem::path dir = WithScenario(folder);
  const std::string scenario = (dir / "summary.yaml").string();
  for (const std::vector<std::string>& output :
       {std::vector<std::string>{"--can-log", (dir / "missing" / "bus.log").string()},
        std::vector<std::string>{"--can-log", dir.string()},
        std::vector<std::string>{"--log", (dir / "missing" / "slave.csv").string()}}) {
    std::vector<std::string> args{TELEOP_SLAVE_BINARY, "--sim", "--scenario", scenario,
                                  "--duration", "0.5", "--priority", "0"};
    args.insert(args.end(), output.begin(), output.end());
    EXPECT_EQ(RunSlave(args), 2) << output[0] << " " << output[1];
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
}

}  // namespace

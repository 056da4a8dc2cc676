// teleop-slave --summary, through the real binary with its simulated vehicle and the
// scenario's scripted driver (no DDS): the JSON parses, its distance is the integral of the
// speed the CSV log shows, and its stops name the right causes for a drive towards a pole
// (the supervisor's obstacle stop) followed by the operator's emergency stop; and a link loss
// and a fault stop are named as such.

#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

extern char** environ;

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

// Runs the binary to its end; its exit status, or -1.
int RunSlave(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Runs the scenario for 4.5 s with the extra options (a link loss, a fault) and returns the
// --summary JSON; `name` keeps the test's files apart.
nlohmann::json SummaryOfShortRun(const std::string& name, std::vector<std::string> extra) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path scenario = dir / "summary.yaml";
  std::ofstream(scenario) << kScenario;
  const std::filesystem::path json = dir / "slave_summary.json";
  std::vector<std::string> args{TELEOP_SLAVE_BINARY, "--sim", "--scenario", scenario.string(),
                                "--duration", "4.5", "--summary", json.string(), "--priority",
                                "0"};
  args.insert(args.end(), extra.begin(), extra.end());
  EXPECT_EQ(RunSlave(args), 0);
  std::ifstream json_in(json);
  nlohmann::json summary = json_in.good() ? nlohmann::json::parse(json_in) : nlohmann::json{};
  std::filesystem::remove_all(dir);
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
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("slave_summary_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path scenario = dir / "summary.yaml";
  std::ofstream(scenario) << kScenario;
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
  std::filesystem::remove_all(dir);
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
}

}  // namespace

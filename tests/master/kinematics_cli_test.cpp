// Runs the real `teleop-master kinematics ...` binary as a user would, JSON lines on its stdin.

#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "subprocess.hpp"
#include "scratch_dir.hpp"

namespace {

struct RunResult {
  int exit_status = -1;
  std::vector<std::string> lines;  // stdout, line by line
  std::string stderr_text;
};

// Runs the master with `arguments` (words separated by spaces), feeding `input` on stdin,
// within two minutes (exit status -1 if it did not end).
RunResult RunMaster(const std::string& arguments, const std::string& input) {
  const teleop::test::ScratchDir dir{"teleop_cli"};
  const auto in_path = dir / "in.jsonl";
  std::ofstream(in_path) << input;
  std::vector<std::string> argv{TELEOP_MASTER_BINARY};
  std::istringstream words{arguments};
  for (std::string word; words >> word;) argv.push_back(word);
  teleop::test::Subprocess master{argv, in_path};
  RunResult result;
  result.exit_status = master.Wait(std::chrono::minutes{2}).value_or(-1);
  std::istringstream lines(master.Out());
  for (std::string line; std::getline(lines, line);) {
    result.lines.push_back(line);
  }
  result.stderr_text = master.Err();
  return result;
}

// The thesis platform's leg i at a pose, computed here from the reference numbers alone so
// that the CLI is checked against something it did not compute.
double ReferenceLegLength(int leg, const std::array<double, 6>& pose) {
  constexpr std::array<double, 6> base_deg{10, 110, 130, 230, 250, 350};
  constexpr std::array<double, 6> platform_deg{50, 70, 170, 190, 290, 310};
  const auto i = static_cast<std::size_t>(leg);
  const double deg = std::numbers::pi / 180.0;
  const double ax = 0.2125 * std::cos(base_deg[i] * deg);
  const double ay = 0.2125 * std::sin(base_deg[i] * deg);
  const double bx = 0.1625 * std::cos(platform_deg[i] * deg);
  const double by = 0.1625 * std::sin(platform_deg[i] * deg);
  const double cr = std::cos(pose[3]), sr = std::sin(pose[3]);
  const double cp = std::cos(pose[4]), sp = std::sin(pose[4]);
  const double cy = std::cos(pose[5]), sy = std::sin(pose[5]);
  // R = Rz(yaw) Ry(pitch) Rx(roll) applied to (bx, by, 0).
  const double rx = cy * cp * bx + (cy * sp * sr - sy * cr) * by;
  const double ry = sy * cp * bx + (sy * sp * sr + cy * cr) * by;
  const double rz = -sp * bx + cp * sr * by;
  return std::hypot(pose[0] + rx - ax, pose[1] + ry - ay, pose[2] + rz);
}

constexpr double kHomeZ = 0.811586;  // the reference sheet's z0, to 6 digits

TEST(KinematicsCli, IkGivesTheReferenceLegLengths) {
  const std::vector<std::array<double, 6>> poses{
      {0, 0, kHomeZ, 0, 0, 0},
      {0.05, -0.03, kHomeZ + 0.02, 0.1, -0.2, 0.3},
      {-0.1, 0.1, kHomeZ - 0.1, -0.3, 0.25, -0.4},
      {0, 0, 0.3, 0, 0, 0}};  // far below the shortest legs
  std::string input;
  for (const auto& pose : poses) {
    input += nlohmann::json{{"pose", pose}}.dump() + "\n";
  }
  const RunResult run = RunMaster("kinematics ik", input);
  ASSERT_EQ(run.exit_status, 3) << run.stderr_text;  // every line answered, one pose out of reach
  ASSERT_EQ(run.lines.size(), poses.size());
  for (std::size_t p = 0; p < poses.size(); ++p) {
    const auto output = nlohmann::json::parse(run.lines[p]);
    bool all_within = true;
    for (int leg = 0; leg < 6; ++leg) {
      const double expected = ReferenceLegLength(leg, poses[p]);
      EXPECT_NEAR(output["legs"][static_cast<std::size_t>(leg)].get<double>(), expected, 1e-12);
      all_within = all_within && expected >= 0.698 && expected <= 0.948;
    }
    EXPECT_EQ(output["reachable"].get<bool>(), all_within) << run.lines[p];
  }
  EXPECT_NEAR(nlohmann::json::parse(run.lines[0])["legs"][0].get<double>(), 0.823, 1e-6);
  const auto unreachable = nlohmann::json::parse(run.lines[3]);
  EXPECT_FALSE(unreachable["reachable"].get<bool>());
  // Every leg is too short at z = 0.3 m: the limits name all six, against the minimum.
  ASSERT_EQ(unreachable["limits"].size(), 6u) << run.lines[3];
  EXPECT_EQ(unreachable["limits"][0]["leg"], 1);
  EXPECT_EQ(unreachable["limits"][5]["leg"], 6);
  EXPECT_EQ(unreachable["limits"][0]["bound"], "min");
  EXPECT_NEAR(unreachable["limits"][0]["limit"].get<double>(), 0.698, 1e-9);
  EXPECT_FALSE(nlohmann::json::parse(run.lines[0]).contains("limits"));
}

// Every pose within reach: exit 0.
TEST(KinematicsCli, IkExitsZeroWhenEveryPoseIsWithinReach) {
  const RunResult run = RunMaster("kinematics ik", R"({"pose":[0, 0, 0.811586, 0, 0, 0]})" "\n"
                                                   R"({"pose":[0.05, 0, 0.811586, 0, 0.1, 0]})" "\n");
  EXPECT_EQ(run.exit_status, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 2u);
}

TEST(KinematicsCli, FkInvertsIkThroughThePipeAtFullPrecision) {
  const std::array<double, 6> pose{0.04, -0.07, kHomeZ + 0.05, 0.2, -0.1, 0.35};
  const RunResult ik = RunMaster("kinematics ik", nlohmann::json{{"pose", pose}}.dump() + "\n");
  ASSERT_EQ(ik.exit_status, 0);
  ASSERT_EQ(ik.lines.size(), 1u);
  const auto legs = nlohmann::json::parse(ik.lines[0])["legs"];
  const RunResult fk = RunMaster("kinematics fk", nlohmann::json{{"legs", legs}}.dump() + "\n");
  ASSERT_EQ(fk.exit_status, 0) << fk.stderr_text;
  ASSERT_EQ(fk.lines.size(), 1u);
  const auto output = nlohmann::json::parse(fk.lines[0]);
  EXPECT_TRUE(output["converged"].get<bool>()) << fk.lines[0];
  EXPECT_GE(output["iterations"].get<int>(), 1);
  EXPECT_LT(output["residual"].get<double>(), 1e-12);
  EXPECT_FALSE(output.contains("reason"));
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(output["pose"][i].get<double>(), pose[i], 1e-12) << "axis " << i;
  }
}

TEST(KinematicsCli, FkOnThePotentiometerHexapodWithAGuess) {
  // At home the potentiometers have their own lengths; solving them as actuator legs must
  // give another pose than solving them on the sensor hexapod.
  const std::array<double, 6> home{0, 0, kHomeZ, 0, 0, 0};
  const RunResult probe = RunMaster(
      "kinematics fk",
      nlohmann::json{{"legs", {0.823, 0.823, 0.823, 0.823, 0.823, 0.823}}, {"guess", home}}
              .dump() +
          "\n" +
          nlohmann::json{{"legs", {0.823, 0.823, 0.823, 0.823, 0.823, 0.823}},
                         {"sensor", true}}
              .dump() +
          "\n");
  ASSERT_EQ(probe.exit_status, 0) << probe.stderr_text;
  ASSERT_EQ(probe.lines.size(), 2u);
  const auto actuator = nlohmann::json::parse(probe.lines[0]);
  const auto sensor = nlohmann::json::parse(probe.lines[1]);
  EXPECT_NEAR(actuator["pose"][2].get<double>(), kHomeZ, 1e-6);
  ASSERT_TRUE(sensor["converged"].get<bool>()) << probe.lines[1];
  // Potentiometer radii 0.19 / 0.15 m with 40 deg between paired joints: a level pose at
  // sqrt(0.823^2 - |a - b|^2) is the only one with all six at 0.823 m.
  const double span_squared = 0.19 * 0.19 + 0.15 * 0.15 - 2 * 0.19 * 0.15 *
                                                               std::cos(40 * std::numbers::pi / 180);
  EXPECT_NEAR(sensor["pose"][2].get<double>(), std::sqrt(0.823 * 0.823 - span_squared), 1e-12);
  for (const std::size_t axis : {0u, 1u, 3u, 4u, 5u}) {
    EXPECT_NEAR(sensor["pose"][axis].get<double>(), 0.0, 1e-12);
  }
}

TEST(KinematicsCli, FkReportsWhyItDidNotConverge) {
  const RunResult run = RunMaster(
      "kinematics fk",
      R"({"legs":[0.70, 0.94, 0.70, 0.94, 0.70, 0.94]})" "\n"
      R"({"legs":[0.823, 0.823, 0.823, 0.823, 0.823, 2.0]})" "\n"
      R"({"legs":[0.823, 0.823, 0.823, 0.823, 0.823, -0.8]})" "\n");
  ASSERT_EQ(run.lines.size(), 3u);
  for (const std::string& line : run.lines) {
    const auto output = nlohmann::json::parse(line);
    ASSERT_TRUE(output.contains("converged")) << line;
    for (const auto& value : output["pose"]) {
      EXPECT_TRUE(value.is_number()) << line;  // never null (NaN)
    }
  }
  EXPECT_FALSE(nlohmann::json::parse(run.lines[1])["converged"].get<bool>());
  EXPECT_EQ(nlohmann::json::parse(run.lines[1])["reason"], "length out of range");
  EXPECT_FALSE(nlohmann::json::parse(run.lines[2])["converged"].get<bool>());
  EXPECT_EQ(run.exit_status, 3);  // answers, not bad lines, and the answer is "no"
}

TEST(KinematicsCli, WorkspaceIsOneObjectWithTwelveExcursions) {
  const RunResult run = RunMaster("kinematics workspace", "");
  ASSERT_EQ(run.exit_status, 0) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 1u);
  const auto report = nlohmann::json::parse(run.lines[0]);
  ASSERT_EQ(report["axes"].size(), 12u);
  for (const auto& axis : report["axes"]) {
    EXPECT_GT(axis["excursion"].get<double>(), 0.0) << axis;
    EXPECT_TRUE(axis.contains("table2")) << axis;
    EXPECT_TRUE(axis["limited_by"].is_object()) << axis;
  }
  EXPECT_EQ(report["axes"][0]["axis"], "x");
  EXPECT_EQ(report["axes"][0]["direction"], "+");
  EXPECT_EQ(report["axes"][11]["axis"], "yaw");
  EXPECT_EQ(report["axes"][11]["direction"], "-");
}

TEST(KinematicsCli, MalformedLinesGetAnErrorEachAndProcessingGoesOn) {
  const std::string good = R"({"pose":[0, 0, 0.811586, 0, 0, 0]})";
  const RunResult run = RunMaster("kinematics ik", good + "\n" +
                                                       "not json\n" +
                                                       R"({"pose":[1, 2]})" "\n" +
                                                       R"({"pose":[0, 0, 0.8, 0, 0, "a"]})" "\n" +
                                                       "[1, 2, 3]\n" +
                                                       "\n" +  // blank lines are skipped
                                                       R"({"pose":[0,0,0.8,0,0,0],"extra":1})" "\n" +
                                                       R"({"pose":[1e999,0,0.8,0,0,0]})" "\n" +
                                                       good + "\n");
  EXPECT_EQ(run.exit_status, 1);
  ASSERT_EQ(run.lines.size(), 8u);
  EXPECT_TRUE(nlohmann::json::parse(run.lines[0]).contains("legs"));
  const std::array<std::string, 6> expected_prefix{"line 2: ", "line 3: ", "line 4: ",
                                                   "line 5: ", "line 7: ", "line 8: "};
  for (std::size_t i = 0; i < expected_prefix.size(); ++i) {
    const auto output = nlohmann::json::parse(run.lines[i + 1]);
    ASSERT_TRUE(output.contains("error")) << run.lines[i + 1];
    EXPECT_EQ(output["error"].get<std::string>().rfind(expected_prefix[i], 0), 0u)
        << run.lines[i + 1];
  }
  EXPECT_TRUE(nlohmann::json::parse(run.lines[7]).contains("legs"));
}

// Bytes that are not UTF-8, a member given twice and numbers that make the answer infinite
// each get their own error line; the lines after them are answered, and the exit status is 1.
TEST(KinematicsCli, HostileLinesGetTheirOwnErrorAndTheRestAreAnswered) {
  const std::string good = R"({"pose":[0, 0, 0.811586, 0, 0, 0]})";
  const RunResult run = RunMaster(
      "kinematics ik", good + "\n" + "{\"pose\":\"\xff\xfe\"}\n" + "\xc3\x28\n" +
                           R"({"pose":[0, 0, 0.8, 0, 0, 0], "pose":[1, 1, 1, 1, 1, 1]})" "\n" +
                           R"({"pose":[1e200, 0, 0.8, 0, 0, 0]})" "\n" + good + "\n");
  EXPECT_EQ(run.exit_status, 1) << run.stderr_text;
  ASSERT_EQ(run.lines.size(), 6u) << run.stderr_text;
  for (const std::size_t i : {1u, 2u, 3u, 4u}) {
    const auto output = nlohmann::json::parse(run.lines[i]);  // still JSON, whatever came in
    ASSERT_TRUE(output.contains("error")) << run.lines[i];
    EXPECT_EQ(output["error"].get<std::string>().rfind("line " + std::to_string(i + 1) + ": ", 0),
              0u)
        << run.lines[i];
  }
  EXPECT_NE(run.lines[3].find("given twice"), std::string::npos) << run.lines[3];
  EXPECT_NE(run.lines[4].find("not finite"), std::string::npos) << run.lines[4];
  EXPECT_TRUE(nlohmann::json::parse(run.lines[5]).contains("legs"));

  const RunResult dynamics = RunMaster(
      "kinematics dynamics",
      R"({"pose":[0, 0, 0.811586, 0, 0, 0], "twist":[0, 0, 0, 1e308, 1e308, 0], "accel":[0, 0, 0, 0, 0, 0]})" "\n");
  EXPECT_EQ(dynamics.exit_status, 1) << dynamics.stderr_text;
  ASSERT_EQ(dynamics.lines.size(), 1u);
  EXPECT_NE(dynamics.lines[0].find("not finite"), std::string::npos) << dynamics.lines[0];
}

TEST(KinematicsCli, BadConfigFileIsASetupError) {
  const RunResult run = RunMaster("kinematics ik --config /nonexistent/platform.yaml", "");
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_NE(run.stderr_text.find("/nonexistent/platform.yaml"), std::string::npos)
      << run.stderr_text;
}

TEST(KinematicsCli, UnknownSubcommandIsRejected) {
  const RunResult run = RunMaster("kinematics levitate", "");
  EXPECT_NE(run.exit_status, 0);
}

}  // namespace

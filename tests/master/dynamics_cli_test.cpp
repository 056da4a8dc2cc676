// The master's dynamics commands: in-process, `kinematics dynamics` (JSON Lines) against the
// statics worked by hand and the legs' geometry, and `analyze` (tables, CSV, plots) on the default
// platform configuration; then both through the real binary, as a user runs them.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scratch_dir.hpp"
#include "teleop/master/analyze_command.hpp"
#include "subprocess.hpp"
#include "teleop/master/dynamics_command.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/dynamics/inverse_dynamics.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"
#include "teleop/master/dynamics_model.hpp"
#include "teleop/master/platform_config.hpp"

namespace teleop::master {
namespace {

const PlatformConfig& Config() {
  static const PlatformConfig config = LoadPlatformConfig(TELEOP_TEST_PLATFORM_YAML);
  return config;
}

std::vector<nlohmann::json> RunDynamics(const std::string& input, int& failed) {
  std::istringstream in(input);
  std::ostringstream out;
  failed = RunDynamicsCommand(Config(), in, out).failed_lines;
  std::vector<nlohmann::json> lines;
  std::istringstream lines_in(out.str());
  for (std::string line; std::getline(lines_in, line);) {
    lines.push_back(nlohmann::json::parse(line));
  }
  return lines;
}

std::string Line(const kinematics::Vector6d& pose, const kinematics::Vector6d& twist,
                 const kinematics::Vector6d& accel) {
  nlohmann::json line;
  line["pose"] = std::vector<double>(pose.data(), pose.data() + 6);
  line["twist"] = std::vector<double>(twist.data(), twist.data() + 6);
  line["accel"] = std::vector<double>(accel.data(), accel.data() + 6);
  return line.dump() + "\n";
}

TEST(DynamicsModel, HoldsTable1) {
  const dynamics::PlatformModel model = MakeDynamicsModel(Config());
  EXPECT_EQ(model.platform_mass_kg, 5.0);
  EXPECT_EQ(model.I_BBcm_B(0, 0), 0.05127);
  EXPECT_EQ(model.I_BBcm_B(1, 1), 0.05466);
  EXPECT_EQ(model.I_BBcm_B(2, 2), 0.1046);
  EXPECT_EQ(model.I_BBcm_B(0, 1), 0.0);
  EXPECT_EQ(model.leg.cylinder_mass_kg, 1.0);
  EXPECT_EQ(model.leg.piston_mass_kg, 1.0);
  EXPECT_EQ(model.leg.cylinder_com_from_base_m, 0.25);
  EXPECT_EQ(model.leg.piston_com_from_platform_m, 0.25);
  EXPECT_EQ(model.leg.cylinder_transverse_inertia_kgm2, 0.01);
  EXPECT_EQ(model.leg.piston_transverse_inertia_kgm2, 0.01);
  EXPECT_EQ(model.g_A.z(), -9.80665);
}

TEST(DynamicsCommand, AWrenchOnATiltedPlatformAtRestIsCarriedThroughTheLegDirections) {
  // At rest the legs carry the weights and the external wrench F = [f; m at Bo] (what the
  // surroundings exert on the platform). Its share is linear in F and independent of every
  // mass: with leg forces phi along the unit leg vectors s_i, acting at the platform joints
  // p_i = R b_i from Bo, the platform's equilibrium gives sum phi_i [s_i; p_i x s_i] = -F.
  // The legs' geometry comes from the kinematics alone; the CLI's answers, line by line, must
  // differ by exactly that share.
  kinematics::Vector6d pose = Config().home;
  pose += kinematics::Vector6d{0.02, -0.01, 0.03, 0.05, -0.02, 0.1};
  const kinematics::Vector6d zero = kinematics::Vector6d::Zero();
  const kinematics::Vector6d wrench{120.0, -80.0, -700.0, 35.0, -20.0, 15.0};
  nlohmann::json loaded = nlohmann::json::parse(Line(pose, zero, zero));
  loaded["wrench"] = std::vector<double>(wrench.data(), wrench.data() + 6);
  int failed = -1;
  const auto lines = RunDynamics(Line(pose, zero, zero) + loaded.dump() + "\n", failed);
  EXPECT_EQ(failed, 0);
  ASSERT_EQ(lines.size(), 2u);

  kinematics::LegSolution legs;
  kinematics::SolveInverseKinematics(Config().actuators, pose, legs);
  Eigen::Matrix<double, 6, 6> unit_wrenches;  // column i: leg i's unit wrench at Bo
  for (std::size_t i = 0; i < 6; ++i) {
    unit_wrenches.block<3, 1>(0, static_cast<Eigen::Index>(i)) = legs.s_i_A[i];
    unit_wrenches.block<3, 1>(3, static_cast<Eigen::Index>(i)) =
        legs.p_BoBi_A[i].cross(legs.s_i_A[i]);
  }
  const kinematics::Vector6d share = unit_wrenches.fullPivLu().solve(-wrench);
  ASSERT_TRUE(lines[0].contains("forces") && lines[1].contains("forces"));
  for (std::size_t i = 0; i < 6; ++i) {
    const double difference =
        lines[1]["forces"][i].get<double>() - lines[0]["forces"][i].get<double>();
    EXPECT_NEAR(difference, share[static_cast<Eigen::Index>(i)], 1e-6) << "leg " << i + 1;
  }
  // The wrench's share is not a small part of the answer: the test sees a wrong mapping.
  EXPECT_GT(share.cwiseAbs().maxCoeff(), 100.0);
}

TEST(DynamicsCommand, PlatformAtRestOnLevelGroundPushesEveryLegAlike) {
  // At home at rest the six legs carry the weight alike (the layout's symmetry), each with the
  // force its statics give, and with an operator's 700 N straight down on the centre each
  // carries a sixth of it more, divided by the legs' vertical component.
  const kinematics::Vector6d zero = kinematics::Vector6d::Zero();
  nlohmann::json loaded = nlohmann::json::parse(Line(Config().home, zero, zero));
  loaded["wrench"] = {0.0, 0.0, -700.0, 0.0, 0.0, 0.0};
  int failed = -1;
  const auto lines = RunDynamics(Line(Config().home, zero, zero) + loaded.dump() + "\n", failed);
  ASSERT_EQ(lines.size(), 2u);
  constexpr double kLength_m = 0.823;  // mid-stroke legs, joints in z = 0 planes
  const double s_z = Config().home[2] / kLength_m;
  // The statics of one leg, worked by hand. The leg (cylinder m1 at e1 from A_i, piston m2 at
  // e2 from B_i) hangs on its base joint, which takes no moment across the leg: the
  // platform's force on it across the leg balances the leg's own weight's moment,
  // k g_perp / l with k = m1 e1 + m2 (l - e2). The platform's weight (its centre of mass on
  // its axis) is shared by the six legs alike; the actuator force is the platform's push
  // along the leg plus the piston's weight along it.
  const dynamics::PlatformModel model = MakeDynamicsModel(Config());
  ASSERT_EQ(model.p_BoBcm_B.head<2>(), Eigen::Vector2d::Zero());
  const double g = 9.80665;
  const double m1 = model.leg.cylinder_mass_kg;
  const double m2 = model.leg.piston_mass_kg;
  const double k = m1 * model.leg.cylinder_com_from_base_m +
                   m2 * (kLength_m - model.leg.piston_com_from_platform_m);
  const double expected =
      (model.platform_mass_kg * g / 6.0 + k / kLength_m * g * (1.0 - s_z * s_z)) / s_z +
      m2 * g * s_z;
  for (std::size_t i = 0; i < 6; ++i) {
    const double bare = lines[0]["forces"][i].get<double>();
    EXPECT_NEAR(bare, expected, 1e-9) << "leg " << i + 1;
    EXPECT_NEAR(lines[1]["forces"][i].get<double>() - bare, 700.0 / (6.0 * s_z), 1e-9);
  }
}

TEST(DynamicsCommand, MalformedLinesGetOneErrorEachAndProcessingGoesOn) {
  const kinematics::Vector6d zero = kinematics::Vector6d::Zero();
  const std::string good = Line(Config().home, zero, zero);
  const std::string input = good +                                                   // 1
                            "{\"pose\":[0,0,0.8,0,0,0],\"twist\":[0,0,0,0,0,0]}\n" +   // 2
                            "{\"pose\":[0,0,0.8,0,0],\"twist\":[0,0,0,0,0,0],\"accel\":[0,0,0,0,0,0]}\n" +
                            "{\"pose\":[0,0,0.8,0,0,0],\"twist\":[0,0,0,0,0,0],\"accel\":[0,0,0,0,0,NaN]}\n" +
                            "{\"pose\":[0,0,0.8,0,0,0],\"twist\":[0,0,0,0,0,0],\"accel\":[0,0,0,0,0,null]}\n" +
                            "{\"pose\":[0,0,0.8,0,0,0],\"twist\":[0,0,0,0,0,\"x\"],\"accel\":[0,0,0,0,0,0]}\n" +
                            "{\"pose\":[0,0,0.8,0,0,0],\"twist\":[0,0,0,0,0,0],\"accel\":[0,0,0,0,0,0],\"wrench\":[1]}\n" +
                            "{\"pose\":[0,0,0.8,0,0,0],\"twist\":[0,0,0,0,0,0],\"accel\":[0,0,0,0,0,0],\"wrnch\":[0,0,0,0,0,0]}\n" +
                            "[1,2,3]\n" + "\n" + good;
  int failed = -1;
  const auto lines = RunDynamics(input, failed);
  ASSERT_EQ(lines.size(), 10u);  // the blank line is skipped
  EXPECT_EQ(failed, 8);
  EXPECT_TRUE(lines[0].contains("forces"));
  for (std::size_t k = 1; k <= 8; ++k) {
    ASSERT_TRUE(lines[k].contains("error")) << lines[k];
    EXPECT_EQ(lines[k]["error"].get<std::string>().rfind("line " + std::to_string(k + 1) + ": ", 0),
              0u)
        << lines[k];
  }
  EXPECT_NE(lines[1]["error"].get<std::string>().find("accel"), std::string::npos);
  EXPECT_NE(lines[7]["error"].get<std::string>().find("wrnch"), std::string::npos);
  EXPECT_TRUE(lines[9].contains("forces"));
}

class AnalyzeCommandTest : public ::testing::Test {
 protected:
  std::string Run(AnalyzeOptions options, int& status) {
    options.output_dir = dir_.Path();
    std::ostringstream out;
    status = RunAnalyzeCommand(Config(), options, out);
    return out.str();
  }

  static std::vector<std::vector<double>> ReadCsv(const std::filesystem::path& path,
                                                  std::string& header) {
    std::ifstream file(path);
    std::getline(file, header);
    std::vector<std::vector<double>> rows;
    for (std::string line; std::getline(file, line);) {
      std::vector<double> row;
      std::istringstream fields(line);
      for (std::string field; std::getline(fields, field, ',');) {
        row.push_back(std::stod(field));
      }
      rows.push_back(row);
    }
    return rows;
  }

  test::ScratchDir dir_{"teleop_analyze"};
};

TEST_F(AnalyzeCommandTest, DrivesThatCannotFollowSayNoInTheStatus) {
  AnalyzeOptions options;
  options.motion = "y-sine";
  options.cycles = 0.5;
  options.payload_kg = 5000.0;  // far over what the drives push
  options.gnuplot.clear();
  int status = -1;
  const std::string report = Run(options, status);
  EXPECT_EQ(status, kAnalyzeExitCannotFollow) << report;
  EXPECT_NE(report.find("CANNOT follow"), std::string::npos) << report;
}

TEST_F(AnalyzeCommandTest, YSineReturnsItsEnergyOverACycle) {
  AnalyzeOptions options;
  options.motion = "y-sine";
  options.cycles = 1.0;
  options.gnuplot.clear();
  int status = -1;
  const std::string report = Run(options, status);
  EXPECT_EQ(status, 0);
  EXPECT_NE(report.find("y-sine"), std::string::npos);
  EXPECT_NE(report.find("can follow"), std::string::npos) << report;
  std::string header;
  const auto rows = ReadCsv(dir_ / "y-sine.csv", header);
  ASSERT_EQ(rows.size(), 2001u);  // 2 s at 1 kHz, both ends
  ASSERT_EQ(rows[0].size(), 31u);
  EXPECT_EQ(header.substr(0, 9), "t_s,x_m,y");
  // A periodic motion returns the energy it took: the net work of the six legs over one
  // cycle is zero (trapezoidal rule over the power columns 26..31).
  double work = 0.0;
  double gross = 0.0;
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const double dt = rows[k + 1][0] - rows[k][0];
    for (std::size_t i = 25; i < 31; ++i) {
      work += 0.5 * dt * (rows[k][i] + rows[k + 1][i]);
      gross += 0.5 * dt * (std::abs(rows[k][i]) + std::abs(rows[k + 1][i]));
    }
  }
  EXPECT_GT(gross, 0.1);
  EXPECT_LT(std::abs(work), 1e-5 * gross);
  // The y position follows the requested sine.
  EXPECT_NEAR(rows[500][2], 0.05, 1e-12);
  std::string summary_header;
  const std::filesystem::path summary = dir_ / "summary.csv";
  std::ifstream summary_file(summary);
  std::getline(summary_file, summary_header);
  std::string row;
  std::getline(summary_file, row);
  EXPECT_EQ(row.rfind("y-sine,", 0), 0u) << row;
  EXPECT_NE(row.find(",true"), std::string::npos);
}

TEST_F(AnalyzeCommandTest, EnvelopeReachesTheTable2SpeedOnEachAxis) {
  AnalyzeOptions options;
  options.motion = "envelope";
  options.gnuplot.clear();
  int status = -1;
  const std::string report = Run(options, status);
  EXPECT_EQ(status, 0) << report;
  const std::array<const char*, 6> axes{"x", "y", "z", "roll", "pitch", "yaw"};
  for (std::size_t axis = 0; axis < axes.size(); ++axis) {
    const std::string name = std::string{"envelope-"} + axes[axis];
    EXPECT_NE(report.find("== " + name), std::string::npos) << name;
    std::string header;
    const auto rows = ReadCsv(dir_ / (name + ".csv"), header);
    ASSERT_GT(rows.size(), 100u) << name;
    // The pose column of the axis sweeps +-D about home at up to the Table 2 speed.
    const control::AxisLimits& limits = Config().envelope.axes[axis];
    const double home = Config().home[static_cast<int>(axis)];
    double lowest = home;
    double highest = home;
    double fastest = 0.0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      lowest = std::min(lowest, rows[k][axis + 1]);
      highest = std::max(highest, rows[k][axis + 1]);
      if (k > 0) {
        fastest = std::max(fastest, std::abs(rows[k][axis + 1] - rows[k - 1][axis + 1]) /
                                        (rows[k][0] - rows[k - 1][0]));
      }
    }
    // Sampled at 1 kHz the turning points fall between samples: a miss of up to a dt^2 / 2.
    const double miss = 0.5 * limits.acceleration * 1e-6 + 1e-12;
    EXPECT_NEAR(highest - home, limits.displacement, miss) << name;
    EXPECT_NEAR(home - lowest, limits.displacement, miss) << name;
    EXPECT_NEAR(fastest, limits.velocity, 1e-6 * limits.velocity) << name;
  }
}

TEST_F(AnalyzeCommandTest, MissingGnuplotIsReportedAndTheCsvStillWritten) {
  AnalyzeOptions options;
  options.motion = "circle";
  options.cycles = 0.5;
  options.gnuplot = "teleop-there-is-no-such-gnuplot";
  int status = -1;
  const std::string report = Run(options, status);
  EXPECT_EQ(status, 0);
  EXPECT_NE(report.find("was not found"), std::string::npos) << report;
  EXPECT_NE(report.find("gnuplot-nox"), std::string::npos) << report;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "circle.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "circle_forces.png"));
}

TEST_F(AnalyzeCommandTest, GnuplotMakesAPng) {
  if (::access("/usr/bin/gnuplot", X_OK) != 0) {
    GTEST_SKIP() << "gnuplot is not installed";
  }
  AnalyzeOptions options;
  options.motion = "roll-sine";
  options.cycles = 1.0;
  int status = -1;
  const std::string report = Run(options, status);
  EXPECT_EQ(status, 0);
  const std::filesystem::path png = dir_ / "roll-sine_forces.png";
  ASSERT_TRUE(std::filesystem::exists(png)) << report;
  std::ifstream file(png, std::ios::binary);
  char magic[8] = {};
  file.read(magic, sizeof magic);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

TEST_F(AnalyzeCommandTest, UnknownMotionIsASetupError) {
  AnalyzeOptions options;
  options.motion = "figure-eight";
  int status = -1;
  EXPECT_THROW(Run(options, status), SetupError);
}

// Runs `teleop-master <arguments>` through the shell (for its quoting and redirections) with
// `input` on stdin, within two minutes; its exit status (-1 if it did not end), and in
// `output` its standard output followed by its standard error.
int RunBinary(const std::string& arguments, const std::string& input, std::string& output) {
  const test::ScratchDir dir{"teleop_dyn_in"};
  const std::filesystem::path in_path = dir / "in.jsonl";
  std::ofstream(in_path) << input;
  test::Subprocess shell{{"bash", "-c", std::string{TELEOP_MASTER_BINARY} + " " + arguments},
                         in_path};
  const std::optional<int> status = shell.Wait(std::chrono::minutes{2});
  output = shell.Out() + shell.Err();
  return status.value_or(-1);
}

TEST(DynamicsBinary, KinematicsDynamicsAnswersLineByLine) {
  const kinematics::Vector6d zero = kinematics::Vector6d::Zero();
  std::string output;
  const int status = RunBinary("kinematics dynamics",
                               Line(Config().home, zero, zero) + "{\"pose\":[1]}\n", output);
  EXPECT_EQ(status, 1) << output;  // one malformed line
  std::istringstream lines(output);
  std::string first;
  std::string second;
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_EQ(nlohmann::json::parse(first)["forces"].size(), 6u) << output;
  EXPECT_EQ(nlohmann::json::parse(second)["error"].get<std::string>().rfind("line 2: ", 0), 0u);
}

TEST_F(AnalyzeCommandTest, BinaryWritesTheTableAndTheCsv) {
  std::string output;
  const int status = RunBinary("analyze --motion y-sine --cycles 0.5 --gnuplot '' --out " +
                                   dir_.Path().string(),
                               "", output);
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("can follow"), std::string::npos) << output;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "summary.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "y-sine.csv"));
  EXPECT_EQ(RunBinary("analyze --motion figure-eight --out " + dir_.Path().string(), "", output), 2)
      << output;
  EXPECT_NE(output.find("unknown motion"), std::string::npos) << output;
  // The table on a full standard output is lost: the output status (the message, on a
  // standard error that RunBinary sends the same way, is asserted by tests/system/outputs_test.sh).
  EXPECT_EQ(RunBinary("analyze --motion y-sine --cycles 0.5 --gnuplot '' --out " + dir_.Path().string() +
                          " > /dev/full",
                      "", output),
            6)
      << output;
}

}  // namespace
}  // namespace teleop::master

// Acceptance of the platform controller on the simulated platform: the thesis'
// chapter-5 circle with each feedback, and every injected fault ending parked.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "teleop/kinematics/inverse_kinematics.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_controller.hpp"
#include "teleop/master/platform_run.hpp"
#include "scratch_dir.hpp"

namespace teleop::master {
namespace {

PlatformConfig DefaultConfig() { return LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG); }

RunOptions Circle(const std::string& feedback) {
  RunOptions options;
  options.motion = "circle";
  options.feedback = feedback;
  options.circle_diameter_m = 0.2;
  options.circle_period_s = 10.0;
  options.duration_s = 12.0;  // the 2 s move out to the circle, then one whole period
  return options;
}

void ExpectLegsStayedInStroke(const PlatformConfig& config, const RunSummary& summary) {
  EXPECT_GE(summary.min_leg_length_m, config.actuators.min_length_m);
  EXPECT_LE(summary.max_leg_length_m, config.actuators.max_length_m);
}

TEST(PlatformAcceptance, EncoderFeedbackTracksTheCircle) {
  const PlatformConfig config = DefaultConfig();
  ASSERT_TRUE(config.potentiometer_sensing.noise_enabled);  // imperfections on
  const RunSummary summary = RunPlatformExperiment(config, Circle("encoder"));
  ASSERT_TRUE(summary.homed);
  ASSERT_TRUE(summary.engaged);
  EXPECT_TRUE(summary.parked_at_end);
  EXPECT_EQ(summary.faults, kFaultNone);
  std::printf("circle, encoder feedback: RMS %.4f mm, max %.4f mm\n",
              summary.rms_position_error_m * 1e3, summary.max_position_error_m * 1e3);
  EXPECT_LE(summary.rms_position_error_m, 0.5e-3);
  EXPECT_LE(summary.max_position_error_m, 2e-3);
  // The loop follows its feedback, so the platform can be no closer to the command than the
  // encoders' own measurement is to the truth; with the force feed-forward and the PID both
  // doing their part it is not much further either (measured: 1.00 times the encoder pose's
  // RMS error, 0.055 mm at most; without the force feed-forward 2.4 times and 1.0 mm, without
  // the PID 1.8 times). The run is in simulated time with seeded noise: the same every time.
  EXPECT_LE(summary.rms_position_error_m, 1.4 * summary.rms_encoder_pose_error_m);
  EXPECT_LE(summary.max_position_error_m, 0.25e-3);
  ExpectLegsStayedInStroke(config, summary);
}

// Each part of the loop carries its share: the circle tracked with the whole loop, without
// the inverse-dynamics force feed-forward (the drives then sag under the legs' loads until the
// PID catches up) and without the PID (the leg-rate feed-forward alone, open loop). A loop
// whose feed-forward or PID does nothing tracks as the one without it.
TEST(PlatformAcceptance, TheForceFeedForwardAndThePidEachCarryTheirShare) {
  const PlatformConfig config = DefaultConfig();
  PlatformConfig without_feedforward = config;
  without_feedforward.controller.dynamics_feedforward = false;
  PlatformConfig without_pid = config;
  without_pid.controller.kp_per_s = 0.0;
  without_pid.controller.ki_per_s2 = 0.0;
  without_pid.controller.kd_s = 0.0;
  const RunSummary whole = RunPlatformExperiment(config, Circle("encoder"));
  const RunSummary no_feedforward = RunPlatformExperiment(without_feedforward, Circle("encoder"));
  const RunSummary no_pid = RunPlatformExperiment(without_pid, Circle("encoder"));
  for (const RunSummary* run : {&whole, &no_feedforward, &no_pid}) {
    ASSERT_TRUE(run->engaged);
    EXPECT_EQ(run->faults, kFaultNone);
  }
  std::printf("circle: whole loop RMS %.4f mm, max %.4f mm, rotation RMS %.5f deg; without the "
              "force feed-forward max %.4f mm; without the PID RMS %.4f mm, rotation RMS "
              "%.5f deg\n",
              whole.rms_position_error_m * 1e3, whole.max_position_error_m * 1e3,
              whole.rms_rotation_error_rad * 180.0 / std::numbers::pi,
              no_feedforward.max_position_error_m * 1e3, no_pid.rms_position_error_m * 1e3,
              no_pid.rms_rotation_error_rad * 180.0 / std::numbers::pi);
  // Measured: 0.055 mm against 1.0 mm at most; 0.039 against 0.072 mm and 0.0036 against
  // 0.0071 deg RMS.
  EXPECT_LT(whole.max_position_error_m, 0.25 * no_feedforward.max_position_error_m);
  EXPECT_LT(whole.rms_position_error_m, 0.75 * no_pid.rms_position_error_m);
  EXPECT_LT(whole.rms_rotation_error_rad, 0.75 * no_pid.rms_rotation_error_rad);
}

// With potentiometer feedback the loop follows the potentiometer pose, so the platform's
// error is the measurement's. Its size follows from the sensor: per channel, noise sigma,
// the hysteresis play (a reading lags by up to half of it), the dead band (up to all of it)
// and the ADC's quantisation (LSB / sqrt(12)), taken as independent; through forward
// kinematics the six channel errors map to a position error with covariance
// sigma^2 (J^T J)^-1 (position block), J the measurement hexapod's Jacobian on the circle.
double PredictedPotentiometerPositionRms_m(const PlatformConfig& config) {
  const PotentiometerSensing& pot = config.potentiometer_sensing;
  const double range_m = config.potentiometers.max_length_m - config.potentiometers.min_length_m;
  const double lsb_m = range_m / (std::ldexp(1.0, pot.adc_bits) - 1.0);
  const double channel_variance = pot.noise_sigma_m * pot.noise_sigma_m +
                                  std::pow(0.5 * pot.hysteresis_m, 2) +
                                  pot.dead_band_m * pot.dead_band_m / 3.0 +
                                  lsb_m * lsb_m / 12.0;
  // Averaged over the circle's poses: the hexapod's sensitivity changes across it.
  double position_variance_m2 = 0.0;
  constexpr int kSamples = 36;
  for (int k = 0; k < kSamples; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / kSamples;
    kinematics::PoseVector pose = config.home;
    pose[0] += 0.1 * std::cos(angle);
    pose[1] += 0.1 * std::sin(angle);
    kinematics::LegSolution legs;
    kinematics::SolveInverseKinematics(config.potentiometers, pose, legs);
    kinematics::Matrix6d J;
    kinematics::LegJacobian(legs, J);
    const kinematics::Matrix6d covariance = (J.transpose() * J).inverse() * channel_variance;
    position_variance_m2 += covariance.topLeftCorner<3, 3>().trace() / kSamples;
  }
  return std::sqrt(position_variance_m2);
}

// A run folder that holds an earlier run is kept; the next run goes to a new name beside it,
// and an empty folder (made for the run) is used as it is.
TEST(PlatformAcceptance, ARunFolderWithAnEarlierRunIsNotOverwritten) {
  const test::ScratchDir scratch{"run_folder"};
  RunOptions options = Circle("encoder");
  options.duration_s = 0.5;
  options.out_dir = scratch.Path();
  const RunSummary first = RunPlatformExperiment(DefaultConfig(), options);
  EXPECT_EQ(first.out_dir, scratch.Path());
  const auto first_csv = scratch.Path() / "circle.csv";
  ASSERT_TRUE(std::filesystem::exists(first_csv));
  const auto first_size = std::filesystem::file_size(first_csv);
  options.duration_s = 1.0;
  const RunSummary second = RunPlatformExperiment(DefaultConfig(), options);
  EXPECT_NE(second.out_dir, scratch.Path());
  EXPECT_EQ(second.out_dir.parent_path(), scratch.Path().parent_path());
  EXPECT_TRUE(std::filesystem::exists(second.out_dir / "circle.csv"));
  EXPECT_EQ(std::filesystem::file_size(first_csv), first_size) << "the first run was kept";
  std::filesystem::remove_all(second.out_dir);
}

TEST(PlatformAcceptance, PotentiometerFeedbackIsBoundedByTheSensor) {
  const PlatformConfig config = DefaultConfig();
  const double predicted_m = PredictedPotentiometerPositionRms_m(config);
  const RunSummary summary = RunPlatformExperiment(config, Circle("pot"));
  ASSERT_TRUE(summary.engaged);
  EXPECT_EQ(summary.faults, kFaultNone);
  std::printf("circle, potentiometer feedback: RMS %.4f mm, max %.4f mm; the sensor allows "
              "about %.4f mm RMS; potentiometer pose error RMS %.4f mm\n",
              summary.rms_position_error_m * 1e3, summary.max_position_error_m * 1e3,
              predicted_m * 1e3, summary.rms_potentiometer_pose_error_m * 1e3);
  // The estimate takes the channels' errors as independent. Hysteresis and dead band are not:
  // every channel lags in the direction it moves, so along the circle their errors add up
  // coherently into the pose (measured: 1.6 times the estimate). The bound is twice the
  // estimate, for the measurement and for the tracking that follows it.
  EXPECT_LE(summary.rms_potentiometer_pose_error_m, 2.0 * predicted_m);
  EXPECT_LE(summary.rms_position_error_m, 2.0 * predicted_m);
  EXPECT_LE(summary.max_position_error_m, 4.0 * predicted_m);
  ExpectLegsStayedInStroke(config, summary);
}

TEST(PlatformAcceptance, IdealPotentiometersTrackAsWellAsEncoders) {
  const PlatformConfig config = DefaultConfig();
  RunOptions options = Circle("pot");
  options.ideal_sensors = true;
  const RunSummary summary = RunPlatformExperiment(config, options);
  EXPECT_LE(summary.rms_position_error_m, 0.05e-3);
  EXPECT_LE(summary.rms_potentiometer_pose_error_m, 1e-9);  // forward kinematics is exact
}

struct FaultCase {
  const char* fault;
  std::uint32_t expected;
};

class PlatformFaults : public ::testing::TestWithParam<FaultCase> {};

TEST_P(PlatformFaults, EndParkedWithTheRightLatchedFault) {
  const PlatformConfig config = DefaultConfig();
  RunOptions options = Circle("encoder");
  options.duration_s = 8.0;
  options.fault = GetParam().fault;
  options.fault_time_s = 4.0;
  options.fault_leg = 2;
  const RunSummary summary = RunPlatformExperiment(config, options);
  ASSERT_TRUE(summary.engaged);
  EXPECT_TRUE(summary.parked_at_end);
  EXPECT_NE(summary.faults & GetParam().expected, 0u)
      << "latched " << summary.faults << ", expected " << FaultName(GetParam().expected);
  EXPECT_GE(summary.fault_to_parked_s, 0.0);
  EXPECT_LE(summary.fault_to_parked_s, 5.0);
  ExpectLegsStayedInStroke(config, summary);
}

INSTANTIATE_TEST_SUITE_P(
    EveryInjectedFault, PlatformFaults,
    ::testing::Values(FaultCase{"stuck-leg", kFaultFollowing},
                      FaultCase{"encoder-stop", kFaultMeasurementDisagree},
                      FaultCase{"pot-dropout", kFaultPotentiometer},
                      FaultCase{"pot-jump", kFaultMeasurementDisagree},
                      FaultCase{"drive-fault", kFaultDrive},
                      FaultCase{"stale-setpoint", kFaultStaleSetpoint}),
    [](const ::testing::TestParamInfo<FaultCase>& fault_case) {
      std::string name = fault_case.param.fault;
      for (char& c : name) {
        c = c == '-' ? '_' : c;
      }
      return name;
    });

}  // namespace
}  // namespace teleop::master

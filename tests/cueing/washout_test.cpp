// The classical washout: each channel's step and ramp responses, the stale-cue washout to
// neutral, and the Table 2 guarantee under random input.

#include "teleop/cueing/washout.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "teleop/core/setup_error.hpp"

namespace teleop::cueing {
namespace {

constexpr double kG = kStandardGravity_mps2;

VehicleCue Level() {
  VehicleCue cue;
  cue.specific_force_V_mps2 = Eigen::Vector3d(0.0, 0.0, kG);
  return cue;
}

VehicleCue Force(double fx, double fy, double fz_extra = 0.0) {
  VehicleCue cue = Level();
  cue.specific_force_V_mps2 += Eigen::Vector3d(fx, fy, fz_extra);
  return cue;
}

// Records the output poses and checks Table 2 (displacement about home, finite-difference
// velocity and acceleration) on every cycle.
class Recorder {
 public:
  explicit Recorder(const Washout& washout) : washout_(washout) {}

  WashoutOutput Step(WashoutState& state, const VehicleCue& cue, bool fresh) {
    const WashoutOutput out = WashoutStep(washout_, state, cue, fresh);
    Check(out.pose_AB);
    poses_.push_back(out.pose_AB);
    return out;
  }

  const std::vector<kinematics::PoseVector>& poses() const { return poses_; }
  double max_excess() const { return max_excess_; }

  // Largest |finite-difference rate| of `axis` over poses [from, end).
  double MaxRate(Eigen::Index axis, std::size_t from = 1) const {
    double worst = 0.0;
    for (std::size_t k = std::max<std::size_t>(from, 1); k < poses_.size(); ++k) {
      worst = std::max(worst, std::abs(poses_[k][axis] - poses_[k - 1][axis]) / period());
    }
    return worst;
  }

 private:
  double period() const { return washout_.config.period_s; }

  void Check(const kinematics::PoseVector& pose) {
    const control::MotionLimiterConfig& limits = washout_.config.limits;
    ASSERT_TRUE(pose.allFinite());
    for (Eigen::Index i = 0; i < 6; ++i) {
      const control::AxisLimits& axis = limits.axes[static_cast<std::size_t>(i)];
      const double tolerance = 1e-9;
      Excess(std::abs(pose[i] - limits.home[i]) / axis.displacement - 1.0, tolerance);
      if (!poses_.empty()) {
        const double v = (pose[i] - poses_.back()[i]) / period();
        Excess(std::abs(v) / axis.velocity - 1.0, tolerance);
        if (poses_.size() >= 2) {
          const double v_prev = (poses_.back()[i] - poses_[poses_.size() - 2][i]) / period();
          Excess(std::abs(v - v_prev) / period() / axis.acceleration - 1.0, 1e-6);
        }
      }
    }
  }
  void Excess(double relative_excess, double tolerance) {
    max_excess_ = std::max(max_excess_, relative_excess);
    EXPECT_LE(relative_excess, tolerance);
  }

  const Washout& washout_;
  std::vector<kinematics::PoseVector> poses_;
  double max_excess_ = -1.0;
};

// Runs a level, fresh cue until fully engaged.
void Engage(Recorder& recorder, WashoutState& state, double seconds, double period) {
  const int steps = static_cast<int>(std::lround(seconds / period));
  for (int k = 0; k < steps; ++k) recorder.Step(state, Level(), true);
}

TEST(WashoutConfig, DefaultsAreValid) {
  EXPECT_EQ(WashoutConfigError(WashoutConfig{}), "");
  EXPECT_NO_THROW((void)MakeWashout(WashoutConfig{}));
}

TEST(WashoutConfig, EachBadValueIsNamed) {
  auto error_of = [](auto&& edit) {
    WashoutConfig config;
    edit(config);
    return WashoutConfigError(config);
  };
  EXPECT_NE(error_of([](WashoutConfig& c) { c.period_s = 0.01; }).find("limits.period_s"),
            std::string::npos);
  EXPECT_NE(error_of([](WashoutConfig& c) { c.translation[1].high_pass_order = 4; })
                .find("translation y: high_pass_order"),
            std::string::npos);
  EXPECT_NE(error_of([](WashoutConfig& c) { c.rotation[2].natural_frequency_radps = 2000.0; })
                .find("rotation yaw: natural_frequency_radps"),
            std::string::npos);
  EXPECT_NE(error_of([](WashoutConfig& c) { c.tilt.rate_limit_radps = 0.0; }).find("tilt"),
            std::string::npos);
  EXPECT_NE(error_of([](WashoutConfig& c) { c.translation[0].gain = std::nan(""); }).find("gain"),
            std::string::npos);
  EXPECT_NE(error_of([](WashoutConfig& c) { c.tilt.max_tilt_rad = 2.0; }).find("max_tilt"),
            std::string::npos);
  EXPECT_NE(error_of([](WashoutConfig& c) { c.fade_time_s = -1.0; }).find("fade_time_s"),
            std::string::npos);
  WashoutConfig bad;
  bad.rotation[0].high_pass_order = 3;
  EXPECT_THROW((void)MakeWashout(bad), SetupError);
}

TEST(Washout, StartsAtHomeFadedOutAndFadesIn) {
  const Washout washout = MakeWashout(WashoutConfig{});
  WashoutState state = WashoutStart(washout);
  const WashoutOutput first = WashoutStep(washout, state, Force(2.0, 0.0), true);
  EXPECT_LT(first.engagement, 1e-5);
  EXPECT_LT((first.pose_AB - washout.config.limits.home).norm(), 1e-6);
  for (int k = 0; k < 1999; ++k) (void)WashoutStep(washout, state, Level(), true);
  EXPECT_EQ(WashoutStep(washout, state, Level(), true).engagement, 1.0);
}

// A sustained forward acceleration of 2 m/s^2 ends as a sustained nose-up tilt of asin(2/g)
// (tilt gain 1) and no translation; on the way the tilt rate never exceeds 3 deg/s and the
// platform first surges forward.
TEST(Washout, SustainedForwardAccelerationEndsAsNoseUpTiltAndNoTranslation) {
  for (const double period : {0.001, 0.01}) {  // the master's loop rate, and a 100 Hz one
    WashoutConfig config;
    config.period_s = period;
    config.limits.period_s = period;
    const Washout washout = MakeWashout(config);
    WashoutState state = WashoutStart(washout);
    Recorder recorder(washout);
    Engage(recorder, state, 3.0, period);
    const std::size_t onset = recorder.poses().size();
    double max_tilt_rate = 0.0;
    double peak_x = 0.0;
    Eigen::Vector2d last_tilt = state.tilt_rad;
    const int steps = static_cast<int>(std::lround(60.0 / period));
    for (int k = 0; k < steps; ++k) {
      const WashoutOutput out = recorder.Step(state, Force(2.0, 0.0), true);
      max_tilt_rate =
          std::max(max_tilt_rate, ((out.tilt_rad - last_tilt) / period).cwiseAbs().maxCoeff());
      last_tilt = out.tilt_rad;
      peak_x = std::max(peak_x, out.pose_AB[0]);
    }
    const kinematics::PoseVector offset = recorder.poses().back() - washout.config.limits.home;
    EXPECT_NEAR(offset[4], -std::asin(2.0 / kG), 1e-9) << "T = " << period;  // nose up
    EXPECT_NEAR(offset[3], 0.0, 1e-12);
    EXPECT_NEAR(offset[0], 0.0, 1e-6) << "T = " << period;
    EXPECT_NEAR(offset[1], 0.0, 1e-12);
    EXPECT_NEAR(offset[2], 0.0, 1e-12);
    // The onset cue, a forward surge: the position's response to a step a = 0.5 * 2 m/s^2
    // through s^3 / ((s + p)^2 (s + q)) and 1 / s^2 is a [e^{-qt} / (p - q)^2 - (1 / (p - q)^2
    // + t / (p - q)) e^{-pt}], p = 2.5, q = 0.5 rad/s; its peak, sampled finely here.
    double analytic_peak = 0.0;
    for (double t = 0.0; t < 10.0; t += 1e-4) {
      const double p = 2.5, q = 0.5, a = 1.0, d = p - q;
      analytic_peak = std::max(
          analytic_peak, a * (std::exp(-q * t) / (d * d) - (1.0 / (d * d) + t / d) * std::exp(-p * t)));
    }
    EXPECT_NEAR(peak_x - washout.config.limits.home[0], analytic_peak, 5e-4) << "T = " << period;
    const double limit = DegToRad(3.0);
    EXPECT_LE(max_tilt_rate, limit * (1.0 + 1e-12));
    EXPECT_GT(max_tilt_rate, 0.99 * limit);  // the limit is what shapes the tilt here
    // The output pitch is the tilt alone here, so its rate obeys the same limit.
    EXPECT_LE(recorder.MaxRate(4, onset), limit * (1.0 + 1e-9));
  }
}

TEST(Washout, TiltGainScalesTheSustainedTilt) {
  WashoutConfig config;
  config.tilt.gain = 0.5;
  const Washout washout = MakeWashout(config);
  WashoutState state = WashoutStart(washout);
  Recorder recorder(washout);
  Engage(recorder, state, 3.0, config.period_s);
  for (int k = 0; k < 30000; ++k) recorder.Step(state, Force(-3.0, 0.0), true);  // braking
  EXPECT_NEAR(recorder.poses().back()[4], std::asin(0.5 * 3.0 / kG), 1e-9);  // nose down
}

// Turning left (specific force to the left) rolls the platform left side up, so that the
// driver is pushed to the right as in the car.
TEST(Washout, SustainedLeftTurnEndsAsLeftSideUpRoll) {
  const Washout washout = MakeWashout(WashoutConfig{});
  WashoutState state = WashoutStart(washout);
  Recorder recorder(washout);
  Engage(recorder, state, 3.0, washout.config.period_s);
  const std::size_t onset = recorder.poses().size();
  for (int k = 0; k < 60000; ++k) recorder.Step(state, Force(0.0, 1.5), true);
  const kinematics::PoseVector offset = recorder.poses().back() - washout.config.limits.home;
  EXPECT_NEAR(offset[3], std::asin(1.5 / kG), 1e-9);
  EXPECT_NEAR(offset[4], 0.0, 1e-12);
  EXPECT_NEAR(offset[1], 0.0, 1e-6);
  EXPECT_LE(recorder.MaxRate(3, onset), DegToRad(3.0) * (1.0 + 1e-9));
}

// A ramp of acceleration (0 to 2 m/s^2 in 4 s, then held) ends the same way, and with both
// x and y ramping together the combined tilt is the exact one for f = (2, 1.5, g).
TEST(Washout, RampOfAccelerationEndsAsTheExactCombinedTilt) {
  const Washout washout = MakeWashout(WashoutConfig{});
  const double period = washout.config.period_s;
  WashoutState state = WashoutStart(washout);
  Recorder recorder(washout);
  Engage(recorder, state, 3.0, period);
  const std::size_t onset = recorder.poses().size();
  for (int k = 0; k < 60000; ++k) {
    const double r = std::min(1.0, period * k / 4.0);
    recorder.Step(state, Force(2.0 * r, 1.5 * r), true);
  }
  const kinematics::PoseVector offset = recorder.poses().back() - washout.config.limits.home;
  const double pitch = -std::asin(2.0 / kG);
  const double roll = std::asin(1.5 / (kG * std::cos(pitch)));
  EXPECT_NEAR(offset[4], pitch, 1e-9);
  EXPECT_NEAR(offset[3], roll, 1e-9);
  // The specific force the tilted driver feels is the vehicle's.
  const Eigen::Vector3d felt =
      kG * Eigen::Vector3d(-std::sin(offset[4]), std::cos(offset[4]) * std::sin(offset[3]),
                           std::cos(offset[4]) * std::cos(offset[3]));
  EXPECT_NEAR(felt.x(), 2.0, 1e-8);
  EXPECT_NEAR(felt.y(), 1.5, 1e-8);
  EXPECT_NEAR(offset.head<3>().norm(), 0.0, 1e-6);
  EXPECT_LE(recorder.MaxRate(3, onset), DegToRad(3.0) * (1.0 + 1e-9));
  EXPECT_LE(recorder.MaxRate(4, onset), DegToRad(3.0) * (1.0 + 1e-9));
}

// With a second-order translational high-pass, a sustained acceleration leaves the final
// value gain * a / w_n^2 (the reason the default is third order).
TEST(Washout, SecondOrderTranslationLeavesTheAnalyticOffset) {
  WashoutConfig config;
  config.translation[0].high_pass_order = 2;
  const Washout washout = MakeWashout(config);
  WashoutState state = WashoutStart(washout);
  Recorder recorder(washout);
  Engage(recorder, state, 3.0, config.period_s);
  for (int k = 0; k < 30000; ++k) recorder.Step(state, Force(0.4, 0.0), true);
  const double wn = config.translation[0].natural_frequency_radps;
  EXPECT_NEAR(recorder.poses().back()[0], config.translation[0].gain * 0.4 / (wn * wn), 1e-6);
}

// With a first-order rotational high-pass, a sustained rate r leaves the angle r / w_c (the
// reason the default is second order).
TEST(Washout, FirstOrderRotationLeavesTheAnalyticAngle) {
  WashoutConfig config;
  config.rotation[0].high_pass_order = 1;
  const Washout washout = MakeWashout(config);
  WashoutState state = WashoutStart(washout);
  Recorder recorder(washout);
  Engage(recorder, state, 3.0, config.period_s);
  VehicleCue rolling = Level();
  rolling.angular_rate_V_radps.x() = 0.1;
  for (int k = 0; k < 20000; ++k) recorder.Step(state, rolling, true);
  EXPECT_NEAR(recorder.poses().back()[3], 0.1 / config.rotation[0].natural_frequency_radps, 1e-6);
}

// Heave: a step of vertical specific force lifts the platform and washes out to home.
TEST(Washout, HeaveStepWashesOut) {
  const Washout washout = MakeWashout(WashoutConfig{});
  WashoutState state = WashoutStart(washout);
  Recorder recorder(washout);
  Engage(recorder, state, 3.0, washout.config.period_s);
  double peak = 0.0;
  for (int k = 0; k < 60000; ++k) {
    peak = std::max(peak, recorder.Step(state, Force(0.0, 0.0, 1.0), true).request_offset[2]);
  }
  EXPECT_GT(peak, 0.01);
  EXPECT_NEAR(recorder.poses().back()[2], washout.config.limits.home[2], 1e-6);
}

// A yaw-rate step: the platform yaws with it, then washes out to zero rate and zero angle.
// With the second-order high-pass (w_n = 1 rad/s, zeta = 1) the angle is r t e^{-t}: peak
// r / e at t = 1 s.
TEST(Washout, YawRateStepWashesOutToZeroRate) {
  const Washout washout = MakeWashout(WashoutConfig{});
  const double period = washout.config.period_s;
  WashoutState state = WashoutStart(washout);
  Recorder recorder(washout);
  Engage(recorder, state, 3.0, period);
  VehicleCue turning = Level();
  const double r = 0.2;
  turning.angular_rate_V_radps.z() = r;
  double peak_request = 0.0;
  double peak_time = 0.0;
  for (int k = 0; k < 30000; ++k) {
    const WashoutOutput out = recorder.Step(state, turning, true);
    if (out.request_offset[5] > peak_request) {
      peak_request = out.request_offset[5];
      peak_time = period * (k + 1);
    }
  }
  EXPECT_NEAR(peak_request, r / std::numbers::e, 1e-4);
  EXPECT_NEAR(peak_time, 1.0, 0.01);
  const std::size_t n = recorder.poses().size();
  EXPECT_NEAR(recorder.poses().back()[5], 0.0, 1e-6);
  EXPECT_LT(recorder.MaxRate(5, n - 1000), 1e-6);
  EXPECT_GT(recorder.MaxRate(5), 0.1);
}

// The cue goes stale mid-manoeuvre: the platform returns to home within Table 2, the
// engagement falls monotonically, and the platform then rests exactly at home.
TEST(Washout, StaleCueReturnsSmoothlyToNeutralAndStaysThere) {
  for (const bool nan_instead_of_stale : {false, true}) {
    const Washout washout = MakeWashout(WashoutConfig{});
    const double period = washout.config.period_s;
    WashoutState state = WashoutStart(washout);
    Recorder recorder(washout);
    Engage(recorder, state, 3.0, period);
    VehicleCue manoeuvre = Force(2.0, -1.5, 0.5);
    manoeuvre.angular_rate_V_radps = Eigen::Vector3d(0.05, -0.05, 0.3);
    for (int k = 0; k < 1500; ++k) recorder.Step(state, manoeuvre, true);
    const kinematics::PoseVector home = washout.config.limits.home;
    ASSERT_GT((recorder.poses().back() - home).norm(), 0.03);

    VehicleCue lost = manoeuvre;
    if (nan_instead_of_stale) lost.specific_force_V_mps2.x() = std::nan("");
    double last_engagement = 1.0;
    double max_tilt_rate = 0.0;
    double max_acceleration_fraction = 0.0;  // of Table 2, worst axis
    Eigen::Vector2d last_tilt = state.tilt_rad;
    kinematics::PoseVector last_velocity = state.limiter.velocity;
    for (int k = 0; k < 15000; ++k) {
      const WashoutOutput out = recorder.Step(state, lost, nan_instead_of_stale);
      EXPECT_FALSE(out.cue_used);
      // Smooth: the limiter never has to step in, and the accelerations stay far below
      // Table 2's (the held cue washes out instead of jumping to neutral).
      EXPECT_TRUE(out.limiter.on_request) << "cycle " << k;
      for (Eigen::Index i = 0; i < 6; ++i) {
        const double a = std::abs(state.limiter.velocity[i] - last_velocity[i]) / period;
        max_acceleration_fraction = std::max(
            max_acceleration_fraction,
            a / washout.config.limits.axes[static_cast<std::size_t>(i)].acceleration);
      }
      last_velocity = state.limiter.velocity;
      EXPECT_LE(out.engagement, last_engagement);
      last_engagement = out.engagement;
      max_tilt_rate =
          std::max(max_tilt_rate, ((out.tilt_rad - last_tilt) / period).cwiseAbs().maxCoeff());
      last_tilt = out.tilt_rad;
    }
    // The tilt went home within its own rate limit.
    EXPECT_LE(max_tilt_rate, DegToRad(3.0) * (1.0 + 1e-12));
    EXPECT_LT(max_acceleration_fraction, 0.25);
    EXPECT_EQ(last_engagement, 0.0);
    EXPECT_LE((recorder.poses().back() - home).cwiseAbs().maxCoeff(), 1e-12);
    const std::size_t rested = recorder.poses().size();
    for (int k = 0; k < 20000; ++k) recorder.Step(state, lost, nan_instead_of_stale);
    for (std::size_t k = rested; k < recorder.poses().size(); ++k) {
      // Translation and rotation are exactly home; the tilt's low-pass decays towards zero.
      ASSERT_EQ(recorder.poses()[k].head<3>(), home.head<3>()) << "cycle " << k;
      ASSERT_EQ(recorder.poses()[k][5], home[5]) << "cycle " << k;
      ASSERT_LE((recorder.poses()[k] - home).cwiseAbs().maxCoeff(), 1e-12) << "cycle " << k;
    }
  }
}

// After a full fade-out, a cue that comes back already sustained (the car still turning when
// the link returns) restarts the channels at rest: no onset surge, only the tilt and a fade-in.
TEST(Washout, ReturningSustainedCueGivesNoOnset) {
  const Washout washout = MakeWashout(WashoutConfig{});
  WashoutState state = WashoutStart(washout);
  Recorder recorder(washout);
  double peak_translation = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const WashoutOutput out = recorder.Step(state, Force(1.0, 1.0), true);
    peak_translation = std::max(peak_translation, out.request_offset.head<3>().cwiseAbs().maxCoeff());
  }
  EXPECT_LT(peak_translation, 1e-12);
  EXPECT_NEAR(recorder.poses().back()[3], std::asin(1.0 / (kG * std::cos(std::asin(1.0 / kG)))),
              1e-9);
}

// Seeded random input, with NaN and inf bursts, huge values and random staleness: every
// output pose is finite and within Table 2's displacement, velocity and acceleration.
TEST(Washout, RandomInputNeverLeavesTable2) {
  for (const double period : {0.001, 0.01}) {
    WashoutConfig config;
    config.period_s = period;
    config.limits.period_s = period;
    const Washout washout = MakeWashout(config);
    WashoutState state = WashoutStart(washout);
    Recorder recorder(washout);
    std::mt19937_64 rng(20261214);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const double inf = std::numeric_limits<double>::infinity();
    int burst = 0;
    VehicleCue cue = Level();
    const int steps = static_cast<int>(std::lround(300.0 / period));
    for (int k = 0; k < steps; ++k) {
      const double u = uniform(rng);
      if (burst > 0) {
        --burst;
      } else if (u < 0.002) {
        burst = static_cast<int>(uniform(rng) * 500.0);  // NaN/inf burst
      } else if (u < 0.01) {
        // Huge values: a wild sensor.
        cue.specific_force_V_mps2 = 1e300 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        cue.angular_rate_V_radps = 1e6 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      } else if (u < 0.3) {
        // Violent driving: several g and rad/s, changing every few cycles.
        cue.specific_force_V_mps2 = Eigen::Vector3d(0.0, 0.0, kG) +
                                    20.0 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        cue.angular_rate_V_radps = 3.0 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      }
      VehicleCue sent = cue;
      if (burst > 0) {
        const int which = static_cast<int>(uniform(rng) * 3.0);
        sent.specific_force_V_mps2[which] = (burst % 2 == 0) ? std::nan("") : -inf;
        sent.angular_rate_V_radps[2 - which] = inf;
      }
      const bool fresh = uniform(rng) > 0.05;
      recorder.Step(state, sent, fresh);
      if (::testing::Test::HasFailure()) break;
    }
    // The limits were reached (so the test exercised them), never exceeded beyond rounding.
    EXPECT_GT(recorder.max_excess(), -0.05) << "T = " << period;
    EXPECT_LE(recorder.max_excess(), 1e-6) << "T = " << period;
  }
}

// Hard braking and hard cornering, each past what the tilt may show: the tilt stops at
// max_tilt_rad (20 deg by default, below Table 2's 25 deg) and stays there.
TEST(Washout, ASustainedForcePastTheMaximumTiltEndsAtTheMaximumTilt) {
  const WashoutConfig config{};
  const double max_tilt = config.tilt.max_tilt_rad;
  ASSERT_GT(std::asin(6.0 / kG), max_tilt + DegToRad(10.0));
  for (const auto& [cue, axis] : {std::pair{Force(-6.0, 0.0), 1}, std::pair{Force(0.0, 6.0), 0}}) {
    const Washout washout = MakeWashout(config);
    WashoutState state = WashoutStart(washout);
    Recorder recorder(washout);
    Engage(recorder, state, 3.0, config.period_s);
    double largest = 0.0;
    for (int k = 0; k < 30000; ++k) {
      const WashoutOutput out = recorder.Step(state, cue, true);
      largest = std::max(largest, std::abs(out.tilt_rad[axis]));
    }
    EXPECT_NEAR(std::abs(state.tilt_rad[axis]), max_tilt, 1e-9) << "axis " << axis;
    EXPECT_LE(largest, max_tilt * (1.0 + 1e-12)) << "axis " << axis;
  }
}

// The translational and rotational inputs are clamped before the high-passes: every input
// past the clamp moves the platform exactly as the clamp itself does, and one below it less.
TEST(Washout, InputsPastTheirClampMoveThePlatformAsTheClampDoes) {
  const WashoutConfig config{};
  const double force_at_clamp = config.translation[0].input_limit_mps2 / config.translation[0].gain;
  const double rate_at_clamp = config.rotation[2].input_limit_radps / config.rotation[2].gain;
  // The x position and yaw angle of the channels, 10 s after a step of `scale` times the clamp.
  const auto run = [&](double scale) {
    const Washout washout = MakeWashout(config);
    WashoutState state = WashoutStart(washout);
    Recorder recorder(washout);
    Engage(recorder, state, 3.0, config.period_s);
    VehicleCue cue = Force(scale * force_at_clamp, 0.0);
    cue.angular_rate_V_radps = Eigen::Vector3d(0.0, 0.0, scale * rate_at_clamp);
    std::vector<double> trace;
    for (int k = 0; k < 10000; ++k) {
      recorder.Step(state, cue, true);
      if (k % 100 == 0) {
        trace.push_back(state.translation[0].position_m);
        trace.push_back(state.rotation[2].angle_rad);
      }
    }
    return trace;
  };
  const std::vector<double> at_clamp = run(1.0);
  EXPECT_EQ(run(2.0), at_clamp);
  EXPECT_EQ(run(50.0), at_clamp);
  EXPECT_NE(run(0.5), at_clamp);
}

}  // namespace
}  // namespace teleop::cueing

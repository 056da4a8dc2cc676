#include "teleop/control/pid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace teleop::control {
namespace {

constexpr double kDt_s = 0.001;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// First-order plant tau x' = -x + gain u, stepped exactly (zero-order hold on u).
struct FirstOrderPlant {
  double tau_s = 0.5;
  double gain = 2.0;
  double x = 0.0;
  void Step(double u, double dt_s) {
    const double decay = std::exp(-dt_s / tau_s);
    x = decay * x + (1.0 - decay) * gain * u;
  }
};

// Second-order plant: a mass with viscous friction and a constant load (a leg pushing the
// platform against gravity), m x'' = u - c x' + load. Semi-implicit Euler at a fine step.
struct SecondOrderPlant {
  double mass_kg = 1.0;
  double damping_Nspm = 0.5;
  double load_n = -3.0;
  double x = 0.0;
  double v = 0.0;
  void Step(double u, double dt_s) {
    constexpr int kSubsteps = 10;
    const double h = dt_s / kSubsteps;
    for (int i = 0; i < kSubsteps; ++i) {
      v += h * (u - damping_Nspm * v + load_n) / mass_kg;
      x += h * v;
    }
  }
};

struct Trace {
  std::vector<double> x;
  std::vector<double> u;
};

// Runs a closed loop of `steps` cycles from rest, enabled bumplessly at output 0.
template <typename Plant>
Trace RunLoop(const PidGains& gains, Plant plant, double setpoint, int steps) {
  PidState state;
  PidEnable(gains, state, plant.x, plant.x, 0.0);
  Trace trace;
  for (int k = 0; k < steps; ++k) {
    const PidOutput out = PidUpdate(gains, state, setpoint, plant.x, kDt_s);
    EXPECT_EQ(out.status, PidStatus::kOk);
    plant.Step(out.output, kDt_s);
    trace.x.push_back(plant.x);
    trace.u.push_back(out.output);
  }
  return trace;
}

double Overshoot(const std::vector<double>& x, double setpoint) {
  return *std::max_element(x.begin(), x.end()) - setpoint;
}

PidGains PiGains(double kp, double ki) {
  PidGains gains;
  gains.kp = kp;
  gains.ki = ki;
  gains.anti_windup = AntiWindup::kNone;
  return gains;
}

TEST(Pid, FirstOrderPlantStepReachesSetpointWithoutSteadyStateError) {
  const PidGains gains = PiGains(1.0, 2.0);
  ASSERT_EQ(PidGainsError(gains), "");
  const Trace trace = RunLoop(gains, FirstOrderPlant{}, 1.0, 10000);
  EXPECT_NEAR(trace.x.back(), 1.0, 1e-6);
  // The steady state needs u = x / gain = 0.5, which only the integral supplies.
  EXPECT_NEAR(trace.u.back(), 0.5, 1e-6);
}

TEST(Pid, ProportionalOnlyLeavesSteadyStateErrorOnFirstOrderPlant) {
  // The counter-case: the zero error above is the integral's doing.
  const Trace trace = RunLoop(PiGains(1.0, 0.0), FirstOrderPlant{}, 1.0, 10000);
  EXPECT_NEAR(trace.x.back(), 2.0 / 3.0, 1e-6);  // K kp / (1 + K kp)
}

TEST(Pid, SecondOrderPlantWithLoadStepReachesSetpointWithoutSteadyStateError) {
  PidGains gains;
  gains.kp = 40.0;
  gains.ki = 40.0;
  gains.kd = 10.0;
  gains.derivative_filter_time_constant_s = 0.005;
  gains.anti_windup = AntiWindup::kBackCalculation;
  gains.back_calculation_gain_per_s = 1.0;
  ASSERT_EQ(PidGainsError(gains), "");
  const Trace trace = RunLoop(gains, SecondOrderPlant{}, 0.1, 20000);
  EXPECT_NEAR(trace.x.back(), 0.1, 1e-7);
  EXPECT_NEAR(trace.u.back(), 3.0, 1e-5);  // holds the load
  // Well damped with these gains: under 20 % overshoot.
  EXPECT_LT(Overshoot(trace.x, 0.1), 0.02);
}

TEST(Pid, SetpointStepGivesNoDerivativeKick) {
  PidGains gains;
  gains.kp = 2.0;
  gains.kd = 5.0;
  gains.derivative_filter_time_constant_s = 0.01;
  PidState state;
  PidEnable(gains, state, 0.0, 0.3, 0.0);
  const PidOutput before = PidUpdate(gains, state, 0.0, 0.3, kDt_s);
  // Setpoint 0 -> 1 with the measurement still: only the proportional term moves.
  const PidOutput out = PidUpdate(gains, state, 1.0, 0.3, kDt_s);
  EXPECT_DOUBLE_EQ(out.output - before.output, 2.0 * 1.0);
  EXPECT_DOUBLE_EQ(state.filtered_derivative, 0.0);
}

TEST(Pid, DerivativeIsFilteredRateOfMeasurement) {
  PidGains gains;
  gains.kd = 1.0;
  gains.derivative_filter_time_constant_s = 0.02;
  PidState state;
  PidEnable(gains, state, 0.0, 0.0, 0.0);
  // A ramp of slope 0.5/s: the filtered derivative converges to the slope, so the output to
  // -kd * 0.5.
  double out = 0.0;
  for (int k = 1; k <= 1000; ++k) out = PidUpdate(gains, state, 0.0, 0.5 * k * kDt_s, kDt_s).output;
  EXPECT_NEAR(out, -0.5, 1e-9);
  // A measurement step of 1 gives at most 1 / (Tf + dt), not 1 / dt.
  PidEnable(gains, state, 0.0, 0.0, 0.0);
  out = PidUpdate(gains, state, 0.0, 1.0, kDt_s).output;
  EXPECT_NEAR(out, -1.0 / (0.02 + kDt_s), 1e-9);
}

TEST(Pid, OutputLimitsAreAlwaysRespected) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> value(-10.0, 10.0);
  for (AntiWindup mode : {AntiWindup::kNone, AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    PidGains gains;
    gains.kp = 3.0;
    gains.ki = 50.0;
    gains.kd = 0.2;
    gains.derivative_filter_time_constant_s = 0.002;
    gains.output_min = -0.7;
    gains.output_max = 1.3;
    gains.anti_windup = mode;
    gains.back_calculation_gain_per_s = 20.0;
    ASSERT_EQ(PidGainsError(gains), "");
    PidState state;
    PidEnable(gains, state, 0.0, 0.0, 0.0);
    for (int k = 0; k < 20000; ++k) {
      const PidOutput out = PidUpdate(gains, state, value(rng), value(rng), kDt_s, value(rng));
      ASSERT_GE(out.output, gains.output_min);
      ASSERT_LE(out.output, gains.output_max);
      if (out.output == gains.output_min || out.output == gains.output_max) {
        // Saturated exactly when the unclamped value was beyond; at the limit itself it may
        // be either, so only the converse is checked.
      } else {
        ASSERT_FALSE(out.saturated);
      }
    }
  }
}

// A leg position loop: the drive takes a speed command, limited to 0.1 m/s, so the leg is an
// integrator x' = u.
struct VelocityDrivenLeg {
  double x = 0.0;
  void Step(double u, double dt_s) { x += u * dt_s; }
};

// The windup scenario of thesis Fig. 4.8: a 0.2 m step saturates the drive for about two
// seconds; the integral keeps growing unless anti-windup stops it, and the stored excess
// comes out as overshoot.
double SaturationRecoveryOvershoot(AntiWindup mode) {
  PidGains gains;
  gains.kp = 2.0;
  gains.ki = 1.0;
  gains.output_min = -0.1;
  gains.output_max = 0.1;
  gains.anti_windup = mode;
  gains.back_calculation_gain_per_s = 2.0;  // tracking time constant Tt = 0.5 s
  EXPECT_EQ(PidGainsError(gains), "");
  const Trace trace = RunLoop(gains, VelocityDrivenLeg{}, 0.2, 30000);
  EXPECT_NEAR(trace.x.back(), 0.2, 1e-4) << "mode " << static_cast<int>(mode);
  return Overshoot(trace.x, 0.2);
}

TEST(Pid, SaturationRecoveryWithoutAntiWindupOvershootsMuchMore) {
  const double none = SaturationRecoveryOvershoot(AntiWindup::kNone);
  const double clamping = SaturationRecoveryOvershoot(AntiWindup::kClamping);
  const double back_calculation = SaturationRecoveryOvershoot(AntiWindup::kBackCalculation);
  RecordProperty("overshoot_none", std::to_string(none));
  RecordProperty("overshoot_clamping", std::to_string(clamping));
  RecordProperty("overshoot_back_calculation", std::to_string(back_calculation));
  std::printf("saturation recovery overshoot: none %.4f, clamping %.4f, back-calculation %.4f\n",
              none, clamping, back_calculation);
  // Without anti-windup the integral stored during saturation overshoots by a lot (the same
  // loop unsaturated overshoots a 0.2 m step by about 0.027 m).
  EXPECT_GT(none, 0.05);
  // Each anti-windup mode cuts it by a clear factor; this fails if the mode does nothing.
  EXPECT_LT(clamping, none / 5.0);
  EXPECT_LT(back_calculation, none / 5.0);
}

TEST(Pid, SaturationHoldsIntegralBoundedWithAntiWindup) {
  // Held in saturation for a long time (an unreachable setpoint), the integral grows without
  // bound with no anti-windup but stays bounded with either mode.
  for (AntiWindup mode : {AntiWindup::kNone, AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    PidGains gains = PiGains(1.0, 4.0);
    gains.output_min = -1.0;
    gains.output_max = 1.0;
    gains.anti_windup = mode;
    gains.back_calculation_gain_per_s = 4.0;
    PidState state;
    PidEnable(gains, state, 10.0, 0.0, 0.0);
    for (int k = 0; k < 10000; ++k) (void)PidUpdate(gains, state, 10.0, 0.0, kDt_s);
    if (mode == AntiWindup::kNone) {
      EXPECT_GT(state.integral, 30.0);
    } else {
      EXPECT_LT(state.integral, 1.0 + 1e-9) << static_cast<int>(mode);
    }
  }
}

TEST(Pid, EnableIsBumpless) {
  // The plant rests at x = 1.4 under a manual output of 0.7; the operator switches to
  // automatic with a setpoint of 1.0.
  PidGains gains;
  gains.kp = 1.5;
  gains.ki = 2.0;
  gains.kd = 0.1;
  gains.derivative_filter_time_constant_s = 0.01;
  gains.output_min = -1.0;
  gains.output_max = 1.0;
  gains.anti_windup = AntiWindup::kBackCalculation;
  gains.back_calculation_gain_per_s = 2.0;
  FirstOrderPlant plant{.tau_s = 0.5, .gain = 2.0, .x = 1.4};
  PidState state;
  PidEnable(gains, state, 1.0, plant.x, 0.7, 0.05);
  const PidOutput first = PidUpdate(gains, state, 1.0, plant.x, kDt_s, 0.05);
  EXPECT_NEAR(first.output, 0.7, 1e-12);
  // And it moves on smoothly: no step larger than the loop's own rate of change.
  double previous = first.output;
  for (int k = 0; k < 2000; ++k) {
    plant.Step(previous, kDt_s);
    const double u = PidUpdate(gains, state, 1.0, plant.x, kDt_s, 0.05).output;
    EXPECT_LT(std::abs(u - previous), 0.01);
    previous = u;
  }
  EXPECT_NEAR(plant.x, 1.0, 0.05);
}

TEST(Pid, EnableClampsTheHeldOutputIntoTheLimits) {
  PidGains gains = PiGains(1.0, 1.0);
  gains.output_max = 0.5;
  PidState state;
  PidEnable(gains, state, 0.0, 0.0, 2.0);
  EXPECT_DOUBLE_EQ(PidUpdate(gains, state, 0.0, 0.0, kDt_s).output, 0.5);
}

TEST(Pid, DisabledReturnsZeroAndFlagsIt) {
  const PidGains gains = PiGains(1.0, 1.0);
  PidState state;
  const PidOutput out = PidUpdate(gains, state, 1.0, 0.0, kDt_s);
  EXPECT_EQ(out.status, PidStatus::kDisabled);
  EXPECT_EQ(out.output, 0.0);
  PidEnable(gains, state, 1.0, 0.0, 0.3);
  PidDisable(state);
  EXPECT_EQ(PidUpdate(gains, state, 1.0, 0.0, kDt_s).status, PidStatus::kDisabled);
}

TEST(Pid, NonFiniteInputHoldsLastOutputAndLeavesStateAsItWas) {
  PidGains gains;
  gains.kp = 1.0;
  gains.ki = 3.0;
  gains.kd = 0.2;
  gains.derivative_filter_time_constant_s = 0.01;
  PidState state;
  PidState reference;
  PidEnable(gains, state, 1.0, 0.0, 0.0);
  PidEnable(gains, reference, 1.0, 0.0, 0.0);
  double held = 0.0;
  for (int k = 0; k < 10; ++k) {
    held = PidUpdate(gains, state, 1.0, 0.01 * k, kDt_s).output;
    (void)PidUpdate(gains, reference, 1.0, 0.01 * k, kDt_s);
  }
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int which = 0; which < 3; ++which) {
      const double sp = which == 0 ? bad : 1.0;
      const double m = which == 1 ? bad : 0.1;
      const double ff = which == 2 ? bad : 0.0;
      const PidOutput out = PidUpdate(gains, state, sp, m, kDt_s, ff);
      EXPECT_EQ(out.status, PidStatus::kRejectedInput);
      EXPECT_EQ(out.output, held);
    }
  }
  // The rejected cycles left no trace: the loop continues exactly as the reference.
  EXPECT_EQ(PidUpdate(gains, state, 1.0, 0.1, kDt_s).output,
            PidUpdate(gains, reference, 1.0, 0.1, kDt_s).output);
  EXPECT_EQ(state.integral, reference.integral);
}

TEST(Pid, NonPositiveOrNonFiniteDtIsRejected) {
  const PidGains gains = PiGains(1.0, 1.0);
  PidState state;
  PidEnable(gains, state, 1.0, 0.0, 0.0);
  const double held = PidUpdate(gains, state, 1.0, 0.0, kDt_s).output;
  const PidState before = state;
  for (double dt : {0.0, -kDt_s, kNaN, kInf}) {
    const PidOutput out = PidUpdate(gains, state, 1.0, 0.5, dt);
    EXPECT_EQ(out.status, PidStatus::kRejectedInput) << dt;
    EXPECT_EQ(out.output, held);
    EXPECT_EQ(state.integral, before.integral);
    EXPECT_EQ(state.previous_measurement, before.previous_measurement);
  }
}

TEST(Pid, RejectedBeforeAnyCycleHoldsTheEnableOutput) {
  const PidGains gains = PiGains(1.0, 1.0);
  PidState state;
  PidEnable(gains, state, kNaN, kNaN, kNaN);  // sanitised to zeros
  EXPECT_TRUE(std::isfinite(state.integral));
  EXPECT_EQ(PidUpdate(gains, state, kNaN, 0.0, kDt_s).output, 0.0);
}

TEST(Pid, HugeFiniteInputsNeverGiveNaN) {
  PidGains gains;
  gains.kp = 1e300;
  gains.ki = 1e300;
  gains.kd = 1e300;
  gains.anti_windup = AntiWindup::kClamping;
  PidState state;
  PidEnable(gains, state, 0.0, 0.0, 0.0);
  for (double m : {1e300, -1e300, 1e308, -1e308}) {
    const PidOutput out = PidUpdate(gains, state, -m, m, kDt_s);
    EXPECT_TRUE(std::isfinite(out.output));
    EXPECT_TRUE(std::isfinite(state.integral));
  }
}

TEST(Pid, GainsErrorNamesTheBadField) {
  PidGains good = PiGains(1.0, 1.0);
  EXPECT_EQ(PidGainsError(good), "");
  auto error_of = [&](auto mutate) {
    PidGains gains = good;
    mutate(gains);
    return PidGainsError(gains);
  };
  EXPECT_NE(error_of([](PidGains& g) { g.kp = -1.0; }).find("kp"), std::string::npos);
  EXPECT_NE(error_of([](PidGains& g) { g.ki = kNaN; }).find("ki"), std::string::npos);
  EXPECT_NE(error_of([](PidGains& g) { g.kd = kInf; }).find("kd"), std::string::npos);
  EXPECT_NE(error_of([](PidGains& g) { g.derivative_filter_time_constant_s = -0.1; })
                .find("derivative_filter"),
            std::string::npos);
  EXPECT_NE(error_of([](PidGains& g) { g.output_min = 1.0; g.output_max = 1.0; }).find("output"),
            std::string::npos);
  EXPECT_NE(error_of([](PidGains& g) { g.output_max = kNaN; }).find("output"), std::string::npos);
  EXPECT_NE(error_of([](PidGains& g) {
              g.anti_windup = AntiWindup::kBackCalculation;
              g.back_calculation_gain_per_s = 0.0;
            }).find("back_calculation"),
            std::string::npos);
}

}  // namespace
}  // namespace teleop::control

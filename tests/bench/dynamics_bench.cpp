// Benchmarks of the inverse dynamics on the loop path (the leg PID's feed-forward at 1 kHz),
// on the default platform configuration: one evaluation along a precomputed Table 2 motion
// (pose, twist and acceleration change every call), with and without an external wrench, and
// the pose-rate conversion that comes before it.
//
// Counter: allocations (per evaluation, counted by replacing the global operator new; must
// be 0).
// Run: dynamics_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>

#include "allocation_counter.hpp"

#include "teleop/core/default_paths.hpp"
#include "teleop/dynamics/inverse_dynamics.hpp"
#include "teleop/dynamics/pose_rates.hpp"
#include "teleop/master/dynamics_model.hpp"
#include "teleop/master/platform_config.hpp"

// Every allocation of the process goes through these, so the benchmarks can count the ones
// made inside the timed loop. The count is process-wide state by nature.

namespace teleop::dynamics {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const master::PlatformConfig& Config() {
  static const master::PlatformConfig config =
      master::LoadPlatformConfig(DefaultConfigPath("platform.yaml"));
  return config;
}

struct Sample {
  PoseVector pose;
  Vector6d rate;
  Vector6d accel;
  Vector6d V;
  Vector6d A;
};

// Every axis a sine whose peak speed is the Table 2 velocity (50 mm at 6 rad/s, 10 deg at
// 2 rad/s), incommensurate phases, sampled at 1 kHz.
std::vector<Sample> Table2Motion() {
  constexpr int kSamples = 10000;
  std::vector<Sample> samples;
  samples.reserve(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    const double t = 0.001 * k;
    Sample sample{Config().home, Vector6d::Zero(), Vector6d::Zero(), {}, {}};
    for (int axis = 0; axis < 6; ++axis) {
      const double amplitude = axis < 3 ? 0.05 : 10 * kDeg;
      const double omega = axis < 3 ? 6.0 : 2.0;
      const double phase = omega * t + 0.7 * axis;
      sample.pose[axis] += amplitude * std::sin(phase);
      sample.rate[axis] = amplitude * omega * std::cos(phase);
      sample.accel[axis] = -amplitude * omega * omega * std::sin(phase);
    }
    PoseRatesToMotion(sample.pose, sample.rate, sample.accel, sample.V, sample.A);
    samples.push_back(sample);
  }
  return samples;
}

void RunInverseDynamics(benchmark::State& state, const Vector6d& wrench) {
  const PlatformModel model = master::MakeDynamicsModel(Config());
  const std::vector<Sample> samples = Table2Motion();
  InverseDynamicsWorkspace workspace;
  InverseDynamicsResult result;
  std::size_t k = 0;
  long failures = 0;
  const long allocations_before = teleop::testing::AllocationCount();
  for (auto _ : state) {
    const Sample& sample = samples[k];
    const DynamicsStatus status =
        SolveInverseDynamics(model, sample.pose, sample.V, sample.A, wrench, workspace, result);
    benchmark::DoNotOptimize(result.actuator_force_n);
    failures += status == DynamicsStatus::kOk ? 0 : 1;
    k = k + 1 < samples.size() ? k + 1 : 0;
  }
  const long allocations = teleop::testing::AllocationCount() - allocations_before;
  state.counters["allocations"] = benchmark::Counter(static_cast<double>(allocations) /
                                                     static_cast<double>(state.iterations()));
  if (failures != 0) {
    state.SkipWithError("an inverse-dynamics evaluation met a singular pose");
  }
}

void BM_InverseDynamics(benchmark::State& state) { RunInverseDynamics(state, Vector6d::Zero()); }
BENCHMARK(BM_InverseDynamics);

void BM_InverseDynamicsWithWrench(benchmark::State& state) {
  Vector6d wrench;
  wrench << 10.0, -5.0, -700.0, 3.0, -2.0, 1.0;  // a seated operator, roughly
  RunInverseDynamics(state, wrench);
}
BENCHMARK(BM_InverseDynamicsWithWrench);

// Pose rates to twist and acceleration, then inverse dynamics: the whole feed-forward.
void BM_FeedForwardFromPoseRates(benchmark::State& state) {
  const PlatformModel model = master::MakeDynamicsModel(Config());
  const std::vector<Sample> samples = Table2Motion();
  InverseDynamicsWorkspace workspace;
  InverseDynamicsResult result;
  std::size_t k = 0;
  const long allocations_before = teleop::testing::AllocationCount();
  for (auto _ : state) {
    const Sample& sample = samples[k];
    Vector6d V;
    Vector6d A;
    PoseRatesToMotion(sample.pose, sample.rate, sample.accel, V, A);
    const DynamicsStatus status = SolveInverseDynamics(model, sample.pose, V, A, workspace, result);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(result.actuator_force_n);
    k = k + 1 < samples.size() ? k + 1 : 0;
  }
  state.counters["allocations"] =
      benchmark::Counter(static_cast<double>(teleop::testing::AllocationCount() - allocations_before) /
                         static_cast<double>(state.iterations()));
}
BENCHMARK(BM_FeedForwardFromPoseRates);

}  // namespace
}  // namespace teleop::dynamics

BENCHMARK_MAIN();

// Benchmarks of the kinematics on the loop path, on the thesis platform (tests/support):
// inverse kinematics of one pose, forward kinematics warm-started from the pose 1 ms earlier
// along a Table 2 motion (the 1 kHz measurement loop), and forward kinematics from home to
// random Table 2 poses (start-up, or recovery after a lost pose).
//
// Counters: newton_iterations (per solve), time_per_newton_iteration, and allocations (per
// solve, counted by replacing the global operator new; must be 0).
// Run: kinematics_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <numbers>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "allocation_counter.hpp"
#include "thesis_platform.hpp"

#include "teleop/kinematics/forward_kinematics.hpp"
#include "teleop/kinematics/inverse_kinematics.hpp"

// Every allocation of the process goes through these, so the benchmarks can count the ones
// made inside the timed loop. The count is process-wide state by nature.

namespace teleop::kinematics {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const testing::ThesisPlatform& Config() { return testing::Thesis(); }

void SetCounters(benchmark::State& state, long newton_iterations, long allocations) {
  const auto solves = static_cast<double>(state.iterations());
  state.counters["newton_iterations"] =
      benchmark::Counter(static_cast<double>(newton_iterations) / solves);
  state.counters["time_per_newton_iteration"] = benchmark::Counter(
      static_cast<double>(newton_iterations), benchmark::Counter::kIsRate |
                                                  benchmark::Counter::kInvert);
  state.counters["allocations"] = benchmark::Counter(static_cast<double>(allocations) / solves);
}

// The counter's own check: one escaping allocation per iteration must read as 1.
void BM_AllocationCounterSelfCheck(benchmark::State& state) {
  const long allocations_before = teleop::testing::AllocationCount();
  for (auto _ : state) {
    auto* value = new double{1.0};
    benchmark::DoNotOptimize(value);
    delete value;
  }
  state.counters["allocations"] =
      benchmark::Counter(static_cast<double>(teleop::testing::AllocationCount() - allocations_before) /
                         static_cast<double>(state.iterations()));
}
BENCHMARK(BM_AllocationCounterSelfCheck);

void BM_InverseKinematics(benchmark::State& state) {
  const Hexapod& hexapod = Config().actuators;
  PoseVector X_AB = Config().home;
  X_AB += PoseVector{0.05, -0.03, 0.02, 5 * kDeg, -3 * kDeg, 8 * kDeg};
  LegSolution legs;
  const long allocations_before = teleop::testing::AllocationCount();
  for (auto _ : state) {
    benchmark::DoNotOptimize(X_AB);
    SolveInverseKinematics(hexapod, X_AB, legs);
    benchmark::DoNotOptimize(legs);
  }
  state.counters["allocations"] =
      benchmark::Counter(static_cast<double>(teleop::testing::AllocationCount() - allocations_before) /
                         static_cast<double>(state.iterations()));
}
BENCHMARK(BM_InverseKinematics);

void BM_LegLengths(benchmark::State& state) {
  const Hexapod& hexapod = Config().actuators;
  PoseVector X_AB = Config().home;
  X_AB += PoseVector{0.05, -0.03, 0.02, 5 * kDeg, -3 * kDeg, 8 * kDeg};
  for (auto _ : state) {
    benchmark::DoNotOptimize(X_AB);
    LegLengths lengths = LegLengthsAt(hexapod, X_AB);
    benchmark::DoNotOptimize(lengths);
  }
}
BENCHMARK(BM_LegLengths);

// A combined motion at the Table 2 velocities, sampled at 1 kHz: every axis a sine whose peak
// speed is the Table 2 velocity (50 mm at 6 rad/s = 300 mm/s, 10 deg at 2 rad/s = 20 deg/s),
// with incommensurate phases so that the axes do not move in lockstep.
struct Trajectory {
  std::vector<PoseVector> poses;
  std::vector<LegLengths> lengths_m;
};

Trajectory Table2Motion(const Hexapod& hexapod) {
  constexpr int kSamples = 10000;
  constexpr double kPeriod_s = 0.001;
  Trajectory trajectory;
  for (int k = 0; k < kSamples; ++k) {
    const double t = k * kPeriod_s;
    PoseVector X_AB = Config().home;
    for (int axis = 0; axis < 6; ++axis) {
      const double amplitude = axis < 3 ? 0.05 : 10 * kDeg;
      const double omega = axis < 3 ? 6.0 : 2.0;
      X_AB[axis] += amplitude * std::sin(omega * t + 0.7 * axis);
    }
    LegSolution legs;
    SolveInverseKinematics(hexapod, X_AB, legs);
    if (!legs.reachable) {
      std::fprintf(stderr, "the benchmark motion leaves the workspace at t = %g s\n", t);
      std::abort();
    }
    trajectory.poses.push_back(X_AB);
    trajectory.lengths_m.push_back(legs.lengths_m);
  }
  return trajectory;
}

void RunForwardKinematicsWarm(benchmark::State& state, const Hexapod& hexapod) {
  const Trajectory trajectory = Table2Motion(hexapod);
  const std::size_t samples = trajectory.poses.size();
  std::size_t k = 1;
  long newton_iterations = 0;
  long failures = 0;
  const long allocations_before = teleop::testing::AllocationCount();
  for (auto _ : state) {
    const FkResult fk =
        SolveForwardKinematics(hexapod, trajectory.lengths_m[k], trajectory.poses[k - 1]);
    benchmark::DoNotOptimize(fk);
    newton_iterations += fk.iterations;
    failures += fk.converged() ? 0 : 1;
    k = k + 1 < samples ? k + 1 : 1;
  }
  const long allocations = teleop::testing::AllocationCount() - allocations_before;
  SetCounters(state, newton_iterations, allocations);
  if (failures != 0) {
    state.SkipWithError("a forward-kinematics solve did not converge");
  }
}

void BM_ForwardKinematicsWarm(benchmark::State& state) {
  RunForwardKinematicsWarm(state, Config().actuators);
}
BENCHMARK(BM_ForwardKinematicsWarm);

void BM_ForwardKinematicsWarmPotentiometers(benchmark::State& state) {
  RunForwardKinematicsWarm(state, Config().potentiometers);
}
BENCHMARK(BM_ForwardKinematicsWarmPotentiometers);

// The platform loop's way: each solve from the pose extrapolated from the last two.
void RunForwardKinematicsTracked(benchmark::State& state, const Hexapod& hexapod) {
  const Trajectory trajectory = Table2Motion(hexapod);
  const std::size_t samples = trajectory.poses.size();
  ForwardKinematicsTracker tracker{trajectory.poses[0]};
  std::size_t k = 1;
  long newton_iterations = 0;
  long failures = 0;
  const long allocations_before = teleop::testing::AllocationCount();
  for (auto _ : state) {
    const FkResult fk = tracker.Solve(hexapod, trajectory.lengths_m[k]);
    benchmark::DoNotOptimize(fk);
    newton_iterations += fk.iterations;
    failures += fk.converged() ? 0 : 1;
    if (++k == samples) {  // back to the start: a jump the tracker must not extrapolate
      k = 1;
      tracker.Restart(trajectory.poses[0]);
    }
  }
  const long allocations = teleop::testing::AllocationCount() - allocations_before;
  SetCounters(state, newton_iterations, allocations);
  if (failures != 0) {
    state.SkipWithError("a forward-kinematics solve did not converge");
  }
}

void BM_ForwardKinematicsTracked(benchmark::State& state) {
  RunForwardKinematicsTracked(state, Config().actuators);
}
BENCHMARK(BM_ForwardKinematicsTracked);

void BM_ForwardKinematicsTrackedPotentiometers(benchmark::State& state) {
  RunForwardKinematicsTracked(state, Config().potentiometers);
}
BENCHMARK(BM_ForwardKinematicsTrackedPotentiometers);

void BM_ForwardKinematicsFromHome(benchmark::State& state) {
  const Hexapod& hexapod = Config().actuators;
  const PoseVector& home = Config().home;
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<LegLengths> targets;
  while (targets.size() < 4096) {
    PoseVector X_AB = home;
    for (int axis = 0; axis < 6; ++axis) {
      X_AB[axis] += unit(rng) * (axis < 3 ? 0.125 : 25 * kDeg);
    }
    LegSolution legs;
    SolveInverseKinematics(hexapod, X_AB, legs);
    if (legs.reachable) {
      targets.push_back(legs.lengths_m);
    }
  }
  std::size_t k = 0;
  long newton_iterations = 0;
  long failures = 0;
  const long allocations_before = teleop::testing::AllocationCount();
  for (auto _ : state) {
    const FkResult fk = SolveForwardKinematics(hexapod, targets[k], home);
    benchmark::DoNotOptimize(fk);
    newton_iterations += fk.iterations;
    failures += fk.converged() ? 0 : 1;
    k = k + 1 < targets.size() ? k + 1 : 0;
  }
  const long allocations = teleop::testing::AllocationCount() - allocations_before;
  SetCounters(state, newton_iterations, allocations);
  if (failures != 0) {
    state.SkipWithError("a forward-kinematics solve did not converge");
  }
}
BENCHMARK(BM_ForwardKinematicsFromHome);

}  // namespace
}  // namespace teleop::kinematics

BENCHMARK_MAIN();

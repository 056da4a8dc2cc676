// The compute part of one cycle of the master's platform loop: FK of the encoder and the
// potentiometer lengths, motion limits, IK, inverse dynamics, six PIDs and the safety checks
// (PlatformController::Step), while the engaged platform follows the chapter-5 circle on the
// simulated platform. The plant's own physics runs between the timed cycles and is not
// counted (manual timing around Step alone).

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "teleop/master/hw/simulated_platform.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_controller.hpp"
#include "teleop/master/platform_setup.hpp"

namespace teleop::master {
namespace {

void BM_ControllerCycle(benchmark::State& state) {
  const PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  const double dt_s = config.controller.period_s;
  hw::SimulatedPlatform plant(MakeSimulatedPlatformConfig(config, config.home));
  PlatformController controller(MakeControllerConfig(config), plant, plant);
  double t_s = 0.0;
  controller.RequestStart();
  while (controller.status().mode != PlatformMode::kParked || controller.status().cycle < 2) {
    controller.Step(t_s);
    plant.Advance(dt_s);
    t_s += dt_s;
  }
  controller.RequestEngage();
  for (auto _ : state) {
    kinematics::PoseVector request = config.home;
    const double angle = 2 * std::numbers::pi * t_s / 10.0;
    request[0] += 0.1 * (std::cos(angle) - 1.0) * 0.5;
    request[1] += 0.1 * std::sin(angle) * 0.5;
    controller.SetPoseRequest(request, t_s);
    const auto start = std::chrono::steady_clock::now();
    controller.Step(t_s);
    const auto end = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(end - start).count());
    plant.Advance(dt_s);
    t_s += dt_s;
  }
  // A faulted controller would skip most of the work: say so in the output.
  state.counters["engaged"] = controller.status().mode == PlatformMode::kEngaged ? 1.0 : 0.0;
  state.counters["pot_fk_iterations"] = controller.status().potentiometer_fk_iterations;
}
BENCHMARK(BM_ControllerCycle)->UseManualTime()->Unit(benchmark::kMicrosecond)->Iterations(20000);

}  // namespace
}  // namespace teleop::master

BENCHMARK_MAIN();

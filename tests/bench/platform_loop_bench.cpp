// The master's platform loop for real: PlatformController and the simulated platform on a
// PeriodicLoop at 1 kHz (absolute monotonic deadlines, SCHED_FIFO and mlockall where
// permitted), following the chapter-5 circle. Prints the cycle time, the period jitter (how
// late each cycle started) and the overruns. Run on purpose:
//   platform_loop_bench [seconds]      (default 60)

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <thread>

#include "teleop/core/periodic_loop.hpp"
#include "teleop/master/hw/simulated_platform.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/master/platform_controller.hpp"
#include "teleop/master/platform_setup.hpp"

int main(int argc, char** argv) {
  using namespace teleop::master;
  const double seconds = argc > 1 ? std::atof(argv[1]) : 60.0;
  if (!(seconds > 0.0 && seconds <= 3600.0)) {
    std::fprintf(stderr, "usage: platform_loop_bench [seconds in (0, 3600]]\n");
    return 2;
  }
  const PlatformConfig config = LoadPlatformConfig(TELEOP_DEFAULT_PLATFORM_CONFIG);
  const double dt_s = config.controller.period_s;
  teleop::master::hw::SimulatedPlatform plant(MakeSimulatedPlatformConfig(config, config.home));
  PlatformController controller(MakeControllerConfig(config), plant, plant);
  controller.RequestStart();

  double engaged_at_s = -1.0;
  teleop::PeriodicLoop loop(
      std::chrono::nanoseconds{static_cast<long>(std::lround(dt_s * 1e9))},
      [&](double now_s) {
        const PlatformStatus& status = controller.status();
        if (status.mode == PlatformMode::kParked && status.faults == kFaultNone &&
            engaged_at_s < 0.0 && status.cycle > 1) {
          controller.RequestEngage();
          engaged_at_s = now_s;
        }
        if (engaged_at_s >= 0.0) {
          teleop::kinematics::PoseVector request = config.home;
          const double angle = 2 * std::numbers::pi * (now_s - engaged_at_s) / 10.0;
          request[0] += 0.05 * (std::cos(angle) - 1.0);
          request[1] += 0.05 * std::sin(angle);
          controller.SetPoseRequest(request, now_s);
        }
        controller.Step(now_s);
        plant.Advance(dt_s);  // the simulated plant shares the cycle, as in the default run
      });
  const teleop::LoopSetup setup = loop.Start();
  if (!setup.warning.empty()) {
    std::fprintf(stderr, "warning: %s\n", setup.warning.c_str());
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  loop.Stop();
  const teleop::LoopStatistics s = loop.Statistics();
  std::printf("platform loop, %.0f s at %.0f Hz: SCHED_FIFO %s, memory locked %s\n", seconds,
              1.0 / dt_s, setup.realtime_priority ? "yes" : "no",
              setup.memory_locked ? "yes" : "no");
  std::printf("cycles %llu, overruns %llu, final mode %d, faults %u\n",
              static_cast<unsigned long long>(s.cycles),
              static_cast<unsigned long long>(s.overruns),
              static_cast<int>(controller.status().mode), controller.status().faults);
  std::printf("cycle time (controller + simulated plant): min %.1f us, median %.1f us, "
              "p99 %.1f us, max %.1f us\n",
              s.cycle_min_s * 1e6, s.cycle_median_s * 1e6, s.cycle_p99_s * 1e6,
              s.cycle_max_s * 1e6);
  std::printf("start lateness (period jitter): median %.1f us, p99 %.1f us, max %.1f us\n",
              s.start_lateness_median_s * 1e6, s.start_lateness_p99_s * 1e6,
              s.start_lateness_max_s * 1e6);
  return 0;
}

#pragma once
// On a real bus the IMU's frames arrive between the slave's cycles (the IMU keeps its own
// 100 Hz clock; the loop reads the bus at 200 Hz), so a frame would wait up to a period for
// the cycle that decodes it, and the vehicle state for the master with it. ImuWatch hears the
// IMU's ids alone on a second socket of the same interface, and posts the loop's wake-up for
// each of their frames: the loop then runs a cycle at once (the frame is on the main socket
// too, the kernel delivers every frame to every socket).

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "teleop/can/socket_can_port.hpp"
#include "teleop/core/wakeup.hpp"

namespace teleop::slave {

class ImuWatch {
 public:
  /// Opens the watching socket on `interface_name` (throws can::CanSetupError as
  /// SocketCanPort does) and starts its thread at SCHED_FIFO `priority` (<= 0: normal), which
  /// posts `wakeup` per IMU frame. `wakeup` must outlive the watch.
  ImuWatch(const std::string& interface_name, Wakeup& wakeup, int priority);
  ~ImuWatch();
  ImuWatch(const ImuWatch&) = delete;
  ImuWatch& operator=(const ImuWatch&) = delete;

  /// Whether an IMU frame arrived since the last call (and forgets it). Real-time safe.
  [[nodiscard]] bool TakeArrival() noexcept { return arrived_.exchange(false); }
  /// IMU frames heard so far.
  [[nodiscard]] std::uint64_t frames() const noexcept { return frames_.load(); }
  /// Why the thread runs at normal priority; empty when it got what it asked for.
  [[nodiscard]] const std::string& priority_warning() const noexcept { return priority_warning_; }

  /// Ends the thread (within its 50 ms receive timeout). Idempotent.
  void Stop() noexcept;

 private:
  void Run() noexcept;

  can::SocketCanPort port_;
  Wakeup& wakeup_;
  std::atomic<bool> arrived_{false};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> frames_{0};
  std::string priority_warning_;
  std::thread thread_;
};

}  // namespace teleop::slave

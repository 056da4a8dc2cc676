#include "imu_watch.hpp"

#include <chrono>

#include "teleop/can/vehicle_protocol.hpp"
#include "teleop/core/realtime_priority.hpp"

namespace teleop::slave {
namespace {

can::SocketCanOptions ImuOnly() {
  can::SocketCanOptions options;
  options.filters = {can::CanFilter::Standard(can::message_id::kImuSpecificForce),
                     can::CanFilter::Standard(can::message_id::kImuAngularRate)};
  return options;
}

}  // namespace

ImuWatch::ImuWatch(const std::string& interface_name, Wakeup& wakeup, int priority)
    : port_(interface_name, ImuOnly()), wakeup_(wakeup) {
  thread_ = std::thread([this] { Run(); });
  priority_warning_ = SetFifoPriority(thread_.native_handle(), priority);
}

ImuWatch::~ImuWatch() { Stop(); }

void ImuWatch::Stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void ImuWatch::Run() noexcept {
  can::CanFrame frame;
  while (!stop_.load()) {
    const can::CanStatus status = port_.Receive(frame, std::chrono::milliseconds{50});
    if (status == can::CanStatus::kOk) {
      frames_.fetch_add(1);
      arrived_.store(true);
      wakeup_.Post();
    } else if (status == can::CanStatus::kClosed || status == can::CanStatus::kIoError) {
      // The main socket reports the bus's trouble; this one only stops being early.
      std::this_thread::sleep_for(std::chrono::milliseconds{50});
    }
  }
}

}  // namespace teleop::slave

#include "teleop/master/estop_publisher.hpp"

#include <utility>

namespace teleop::master {

EstopPublisher::EstopPublisher(dds::Participant& participant, std::uint32_t vehicle_id,
                               std::string station, bool engaged, std::string reason)
    : writer_{participant} {
  message_.header.key = vehicle_id;
  message_.station.Assign(station);
  message_.engaged = engaged;
  message_.reason.Assign(reason);
  thread_ = std::thread{[this] { Run(); }};
}

EstopPublisher::~EstopPublisher() {
  {
    const std::lock_guard lock{mutex_};
    stop_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void EstopPublisher::Set(bool engaged, std::string reason) {
  {
    const std::lock_guard lock{mutex_};
    if (message_.engaged == engaged && message_.reason.View() == reason) return;
    message_.engaged = engaged;
    message_.reason.Assign(reason);
    dirty_ = true;
  }
  changed_.notify_all();
}

bool EstopPublisher::engaged() const {
  const std::lock_guard lock{mutex_};
  return message_.engaged;
}

std::uint64_t EstopPublisher::written() const {
  const std::lock_guard lock{mutex_};
  return written_;
}

void EstopPublisher::Run() {
  std::unique_lock lock{mutex_};
  while (!stop_) {
    messages::EmergencyStop message = message_;
    dirty_ = false;
    lock.unlock();
    // The write may block for the profile's max blocking time (5 ms): never under the lock.
    const bool ok = writer_.Publish(message);
    lock.lock();
    if (ok) ++written_;
    changed_.wait_for(lock, kEstopRepeatPeriod, [this] { return stop_ || dirty_; });
  }
}

}  // namespace teleop::master

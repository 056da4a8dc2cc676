#include "teleop/master/operator_publisher.hpp"

#include <chrono>

#include "teleop/dds/clock.hpp"

namespace teleop::master {

OperatorStopOutput SharedOperatorStop::Update(double now_s, bool input_estop, bool input_reset) {
  const std::lock_guard lock{mutex_};
  const OperatorStopOutput out = stop_.Update(now_s, input_estop, input_reset);
  publisher_.Set(out.engaged, stop_.Describe());
  return out;
}

std::expected<std::string, std::string> SharedOperatorStop::Run(ControlCommand command,
                                                                double now_s, bool has_operator) {
  const std::lock_guard lock{mutex_};
  std::expected<std::string, std::string> result;
  switch (command) {
    case ControlCommand::kEstopEngage: result = stop_.Engage(now_s); break;
    case ControlCommand::kEstopRelease: result = stop_.Release(now_s); break;
    case ControlCommand::kEstopStatus: result = "emergency stop " + stop_.Describe(); break;
    case ControlCommand::kReset:
      result = has_operator
                   ? stop_.Reset(now_s)
                   : std::unexpected{std::string{"this drive has no operator "
                                                 "(--driver-scenario, --operator-input): no "
                                                 "driver controls carry a reset"}};
      break;
    case ControlCommand::kHome:
    case ControlCommand::kEngage:
    case ControlCommand::kPark:
    case ControlCommand::kStatus:
      result = std::unexpected{std::string{"not an emergency-stop command: "} +
                               ToString(command)};
      break;
  }
  publisher_.Set(stop_.engaged(), stop_.Describe());
  return result;
}

bool SharedOperatorStop::EngagedWithin(double now_s, double window_s) const {
  const std::lock_guard lock{mutex_};
  return stop_.EngagedWithin(now_s, window_s);
}

bool SharedOperatorStop::engaged() const {
  const std::lock_guard lock{mutex_};
  return stop_.engaged();
}

std::uint64_t SharedOperatorStop::engagements() const {
  const std::lock_guard lock{mutex_};
  return stop_.engagements();
}

OperatorPublisher::OperatorPublisher(dds::Participant& participant,
                                     std::unique_ptr<hw::OperatorInput> input,
                                     std::uint32_t vehicle_id, int fifo_priority,
                                     SharedOperatorStop& stop)
    : input_(std::move(input)),
      generator_(*input_, vehicle_id),
      writer_(participant),
      stop_word_(&stop),
      // The main loop locks the process's memory; this loop only asks for its priority.
      loop_(hw::kDriverControlsPeriod, [this](double) { Cycle(); }, fifo_priority, false,
            "the driver-controls publisher") {}

std::string OperatorPublisher::Start() {
  if (started_) return {};
  started_ = true;
  const LoopSetup setup = loop_.Start();
  realtime_ = setup.realtime_priority;
  return setup.warning;
}

std::optional<messages::DriverControls> OperatorPublisher::LastPublished() noexcept {
  messages::DriverControls controls;
  return last_published_.Read(controls) ? std::optional{controls} : std::nullopt;
}

std::optional<hw::InputFault> OperatorPublisher::fault() const noexcept {
  const int fault = fault_.load();
  return fault < 0 ? std::nullopt : std::optional{static_cast<hw::InputFault>(fault)};
}

void OperatorPublisher::Cycle() {
  // The input is sampled now, right before the write: the loop's deadline only paces it.
  const double now_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  hw::DriverControlsSample sample = generator_.Step(now_s, dds::RealtimeNowNs());
  // The input's e-stop and reset become the master's (with the terminal's): the flag in
  // every sample while engaged, a reset press held long enough not to be lost.
  const OperatorStopOutput word =
      stop_word_->Update(now_s, sample.controls.emergency_stop, sample.controls.reset_request);
  sample.controls.emergency_stop = word.engaged;
  sample.controls.reset_request = word.reset_request;
  if (!sample.valid) {
    invalid_.fetch_add(1);
  }
  fault_.store(sample.fault ? static_cast<int>(*sample.fault) : -1);
  if (writer_.Write(sample.controls)) {
    published_.fetch_add(1);
    last_published_.Write(sample.controls);
  }
}

}  // namespace teleop::master

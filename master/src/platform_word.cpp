#include "platform_word.hpp"

#include "teleop/master/drive_command.hpp"

namespace teleop::master {

void PlatformWord::Observe(const LoopSnapshot& snapshot, bool ending, double now_s) {
  const std::lock_guard lock{mutex_};
  mode_ = snapshot.mode;
  faults_ = snapshot.faults;
  ending_ = ending;
  const bool homed = mode_ != PlatformMode::kOff && mode_ != PlatformMode::kHoming;
  if (faults_ != kFaultNone || mode_ == PlatformMode::kEngaged || ending) {
    engage_pending_ = false;
  }
  if (engage_pending_ && mode_ == PlatformMode::kParked && snapshot.cycle > 1) {
    controller_.RequestEngage();
  }
  const bool waiting = engage_pending_ || (homing_asked_ && !homed && faults_ == kFaultNone);
  if (!waiting) {
    word_since_s_.reset();
  }
  now_s_ = now_s;
}

double PlatformWord::PendingSeconds() const {
  const std::lock_guard lock{mutex_};
  return word_since_s_ ? now_s_ - *word_since_s_ : -1.0;
}

bool PlatformWord::home_asked() const {
  const std::lock_guard lock{mutex_};
  return homing_asked_;
}

std::expected<std::string, std::string> PlatformWord::Run(ControlCommand command, double now_s) {
  const std::lock_guard lock{mutex_};
  if (command == ControlCommand::kStatus) {
    return "platform " + DescribeLocked();
  }
  if (ending_) {
    return std::unexpected{std::string{"refused: the drive is stopping: the platform parks "
                                       "before the process exits"}};
  }
  const bool latched = faults_ != kFaultNone;
  const std::string fault_refusal = "refused: a fault is latched: " + FaultList(faults_) +
                                    " (`teleop-master reset` clears it once parked)";
  switch (command) {
    case ControlCommand::kHome:
      if (latched) return std::unexpected{fault_refusal};
      if (mode_ == PlatformMode::kOff) {
        HomeLocked(now_s);
        return std::string{"homing: the potentiometers give the leg lengths, then the "
                           "platform parks at home"};
      }
      if (mode_ == PlatformMode::kHoming) return std::string{"already homing"};
      return "already homed: platform " + DescribeLocked();
    case ControlCommand::kEngage:
      if (latched) return std::unexpected{fault_refusal};
      switch (mode_) {
        case PlatformMode::kEngaged: return std::string{"already engaged"};
        case PlatformMode::kParking:
          return std::unexpected{std::string{"refused: the platform is parking to home; "
                                             "engage once it is parked"}};
        case PlatformMode::kOff:
          HomeLocked(now_s);
          AskEngageLocked(now_s);
          return std::string{"homing, then engaging at home"};
        case PlatformMode::kHoming:
          AskEngageLocked(now_s);
          return std::string{"engaging once homed"};
        case PlatformMode::kParked:
          AskEngageLocked(now_s);
          controller_.RequestEngage();
          return std::string{"engaging"};
      }
      break;
    case ControlCommand::kPark:
      engage_pending_ = false;
      switch (mode_) {
        case PlatformMode::kEngaged:
          controller_.RequestPark();
          return std::string{"parking to home"};
        case PlatformMode::kParking: return std::string{"already parking to home"};
        case PlatformMode::kHoming:
          return std::string{"homing: the platform parks at home and stays parked"};
        case PlatformMode::kParked: return std::string{"already parked"};
        case PlatformMode::kOff:
          return std::string{"already parked (not homed: the legs rest on their brakes)"};
      }
      break;
    case ControlCommand::kStatus:
    case ControlCommand::kReset:
    case ControlCommand::kEstopEngage:
    case ControlCommand::kEstopRelease:
    case ControlCommand::kEstopStatus: break;
  }
  return std::unexpected{std::string{"not a platform command: "} + ToString(command)};
}

std::optional<std::string> PlatformWord::Reset() {
  const std::lock_guard lock{mutex_};
  if (faults_ == kFaultNone || ending_) return std::nullopt;
  controller_.RequestReset();
  return "platform faults (" + FaultList(faults_) + ") cleared once parked";
}

void PlatformWord::EngageAtStart(double now_s) {
  const std::lock_guard lock{mutex_};
  HomeLocked(now_s);
  AskEngageLocked(now_s);
}

void PlatformWord::HomeLocked(double now_s) {
  controller_.RequestStart();
  homing_asked_ = true;
  word_since_s_ = now_s;
}

void PlatformWord::AskEngageLocked(double now_s) {
  engage_pending_ = true;
  if (!word_since_s_) word_since_s_ = now_s;
}

std::string PlatformWord::DescribeLocked() const {
  std::string text = PlatformModeName(mode_);
  if (mode_ == PlatformMode::kOff) text += " (not homed)";
  text += ", faults: " + FaultList(faults_);
  if (engage_pending_) text += ", engaging once parked at home";
  if (ending_) text += ", the drive is stopping";
  return text;
}

}  // namespace teleop::master

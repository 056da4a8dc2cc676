#include "teleop/master/operator_stop.hpp"

namespace teleop::master {

void OperatorStop::Track(double now_s, bool was_engaged) noexcept {
  if (!was_engaged && engaged()) {
    ++engagements_;
    reset_until_s_.reset();  // a reset pressed before the stop does not outlive it
  }
  if (was_engaged && !engaged()) released_at_s_ = now_s;
}

OperatorStopOutput OperatorStop::Update(double now_s, bool input_estop, bool input_reset) noexcept {
  const bool was_engaged = engaged();
  input_estop_ = input_estop;
  Track(now_s, was_engaged);
  if (input_reset && !input_reset_ && !engaged()) {
    reset_until_s_ = now_s + kResetHold_s;
  }
  input_reset_ = input_reset;
  return Output(now_s);
}

OperatorStopOutput OperatorStop::Output(double now_s) const noexcept {
  OperatorStopOutput out;
  out.engaged = engaged();
  const bool held = input_reset_ || (reset_until_s_ && now_s < *reset_until_s_);
  out.reset_request = held && !out.engaged;
  return out;
}

std::expected<std::string, std::string> OperatorStop::Engage(double now_s) {
  const bool was_engaged = engaged();
  if (terminal_estop_) return std::string{"emergency stop already engaged from the terminal"};
  terminal_estop_ = true;
  Track(now_s, was_engaged);
  return std::string{"emergency stop engaged"};
}

std::expected<std::string, std::string> OperatorStop::Release(double now_s) {
  const bool was_engaged = engaged();
  if (!terminal_estop_ && !input_estop_) {
    return std::string{"emergency stop already released"};
  }
  terminal_estop_ = false;
  Track(now_s, was_engaged);
  if (input_estop_) {
    return std::unexpected{std::string{
        "the terminal's stop is released, but the operator's input still holds the emergency "
        "stop: clear it there (the wheel's clear button, or the scenario)"}};
  }
  return std::string{"emergency stop released; the vehicle stays stopped until a reset"};
}

std::expected<std::string, std::string> OperatorStop::Reset(double now_s) {
  if (engaged()) {
    return std::unexpected{"the master's emergency stop is engaged (" + Describe() +
                           "): release it before the reset"};
  }
  reset_until_s_ = now_s + kResetHold_s;
  return std::string{"reset requested for 0.5 s; the vehicle clears its stop at standstill with "
                     "every emergency stop released, then needs a fresh safe first command"};
}

std::string OperatorStop::Describe() const {
  if (input_estop_ && terminal_estop_) return "engaged (operator input and terminal)";
  if (input_estop_) return "engaged (operator input)";
  if (terminal_estop_) return "engaged (terminal)";
  return "released";
}

bool OperatorStop::EngagedWithin(double now_s, double window_s) const noexcept {
  return engaged() || (released_at_s_ && now_s - *released_at_s_ <= window_s);
}

}  // namespace teleop::master

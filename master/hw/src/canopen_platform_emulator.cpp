#include "teleop/master/hw/canopen_platform_emulator.hpp"

#include "teleop/core/demand.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace teleop::master::hw {

namespace {

constexpr std::uint16_t kTrippedErrorCode = 0x2310;  // continuous over current

std::int32_t ToCounts(double value_m, double resolution_m) {
  return static_cast<std::int32_t>(
      std::clamp(std::round(value_m / resolution_m), -2147483647.0, 2147483647.0));
}

}  // namespace

CanopenPlatformEmulator::CanopenPlatformEmulator(SimulatedPlatform& platform,
                                                 const CanopenPlatformEmulatorConfig& config,
                                                 const std::array<can::CanPort*, kLegCount>& ports)
    : platform_(&platform), config_(config), ports_(ports) {
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    TELEOP_DEMAND(ports[leg] != nullptr, "every emulated drive needs a CAN port");
    drives_.push_back(std::make_unique<canopen::Cia402DriveEmulator>(canopen::DriveEmulatorConfig{
        .node_id = config.node_ids[leg],
        .device_name = "teleop emulated leg drive " + std::to_string(leg + 1),
        .serial_number = static_cast<std::uint32_t>(leg + 1)}));
    sinks_.push_back(std::make_unique<canopen::CanPortSink>(*ports[leg]));
  }
}

void CanopenPlatformEmulator::PowerOn(std::chrono::nanoseconds now) {
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    drives_[leg]->PowerOn(now, *sinks_[leg]);
  }
}

void CanopenPlatformEmulator::Receive(std::chrono::nanoseconds now) {
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    can::CanFrame frame;
    while (ports_[leg]->Receive(frame, std::chrono::nanoseconds::zero()) == can::CanStatus::kOk) {
      drives_[leg]->OnFrame(frame, now, *sinks_[leg]);
    }
    drives_[leg]->Poll(now, *sinks_[leg]);
  }
}

void CanopenPlatformEmulator::Advance(double dt_s) {
  const bool all_enabled = std::all_of(drives_.begin(), drives_.end(), [](const auto& drive) {
    return drive->power_state() == canopen::PowerState::kOperationEnabled;
  });
  // Only on a change: switching resets the simulation's motion to the held brake.
  if (all_enabled != platform_enabled_) {
    platform_->Enable(all_enabled);
    platform_enabled_ = all_enabled;
  }
  LegDriveCommands commands{};
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    const canopen::Cia402DriveEmulator& drive = *drives_[leg];
    commands[leg].velocity_mps =
        (static_cast<double>(drive.target_velocity()) + static_cast<double>(drive.velocity_offset())) *
        config_.encoder_resolution_m;
    commands[leg].force_feedforward_n =
        static_cast<double>(drive.torque_offset()) / 1000.0 * config_.rated_thrust_n;
  }
  platform_->Write(commands);
  platform_->Advance(dt_s);
  platform_->Read(feedback_);
  for (std::size_t leg = 0; leg < kLegCount; ++leg) {
    canopen::Cia402DriveEmulator& drive = *drives_[leg];
    const LegDriveFeedback& feedback = feedback_[leg];
    drive.SetActual(ToCounts(feedback.encoder_travel_m, config_.encoder_resolution_m),
                    ToCounts(feedback.encoder_velocity_mps, config_.encoder_resolution_m));
    drive.SetDigitalInputs((feedback.at_min_switch ? 1U : 0U) | (feedback.at_max_switch ? 2U : 0U) |
                           forced_inputs_[leg]);
    const canopen::PowerState state = drive.power_state();
    if (feedback.fault && state != canopen::PowerState::kFault &&
        state != canopen::PowerState::kFaultReactionActive) {
      drive.InjectFault(kTrippedErrorCode, *sinks_[leg]);
    }
  }
}

}  // namespace teleop::master::hw

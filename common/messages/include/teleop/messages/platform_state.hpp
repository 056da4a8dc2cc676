#pragma once
/// @file
/// Platform state (master -> all). Poses are of the platform frame B in the base frame A.

#include <array>
#include <cstdint>

#include "teleop/core/leg_count.hpp"
#include "teleop/messages/sample_header.hpp"

namespace teleop::messages {

enum class PlatformMode : std::uint8_t { kInit, kParked, kHoming, kRunning, kParking, kFault };

/// Position of B's origin in A (m) and ZYX orientation R = Rz(yaw) Ry(pitch) Rx(roll) (rad).
struct PoseMessage {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;

  constexpr bool operator==(const PoseMessage&) const noexcept = default;
};

/// `header.key` is the platform id.
struct PlatformState {
  SampleHeader header;
  PlatformMode mode = PlatformMode::kInit;
  PoseMessage X_AB_commanded;
  PoseMessage X_AB_encoder;        ///< from the encoders' leg lengths
  PoseMessage X_AB_potentiometer;  ///< forward kinematics on the potentiometer lengths
  std::uint32_t fk_iterations = 0;
  double fk_residual_m = 0.0;
  std::array<double, kLegCount> leg_length_commanded_m{};
  std::array<double, kLegCount> leg_length_encoder_m{};
  std::array<double, kLegCount> potentiometer_length_m{};
  std::array<double, kLegCount> actuator_force_n{};
  std::uint32_t latched_faults = 0;  ///< bit set owned by the master's safety logic
  double loop_period_s = 0.0;
  double loop_cycle_time_max_s = 0.0;
  std::uint64_t loop_overruns = 0;

  constexpr bool operator==(const PlatformState&) const noexcept = default;
};

}  // namespace teleop::messages

#pragma once
/// @file
/// The simulated platform: six servo legs and six potentiometers that behave like the thesis'
/// hardware, behind the same LegDrives and Potentiometers interfaces as the real ones.
///
/// Model (documented approximations, chosen to be stable and cheap at 1 kHz):
/// - Rigid-body dynamics of the platform and its twelve limb bodies under gravity, by forward
///   dynamics through the inverse dynamics: the leg forces are affine in the platform's
///   acceleration, tau = M(q, V) A + h(q, V), so seven inverse-dynamics evaluations give M
///   and h, and A = M^-1 (tau - h). Semi-implicit Euler in sub-steps of at most 0.25 ms; the
///   rotation is integrated on the rotation matrix.
/// - The drives' velocity loops are modelled as tuned to their load: together they exert
///   F = M J^-1 (v_cmd - l_dot) / tau + F_ff (M the mass matrix above, J the leg Jacobian,
///   its rate term neglected), each clamped to the peak thrust, so that every mode of the
///   platform answers a velocity command with the time constant tau, and the force
///   feed-forward F_ff removes the velocity error that the load would otherwise cause. Leg
///   rate commands are limited to the drive's top speed. A drive that is off, tripped or
///   jammed holds its leg (brake): the platform's twist loses its component along that leg's
///   Jacobian row.
/// - The stroke ends at hard stops (the whole platform stops when a leg would pass one), with
///   a limit switch 1 mm before each end.
/// - The motor encoder counts whole counts of leg travel since power-up.
/// - Each potentiometer reads its true length through hysteresis (backlash of the configured
///   width), a dead band (the reading moves only when the input has moved by more than it),
///   Gaussian noise and a 12-bit ADC over its range; a reading at a rail of the ADC is invalid.
///   Each imperfection can be switched off for exact tests.
/// Faults can be injected (a stuck leg, an encoder that stops counting, a potentiometer that
/// drops out or jumps, a drive fault). Randomness comes from a seeded generator: runs repeat.

#include <cstdint>
#include <random>

#include "teleop/dynamics/inverse_dynamics.hpp"
#include "teleop/dynamics/platform_model.hpp"
#include "teleop/master/hw/leg_drives.hpp"
#include "teleop/master/hw/potentiometers.hpp"

namespace teleop::master::hw {

struct SimulatedPotentiometerConfig {
  kinematics::Hexapod hexapod;  ///< the measurement hexapod; its [min, max] is the ADC range
  int adc_bits = 12;
  double noise_sigma_m = 0.0;
  double hysteresis_m = 0.0;
  double dead_band_m = 0.0;
  bool noise_enabled = true;
  bool hysteresis_enabled = true;
  bool dead_band_enabled = true;
  bool quantisation_enabled = true;
};

struct SimulatedPlatformConfig {
  dynamics::PlatformModel model;  ///< actuated legs, masses, gravity
  SimulatedPotentiometerConfig potentiometers;
  double peak_thrust_n = 0.0;
  double top_leg_speed_mps = 0.0;
  double velocity_loop_time_constant_s = 0.005;
  double encoder_resolution_m = 1e-6;
  double limit_switch_zone_m = 0.001;
  /// The pose at power-up (m, rad); must be reachable.
  kinematics::PoseVector initial_pose = kinematics::PoseVector::Zero();
  std::uint64_t seed = 1;
};

/// Faults the simulation can be told to have.
enum class SimulatedFault : std::uint8_t {
  kStuckLeg,             ///< the leg stops moving (a jammed screw)
  kEncoderStopped,       ///< the encoder count freezes (a slipping coupling, a broken wire)
  kPotentiometerDropout, ///< the channel reads at the ADC rail (an open wire)
  kPotentiometerJump,    ///< the channel reads `value` metres off from then on
  kDriveFault,           ///< the drive trips and switches off
};

class SimulatedPlatform final : public LegDrives, public Potentiometers {
 public:
  /// Throws SetupError when the initial pose is not reachable.
  explicit SimulatedPlatform(const SimulatedPlatformConfig& config);

  void Enable(bool on) noexcept override;
  void Read(LegDriveFeedbacks& out) noexcept override;
  void Write(const LegDriveCommands& commands) noexcept override;
  void Read(PotentiometerReading& out) noexcept override;

  /// Advances the physics by `dt_s` (s) with the last commands. Real-time safe.
  void Advance(double dt_s) noexcept;

  /// Injects a fault on leg or channel `leg` (0..5); `value` is the jump in metres.
  void InjectFault(SimulatedFault fault, int leg, double value = 0.0) noexcept;
  void ClearFaults() noexcept;

  /// The truth, for tests and logs.
  [[nodiscard]] const kinematics::PoseVector& true_pose() const noexcept { return pose_; }
  [[nodiscard]] const kinematics::LegLengths& true_leg_lengths_m() const noexcept {
    return lengths_m_;
  }
  [[nodiscard]] kinematics::LegLengths TruePotentiometerLengths() const noexcept;
  [[nodiscard]] const kinematics::Vector6d& drive_forces_n() const noexcept { return forces_n_; }

 private:
  struct LegFaults {
    bool stuck = false;
    bool encoder_stopped = false;
    bool pot_dropout = false;
    double pot_jump_m = 0.0;
  };

  void Substep(double dt_s) noexcept;
  double ReadPotentiometerChannel(int channel, double true_length_m) noexcept;

  SimulatedPlatformConfig config_;
  kinematics::PoseVector pose_;
  kinematics::Vector6d twist_ = kinematics::Vector6d::Zero();  // [v_ABo_A; w_AB_A]
  kinematics::LegLengths lengths_m_;
  kinematics::Vector6d rates_mps_ = kinematics::Vector6d::Zero();
  kinematics::Vector6d forces_n_ = kinematics::Vector6d::Zero();
  kinematics::LegLengths power_up_lengths_m_;
  kinematics::Vector6d frozen_travel_m_ = kinematics::Vector6d::Zero();
  kinematics::Vector6d last_travel_m_ = kinematics::Vector6d::Zero();
  double last_read_dt_s_ = 0.0;  // time advanced since the last encoder read
  LegDriveCommands commands_{};
  bool enabled_ = false;
  std::array<bool, kLegCount> tripped_{};
  std::array<LegFaults, kLegCount> faults_{};
  // Potentiometer channel state: the backlash output and the last value past the dead band.
  kinematics::Vector6d pot_backlash_m_ = kinematics::Vector6d::Zero();
  kinematics::Vector6d pot_reported_m_ = kinematics::Vector6d::Zero();
  std::mt19937_64 random_;
  std::normal_distribution<double> unit_noise_{0.0, 1.0};
  dynamics::InverseDynamicsWorkspace dynamics_workspace_;
  dynamics::InverseDynamicsResult dynamics_result_;
};

}  // namespace teleop::master::hw

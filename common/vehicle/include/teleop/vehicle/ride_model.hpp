#pragma once
/// @file
/// The thesis' half-car bump (section 4.5): a vehicle ride model driven by a road profile,
/// giving body heave, pitch and roll and the specific force and angular rate an IMU on the
/// body would read. Two users: the simulated vehicle's IMU (motion_sensors.hpp, over the
/// scenario's road bumps, road.hpp) and the ride-model cue source of common/cueing
/// (cueing/ride_cue.hpp).
///
/// The model is a four-corner ride model (7 degrees of freedom: body heave z, pitch theta,
/// roll phi; one unsprung mass per corner), linear springs and dampers between body and
/// wheels, linear tyre springs between wheels and road. The thesis' pitch-plane half car is
/// its left-right symmetric case: with the same road under both wheels of an axle the roll
/// stays exactly zero and heave and pitch are those of a half car whose axle values are the
/// sums of the two corners' (a test checks this against an independently written half car).
/// A bump under one side only gives roll as well; that is the "full-car approximation" chosen
/// for the one-sided bump, rather than a separate roll-plane model.
///
/// Frames and signs: frame V of the body (x forward, y left, z up), all motion about static
/// equilibrium; heave z positive up; pitch theta about y, positive nose DOWN (a body point at
/// x rises by -x theta); roll phi about x, positive left side UP (a point at y rises by
/// y phi). Small angles. The tyre may leave the road (`tyre_lift_off`): it pushes with its
/// static load plus k_t (road - wheel) but never pulls.
///
/// Defaults (Table 5 where it gives a value, assumptions otherwise, each stated):
/// - mass 350 kg in all (Table 5 with batteries): sprung 300 kg, unsprung 12.5 kg per corner;
/// - wheelbase 1.605 m with the centre of mass midway (a = b = 0.8025 m, assumed); tracks
///   0.925 m front, 0.985 m rear (Table 5);
/// - pitch inertia 150 kg m^2 and roll inertia 50 kg m^2 (a uniform 300 kg box 2.30 m long,
///   1.195 m wide and about 0.8 m high: m (l^2 + h^2) / 12 and m (w^2 + h^2) / 12, rounded);
/// - per corner: suspension spring 6500 N/m and damper 425 N s/m (body heave about 1.5 Hz,
///   damping ratio about 0.3: a stiff little leaf-sprung car), tyre 80 kN/m (a small 8-inch
///   tyre; wheel hop about 13 Hz).
/// Every function here is pure and real-time safe except the config check.

#include <array>
#include <string>

#include <Eigen/Core>


namespace teleop::vehicle {

inline constexpr std::size_t kCornerCount = 4;  ///< front-left, front-right, rear-left, rear-right

struct RideCorner {
  double x_m = 0.0;                ///< position in V from the body's centre of mass
  double y_m = 0.0;
  double spring_npm = 6500.0;
  double damper_nspm = 425.0;
  double unsprung_mass_kg = 12.5;
  double tyre_npm = 80000.0;
};

struct RideModelConfig {
  double sprung_mass_kg = 300.0;
  double pitch_inertia_kgm2 = 150.0;
  double roll_inertia_kgm2 = 50.0;
  std::array<RideCorner, kCornerCount> corners{
      RideCorner{0.8025, 0.4625}, RideCorner{0.8025, -0.4625}, RideCorner{-0.8025, 0.4925},
      RideCorner{-0.8025, -0.4925}};
  bool tyre_lift_off = true;
};

/// An empty string when valid, else one sentence naming the first bad value: masses,
/// inertias, springs and tyres finite and > 0, dampers finite and >= 0, positions finite,
/// the front corners ahead of the centre of mass and the rear ones behind it (the static
/// loads are shared by the lever rule between axles and equally between an axle's sides).
/// Not real-time safe.
[[nodiscard]] std::string RideModelConfigError(const RideModelConfig& config);

/// Generalised coordinates: [z_m, pitch_rad, roll_rad, wheel_z_m x 4] and their rates.
using RideVector = Eigen::Matrix<double, 7, 1>;
using CornerVector = Eigen::Matrix<double, 4, 1>;  ///< one value per corner, FL FR RL RR

struct RideState {
  RideVector position = RideVector::Zero();
  RideVector velocity = RideVector::Zero();
};

/// Accelerations of the coordinates with road heights `road_m` under the corners. Real-time
/// safe.
[[nodiscard]] RideVector RideAcceleration(const RideModelConfig& config, const RideState& state,
                                          const CornerVector& road_m) noexcept;

/// One step of `period_s` (classical Runge-Kutta 4), the road heights going linearly from
/// `road_start_m` to `road_end_m` over the step. Real-time safe.
void RideStep(const RideModelConfig& config, RideState& state, const CornerVector& road_start_m,
              const CornerVector& road_end_m, double period_s) noexcept;

/// The body motion an occupant (at the centre of mass) feels, at the current state.
struct RideMotion {
  double heave_m = 0.0;
  double heave_velocity_mps = 0.0;
  double heave_acceleration_mps2 = 0.0;
  double pitch_rad = 0.0;  ///< positive nose down
  double pitch_rate_radps = 0.0;
  double roll_rad = 0.0;   ///< positive left side up
  double roll_rate_radps = 0.0;
  CornerVector tyre_force_n = CornerVector::Zero();  ///< total, >= 0 with lift-off
};

[[nodiscard]] RideMotion RideMotionAt(const RideModelConfig& config, const RideState& state,
                                      const CornerVector& road_m) noexcept;

/// The specific force an IMU at the centre of mass reads from that motion at constant forward
/// speed, in V: (0, 0, g + z'') turned into the pitched and rolled body,
/// f_V = (g + z'') (-sin theta, cos theta sin phi, cos theta cos phi). Real-time safe.
[[nodiscard]] Eigen::Vector3d RideSpecificForce_V(const RideMotion& motion) noexcept;

/// The angular rate of the body in V from that motion: (phi', theta', 0) (V's pitch axis y
/// points left, so a positive rate about it is the nose going down). Real-time safe.
[[nodiscard]] Eigen::Vector3d RideAngularRate_V(const RideMotion& motion) noexcept;

/// A (1 - cos) bump across the road: height h(s) = H/2 (1 - cos(2 pi (s - s0) / l)) for
/// s0 <= s <= s0 + l, zero elsewhere; s is distance along the road (m). Default: the thesis'
/// bump, 1 m long and 5 cm high.
struct BumpProfile {
  double start_m = 1.0;
  double length_m = 1.0;
  double height_m = 0.05;
};

[[nodiscard]] double BumpHeight(const BumpProfile& bump, double distance_m) noexcept;

enum class BumpSide { kBoth, kLeft, kRight };

/// Road heights under the four corners when the centre of mass has travelled `distance_m`:
/// corner i is at distance_m + x_i, so the rear wheels meet the bump one wheelbase after the
/// front ones. A one-sided bump lies under the corners with y > 0 (left) or y < 0 (right).
[[nodiscard]] CornerVector CornerRoadHeights(const RideModelConfig& config,
                                             const BumpProfile& bump, BumpSide side,
                                             double distance_m) noexcept;

}  // namespace teleop::vehicle

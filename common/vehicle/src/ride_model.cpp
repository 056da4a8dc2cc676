#include "teleop/vehicle/ride_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "teleop/core/units.hpp"

namespace teleop::vehicle {
namespace {

constexpr Eigen::Index kBodyCount = 3;  // heave, pitch, roll

bool IsFinitePositive(double value) noexcept { return std::isfinite(value) && value > 0.0; }

// Static tyre loads (N): the sprung weight shared between the axles by the lever rule and
// equally between an axle's two corners, plus each corner's unsprung weight.
CornerVector StaticTyreLoads(const RideModelConfig& config) noexcept {
  const auto& c = config.corners;
  const double front_x = 0.5 * (c[0].x_m + c[1].x_m);
  const double rear_x = -0.5 * (c[2].x_m + c[3].x_m);
  const double weight = config.sprung_mass_kg * kStandardGravity_mps2;
  const double front_corner = 0.5 * weight * rear_x / (front_x + rear_x);
  const double rear_corner = 0.5 * weight * front_x / (front_x + rear_x);
  CornerVector loads;
  for (std::size_t i = 0; i < kCornerCount; ++i) {
    loads[static_cast<Eigen::Index>(i)] =
        (i < 2 ? front_corner : rear_corner) + c[i].unsprung_mass_kg * kStandardGravity_mps2;
  }
  return loads;
}

// Suspension forces on the body (up positive) and total tyre forces on the wheels.
void CornerForces(const RideModelConfig& config, const RideState& state,
                  const CornerVector& road_m, CornerVector& suspension_n,
                  CornerVector& tyre_total_n, CornerVector& tyre_dynamic_n) noexcept {
  const CornerVector static_load = StaticTyreLoads(config);
  const RideVector& q = state.position;
  const RideVector& qd = state.velocity;
  for (Eigen::Index i = 0; i < 4; ++i) {
    const RideCorner& c = config.corners[static_cast<std::size_t>(i)];
    const double body_z = q[0] - c.x_m * q[1] + c.y_m * q[2];
    const double body_zd = qd[0] - c.x_m * qd[1] + c.y_m * qd[2];
    const double wheel_z = q[kBodyCount + i];
    const double wheel_zd = qd[kBodyCount + i];
    suspension_n[i] = c.spring_npm * (wheel_z - body_z) + c.damper_nspm * (wheel_zd - body_zd);
    double tyre = static_load[i] + c.tyre_npm * (road_m[i] - wheel_z);
    if (config.tyre_lift_off) tyre = std::max(tyre, 0.0);
    tyre_total_n[i] = tyre;
    tyre_dynamic_n[i] = tyre - static_load[i];
  }
}

}  // namespace

std::string RideModelConfigError(const RideModelConfig& config) {
  if (!IsFinitePositive(config.sprung_mass_kg)) return "sprung_mass_kg must be finite and > 0";
  if (!IsFinitePositive(config.pitch_inertia_kgm2)) {
    return "pitch_inertia_kgm2 must be finite and > 0";
  }
  if (!IsFinitePositive(config.roll_inertia_kgm2)) {
    return "roll_inertia_kgm2 must be finite and > 0";
  }
  const char* const names[kCornerCount] = {"front-left", "front-right", "rear-left",
                                           "rear-right"};
  for (std::size_t i = 0; i < kCornerCount; ++i) {
    const RideCorner& c = config.corners[i];
    const std::string name = std::string("corner ") + names[i] + ": ";
    if (!std::isfinite(c.x_m) || !std::isfinite(c.y_m)) return name + "position must be finite";
    if (i < 2 ? !(c.x_m > 0.0) : !(c.x_m < 0.0)) {
      return name + "front corners must have x_m > 0 and rear corners x_m < 0";
    }
    if (!IsFinitePositive(c.spring_npm)) return name + "spring_npm must be finite and > 0";
    if (!std::isfinite(c.damper_nspm) || c.damper_nspm < 0.0) {
      return name + "damper_nspm must be finite and >= 0";
    }
    if (!IsFinitePositive(c.unsprung_mass_kg)) {
      return name + "unsprung_mass_kg must be finite and > 0";
    }
    if (!IsFinitePositive(c.tyre_npm)) return name + "tyre_npm must be finite and > 0";
  }
  return {};
}

RideVector RideAcceleration(const RideModelConfig& config, const RideState& state,
                            const CornerVector& road_m) noexcept {
  CornerVector suspension;
  CornerVector tyre_total;
  CornerVector tyre_dynamic;
  CornerForces(config, state, road_m, suspension, tyre_total, tyre_dynamic);
  RideVector acceleration = RideVector::Zero();
  for (Eigen::Index i = 0; i < 4; ++i) {
    const RideCorner& c = config.corners[static_cast<std::size_t>(i)];
    acceleration[0] += suspension[i];
    acceleration[1] += -c.x_m * suspension[i];  // an upward push ahead of the centre: nose up
    acceleration[2] += c.y_m * suspension[i];   // an upward push on the left: left side up
    acceleration[kBodyCount + i] = (tyre_dynamic[i] - suspension[i]) / c.unsprung_mass_kg;
  }
  acceleration[0] /= config.sprung_mass_kg;
  acceleration[1] /= config.pitch_inertia_kgm2;
  acceleration[2] /= config.roll_inertia_kgm2;
  return acceleration;
}

void RideStep(const RideModelConfig& config, RideState& state, const CornerVector& road_start_m,
              const CornerVector& road_end_m, double period_s) noexcept {
  const CornerVector road_mid = 0.5 * (road_start_m + road_end_m);
  const double h = period_s;
  const RideState s0 = state;
  const RideVector k1v = s0.velocity;
  const RideVector k1a = RideAcceleration(config, s0, road_start_m);
  RideState s1{s0.position + 0.5 * h * k1v, s0.velocity + 0.5 * h * k1a};
  const RideVector k2v = s1.velocity;
  const RideVector k2a = RideAcceleration(config, s1, road_mid);
  RideState s2{s0.position + 0.5 * h * k2v, s0.velocity + 0.5 * h * k2a};
  const RideVector k3v = s2.velocity;
  const RideVector k3a = RideAcceleration(config, s2, road_mid);
  RideState s3{s0.position + h * k3v, s0.velocity + h * k3a};
  const RideVector k4v = s3.velocity;
  const RideVector k4a = RideAcceleration(config, s3, road_end_m);
  state.position = s0.position + (h / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  state.velocity = s0.velocity + (h / 6.0) * (k1a + 2.0 * k2a + 2.0 * k3a + k4a);
}

RideMotion RideMotionAt(const RideModelConfig& config, const RideState& state,
                        const CornerVector& road_m) noexcept {
  CornerVector suspension;
  CornerVector tyre_total;
  CornerVector tyre_dynamic;
  CornerForces(config, state, road_m, suspension, tyre_total, tyre_dynamic);
  const RideVector acceleration = RideAcceleration(config, state, road_m);
  RideMotion motion;
  motion.heave_m = state.position[0];
  motion.heave_velocity_mps = state.velocity[0];
  motion.heave_acceleration_mps2 = acceleration[0];
  motion.pitch_rad = state.position[1];
  motion.pitch_rate_radps = state.velocity[1];
  motion.roll_rad = state.position[2];
  motion.roll_rate_radps = state.velocity[2];
  motion.tyre_force_n = tyre_total;
  return motion;
}

Eigen::Vector3d RideSpecificForce_V(const RideMotion& motion) noexcept {
  const double f = kStandardGravity_mps2 + motion.heave_acceleration_mps2;
  const double st = std::sin(motion.pitch_rad);
  const double ct = std::cos(motion.pitch_rad);
  return f * Eigen::Vector3d(-st, ct * std::sin(motion.roll_rad), ct * std::cos(motion.roll_rad));
}

Eigen::Vector3d RideAngularRate_V(const RideMotion& motion) noexcept {
  return {motion.roll_rate_radps, motion.pitch_rate_radps, 0.0};
}

double BumpHeight(const BumpProfile& bump, double distance_m) noexcept {
  const double s = distance_m - bump.start_m;
  if (!(s >= 0.0 && s <= bump.length_m)) return 0.0;
  return 0.5 * bump.height_m * (1.0 - std::cos(2.0 * std::numbers::pi * s / bump.length_m));
}

CornerVector CornerRoadHeights(const RideModelConfig& config, const BumpProfile& bump,
                               BumpSide side, double distance_m) noexcept {
  CornerVector heights;
  for (std::size_t i = 0; i < kCornerCount; ++i) {
    const RideCorner& c = config.corners[i];
    const bool under = side == BumpSide::kBoth || (side == BumpSide::kLeft && c.y_m > 0.0) ||
                       (side == BumpSide::kRight && c.y_m < 0.0);
    heights[static_cast<Eigen::Index>(i)] = under ? BumpHeight(bump, distance_m + c.x_m) : 0.0;
  }
  return heights;
}

}  // namespace teleop::vehicle

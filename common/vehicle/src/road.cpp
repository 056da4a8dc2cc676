#include "teleop/vehicle/road.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace teleop::vehicle {
namespace {

double BumpHeightAt(const RoadBump& bump, const Eigen::Vector2d& p_W_m) noexcept {
  const Eigen::Vector2d ab = bump.p_WoB_W_m - bump.p_WoA_W_m;
  const double span_m = ab.norm();
  if (!(span_m > 0.0) || !(bump.length_m > 0.0)) return 0.0;
  const Eigen::Vector2d along = ab / span_m;
  const Eigen::Vector2d across{along.y(), -along.x()};  // the direction of travel
  const Eigen::Vector2d ap = p_W_m - bump.p_WoA_W_m;
  const double s = ap.dot(along);
  const double lo = bump.side == BumpSide::kLeft ? 0.5 * span_m : 0.0;
  const double hi = bump.side == BumpSide::kRight ? 0.5 * span_m : span_m;
  const double d = ap.dot(across);
  if (!(s >= lo && s <= hi && std::abs(d) <= 0.5 * bump.length_m)) return 0.0;
  return 0.5 * bump.height_m * (1.0 + std::cos(2.0 * std::numbers::pi * d / bump.length_m));
}

}  // namespace

double RoadHeight(const std::vector<RoadBump>& bumps, const Eigen::Vector2d& p_W_m) noexcept {
  double height_m = 0.0;
  for (const RoadBump& bump : bumps) height_m = std::max(height_m, BumpHeightAt(bump, p_W_m));
  return height_m;
}

CornerVector CornerRoadHeights(const RideModelConfig& config, const std::vector<RoadBump>& bumps,
                               const VehicleState& state) noexcept {
  CornerVector heights = CornerVector::Zero();
  if (bumps.empty()) return heights;
  const double x_rear_m = 0.5 * (config.corners[2].x_m + config.corners[3].x_m);
  const double c = std::cos(state.yaw_WV_rad);
  const double s = std::sin(state.yaw_WV_rad);
  for (std::size_t i = 0; i < kCornerCount; ++i) {
    const double x_V = config.corners[i].x_m - x_rear_m;
    const double y_V = config.corners[i].y_m;
    const Eigen::Vector2d p_W{state.x_W_m + c * x_V - s * y_V, state.y_W_m + s * x_V + c * y_V};
    heights[static_cast<Eigen::Index>(i)] = RoadHeight(bumps, p_W);
  }
  return heights;
}

void StepRide(const RideModelConfig& config, const std::vector<RoadBump>& bumps,
              const VehicleState& state, double dt_s, RideOnRoad& ride) noexcept {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) return;
  const CornerVector road_end_m = CornerRoadHeights(config, bumps, state);
  // On flat road at rest there is nothing to integrate (and nothing to round off).
  if (bumps.empty() && ride.road_m.isZero(0.0) && ride.body.position.isZero(0.0) &&
      ride.body.velocity.isZero(0.0)) {
    return;
  }
  RideStep(config, ride.body, ride.road_m, road_end_m, dt_s);
  ride.road_m = road_end_m;
}

RideMotion RideMotionNow(const RideModelConfig& config, const RideOnRoad& ride) noexcept {
  return RideMotionAt(config, ride.body, ride.road_m);
}

}  // namespace teleop::vehicle

#pragma once
/// @file
/// Bumps on the road of a scenario's world, and the ride model (ride_model.hpp) driven over
/// them by the vehicle's planar motion: what the simulated IMU adds to the flat-ground motion
/// when the vehicle crosses a bump (heave and pitch, and roll for a one-sided bump).
///
/// Frames: W and V as in vehicle_model.hpp. The ride model's corners are given from the body's
/// centre of mass; the rear corners are taken to lie on V's rear axle, so a corner's position
/// in V is (x_i - x_rear, y_i) with x_rear the mean of the rear corners' x (the defaults put
/// the centre of mass half a wheelbase ahead of the rear axle). The road under a corner is
/// read at the corner's wheel contact point. Real-time safe except where noted.

#include <vector>

#include <Eigen/Core>

#include "teleop/vehicle/ride_model.hpp"
#include "teleop/vehicle/vehicle_model.hpp"

namespace teleop::vehicle {

/// A bump across the road: a (1 - cos) ridge whose crest runs along the segment from
/// `p_WoA_W_m` to `p_WoB_W_m`, `length_m` long across the crest (the direction of travel) and
/// `height_m` high; a point at distance d from the crest line, beside the segment, is at
/// height H/2 (1 + cos(2 pi d / length)) for |d| <= length / 2, zero elsewhere. A vehicle
/// crossing it at speed v feels the thesis' BumpProfile of the same length and height.
/// The segment is written from the right edge of the lane to its left edge as a driver
/// crossing it sees them; `side` kLeft covers only the half from its midpoint to B, kRight
/// only the half from A to the midpoint (a bump under one side of the vehicle).
struct RoadBump {
  Eigen::Vector2d p_WoA_W_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d p_WoB_W_m = Eigen::Vector2d::UnitY();
  double length_m = 1.0;
  double height_m = 0.05;
  BumpSide side = BumpSide::kBoth;
};

/// The road's height at a point of W: the highest of the bumps there, 0 on flat road.
[[nodiscard]] double RoadHeight(const std::vector<RoadBump>& bumps,
                                const Eigen::Vector2d& p_W_m) noexcept;

/// The road heights under the ride model's four corners (FL FR RL RR) at `state`'s pose.
[[nodiscard]] CornerVector CornerRoadHeights(const RideModelConfig& config,
                                             const std::vector<RoadBump>& bumps,
                                             const VehicleState& state) noexcept;

/// The ride model's state as the vehicle drives, and the road under its corners at the end
/// of the last step. Starts at rest on flat road.
struct RideOnRoad {
  RideState body;
  CornerVector road_m = CornerVector::Zero();
};

/// One ride-model step of `dt_s` ending at `state` (the vehicle's planar state after its own
/// step of `dt_s`): the road under the corners goes from `ride.road_m` to the heights at
/// `state`'s pose. With no bumps anywhere the ride stays exactly at rest. `dt_s` not finite or
/// <= 0: no change.
void StepRide(const RideModelConfig& config, const std::vector<RoadBump>& bumps,
              const VehicleState& state, double dt_s, RideOnRoad& ride) noexcept;

/// The body motion of the ride now (for the IMU: MeasureImu).
[[nodiscard]] RideMotion RideMotionNow(const RideModelConfig& config,
                                       const RideOnRoad& ride) noexcept;

}  // namespace teleop::vehicle

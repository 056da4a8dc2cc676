#pragma once
/// @file
/// The world of obstacles and the simulated range sensors (a forward laser range finder and
/// four ultrasonic sensors) that ray-cast against it.
///
/// Frames as in vehicle_model.hpp: W the world, V the vehicle (rear-axle centre, x forward,
/// y left). All geometry is planar: obstacles are infinitely tall prisms, rays are horizontal.
/// A reading with `valid` false means no echo (nothing within range); its range is 0, as on
/// the CAN bus. The sensing functions are real-time safe (no allocation, no exceptions).

#include <array>
#include <vector>

#include <Eigen/Core>

#include "teleop/core/vehicle_signals.hpp"
#include "teleop/vehicle/motion_sensors.hpp"
#include "teleop/vehicle/noise_source.hpp"
#include "teleop/vehicle/road.hpp"
#include "teleop/vehicle/vehicle_model.hpp"

namespace teleop::vehicle {

/// A round obstacle (a pole, a person seen from above).
struct CircleObstacle {
  Eigen::Vector2d p_WoC_W_m = Eigen::Vector2d::Zero();  ///< centre in W
  double radius_m = 0.0;                                ///< > 0
};

/// A rectangle (a wall, a parked car), possibly rotated: yaw 0 is axis-aligned.
struct BoxObstacle {
  Eigen::Vector2d p_WoB_W_m = Eigen::Vector2d::Zero();  ///< centre in W
  Eigen::Vector2d half_extents_B_m = Eigen::Vector2d::Zero();  ///< along the box's x and y, > 0
  double yaw_WB_rad = 0.0;
};

/// A thin wall between two points.
struct SegmentObstacle {
  Eigen::Vector2d p_WoA_W_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d p_WoB_W_m = Eigen::Vector2d::Zero();
};

/// Every obstacle of a scenario, and the bumps on its road. Built once at load; the sensing
/// functions only read it. The range sensors do not see the bumps (a few centimetres high,
/// below their beams); the IMU feels them through the ride model (road.hpp).
struct World {
  std::vector<CircleObstacle> circles;
  std::vector<BoxObstacle> boxes;
  std::vector<SegmentObstacle> segments;
  std::vector<RoadBump> bumps;
};

/// Distance along the ray from `p_WoR_W_m` in the unit direction `direction_W` to the first
/// obstacle surface within `max_range_m`, or +infinity when nothing is hit. A ray that starts
/// inside an obstacle hits at 0.
[[nodiscard]] double CastRay(const World& world, const Eigen::Vector2d& p_WoR_W_m,
                             const Eigen::Vector2d& direction_W, double max_range_m) noexcept;

/// Whether the vehicle's footprint (the rectangle of VehicleBody, at `state`'s pose) touches or
/// overlaps an obstacle: what a scenario runner checks for a crash. Real-time safe.
[[nodiscard]] bool FootprintCollides(const VehicleBody& body, const World& world,
                                     const VehicleState& state) noexcept;

/// Where a sensor sits on the vehicle and where it points.
struct SensorMount {
  Eigen::Vector2d p_VoS_V_m = Eigen::Vector2d::Zero();  ///< position in V
  double yaw_VS_rad = 0.0;  ///< boresight from x_V, counter-clockwise
};

/// The forward laser range finder: one ray along its boresight.
struct LaserModel {
  SensorMount mount{Eigen::Vector2d{1.95, 0.0}, 0.0};  ///< front bumper centre, forward
  /// A target closer than this reads min_range_m (the sensor cannot tell how close).
  double min_range_m = 0.05;
  double max_range_m = 30.0;  ///< nothing within: no echo
  double noise_sigma_m = 0.01;
};

/// The ultrasonic sensors (shared properties): a cone approximated by `cone_rays` rays
/// evenly spread over +-cone_half_angle_rad about the boresight; the nearest hit wins.
struct UltrasonicModel {
  /// A target inside the blind zone reads min_range_m (as the CAN protocol specifies).
  double min_range_m = 0.2;
  double max_range_m = 5.0;  ///< nothing within: no echo
  double cone_half_angle_rad = 0.2617993877991494;  ///< 15 deg
  int cone_rays = 5;  ///< >= 1; 1 is the boresight alone
  double noise_sigma_m = 0.01;
};

/// The vehicle's range sensors.
struct RangeSensorsModel {
  LaserModel laser;
  UltrasonicModel ultrasonic;
  /// Mounts in Ultrasonic order: the bumpers' corners, angled 10 deg outward.
  std::array<SensorMount, kUltrasonicCount> ultrasonic_mounts{{
      {Eigen::Vector2d{1.95, 0.45}, 0.17453292519943295},
      {Eigen::Vector2d{1.95, -0.45}, -0.17453292519943295},
      {Eigen::Vector2d{-0.35, 0.45}, 2.9670597283903604},
      {Eigen::Vector2d{-0.35, -0.45}, -2.9670597283903604},
  }};
};

/// Faults injected into the sensors (indexes as Ultrasonic).
struct SensorFaults {
  SensorFault laser = SensorFault::kNone;
  std::array<SensorFault, kUltrasonicCount> ultrasonic{};
  SensorFault imu = SensorFault::kNone;
  SensorFault wheel_speeds = SensorFault::kNone;
};

/// The laser's reading from `state` in `world`: the ray's hit distance plus noise, clamped to
/// [min, max] range; no echo beyond max range. Garbage: uniform in [min, max], valid.
[[nodiscard]] RangeReading MeasureLaser(const LaserModel& laser, const World& world,
                                        const VehicleState& state, SensorFault fault,
                                        NoiseSource& noise) noexcept;

/// One ultrasonic sensor's reading: the nearest hit of its cone's rays, as MeasureLaser.
[[nodiscard]] RangeReading MeasureUltrasonic(const UltrasonicModel& ultrasonic,
                                             const SensorMount& mount, const World& world,
                                             const VehicleState& state, SensorFault fault,
                                             NoiseSource& noise) noexcept;

/// Every range sensor, in one call (one noise stream for all of them).
[[nodiscard]] RangeReadings MeasureRanges(const RangeSensorsModel& sensors, const World& world,
                                          const VehicleState& state, const SensorFaults& faults,
                                          NoiseSource& noise) noexcept;

}  // namespace teleop::vehicle

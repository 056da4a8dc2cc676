#include "teleop/vehicle/range_sensors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace teleop::vehicle {
namespace {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) noexcept {
  return a.x() * b.y() - a.y() * b.x();
}

double RayCircle(const CircleObstacle& circle, const Eigen::Vector2d& origin,
                 const Eigen::Vector2d& direction) noexcept {
  // |o + t d - c|^2 = r^2 with |d| = 1: t^2 + 2 b t + c0 = 0.
  const Eigen::Vector2d offset = origin - circle.p_WoC_W_m;
  const double c0 = offset.squaredNorm() - circle.radius_m * circle.radius_m;
  if (c0 <= 0.0) {
    return 0.0;
  }
  const double b = offset.dot(direction);
  const double discriminant = b * b - c0;
  if (b >= 0.0 || discriminant < 0.0) {
    return kNoHit;  // pointing away, or passing by
  }
  return -b - std::sqrt(discriminant);
}

double RayBox(const BoxObstacle& box, const Eigen::Vector2d& origin,
              const Eigen::Vector2d& direction) noexcept {
  // Into the box's frame, then the slab method.
  const double c = std::cos(box.yaw_WB_rad);
  const double s = std::sin(box.yaw_WB_rad);
  const Eigen::Vector2d offset = origin - box.p_WoB_W_m;
  const Eigen::Vector2d o{c * offset.x() + s * offset.y(), -s * offset.x() + c * offset.y()};
  const Eigen::Vector2d d{c * direction.x() + s * direction.y(),
                          -s * direction.x() + c * direction.y()};
  double t_enter = -kNoHit;
  double t_exit = kNoHit;
  for (int axis = 0; axis < 2; ++axis) {
    const double h = box.half_extents_B_m[axis];
    if (d[axis] == 0.0) {
      if (std::abs(o[axis]) > h) {
        return kNoHit;
      }
      continue;
    }
    double t1 = (-h - o[axis]) / d[axis];
    double t2 = (h - o[axis]) / d[axis];
    if (t1 > t2) {
      std::swap(t1, t2);
    }
    t_enter = std::max(t_enter, t1);
    t_exit = std::min(t_exit, t2);
  }
  if (t_enter > t_exit || t_exit < 0.0) {
    return kNoHit;
  }
  return std::max(t_enter, 0.0);
}

double RaySegment(const SegmentObstacle& segment, const Eigen::Vector2d& origin,
                  const Eigen::Vector2d& direction) noexcept {
  // o + t d = a + u (b - a), t >= 0, u in [0, 1].
  const Eigen::Vector2d edge = segment.p_WoB_W_m - segment.p_WoA_W_m;
  const Eigen::Vector2d to_a = segment.p_WoA_W_m - origin;
  const double denominator = Cross(direction, edge);
  if (denominator == 0.0) {
    // Parallel. A collinear ray meets the nearer end point that lies ahead of it.
    if (Cross(to_a, direction) != 0.0) {
      return kNoHit;
    }
    const double ta = to_a.dot(direction);
    const double tb = (segment.p_WoB_W_m - origin).dot(direction);
    if (ta < 0.0 && tb < 0.0) {
      return kNoHit;
    }
    if (ta <= 0.0 || tb <= 0.0) {
      return 0.0;  // the origin lies on the segment
    }
    return std::min(ta, tb);
  }
  const double t = Cross(to_a, edge) / denominator;
  const double u = Cross(to_a, direction) / denominator;
  if (t < 0.0 || u < 0.0 || u > 1.0) {
    return kNoHit;
  }
  return t;
}

// The sensor's origin and boresight angle in W.
struct SensorPose {
  Eigen::Vector2d p_WoS_W_m;
  double yaw_WS_rad;
};

SensorPose PoseInWorld(const SensorMount& mount, const VehicleState& state) noexcept {
  const double c = std::cos(state.yaw_WV_rad);
  const double s = std::sin(state.yaw_WV_rad);
  const Eigen::Vector2d& p = mount.p_VoS_V_m;
  return {Eigen::Vector2d{state.x_W_m + c * p.x() - s * p.y(),
                          state.y_W_m + s * p.x() + c * p.y()},
          state.yaw_WV_rad + mount.yaw_VS_rad};
}

Eigen::Vector2d Direction(double yaw_rad) noexcept {
  return {std::cos(yaw_rad), std::sin(yaw_rad)};
}

// From a true distance (or kNoHit) to a reading.
RangeReading ToReading(double distance_m, double min_range_m, double max_range_m,
                       double noise_sigma_m, SensorFault fault, NoiseSource& noise) noexcept {
  if (fault == SensorFault::kGarbage) {
    return {true, noise.Uniform(min_range_m, max_range_m)};
  }
  if (!(distance_m <= max_range_m)) {
    return {};
  }
  const double measured = distance_m + noise_sigma_m * noise.Gaussian();
  return {true, std::clamp(measured, min_range_m, max_range_m)};
}

}  // namespace

double CastRay(const World& world, const Eigen::Vector2d& p_WoR_W_m,
               const Eigen::Vector2d& direction_W, double max_range_m) noexcept {
  double nearest = kNoHit;
  for (const CircleObstacle& circle : world.circles) {
    nearest = std::min(nearest, RayCircle(circle, p_WoR_W_m, direction_W));
  }
  for (const BoxObstacle& box : world.boxes) {
    nearest = std::min(nearest, RayBox(box, p_WoR_W_m, direction_W));
  }
  for (const SegmentObstacle& segment : world.segments) {
    nearest = std::min(nearest, RaySegment(segment, p_WoR_W_m, direction_W));
  }
  return nearest <= max_range_m ? nearest : kNoHit;
}

bool FootprintCollides(const VehicleBody& body, const World& world,
                       const VehicleState& state) noexcept {
  const double c = std::cos(state.yaw_WV_rad);
  const double s = std::sin(state.yaw_WV_rad);
  const double x_rear = -body.rear_overhang_m;
  const double x_front = body.length_m - body.rear_overhang_m;
  const double half_width = 0.5 * body.width_m;
  auto to_world = [&](double x, double y) {
    return Eigen::Vector2d{state.x_W_m + c * x - s * y, state.y_W_m + s * x + c * y};
  };
  const std::array<Eigen::Vector2d, 4> corners{
      to_world(x_rear, -half_width), to_world(x_front, -half_width),
      to_world(x_front, half_width), to_world(x_rear, half_width)};
  // An obstacle crossing the outline meets one of its edges (an obstacle enclosing the whole
  // vehicle meets them at distance 0)...
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector2d edge = corners[(i + 1) % corners.size()] - corners[i];
    const double length = edge.norm();
    if (std::isfinite(CastRay(world, corners[i], edge / length, length))) {
      return true;
    }
  }
  // ...and one entirely inside has its centre (or its end points) inside.
  auto inside = [&](const Eigen::Vector2d& p_W) {
    const Eigen::Vector2d d = p_W - Eigen::Vector2d{state.x_W_m, state.y_W_m};
    const double x = c * d.x() + s * d.y();
    const double y = -s * d.x() + c * d.y();
    return x >= x_rear && x <= x_front && std::abs(y) <= half_width;
  };
  for (const CircleObstacle& circle : world.circles) {
    if (inside(circle.p_WoC_W_m)) {
      return true;
    }
  }
  for (const BoxObstacle& box : world.boxes) {
    if (inside(box.p_WoB_W_m)) {
      return true;
    }
  }
  for (const SegmentObstacle& segment : world.segments) {
    if (inside(segment.p_WoA_W_m) || inside(segment.p_WoB_W_m)) {
      return true;
    }
  }
  return false;
}

RangeReading MeasureLaser(const LaserModel& laser, const World& world, const VehicleState& state,
                          SensorFault fault, NoiseSource& noise) noexcept {
  const SensorPose pose = PoseInWorld(laser.mount, state);
  const double distance =
      CastRay(world, pose.p_WoS_W_m, Direction(pose.yaw_WS_rad), laser.max_range_m);
  return ToReading(distance, laser.min_range_m, laser.max_range_m, laser.noise_sigma_m, fault,
                   noise);
}

RangeReading MeasureUltrasonic(const UltrasonicModel& ultrasonic, const SensorMount& mount,
                               const World& world, const VehicleState& state, SensorFault fault,
                               NoiseSource& noise) noexcept {
  const SensorPose pose = PoseInWorld(mount, state);
  const int rays = std::max(ultrasonic.cone_rays, 1);
  double nearest = kNoHit;
  for (int i = 0; i < rays; ++i) {
    // Evenly from -half to +half; one ray is the boresight.
    const double offset_rad =
        rays == 1 ? 0.0
                  : ultrasonic.cone_half_angle_rad *
                        (2.0 * static_cast<double>(i) / static_cast<double>(rays - 1) - 1.0);
    nearest = std::min(nearest, CastRay(world, pose.p_WoS_W_m,
                                        Direction(pose.yaw_WS_rad + offset_rad),
                                        ultrasonic.max_range_m));
  }
  return ToReading(nearest, ultrasonic.min_range_m, ultrasonic.max_range_m,
                   ultrasonic.noise_sigma_m, fault, noise);
}

RangeReadings MeasureRanges(const RangeSensorsModel& sensors, const World& world,
                            const VehicleState& state, const SensorFaults& faults,
                            NoiseSource& noise) noexcept {
  RangeReadings readings;
  readings.laser = MeasureLaser(sensors.laser, world, state, faults.laser, noise);
  for (std::size_t i = 0; i < kUltrasonicCount; ++i) {
    readings.ultrasonic[i] = MeasureUltrasonic(sensors.ultrasonic, sensors.ultrasonic_mounts[i],
                                               world, state, faults.ultrasonic[i], noise);
  }
  return readings;
}

}  // namespace teleop::vehicle

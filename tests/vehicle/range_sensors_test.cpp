// Ray casting against known geometry and the laser and ultrasonic sensors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "teleop/vehicle/range_sensors.hpp"

namespace teleop::vehicle {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const Eigen::Vector2d kOrigin{0.0, 0.0};
const Eigen::Vector2d kAlongX{1.0, 0.0};

World OneCircle(double x, double y, double radius) {
  World world;
  world.circles.push_back({Eigen::Vector2d{x, y}, radius});
  return world;
}

TEST(CastRayTest, CircleGivesExactDistances) {
  const World world = OneCircle(10.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(CastRay(world, kOrigin, kAlongX, 30.0), 9.0);
  // Offset by 0.6 sideways: the chord's near end at 10 - sqrt(1 - 0.36) = 9.2.
  EXPECT_NEAR(CastRay(world, {0.0, 0.6}, kAlongX, 30.0), 9.2, 1e-12);
  EXPECT_EQ(CastRay(world, {0.0, 1.01}, kAlongX, 30.0), kInf) << "passes by";
  EXPECT_EQ(CastRay(world, kOrigin, -kAlongX, 30.0), kInf) << "behind";
  EXPECT_EQ(CastRay(world, {10.5, 0.0}, kAlongX, 30.0), 0.0) << "inside";
  EXPECT_EQ(CastRay(world, kOrigin, kAlongX, 8.99), kInf) << "beyond max range";
  const Eigen::Vector2d diagonal = Eigen::Vector2d{1.0, 1.0}.normalized();
  const World far = OneCircle(10.0, 10.0, 2.0);
  EXPECT_NEAR(CastRay(far, kOrigin, diagonal, 30.0), std::sqrt(200.0) - 2.0, 1e-12);
}

TEST(CastRayTest, BoxesAxisAlignedAndRotated) {
  World world;
  world.boxes.push_back({Eigen::Vector2d{10.0, 0.0}, Eigen::Vector2d{1.0, 2.0}, 0.0});
  EXPECT_DOUBLE_EQ(CastRay(world, kOrigin, kAlongX, 30.0), 9.0);
  EXPECT_DOUBLE_EQ(CastRay(world, {0.0, 1.99}, kAlongX, 30.0), 9.0);
  EXPECT_EQ(CastRay(world, {0.0, 2.01}, kAlongX, 30.0), kInf);
  EXPECT_DOUBLE_EQ(CastRay(world, {10.0, -10.0}, {0.0, 1.0}, 30.0), 8.0) << "from below";
  EXPECT_EQ(CastRay(world, {10.2, 0.5}, kAlongX, 30.0), 0.0) << "inside";
  // A 1 x 1 half-extent box turned 45 deg shows its corner at 10 - sqrt(2).
  World rotated;
  rotated.boxes.push_back(
      {Eigen::Vector2d{10.0, 0.0}, Eigen::Vector2d{1.0, 1.0}, std::numbers::pi / 4.0});
  EXPECT_NEAR(CastRay(rotated, kOrigin, kAlongX, 30.0), 10.0 - std::sqrt(2.0), 1e-12);
  // 0.5 off the axis, the ray meets the face x + y = 10 - sqrt(2) + 0.5 ... in the box frame.
  EXPECT_NEAR(CastRay(rotated, {0.0, 0.5}, kAlongX, 30.0), 10.0 - std::sqrt(2.0) + 0.5, 1e-12);
}

TEST(CastRayTest, SegmentsIncludingParallelCases) {
  World world;
  world.segments.push_back({Eigen::Vector2d{5.0, -1.0}, Eigen::Vector2d{5.0, 1.0}});
  EXPECT_DOUBLE_EQ(CastRay(world, kOrigin, kAlongX, 30.0), 5.0);
  EXPECT_DOUBLE_EQ(CastRay(world, {0.0, 1.0}, kAlongX, 30.0), 5.0) << "its end point";
  EXPECT_EQ(CastRay(world, {0.0, 1.1}, kAlongX, 30.0), kInf);
  EXPECT_EQ(CastRay(world, {6.0, 0.0}, kAlongX, 30.0), kInf) << "behind";
  World collinear;
  collinear.segments.push_back({Eigen::Vector2d{7.0, 0.0}, Eigen::Vector2d{3.0, 0.0}});
  EXPECT_DOUBLE_EQ(CastRay(collinear, kOrigin, kAlongX, 30.0), 3.0) << "the nearer end";
  EXPECT_EQ(CastRay(collinear, {0.0, 0.1}, kAlongX, 30.0), kInf) << "parallel, apart";
  EXPECT_EQ(CastRay(collinear, {5.0, 0.0}, kAlongX, 30.0), 0.0) << "starting on it";
}

TEST(CastRayTest, NearestOfSeveralObstaclesWins) {
  World world = OneCircle(20.0, 0.0, 1.0);
  world.boxes.push_back({Eigen::Vector2d{15.0, 0.0}, Eigen::Vector2d{0.5, 0.5}, 0.0});
  world.segments.push_back({Eigen::Vector2d{12.0, -1.0}, Eigen::Vector2d{12.0, 1.0}});
  EXPECT_DOUBLE_EQ(CastRay(world, kOrigin, kAlongX, 30.0), 12.0);
  EXPECT_EQ(CastRay(World{}, kOrigin, kAlongX, 30.0), kInf);
}

LaserModel NoiselessLaser() {
  LaserModel laser;
  laser.noise_sigma_m = 0.0;
  return laser;
}

UltrasonicModel NoiselessUltrasonic() {
  UltrasonicModel ultrasonic;
  ultrasonic.noise_sigma_m = 0.0;
  return ultrasonic;
}

VehicleState At(double x, double y, double yaw) {
  VehicleState state;
  state.x_W_m = x;
  state.y_W_m = y;
  state.yaw_WV_rad = yaw;
  return state;
}

TEST(LaserTest, ReadsFromItsMountAlongTheVehiclesHeading) {
  const World world = OneCircle(0.0, 12.0, 0.5);
  NoiseSource noise(1);
  // Facing +y from the origin: the laser sits 1.95 m ahead of the rear axle.
  const RangeReading reading = MeasureLaser(NoiselessLaser(), world,
                                            At(0.0, 0.0, std::numbers::pi / 2.0),
                                            SensorFault::kNone, noise);
  ASSERT_TRUE(reading.valid);
  EXPECT_NEAR(reading.range_m, 12.0 - 0.5 - 1.95, 1e-12);
  // Facing away: no echo, range 0.
  const RangeReading away = MeasureLaser(NoiselessLaser(), world,
                                         At(0.0, 0.0, -std::numbers::pi / 2.0),
                                         SensorFault::kNone, noise);
  EXPECT_FALSE(away.valid);
  EXPECT_EQ(away.range_m, 0.0);
}

TEST(LaserTest, BeyondMaxRangeIsNoEchoAndNoiseIsSeeded) {
  NoiseSource noise(1);
  const World far = OneCircle(35.0, 0.0, 1.0);
  EXPECT_FALSE(MeasureLaser(NoiselessLaser(), far, At(0, 0, 0), SensorFault::kNone, noise).valid);
  const World near = OneCircle(10.0, 0.0, 1.0);
  const LaserModel laser;  // noisy
  NoiseSource a(77);
  NoiseSource b(77);
  const RangeReading ra = MeasureLaser(laser, near, At(0, 0, 0), SensorFault::kNone, a);
  const RangeReading rb = MeasureLaser(laser, near, At(0, 0, 0), SensorFault::kNone, b);
  EXPECT_EQ(ra.range_m, rb.range_m);
  EXPECT_NE(ra.range_m, 9.0 - 1.95);
  EXPECT_NEAR(ra.range_m, 9.0 - 1.95, 5.0 * laser.noise_sigma_m);
}

TEST(LaserTest, GarbageIsValidRandomAndWithinRange) {
  const World world = OneCircle(10.0, 0.0, 1.0);
  const LaserModel laser = NoiselessLaser();
  NoiseSource noise(11);
  double lo = kInf;
  double hi = 0.0;
  for (int i = 0; i < 500; ++i) {
    const RangeReading reading = MeasureLaser(laser, world, At(0, 0, 0), SensorFault::kGarbage, noise);
    ASSERT_TRUE(reading.valid);
    ASSERT_GE(reading.range_m, laser.min_range_m);
    ASSERT_LE(reading.range_m, laser.max_range_m);
    lo = std::min(lo, reading.range_m);
    hi = std::max(hi, reading.range_m);
  }
  EXPECT_LT(lo, 2.0);
  EXPECT_GT(hi, 25.0);
}

TEST(UltrasonicTest, ConeCatchesAnObstacleSlightlyOffAxis) {
  const UltrasonicModel ultrasonic = NoiselessUltrasonic();  // 5 rays over +-15 deg
  const SensorMount mount{Eigen::Vector2d{0.0, 0.0}, 0.0};
  // A pole of radius 0.15 m, 3 m away at 10 deg off the boresight. The boresight passes its
  // centre at 3 sin(10 deg) = 0.52 m and misses; the ray at 7.5 deg passes at
  // 3 sin(2.5 deg) = 0.131 m and hits.
  const double bearing = 10.0 * std::numbers::pi / 180.0;
  const double radius = 0.15;
  const World world = OneCircle(3.0 * std::cos(bearing), 3.0 * std::sin(bearing), radius);
  ASSERT_EQ(CastRay(world, kOrigin, kAlongX, 5.0), kInf) << "the boresight alone misses";
  NoiseSource noise(1);
  const RangeReading reading =
      MeasureUltrasonic(ultrasonic, mount, world, At(0, 0, 0), SensorFault::kNone, noise);
  ASSERT_TRUE(reading.valid);
  const double off = 2.5 * std::numbers::pi / 180.0;
  const double miss = 3.0 * std::sin(off);
  const double expected = 3.0 * std::cos(off) - std::sqrt(radius * radius - miss * miss);
  EXPECT_NEAR(reading.range_m, expected, 1e-12);

  // One ray (the boresight alone) sees nothing.
  UltrasonicModel single = ultrasonic;
  single.cone_rays = 1;
  EXPECT_FALSE(
      MeasureUltrasonic(single, mount, world, At(0, 0, 0), SensorFault::kNone, noise).valid);
}

TEST(UltrasonicTest, RangeLimitsBlindZoneAndMounts) {
  const UltrasonicModel ultrasonic = NoiselessUltrasonic();
  const RangeSensorsModel sensors;
  NoiseSource noise(1);
  // Rear-left sensor of a vehicle at the origin facing +x looks backwards (170 deg).
  const SensorMount& rear_left =
      sensors.ultrasonic_mounts[static_cast<std::size_t>(Ultrasonic::kRearLeft)];
  World behind;
  behind.segments.push_back({Eigen::Vector2d{-3.35, -5.0}, Eigen::Vector2d{-3.35, 5.0}});
  RangeReading reading =
      MeasureUltrasonic(ultrasonic, rear_left, behind, At(0, 0, 0), SensorFault::kNone, noise);
  ASSERT_TRUE(reading.valid);
  // The wall is 3 m behind the sensor; the cone's nearest ray is the one square to it
  // (170 deg + 10 deg = 180 deg is inside the +-15 deg cone only if a ray lies there: rays
  // at 155, 162.5, 170, 177.5, 185 deg -> the one at 177.5 deg, 3 / cos(2.5 deg)).
  EXPECT_NEAR(reading.range_m, 3.0 / std::cos(2.5 * std::numbers::pi / 180.0), 1e-12);
  World far = OneCircle(-7.0, 0.5, 0.5);  // beyond 5 m
  EXPECT_FALSE(
      MeasureUltrasonic(ultrasonic, rear_left, far, At(0, 0, 0), SensorFault::kNone, noise).valid);
  World touching = OneCircle(-0.45, 0.45, 0.05);  // 0.05 m from the sensor: blind zone
  reading = MeasureUltrasonic(ultrasonic, rear_left, touching, At(0, 0, 0), SensorFault::kNone,
                              noise);
  ASSERT_TRUE(reading.valid);
  EXPECT_EQ(reading.range_m, ultrasonic.min_range_m);
}

TEST(UltrasonicTest, MeasureRangesReadsEverySensorWithItsFault) {
  const RangeSensorsModel sensors;
  World world = OneCircle(4.0, 0.0, 0.5);  // ahead: laser and both front sensors
  SensorFaults faults;
  faults.ultrasonic[static_cast<std::size_t>(Ultrasonic::kRearRight)] =
      SensorFault::kGarbage;
  NoiseSource noise(2);
  const RangeReadings readings = MeasureRanges(sensors, world, At(0, 0, 0), faults, noise);
  EXPECT_TRUE(readings.laser.valid);
  EXPECT_NEAR(readings.laser.range_m, 4.0 - 0.5 - 1.95, 0.05);
  EXPECT_TRUE(readings.ultrasonic[0].valid);
  EXPECT_TRUE(readings.ultrasonic[1].valid);
  EXPECT_FALSE(readings.ultrasonic[2].valid) << "nothing behind";
  EXPECT_TRUE(readings.ultrasonic[3].valid) << "garbage where nothing is";
}

}  // namespace
}  // namespace teleop::vehicle

namespace teleop::vehicle {
namespace {

TEST(FootprintTest, CollidesOnlyWhenTheOutlineMeetsAnObstacle) {
  const VehicleBody body;  // x from -0.3475 to 1.9525, y within +-0.5975
  const VehicleState at_origin = At(0.0, 0.0, 0.0);
  EXPECT_FALSE(FootprintCollides(body, OneCircle(2.1, 0.0, 0.1), at_origin));
  EXPECT_TRUE(FootprintCollides(body, OneCircle(2.0, 0.0, 0.1), at_origin)) << "front edge";
  EXPECT_TRUE(FootprintCollides(body, OneCircle(1.0, 0.3, 0.05), at_origin)) << "inside";
  EXPECT_TRUE(FootprintCollides(body, OneCircle(1.0, 0.0, 10.0), at_origin)) << "enclosing";
  EXPECT_FALSE(FootprintCollides(body, OneCircle(1.0, 0.7, 0.05), at_origin)) << "beside";
  World wall;
  wall.segments.push_back({Eigen::Vector2d{-5.0, 0.6}, Eigen::Vector2d{5.0, 0.6}});
  EXPECT_FALSE(FootprintCollides(body, wall, at_origin));
  EXPECT_TRUE(FootprintCollides(body, wall, At(0.0, 0.01, 0.0)));
  // Turned 90 deg left, the front reaches y = 1.9525; the box spans y from 1.9 to 2.9.
  World ahead;
  ahead.boxes.push_back({Eigen::Vector2d{0.0, 2.4}, Eigen::Vector2d{1.0, 0.5}, 0.0});
  EXPECT_TRUE(FootprintCollides(body, ahead, At(0.0, 0.0, std::numbers::pi / 2.0)));
  EXPECT_FALSE(FootprintCollides(body, ahead, At(0.0, -0.1, std::numbers::pi / 2.0)));
  EXPECT_FALSE(FootprintCollides(body, World{}, at_origin));
}

}  // namespace
}  // namespace teleop::vehicle

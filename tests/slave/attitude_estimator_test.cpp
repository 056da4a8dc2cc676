// The slave's roll and pitch estimate from the IMU frames, case by case in Given/When/Then
// form, on hand-made readings (the run against the simulated vehicle's ride is in
// slave_vehicle_test.cpp).

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "teleop/core/units.hpp"
#include "teleop/slave/attitude_estimator.hpp"

namespace teleop::slave {
namespace {

constexpr double kDt_s = 0.005;

// What the IMU reads on a body tilted by `roll_rad` and `pitch_rad` (ZYX, left side up, nose
// down) with an acceleration `a_x_mps2` along x_V and no rotation.
can::ImuSpecificForce Tilted(double roll_rad, double pitch_rad, double a_x_mps2 = 0.0) {
  const double g = kStandardGravity_mps2;
  return {true, a_x_mps2 - g * std::sin(pitch_rad),
          g * std::cos(pitch_rad) * std::sin(roll_rad),
          g * std::cos(pitch_rad) * std::cos(roll_rad)};
}

TEST(AttitudeEstimator, TheFirstReadingGivesTheTiltOfGravity) {
  // Given a vehicle standing on a slope, 0.1 rad left side up and 0.05 rad nose down.
  AttitudeEstimator estimator;
  // When the first IMU reading arrives.
  estimator.Update(Tilted(0.1, 0.05), {}, 0.0, kDt_s);
  // Then the estimate is that tilt at once.
  EXPECT_NEAR(estimator.roll_rad(), 0.1, 1e-12);
  EXPECT_NEAR(estimator.pitch_rad(), 0.05, 1e-12);
}

TEST(AttitudeEstimator, TheGyroCarriesAFastPitchAndTheAccelerometerLevelsItsBias) {
  // Given a level vehicle whose gyro reads a pitch rate of 0.5 rad/s for 40 ms while the
  // accelerometer follows the body.
  AttitudeEstimator estimator;
  estimator.Update(Tilted(0.0, 0.0), {}, 0.0, kDt_s);
  double pitch_rad = 0.0;
  for (int i = 0; i < 8; ++i) {
    pitch_rad += 0.5 * kDt_s;
    estimator.Update(Tilted(0.0, pitch_rad), {true, 0.0, 0.5, 0.0}, 0.0, kDt_s);
  }
  // Then the estimate follows the 20 mrad of pitch.
  EXPECT_NEAR(estimator.pitch_rad(), 0.02, 1e-4);
  // And given a gyro bias of 0.01 rad/s on a level vehicle standing still for 10 s, the
  // estimate settles at the bias times the levelling time constant, not at the drift's 0.1 rad.
  for (int i = 0; i < 2000; ++i) {
    estimator.Update(Tilted(0.0, 0.0), {true, 0.01, 0.01, 0.0}, 0.0, kDt_s);
  }
  EXPECT_NEAR(estimator.pitch_rad(), 0.01 * kAttitudeLevellingTimeConstant_s, 1e-3);
  EXPECT_NEAR(estimator.roll_rad(), 0.01 * kAttitudeLevellingTimeConstant_s, 1e-3);
}

TEST(AttitudeEstimator, TheVehiclesOwnAccelerationIsNotATilt) {
  // Given a level vehicle that starts at rest, accelerates at 2 m/s^2 for 5 s and then brakes
  // at 3 m/s^2 for 2 s,
  // the speed known in steps of 20 ms (the wheel-speed frames), and a vehicle turning at
  // 0.3 rad/s at 4 m/s (1.2 m/s^2 across).
  AttitudeEstimator straight;
  straight.Update(Tilted(0.0, 0.0), {}, 0.0, kDt_s);
  double speed_mps = 0.0;
  double known_speed_mps = 0.0;
  double worst_pitch_rad = 0.0;
  for (int i = 0; i < 1400; ++i) {
    const double a_x = i < 1000 ? 2.0 : -3.0;
    speed_mps += a_x * kDt_s;
    if (i % 4 == 0) known_speed_mps = speed_mps;
    straight.Update(Tilted(0.0, 0.0, a_x), {}, known_speed_mps, kDt_s);
    worst_pitch_rad = std::max(worst_pitch_rad, std::abs(straight.pitch_rad()));
  }
  AttitudeEstimator turning;
  const double g = kStandardGravity_mps2;
  for (int i = 0; i < 1000; ++i) {
    turning.Update({true, 0.0, 4.0 * 0.3, g}, {true, 0.0, 0.0, 0.3}, 4.0, kDt_s);
  }
  // Then neither reads as a tilt (without taking the acceleration out, 2 m/s^2 would be a
  // pitch of 0.2 rad and the turn a roll of 0.12 rad). What is left comes from the speed
  // known up to 15 ms late: at 3 m/s^2 that is 0.045 m/s, 4.6 mrad over g and the 1 s
  // levelling, where the 2 m/s^2 before has left its own share.
  EXPECT_LT(worst_pitch_rad, 0.008);
  EXPECT_NEAR(straight.pitch_rad(), 0.0, 0.005);
  EXPECT_NEAR(turning.roll_rad(), 0.0, 1e-9);
  EXPECT_NEAR(turning.pitch_rad(), 0.0, 1e-9);
}

TEST(AttitudeEstimator, WithoutGravityTheGyroAloneCarriesTheEstimateAndInvalidFramesNothing) {
  // Given a level vehicle, then 0.1 s in which the specific force vanishes (airborne) while
  // the gyro reads a pitch rate of 0.2 rad/s.
  AttitudeEstimator estimator;
  estimator.Update(Tilted(0.0, 0.0), {}, 0.0, kDt_s);
  for (int i = 0; i < 20; ++i) {
    estimator.Update({true, 0.0, 0.0, 0.0}, {true, 0.0, 0.2, 0.0}, 0.0, kDt_s);
  }
  // Then the estimate is the integrated rate, not pulled towards a direction of gravity.
  EXPECT_NEAR(estimator.pitch_rad(), 0.02, 1e-9);
  EXPECT_NEAR(estimator.roll_rad(), 0.0, 1e-9);
  // And frames their sensor marks invalid (a tilt of 0.3 rad, a rate of 1 rad/s) move nothing.
  can::ImuSpecificForce invalid_force = Tilted(0.3, 0.3);
  invalid_force.valid = false;
  for (int i = 0; i < 20; ++i) {
    estimator.Update(invalid_force, {false, 1.0, 1.0, 1.0}, 0.0, kDt_s);
  }
  EXPECT_NEAR(estimator.pitch_rad(), 0.02, 1e-9);
  EXPECT_NEAR(estimator.roll_rad(), 0.0, 1e-9);
}

TEST(AttitudeEstimator, GarbageReadingsKeepTheEstimateInItsRange) {
  // Given an IMU sending garbage within its frames' ranges (a failed sensor), and steps of
  // zero and of several periods.
  AttitudeEstimator estimator;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> force(-30.0, 30.0);
  std::uniform_real_distribution<double> rate(-6.5, 6.5);
  std::uniform_real_distribution<double> speed(-8.0, 8.0);
  for (int i = 0; i < 20000; ++i) {
    const double dt_s = (i % 7 == 0) ? 0.0 : kDt_s * static_cast<double>(1 + i % 4);
    estimator.Update({true, force(random), force(random), force(random)},
                     {true, rate(random), rate(random), rate(random)}, speed(random), dt_s);
    // Then roll and pitch stay finite and within what the vehicle state may carry.
    ASSERT_TRUE(std::isfinite(estimator.roll_rad()));
    ASSERT_TRUE(std::isfinite(estimator.pitch_rad()));
    ASSERT_LE(std::abs(estimator.roll_rad()), std::numbers::pi);
    ASSERT_LE(std::abs(estimator.pitch_rad()), kMaxPitch_rad);
  }
}

}  // namespace
}  // namespace teleop::slave

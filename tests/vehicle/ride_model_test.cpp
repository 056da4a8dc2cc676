// The ride model and the thesis' bump (section 4.5): 60 km/h over a (1 - cos) bump 1 m long
// and 5 cm high. Checked against a pitch-plane half car written independently here, for
// timing (the rear wheel meets the bump wheelbase / speed after the front), signs and the
// order of the peaks; and a one-sided bump for roll. (The bump through the washout is in
// tests/cueing/ride_cue_test.cpp.)

#include "teleop/vehicle/ride_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "teleop/core/units.hpp"

namespace teleop::vehicle {
namespace {

constexpr double kG = kStandardGravity_mps2;
constexpr double kSpeed = 60.0 / 3.6;  // m/s
constexpr double kPeriod = 0.001;

struct Peaks {
  double heave_max = 0.0, heave_min = 0.0;
  double pitch_max = 0.0, pitch_min = 0.0;
  double roll_max = 0.0, roll_min = 0.0;
  double accel_max = 0.0, accel_min = 0.0;
  double first_pitch_time = -1.0;  // first time |pitch| > 1e-6 rad
  double first_pitch_sign = 0.0;
  double front_contact_time = -1.0, rear_contact_time = -1.0;  // first tyre-force change
  double front_peak_force = 0.0, rear_peak_force = 0.0;        // largest tyre force
  double front_peak_time = 0.0, rear_peak_time = 0.0;
};

void Track(Peaks& p, double t, double heave, double pitch, double roll, double accel) {
  p.heave_max = std::max(p.heave_max, heave);
  p.heave_min = std::min(p.heave_min, heave);
  p.pitch_max = std::max(p.pitch_max, pitch);
  p.pitch_min = std::min(p.pitch_min, pitch);
  p.roll_max = std::max(p.roll_max, roll);
  p.roll_min = std::min(p.roll_min, roll);
  p.accel_max = std::max(p.accel_max, accel);
  p.accel_min = std::min(p.accel_min, accel);
  if (p.first_pitch_time < 0.0 && std::abs(pitch) > 1e-6) {
    p.first_pitch_time = t;
    p.first_pitch_sign = pitch > 0.0 ? 1.0 : -1.0;
  }
}

Peaks RunRideModel(const RideModelConfig& config, BumpSide side, double seconds) {
  const BumpProfile bump;
  RideState state;
  Peaks p;
  const RideMotion rest = RideMotionAt(config, state, CornerVector::Zero());
  const int steps = static_cast<int>(std::lround(seconds / kPeriod));
  for (int k = 0; k < steps; ++k) {
    const double t = kPeriod * (k + 1);
    const CornerVector start = CornerRoadHeights(config, bump, side, kSpeed * kPeriod * k);
    const CornerVector end = CornerRoadHeights(config, bump, side, kSpeed * t);
    RideStep(config, state, start, end, kPeriod);
    const RideMotion m = RideMotionAt(config, state, end);
    Track(p, t, m.heave_m, m.pitch_rad, m.roll_rad, m.heave_acceleration_mps2);
    const CornerVector change = (m.tyre_force_n - rest.tyre_force_n).cwiseAbs();
    if (p.front_contact_time < 0.0 && std::max(change[0], change[1]) > 1e-9) {
      p.front_contact_time = t;
    }
    if (p.rear_contact_time < 0.0 && std::max(change[2], change[3]) > 1e-9) {
      p.rear_contact_time = t;
    }
    const double front = std::max(m.tyre_force_n[0], m.tyre_force_n[1]);
    const double rear = std::max(m.tyre_force_n[2], m.tyre_force_n[3]);
    if (front > p.front_peak_force) {
      p.front_peak_force = front;
      p.front_peak_time = t;
    }
    if (rear > p.rear_peak_force) {
      p.rear_peak_force = rear;
      p.rear_peak_time = t;
    }
  }
  return p;
}

// An independent pitch-plane half car: body heave and pitch, a front and a rear wheel, each
// axle carrying the two corners' values; symplectic Euler at 10 us; its own road function.
Peaks RunIndependentHalfCar(bool lift_off, double seconds) {
  const double ms = 300.0, iy = 150.0, a = 0.8025, b = 0.8025;
  const double k = 2 * 6500.0, c = 2 * 425.0, mu = 2 * 12.5, kt = 2 * 80000.0;
  const double static_front = ms * kG * b / (a + b) + mu * kG;
  const double static_rear = ms * kG * a / (a + b) + mu * kG;
  auto road = [](double s) {
    return (s >= 1.0 && s <= 2.0) ? 0.025 * (1.0 - std::cos(2.0 * std::numbers::pi * (s - 1.0)))
                                  : 0.0;
  };
  double z = 0, th = 0, zf = 0, zr = 0, vz = 0, vth = 0, vf = 0, vr = 0;
  const double dt = 1e-5;
  Peaks p;
  const int steps = static_cast<int>(std::lround(seconds / dt));
  const int every = static_cast<int>(std::lround(kPeriod / dt));
  for (int n = 1; n <= steps; ++n) {
    const double t = n * dt;
    const double s = kSpeed * t;
    // Front body point rises by -a theta (theta nose down), rear by +b theta.
    const double ff = k * (zf - (z - a * th)) + c * (vf - (vz - a * vth));
    const double fr = k * (zr - (z + b * th)) + c * (vr - (vz + b * vth));
    double tf = static_front + kt * (road(s + a) - zf);
    double tr = static_rear + kt * (road(s - b) - zr);
    if (lift_off) {
      tf = std::max(tf, 0.0);
      tr = std::max(tr, 0.0);
    }
    const double az = (ff + fr) / ms;
    vz += az * dt;
    vth += (-a * ff + b * fr) / iy * dt;
    vf += (tf - static_front - ff) / mu * dt;
    vr += (tr - static_rear - fr) / mu * dt;
    z += vz * dt;
    th += vth * dt;
    zf += vf * dt;
    zr += vr * dt;
    if (n % every == 0) Track(p, t, z, th, 0.0, az);
  }
  return p;
}

TEST(RideModel, DefaultsAreValidAndBadValuesNamed) {
  EXPECT_EQ(RideModelConfigError(RideModelConfig{}), "");
  RideModelConfig bad;
  bad.corners[2].x_m = 0.5;
  EXPECT_NE(RideModelConfigError(bad).find("rear-left"), std::string::npos);
  bad = {};
  bad.pitch_inertia_kgm2 = 0.0;
  EXPECT_NE(RideModelConfigError(bad).find("pitch_inertia"), std::string::npos);
}

TEST(RideModel, RestsOnAFlatRoad) {
  const RideModelConfig config;
  RideState state;
  for (int k = 0; k < 1000; ++k) {
    RideStep(config, state, CornerVector::Zero(), CornerVector::Zero(), kPeriod);
  }
  EXPECT_EQ(state.position, RideVector::Zero());
  const RideMotion m = RideMotionAt(config, state, CornerVector::Zero());
  EXPECT_NEAR(m.tyre_force_n.sum(), 350.0 * kG, 1e-9);
}

TEST(Bump, ProfileIsTheThesisBump) {
  const BumpProfile bump;
  EXPECT_EQ(BumpHeight(bump, 0.99), 0.0);
  EXPECT_NEAR(BumpHeight(bump, 1.5), 0.05, 1e-15);
  EXPECT_NEAR(BumpHeight(bump, 1.25), 0.025, 1e-15);
  EXPECT_EQ(BumpHeight(bump, 2.01), 0.0);
}

// The front wheels meet the bump (1 m - 0.8025 m) / v = 11.85 ms after the start, and the
// rear wheels one wheelbase later: 1.605 m / 16.67 m/s = 96.3 ms. The first tyre-force change
// is the front's (the rear's follows at once through the body, so the rear is timed by its
// peak: the largest tyre force comes as the wheel climbs the bump, at the same place on the
// bump for both axles).
TEST(Bump, RearWheelFollowsTheFrontByWheelbaseOverSpeed) {
  const Peaks p = RunRideModel(RideModelConfig{}, BumpSide::kBoth, 2.0);
  EXPECT_NEAR(p.front_contact_time, (1.0 - 0.8025) / kSpeed, kPeriod);
  EXPECT_NEAR(p.rear_peak_time - p.front_peak_time, 1.605 / kSpeed, 2.0 * kPeriod);
  EXPECT_GT(p.front_peak_time, p.front_contact_time);
  EXPECT_LT(p.front_peak_time, p.front_contact_time + 1.0 / kSpeed);  // while on the bump
  // The tyre force at the peak is several times the static corner load (about 860 N): the
  // bump is a hard knock at 60 km/h.
  EXPECT_GT(p.front_peak_force, 2000.0);
  std::printf("front tyre contact %.4f s, peaks %.4f s (%.0f N) and rear %.4f s (%.0f N)\n",
              p.front_contact_time, p.front_peak_time, p.front_peak_force, p.rear_peak_time,
              p.rear_peak_force);
  // The front rises first: the body pitches nose up (negative) first, before the rear
  // wheels reach the bump.
  EXPECT_EQ(p.first_pitch_sign, -1.0);
  EXPECT_GE(p.first_pitch_time, p.front_contact_time);
  EXPECT_LT(p.first_pitch_time, (1.0 + 0.8025) / kSpeed);
}

// The symmetric bump: no roll, and heave, pitch and heave acceleration equal those of the
// independent half car (both with tyre lift-off) to a fraction of a percent.
TEST(Bump, SymmetricBumpMatchesAnIndependentHalfCar) {
  for (const bool lift_off : {true, false}) {
    RideModelConfig config;
    config.tyre_lift_off = lift_off;
    const Peaks p = RunRideModel(config, BumpSide::kBoth, 3.0);
    const Peaks q = RunIndependentHalfCar(lift_off, 3.0);
    EXPECT_EQ(p.roll_max, 0.0);
    EXPECT_EQ(p.roll_min, 0.0);
    const double rel = 0.01;
    EXPECT_NEAR(p.heave_max, q.heave_max, rel * q.heave_max);
    EXPECT_NEAR(p.heave_min, q.heave_min, rel * std::abs(q.heave_min) + 1e-5);
    EXPECT_NEAR(p.pitch_max, q.pitch_max, rel * q.pitch_max);
    EXPECT_NEAR(p.pitch_min, q.pitch_min, rel * std::abs(q.pitch_min));
    EXPECT_NEAR(p.accel_max, q.accel_max, 0.03 * q.accel_max);
    EXPECT_NEAR(p.accel_min, q.accel_min, 0.03 * std::abs(q.accel_min));
    std::printf("bump (lift-off %s): heave %+.4f/%+.4f m, pitch %+.3f/%+.3f deg, heave accel "
                "%+.2f/%+.2f m/s^2; independent half car: heave %+.4f/%+.4f, pitch "
                "%+.3f/%+.3f deg, accel %+.2f/%+.2f\n",
                lift_off ? "on" : "off", p.heave_max, p.heave_min, RadToDeg(p.pitch_max),
                RadToDeg(p.pitch_min), p.accel_max, p.accel_min, q.heave_max, q.heave_min,
                RadToDeg(q.pitch_max), RadToDeg(q.pitch_min), q.accel_max, q.accel_min);
    // A plausible order: the body rises by a fraction of the 5 cm bump, pitches by a degree
    // or two, and its acceleration is a fraction of g to about a g.
    EXPECT_GT(p.heave_max, 0.002);
    EXPECT_LT(p.heave_max, 0.05);
    EXPECT_GT(std::max(p.pitch_max, -p.pitch_min), DegToRad(0.2));
    EXPECT_LT(std::max(p.pitch_max, -p.pitch_min), DegToRad(5.0));
    EXPECT_GT(p.accel_max, 1.0);
    EXPECT_LT(p.accel_max, 2.0 * kG);
  }
}

// A bump under the left wheels only: the left side rises first (positive roll first), and
// without lift-off the model is linear, so left-only plus right-only equals both.
TEST(Bump, OneSidedBumpRollsAndSuperposes) {
  RideModelConfig linear;
  linear.tyre_lift_off = false;
  const Peaks left = RunRideModel(linear, BumpSide::kLeft, 3.0);
  const Peaks right = RunRideModel(linear, BumpSide::kRight, 3.0);
  EXPECT_GT(left.roll_max, DegToRad(0.2));
  EXPECT_GT(left.roll_max, -left.roll_min);  // the first, largest swing: left side up
  EXPECT_NEAR(right.roll_min, -left.roll_max, 1e-3 * left.roll_max);  // mirror image (tracks differ only in y)
  std::printf("one-sided bump (linear): roll %+.3f/%+.3f deg, heave %+.4f/%+.4f m, pitch "
              "%+.3f/%+.3f deg\n",
              RadToDeg(left.roll_max), RadToDeg(left.roll_min), left.heave_max, left.heave_min,
              RadToDeg(left.pitch_max), RadToDeg(left.pitch_min));

  const BumpProfile bump;
  RideState l, r, both;
  for (int k = 0; k < 2000; ++k) {
    const double s0 = kSpeed * kPeriod * k;
    const double s1 = kSpeed * kPeriod * (k + 1);
    RideStep(linear, l, CornerRoadHeights(linear, bump, BumpSide::kLeft, s0),
             CornerRoadHeights(linear, bump, BumpSide::kLeft, s1), kPeriod);
    RideStep(linear, r, CornerRoadHeights(linear, bump, BumpSide::kRight, s0),
             CornerRoadHeights(linear, bump, BumpSide::kRight, s1), kPeriod);
    RideStep(linear, both, CornerRoadHeights(linear, bump, BumpSide::kBoth, s0),
             CornerRoadHeights(linear, bump, BumpSide::kBoth, s1), kPeriod);
    ASSERT_LT((l.position + r.position - both.position).norm(), 1e-12) << k;
  }
}

}  // namespace
}  // namespace teleop::vehicle

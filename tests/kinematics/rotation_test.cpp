// R_AB from a pose's Euler angles: the library computes the sines and cosines with its own
// two-lane polynomial below 1e4 rad and with libm above; both agree with libm's rotation.

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "teleop/kinematics/hexapod.hpp"

namespace teleop::kinematics {
namespace {

// Rz(yaw) Ry(pitch) Rx(roll) composed from angle-axis rotations, with libm's sin and cos.
Eigen::Matrix3d ReferenceRotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

PoseVector PoseWithAngles(double roll, double pitch, double yaw) {
  PoseVector X_AB;
  X_AB << 0.1, -0.2, 0.6, roll, pitch, yaw;
  return X_AB;
}

double LargestDifference(double roll, double pitch, double yaw) {
  return (RotationAB(PoseWithAngles(roll, pitch, yaw)) - ReferenceRotation(roll, pitch, yaw))
      .cwiseAbs()
      .maxCoeff();
}

// Each entry is a product of at most three sines and cosines and a sum of two: within a few
// ulp of 1 of the reference when each sine and cosine is within 2 ulp.
constexpr double kTolerance = 8 * std::numeric_limits<double>::epsilon();

TEST(Rotation, MatchesLibmAcrossTheWholeRangeOfEachAngle) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> within_turn(-4.0, 4.0);
  std::uniform_real_distribution<double> far(-2.0e4, 2.0e4);  // both sides of the 1e4 switch
  double largest = 0.0;
  for (int n = 0; n < 200000; ++n) {
    const bool far_angles = n % 4 == 0;
    const double roll = far_angles ? far(random) : within_turn(random);
    const double pitch = far_angles ? far(random) : within_turn(random);
    const double yaw = far_angles ? far(random) : within_turn(random);
    largest = std::max(largest, LargestDifference(roll, pitch, yaw));
  }
  EXPECT_LT(largest, kTolerance);
}

// Next to every multiple of pi/2 the reduction cancels almost all of the angle; a wrong
// quadrant would swap or negate a sine and a cosine (errors of order 1).
TEST(Rotation, MatchesLibmNextToEachQuadrantBoundary) {
  double largest = 0.0;
  for (int quadrant = -12; quadrant <= 12; ++quadrant) {
    const double boundary = quadrant * std::numbers::pi / 2.0;
    for (const double offset : {-1e-3, -1e-9, -1e-15, 0.0, 1e-15, 1e-9, 1e-3}) {
      const double angle = boundary + offset;
      largest = std::max({largest, LargestDifference(angle, 0.1, -0.2),
                          LargestDifference(0.3, angle, 0.05), LargestDifference(-0.1, 0.2, angle)});
    }
  }
  EXPECT_LT(largest, kTolerance);
}

TEST(Rotation, IsOrthonormalAtTheEnvelopesCorners) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  for (const double roll : {-30 * kDeg, 0.0, 30 * kDeg}) {
    for (const double pitch : {-30 * kDeg, 0.0, 30 * kDeg}) {
      for (const double yaw : {-45 * kDeg, 0.0, 45 * kDeg}) {
        const Eigen::Matrix3d R = RotationAB(PoseWithAngles(roll, pitch, yaw));
        EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
                  kTolerance);
        EXPECT_NEAR(R.determinant(), 1.0, kTolerance);
      }
    }
  }
}

TEST(Rotation, ANonFiniteAngleGivesANonFiniteMatrix) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double bad : {nan, inf, -inf}) {
    EXPECT_FALSE(RotationAB(PoseWithAngles(bad, 0.0, 0.0)).allFinite());
    EXPECT_FALSE(RotationAB(PoseWithAngles(0.0, bad, 0.0)).allFinite());
    EXPECT_FALSE(RotationAB(PoseWithAngles(0.0, 0.0, bad)).allFinite());
  }
}

}  // namespace
}  // namespace teleop::kinematics

#pragma once
// R_AB = Rz(yaw) * Ry(pitch) * Rx(roll) (thesis eq. 3.3.2-(1)), inline for the library's own
// hot paths: on inverse kinematics the call would cost a tenth of the work. RotationAB is
// this function for everyone else.

#include <cmath>
#include <cstdint>
#include <cstring>

#include <Eigen/Core>

#include "teleop/kinematics/hexapod.hpp"

namespace teleop::kinematics::detail {

// The sines and cosines of a pose's roll, pitch and yaw.
struct EulerSines {
  double cr, sr, cp, sp, cy, sy;
};

// Two doubles in one SSE2 register (GCC's and Clang's vector extensions): the three angles'
// sines and cosines in two passes of one polynomial instead of three libm calls, which were
// about 40 % of inverse kinematics.
using Double2 = double __attribute__((vector_size(16)));
using Bits2 = std::int64_t __attribute__((vector_size(16)));

// Below this magnitude (rad) the three-part reduction by pi/2 is exact to double precision;
// larger angles, infinities and NaN take libm's path.
inline constexpr double kPolynomialSinCosLimit_rad = 1.0e4;

struct SinCos2 {
  Double2 sin, cos;
};

// sin and cos of both lanes, |x| < kPolynomialSinCosLimit_rad, within 2 ulp of libm's
// (tests/kinematics/rotation_test.cpp). x = k pi/2 + r with |r| <= pi/4 (Cody and Waite's
// reduction with pi/2 split in three parts of 33 bits, so that k times each part is exact);
// sin r and cos r by the minimax polynomials of degree 13 and 14 of fdlibm's __kernel_sin
// and __kernel_cos, evaluated by Estrin's scheme (shorter dependency chains than Horner's);
// then the quadrant k mod 4 swaps and negates them.
[[gnu::always_inline]] inline SinCos2 PolynomialSinCos(Double2 x) noexcept {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPiOver2Part1 = 1.57079632673412561417e+00;
  constexpr double kPiOver2Part2 = 6.07710050630396597660e-11;
  constexpr double kPiOver2Part3 = 2.02226624871116645580e-21;
  // Adding 1.5 * 2^52 rounds to an integer, which then sits in the low mantissa bits.
  constexpr double kRoundingShift = 6755399441055744.0;
  const Double2 shifted = x * kTwoOverPi + kRoundingShift;
  const Double2 k = shifted - kRoundingShift;
  Bits2 quadrant;
  std::memcpy(&quadrant, &shifted, sizeof quadrant);
  const Double2 r = ((x - k * kPiOver2Part1) - k * kPiOver2Part2) - k * kPiOver2Part3;
  const Double2 z = r * r;
  const Double2 z2 = z * z;
  const Double2 z4 = z2 * z2;
  const Double2 sin_poly = (-1.66666666666666324348e-01 + z * 8.33333333332248946124e-03) +
                           z2 * (-1.98412698298579493134e-04 + z * 2.75573137070700676789e-06) +
                           z4 * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10);
  const Double2 cos_poly = (4.16666666666666019037e-02 + z * -1.38888888888741095749e-03) +
                           z2 * (2.48015872894767294178e-05 + z * -2.75573143513906633035e-07) +
                           z4 * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11);
  const Double2 sin_r = r + (r * z) * sin_poly;
  const Double2 cos_r = (1.0 - 0.5 * z) + z2 * cos_poly;
  // Odd quadrants swap sine and cosine; quadrants 2 and 3 negate the sine, 1 and 2 the cosine.
  const Bits2 swap = -(quadrant & 1);
  const Bits2 sin_sign = (quadrant & 2) << 62;
  const Bits2 cos_sign = ((quadrant + 1) & 2) << 62;
  Bits2 sin_bits;
  Bits2 cos_bits;
  std::memcpy(&sin_bits, &sin_r, sizeof sin_bits);
  std::memcpy(&cos_bits, &cos_r, sizeof cos_bits);
  const Bits2 result_sin = ((sin_bits & ~swap) | (cos_bits & swap)) ^ sin_sign;
  const Bits2 result_cos = ((cos_bits & ~swap) | (sin_bits & swap)) ^ cos_sign;
  SinCos2 out;
  std::memcpy(&out.sin, &result_sin, sizeof out.sin);
  std::memcpy(&out.cos, &result_cos, sizeof out.cos);
  return out;
}

[[gnu::always_inline]] inline EulerSines SinesOf(const PoseVector& X_AB) noexcept {
  const double roll = X_AB[3];
  const double pitch = X_AB[4];
  const double yaw = X_AB[5];
  // Written so that NaN fails the test.
  if (!(std::abs(roll) < kPolynomialSinCosLimit_rad &&
        std::abs(pitch) < kPolynomialSinCosLimit_rad &&
        std::abs(yaw) < kPolynomialSinCosLimit_rad)) {
    return {std::cos(roll), std::sin(roll), std::cos(pitch),
            std::sin(pitch), std::cos(yaw), std::sin(yaw)};
  }
  const SinCos2 roll_pitch = PolynomialSinCos(Double2{roll, pitch});
  const SinCos2 yaw_yaw = PolynomialSinCos(Double2{yaw, yaw});
  return {roll_pitch.cos[0], roll_pitch.sin[0], roll_pitch.cos[1],
          roll_pitch.sin[1], yaw_yaw.cos[0],    yaw_yaw.sin[0]};
}

[[gnu::always_inline]] inline Eigen::Matrix3d Rotation(const EulerSines& t) noexcept {
  Eigen::Matrix3d R_AB;
  R_AB << t.cy * t.cp, t.cy * t.sp * t.sr - t.sy * t.cr, t.cy * t.sp * t.cr + t.sy * t.sr,  //
      t.sy * t.cp, t.sy * t.sp * t.sr + t.cy * t.cr, t.sy * t.sp * t.cr - t.cy * t.sr,      //
      -t.sp, t.cp * t.sr, t.cp * t.cr;
  return R_AB;
}

[[gnu::always_inline]] inline Eigen::Matrix3d Rotation(const PoseVector& X_AB) noexcept {
  return Rotation(SinesOf(X_AB));
}

}  // namespace teleop::kinematics::detail

#include "teleop/vehicle/noise_source.hpp"

#include <cmath>
#include <numbers>

namespace teleop::vehicle {

std::uint64_t NoiseSource::NextBits() noexcept {
  // SplitMix64 (Steele, Lea, Flood 2014): passes BigCrush, one add and three mixes per draw.
  state_ += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

double NoiseSource::Uniform() noexcept {
  // The top 53 bits fill a double's mantissa exactly.
  return static_cast<double>(NextBits() >> 11U) * 0x1.0p-53;
}

double NoiseSource::Uniform(double lo, double hi) noexcept { return lo + (hi - lo) * Uniform(); }

double NoiseSource::Gaussian() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_gaussian_;
  }
  // Box-Muller; 1 - u keeps the logarithm's argument in (0, 1].
  const double u1 = 1.0 - Uniform();
  const double u2 = Uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  spare_gaussian_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

}  // namespace teleop::vehicle

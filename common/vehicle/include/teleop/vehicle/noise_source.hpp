#pragma once
/// @file
/// A small seeded random source for the simulated sensors.
///
/// The standard library's distributions differ between implementations, so a recorded run
/// would not replay on another compiler; this source (SplitMix64 and Box-Muller) gives the
/// same numbers everywhere for the same seed. Real-time safe: no allocation, noexcept.

#include <cstdint>

namespace teleop::vehicle {

/// A deterministic stream of random numbers. Each sensor should own one (seeded
/// differently) so that adding a reading to one sensor does not shift another's noise.
class NoiseSource {
 public:
  explicit NoiseSource(std::uint64_t seed) noexcept : state_(seed) {}

  /// The next 64 random bits.
  [[nodiscard]] std::uint64_t NextBits() noexcept;
  /// Uniform in [0, 1).
  [[nodiscard]] double Uniform() noexcept;
  /// Uniform in [lo, hi).
  [[nodiscard]] double Uniform(double lo, double hi) noexcept;
  /// Standard normal (mean 0, standard deviation 1).
  [[nodiscard]] double Gaussian() noexcept;

 private:
  std::uint64_t state_;
  double spare_gaussian_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace teleop::vehicle

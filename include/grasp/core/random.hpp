#pragma once
// Seeded random numbers.
//
// Every random draw in libgrasp goes through an Rng passed in explicitly, so
// the same seed gives the same result, bit for bit, on every platform: the
// distributions here are our own (std::uniform_real_distribution and friends
// differ between standard libraries), on top of the fully specified
// std::mt19937_64 engine.
#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace grasp {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Raw 64 random bits.
  std::uint64_t NextU64() { return engine_(); }
  /// Uniform in [0, 1), 53 random bits.
  double Uniform01();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi);
  /// Uniform integer in [lo, hi] (inclusive), unbiased.
  std::int64_t UniformInt(std::int64_t lo, std::int64_t hi);
  /// Normal with the given mean and standard deviation (Box-Muller, no caching).
  double Normal(double mean = 0.0, double stddev = 1.0);
  /// A unit vector uniform on the sphere.
  Eigen::Vector3d UnitVector();

 private:
  std::mt19937_64 engine_;
};

}  // namespace grasp

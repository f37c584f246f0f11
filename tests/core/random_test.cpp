#include "grasp/core/random.hpp"

#include <gtest/gtest.h>

namespace grasp {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = a.Uniform01();
    EXPECT_EQ(x, b.Uniform01());
    if (i == 0) {
      EXPECT_NE(x, c.Uniform01());
    }
  }
}

TEST(Rng, UniformStaysInRange) {
  Rng rng(1);
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.Uniform(-2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
    const auto k = rng.UniformInt(-3, 3);
    ASSERT_GE(k, -3);
    ASSERT_LE(k, 3);
  }
}

TEST(Rng, NormalHasRequestedMoments) {
  Rng rng(7);
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal(1.5, 2.0);
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / n;
  const double var = sum_sq / n - mean * mean;
  // Standard error of the mean is 2/sqrt(n) ~ 0.0045; allow 5 of them.
  EXPECT_NEAR(mean, 1.5, 0.023);
  // The sample variance's standard error is σ² sqrt(2/n) = 0.013; 0.06 is 4.7 of them.
  EXPECT_NEAR(var, 4.0, 0.06);
}

TEST(Rng, UnitVectorIsUnitAndUnbiased) {
  Rng rng(3);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d v = rng.UnitVector();
    // normalised in double: an ulp or two of 1; 1e-12 still catches any unnormalised draw.
    ASSERT_NEAR(v.norm(), 1.0, 1e-12);
    sum += v;
  }
  // Each component has variance 1/3; 5 standard errors of the mean.
  EXPECT_LT((sum / n).cwiseAbs().maxCoeff(), 5.0 * std::sqrt(1.0 / 3.0 / n));
}

TEST(Rng, UniformIntHitsEveryValue) {
  Rng rng(11);
  int counts[6] = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 60000; ++i) ++counts[rng.UniformInt(0, 5)];
  // Binomial counts: σ = sqrt(60000 · 1/6 · 5/6) = 91; 500 is 5.5σ.
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

}  // namespace
}  // namespace grasp

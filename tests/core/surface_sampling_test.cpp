#include "grasp/core/surface_sampling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "grasp/core/error.hpp"
#include "grasp/core/thesis_objects.hpp"

namespace grasp {
namespace {

// A sampled point is a convex combination of three vertices ~0.05 m in size:
// its distance to the triangle's plane is rounding only, far below 1e-12 m.
constexpr double kOnSurfaceTolerance = 1e-12;
constexpr double kHalfMillimetre = 0.0005;

TEST(SampleSurface, PointsLieOnTheSurfaceWithTheirTriangleNormals) {
  for (const ThesisObject object : kAllThesisObjects) {
    const TriangleMesh mesh = MakeThesisObject(object).mesh;
    Rng rng(21);
    const PointCloud cloud = SampleSurface(mesh, {.num_points = 400}, rng);
    ASSERT_EQ(cloud.size(), 400u);
    ASSERT_TRUE(cloud.has_normals());
    for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
      const Eigen::Vector3d p = cloud.points.col(i);
      EXPECT_LE(DistanceToMesh(mesh, p), kOnSurfaceTolerance) << ThesisObjectName(object) << " point " << i;
      // Some triangle through the point has exactly the point's normal.
      bool normal_found = false;
      for (std::size_t t = 0; t < mesh.num_triangles() && !normal_found; ++t) {
        const auto& tri = mesh.triangles[t];
        const Eigen::Vector3d q =
            ClosestPointOnTriangle(p, mesh.vertices.col(tri[0]), mesh.vertices.col(tri[1]), mesh.vertices.col(tri[2]));
        normal_found = (q - p).norm() <= kOnSurfaceTolerance && TriangleNormal(mesh, t) == cloud.normals.col(i);
      }
      EXPECT_TRUE(normal_found) << ThesisObjectName(object) << " point " << i;
    }
  }
}

TEST(SampleSurface, SameSeedSameCloudOtherSeedOtherCloud) {
  const TriangleMesh mesh = MakeThesisObject(ThesisObject::kLBlock).mesh;
  const SurfaceSamplingOptions options{.num_points = 300, .noise = SurfaceNoise::kGaussian};
  Rng a(4), b(4), c(5);
  const PointCloud first = SampleSurface(mesh, options, a);
  const PointCloud second = SampleSurface(mesh, options, b);
  const PointCloud other = SampleSurface(mesh, options, c);
  EXPECT_TRUE(first.points == second.points);
  EXPECT_TRUE(first.normals == second.normals);
  EXPECT_FALSE(first.points == other.points);
}

TEST(SampleSurface, UniformNoiseIsBoundedAndUsesItsRange) {
  const TriangleMesh mesh = MakeThesisObject(ThesisObject::kHexNut).mesh;
  constexpr std::size_t kPoints = 5000;
  Rng clean_rng(8), noisy_rng(8);
  const PointCloud clean = SampleSurface(mesh, {.num_points = kPoints}, clean_rng);
  const PointCloud noisy = SampleSurface(
      mesh, {.num_points = kPoints, .noise = SurfaceNoise::kUniform, .uniform_half_width_m = kHalfMillimetre},
      noisy_rng);
  // Same seed: the same surface points, then the offsets.
  EXPECT_TRUE(clean.normals == noisy.normals);
  const Eigen::Matrix3Xd offsets = noisy.points - clean.points;
  // The offset is drawn in [-a, a); adding it to a coordinate ~0.03 m rounds by ~3.5e-18 m.
  constexpr double kRounding = 1e-17;
  EXPECT_LE(offsets.cwiseAbs().maxCoeff(), kHalfMillimetre + kRounding);
  // 15000 draws: the extremes come within 0.1 % of the bounds, and the mean is ~0
  // (standard error a / sqrt(3 * 15000) = 2.4e-6 m; allow 5 of them).
  EXPECT_GT(offsets.maxCoeff(), 0.999 * kHalfMillimetre);
  EXPECT_LT(offsets.minCoeff(), -0.999 * kHalfMillimetre);
  EXPECT_NEAR(offsets.mean(), 0.0, 5 * kHalfMillimetre / std::sqrt(3.0 * 3 * kPoints));
}

TEST(SampleSurface, GaussianNoiseHasTheRequestedSpread) {
  const TriangleMesh mesh = MakeThesisObject(ThesisObject::kCube).mesh;
  constexpr std::size_t kPoints = 20000;
  constexpr double kSigma = 0.0003;
  Rng clean_rng(9), noisy_rng(9);
  const PointCloud clean = SampleSurface(mesh, {.num_points = kPoints}, clean_rng);
  const PointCloud noisy = SampleSurface(
      mesh, {.num_points = kPoints, .noise = SurfaceNoise::kGaussian, .gaussian_stddev_m = kSigma}, noisy_rng);
  const Eigen::ArrayXd offsets = (noisy.points - clean.points).reshaped().array();
  const double mean = offsets.mean();
  const double stddev = std::sqrt((offsets - mean).square().mean());
  // 60000 draws: the standard error of the standard deviation is sigma / sqrt(2 n)
  // = 8.7e-7 m; allow 5 of them (and for the mean, sigma / sqrt(n) = 1.2e-6 m).
  EXPECT_NEAR(stddev, kSigma, 5 * kSigma / std::sqrt(2.0 * offsets.size()));
  EXPECT_NEAR(mean, 0.0, 5 * kSigma / std::sqrt(static_cast<double>(offsets.size())));
}

TEST(SampleSurface, AreaWeighted) {
  // The 85 x 57 mm top face of the block holds 4845 of its 21050 mm² of surface.
  const TriangleMesh mesh = MakeThesisObject(ThesisObject::kRectangularBlock).mesh;
  constexpr std::size_t kPoints = 40000;
  Rng rng(10);
  const PointCloud cloud = SampleSurface(mesh, {.num_points = kPoints}, rng);
  // A point on the top face is a weighted sum of three z = 0.040 corners: 0.040 up to rounding.
  const double top = static_cast<double>(((cloud.points.row(2).array() - 0.040).abs() < 1e-12).count());
  const double p = 4845.0 / 21050.0;
  // Binomial: standard deviation sqrt(n p (1 - p)) ~ 84 points; allow 5 of them.
  EXPECT_NEAR(top, kPoints * p, 5 * std::sqrt(kPoints * p * (1 - p)));
}

TEST(SampleSurface, UniformWithinATriangle) {
  // On one right triangle the points' mean is its centroid (1/3, 1/3) and
  // E[x^2] = 1/6 (the second moment of the unit right triangle over its area).
  TriangleMesh triangle;
  triangle.vertices.resize(3, 3);
  triangle.vertices << 0, 1, 0, 0, 0, 1, 0, 0, 0;
  triangle.triangles = {{0, 1, 2}};
  constexpr std::size_t kPoints = 100000;
  Rng rng(12);
  const PointCloud cloud = SampleSurface(triangle, {.num_points = kPoints}, rng);
  const Eigen::Vector3d mean = cloud.points.rowwise().mean();
  // x has variance 1/6 - 1/9 = 1/18: standard error sqrt(1/18 / n) = 7.5e-4; allow 5.
  const double tolerance = 5 * std::sqrt(1.0 / 18.0 / kPoints);
  EXPECT_NEAR(mean.x(), 1.0 / 3.0, tolerance);
  EXPECT_NEAR(mean.y(), 1.0 / 3.0, tolerance);
  EXPECT_EQ(mean.z(), 0.0);
  EXPECT_NEAR(cloud.points.row(0).array().square().mean(), 1.0 / 6.0, tolerance);
  EXPECT_LE((cloud.points.row(0) + cloud.points.row(1)).maxCoeff(), 1.0 + 1e-15);
  EXPECT_GE(cloud.points.minCoeff(), 0.0);
}

TEST(SampleSurface, ZeroPointsAndBadInput) {
  const TriangleMesh mesh = MakeThesisObject(ThesisObject::kCube).mesh;
  Rng rng(1);
  EXPECT_TRUE(SampleSurface(mesh, {.num_points = 0}, rng).empty());
  EXPECT_THROW(
      SampleSurface(mesh, {.num_points = 3, .noise = SurfaceNoise::kUniform, .uniform_half_width_m = -1e-3}, rng),
      InvalidArgumentError);
  EXPECT_THROW(SampleSurface(mesh,
                             {.num_points = 3,
                              .noise = SurfaceNoise::kGaussian,
                              .gaussian_stddev_m = std::numeric_limits<double>::quiet_NaN()},
                             rng),
               InvalidArgumentError);
  TriangleMesh flat;
  flat.vertices.resize(3, 3);
  flat.vertices << 0, 1, 2, 0, 0, 0, 0, 0, 0;  // collinear: zero area
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(SampleSurface(flat, {.num_points = 3}, rng), DegenerateInputError);
  TriangleMesh bad = mesh;
  bad.triangles.push_back({0, 1, 99});
  EXPECT_THROW(SampleSurface(bad, {.num_points = 3}, rng), InvalidArgumentError);
}

TEST(PointCountForDensity, RoundsAndChecks) {
  EXPECT_EQ(PointCountForDensity(0.0118, 229000.0), 2702u);  // 2702.2
  EXPECT_EQ(PointCountForDensity(1.0, 2.5), 3u);             // halves round away from zero
  EXPECT_EQ(PointCountForDensity(0.0, 1e6), 0u);
  const double nut_area = SurfaceArea(MakeThesisObject(ThesisObject::kHexNut).mesh);
  EXPECT_EQ(PointCountForDensity(nut_area, ThesisCloudDensityPerM2()), static_cast<std::size_t>(kThesisModelPoints));
  EXPECT_THROW(PointCountForDensity(-1.0, 1.0), InvalidArgumentError);
  EXPECT_THROW(PointCountForDensity(1.0, std::numeric_limits<double>::infinity()), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp

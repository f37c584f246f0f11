// Tests of the contact planner's SlabCloud (libgrasp/planner/slab_cloud.hpp):
// for random frames and slabs, the points it bins are exactly those a scan of
// the whole cloud keeps (|q_y| ≤ slab, q_z ≤ z_max, the same coordinates to
// the bit), each in the bin BinOf gives, the bins in order along x with their
// bounds; points exactly on the slab's faces are kept; and the cells it skips
// are skipped (a thin slab projects fewer cells than the grid has), so the
// comparison is one of the culling and not of a full scan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

#include <Eigen/Geometry>

#include "planner/slab_cloud.hpp"

namespace grasp {
namespace {
using internal::SlabCloud;

using Projected = std::tuple<int, double, double, double>;  // cloud index, q

// The slab's points by a scan of the whole cloud, with the projection's own arithmetic.
std::vector<Projected> BruteForce(const Eigen::Matrix3Xd& points, const Eigen::Matrix3d& R,
                                  const Eigen::Vector3d& o, double slab, double z_max) {
  std::vector<Projected> kept;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const double dx = points(0, i) - o.x(), dy = points(1, i) - o.y(), dz = points(2, i) - o.z();
    const double x = (R(0, 0) * dx + R(1, 0) * dy) + R(2, 0) * dz;
    const double y = (R(0, 1) * dx + R(1, 1) * dy) + R(2, 1) * dz;
    const double z = (R(0, 2) * dx + R(1, 2) * dy) + R(2, 2) * dz;
    if (std::abs(y) <= slab && z <= z_max) kept.emplace_back(static_cast<int>(i), x, y, z);
  }
  return kept;
}

// Checks the binned points against the scan and the bins' layout; returns the number of points.
std::size_t ExpectMatchesScan(const SlabCloud& cloud, const Eigen::Matrix3Xd& points, const Eigen::Matrix3d& R,
                              const Eigen::Vector3d& o, double slab, double z_max) {
  std::vector<Projected> binned;
  double previous_hi = -std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < cloud.bins(); ++b) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, z = lo;
    for (std::size_t k = cloud.begin(b); k < cloud.end(b); ++k) {
      const SlabCloud::Point& q = cloud.point(k);
      binned.emplace_back(q.index, q.x, q.y, q.z);
      EXPECT_EQ(cloud.BinOf(q.x), b) << "point " << q.index;
      lo = std::min(lo, q.x);
      hi = std::max(hi, q.x);
      z = std::min(z, q.z);
    }
    if (cloud.begin(b) == cloud.end(b)) continue;
    EXPECT_EQ(cloud.lo_x(b), lo);
    EXPECT_EQ(cloud.hi_x(b), hi);
    EXPECT_EQ(cloud.min_z(b), z);
    EXPECT_LE(previous_hi, lo) << "bin " << b;
    previous_hi = hi;
  }
  EXPECT_EQ(cloud.end(cloud.bins() - 1), cloud.size());
  std::sort(binned.begin(), binned.end());
  const std::vector<Projected> expected = BruteForce(points, R, o, slab, z_max);
  EXPECT_EQ(binned, expected);
  return expected.size();
}

// A bowl-like cloud: a noisy hemisphere shell of radius 8 cm, inside and out.
Eigen::Matrix3Xd Shell(int n, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::Matrix3Xd points(3, n);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d d(normal(rng), normal(rng), -std::abs(normal(rng)));
    d.normalize();
    points.col(i) = Eigen::Vector3d(0.3, -0.1, 0.09) + (unit(rng) < 0.5 ? 0.08 : 0.075) * d;
  }
  return points;
}

TEST(SlabCloudTest, BinsExactlyTheSlabOfAScanForRandomFrames) {
  std::mt19937 rng(7);
  const Eigen::Matrix3Xd points = Shell(4000, rng);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const double cell_m : {0.004, 0.0107, 0.05}) {
    SlabCloud cloud(points, cell_m);
    std::size_t skipped = 0;
    for (int trial = 0; trial < 40; ++trial) {
      const Eigen::Matrix3d R =
          Eigen::Quaterniond(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5).normalized().matrix();
      const Eigen::Vector3d origin = points.col(static_cast<Eigen::Index>(unit(rng) * 3999.0));
      const double slab = 0.005 + 0.06 * unit(rng);
      const double z_max = -0.05 + 0.1 * unit(rng);
      cloud.Build(R, origin, slab, z_max);
      const std::size_t n = ExpectMatchesScan(cloud, points, R, origin, slab, z_max);
      EXPECT_GE(cloud.size(), n);
      if (cloud.projected_cells() < cloud.cells()) ++skipped;
    }
    // Slabs a few millimetres thick through a 16 cm shell skip cells; otherwise nothing above was culled.
    EXPECT_GT(skipped, 20u) << "cell " << cell_m;
  }
}

TEST(SlabCloudTest, KeepsPointsOnTheSlabsFacesAndCellEdges) {
  // A 1 cm lattice, cells of 1 cm: many points lie exactly on the faces |q_y| = slab, q_z = z_max and
  // on the cells' boundaries.
  Eigen::Matrix3Xd points(3, 11 * 11 * 11);
  int k = 0;
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) {
      for (int l = 0; l <= 10; ++l) points.col(k++) = 0.01 * Eigen::Vector3d(i, j, l);
    }
  }
  SlabCloud cloud(points, 0.01);
  const Eigen::Vector3d origin(0.05, 0.05, 0.05);
  cloud.Build(Eigen::Matrix3d::Identity(), origin, 0.02, 0.01);
  // y ∈ {0.03 … 0.07} (5 values, up to rounding of 0.01·j − 0.05), z ≤ 0.06: all x.
  const std::size_t n = ExpectMatchesScan(cloud, points, Eigen::Matrix3d::Identity(), origin, 0.02, 0.01);
  EXPECT_GE(n, 11u * 3u * 6u);
  EXPECT_LT(cloud.projected_cells(), cloud.cells());
  // A quarter turn about x_W: the slab is across z_W.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5 * 3.141592653589793, Eigen::Vector3d::UnitX()).matrix();
  cloud.Build(R, origin, 0.0, 0.0);
  ExpectMatchesScan(cloud, points, R, origin, 0.0, 0.0);
}

TEST(SlabCloudTest, EmptySlabAndDegenerateCells) {
  std::mt19937 rng(3);
  const Eigen::Matrix3Xd points = Shell(500, rng);
  for (const double cell_m : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), 1e-9, 10.0}) {
    SlabCloud cloud(points, cell_m);
    const Eigen::Vector3d far(5.0, 5.0, 5.0);  // the slab misses the cloud
    cloud.Build(Eigen::Matrix3d::Identity(), far, 0.01, 1.0);
    EXPECT_EQ(cloud.size(), 0u);
    EXPECT_EQ(cloud.bins(), 1u);
    EXPECT_EQ(cloud.begin(0), cloud.end(0));
    const Eigen::Vector3d centre = points.col(0);
    cloud.Build(Eigen::Matrix3d::Identity(), centre, 0.02, 0.0);
    ExpectMatchesScan(cloud, points, Eigen::Matrix3d::Identity(), centre, 0.02, 0.0);
  }
  SlabCloud none(Eigen::Matrix3Xd(3, 0), 0.01);
  none.Build(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 0.01, 0.0);
  EXPECT_EQ(none.size(), 0u);
  EXPECT_EQ(none.cells(), 0u);
}

}  // namespace
}  // namespace grasp

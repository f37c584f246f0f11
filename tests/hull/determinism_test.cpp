// The hull depends on its input only, bit for bit: not on what the process
// computed or allocated before (convex_hull.hpp promises it). Exactly
// coplanar points are where CGAL's quickhull used to show the process's
// history (its horizon walk started at the lowest vertex address; see
// cgal_hull.cpp), so the clouds here have exactly coplanar faces, and one
// has the scan noise of the thesis's clouds.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "grasp/core/random.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "hull/hull_internal.hpp"
#include "hull_test_clouds.hpp"
#include "hull_test_util.hpp"

namespace grasp {
namespace {


void ExpectSameHull(const ConvexHull& a, const ConvexHull& b, const std::string& what) {
  SCOPED_TRACE(what);
  test::ExpectIdenticalHulls(a, b);
}

// Allocations of many sizes, every other one freed: later allocations land at
// other addresses than before.
std::vector<std::vector<char>> ChurnTheHeap(int seed) {
  std::vector<std::vector<char>> blocks;
  for (int i = 0; i < 400; ++i) blocks.emplace_back(static_cast<std::size_t>((37 * i + seed) % 4093 + 1), 'x');
  for (std::size_t i = 0; i < blocks.size(); i += 2) blocks[i] = std::vector<char>();
  return blocks;
}

TEST(HullDeterminism, SameInputSameHullWhateverRanBefore) {
  Rng rng(5);
  test::SurfaceSampling sampling;
  sampling.face_points = 2700;
  sampling.noise = 0.0005;  // the thesis's ±0.5 mm scan noise
  const Eigen::Matrix3Xd noisy = test::SamplePrismSurface(test::BoxPrism(0.085, 0.057, 0.040), sampling, rng);
  const Eigen::Matrix3Xd grid = test::GridBoxSurface(17, 11, 8, 0.005);
  const Eigen::Matrix3Xd fine_grid = test::GridBoxSurface(100, 80, 60, 0.001);  // 38k points > 20k: the prefilter runs
  const Eigen::Matrix3Xd other = test::SamplePrismSurface(test::RegularPrism(6, 0.03, 0.028), sampling, rng);

  HullOptions qhull;
  qhull.backend = HullBackend::kQhull;
  const ConvexHull grid_first = ComputeConvexHull(grid);
  const ConvexHull fine_first = ComputeConvexHull(fine_grid);
  const ConvexHull noisy_first = ComputeConvexHull(noisy);
  const ConvexHull grid_qhull_first = ComputeConvexHull(grid, qhull);

  for (int round = 0; round < 4; ++round) {
    // Other work in between, and the hulls again in another order each round.
    const auto churn = ChurnTheHeap(round);
    (void)ComputeConvexHull(other);
    std::vector<ConvexHull> keep_alive;  // CGAL's next blocks land elsewhere while these live
    keep_alive.push_back(ComputeConvexHull(test::GridBoxSurface(9 + round, 7, 5, 0.004)));
    const std::string r = "round " + std::to_string(round);
    if (round % 2 == 0) {
      ExpectSameHull(grid_first, ComputeConvexHull(grid), "grid, " + r);
      ExpectSameHull(noisy_first, ComputeConvexHull(noisy), "noisy, " + r);
      ExpectSameHull(fine_first, ComputeConvexHull(fine_grid), "fine grid, " + r);
    } else {
      ExpectSameHull(fine_first, ComputeConvexHull(fine_grid), "fine grid, " + r);
      ExpectSameHull(noisy_first, ComputeConvexHull(noisy), "noisy, " + r);
      ExpectSameHull(grid_first, ComputeConvexHull(grid), "grid, " + r);
    }
    ExpectSameHull(grid_qhull_first, ComputeConvexHull(grid, qhull), "grid with Qhull, " + r);
  }
  // The grid box is what it should be: 6 facets, its exact area.
  EXPECT_EQ(grid_first.facets.size(), 6u);
  const double a = 17 * 0.005, b = 11 * 0.005, c = 8 * 0.005;
  EXPECT_NEAR(grid_first.area, 2 * (a * b + b * c + a * c), 1e-15);  // sums of exact rectangles: rounding only
}

// The raw CGAL triangulation (before merging) of exactly coplanar points is
// the place the history showed: compare it directly, after the heap changed.
TEST(HullDeterminism, CgalTriangulationOfCoplanarFacesIsReproducible) {
  const Eigen::Matrix3Xd grid = test::GridBoxSurface(12, 9, 6, 0.005);
  const internal::HullTriangles first = internal::CgalConvexHull(grid);
  for (int round = 0; round < 6; ++round) {
    const auto churn = ChurnTheHeap(100 + round);
    const internal::HullTriangles other = internal::CgalConvexHull(test::GridBoxSurface(5 + round, 4, 3, 0.01));
    const internal::HullTriangles again = internal::CgalConvexHull(grid);
    EXPECT_EQ(again.triangles, first.triangles) << "round " << round;
    EXPECT_EQ(again.vertex_indices, first.vertex_indices) << "round " << round;
    EXPECT_FALSE(other.triangles.empty());
  }
}

}  // namespace
}  // namespace grasp

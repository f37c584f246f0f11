// Our quickhull (libgrasp/hull/quickhull.cpp) against CGAL's convex_hull_3,
// the independent method: the same triangles where the triangulation is
// unique (no four points coplanar), and on exactly coplanar and duplicated
// points the same solid, closed and convex, with no point outside, exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "grasp/core/random.hpp"
#include "hull/hull_internal.hpp"
#include "hull_test_clouds.hpp"

namespace grasp {
namespace {

const double* Col(const Eigen::Matrix3Xd& points, int i) { return points.data() + 3 * static_cast<std::ptrdiff_t>(i); }

// Signed tetrahedra from a hull vertex (not from the origin: a cloud far from
// the origin would lose the volume to cancellation).
double Volume(const Eigen::Matrix3Xd& points, const internal::HullTriangles& hull) {
  const Eigen::Vector3d o = points.col(hull.triangles.front()[0]);
  double volume6 = 0.0;
  for (const auto& t : hull.triangles) {
    volume6 += (points.col(t[0]) - o).dot((points.col(t[1]) - o).cross(points.col(t[2]) - o));
  }
  return volume6 / 6.0;
}

// A closed, outward, convex triangulation of the cloud's hull, checked
// exactly: every directed edge has its reverse in another triangle, every
// triangle has positive area, and no cloud point is strictly outside any
// triangle's plane (so no hull vertex is missing and no triangle folds in).
void ExpectExactHullOf(const Eigen::Matrix3Xd& points, const internal::HullTriangles& hull, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_GE(hull.triangles.size(), 4u);
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : hull.triangles) {
    for (int i = 0; i < 3; ++i) ++edges[{t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>((i + 1) % 3)]}];
    const Eigen::Vector3d a = points.col(t[0]);
    EXPECT_GT((points.col(t[1]) - a).cross(points.col(t[2]) - a).norm(), 0.0);
  }
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1) << "edge " << edge.first << " → " << edge.second;
    EXPECT_EQ(edges.count({edge.second, edge.first}), 1u) << "edge " << edge.first << " → " << edge.second;
  }
  int outside = 0;
  for (const auto& t : hull.triangles) {
    for (int p = 0; p < points.cols(); ++p) {
      outside += internal::ExactOrientation(Col(points, t[0]), Col(points, t[1]), Col(points, t[2]), Col(points, p)) > 0;
    }
  }
  EXPECT_EQ(outside, 0);
  EXPECT_GT(Volume(points, hull), 0.0);
}


TEST(QuickHull, SideTestsAgreeWithTheExactPredicateOnNearlyCoplanarPoints) {
  // Points within a few ulps of the plane of a, b, c, where the double
  // determinant's sign is wrong about as often as right: both filters must
  // hand those to the exact predicate. StrictlyAbove bounds each test on its
  // own; StrictlyAboveInBox (QuickHull's test on clouds of ordinary
  // coordinates) has one bound per plane from a box that holds the points,
  // here from just enclosing the four to a thousand times larger (a looser
  // bound, more exact calls). Also points exactly on the plane (grid points).
  Rng rng(11);
  const int trials = 20000;
  int above = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::Vector3d a(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
    const Eigen::Vector3d b(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
    const Eigen::Vector3d c(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1));
    const double s = rng.Uniform(-2.0, 2.0), t = rng.Uniform(-2.0, 2.0);
    Eigen::Vector3d p = a + s * (b - a) + t * (c - a);
    const double nudge = trial % 3 == 0 ? 0.0 : std::ldexp(rng.Uniform(-4.0, 4.0), -52) * p.norm();
    p += nudge * (b - a).cross(c - a).normalized();
    Eigen::Matrix<double, 3, 4> four;
    four << a, b, c, p;
    const Eigen::Vector3d extent =
        (four.rowwise().maxCoeff() - four.rowwise().minCoeff()) * (trial % 2 == 0 ? 1.0 : rng.Uniform(1.0, 1000.0));
    const bool exact = internal::ExactOrientation(a.data(), b.data(), c.data(), p.data()) > 0;
    EXPECT_EQ(internal::StrictlyAbove(a.data(), b.data(), c.data(), p.data()), exact) << "trial " << trial;
    EXPECT_EQ(internal::StrictlyAboveInBox(a.data(), b.data(), c.data(), p.data(), extent), exact) << "trial " << trial;
    above += exact;
  }
  // Both answers occur (the test is not all one side).
  EXPECT_GT(above, 2000);
  EXPECT_LT(above, trials - 2000);
  // Exactly coplanar grid points: never above.
  const Eigen::Vector3d a(0.0, 0.0, 0.1), b(0.3, 0.0, 0.1), c(0.0, 0.7, 0.1), q(0.1, 0.9, 0.1);
  const Eigen::Vector3d box(0.3, 0.9, 0.0);
  EXPECT_FALSE(internal::StrictlyAbove(a.data(), b.data(), c.data(), q.data()));
  EXPECT_FALSE(internal::StrictlyAbove(a.data(), c.data(), b.data(), q.data()));
  EXPECT_FALSE(internal::StrictlyAboveInBox(a.data(), b.data(), c.data(), q.data(), box));
  EXPECT_FALSE(internal::StrictlyAboveInBox(a.data(), c.data(), b.data(), q.data(), box));
}

TEST(QuickHull, GivesCgalsTrianglesOnCloudsInGeneralPosition) {
  // Noisy prism surfaces (the planner's clouds), a ball and a Gaussian blob:
  // no four points coplanar, so the hull's triangulation is unique.
  Rng rng(5);
  std::vector<std::pair<std::string, Eigen::Matrix3Xd>> clouds;
  for (const int n : {10, 100, 2700, 20000}) {
    test::SurfaceSampling sampling;
    sampling.face_points = n;
    sampling.noise = 0.0005;
    clouds.emplace_back("noisy box " + std::to_string(n),
                        test::SamplePrismSurface(test::BoxPrism(0.08, 0.05, 0.03), sampling, rng));
    clouds.emplace_back("noisy hex prism " + std::to_string(n),
                        test::SamplePrismSurface(test::RegularPrism(6, 0.03, 0.02), sampling, rng));
    Eigen::Matrix3Xd ball(3, n), blob(3, n);
    for (int i = 0; i < n; ++i) {
      ball.col(i) = 0.05 * rng.UnitVector() + Eigen::Vector3d(0.3, -0.2, 0.1);
      blob.col(i) = Eigen::Vector3d(rng.Normal(0.0, 0.02), rng.Normal(0.0, 0.01), rng.Normal(0.5, 0.03));
    }
    clouds.emplace_back("sphere " + std::to_string(n), ball);
    clouds.emplace_back("blob " + std::to_string(n), blob);
    // Millimetre features 1 km from the origin (a cloud in a site's frame).
    clouds.emplace_back("blob 1 km away " + std::to_string(n), (0.05 * blob).colwise() + Eigen::Vector3d(1000.0, -800.0, 600.0));
    if (n <= 2700) {
      // Coordinates outside [2⁻²⁰⁰, 2²⁰⁰], where QuickHull bounds each test
      // on its own (the products could underflow): tiny, huge, and ordinary
      // ones with one coordinate of 1e-300.
      clouds.emplace_back("blob at 1e-70 m " + std::to_string(n), 1e-70 * blob);
      clouds.emplace_back("blob at 1e65 m " + std::to_string(n), 1e65 * blob);
      Eigen::Matrix3Xd nearly_zero = blob;
      nearly_zero(0, n / 2) = 1e-300;
      clouds.emplace_back("blob with a coordinate of 1e-300 " + std::to_string(n), nearly_zero);
    }
  }
  for (const auto& [name, points] : clouds) {
    const internal::HullTriangles ours = internal::QuickHull(points);
    const internal::HullTriangles cgal = internal::CgalConvexHull(points);
    EXPECT_EQ(ours.triangles, cgal.triangles) << name;
    EXPECT_EQ(ours.vertex_indices, cgal.vertex_indices) << name;
    if (points.cols() <= 2700) ExpectExactHullOf(points, ours, name);
  }
}

TEST(QuickHull, IsTheExactHullOfCoplanarCollinearAndRepeatedPoints) {
  std::vector<std::pair<std::string, Eigen::Matrix3Xd>> clouds;
  clouds.emplace_back("grid box", test::GridBoxSurface(12, 9, 6, 0.005));
  clouds.emplace_back("thin grid slab", test::GridBoxSurface(20, 15, 1, 0.002));
  // The grid box with every point twice (the second time in reverse order).
  const Eigen::Matrix3Xd grid = test::GridBoxSurface(6, 5, 4, 0.01);
  Eigen::Matrix3Xd repeated(3, 2 * grid.cols());
  repeated << grid, grid.rowwise().reverse();
  clouds.emplace_back("grid box, every point twice", repeated);
  // A cube sampled exactly on its faces (coordinates exact binary fractions),
  // plus points exactly on its edges.
  Rng rng(3);
  Eigen::Matrix3Xd cube(3, 3000);
  for (int i = 0; i < cube.cols(); ++i) {
    Eigen::Vector3d p(std::ldexp(std::floor(rng.Uniform(0.0, 1024.0)), -10), std::ldexp(std::floor(rng.Uniform(0.0, 1024.0)), -10),
                      std::ldexp(std::floor(rng.Uniform(0.0, 1024.0)), -10));
    p[i % 3] = (i / 3) % 2;            // on a face
    if (i % 7 == 0) p[(i + 1) % 3] = 0.0;  // on an edge
    cube.col(i) = 0.1 * p;
  }
  clouds.emplace_back("cube faces and edges", cube);
  // Four points only (a tetrahedron), in both orientations.
  Eigen::Matrix3Xd tetra(3, 4);
  tetra << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1;
  clouds.emplace_back("tetrahedron", tetra);
  Eigen::Matrix3Xd mirrored = tetra;
  mirrored.row(0) *= -1.0;  // the other orientation of the initial simplex
  clouds.emplace_back("tetrahedron, mirrored", mirrored);
  clouds.emplace_back("tetrahedron, points in reverse order", tetra.rowwise().reverse());
  for (const auto& [name, points] : clouds) {
    const internal::HullTriangles ours = internal::QuickHull(points);
    const internal::HullTriangles cgal = internal::CgalConvexHull(points);
    ExpectExactHullOf(points, ours, name);
    EXPECT_NEAR(Volume(points, ours), Volume(points, cgal), 1e-12 * std::abs(Volume(points, cgal))) << name;
    // Every extreme point is a vertex of both (the corners of a box are; CGAL's
    // vertex set is checked the same way).
    const std::set<int> ours_v(ours.vertex_indices.begin(), ours.vertex_indices.end());
    for (const int v : cgal.vertex_indices) {
      // A CGAL vertex that we do not have is a non-extreme point on a face or
      // an edge: it must lie on one of our triangles' planes.
      if (ours_v.count(v) != 0) continue;
      bool on_a_plane = false;
      for (const auto& t : ours.triangles) {
        on_a_plane |= internal::ExactOrientation(Col(points, t[0]), Col(points, t[1]), Col(points, t[2]), Col(points, v)) == 0;
      }
      EXPECT_TRUE(on_a_plane) << name << ": CGAL vertex " << v;
    }
  }
}

TEST(QuickHull, DependsOnTheCloudOnly) {
  Rng rng(8);
  test::SurfaceSampling sampling;
  sampling.face_points = 3000;
  sampling.noise = 0.0005;
  const Eigen::Matrix3Xd cloud = test::SamplePrismSurface(test::BoxPrism(0.06, 0.04, 0.03), sampling, rng);
  const internal::HullTriangles first = internal::QuickHull(cloud);
  const internal::HullTriangles grid_first = internal::QuickHull(test::GridBoxSurface(12, 9, 6, 0.005));
  for (int round = 0; round < 3; ++round) {
    EXPECT_EQ(internal::QuickHull(cloud).triangles, first.triangles);
    EXPECT_EQ(internal::QuickHull(test::GridBoxSurface(12, 9, 6, 0.005)).triangles, grid_first.triangles);
  }
}

}  // namespace
}  // namespace grasp

// grasp::hull on shapes with known answers, properties every merged hull must
// have, invariances, the height filter, degenerate input and options.
#include "grasp/hull/convex_hull.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "common/eigen_expect.hpp"
#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "hull_test_clouds.hpp"
#include "hull_test_util.hpp"

using grasp::testing::ExactlyEqual;
using grasp::testing::ThrownMessage;
using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

using test::kDeg;
using test::kMm;
using test::kMm2;
using test::kMm3;
using ::testing::AnyOf;
using ::testing::HasSubstr;
using ::testing::Not;

// Coordinates are exact to ~1e-16 relative; sums over a few thousand terms
// lose a few more digits. Quantities of exact shapes must match to 1e-9
// relative (areas, volumes) or 1e-9 rad (normals); lengths to 1e-12 m.
constexpr double kExactRelative = 1e-9;
constexpr double kExactAngle = 1e-9;    // [rad]
constexpr double kExactLength = 1e-12;  // [m]
// The merging's roundoff slack (1e-12 of the cloud size, hull_internal.hpp)
// plus rounding of the plane's offset: what "within the allowance" may exceed.
constexpr double kPlaneSlack = 1e-10;  // [m]

const Eigen::Vector3d kAxes[6] = {Eigen::Vector3d::UnitX(),  -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                  -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),  -Eigen::Vector3d::UnitZ()};

// ---------------------------------------------------------------------------
// (6-4 … 6-11): area and centroid of one polygon by its fan triangles.

TEST(FanAreaCentroid, RightTriangleByHand) {
  // Legs 2 mm and 1 mm: area 1 mm², centroid at the mean of the corners.
  const auto fan = FanAreaCentroid({{0, 0, 0}, {2 * kMm, 0, 0}, {0, 1 * kMm, 0}});
  EXPECT_NEAR(fan.area, 1.0 * kMm2, kExactRelative * kMm2);
  EXPECT_NEAR((fan.centroid - Eigen::Vector3d(2.0 / 3.0 * kMm, 1.0 / 3.0 * kMm, 0)).norm(), 0.0, kExactLength);
}

TEST(FanAreaCentroid, TrapezoidByHand) {
  // (0,0) (4,0) (3,2) (1,2) mm: area (4 + 2)/2 · 2 = 6 mm²; by symmetry
  // x = 2 mm; y = h (b + 2a) / (3 (a + b)) = 2 · 8 / 18 = 8/9 mm. The two fan
  // triangles are (p1, p2, p3): 4 mm² at (7/3, 2/3) and (p1, p3, p4): 2 mm²
  // at (4/3, 4/3), which (6-10) combines to the same point.
  const double z = 0.01;
  const auto fan = FanAreaCentroid({{0, 0, z}, {4 * kMm, 0, z}, {3 * kMm, 2 * kMm, z}, {1 * kMm, 2 * kMm, z}});
  EXPECT_NEAR(fan.area, 6.0 * kMm2, kExactRelative * kMm2);
  EXPECT_NEAR((fan.centroid - Eigen::Vector3d(2 * kMm, 8.0 / 9.0 * kMm, z)).norm(), 0.0, kExactLength);
}

TEST(FanAreaCentroid, RegularHexagonTiltedInSpace) {
  const double side = 20 * kMm;
  const Eigen::Isometry3d X =
      Eigen::Translation3d(0.1, -0.05, 0.3) * Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized());
  std::vector<Eigen::Vector3d> hexagon;
  for (int i = 0; i < 6; ++i) {
    const double angle = std::numbers::pi / 3.0 * i;
    hexagon.push_back(X * Eigen::Vector3d(side * std::cos(angle), side * std::sin(angle), 0));
  }
  const auto fan = FanAreaCentroid(hexagon);
  EXPECT_NEAR(fan.area, 1.5 * std::sqrt(3.0) * side * side, kExactRelative * side * side);
  EXPECT_NEAR((fan.centroid - X.translation()).norm(), 0.0, kExactLength);
}

TEST(FanAreaCentroid, ZeroAreaGivesTheMeanOfTheVertices) {
  const auto fan = FanAreaCentroid({{0, 0, 0}, {1, 0, 0}, {3, 0, 0}});
  EXPECT_EQ(fan.area, 0.0);
  EXPECT_NEAR((fan.centroid - Eigen::Vector3d(4.0 / 3.0, 0, 0)).norm(), 0.0, kExactLength);
}

TEST(FanAreaCentroid, RejectsFewerThanThreeVertices) {
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] {
        (void)FanAreaCentroid({{0, 0, 0}, {1, 0, 0}});
      },
      "polygon has 2 vertices; expected at least 3"));
}

// ---------------------------------------------------------------------------
// Analytic shapes. Edge points at spacing 2 mm with the corners included make
// the hull exactly the shape's convex hull, so every quantity is exact.

void ExpectExactBox(const ConvexHull& hull, const Eigen::Vector3d& size, const Eigen::Isometry3d& X) {
  ASSERT_EQ(hull.facets.size(), 6u);
  const Eigen::Vector3d centre = X * Eigen::Vector3d(0, 0, 0.5 * size.z());
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d normal = X.linear() * kAxes[k];
    const HullFacet* facet = test::FacetClosestTo(hull, normal);
    ASSERT_NE(facet, nullptr);
    const int axis = k / 2;
    const double face_area = size[(axis + 1) % 3] * size[(axis + 2) % 3];
    EXPECT_LT(test::AngleBetween(facet->normal, normal), kExactAngle) << "face " << k;
    EXPECT_NEAR(facet->area, face_area, kExactRelative * face_area) << "face " << k;
    EXPECT_EQ(facet->vertices.size(), 4u) << "collinear edge points are not corners";
    // The plane N·x + D = 0 is the face's plane, half a size from the centre.
    EXPECT_NEAR(facet->normal.dot(centre) + facet->offset, -0.5 * size[axis], kExactLength) << "face " << k;
    // (6-10): a rectangle's centroid is its centre.
    EXPECT_NEAR((facet->centroid - (centre + 0.5 * size[axis] * normal)).norm(), 0.0, kExactLength);
  }
  const double area = 2.0 * (size.x() * size.y() + size.y() * size.z() + size.z() * size.x());
  EXPECT_NEAR(hull.area, area, kExactRelative * area);  // (6-12)
  EXPECT_NEAR(hull.volume, size.prod(), kExactRelative * size.prod());
  EXPECT_NEAR((hull.surface_centroid - centre).norm(), 0.0, kExactLength);  // (6-13)
  EXPECT_NEAR((hull.solid_centroid - centre).norm(), 0.0, kExactLength);
  // The polygons' corners are the box's 8 corners.
  std::set<std::array<double, 3>> corners;
  for (const auto& facet : hull.facets) {
    for (const auto& v : facet.vertices) corners.insert({v.x(), v.y(), v.z()});
  }
  EXPECT_EQ(corners.size(), 8u);
}

TEST(ConvexHullBox, ThesisBlockHasSixFacetsWithExactNormalsAreasAndCentroids) {
  Rng rng(11);
  const Eigen::Vector3d size(85 * kMm, 57 * kMm, 40 * kMm);  // §8.2 rectangular block
  const auto points = test::SamplePrismSurface(test::BoxPrism(size.x(), size.y(), size.z()),
                                               {.face_points = 3000, .edge_spacing = 2 * kMm}, rng);
  const ConvexHull hull = ComputeConvexHull(points, test::NoFilter());
  EXPECT_TRUE(hull.points == points) << "the hull keeps exactly the points given, in order";
  ExpectExactBox(hull, size, Eigen::Isometry3d::Identity());
}

TEST(ConvexHullBox, ThesisCubeHasSixFacets) {
  Rng rng(12);
  const double side = 50.5 * kMm;  // §8.2 cube
  const auto points =
      test::SamplePrismSurface(test::BoxPrism(side, side, side), {.face_points = 2000, .edge_spacing = 2 * kMm}, rng);
  ExpectExactBox(ComputeConvexHull(points, test::NoFilter()), Eigen::Vector3d::Constant(side),
                 Eigen::Isometry3d::Identity());
}

TEST(ConvexHullBox, TiltedBoxFollowsTheRotation) {
  Rng rng(13);
  const Eigen::Vector3d size(85 * kMm, 57 * kMm, 40 * kMm);
  const Eigen::Isometry3d X =
      Eigen::Translation3d(0.12, -0.31, 0.25) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  const auto points = test::Transformed(test::SamplePrismSurface(test::BoxPrism(size.x(), size.y(), size.z()),
                                                                 {.face_points = 3000, .edge_spacing = 2 * kMm}, rng),
                                        X);
  ExpectExactBox(ComputeConvexHull(points, test::NoFilter()), size, X);
}

TEST(ConvexHullBox, CornerGapsCutKnownTetrahedra) {
  // Points only on the edges, starting g/2 from every corner (no face points,
  // which could fall into the cut-off corners): each corner loses the
  // tetrahedron with legs g/2, so the volume drops by 8 (g/2)³/6 = g³/6, and
  // each face becomes an octagon of area A − 4 (g/2)²/2 = A − g²/2. The
  // corner triangles (side (g/2)√2, area √3 g²/8, normal along a diagonal)
  // have all their vertices within g/2 = 0.5 mm of three face planes, so the
  // allowance lets a face take them in: each face is then its octagon plus
  // the projections (g²/8 each, at most four) of the corners it took, its
  // normal tilted by at most 4 √3 g²/8 · sin 54.7° / A (the corners' share of
  // its vector area), and the hull has exactly the six faces.
  Rng rng(14);
  const double g = 1 * kMm;
  const Eigen::Vector3d size(85 * kMm, 57 * kMm, 40 * kMm);
  const auto points = test::SamplePrismSurface(test::BoxPrism(size.x(), size.y(), size.z()),
                                               {.face_points = 0, .edge_spacing = g, .corner_gap = g / 2}, rng);
  const ConvexHull hull = ComputeConvexHull(points, test::NoFilter());
  ASSERT_EQ(hull.facets.size(), 6u);
  const Eigen::Vector3d centre(0, 0, 0.5 * size.z());
  double total = 0.0;
  for (int k = 0; k < 6; ++k) {
    const HullFacet* facet = test::FacetClosestTo(hull, kAxes[k]);
    const int axis = k / 2;
    const double face = size[(axis + 1) % 3] * size[(axis + 2) % 3];
    const double octagon = face - g * g / 2;
    const double tilt = 4 * std::sqrt(3.0) * g * g / 8 * std::sin(54.7356 * kDeg) / face;
    EXPECT_LT(test::AngleBetween(facet->normal, kAxes[k]), tilt + kExactAngle) << "face " << k;
    // A corner it took projects onto the box's corner, so its two octagon
    // vertices there fall in line and drop out (4 … 8 vertices). That corner
    // vertex sits g/2 off the plane, which tilts the fan triangles through
    // it by at most atan((g/2) / 40 mm) and grows their area by under 1e-4.
    EXPECT_GE(facet->area, octagon * (1 - kExactRelative)) << "face " << k;
    EXPECT_LE(facet->area, (octagon + 4 * g * g / 8) * (1 + 1e-4)) << "face " << k;
    EXPECT_GE(facet->vertices.size(), 4u) << "face " << k;
    EXPECT_LE(facet->vertices.size(), 8u) << "face " << k;
    total += facet->area;
  }
  // Each corner is taken by one face: the six add up to the six octagons plus
  // the eight corners' projections onto the faces that took them.
  const double octagons = 2 * (size.x() * size.y() + size.y() * size.z() + size.z() * size.x()) - 3 * g * g;
  EXPECT_NEAR(total, octagons + 8 * g * g / 8, 1e-4 * octagons);
  EXPECT_NEAR(hull.volume, size.prod() - g * g * g / 6, kExactRelative * size.prod());
  EXPECT_NEAR((hull.solid_centroid - centre).norm(), 0.0, kExactLength);
  // The surface centroid (6-13) moves because facet centroids are fan
  // centroids of vertices up to g/2 off their planes (at most g/2 each), and
  // the corners' projections (8 x g²/8) are shared unevenly.
  EXPECT_LT((hull.surface_centroid - centre).norm(), g / 2 + g * g * size.norm() / total);
}

TEST(ConvexHullPrism, HexagonalPrismHasEightFacets) {
  Rng rng(15);
  const double radius = 29 * kMm;  // side = circumradius; 50 mm across the flats
  const double height = 20 * kMm;
  const auto points = test::SamplePrismSurface(test::RegularPrism(6, radius, height),
                                               {.face_points = 3000, .edge_spacing = 2 * kMm}, rng);
  const ConvexHull hull = ComputeConvexHull(points, test::NoFilter());
  ASSERT_EQ(hull.facets.size(), 8u);
  const double cap = 1.5 * std::sqrt(3.0) * radius * radius;
  for (const Eigen::Vector3d& normal : {kAxes[4], kAxes[5]}) {
    const HullFacet* facet = test::FacetClosestTo(hull, normal);
    EXPECT_LT(test::AngleBetween(facet->normal, normal), kExactAngle);
    EXPECT_NEAR(facet->area, cap, kExactRelative * cap);
    EXPECT_EQ(facet->vertices.size(), 6u);
  }
  for (int i = 0; i < 6; ++i) {
    const double angle = std::numbers::pi / 6.0 + std::numbers::pi / 3.0 * i;  // edge i's outward normal
    const Eigen::Vector3d normal(std::cos(angle), std::sin(angle), 0);
    const HullFacet* facet = test::FacetClosestTo(hull, normal);
    EXPECT_LT(test::AngleBetween(facet->normal, normal), kExactAngle) << "side " << i;
    EXPECT_NEAR(facet->area, radius * height, kExactRelative * radius * height) << "side " << i;
    EXPECT_EQ(facet->vertices.size(), 4u) << "side " << i;
  }
  EXPECT_NEAR(hull.volume, cap * height, kExactRelative * cap * height);
  EXPECT_NEAR((hull.solid_centroid - Eigen::Vector3d(0, 0, height / 2)).norm(), 0.0, kExactLength);
  EXPECT_NEAR((hull.surface_centroid - Eigen::Vector3d(0, 0, height / 2)).norm(), 0.0, kExactLength);
}

TEST(ConvexHullPrism, LBlockHullIsThePentagonalPrismAndItsCentroidsDiffer) {
  // An L of outer 60 x 40 mm, arms 15 mm wide, 25 mm deep. Its hull is the
  // prism over the pentagon (0,0) (60,0) (60,15) (15,40) (0,40): the notch is
  // bridged by one slanted face. That prism is not centrally symmetric, so the
  // thesis's p_COM (6-13), the area-weighted centroid of its surface, is not
  // the centre of mass of the solid: both are computed here by hand.
  Rng rng(16);
  const double depth = 25 * kMm;
  const test::Prism l_block = test::LPrism(60 * kMm, 40 * kMm, 15 * kMm, depth);
  const auto points = test::SamplePrismSurface(l_block, {.face_points = 3000, .edge_spacing = 2 * kMm}, rng);
  const ConvexHull hull = ComputeConvexHull(points, test::NoFilter());

  const std::vector<Eigen::Vector2d> pentagon = {
      {0, 0}, {60 * kMm, 0}, {60 * kMm, 15 * kMm}, {15 * kMm, 40 * kMm}, {0, 40 * kMm}};
  const double cap = test::PolygonArea2d(pentagon);
  const Eigen::Vector2d cap_centroid = test::PolygonCentroid2d(pentagon);
  // Surface: two caps at the cap centroid (mean height depth/2) and five walls
  // of area length x depth at their edge midpoints, height depth/2.
  double wall_area = 0.0;
  Eigen::Vector2d wall_moment = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < pentagon.size(); ++i) {
    const Eigen::Vector2d& a = pentagon[i];
    const Eigen::Vector2d& b = pentagon[(i + 1) % pentagon.size()];
    wall_area += (b - a).norm() * depth;
    wall_moment += (b - a).norm() * depth * 0.5 * (a + b);
  }
  const Eigen::Vector2d surface_xy = (2 * cap * cap_centroid + wall_moment) / (2 * cap + wall_area);
  const Eigen::Vector3d expected_surface(surface_xy.x(), surface_xy.y(), depth / 2);
  const Eigen::Vector3d expected_solid(cap_centroid.x(), cap_centroid.y(), depth / 2);

  ASSERT_EQ(hull.facets.size(), 7u);
  EXPECT_NEAR(hull.volume, cap * depth, kExactRelative * cap * depth);
  EXPECT_NEAR(hull.area, 2 * cap + wall_area, kExactRelative * hull.area);
  EXPECT_NEAR((hull.solid_centroid - expected_solid).norm(), 0.0, kExactLength);
  EXPECT_NEAR((hull.surface_centroid - expected_surface).norm(), 0.0, kExactLength);
  // The two centres differ by a stated amount (docs/hull.md quotes it).
  const double difference = (expected_surface - expected_solid).norm();
  EXPECT_NEAR((hull.surface_centroid - hull.solid_centroid).norm(), difference, kExactLength);
  EXPECT_GT(difference, 0.4 * kMm);  // 0.43 mm for this block
  RecordProperty("surface_minus_solid_centroid_mm", std::to_string(difference / kMm));
  RecordProperty("solid_centroid_mm",
                 std::to_string(expected_solid.x() / kMm) + " " + std::to_string(expected_solid.y() / kMm));
  RecordProperty("surface_centroid_mm",
                 std::to_string(expected_surface.x() / kMm) + " " + std::to_string(expected_surface.y() / kMm));
  EXPECT_EQ(&hull.centre(CentreOfMass::kSolid), &hull.solid_centroid);
  EXPECT_EQ(&hull.centre(CentreOfMass::kSurface), &hull.surface_centroid);
}

// ---------------------------------------------------------------------------
// Noisy boxes: ±0.5 mm uniform noise on every coordinate, thesis-size clouds.

// The facet normal is its vector area's direction, which only the facet's
// boundary loop decides; with loop vertices within δ = 0.5 mm noise of the
// face, the tilt is at most about δ·P/A (P, A: the face's perimeter and area):
// 1.7° for the 85 x 57 face, 2.4° for the 57 x 40 face. Slivers absorbed at
// the edges (vertices up to 2 mm off) add a little: 3° bounds it.
constexpr double kNoisyNormalAngle = 3.0 * kDeg;
// A face's facet misses at most a strip about one sample spacing wide
// (sqrt(21050 mm² / 2700) = 2.8 mm) along each edge, and the noise grows the
// box by at most 0.5 mm: |A_f − A_face| <= perimeter x 3 mm.
constexpr double kNoisyStrip = 3 * kMm;

TEST(ConvexHullNoisy, BoxKeepsSixLargeFacetsWithNormalsWithinThreeDegrees) {
  const Eigen::Vector3d size(85 * kMm, 57 * kMm, 40 * kMm);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Rng rng(seed);
    const auto points = test::SamplePrismSurface(test::BoxPrism(size.x(), size.y(), size.z()),
                                                 {.face_points = 2700, .noise = 0.5 * kMm}, rng);
    const ConvexHull hull = ComputeConvexHull(points, test::NoFilter());
    const auto large = test::LargeFacets(hull);
    ASSERT_EQ(large.size(), 6u) << "seed " << seed;
    std::set<const HullFacet*> matched;
    for (int k = 0; k < 6; ++k) {
      const HullFacet* facet = test::FacetClosestTo(hull, kAxes[k]);
      matched.insert(facet);
      const int axis = k / 2;
      const double a = size[(axis + 1) % 3];
      const double b = size[(axis + 2) % 3];
      EXPECT_LT(test::AngleBetween(facet->normal, kAxes[k]), kNoisyNormalAngle) << "seed " << seed << " face " << k;
      EXPECT_NEAR(facet->area, a * b, 2 * (a + b) * kNoisyStrip) << "seed " << seed << " face " << k;
    }
    EXPECT_EQ(matched.size(), 6u) << "each face has its own facet, seed " << seed;
  }
}

// ---------------------------------------------------------------------------
// Properties over many random clouds: shapes, sizes, noise, poses, allowances.

struct RandomCloud {
  Eigen::Matrix3Xd points;
  double allowance = 0.002;
  std::string name;
};

RandomCloud MakeRandomCloud(Rng& rng) {
  RandomCloud cloud;
  const int shape = static_cast<int>(rng.UniformInt(0, 3));
  test::Prism prism;
  if (shape == 0) {
    prism = test::BoxPrism(rng.Uniform(0.02, 0.1), rng.Uniform(0.02, 0.1), rng.Uniform(0.01, 0.08));
    cloud.name = "box";
  } else if (shape == 1) {
    prism =
        test::RegularPrism(static_cast<int>(rng.UniformInt(3, 12)), rng.Uniform(0.015, 0.05), rng.Uniform(0.01, 0.06));
    cloud.name = "prism";
  } else if (shape == 2) {
    prism = test::LPrism(0.06, 0.04, 0.015, rng.Uniform(0.01, 0.04));
    cloud.name = "L";
  } else {
    prism = test::RegularPrism(40, rng.Uniform(0.015, 0.05), rng.Uniform(0.01, 0.06));  // nearly a cylinder
    cloud.name = "cylinder";
  }
  test::SurfaceSampling sampling;
  sampling.face_points = static_cast<int>(rng.UniformInt(200, 6000));
  sampling.noise = rng.Uniform01() < 0.25 ? 0.0 : rng.Uniform(0.0, 1.0 * kMm);
  sampling.edge_spacing = rng.Uniform01() < 0.5 ? 0.0 : rng.Uniform(1 * kMm, 5 * kMm);
  const std::array<double, 5> allowances = {0.0, 0.5 * kMm, 1 * kMm, 2 * kMm, 4 * kMm};
  cloud.allowance = allowances[static_cast<std::size_t>(rng.UniformInt(0, 4))];
  const Eigen::Isometry3d X =
      Eigen::Translation3d(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5)) *
      Eigen::AngleAxisd(rng.Uniform(0.0, std::numbers::pi), rng.UnitVector());
  cloud.points = test::Transformed(test::SamplePrismSurface(prism, sampling, rng), X);
  cloud.name += " n=" + std::to_string(cloud.points.cols()) + " noise=" + std::to_string(sampling.noise / kMm) +
                " mm allowance=" + std::to_string(cloud.allowance / kMm) + " mm";
  return cloud;
}

// The merging's limits (facet_merging.cpp, docs/hull.md): a triangle joins a
// facet within 25° of its plane; a facet's polygon may exceed its triangles'
// projection by 2 % or by a band one allowance wide along its extent.
constexpr double kCoreAngle = 25.0 * kDeg;
constexpr double kConvexSlack = 0.02;

/// Diagonal of the facet polygon's bounding box in its own plane. [m]
double PolygonExtent(const HullFacet& facet) {
  const Eigen::Vector3d u = facet.normal.unitOrthogonal();
  const Eigen::Vector3d v = facet.normal.cross(u);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& p : facet.vertices) {
    const Eigen::Vector2d q(u.dot(p), v.dot(p));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (hi - lo).norm();
}

TEST(ConvexHullProperties, HoldOnManyRandomClouds) {
  Rng rng(2024);
  long certainly_in = 0;  // member points found inside their facets by brute force
  for (int trial = 0; trial < 100; ++trial) {
    const RandomCloud cloud = MakeRandomCloud(rng);
    SCOPED_TRACE(cloud.name);
    HullOptions options = test::NoFilter();
    options.off_plane_allowance_m = cloud.allowance;
    const ConvexHull hull = ComputeConvexHull(cloud.points, options);
    ASSERT_FALSE(hull.facets.empty());
    EXPECT_GT(hull.volume, 0.0);

    // Triangles: outward, their vertices are the hull's vertices.
    std::set<int> used;
    for (const auto& t : hull.triangles) used.insert(t.begin(), t.end());
    EXPECT_TRUE(std::is_sorted(hull.vertex_indices.begin(), hull.vertex_indices.end()));
    EXPECT_EQ(std::set<int>(hull.vertex_indices.begin(), hull.vertex_indices.end()), used);
    // Triangles thinner than (1e-6 L)² ("dust") have no reliable normal in
    // double precision; all others face outward.
    const double diagonal = (hull.points.rowwise().maxCoeff() - hull.points.rowwise().minCoeff()).norm();
    for (const auto& t : hull.triangles) {
      const Eigen::Vector3d a = hull.points.col(t[0]);
      const Eigen::Vector3d vector_area = 0.5 * (hull.points.col(t[1]) - a).cross(hull.points.col(t[2]) - a);
      if (vector_area.norm() < 1e-12 * diagonal * diagonal) continue;
      EXPECT_GT(vector_area.dot(a - hull.solid_centroid), 0.0);
    }

    double facet_area = 0.0;
    double overlap_bound = 0.0;
    for (const auto& facet : hull.facets) {
      facet_area += facet.area;
      overlap_bound +=
          std::max(kConvexSlack * facet.area, std::max(cloud.allowance, 1e-3 * diagonal) * PolygonExtent(facet));
      ASSERT_GE(facet.vertices.size(), 3u);
      // normalised in double: ulps of 1.
      EXPECT_NEAR(facet.normal.norm(), 1.0, 1e-12);
      // Outward: the solid's centre is behind every facet.
      EXPECT_LT(facet.normal.dot(hull.solid_centroid) + facet.offset, 0.0);
      const std::size_t n = facet.vertices.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d& a = facet.vertices[i];
        const Eigen::Vector3d& b = facet.vertices[(i + 1) % n];
        const Eigen::Vector3d& c = facet.vertices[(i + 2) % n];
        // Within the allowance of the plane (§6.2.3).
        EXPECT_LE(std::abs(facet.normal.dot(a) + facet.offset), cloud.allowance + kPlaneSlack);
        // Convex and counter-clockwise about the outward normal: every turn
        // is to the left (the normal's component drops out of this product).
        EXPECT_GT((b - a).cross(c - b).dot(facet.normal), 0.0);
      }
      // (6-9, 6-10) agree with the stand-alone fan formula.
      const auto fan = FanAreaCentroid(facet.vertices);
      EXPECT_EQ(fan.area, facet.area);
      EXPECT_EQ(fan.centroid, facet.centroid);
      // Members: within the allowance, and every vertex is one.
      std::set<int> members(facet.member_points.begin(), facet.member_points.end());
      EXPECT_EQ(members.size(), facet.member_points.size());
      for (const int index : facet.member_points) {
        EXPECT_LE(std::abs(facet.normal.dot(hull.points.col(index)) + facet.offset), cloud.allowance + kPlaneSlack);
      }
      for (const auto& vertex : facet.vertices) {
        const bool is_member = std::any_of(facet.member_points.begin(), facet.member_points.end(),
                                           [&](int index) { return hull.points.col(index) == vertex; });
        EXPECT_TRUE(is_member);
      }
      // And every point within the allowance of the plane whose projection
      // lies inside the polygon is one; no other point is (brute force over
      // every point and edge, away from the boundaries by more than rounding).
      const double margin = 1e-7;  // [m]
      for (Eigen::Index i = 0; i < hull.points.cols(); ++i) {
        const Eigen::Vector3d p = hull.points.col(i);
        const double off_plane = std::abs(facet.normal.dot(p) + facet.offset);
        double inside = std::numeric_limits<double>::infinity();  // distance inside the nearest edge [m]
        for (std::size_t k = 0; k < n; ++k) {
          Eigen::Vector3d edge = facet.vertices[(k + 1) % n] - facet.vertices[k];
          edge -= edge.dot(facet.normal) * facet.normal;
          inside = std::min(inside, edge.cross(p - facet.vertices[k]).dot(facet.normal) / edge.norm());
        }
        const bool member = members.count(static_cast<int>(i)) != 0;
        if (off_plane < cloud.allowance - margin && inside > margin) {
          ++certainly_in;  // (over all clouds: the check is not vacuous)
          EXPECT_TRUE(member) << "point " << i << " is inside the facet, " << inside << " m from its boundary";
        }
        if (off_plane > cloud.allowance + margin || inside < -margin) {
          EXPECT_FALSE(member) << "point " << i << " is outside the facet: " << off_plane << " m off its plane, "
                               << -inside << " m outside its polygon";
        }
      }
    }
    // (6-12) and coverage: the facets cover the hull's surface. Each facet's
    // triangles lie within kCoreAngle of its plane, so their projections
    // (which its polygon covers) keep at least cos(kCoreAngle) of their
    // area; and by the merging rule each polygon exceeds its triangles by at
    // most the larger of 2 % and a band one allowance wide along its extent,
    // and the fan triangles of vertices off the plane add a hair (0.1 %).
    EXPECT_DOUBLE_EQ(hull.area, facet_area);
    const double triangle_area = test::TriangleArea(hull);
    EXPECT_GE(facet_area, triangle_area * std::cos(kCoreAngle));
    EXPECT_LE(facet_area, (triangle_area + overlap_bound) * 1.001);
  }
  EXPECT_GT(certainly_in, 50000);
}

// ---------------------------------------------------------------------------
// Invariances.

/// Facets as comparable records: sorted vertex coordinates, normal, area.
struct FacetRecord {
  std::vector<std::array<double, 3>> vertices;
  Eigen::Vector3d normal;
  double area;
  Eigen::Vector3d centroid;
};

std::vector<FacetRecord> Records(const ConvexHull& hull, const Eigen::Vector3d& shift = Eigen::Vector3d::Zero()) {
  std::vector<FacetRecord> records;
  for (const auto& facet : hull.facets) {
    FacetRecord record{{}, facet.normal, facet.area, facet.centroid - shift};
    for (const auto& v : facet.vertices) {
      const Eigen::Vector3d p = v - shift;
      record.vertices.push_back({p.x(), p.y(), p.z()});
    }
    std::sort(record.vertices.begin(), record.vertices.end());
    records.push_back(record);
  }
  std::sort(records.begin(), records.end(),
            [](const FacetRecord& a, const FacetRecord& b) { return a.vertices < b.vertices; });
  return records;
}

void ExpectSameFacets(const std::vector<FacetRecord>& a, const std::vector<FacetRecord>& b, double length) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].vertices.size(), b[i].vertices.size()) << "facet " << i;
    for (std::size_t k = 0; k < a[i].vertices.size(); ++k) {
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[i].vertices[k][c], b[i].vertices[k][c], length);
    }
    EXPECT_LT(test::AngleBetween(a[i].normal, b[i].normal), kExactAngle);
    EXPECT_NEAR(a[i].area, b[i].area, kExactRelative * a[i].area);
    EXPECT_NEAR((a[i].centroid - b[i].centroid).norm(), 0.0, length);
  }
}

TEST(ConvexHullInvariance, ShufflingThePointsChangesNoFacet) {
  Rng rng(31);
  for (int trial = 0; trial < 5; ++trial) {
    const auto points = test::SamplePrismSurface(
        trial % 2 == 0 ? test::BoxPrism(0.085, 0.057, 0.040) : test::RegularPrism(6, 0.029, 0.02),
        {.face_points = 2700, .noise = 0.5 * kMm}, rng);
    std::vector<Eigen::Index> order(static_cast<std::size_t>(points.cols()));
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Eigen::Index>(i);
    for (std::size_t i = order.size() - 1; i > 0; --i) {
      std::swap(order[i], order[static_cast<std::size_t>(rng.UniformInt(0, static_cast<std::int64_t>(i)))]);
    }
    Eigen::Matrix3Xd shuffled(3, points.cols());
    for (std::size_t i = 0; i < order.size(); ++i) shuffled.col(static_cast<Eigen::Index>(i)) = points.col(order[i]);
    const ConvexHull a = ComputeConvexHull(points, test::NoFilter());
    const ConvexHull b = ComputeConvexHull(shuffled, test::NoFilter());
    ExpectSameFacets(Records(a), Records(b), 0.0);  // the same input points, so exactly the same vertices
    EXPECT_NEAR(a.volume, b.volume, kExactRelative * a.volume);
  }
}

TEST(ConvexHullInvariance, TranslatingMovesEverythingByTheTranslation) {
  Rng rng(32);
  const Eigen::Vector3d shift(0.25, -0.4, 0.15);
  const auto points =
      test::SamplePrismSurface(test::RegularPrism(6, 0.029, 0.02), {.face_points = 2700, .noise = 0.5 * kMm}, rng);
  const Eigen::Matrix3Xd moved = points.colwise() + shift;
  const ConvexHull a = ComputeConvexHull(points, test::NoFilter());
  const ConvexHull b = ComputeConvexHull(moved, test::NoFilter());
  // Moving a coordinate by 0.4 m rounds it to 1e-16 x 0.4 m.
  ExpectSameFacets(Records(a), Records(b, shift), kExactLength);
  EXPECT_NEAR(a.volume, b.volume, kExactRelative * a.volume);
  EXPECT_NEAR((b.solid_centroid - a.solid_centroid - shift).norm(), 0.0, kExactLength);
  EXPECT_NEAR((b.surface_centroid - a.surface_centroid - shift).norm(), 0.0, kExactLength);
}

// ---------------------------------------------------------------------------
// The height filter (§6.4.5).

TEST(ConvexHullIndices, TheHullKeepsEveryPointGivenAndIndexesTheInput) {
  // A box standing on the table: the hull is geometry only (no height
  // filter), so its bottom face at z = 0 is a facet, and every index it
  // reports names a column of the input.
  Rng rng(41);
  const Eigen::Matrix3Xd points =
      test::SamplePrismSurface(test::BoxPrism(0.085, 0.057, 0.040), {.face_points = 3000, .noise = 0.3 * kMm}, rng);
  ASSERT_LT(points.row(2).minCoeff(), 0.005) << "the sample reaches below the planner's 5 mm filter";
  const ConvexHull hull = ComputeConvexHull(points);
  EXPECT_TRUE(hull.points == points);
  const HullFacet* bottom = test::FacetClosestTo(hull, -Eigen::Vector3d::UnitZ());
  ASSERT_NE(bottom, nullptr);
  EXPECT_LT(test::AngleBetween(bottom->normal, -Eigen::Vector3d::UnitZ()), kNoisyNormalAngle);
  // Its plane is the table's, within the noise and the allowance (not cut at 5 mm).
  EXPECT_NEAR(bottom->offset, 0.0, 0.3 * kMm * 4 + HullOptions{}.off_plane_allowance_m);
  for (const HullFacet& facet : hull.facets) {
    for (const int m : facet.member_points) {
      ASSERT_GE(m, 0);
      ASSERT_LT(m, points.cols());
      // A member lies within the allowance (plus the roundoff slack) of its facet's plane.
      EXPECT_LE(std::abs(facet.normal.dot(points.col(m)) + facet.offset),
                HullOptions{}.off_plane_allowance_m + kPlaneSlack)
          << "member " << m;
    }
  }
  for (const int v : hull.vertex_indices) {
    ASSERT_GE(v, 0);
    ASSERT_LT(v, points.cols());
  }
}

// ---------------------------------------------------------------------------
// Degenerate input: every case a DegenerateInputError naming the problem.

void ExpectDegenerate(const Eigen::Matrix3Xd& points, const HullOptions& options, const std::string& expected) {
  for (const HullBackend backend : {HullBackend::kCgal, HullBackend::kQhull}) {
    HullOptions with_backend = options;
    with_backend.backend = backend;
    const std::string message =
        ThrownMessage<DegenerateInputError>([&] { (void)ComputeConvexHull(points, with_backend); });
    EXPECT_THAT(message, HasSubstr(expected)) << HullBackendName(backend);
    EXPECT_THAT(message, AnyOf(HasSubstr("a hull needs at least 4 non-coplanar points"), HasSubstr("finite")));
  }
}

// Regression (issue 8): the 4 vertices of a tetrahedron aborted ("the hull
// triangulation is not outward"): CGAL's special case for four points can
// return every triangle inward. Every order of the four points, at the
// thesis's scale (50 mm) and at 1 m, gives the exact volume and 4 facets.
TEST(ConvexHullTetrahedron, EveryOrderOfFourPointsGivesTheOutwardHull) {
  for (const double size : {0.05, 1.0}) {
    std::array<Eigen::Vector3d, 4> corners = {Eigen::Vector3d(0, 0, 0.01), Eigen::Vector3d(size, 0, 0.01),
                                              Eigen::Vector3d(0, size, 0.01), Eigen::Vector3d(0, 0, 0.01 + size)};
    std::array<int, 4> order = {0, 1, 2, 3};
    int permutations = 0;
    do {
      Eigen::Matrix3Xd points(3, 4);
      for (int i = 0; i < 4; ++i) points.col(i) = corners[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])];
      const ConvexHull hull = ComputeConvexHull(points);
      const double volume = size * size * size / 6.0;
      EXPECT_NEAR(hull.volume, volume, kExactRelative * volume) << "size " << size << ", permutation " << permutations;
      EXPECT_EQ(hull.facets.size(), 4u);
      for (const HullFacet& f : hull.facets) {
        // Outward: the solid centroid lies behind every facet plane.
        EXPECT_LT(f.normal.dot(hull.solid_centroid) + f.offset, 0.0);
      }
      ++permutations;
    } while (std::next_permutation(order.begin(), order.end()));
    EXPECT_EQ(permutations, 24);
  }
}

TEST(ConvexHullDegenerate, TooFewPoints) {
  ExpectDegenerate(Eigen::Matrix3Xd(3, 0), test::NoFilter(), "cloud has 0 points; a hull needs at least 4");
  ExpectDegenerate(Eigen::Matrix3Xd::Constant(3, 1, 0.01), test::NoFilter(), "cloud has 1 points");
  Eigen::Matrix3Xd three(3, 3);
  three << 0, 1, 0, 0, 0, 1, 0.01, 0.01, 0.02;
  ExpectDegenerate(three, HullOptions{}, "cloud has 3 points; a hull needs at least 4 non-coplanar points");
}

TEST(ConvexHullDegenerate, FourCoplanarPoints) {
  Eigen::Matrix3Xd points(3, 4);
  points << 0, 0.05, 0.05, 0, 0, 0, 0.05, 0.05, 0.01, 0.01, 0.01, 0.01;
  ExpectDegenerate(points, HullOptions{}, "all 4 points lie in one plane");
}

TEST(ConvexHullDegenerate, AFlatSheetOfPaperIsCoplanar) {
  // 2000 points on a tilted 0.2 x 0.3 m sheet: rounding puts them ~1e-17 m
  // off its plane, far inside the 1e-9 x diagonal tolerance.
  Rng rng(52);
  const Eigen::Isometry3d X =
      Eigen::Translation3d(0.1, 0.2, 0.3) * Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 1, 0).normalized());
  Eigen::Matrix3Xd points(3, 2000);
  for (int i = 0; i < 2000; ++i) points.col(i) = X * Eigen::Vector3d(rng.Uniform(0, 0.2), rng.Uniform(0, 0.3), 0);
  ExpectDegenerate(points, test::NoFilter(), "all 2000 points lie in one plane");
}

TEST(ConvexHullDegenerate, CollinearPoints) {
  Eigen::Matrix3Xd points(3, 10);
  for (int i = 0; i < 10; ++i)
    points.col(i) = Eigen::Vector3d(0.01, 0.02, 0.03) + i * Eigen::Vector3d(0.003, -0.001, 0.002);
  ExpectDegenerate(points, test::NoFilter(), "lie on one line");
}

TEST(ConvexHullDegenerate, DuplicatesOfOnePoint) {
  const Eigen::Matrix3Xd points = Eigen::Vector3d(0.01, 0.02, 0.03).replicate(1, 10);
  ExpectDegenerate(points, test::NoFilter(),
                   "all 10 points are the same point (0.01, 0.02, 0.03)");
}

TEST(ConvexHullDegenerate, NaNAndInfinity) {
  Rng rng(53);
  Eigen::Matrix3Xd points = test::SamplePrismSurface(test::BoxPrism(0.05, 0.05, 0.05), {.face_points = 100}, rng);
  points(1, 7) = std::numeric_limits<double>::quiet_NaN();
  ExpectDegenerate(points, test::NoFilter(), "point 7 is (");
  points(1, 7) = 0.0;
  points(2, 42) = std::numeric_limits<double>::infinity();
  ExpectDegenerate(points, HullOptions{}, "point 42 is (");
}

// ---------------------------------------------------------------------------
// Options.

TEST(HullOptions, DefaultsAreTheThesisValues) {
  const HullOptions options;
  EXPECT_EQ(options.off_plane_allowance_m, 0.002);  // §6.2.3
  EXPECT_EQ(options.backend, HullBackend::kCgal);
}

TEST(HullOptions, NegativeAllowanceIsRejectedByName) {
  Rng rng(61);
  const auto points = test::SamplePrismSurface(test::BoxPrism(0.05, 0.05, 0.05), {.face_points = 100}, rng);
  HullOptions options = test::NoFilter();
  options.off_plane_allowance_m = -0.001;
  EXPECT_TRUE(
      ThrowsWithMessage<InvalidArgumentError>([&] { (void)ComputeConvexHull(points, options); },
                                              "hull.off_plane_allowance_m = -0.001: expected a value in [0, 1] m"));
  options.off_plane_allowance_m = 0.002;
  options.backend = static_cast<HullBackend>(7);
  EXPECT_THROW((void)ComputeConvexHull(points, options), InvalidArgumentError);
}

TEST(HullOptions, BackendNames) {
  EXPECT_EQ(HullBackendFromName("cgal"), HullBackend::kCgal);
  EXPECT_EQ(HullBackendFromName("qhull"), HullBackend::kQhull);
  EXPECT_STREQ(HullBackendName(HullBackend::kCgal), "cgal");
  EXPECT_STREQ(HullBackendName(HullBackend::kQhull), "qhull");
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { (void)HullBackendFromName("CGAL"); },
                                                      "hull.backend = 'CGAL': expected 'cgal' or 'qhull'"));
}

TEST(HullOptions, YamlRoundTrip) {
  HullOptions options;
  const std::vector<OptionGroup> groups = {DescribeHullOptions(options)};
  EXPECT_EQ(groups[0].name, "hull");
  EXPECT_THAT(SaveOptionsYamlString(groups), HasSubstr("backend: cgal"));
  LoadOptionsYamlString("hull:\n  off_plane_allowance_m: 0.003\n  backend: qhull\n", "test.yaml", groups);
  EXPECT_EQ(options.off_plane_allowance_m, 0.003);
  EXPECT_EQ(options.backend, HullBackend::kQhull);

  HullOptions reloaded;
  const std::vector<OptionGroup> reloaded_groups = {DescribeHullOptions(reloaded)};
  const std::string saved = SaveOptionsYamlString(groups);
  EXPECT_THAT(saved, Not(HasSubstr("min_point_height_m"))) << "a moved key is not saved";
  LoadOptionsYamlString(saved, "saved.yaml", reloaded_groups);
  EXPECT_EQ(reloaded.off_plane_allowance_m, 0.003);
  EXPECT_EQ(reloaded.backend, HullBackend::kQhull);
  // The height filter moved to the planner (§6.4.5 belongs to whoever knows
  // the table): the old key fails, naming the new place.
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] { LoadOptionsYamlString("hull:\n  min_point_height_m: 0.004\n", "old.yaml", reloaded_groups); },
      "old.yaml: hull.min_point_height_m: this key has moved to planner.min_point_height_m"));
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] { LoadOptionsYamlString("hull:\n  backend: magic\n", "bad.yaml", reloaded_groups); },
      "bad.yaml: hull.backend = 'magic': expected one of: cgal, qhull"));
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] { LoadOptionsYamlString("hull:\n  off_plane_allowance_m: -0.5\n", "bad.yaml", reloaded_groups); },
      "bad.yaml: hull.off_plane_allowance_m = -0.5"));
}

}  // namespace
}  // namespace grasp

namespace grasp {
namespace {

// CGAL's output order depends on where it allocated its faces, which changes
// from call to call in one process; the hull must not (found by
// OracleTrial.SameSeedSameRecordBitForBit flaking: one-ulp differences in a
// facet's area changed the planned tip centre). Hull the same noisy block
// repeatedly, other hulls in between, and demand bit-identical facets.
TEST(ConvexHull, SameCloudSameFacetsBitForBitWithinAProcess) {
  Rng rng(5);
  test::SurfaceSampling sampling;
  sampling.face_points = 2700;
  sampling.noise = 0.0005;
  const Eigen::Matrix3Xd block = test::SamplePrismSurface(test::BoxPrism(0.085, 0.057, 0.040), sampling, rng);
  const Eigen::Matrix3Xd other = test::SamplePrismSurface(test::RegularPrism(6, 0.03, 0.028), sampling, rng);
  const ConvexHull first = ComputeConvexHull(block);
  for (int i = 0; i < 8; ++i) {
    (void)ComputeConvexHull(other);
    const ConvexHull again = ComputeConvexHull(block);
    ASSERT_EQ(again.facets.size(), first.facets.size()) << "call " << i;
    for (std::size_t f = 0; f < first.facets.size(); ++f) {
      EXPECT_EQ(again.facets[f].area, first.facets[f].area) << "call " << i << ", facet " << f;
      EXPECT_TRUE(ExactlyEqual(again.facets[f].normal, first.facets[f].normal)) << "call " << i << ", facet " << f;
      EXPECT_TRUE(ExactlyEqual(again.facets[f].centroid, first.facets[f].centroid)) << "call " << i << ", facet " << f;
      EXPECT_EQ(again.facets[f].vertices, first.facets[f].vertices) << "call " << i << ", facet " << f;
    }
  }
}

}  // namespace
}  // namespace grasp

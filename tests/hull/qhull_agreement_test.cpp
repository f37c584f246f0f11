// Two independent methods must agree: our CGAL hull with coplanar merging
// against the thesis's own tool, Qhull (qconvex "C-<allowance>", §6.2.4).
//
// Without merging (allowance 0) both compute the same convex hull: the same
// vertices, area and volume. With the 2 mm allowance they agree exactly on
// exact boxes, and approximately on noisy scans, where they differ by design:
// Qhull's centrum merging deletes vertices that end up shared by only two
// merged facets, so its merged polytope lies inside the cloud's hull and
// points stick out of it by up to qh.max_outside (docs/hull.md); ours keeps
// the true hull and bounds every vertex's distance to its facet's plane.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "hull/hull_internal.hpp"
#include "hull_test_clouds.hpp"
#include "hull_test_util.hpp"

using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

using ::testing::HasSubstr;
using test::kDeg;
using test::kMm;
using test::kMm2;

// Both hulls are exact up to rounding: sums over a few hundred triangles.
constexpr double kExactRelative = 1e-9;
constexpr double kExactAngle = 1e-9;  // [rad]

struct NamedCloud {
  std::string name;
  Eigen::Matrix3Xd points;
};

std::vector<NamedCloud> NoisyScans() {
  Rng rng(77);
  std::vector<NamedCloud> clouds;
  const test::SurfaceSampling noisy{.face_points = 2700, .noise = 0.5 * kMm};
  for (int i = 0; i < 3; ++i) {
    clouds.push_back({"noisy box " + std::to_string(i),
                      test::SamplePrismSurface(test::BoxPrism(0.085, 0.057, 0.040), noisy, rng)});
  }
  const Eigen::Isometry3d X = Eigen::Translation3d(0.1, 0.2, 0.05) *
                              Eigen::AngleAxisd(0.8, Eigen::Vector3d(-1, 2, 1).normalized());
  clouds.push_back({"tilted noisy box",
                    test::Transformed(test::SamplePrismSurface(test::BoxPrism(0.085, 0.057, 0.040), noisy, rng), X)});
  clouds.push_back({"noisy hexagonal prism",
                    test::SamplePrismSurface(test::RegularPrism(6, 0.029, 0.020), noisy, rng)});
  clouds.push_back({"tilted noisy hexagonal prism",
                    test::Transformed(test::SamplePrismSurface(test::RegularPrism(6, 0.029, 0.020), noisy, rng), X)});
  return clouds;
}

HullOptions WithAllowance(HullBackend backend, double allowance) {
  HullOptions options = test::NoFilter(backend);
  options.off_plane_allowance_m = allowance;
  return options;
}

TEST(QhullAgreement, WithoutMergingBothComputeTheSameHull) {
  for (const auto& cloud : NoisyScans()) {
    SCOPED_TRACE(cloud.name);
    const ConvexHull ours = ComputeConvexHull(cloud.points, WithAllowance(HullBackend::kCgal, 0.0));
    const ConvexHull theirs = ComputeConvexHull(cloud.points, WithAllowance(HullBackend::kQhull, 0.0));
    // The same extreme points of the cloud…
    EXPECT_EQ(ours.vertex_indices, theirs.vertex_indices);
    // …so the same solid: volume, surface area, both centres.
    EXPECT_NEAR(ours.volume, theirs.volume, kExactRelative * ours.volume);
    EXPECT_NEAR(test::TriangleArea(ours), test::TriangleArea(theirs), kExactRelative * ours.area);
    // Centres and offsets to 1e-12 m: the same triangles summed in another order, rounding of ~0.05 m coordinates.
    EXPECT_NEAR((ours.solid_centroid - theirs.solid_centroid).norm(), 0.0, 1e-12);
    // Qhull's own totals agree with ours (its "C-0" facets are planar).
    const internal::QhullHullData raw = internal::RunQhull(cloud.points, 0.0);
    EXPECT_NEAR(raw.total_volume, ours.volume, kExactRelative * ours.volume);
    EXPECT_NEAR(raw.total_area, test::TriangleArea(ours), kExactRelative * ours.area);
  }
}

void ExpectSameFacets(const ConvexHull& ours, const ConvexHull& theirs) {
  ASSERT_EQ(ours.facets.size(), theirs.facets.size());
  for (const auto& facet : ours.facets) {
    const HullFacet* match = test::FacetClosestTo(theirs, facet.normal);
    EXPECT_LT(test::AngleBetween(facet.normal, match->normal), kExactAngle);
    EXPECT_NEAR(facet.area, match->area, kExactRelative * facet.area);
    // 1e-12 m: the same plane from the same vertices, rounding only.
    EXPECT_NEAR(facet.offset, match->offset, 1e-12);
    EXPECT_NEAR((facet.centroid - match->centroid).norm(), 0.0, 1e-12);
  }
  EXPECT_NEAR(ours.volume, theirs.volume, kExactRelative * ours.volume);
  // 1e-12 m: rounding only, as above.
  EXPECT_NEAR((ours.surface_centroid - theirs.surface_centroid).norm(), 0.0, 1e-12);
}

std::vector<NamedCloud> ExactShapes() {
  Rng rng(78);
  const test::SurfaceSampling exact{.face_points = 3000, .edge_spacing = 2 * kMm};
  const Eigen::Isometry3d X = Eigen::Translation3d(-0.2, 0.1, 0.3) *
                              Eigen::AngleAxisd(1.1, Eigen::Vector3d(2, -1, 3).normalized());
  return {
      {"block", test::SamplePrismSurface(test::BoxPrism(0.085, 0.057, 0.040), exact, rng)},
      {"cube", test::SamplePrismSurface(test::BoxPrism(0.0505, 0.0505, 0.0505), exact, rng)},
      {"tilted block", test::Transformed(test::SamplePrismSurface(test::BoxPrism(0.085, 0.057, 0.040), exact, rng), X)},
      {"hexagonal prism", test::SamplePrismSurface(test::RegularPrism(6, 0.029, 0.020), exact, rng)},
      {"tilted hexagonal prism",
       test::Transformed(test::SamplePrismSurface(test::RegularPrism(6, 0.029, 0.020), exact, rng), X)},
      {"L block", test::SamplePrismSurface(test::LPrism(0.06, 0.04, 0.015, 0.025), exact, rng)},
  };
}

TEST(QhullAgreement, ExactShapesGiveTheSameFacetsWithoutAllowance) {
  // With allowance 0 both merge exactly the coplanar triangles of each flat
  // face (Qhull's "C-0": only merges forced by roundoff), so an exact box,
  // prism or L block comes out as its faces in both, identically.
  for (const auto& cloud : ExactShapes()) {
    SCOPED_TRACE(cloud.name);
    const ConvexHull ours = ComputeConvexHull(cloud.points, WithAllowance(HullBackend::kCgal, 0.0));
    const ConvexHull theirs = ComputeConvexHull(cloud.points, WithAllowance(HullBackend::kQhull, 0.0));
    ExpectSameFacets(ours, theirs);
    // Our fan areas (6-4 … 6-9) against Qhull's own facet->f.area.
    const internal::QhullHullData raw = internal::RunQhull(cloud.points, 0.0);
    ASSERT_EQ(raw.facets.size(), ours.facets.size());
    for (const auto& q : raw.facets) {
      const HullFacet* match = test::FacetClosestTo(ours, q.normal);
      EXPECT_LT(test::AngleBetween(match->normal, q.normal), kExactAngle);
      EXPECT_NEAR(match->area, q.qhull_area, kExactRelative * q.qhull_area);
    }
    EXPECT_NEAR(raw.total_volume, ours.volume, kExactRelative * ours.volume);
  }
}

/// The smallest width of a convex polygon: over its edges, the largest
/// distance of a vertex from the edge's line (in the facet's plane). [m]
double MinimumWidth(const HullFacet& facet) {
  double width = std::numeric_limits<double>::infinity();
  const std::size_t n = facet.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d a = facet.vertices[i];
    const Eigen::Vector3d edge = facet.vertices[(i + 1) % n] - a;
    const Eigen::Vector3d across = facet.normal.cross(edge).normalized();  // in the plane, inward
    double farthest = 0.0;
    for (const auto& v : facet.vertices) farthest = std::max(farthest, across.dot(v - a));
    width = std::min(width, farthest);
  }
  return width;
}

double Perimeter(const HullFacet& facet) {
  double perimeter = 0.0;
  for (std::size_t i = 0; i < facet.vertices.size(); ++i) {
    perimeter += (facet.vertices[(i + 1) % facet.vertices.size()] - facet.vertices[i]).norm();
  }
  return perimeter;
}

TEST(QhullAgreement, LargeFacetsAgreeAtTwoMillimetres) {
  const double allowance = 2 * kMm;
  double worst_angle = 0.0;
  double worst_area = 0.0;
  double worst_volume = 0.0;
  std::vector<NamedCloud> clouds = NoisyScans();
  for (auto& exact : ExactShapes()) clouds.push_back(std::move(exact));
  for (const auto& cloud : clouds) {
    SCOPED_TRACE(cloud.name);
    const ConvexHull ours = ComputeConvexHull(cloud.points, WithAllowance(HullBackend::kCgal, allowance));
    const ConvexHull theirs = ComputeConvexHull(cloud.points, WithAllowance(HullBackend::kQhull, allowance));
    const internal::QhullHullData raw = internal::RunQhull(cloud.points, allowance);
    // Points lie up to qh.max_outside above Qhull's facet hyperplanes and its
    // vertices down to qh.min_vertex below them, so every point is within
    // δ_q = max_outside − min_vertex of Qhull's facets (planes and the fan
    // polygons through its vertices alike); our vertices lie within the
    // allowance a of our planes. So the two planes of one face are within
    // δ_q + a of each other across the face, which bounds the angle between
    // their normals by atan((δ_q + a) / w) for a face of smallest width w,
    // and the difference of their areas by the perimeter times δ_q + a.
    const double thickness = raw.max_outside - raw.min_vertex;
    const double slab = thickness + allowance;
    const auto large_ours = test::LargeFacets(ours);
    const auto large_theirs = test::LargeFacets(theirs);
    ASSERT_EQ(large_ours.size(), large_theirs.size());
    std::set<const HullFacet*> matched;
    double cloud_angle = 0.0;
    double cloud_area = 0.0;
    for (const HullFacet* facet : large_ours) {
      const HullFacet* match = nullptr;
      for (const HullFacet* candidate : large_theirs) {
        if (match == nullptr ||
            test::AngleBetween(facet->normal, candidate->normal) < test::AngleBetween(facet->normal, match->normal)) {
          match = candidate;
        }
      }
      matched.insert(match);
      const double angle = test::AngleBetween(facet->normal, match->normal);
      EXPECT_LT(angle, std::atan(slab / MinimumWidth(*facet)));
      EXPECT_NEAR(match->area, facet->area, Perimeter(*facet) * slab);
      cloud_angle = std::max(cloud_angle, angle);
      cloud_area = std::max(cloud_area, std::abs(match->area - facet->area) / facet->area);
    }
    worst_angle = std::max(worst_angle, cloud_angle);
    worst_area = std::max(worst_area, cloud_area);
    std::string key = cloud.name;
    std::replace(key.begin(), key.end(), ' ', '_');
    RecordProperty(key, fmt::format("{} large facets; normals within {:.2f} deg, areas within {:.1f} %, volume "
                                    "{:.2f} % smaller; qh.max_outside {:.2f} mm, min_vertex {:.2f} mm",
                                    large_ours.size(), cloud_angle / kDeg, 100 * cloud_area,
                                    100 * (ours.volume - theirs.volume) / ours.volume, raw.max_outside / kMm,
                                    raw.min_vertex / kMm));
    EXPECT_EQ(matched.size(), large_ours.size()) << "one-to-one";
    // Qhull's vertices are cloud points, so its polytope lies inside the
    // cloud's hull: its volume is at most ours. Ours lies inside Qhull's
    // facets pushed out by δ_q, whose volume is at most V_q + A_q δ_q plus
    // edge and corner terms: 1.5 A_q δ_q bounds them for these shapes.
    EXPECT_LE(theirs.volume, ours.volume * (1 + kExactRelative));
    EXPECT_LE(ours.volume, theirs.volume + 1.5 * theirs.area * thickness);
    worst_volume = std::max(worst_volume, (ours.volume - theirs.volume) / ours.volume);
    // Qhull's own facet areas against our fan formula on its facets (they
    // differ where its merged facets are not planar: it projects onto the
    // hyperplane, the fan triangles do not).
    for (const auto& q : raw.facets) {
      const HullFacet* match = test::FacetClosestTo(theirs, q.normal);
      EXPECT_NEAR(match->area, q.qhull_area, 0.05 * q.qhull_area);
    }
  }
  RecordProperty("worst_normal_angle_deg", std::to_string(worst_angle / kDeg));
  RecordProperty("worst_relative_area_difference", std::to_string(worst_area));
  RecordProperty("worst_relative_volume_difference", std::to_string(worst_volume));
}

TEST(InteriorCulling, KeepsEveryHullVertex) {
  // ComputeConvexHull runs the quickhull only on the points not certainly
  // inside the hull of a subsample (hull_prefilter.cpp); that must not lose a
  // vertex. Clouds of up to 20,000 points are not culled (it costs more than
  // it saves on a surface scan).
  Rng rng(80);
  std::vector<NamedCloud> clouds;
  for (const int n : {3000, 30000, 200000}) {
    clouds.push_back({"noisy block " + std::to_string(n),
                      test::SamplePrismSurface(test::BoxPrism(0.085, 0.057, 0.040),
                                               {.face_points = n, .noise = 0.5 * kMm}, rng)});
  }
  Eigen::Matrix3Xd ball(3, 50000);  // a solid ball: most points deep inside
  for (Eigen::Index i = 0; i < ball.cols(); ++i) ball.col(i) = 0.03 * std::cbrt(rng.Uniform01()) * rng.UnitVector();
  clouds.push_back({"solid ball", ball});
  for (const auto& cloud : clouds) {
    SCOPED_TRACE(cloud.name);
    const double diagonal = (cloud.points.rowwise().maxCoeff() - cloud.points.rowwise().minCoeff()).norm();
    const std::vector<int> candidates = internal::HullVertexCandidates(cloud.points, diagonal);
    if (cloud.points.cols() <= 20000) {
      EXPECT_EQ(candidates.size(), static_cast<std::size_t>(cloud.points.cols())) << "a small cloud is not culled";
    } else {
      EXPECT_LT(candidates.size(), static_cast<std::size_t>(cloud.points.cols()) / 2) << "culling culls";
    }
    EXPECT_EQ(ComputeConvexHull(cloud.points, test::NoFilter()).vertex_indices,
              internal::CgalConvexHull(cloud.points).vertex_indices);
  }
}

TEST(QhullAgreement, QhullErrorsBecomeDegenerateInputErrors) {
  // ComputeConvexHull rejects flat clouds itself (at 1e-9 of their size;
  // Qhull copes down to far thinner sheets), so the Qhull error path is
  // exercised directly: an exactly flat cloud makes Qhull report its initial
  // simplex as flat (QH6154), which must arrive as an exception, with nothing
  // printed and nothing leaked (the suite also runs under AddressSanitizer).
  Rng rng(79);
  Eigen::Matrix3Xd sheet(3, 200);
  for (int i = 0; i < 200; ++i) sheet.col(i) = Eigen::Vector3d(rng.Uniform(0, 0.1), rng.Uniform(0, 0.1), 0.02);
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  EXPECT_TRUE(ThrowsWithMessage<DegenerateInputError>([&] { (void)internal::RunQhull(sheet, 0.002); },
                                                      "Qhull (\"qhull C-0.002\") failed on 200 points", "QH6154"));
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  // A thin sheet 1e-8 of its size thick passes our check, and both backends.
  for (int i = 0; i < 200; ++i) sheet(2, i) = 0.02 + rng.Uniform(0, 1e-9);
  EXPECT_NO_THROW((void)ComputeConvexHull(sheet, WithAllowance(HullBackend::kCgal, 0.0)));
  EXPECT_NO_THROW((void)ComputeConvexHull(sheet, WithAllowance(HullBackend::kQhull, 0.0)));
}

}  // namespace
}  // namespace grasp

#pragma once
// Shared helpers for the hull tests: options without the height filter,
// lookups of facets by normal, and geometric properties every hull must have.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "grasp/hull/convex_hull.hpp"

namespace grasp::test {

inline constexpr double kMm = 1e-3;   // [m]
inline constexpr double kMm2 = 1e-6;  // [m²]
inline constexpr double kMm3 = 1e-9;  // [m³]
inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// The planner's large-facet threshold (§6.4.4.2: 250 mm²).
inline constexpr double kLargeFacetArea = 250.0 * kMm2;

/// Default options with the given backend. (The name is from when the hull
/// had a height filter; it has none now: the §6.4.5 filter is the planner's,
/// PointsAboveSupport, so every hull keeps every point it is given.)
inline HullOptions NoFilter(HullBackend backend = HullBackend::kCgal) {
  HullOptions options;
  options.backend = backend;
  return options;
}

/// Everything ComputeConvexHull returns, compared exactly (bit for bit).
inline void ExpectIdenticalHulls(const ConvexHull& a, const ConvexHull& b) {
  EXPECT_TRUE(a.points == b.points);
  EXPECT_EQ(a.vertex_indices, b.vertex_indices);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.area, b.area);
  EXPECT_EQ(a.volume, b.volume);
  EXPECT_TRUE(a.solid_centroid == b.solid_centroid);
  EXPECT_TRUE(a.surface_centroid == b.surface_centroid);
  ASSERT_EQ(a.facets.size(), b.facets.size());
  for (std::size_t f = 0; f < a.facets.size(); ++f) {
    EXPECT_EQ(a.facets[f].vertices, b.facets[f].vertices) << "facet " << f;
    EXPECT_TRUE(a.facets[f].normal == b.facets[f].normal) << "facet " << f;
    EXPECT_EQ(a.facets[f].offset, b.facets[f].offset) << "facet " << f;
    EXPECT_EQ(a.facets[f].area, b.facets[f].area) << "facet " << f;
    EXPECT_TRUE(a.facets[f].centroid == b.facets[f].centroid) << "facet " << f;
    EXPECT_EQ(a.facets[f].member_points, b.facets[f].member_points) << "facet " << f;
  }
}

/// Angle between two directions. [rad]
inline double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// The facet whose normal is closest to `direction` (nullptr if none).
inline const HullFacet* FacetClosestTo(const ConvexHull& hull, const Eigen::Vector3d& direction) {
  const HullFacet* best = nullptr;
  double best_angle = std::numeric_limits<double>::infinity();
  for (const auto& facet : hull.facets) {
    const double angle = AngleBetween(facet.normal, direction);
    if (angle < best_angle) {
      best_angle = angle;
      best = &facet;
    }
  }
  return best;
}

inline std::vector<const HullFacet*> LargeFacets(const ConvexHull& hull, double min_area = kLargeFacetArea) {
  std::vector<const HullFacet*> large;
  for (const auto& facet : hull.facets) {
    if (facet.area > min_area) large.push_back(&facet);
  }
  return large;
}

/// Sum of the areas of the hull's triangles (the true hull surface area). [m²]
inline double TriangleArea(const ConvexHull& hull) {
  double area = 0.0;
  for (const auto& t : hull.triangles) {
    area += 0.5 * (hull.points.col(t[1]) - hull.points.col(t[0]))
                      .cross(hull.points.col(t[2]) - hull.points.col(t[0]))
                      .norm();
  }
  return area;
}

}  // namespace grasp::test

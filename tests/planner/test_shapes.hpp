#pragma once
// Hand-built hulls of boxes for the planner tests: the exact facets of a box
// with a grid of surface points, so that the planner is tested independently
// of the hull algorithm (the integration tests use ComputeConvexHull).
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/planner_options.hpp"

namespace grasp::testing {

/// The hull the planner plans on: the §6.4.5 filter (PointsAboveSupport,
/// 5 mm above the table by default), then the hull of the points kept — what
/// `grasp plan` does.
inline ConvexHull HullAboveTable(const Eigen::Matrix3Xd& points, const PlannerOptions& options = {},
                                 const HullOptions& hull_options = {}) {
  return ComputeConvexHull(SelectPoints(points, PointsAboveSupport(points, options)), hull_options);
}

/// The box [-sx/2, sx/2] x [-sy/2, sy/2] x [0, sz] in the object frame O,
/// placed at X_WO, with surface points on a grid of about `spacing` (every
/// corner and edge included).
inline ConvexHull BoxHull(const Eigen::Vector3d& size, const Eigen::Isometry3d& X_WO, double spacing = 0.004) {
  const Eigen::Vector3d lo(-size.x() / 2, -size.y() / 2, 0.0);
  Eigen::Vector3i steps;
  for (int a = 0; a < 3; ++a) steps[a] = std::max(1, static_cast<int>(std::ceil(size[a] / spacing)));
  std::vector<Eigen::Vector3d> points_O;
  for (int i = 0; i <= steps.x(); ++i) {
    for (int j = 0; j <= steps.y(); ++j) {
      for (int k = 0; k <= steps.z(); ++k) {
        const bool on_surface = i == 0 || i == steps.x() || j == 0 || j == steps.y() || k == 0 || k == steps.z();
        if (!on_surface) continue;
        points_O.push_back(lo + Eigen::Vector3d(size.x() * i / steps.x(), size.y() * j / steps.y(),
                                                size.z() * k / steps.z()));
      }
    }
  }
  ConvexHull hull;
  hull.points.resize(3, static_cast<Eigen::Index>(points_O.size()));
  for (std::size_t p = 0; p < points_O.size(); ++p) hull.points.col(static_cast<Eigen::Index>(p)) = X_WO * points_O[p];

  const Eigen::Vector3d hi = lo + size;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      Eigen::Vector3d n_O = Eigen::Vector3d::Zero();
      n_O[axis] = side == 0 ? -1.0 : 1.0;
      const double level = side == 0 ? lo[axis] : hi[axis];
      const int u_axis = (axis + 1) % 3;
      const int v_axis = (axis + 2) % 3;
      std::vector<Eigen::Vector3d> corners_O;
      for (int c = 0; c < 4; ++c) {
        Eigen::Vector3d corner;
        corner[axis] = level;
        const bool u_hi = c == 1 || c == 2;
        const bool v_hi = c >= 2;
        corner[u_axis] = u_hi ? hi[u_axis] : lo[u_axis];
        corner[v_axis] = v_hi ? hi[v_axis] : lo[v_axis];
        corners_O.push_back(corner);
      }
      // (u, v, n) is right-handed for axis order (u = axis+1, v = axis+2): the
      // order lo-lo, hi-lo, hi-hi, lo-hi runs counter-clockwise about +axis.
      if (side == 0) std::reverse(corners_O.begin(), corners_O.end());
      HullFacet facet;
      for (const auto& c : corners_O) facet.vertices.push_back(X_WO * c);
      facet.normal = X_WO.linear() * n_O;
      Eigen::Vector3d centroid_O = (lo + hi) / 2;
      centroid_O[axis] = level;
      facet.centroid = X_WO * centroid_O;
      facet.offset = -facet.normal.dot(facet.centroid);
      facet.area = size[u_axis] * size[v_axis];
      for (std::size_t p = 0; p < points_O.size(); ++p) {
        if (std::abs(points_O[p][axis] - level) < 1e-12) facet.member_points.push_back(static_cast<int>(p));
      }
      hull.facets.push_back(facet);
    }
  }
  for (std::size_t p = 0; p < points_O.size(); ++p) {
    int on_bounds = 0;
    for (int a = 0; a < 3; ++a) on_bounds += std::abs(points_O[p][a] - lo[a]) < 1e-12 || std::abs(points_O[p][a] - hi[a]) < 1e-12;
    if (on_bounds == 3) hull.vertex_indices.push_back(static_cast<int>(p));
  }
  hull.area = 2.0 * (size.x() * size.y() + size.y() * size.z() + size.x() * size.z());
  hull.volume = size.prod();
  hull.solid_centroid = X_WO * Eigen::Vector3d(0, 0, size.z() / 2);
  hull.surface_centroid = hull.solid_centroid;
  return hull;
}

/// X_WO of a box resting flat, centred at (x, y), turned by yaw about z_w, its
/// bottom at z = `bottom` (default 5 mm: where the hull's height filter of
/// §6.4.5 cuts a box standing on the table).
inline Eigen::Isometry3d FlatPose(double x = 0.0, double y = 0.0, double yaw = 0.0, double bottom = 0.005) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, bottom);
  return X;
}

}  // namespace grasp::testing

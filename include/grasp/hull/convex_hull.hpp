#pragma once
// The convex hull of a point cloud with nearly coplanar facets merged (thesis §6.2).
//
// The thesis models an object by the convex hull of its point cloud, computed
// with Qhull's qconvex and an off-plane allowance: a point up to 2 mm off a
// facet's plane still belongs to that facet (§6.2.3), so the flat faces of a
// noisy box become one polygon each instead of dozens of slivers. libgrasp
// computes the exact hull (its own quickhull; every decision exact, by a
// filtered orientation test with CGAL's exact predicate behind it; CGAL's
// convex_hull_3 is the tests' independent check) and then merges adjacent
// triangles into convex polygonal facets whose vertices all lie within the
// allowance of the facet's plane; Qhull's `C-0.002` is the independent check
// in the tests (and an optional backend).
//
// For each facet: ordered vertices, outward unit normal and plane offset, area
// and centroid (6-4 … 6-11). For the hull: total area (6-12), the thesis
// "centre of mass" (6-13/6-14) — which is the area-weighted centroid of the
// *surface*, not the centre of mass of the solid — and the true centre of mass
// of the uniform solid (tetrahedral decomposition). They differ for shapes
// that are not centrally symmetric (an L block shows it); the planner uses the
// solid's by default (docs/hull.md and docs/planner.md explain why).
//
// The hull is geometry only: it is the hull of exactly the points it is given,
// and every index it reports (hull vertices, triangles, facet member points)
// is a column of that input, as Open3D's hull reports them, so a caller finds
// per-point data (normals, colours) by index. The §6.4.5 filter that removes
// the points below the minimum tip height (5 mm above the table) belongs to
// the caller that knows the table: PointsAboveSupport
// (grasp/planner/planner_options.hpp), which `grasp hull`, `grasp plan` and
// the simulated trial apply before the hull.
//
// Thread safety: ComputeConvexHull and FanAreaCentroid keep no state between
// calls (no static caches, no global random state) and may run concurrently
// on different or the same inputs; the result depends only on the arguments,
// bit for bit, whatever the process did before (tests/hull/determinism_test.cpp).
// The option helpers (DescribeHullOptions, HullBackendFromName) are pure too.
//
// Units: metres; frame: whatever frame the points are in (the planner's is the
// world frame w, z up, table at z = 0).
#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "grasp/core/options.hpp"

namespace grasp {

enum class HullBackend {
  kCgal,   ///< exact quickhull on CGAL's predicates + our coplanar merging (default, design card)
  kQhull,  ///< Qhull qconvex with "C-<allowance>" (the thesis's own tool, §6.2.4)
};

struct HullOptions {
  /// Off-plane allowance: a vertex may lie up to this far from its facet's
  /// plane (§6.2.3: 2 mm). 0 keeps exactly coplanar triangles together only. [m]
  double off_plane_allowance_m = 0.002;
  /// Which algorithm computes the hull.
  HullBackend backend = HullBackend::kCgal;
};

/// The YAML group "hull" of HullOptions (see grasp/core/options.hpp); the
/// fields point into `options`, the backend by name ("cgal" or "qhull"). The
/// old key hull.min_point_height_m is refused with a message naming its new
/// place, planner.min_point_height_m.
OptionGroup DescribeHullOptions(HullOptions& options);
/// Sets options.backend from its name; throws InvalidArgumentError naming the value otherwise.
HullBackend HullBackendFromName(const std::string& name);
const char* HullBackendName(HullBackend backend);

/// One polygonal facet of the merged hull.
struct HullFacet {
  /// Vertices in counter-clockwise order seen from outside (right-hand rule
  /// around `normal`); a convex polygon, n >= 3. [m]
  std::vector<Eigen::Vector3d> vertices;
  /// Outward unit normal N = (A, B, C) of the facet plane (6-19).
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  /// D of the plane N·x + D = 0 (6-19). [m]
  double offset = 0.0;
  /// Facet area A_f, the sum of its fan triangles (6-4 … 6-9). [m²]
  double area = 0.0;
  /// Area-weighted centroid c_f of the fan triangles (6-10, 6-11). [m]
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  /// Indices into the input (= ConvexHull::points) of the cloud points that make up this
  /// facet (its vertices and any point within the allowance of its plane and
  /// inside its polygon); the planner skips them as opposite points.
  std::vector<int> member_points;
};

/// Area and centroid of one polygon by the thesis's fan triangles.
struct PolygonAreaCentroid {
  double area = 0.0;                                   ///< A_f (6-9) [m²]
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< c_f (6-10, 6-11) [m]
};

/// Splits the polygon p_1 … p_n (n >= 3, in order around its boundary) into
/// the n − 2 fan triangles (p_1, p_{i+1}, p_{i+2}) and sums their areas
/// |v_1 × v_2| / 2 (6-4 … 6-6, 6-9) and area-weighted centroids (6-7, 6-10),
/// exactly as §6.4.2 writes it; the vertices may lie slightly off one plane.
/// A polygon of zero area gets area 0 and the mean of its vertices as
/// centroid. Throws InvalidArgumentError for fewer than 3 vertices.
PolygonAreaCentroid FanAreaCentroid(const std::vector<Eigen::Vector3d>& vertices);

/// Which centre the planner's d_com term (6-39 … 6-41) measures against.
enum class CentreOfMass {
  kSolid,    ///< centre of mass of the uniform solid hull (default; physically right)
  kSurface,  ///< the thesis's (6-13): area-weighted centroid of the hull's surface
};

struct ConvexHull {
  /// The points given (a copy, or the points themselves when moved in), in
  /// their order: column i is input point i, and every index in this struct
  /// refers to it. [m]
  Eigen::Matrix3Xd points;
  /// Indices into the input of the hull's vertices (ascending).
  std::vector<int> vertex_indices;
  /// The triangulated hull as computed before merging (outward orientation),
  /// indices into `points`: for meshes and exact volume.
  std::vector<std::array<int, 3>> triangles;
  /// The merged polygonal facets.
  std::vector<HullFacet> facets;
  /// Total surface area A_ob (6-12). [m²]
  double area = 0.0;
  /// Enclosed volume. [m³]
  double volume = 0.0;
  /// The thesis's p_COM (6-13, 6-14): area-weighted mean of facet centroids. [m]
  Eigen::Vector3d surface_centroid = Eigen::Vector3d::Zero();
  /// Centre of mass of the uniform solid bounded by the hull. [m]
  Eigen::Vector3d solid_centroid = Eigen::Vector3d::Zero();

  [[nodiscard]] const Eigen::Vector3d& centre(CentreOfMass which) const {
    return which == CentreOfMass::kSolid ? solid_centroid : surface_centroid;
  }
};

/// Builds the merged convex hull of the points (3 x N, metres).
/// Throws DegenerateInputError, naming the count or the problem, when fewer
/// than 4 points are given, when they are all collinear or
/// coplanar, when all are duplicates of one point, or on NaN/Inf coordinates;
/// InvalidArgumentError for invalid options.
ConvexHull ComputeConvexHull(const Eigen::Matrix3Xd& points, const HullOptions& options = {});
/// The same hull, with the points moved into ConvexHull::points instead of
/// copied (at 1M points: 24 MB less alive while the hull is built). On
/// return `points` is empty; after an exception its contents are
/// unspecified (invalid options and NaN/Inf are reported before the move).
ConvexHull ComputeConvexHull(Eigen::Matrix3Xd&& points, const HullOptions& options = {});

}  // namespace grasp

#pragma once
// Internal pieces of grasp::hull, shared by its .cpp files and the hull tests.
// Nothing here shows a CGAL or Qhull type: CGAL lives only in cgal_hull.cpp,
// Qhull only in qhull_hull.cpp.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grasp/hull/convex_hull.hpp"

namespace grasp::internal {

/// Geometric tolerances relative to the cloud's size (its bounding-box
/// diagonal L). Coordinates carry a rounding error of about 1e-16 L, so these
/// are far above rounding and far below any physical dimension.
/// A cloud within 1e-9 L of one point / line / plane is degenerate.
inline constexpr double kDegenerateRelative = 1e-9;
/// Slack added to the off-plane allowance in every "within the allowance"
/// test, so that exactly coplanar points (distance ~1e-17 L from rounding)
/// count as coplanar when the allowance is 0.
inline constexpr double kRoundoffRelative = 1e-12;
/// Triangles with an area below (1e-6 L)² have a normal that rounding can
/// turn by more than 1e-4 rad; they never seed a facet ("dust").
inline constexpr double kDustAreaRelative = 1e-12;

/// How far a cloud spreads from a point, a line and a plane: near-extreme
/// points a and b (b farthest from a, a farthest from the first point), c
/// farthest from the line ab, then the largest distance from the plane abc.
/// A cloud is degenerate (all on one point / line / plane) when the matching
/// distance is within tolerance. Zero where an earlier stage is already zero.
struct CloudSpread {
  double extent = 0.0;      ///< |b − a| [m]
  double from_line = 0.0;   ///< farthest distance from the line ab [m]
  double from_plane = 0.0;  ///< farthest distance from the plane abc [m]
  /// The columns a, b, c and d (farthest from the plane abc), as far as
  /// computed: QuickHull's initial simplex.
  std::array<Eigen::Index, 4> corners{};
};
CloudSpread MeasureSpread(const Eigen::Matrix3Xd& points);

/// A closed triangulated hull: vertex and triangle indices into the cloud.
struct HullTriangles {
  std::vector<int> vertex_indices;              ///< sorted, unique
  std::vector<std::array<int, 3>> triangles;    ///< outward (counter-clockwise seen from outside)
};

/// The triangulated convex hull of a cloud that is known to span 3-D (e.g. by
/// CheckSpansThreeDimensions), by our quickhull with exact decisions
/// (quickhull.cpp). Triangles outward, in CanonicalOrder. Points exactly on
/// the hull but not extreme (on a face or an edge) may or may not be vertices.
HullTriangles QuickHull(const Eigen::Matrix3Xd& points);
/// The same with the cloud's MeasureSpread already computed (its corners are
/// the initial simplex; the result is the same).
HullTriangles QuickHull(const Eigen::Matrix3Xd& points, const CloudSpread& spread);

/// The same by CGAL's convex_hull_3 (exact predicates, inexact constructions;
/// cgal_hull.cpp): the independent method the tests compare QuickHull with.
HullTriangles CgalConvexHull(const Eigen::Matrix3Xd& points);

/// Rotates each triangle to start at its smallest index (orientation kept),
/// sorts the list, and sets vertex_indices to the triangles' vertices: the
/// result no longer depends on the order a hull algorithm made them in.
void CanonicalOrder(HullTriangles& hull);

/// The sign (+1, 0, −1) of det[b − a, c − a, d − a], exactly (CGAL's
/// orientation predicate; cgal_hull.cpp): +1 when d lies on the side of
/// (b − a) × (c − a). Each argument points to x, y, z.
int ExactOrientation(const double* a, const double* b, const double* c, const double* d);

/// Whether p lies strictly on the side of (b − a) × (c − a) of the plane
/// through a, b, c: ExactOrientation(a, b, c, p) > 0, decided in doubles
/// where Shewchuk's error bound allows (quickhull.cpp; the QuickHull predicate).
bool StrictlyAbove(const double* a, const double* b, const double* c, const double* p);

/// The same with one error bound per plane for all points in a box of the
/// given extents (max − min per axis; a, b, c, p inside it), as QuickHull
/// decides on clouds whose coordinates are 0 or of magnitude in
/// [2⁻²⁰⁰, 2²⁰⁰] (quickhull.cpp: InBoundRange, CloudBound).
bool StrictlyAboveInBox(const double* a, const double* b, const double* c, const double* p,
                        const Eigen::Vector3d& extent);

/// Indices (ascending) of the points that may be vertices of their convex
/// hull: all points except those certainly strictly inside the hull of a
/// subsample (hull_prefilter.cpp). conv(result) = conv(points) exactly.
std::vector<int> HullVertexCandidates(const Eigen::Matrix3Xd& points, double length_scale);

/// Greedy region growing of nearly coplanar triangles into convex polygonal
/// facets (facet_merging.cpp, see docs/hull.md): every vertex of a facet lies
/// within `allowance` (already including the roundoff slack) of the facet's
/// plane. Facets come out sorted by decreasing area; member_points holds the
/// indices of all hull vertices of the facet's triangles (sorted).
/// `vertex_indices` are the triangles' vertices, sorted and unique (as
/// HullTriangles has them).
std::vector<HullFacet> MergeCoplanarTriangles(const Eigen::Matrix3Xd& points,
                                              const std::vector<std::array<int, 3>>& triangles,
                                              const std::vector<int>& vertex_indices, double allowance,
                                              double length_scale);

/// The convex polygon (2-D convex hull, exactly collinear vertices dropped) of
/// the given cloud points projected onto the plane with unit normal `normal`,
/// as indices in counter-clockwise order about `normal` (facet_merging.cpp).
std::vector<int> ConvexPolygonAbout(const Eigen::Matrix3Xd& points, const std::vector<int>& indices,
                                    const Eigen::Vector3d& normal, double length_scale);

/// Adds to each facet's member_points every cloud point within `allowance`
/// (already including the slack) of its plane whose projection lies inside its
/// polygon; keeps the indices already there; sorts (facet_members.cpp).
/// Linear time in the number of points (a uniform grid over the cloud).
void AssignMemberPoints(const Eigen::Matrix3Xd& points, double allowance, double length_scale,
                        std::vector<HullFacet>& facets);

/// One merged facet as Qhull reports it.
struct QhullFacetData {
  std::vector<int> vertex_indices;  ///< ordered counter-clockwise about `normal`
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< Qhull's outward unit normal
  double offset = 0.0;              ///< Qhull's offset: normal·x + offset = 0 [m]
  double qhull_area = 0.0;          ///< Qhull's own facet->f.area [m²]
};

struct QhullHullData {
  std::vector<QhullFacetData> facets;
  std::vector<int> vertex_indices;  ///< sorted
  double total_area = 0.0;          ///< qh->totarea [m²]
  double total_volume = 0.0;        ///< qh->totvol [m³]
  /// qh->max_outside: how far an input point may lie above a merged facet's
  /// plane (Qhull's merged polytope is thick; points can lie outside it). [m]
  double max_outside = 0.0;
  /// qh->min_vertex: how far a vertex may lie below its facet's plane (< 0). [m]
  double min_vertex = 0.0;
  std::string command;              ///< the option string given to qh_new_qhull
};

/// Runs Qhull ("qhull C-<allowance>") on the points (qhull_hull.cpp). Every
/// Qhull failure (e.g. QH6154, initial simplex flat) becomes a
/// DegenerateInputError with Qhull's first message line; Qhull prints nothing
/// to stderr and all its memory is freed.
QhullHullData RunQhull(const Eigen::Matrix3Xd& points, double allowance);

}  // namespace grasp::internal

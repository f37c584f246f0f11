// ComputeConvexHull: options, input checks, the two backends, and the hull-level quantities (6-12 … 6-14, volume, solid
// centre of mass).
#include "grasp/hull/convex_hull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/core/point_cloud.hpp"
#include "hull_internal.hpp"

namespace grasp {
namespace {

void ValidateHullOptions(const HullOptions& options) {
  HullOptions copy = options;
  const OptionGroup group = DescribeHullOptions(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
  if (options.backend != HullBackend::kCgal && options.backend != HullBackend::kQhull) {
    throw InvalidArgumentError(fmt::format("hull.backend = {}: expected HullBackend::kCgal or HullBackend::kQhull",
                                           static_cast<int>(options.backend)));
  }
}

constexpr const char* kNeedText = "a hull needs at least 4 non-coplanar points";

/// Throws unless at least 4 points remain and they are not all one point.
/// Returns the bounding-box diagonal L, the cloud's length scale.
double CheckCountAndSize(const Eigen::Matrix3Xd& points) {
  const Eigen::Index n = points.cols();
  if (n < 4) throw DegenerateInputError(fmt::format("cloud has {} points; {}", n, kNeedText));
  const double diagonal = (points.rowwise().maxCoeff() - points.rowwise().minCoeff()).norm();
  if (!(diagonal > 0.0)) {
    throw DegenerateInputError(fmt::format("all {} points are the same point ({}, {}, {}); {}", n,
                                           points(0, 0), points(1, 0), points(2, 0), kNeedText));
  }
  return diagonal;
}

/// Throws DegenerateInputError if the points lie within 1e-9 L of one line or
/// one plane (L = the bounding-box diagonal of the whole cloud). `points` may
/// be the hull-vertex candidates only: they have the same convex hull as the
/// cloud, so the cloud is flat exactly when they are; `count` is the number of
/// points the message reports.
internal::CloudSpread CheckSpansThreeDimensions(const Eigen::Matrix3Xd& points, Eigen::Index count,
                                                double diagonal) {
  const double tolerance = internal::kDegenerateRelative * diagonal;
  const internal::CloudSpread spread = internal::MeasureSpread(points);
  const double line_distance = spread.from_line;
  if (line_distance <= tolerance) {
    throw DegenerateInputError(fmt::format(
        "all {} points lie on one line (the farthest is {:.3g} m from it; tolerance {:.3g} m = 1e-9 x the "
        "bounding-box diagonal); {}",
        count, line_distance, tolerance, kNeedText));
  }
  const double plane_distance = spread.from_plane;
  if (plane_distance <= tolerance) {
    throw DegenerateInputError(fmt::format(
        "all {} points lie in one plane (the farthest is {:.3g} m from it; tolerance {:.3g} m = 1e-9 x the "
        "bounding-box diagonal); {}",
        count, plane_distance, tolerance, kNeedText));
  }
  return spread;
}

std::vector<HullFacet> FacetsFromQhull(const Eigen::Matrix3Xd& points, const internal::QhullHullData& qhull,
                                       std::vector<std::array<int, 3>>& triangles) {
  std::vector<HullFacet> facets;
  facets.reserve(qhull.facets.size());
  for (const auto& q : qhull.facets) {
    HullFacet facet;
    for (const int index : q.vertex_indices) facet.vertices.push_back(points.col(index));
    facet.normal = q.normal;
    facet.offset = q.offset;
    const PolygonAreaCentroid fan = FanAreaCentroid(facet.vertices);  // (6-4 … 6-11), as for CGAL
    facet.area = fan.area;
    facet.centroid = fan.centroid;
    facet.member_points = q.vertex_indices;
    std::sort(facet.member_points.begin(), facet.member_points.end());
    // Fan triangles (p_1, p_i+1, p_i+2), outward like the loop.
    for (std::size_t i = 1; i + 1 < q.vertex_indices.size(); ++i) {
      triangles.push_back({q.vertex_indices[0], q.vertex_indices[i], q.vertex_indices[i + 1]});
    }
    facets.push_back(std::move(facet));
  }
  std::sort(facets.begin(), facets.end(), [](const HullFacet& a, const HullFacet& b) {
    if (a.area != b.area) return a.area > b.area;
    return std::lexicographical_compare(a.centroid.data(), a.centroid.data() + 3, b.centroid.data(),
                                        b.centroid.data() + 3);
  });
  return facets;
}

/// Volume and centre of mass of the uniform solid bounded by the closed,
/// outward triangulation: signed tetrahedra (o, a, b, c) from an interior
/// point o (the mean of the hull vertices).
void SolidVolumeAndCentroid(const Eigen::Matrix3Xd& points, const std::vector<int>& vertex_indices,
                            const std::vector<std::array<int, 3>>& triangles, double& volume,
                            Eigen::Vector3d& centroid) {
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (const int v : vertex_indices) o += points.col(v);
  o /= static_cast<double>(vertex_indices.size());
  volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = points.col(t[0]) - o;
    const Eigen::Vector3d b = points.col(t[1]) - o;
    const Eigen::Vector3d c = points.col(t[2]) - o;
    const double tetra = a.dot(b.cross(c)) / 6.0;  // signed volume of (o, a, b, c)
    volume += tetra;
    moment += tetra * (a + b + c) / 4.0;  // tetra centroid (o + a + b + c)/4, relative to o
  }
  GRASP_CHECK(volume > 0.0, "the hull triangulation is not outward (non-positive volume)");
  centroid = o + moment / volume;
}

}  // namespace

OptionGroup DescribeHullOptions(HullOptions& options) {
  return OptionGroup{
      "hull",
      {NumberField("off_plane_allowance_m", options.off_plane_allowance_m, 0.0, 1.0, "m",
                   "a facet vertex may lie this far off the facet's plane (thesis §6.2.3: 2 mm)"),
       MovedField("min_point_height_m", "planner.min_point_height_m"),
       ChoiceField("backend", options.backend, {"cgal", "qhull"},
                   "hull algorithm: cgal (exact quickhull on CGAL's predicates + our merging) or qhull (Qhull C-<allowance>)")}};
}

HullBackend HullBackendFromName(const std::string& name) {
  if (name == "cgal") return HullBackend::kCgal;
  if (name == "qhull") return HullBackend::kQhull;
  throw InvalidArgumentError(fmt::format("hull.backend = '{}': expected 'cgal' or 'qhull'", name));
}

const char* HullBackendName(HullBackend backend) {
  switch (backend) {
    case HullBackend::kCgal:
      return "cgal";
    case HullBackend::kQhull:
      return "qhull";
  }
  return "unknown";
}

PolygonAreaCentroid FanAreaCentroid(const std::vector<Eigen::Vector3d>& vertices) {
  if (vertices.size() < 3) {
    throw InvalidArgumentError(
        fmt::format("FanAreaCentroid: polygon has {} vertices; expected at least 3", vertices.size()));
  }
  PolygonAreaCentroid result;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  const Eigen::Vector3d& p1 = vertices[0];
  for (std::size_t i = 0; i + 2 < vertices.size(); ++i) {
    const Eigen::Vector3d v1 = vertices[i + 1] - p1;       // (6-4)
    const Eigen::Vector3d v2 = vertices[i + 2] - p1;       // (6-5)
    const double area = 0.5 * v1.cross(v2).norm();         // (6-6)
    const Eigen::Vector3d centroid = (p1 + vertices[i + 1] + vertices[i + 2]) / 3.0;  // (6-7, 6-8)
    result.area += area;                                    // (6-9)
    moment += area * centroid;                              // numerator of (6-10)
  }
  if (result.area > 0.0) {
    result.centroid = moment / result.area;  // (6-10, 6-11)
  } else {
    for (const auto& vertex : vertices) result.centroid += vertex;
    result.centroid /= static_cast<double>(vertices.size());
  }
  return result;
}

namespace {

/// Checks the options and the points, before the points are copied or moved.
void CheckHullInput(const Eigen::Matrix3Xd& points, const HullOptions& options) {
  ValidateHullOptions(options);
  if (!points.allFinite()) CheckFinite(points, "ComputeConvexHull: cloud");  // throws, naming the point
}

/// The body shared by both overloads: `hull.points` holds exactly the points
/// given (copied or moved there, already checked by CheckHullInput), and
/// every index below is a column of it.
void BuildHull(ConvexHull& hull, const HullOptions& options) {
  const double length_scale = CheckCountAndSize(hull.points);
  // The allowance of §6.2.3 plus a roundoff slack (see hull_internal.hpp).
  const double allowance = options.off_plane_allowance_m + internal::kRoundoffRelative * length_scale;

  if (options.backend == HullBackend::kCgal) {
    // The exact quickhull on the points that may be hull vertices only (interior culling).
    const std::vector<int> candidates = internal::HullVertexCandidates(hull.points, length_scale);
    if (candidates.size() == static_cast<std::size_t>(hull.points.cols())) {
      // Nothing culled (a small cloud): the hull of the points themselves, no copy.
      const internal::CloudSpread spread = CheckSpansThreeDimensions(hull.points, hull.points.cols(), length_scale);
      internal::HullTriangles mesh = internal::QuickHull(hull.points, spread);
      hull.vertex_indices = std::move(mesh.vertex_indices);
      hull.triangles = std::move(mesh.triangles);
    } else {
      Eigen::Matrix3Xd candidate_points(3, static_cast<Eigen::Index>(candidates.size()));
      for (std::size_t k = 0; k < candidates.size(); ++k) {
        candidate_points.col(static_cast<Eigen::Index>(k)) = hull.points.col(candidates[k]);
      }
      const internal::CloudSpread spread = CheckSpansThreeDimensions(candidate_points, hull.points.cols(), length_scale);
      const internal::HullTriangles mesh = internal::QuickHull(candidate_points, spread);
      hull.vertex_indices.reserve(mesh.vertex_indices.size());
      for (const int v : mesh.vertex_indices) hull.vertex_indices.push_back(candidates[static_cast<std::size_t>(v)]);
      hull.triangles.reserve(mesh.triangles.size());
      for (const auto& t : mesh.triangles) {
        hull.triangles.push_back({candidates[static_cast<std::size_t>(t[0])],
                                  candidates[static_cast<std::size_t>(t[1])],
                                  candidates[static_cast<std::size_t>(t[2])]});
      }
    }
    hull.facets = internal::MergeCoplanarTriangles(hull.points, hull.triangles, hull.vertex_indices, allowance,
                                                   length_scale);
  } else {
    CheckSpansThreeDimensions(hull.points, hull.points.cols(), length_scale);
    const internal::QhullHullData qhull = internal::RunQhull(hull.points, options.off_plane_allowance_m);
    hull.vertex_indices = qhull.vertex_indices;
    hull.facets = FacetsFromQhull(hull.points, qhull, hull.triangles);
  }
  internal::AssignMemberPoints(hull.points, allowance, length_scale, hull.facets);

  // (6-12) A_ob = Σ A_f and (6-13, 6-14) p_COM = Σ A_f c_f / A_ob: the
  // area-weighted centroid of the hull's surface.
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const auto& facet : hull.facets) {
    hull.area += facet.area;
    moment += facet.area * facet.centroid;
  }
  GRASP_CHECK(hull.area > 0.0, "the merged hull has no area");
  hull.surface_centroid = moment / hull.area;
  SolidVolumeAndCentroid(hull.points, hull.vertex_indices, hull.triangles, hull.volume, hull.solid_centroid);
}

}  // namespace

ConvexHull ComputeConvexHull(const Eigen::Matrix3Xd& points, const HullOptions& options) {
  CheckHullInput(points, options);
  ConvexHull hull;
  hull.points = points;  // the hull's own copy
  BuildHull(hull, options);
  return hull;
}

ConvexHull ComputeConvexHull(Eigen::Matrix3Xd&& points, const HullOptions& options) {
  CheckHullInput(points, options);
  ConvexHull hull;
  hull.points = std::move(points);  // no copy: the caller's buffer becomes the hull's, `points` is left empty
  BuildHull(hull, options);
  return hull;
}

namespace internal {

CloudSpread MeasureSpread(const Eigen::Matrix3Xd& points) {
  CloudSpread spread;
  if (points.cols() == 0) return spread;
  auto farthest = [&](auto&& distance) {
    Eigen::Index best = 0;
    double best_distance = -1.0;
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      const double d = distance(points.col(i));
      if (d > best_distance) {
        best_distance = d;
        best = i;
      }
    }
    return std::make_pair(best, best_distance);
  };
  // Squared distances, one square root at the end (the square root is
  // monotone and correctly rounded, so the farthest distance is the same).
  const Eigen::Vector3d p0 = points.col(0);
  const Eigen::Index a_index = farthest([&](const auto& p) { return (p - p0).squaredNorm(); }).first;
  const Eigen::Vector3d a = points.col(a_index);
  const auto [b_index, extent_squared] = farthest([&](const auto& p) { return (p - a).squaredNorm(); });
  spread.corners = {a_index, b_index, b_index, b_index};
  spread.extent = std::sqrt(extent_squared);
  if (!(spread.extent > 0.0)) return spread;
  const Eigen::Vector3d axis = (points.col(b_index) - a).normalized();
  const auto [c_index, from_line_squared] =
      farthest([&](const auto& p) { return (p - a - axis * axis.dot(p - a)).squaredNorm(); });
  spread.corners[2] = spread.corners[3] = c_index;
  spread.from_line = std::sqrt(from_line_squared);
  if (!(spread.from_line > 0.0)) return spread;
  const Eigen::Vector3d normal = axis.cross(points.col(c_index) - a).normalized();
  const auto [d_index, from_plane] = farthest([&](const auto& p) { return std::abs(normal.dot(p - a)); });
  spread.corners[3] = d_index;
  spread.from_plane = from_plane;
  return spread;
}

}  // namespace internal
}  // namespace grasp

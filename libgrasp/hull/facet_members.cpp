// The member points of each facet: every cloud point within the allowance of
// the facet's plane whose projection lies inside the facet polygon. The
// planner skips them as p_opposite ("each point in the object not making up
// the current facet", §6.4.3).
//
// A uniform grid over the cloud's bounding box lists, per cell, the facets
// whose allowance slab can reach the cell; each point then tests only the few
// facets of its cell. Time and memory are linear in the number of points.
// With few facets every point is tested against each directly.
#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

#include "grasp/core/error.hpp"
#include "hull_internal.hpp"

namespace grasp::internal {
namespace {

/// A facet in its own plane frame (u, v, normal), for the inside test.
struct FacetFrame {
  Eigen::Vector3d normal;
  double offset = 0.0;
  Eigen::Vector3d u, v;
  std::vector<Eigen::Vector2d> polygon;     ///< vertices projected, counter-clockwise
  std::vector<Eigen::Vector2d> edge_unit;   ///< unit direction of edge i → i+1
  // A rectangle inside the polygon, in the frame of its longest edge: a point
  // in it is inside (InsidePolygon's quick answer). Empty if none was found.
  Eigen::Vector2d inner_axis = Eigen::Vector2d::UnitX();  ///< the longest edge's direction
  Eigen::Vector2d inner_centre = Eigen::Vector2d::Zero();  ///< along inner_axis and its normal [m]
  Eigen::Vector2d inner_half = Eigen::Vector2d::Constant(-1.0);  ///< half sides [m]
};

/// Signed distance of q to the left of the line a → b with unit direction e. [m]
double LeftOf(const Eigen::Vector2d& a, const Eigen::Vector2d& e, const Eigen::Vector2d& q) {
  const Eigen::Vector2d d = q - a;
  return e.x() * d.y() - e.y() * d.x();
}

FacetFrame MakeFrame(const HullFacet& facet) {
  FacetFrame frame;
  frame.normal = facet.normal;
  frame.offset = facet.offset;
  const Eigen::Vector3d abs = facet.normal.cwiseAbs();
  const Eigen::Vector3d axis = (abs.x() <= abs.y() && abs.x() <= abs.z()) ? Eigen::Vector3d::UnitX()
                               : (abs.y() <= abs.z())                      ? Eigen::Vector3d::UnitY()
                                                                           : Eigen::Vector3d::UnitZ();
  frame.u = facet.normal.cross(axis).normalized();
  frame.v = facet.normal.cross(frame.u);
  for (const auto& vertex : facet.vertices) frame.polygon.emplace_back(frame.u.dot(vertex), frame.v.dot(vertex));
  const std::size_t n = frame.polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d edge = frame.polygon[(i + 1) % n] - frame.polygon[i];
    const double length = edge.norm();
    frame.edge_unit.push_back(length > 0.0 ? Eigen::Vector2d(edge / length) : Eigen::Vector2d::Zero());
  }
  // The inner rectangle: the polygon's bounding box in the frame of its
  // longest edge (a box face's polygon is nearly a rectangle), shrunk about
  // its centre until its corners are inside every edge by a margin (1e-6 of
  // the box, far above the rounding of the projections): the polygon is
  // convex, so then the whole rectangle is inside, and most member points of
  // a large facet skip the binary search.
  std::size_t longest = 0;
  double longest_length = -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double length = (frame.polygon[(i + 1) % n] - frame.polygon[i]).norm();
    if (length > longest_length) {
      longest_length = length;
      longest = i;
    }
  }
  const Eigen::Vector2d edge_axis = frame.edge_unit[longest];
  if (edge_axis.isZero()) return frame;
  const Eigen::Vector2d across(-edge_axis.y(), edge_axis.x());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto& vertex : frame.polygon) {
    const Eigen::Vector2d r(edge_axis.dot(vertex), across.dot(vertex));
    lo = lo.cwiseMin(r);
    hi = hi.cwiseMax(r);
  }
  const Eigen::Vector2d centre = 0.5 * (lo + hi);
  const Eigen::Vector2d half = 0.5 * (hi - lo);
  const double margin = 1e-6 * half.norm();
  for (const double scale : {0.98, 0.95, 0.9, 0.8, 0.65, 0.5}) {
    bool inside = true;
    for (int corner = 0; corner < 4 && inside; ++corner) {
      const Eigen::Vector2d r(centre.x() + ((corner & 1) != 0 ? 1.0 : -1.0) * scale * half.x(),
                              centre.y() + ((corner & 2) != 0 ? 1.0 : -1.0) * scale * half.y());
      const Eigen::Vector2d q = r.x() * edge_axis + r.y() * across;
      for (std::size_t i = 0; i < n && inside; ++i) {
        inside = !frame.edge_unit[i].isZero() && LeftOf(frame.polygon[i], frame.edge_unit[i], q) > margin;
      }
    }
    if (inside) {
      frame.inner_axis = edge_axis;
      frame.inner_centre = centre;
      frame.inner_half = scale * half;
      break;
    }
  }
  return frame;
}

/// Inside (or on the boundary, within `slack` metres) of the convex polygon:
/// a binary search for the fan wedge (q_0, q_i, q_i+1) that holds the point,
/// then one edge test, O(log n).
bool InsidePolygon(const FacetFrame& frame, const Eigen::Vector3d& point, double slack) {
  const Eigen::Vector2d q(frame.u.dot(point), frame.v.dot(point));
  const Eigen::Vector2d& axis = frame.inner_axis;
  if (std::abs(axis.x() * q.x() + axis.y() * q.y() - frame.inner_centre.x()) < frame.inner_half.x() &&
      std::abs(axis.x() * q.y() - axis.y() * q.x() - frame.inner_centre.y()) < frame.inner_half.y()) {
    return true;
  }
  const auto& poly = frame.polygon;
  const std::size_t n = poly.size();
  if (LeftOf(poly[0], frame.edge_unit[0], q) < -slack) return false;
  if (LeftOf(poly[n - 1], frame.edge_unit[n - 1], q) < -slack) return false;
  // Largest i in [1, n-2] with q left of (or on) the ray q_0 → q_i.
  const Eigen::Vector2d d = q - poly[0];
  auto left_of_ray = [&](std::size_t i) {
    const Eigen::Vector2d r = poly[i] - poly[0];
    return r.x() * d.y() - r.y() * d.x() >= 0.0;
  };
  std::size_t lo = 1;
  std::size_t hi = n - 2;
  while (lo < hi) {  // (selects, not branches: the answer is close to random)
    const std::size_t mid = (lo + hi + 1) / 2;
    const bool left = left_of_ray(mid);
    lo = left ? mid : lo;
    hi = left ? hi : mid - 1;
  }
  return LeftOf(poly[lo], frame.edge_unit[lo], q) >= -slack;
}

/// The points of each facet through a uniform grid over the cloud's bounding
/// box that lists, per cell, the facets whose allowance slab can reach the
/// cell; each point then tests only the few facets of its cell. Time and
/// memory linear in the number of points.
void FindInGrid(const Eigen::Matrix3Xd& points, const std::vector<HullFacet>& facets,
                const std::vector<FacetFrame>& frames, double allowance, double length_scale, double inside_slack,
                std::vector<std::vector<int>>& found) {
  const Eigen::Index n = points.cols();
  // Grid: about 2 points per cell on average, at most 64 cells per axis.
  const Eigen::Vector3d lo = points.rowwise().minCoeff();
  const Eigen::Vector3d hi = points.rowwise().maxCoeff();
  const int cells_per_axis =
      std::clamp(static_cast<int>(std::cbrt(static_cast<double>(n) / 2.0)), 1, 64);
  const Eigen::Vector3d cell =
      ((hi - lo).cwiseMax(Eigen::Vector3d::Constant(1e-6 * length_scale))) / cells_per_axis;
  const double cell_half_diagonal = 0.5 * cell.norm();
  const Eigen::Vector3d inverse_cell = cell.cwiseInverse();
  auto cell_coordinate = [&](double x, int axis) {
    const double t = (x - lo[axis]) * inverse_cell[axis];
    // Clamp before the cast (values outside the box come from facet boxes grown by the allowance).
    return static_cast<int>(std::clamp(t, 0.0, static_cast<double>(cells_per_axis - 1)));
  };
  auto cell_index = [&](int ix, int iy, int iz) {
    return (static_cast<std::size_t>(iz) * static_cast<std::size_t>(cells_per_axis) + static_cast<std::size_t>(iy)) *
               static_cast<std::size_t>(cells_per_axis) +
           static_cast<std::size_t>(ix);
  };
  const std::size_t cell_count = cell_index(0, 0, cells_per_axis);

  // Cells each facet can reach: inside its vertices' box grown by the
  // allowance, and the cell's centre within allowance + half a cell diagonal
  // of its plane. Two passes (count, fill) into one compressed list.
  std::vector<std::size_t> start(cell_count + 1, 0);
  std::vector<int> cell_facets;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::size_t> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < cell_count; ++c) start[c + 1] += start[c];
      cell_facets.resize(start[cell_count]);
      fill.assign(start.begin(), start.end() - 1);
    }
    for (std::size_t f = 0; f < facets.size(); ++f) {
      Eigen::Vector3d box_lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector3d box_hi = -box_lo;
      for (const auto& vertex : facets[f].vertices) {
        box_lo = box_lo.cwiseMin(vertex);
        box_hi = box_hi.cwiseMax(vertex);
      }
      const double grow = allowance + inside_slack;
      std::array<int, 3> first{}, last{};
      for (int axis = 0; axis < 3; ++axis) {
        first[axis] = cell_coordinate(box_lo[axis] - grow, axis);
        last[axis] = cell_coordinate(box_hi[axis] + grow, axis);
      }
      for (int iz = first[2]; iz <= last[2]; ++iz) {
        for (int iy = first[1]; iy <= last[1]; ++iy) {
          for (int ix = first[0]; ix <= last[0]; ++ix) {
            const Eigen::Vector3d centre = lo + Eigen::Vector3d(ix + 0.5, iy + 0.5, iz + 0.5).cwiseProduct(cell);
            if (std::abs(frames[f].normal.dot(centre) + frames[f].offset) > allowance + cell_half_diagonal) continue;
            const std::size_t c = cell_index(ix, iy, iz);
            if (pass == 0) {
              ++start[c + 1];
            } else {
              cell_facets[fill[c]++] = static_cast<int>(f);
            }
          }
        }
      }
    }
  }

  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d p = points.col(i);
    const std::size_t c = cell_index(cell_coordinate(p.x(), 0), cell_coordinate(p.y(), 1), cell_coordinate(p.z(), 2));
    for (std::size_t k = start[c]; k < start[c + 1]; ++k) {
      const int f = cell_facets[k];
      const FacetFrame& frame = frames[static_cast<std::size_t>(f)];
      if (std::abs(frame.normal.dot(p) + frame.offset) > allowance) continue;
      if (!InsidePolygon(frame, p, inside_slack)) continue;
      found[static_cast<std::size_t>(f)].push_back(static_cast<int>(i));
    }
  }
}

/// The same with every point against every facet, facet by facet: for a few
/// facets (a thesis object has 6–12) cheaper than building the grid and
/// looking up each point's cell.
void FindDirectly(const Eigen::Matrix3Xd& points, const std::vector<FacetFrame>& frames, double allowance,
                  double inside_slack, std::vector<std::vector<int>>& found) {
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const FacetFrame& frame = frames[f];
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      const Eigen::Vector3d p = points.col(i);
      if (std::abs(frame.normal.dot(p) + frame.offset) > allowance) continue;
      if (!InsidePolygon(frame, p, inside_slack)) continue;
      found[f].push_back(static_cast<int>(i));
    }
  }
}

/// Up to this many facets, FindDirectly.
constexpr std::size_t kDirectFacets = 16;

}  // namespace

void AssignMemberPoints(const Eigen::Matrix3Xd& points, double allowance, double length_scale,
                        std::vector<HullFacet>& facets) {
  const Eigen::Index n = points.cols();
  if (n == 0 || facets.empty()) return;
  const double inside_slack = kDegenerateRelative * length_scale;
  std::vector<FacetFrame> frames;
  frames.reserve(facets.size());
  for (const auto& facet : facets) frames.push_back(MakeFrame(facet));
  std::vector<std::vector<int>> found(facets.size());
  if (facets.size() <= kDirectFacets) {
    FindDirectly(points, frames, allowance, inside_slack, found);
  } else {
    FindInGrid(points, facets, frames, allowance, length_scale, inside_slack, found);
  }
  for (std::size_t f = 0; f < facets.size(); ++f) {
    auto& members = facets[f].member_points;
    std::sort(members.begin(), members.end());
    std::vector<int> merged;
    merged.reserve(members.size() + found[f].size());
    std::set_union(members.begin(), members.end(), found[f].begin(), found[f].end(), std::back_inserter(merged));
    members = std::move(merged);
  }
}

}  // namespace grasp::internal

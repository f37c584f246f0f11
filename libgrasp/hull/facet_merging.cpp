// Merging of nearly coplanar hull triangles into convex polygonal facets
// (thesis §6.2.3: "an allowance was made for a point to be up to 2mm off of a
// facet plane and still be included in that plane"). docs/hull.md explains
// the method, the choices and how it relates to Qhull's centrum merging
// ("C-0.002"). One file (~730 lines): the merge, its plane fits and the
// polygon assembly are one algorithm whose steps share private state.
//
// A facet is a region of hull triangles with a plane: normal = the region's
// vector area Σ A_t n_t normalised (the area-weighted mean normal), through
// its area centroid Σ A_t c_t / Σ A_t. Every rule below tests the same plane
// the facet finally gets, so "every vertex within the allowance of its
// facet's plane" holds exactly. Its polygon is the 2-D convex hull of the
// region's vertices projected onto the plane, counter-clockwise about the
// outward normal, vertices kept at their 3-D positions.
//
//  1. Growth. Seeds in order of decreasing triangle area; a region grows over
//     its edge neighbours, nearest its plane first (a triangle's new vertex's
//     distance), and a neighbour joins if, with it, every vertex of the region
//     lies within the allowance of the refitted plane and its normal is within
//     kCoreAngle (25°) of the plane's. The angle limit keeps a face from
//     swallowing the edge slivers of the next face before that face forms (on
//     a hexagonal prism a sliver 60° off lies within 2 mm of both planes). A
//     triangle whose vertices all belong to the region already fills a notch
//     and may be tilted up to kNotchAngle (80°).
//  2. Convexity. The polygon must not cover much more than the region (or it
//     would also cover its neighbours' triangles, as a chamfer strip bent
//     around a cylinder's rim would): a grown region whose hull exceeds its
//     projected area by more than the larger of kConvexSlack (2 %) of it and a
//     band one allowance wide along its extent gives back its triangles
//     farthest from the seed until it does not; they seed regions later.
//  3. Merging. Growing one triangle at a time can leave a flat face in pieces
//     that only together are convex; adjacent regions (also across chains of
//     zero-area "dust" triangles) merge, as pairs and then as clusters, when
//     the union passes the same tests.
// Every order and tie-break is geometric (area, distance, centroid), never a
// point index, so the facets do not depend on the order of the input points.
#include <algorithm>
#include <cmath>
#include <queue>
#include <tuple>
#include <utility>
#include <vector>

#include "grasp/core/error.hpp"
#include "hull_internal.hpp"

namespace grasp::internal {
namespace {

struct TriangleData {
  Eigen::Vector3d vector_area = Eigen::Vector3d::Zero();  ///< ½ (b − a) × (c − a), outward [m²]
  double area = 0.0;                                      ///< (6-6) [m²]
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();       ///< unit outward, zero if area is 0
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();     ///< (6-7) [m]
};

/// Strict weak order "a comes before b": larger area first, then the
/// lexicographically smaller centroid (ties only between congruent triangles).
bool ComesBefore(const TriangleData& a, const TriangleData& b) {
  if (a.area != b.area) return a.area > b.area;
  for (int k = 0; k < 3; ++k) {
    if (a.centroid[k] != b.centroid[k]) return a.centroid[k] < b.centroid[k];
  }
  return false;
}

/// neighbour[3 t + k] = the triangle across edge (v_k, v_k+1) of triangle t;
/// `local` holds compact vertex ids in [0, vertex_count). Linear time: each
/// vertex lists its outgoing half-edges, and the twin of a → b is the b → a
/// among b's (a hull vertex has a handful).
std::vector<int> BuildNeighbours(const std::vector<std::array<int, 3>>& local, std::size_t vertex_count) {
  std::vector<int> start(vertex_count + 1, 0);
  for (const auto& t : local) {
    for (const int v : t) ++start[static_cast<std::size_t>(v) + 1];
  }
  for (std::size_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<int> outgoing(static_cast<std::size_t>(start[vertex_count]));  // half-edge ids 3 t + k
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < local.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      outgoing[static_cast<std::size_t>(fill[static_cast<std::size_t>(local[t][k])]++)] = static_cast<int>(3 * t) + k;
    }
  }
  auto head = [&](int half_edge) {
    return local[static_cast<std::size_t>(half_edge / 3)][static_cast<std::size_t>((half_edge % 3 + 1) % 3)];
  };
  std::vector<int> neighbour(3 * local.size(), -1);
  for (std::size_t t = 0; t < local.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int from = local[t][k];
      const int to = local[t][(k + 1) % 3];
      for (int e = start[static_cast<std::size_t>(to)]; e < start[static_cast<std::size_t>(to) + 1]; ++e) {
        if (head(outgoing[static_cast<std::size_t>(e)]) == from) {
          neighbour[3 * t + static_cast<std::size_t>(k)] = outgoing[static_cast<std::size_t>(e)] / 3;
          break;
        }
      }
      GRASP_CHECK(neighbour[3 * t + static_cast<std::size_t>(k)] >= 0,
                  "the hull triangulation is not a closed 2-manifold (an edge has no twin)");
    }
  }
  return neighbour;
}

/// Growth joins only triangles whose normal is within this angle of the
/// region's (docs/hull.md): far above the tilt of noise triangles on a flat
/// face, far below the 60° between the sides of a hexagonal prism. [rad]
constexpr double kCoreAngle = 25.0 * 3.14159265358979323846 / 180.0;

/// A notch-filling triangle may be tilted up to this from the region's plane. [rad]
constexpr double kNotchAngle = 80.0 * 3.14159265358979323846 / 180.0;

/// How much of its polygon a region may leave uncovered (see the convexity
/// test in MergeCoplanarTriangles).
constexpr double kConvexSlack = 0.02;

/// A growing region: sums that define its plane, and its vertices.
struct Region {
  Eigen::Vector3d vector_area = Eigen::Vector3d::Zero();  ///< Σ A_t n_t [m²]
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();       ///< Σ A_t c_t [m³]
  double area = 0.0;                                      ///< Σ A_t [m²]
  std::vector<int> vertices;                              ///< local vertex ids
  double hull_area = 0.0;  ///< area of the convex hull of the vertices in the plane [m²]
};

/// The plane of a region with sums (vector_area, moment, area).
struct Plane {
  Eigen::Vector3d normal;
  Eigen::Vector3d point;
};

bool PlaneOf(const Eigen::Vector3d& vector_area, const Eigen::Vector3d& moment, double area, Plane& plane) {
  const double norm = vector_area.norm();
  if (!(norm > 0.0) || !(area > 0.0)) return false;
  plane.normal = vector_area / norm;
  plane.point = moment / area;
  return true;
}

/// Points projected into a plane's frame (u, v, normal), right-handed, so
/// counter-clockwise in (u, v) is counter-clockwise about the normal; and
/// their 2-D convex hull. Reused across calls to avoid allocations.
class PlaneProjector {
 public:
  struct Projected {
    double x, y;
    int index;
  };

  PlaneProjector() = default;
  PlaneProjector(const Eigen::Vector3d& normal, const Eigen::Vector3d& origin, double length_scale) {
    Reset(normal, origin, length_scale);
  }

  void Reset(const Eigen::Vector3d& normal, const Eigen::Vector3d& origin, double length_scale) {
    const Eigen::Vector3d abs = normal.cwiseAbs();
    const Eigen::Vector3d axis = (abs.x() <= abs.y() && abs.x() <= abs.z()) ? Eigen::Vector3d::UnitX()
                                 : (abs.y() <= abs.z())                      ? Eigen::Vector3d::UnitY()
                                                                             : Eigen::Vector3d::UnitZ();
    u_ = normal.cross(axis).normalized();
    v_ = normal.cross(u_);
    origin_ = origin;
    // Turns smaller than this (twice a triangle area, m²) count as straight,
    // so exactly collinear boundary points are not polygon corners.
    straight_ = 1e-14 * length_scale * length_scale;
    points_.clear();
  }

  void Add(const Eigen::Vector3d& point, int index) {
    const Eigen::Vector3d d = point - origin_;
    points_.push_back({u_.dot(d), v_.dot(d), index});
  }

  /// Andrew's monotone chain, counter-clockwise, (nearly) collinear points dropped.
  const std::vector<Projected>& Hull() {
    std::sort(points_.begin(), points_.end(), [](const Projected& a, const Projected& b) {
      return a.x != b.x ? a.x < b.x : a.y < b.y;
    });
    auto cross = [](const Projected& o, const Projected& a, const Projected& b) {
      return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    hull_.resize(2 * points_.size() + 1);
    std::size_t k = 0;
    for (const auto& p : points_) {
      while (k >= 2 && cross(hull_[k - 2], hull_[k - 1], p) <= 0.0) --k;
      hull_[k++] = p;
    }
    for (std::size_t i = points_.size() - 1, lower = k + 1; i-- > 0;) {
      while (k >= lower && cross(hull_[k - 2], hull_[k - 1], points_[i]) <= 0.0) --k;
      hull_[k++] = points_[i];
    }
    hull_.resize(k > 0 ? k - 1 : 0);  // the last point repeats the first
    // The chain pops only exact non-left turns: popping nearly straight ones
    // there can drop a true corner (points along an edge arrive in the order of
    // their rounding noise, not along the edge). Vertices whose turn between
    // their neighbours on the finished hull is straight within the tolerance
    // go afterwards.
    for (bool dropped = true; dropped && hull_.size() > 3;) {
      dropped = false;
      for (std::size_t i = 0; i < hull_.size() && hull_.size() > 3; ++i) {
        const Projected& prev = hull_[(i + hull_.size() - 1) % hull_.size()];
        const Projected& next = hull_[(i + 1) % hull_.size()];
        if (cross(prev, hull_[i], next) <= straight_) {
          hull_.erase(hull_.begin() + static_cast<std::ptrdiff_t>(i));
          dropped = true;
          break;
        }
      }
    }
    return hull_;
  }

  /// Diagonal of the bounding box of the last Hull() in the plane. [m]
  [[nodiscard]] double HullExtent() const {
    if (hull_.empty()) return 0.0;
    double x0 = hull_[0].x, x1 = x0, y0 = hull_[0].y, y1 = y0;
    for (const auto& p : hull_) {
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
    return std::hypot(x1 - x0, y1 - y0);
  }

  /// Area of Hull(). [m²]
  double HullArea() {
    const std::vector<Projected>& hull = Hull();
    double twice = 0.0;
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Projected& a = hull[i];
      const Projected& b = hull[(i + 1) % hull.size()];
      twice += a.x * b.y - b.x * a.y;
    }
    return 0.5 * twice;
  }

 private:
  Eigen::Vector3d u_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v_ = Eigen::Vector3d::UnitY();
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double straight_ = 0.0;
  std::vector<Projected> points_;
  std::vector<Projected> hull_;
};

}  // namespace

std::vector<int> ConvexPolygonAbout(const Eigen::Matrix3Xd& points, const std::vector<int>& indices,
                                    const Eigen::Vector3d& normal, double length_scale) {
  GRASP_CHECK(indices.size() >= 3, "a facet polygon needs at least 3 vertices");
  PlaneProjector projector(normal, points.col(indices.front()), length_scale);
  for (const int index : indices) projector.Add(points.col(index), index);
  const std::vector<PlaneProjector::Projected>& hull = projector.Hull();
  GRASP_CHECK(hull.size() >= 3, "a merged facet projected onto its plane has no area");
  std::vector<int> order;
  order.reserve(hull.size());
  for (const auto& p : hull) order.push_back(p.index);
  return order;
}

std::vector<HullFacet> MergeCoplanarTriangles(const Eigen::Matrix3Xd& points,
                                              const std::vector<std::array<int, 3>>& triangles,
                                              const std::vector<int>& vertex_indices, double allowance,
                                              double length_scale) {
  const std::size_t triangle_count = triangles.size();
  const double dust_area = kDustAreaRelative * length_scale * length_scale;
  const double core_cos = std::cos(kCoreAngle);
  PlaneProjector projector;
  const double notch_cos = std::cos(kNotchAngle);
  // Nearly convex: the convex hull of the points in `projector` exceeds the
  // region's projected area by at most kConvexSlack of it, or by a band as
  // wide as the allowance (at least 1e-3 L) along the hull's extent.
  const double band = std::max(allowance, 1e-3 * length_scale);
  // A step that does not increase the excess (hull area − projected area)
  // of what it joins is also accepted, so growth and merging can pass
  // through transient notches. `hull_area` receives the new hull's area.
  auto nearly_convex = [&](double projected, double excess_before, double& hull_area) {
    hull_area = projector.HullArea();
    const double excess = hull_area - projected;
    return excess <= std::max(excess_before, std::max(kConvexSlack * projected, band * projector.HullExtent()));
  };

  // Local (compact) vertex ids, so per-vertex scratch is O(hull), not O(cloud).
  const std::vector<int>& vertex_points = vertex_indices;
  auto local_id = [&](int point) {
    return static_cast<int>(std::lower_bound(vertex_points.begin(), vertex_points.end(), point) -
                            vertex_points.begin());
  };
  std::vector<std::array<int, 3>> local(triangle_count);
  std::vector<TriangleData> data(triangle_count);
  for (std::size_t t = 0; t < triangle_count; ++t) {
    const Eigen::Vector3d a = points.col(triangles[t][0]);
    const Eigen::Vector3d b = points.col(triangles[t][1]);
    const Eigen::Vector3d c = points.col(triangles[t][2]);
    for (int k = 0; k < 3; ++k) local[t][k] = local_id(triangles[t][k]);
    // (6-4 … 6-7) for each hull triangle.
    data[t].vector_area = 0.5 * (b - a).cross(c - a);
    data[t].area = data[t].vector_area.norm();
    if (data[t].area > 0.0) data[t].normal = data[t].vector_area / data[t].area;
    data[t].centroid = (a + b + c) / 3.0;
  }
  const std::vector<int> neighbour = BuildNeighbours(local, vertex_points.size());
  auto neighbour_of = [&](int t, int k) {
    return neighbour[3 * static_cast<std::size_t>(t) + static_cast<std::size_t>(k)];
  };
  auto is_dust = [&](int t) { return data[static_cast<std::size_t>(t)].area < dust_area; };
  auto vertex_position = [&](int v) { return points.col(vertex_points[static_cast<std::size_t>(v)]); };

  std::vector<int> seeds(triangle_count);
  for (std::size_t t = 0; t < triangle_count; ++t) seeds[t] = static_cast<int>(t);
  std::sort(seeds.begin(), seeds.end(), [&](int a, int b) { return ComesBefore(data[a], data[b]); });

  std::vector<int> region_of(triangle_count, -1);
  std::vector<Region> regions;
  std::vector<int> vertex_region(vertex_points.size(), -1);
  // A candidate is tested again only after its region has grown.
  std::vector<int> tested_region(triangle_count, -1);
  std::vector<std::size_t> tested_size(triangle_count, 0);
  // The frontier: candidates nearest the region's plane first (their new
  // vertices' distance from it), so a region grows compactly (on a curved
  // surface: along the flat direction first, into a straight strip) and
  // fills notches (distance 0) at once. Keys are computed when pushed and
  // refreshed when popped if the region has grown since.
  struct Candidate {
    double key;            // [m]
    int triangle;
    std::size_t version;   // region size when the key was computed
  };
  auto lower_priority = [&](const Candidate& a, const Candidate& b) {
    if (a.key != b.key) return a.key > b.key;
    return ComesBefore(data[static_cast<std::size_t>(b.triangle)], data[static_cast<std::size_t>(a.triangle)]);
  };
  std::priority_queue<Candidate, std::vector<Candidate>, decltype(lower_priority)> frontier(lower_priority);

  // Sums of a set of triangles, and its vertices.
  auto refit = [&](Region& region, const std::vector<int>& tris) {
    region.vector_area.setZero();
    region.moment.setZero();
    region.area = 0.0;
    region.vertices.clear();
    for (const int t : tris) {
      region.vector_area += data[static_cast<std::size_t>(t)].vector_area;
      region.moment += data[static_cast<std::size_t>(t)].area * data[static_cast<std::size_t>(t)].centroid;
      region.area += data[static_cast<std::size_t>(t)].area;
      region.vertices.insert(region.vertices.end(), local[static_cast<std::size_t>(t)].begin(),
                             local[static_cast<std::size_t>(t)].end());
    }
    std::sort(region.vertices.begin(), region.vertices.end());
    region.vertices.erase(std::unique(region.vertices.begin(), region.vertices.end()), region.vertices.end());
  };
  // Loads a region's vertices, projected onto its plane, into `projector`;
  // returns whether every one lies within the allowance of that plane.
  auto load_and_fit = [&](const Region& region) {
    Plane plane;
    if (!PlaneOf(region.vector_area, region.moment, region.area, plane)) return false;
    projector.Reset(plane.normal, plane.point, length_scale);
    bool fits = true;
    for (const int v : region.vertices) {
      projector.Add(vertex_position(v), v);
      fits = fits && std::abs(plane.normal.dot(vertex_position(v) - plane.point)) <= allowance;
    }
    return fits;
  };

  // Grows a new region from `seed` over unassigned triangles.
  auto grow_from = [&](int seed) {
    const int r = static_cast<int>(regions.size());
    regions.emplace_back();
    Region& region = regions.back();
    std::size_t member_triangles = 0;
    std::vector<int> triangles_of_region;
    Plane current;
    // Distance from the current plane of the candidate's vertices that are not yet in the region.
    auto key_of = [&](int t) {
      double key = 0.0;
      for (const int v : local[static_cast<std::size_t>(t)]) {
        if (vertex_region[v] != r) key = std::max(key, std::abs(current.normal.dot(vertex_position(v) - current.point)));
      }
      return key;
    };
    auto accept = [&](int t) {
      region_of[t] = r;
      ++member_triangles;
      triangles_of_region.push_back(t);
      region.vector_area += data[t].vector_area;
      region.moment += data[t].area * data[t].centroid;
      region.area += data[t].area;
      for (const int v : local[t]) {
        if (vertex_region[v] != r) {
          vertex_region[v] = r;
          region.vertices.push_back(v);
        }
      }
      GRASP_CHECK(PlaneOf(region.vector_area, region.moment, region.area, current), "a facet region has no area");
      for (int k = 0; k < 3; ++k) {
        const int next = neighbour_of(t, k);
        if (region_of[next] == -1) frontier.push({key_of(next), next, member_triangles});
      }
    };
    accept(seed);
    while (!frontier.empty()) {
      const Candidate candidate = frontier.top();
      frontier.pop();
      const int u = candidate.triangle;
      if (region_of[u] != -1) continue;
      if (candidate.version != member_triangles) {
        // The region has grown since the key was computed: refresh it, and
        // let a nearer candidate go first.
        const double key = key_of(u);
        if (!frontier.empty() && lower_priority(Candidate{key, u, member_triangles}, frontier.top())) {
          frontier.push({key, u, member_triangles});
          continue;
        }
      }
      if (tested_region[u] == r && tested_size[u] == member_triangles) continue;
      tested_region[u] = r;
      tested_size[u] = member_triangles;
      Plane plane;
      if (!PlaneOf(region.vector_area + data[u].vector_area, region.moment + data[u].area * data[u].centroid,
                   region.area + data[u].area, plane)) {
        continue;
      }
      // A triangle whose vertices all belong to the region already fills a
      // notch of its boundary and adds nothing to the facet polygon (which
      // covers the notch anyway): it may be tilted up to kNotchAngle. Dust
      // (no reliable normal) joins only that way, so it never brings in a
      // vertex from across an edge.
      const double cos = data[u].normal.dot(plane.normal);
      const bool fills_notch =
          std::all_of(local[u].begin(), local[u].end(), [&](int v) { return vertex_region[v] == r; });
      if (is_dust(u) ? !fills_notch : !(cos > (fills_notch ? notch_cos : core_cos))) continue;
      auto within = [&](int v) { return std::abs(plane.normal.dot(vertex_position(v) - plane.point)) <= allowance; };
      bool ok = std::all_of(region.vertices.begin(), region.vertices.end(), within);
      for (int k = 0; ok && k < 3; ++k) ok = within(local[u][k]);
      if (ok) accept(u);
    }
    // Nearly convex. The facet polygon is the convex hull of the region's
    // vertices, so the region must nearly fill it, or the polygon would also
    // cover its neighbours' triangles (a strip bent within its plane, like
    // the chamfer around a cylinder's rim). If it does not, the triangles
    // farthest from the seed leave it (they seed regions of their own later)
    // until it does and its vertices still fit its refitted plane.
    double hull_area = 0.0;
    bool fits = load_and_fit(region);
    if (fits && nearly_convex(region.vector_area.norm(), 0.0, hull_area)) {
      region.hull_area = hull_area;
      return;
    }
    const Eigen::Vector3d origin = data[static_cast<std::size_t>(seed)].centroid;
    std::stable_sort(triangles_of_region.begin() + 1, triangles_of_region.end(), [&](int a, int b) {
      return (data[static_cast<std::size_t>(a)].centroid - origin).squaredNorm() <
             (data[static_cast<std::size_t>(b)].centroid - origin).squaredNorm();
    });
    while (triangles_of_region.size() > 1) {
      const int t = triangles_of_region.back();
      triangles_of_region.pop_back();
      region_of[static_cast<std::size_t>(t)] = -1;
      refit(region, triangles_of_region);
      fits = load_and_fit(region);
      if (fits && nearly_convex(region.vector_area.norm(), 0.0, hull_area)) break;
    }
    (void)load_and_fit(region);  // a lone seed always fits
    region.hull_area = projector.HullArea();
  };
  // Seeds largest first: each face's plane is set by its big triangles before
  // slivers are decided, and a face forms before its neighbours' edge slivers
  // (which the angle limit keeps out of it) seed facets of their own.
  for (const int seed : seeds) {
    if (region_of[seed] == -1 && !is_dust(seed)) grow_from(seed);
  }

  std::vector<std::vector<int>> members(regions.size());
  for (std::size_t t = 0; t < triangle_count; ++t) {
    if (region_of[t] >= 0) members[static_cast<std::size_t>(region_of[t])].push_back(static_cast<int>(t));
  }
  auto vertices_of = [&](const std::vector<int>& tris, std::vector<int>& out) {
    out.clear();
    for (const int t : tris) {
      out.insert(out.end(), local[static_cast<std::size_t>(t)].begin(), local[static_cast<std::size_t>(t)].end());
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  };

  // Region merging. Growing one triangle at a time cannot pass a row of
  // triangles that only together keep a region convex, so a flat face can end
  // up in a few pieces; two adjacent regions merge when the union passes the
  // same tests as a triangle: both normals within kCoreAngle of the union's,
  // every vertex within the allowance of its plane, nearly convex. Passes
  // repeat until nothing merges; larger pairs first.
  // Adjacent region pairs (a < b). Regions count as adjacent across an edge
  // and across a chain of dust triangles (which belong to no region): a sliver
  // of zero area inside a flat face must not split it.
  auto region_pairs = [&]() {
    std::vector<std::pair<int, int>> pairs;
    std::vector<int> component(triangle_count, -1);
    std::vector<int> stack, touching;
    for (std::size_t t = 0; t < triangle_count; ++t) {
      const int a = region_of[t];
      if (a >= 0) {
        for (int k = 0; k < 3; ++k) {
          const int b = region_of[static_cast<std::size_t>(neighbour_of(static_cast<int>(t), k))];
          if (b >= 0 && a != b) pairs.emplace_back(std::min(a, b), std::max(a, b));
        }
      } else if (component[t] < 0) {
        touching.clear();
        stack.assign(1, static_cast<int>(t));
        component[t] = static_cast<int>(t);
        while (!stack.empty()) {
          const int d = stack.back();
          stack.pop_back();
          for (int k = 0; k < 3; ++k) {
            const int next = neighbour_of(d, k);
            if (region_of[static_cast<std::size_t>(next)] >= 0) {
              touching.push_back(region_of[static_cast<std::size_t>(next)]);
            } else if (component[static_cast<std::size_t>(next)] < 0) {
              component[static_cast<std::size_t>(next)] = static_cast<int>(t);
              stack.push_back(next);
            }
          }
        }
        std::sort(touching.begin(), touching.end());
        touching.erase(std::unique(touching.begin(), touching.end()), touching.end());
        for (std::size_t i = 0; i < touching.size(); ++i) {
          for (std::size_t j = i + 1; j < touching.size(); ++j) pairs.emplace_back(touching[i], touching[j]);
        }
      }
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    return pairs;
  };

  // The union of some regions' vertices, without sorting (a stamp per vertex).
  std::vector<int> vertex_stamp(vertex_points.size(), -1);
  int stamp = 0;
  auto union_of = [&](const std::vector<int>& which, std::vector<int>& out) {
    out.clear();
    ++stamp;
    for (const int c : which) {
      for (const int v : regions[static_cast<std::size_t>(c)].vertices) {
        if (vertex_stamp[static_cast<std::size_t>(v)] != stamp) {
          vertex_stamp[static_cast<std::size_t>(v)] = stamp;
          out.push_back(v);
        }
      }
    }
  };

  std::vector<int> union_vertices;
  for (bool merged = true; merged;) {
    merged = false;
    std::vector<std::pair<int, int>> pairs = region_pairs();
    auto pair_area = [&](const std::pair<int, int>& p) {
      return regions[static_cast<std::size_t>(p.first)].area + regions[static_cast<std::size_t>(p.second)].area;
    };
    std::stable_sort(pairs.begin(), pairs.end(),
                     [&](const auto& x, const auto& y) { return pair_area(x) > pair_area(y); });
    std::vector<bool> changed(regions.size(), false);
    for (const auto& [a, b] : pairs) {
      if (changed[static_cast<std::size_t>(a)] || changed[static_cast<std::size_t>(b)]) continue;  // next pass
      Region& ra = regions[static_cast<std::size_t>(a)];
      Region& rb = regions[static_cast<std::size_t>(b)];
      Plane pa, pb, plane;
      if (!PlaneOf(ra.vector_area, ra.moment, ra.area, pa) || !PlaneOf(rb.vector_area, rb.moment, rb.area, pb) ||
          !PlaneOf(ra.vector_area + rb.vector_area, ra.moment + rb.moment, ra.area + rb.area, plane)) {
        continue;
      }
      // The larger region sets the direction (within kCoreAngle); the smaller
      // may be a tilted sliver or noise piece (within kNotchAngle) as long as
      // all its vertices fit the union's plane.
      const bool a_larger = ra.area >= rb.area;
      const double larger_cos = (a_larger ? pa : pb).normal.dot(plane.normal);
      const double smaller_cos = (a_larger ? pb : pa).normal.dot(plane.normal);
      if (!(larger_cos > core_cos) || !(smaller_cos > notch_cos)) continue;
      union_of({a, b}, union_vertices);
      const bool within = std::all_of(union_vertices.begin(), union_vertices.end(), [&](int v) {
        return std::abs(plane.normal.dot(vertex_position(v) - plane.point)) <= allowance;
      });
      if (!within) continue;
      projector.Reset(plane.normal, plane.point, length_scale);
      for (const int v : union_vertices) projector.Add(vertex_position(v), v);
      double hull_area = 0.0;
      if (!nearly_convex((ra.vector_area + rb.vector_area).norm(),
                         (ra.hull_area - ra.vector_area.norm()) + (rb.hull_area - rb.vector_area.norm()), hull_area)) {
        continue;
      }
      ra.hull_area = hull_area;
      // Merge b into a.
      ra.vector_area += rb.vector_area;
      ra.moment += rb.moment;
      ra.area += rb.area;
      ra.vertices = union_vertices;
      auto& mb = members[static_cast<std::size_t>(b)];
      for (const int t : mb) region_of[static_cast<std::size_t>(t)] = a;
      auto& ma = members[static_cast<std::size_t>(a)];
      ma.insert(ma.end(), mb.begin(), mb.end());
      mb.clear();
      rb = Region{};
      changed[static_cast<std::size_t>(a)] = true;
      changed[static_cast<std::size_t>(b)] = true;
      merged = true;
    }
  }

  // Cluster merging: pieces of one flat face that only together are convex
  // (a pinwheel of four, or pieces parted by tilted noise triangles) never
  // pass as pairs. Each region, largest first, tries to take at once every
  // region reachable from it through neighbours that are parallel to it
  // (within kCoreAngle) or lie within the allowance of its plane (tilted up
  // to kNotchAngle).
  std::vector<std::vector<int>> region_neighbours(regions.size());
  auto build_region_neighbours = [&]() {
    for (auto& list : region_neighbours) list.clear();
    for (const auto& [a, b] : region_pairs()) {
      region_neighbours[static_cast<std::size_t>(a)].push_back(b);
      region_neighbours[static_cast<std::size_t>(b)].push_back(a);
    }
  };
  for (bool merged = true; merged;) {
    merged = false;
    build_region_neighbours();
    std::vector<int> by_area;
    for (std::size_t r = 0; r < regions.size(); ++r) {
      if (!members[r].empty()) by_area.push_back(static_cast<int>(r));
    }
    std::stable_sort(by_area.begin(), by_area.end(), [&](int a, int b) {
      return regions[static_cast<std::size_t>(a)].area > regions[static_cast<std::size_t>(b)].area;
    });
    std::vector<bool> changed(regions.size(), false);
    for (const int a : by_area) {
      if (changed[static_cast<std::size_t>(a)]) continue;
      Plane pa;
      if (!PlaneOf(regions[static_cast<std::size_t>(a)].vector_area, regions[static_cast<std::size_t>(a)].moment,
                   regions[static_cast<std::size_t>(a)].area, pa)) {
        continue;
      }
      std::vector<int> cluster = {a};
      for (std::size_t i = 0; i < cluster.size(); ++i) {
        for (const int b : region_neighbours[static_cast<std::size_t>(cluster[i])]) {
          if (changed[static_cast<std::size_t>(b)] || std::find(cluster.begin(), cluster.end(), b) != cluster.end()) {
            continue;
          }
          const Region& rb = regions[static_cast<std::size_t>(b)];
          Plane pb;
          if (!PlaneOf(rb.vector_area, rb.moment, rb.area, pb)) continue;
          const bool parallel = pb.normal.dot(pa.normal) > core_cos;
          const bool fits = pb.normal.dot(pa.normal) > notch_cos &&
                            std::all_of(rb.vertices.begin(), rb.vertices.end(), [&](int v) {
                              return std::abs(pa.normal.dot(vertex_position(v) - pa.point)) <= allowance;
                            });
          if (parallel || fits) cluster.push_back(b);
        }
      }
      if (cluster.size() < 3) continue;  // pairs were tried above
      Region merged_region;
      double excess_before = 0.0;
      for (const int c : cluster) {
        const Region& rc = regions[static_cast<std::size_t>(c)];
        merged_region.vector_area += rc.vector_area;
        merged_region.moment += rc.moment;
        merged_region.area += rc.area;
        excess_before += rc.hull_area - rc.vector_area.norm();
      }
      union_of(cluster, merged_region.vertices);
      const auto& vertices = merged_region.vertices;
      Plane plane;
      if (!PlaneOf(merged_region.vector_area, merged_region.moment, merged_region.area, plane)) continue;
      const bool fits = pa.normal.dot(plane.normal) > core_cos &&
                        std::all_of(cluster.begin(), cluster.end(), [&](int c) {
        const Region& rc = regions[static_cast<std::size_t>(c)];
        Plane pc;
        return PlaneOf(rc.vector_area, rc.moment, rc.area, pc) && pc.normal.dot(plane.normal) > notch_cos;
      }) && std::all_of(vertices.begin(), vertices.end(), [&](int v) {
        return std::abs(plane.normal.dot(vertex_position(v) - plane.point)) <= allowance;
      });
      if (!fits) continue;
      projector.Reset(plane.normal, plane.point, length_scale);
      for (const int v : vertices) projector.Add(vertex_position(v), v);
      if (!nearly_convex(merged_region.vector_area.norm(), excess_before, merged_region.hull_area)) continue;
      for (std::size_t i = 1; i < cluster.size(); ++i) {
        auto& mc = members[static_cast<std::size_t>(cluster[i])];
        for (const int t : mc) region_of[static_cast<std::size_t>(t)] = a;
        members[static_cast<std::size_t>(a)].insert(members[static_cast<std::size_t>(a)].end(), mc.begin(), mc.end());
        mc.clear();
        regions[static_cast<std::size_t>(cluster[i])] = Region{};
      }
      regions[static_cast<std::size_t>(a)] = std::move(merged_region);
      for (const int c : cluster) changed[static_cast<std::size_t>(c)] = true;
      merged = true;
    }
  }

  std::vector<HullFacet> facets;
  facets.reserve(regions.size());
  std::vector<int> region_vertices;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    if (members[r].empty()) continue;
    const Region& region = regions[r];
    Plane plane;
    GRASP_CHECK(PlaneOf(region.vector_area, region.moment, region.area, plane), "a facet region has no area");
    HullFacet facet;
    facet.normal = plane.normal;
    facet.offset = -plane.normal.dot(plane.point);  // N·x + D = 0 (6-19)
    vertices_of(members[r], region_vertices);
    std::vector<int> region_points;
    region_points.reserve(region_vertices.size());
    for (const int v : region_vertices) region_points.push_back(vertex_points[static_cast<std::size_t>(v)]);
    std::sort(region_points.begin(), region_points.end());
    for (const int index : ConvexPolygonAbout(points, region_points, plane.normal, length_scale)) {
      facet.vertices.push_back(points.col(index));
    }
    const PolygonAreaCentroid fan = FanAreaCentroid(facet.vertices);  // (6-4 … 6-11)
    facet.area = fan.area;
    facet.centroid = fan.centroid;
    facet.member_points = std::move(region_points);
    facets.push_back(std::move(facet));
  }

  std::sort(facets.begin(), facets.end(), [](const HullFacet& a, const HullFacet& b) {
    if (a.area != b.area) return a.area > b.area;
    return std::lexicographical_compare(a.centroid.data(), a.centroid.data() + 3, b.centroid.data(),
                                        b.centroid.data() + 3);
  });
  return facets;
}

}  // namespace grasp::internal


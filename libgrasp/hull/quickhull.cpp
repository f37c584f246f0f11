// Our quickhull (Barber, Dobkin & Huhdanpaa 1996) of a 3-D cloud, with every
// combinatorial decision — is point p strictly outside triangle (a, b, c)? —
// made exactly: a floating-point orientation determinant with Shewchuk's
// static error bound (Shewchuk 1997, orient3d's `o3derrboundA`), and where the
// bound cannot decide the sign, CGAL's exact predicate (ExactOrientation,
// cgal_hull.cpp). The floating-point distances only choose which outside point
// is inserted next (the farthest), never what the hull is. For a cloud of
// ordinary coordinates (InBoundRange: no product can underflow) each face's
// plane has one bound for all the cloud's points, from its bounding box
// (CloudBound), so a test is a dot product and two comparisons.
//
// Why exact decisions make the simple algorithm correct (no merging, no
// thick facets, unlike Qhull's floating-point quickhull):
// - A point on the plane of a facet is not outside it, so the hull is the
//   exact convex hull of the points inserted, triangulated: adjacent
//   triangles may be coplanar (sampled faces of a box often are), never
//   folded.
// - The facets visible from an outside point ("eye") of a convex polytope form
//   a disk, so its horizon is one cycle of edges; each horizon edge with the
//   eye makes a new triangle, and the new triangles link up in a cone.
// - An outside point of a removed facet that is outside the new hull is
//   outside one of the new triangles (the segment from the removed facet to the
//   point leaves the new hull above the removed facet's plane, where only new
//   triangles are), so the outside points are re-assigned among the new
//   triangles only, as in Qhull.
//
// The faces are processed farthest point first (a max-heap on the distance of
// each face's farthest outside point): fewer inserted points are buried by
// later ones than in last-made-first order, −30 to −45 % time at 2.7k points.
//
// The outside points of the removed faces are re-assigned face by face, with
// no branch per point (AssignAll): −14 to −22 % at 2.7k points.
//
// Cost: ~0.05–0.1 µs per input point at 1k–10k points against ~0.35–0.4 µs
// for CGAL's convex_hull_3 on the same clouds (bench_hull: BM_HullTriangles,
// docs/performance.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "grasp/core/error.hpp"
#include "hull_internal.hpp"

namespace grasp::internal {
namespace {

/// Shewchuk's ε (half an ulp of 1) and the error bound of his orient3d
/// evaluated in doubles from double inputs: |det − exact| ≤ kOrientBound·permanent
/// (Shewchuk 1997, "Adaptive precision floating-point arithmetic and fast
/// robust geometric predicates", o3derrboundA).
constexpr double kHalfUlp = 0.5 * std::numeric_limits<double>::epsilon();
constexpr double kOrientBound = (7.0 + 56.0 * kHalfUlp) * kHalfUlp;
/// Below this permanent the products may underflow and the bound does not hold.
constexpr double kTinyPermanent = 1e-250;

/// The side test's operands, per axis: the differences u = b − a, v = c − a,
/// w = p − a, the normal n = u × v and the minors' magnitudes
/// m_i = |u_j v_k| + |u_k v_j|. det[u, v, w] = w·n is evaluated in the same
/// tree of operations as Shewchuk's orient3d (nine differences, six products,
/// three minors, three products, two sums; here expanded along w instead of
/// along z), so his bound holds with the permanent Σ_i |w_i| m_i.
Eigen::Vector3d Minors(const double* a, const double* b, const double* c) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  return {std::abs(uy * vz) + std::abs(uz * vy), std::abs(uz * vx) + std::abs(ux * vz),
          std::abs(ux * vy) + std::abs(uy * vx)};
}
Eigen::Vector3d Normal(const double* a, const double* b, const double* c) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  return {uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
}

/// Whether a cloud's coordinates allow one error bound per plane: each is 0
/// or of magnitude in [2⁻²⁰⁰, 2²⁰⁰] (about 6e-61 to 1.6e60 m). Then a nonzero
/// difference of two coordinates is at least 2⁻²⁵² (an ulp of the smaller),
/// a nonzero minor at least 2⁻⁵⁵⁶ and a nonzero product in w·n at least
/// 2⁻⁸⁰⁸, far above the smallest normal double (2⁻¹⁰²²), and nothing comes
/// near overflow: no operation underflows, which Shewchuk's bound assumes.
bool InBoundRange(const Eigen::Matrix3Xd& points) {
  constexpr double kSmallest = 0x1p-200;
  constexpr double kLargest = 0x1p200;
  const double* x = points.data();
  for (Eigen::Index i = 0; i < 3 * points.cols(); ++i) {
    const double magnitude = std::abs(x[i]);
    if (magnitude > kLargest || (magnitude < kSmallest && magnitude != 0.0)) return false;
  }
  return true;
}

/// The side test of one plane for every point of a cloud inside a box of
/// extents E (max − min per axis): |w_i| ≤ E_i for any two of its points, so
/// (rounding being monotone) the computed permanent of any side test is at
/// most the computed Σ_i E_i m_i, and kOrientBound times that bounds the
/// error of w·n for every point at once. Valid when InBoundRange holds.
double CloudBound(const Eigen::Vector3d& minors, const Eigen::Vector3d& extent) {
  return kOrientBound * (extent.x() * minors.x() + extent.y() * minors.y() + extent.z() * minors.z());
}

/// The exact side test with a per-plane error bound valid for p (CloudBound);
/// `distance` is (p − a)·n in doubles.
inline bool AboveWithBound(const double* a, const double* b, const double* c, const double* p,
                           const Eigen::Vector3d& normal, double bound, double& distance) {
  distance = (p[0] - a[0]) * normal.x() + (p[1] - a[1]) * normal.y() + (p[2] - a[2]) * normal.z();
  if (distance > bound) return true;
  if (distance < -bound) return false;
  return ExactOrientation(a, b, c, p) > 0;
}

/// The exact side test with a per-test error bound: for clouds outside the
/// range of one bound per plane (InBoundRange).
bool AboveWithPermanent(const double* a, const double* b, const double* c, const double* p,
                        const Eigen::Vector3d& normal, double& distance) {
  const double wx = p[0] - a[0], wy = p[1] - a[1], wz = p[2] - a[2];
  distance = wx * normal.x() + wy * normal.y() + wz * normal.z();
  const Eigen::Vector3d minors = Minors(a, b, c);
  const double permanent = std::abs(wx) * minors.x() + std::abs(wy) * minors.y() + std::abs(wz) * minors.z();
  if (permanent > kTinyPermanent) {
    const double bound = kOrientBound * permanent;
    if (distance > bound) return true;
    if (distance < -bound) return false;
  }
  return ExactOrientation(a, b, c, p) > 0;
}

/// A hull triangle with its plane prepared for the exact side test:
/// (p − a)·n with n = (b − a) × (c − a), a = v[0].
struct Face {  // 88 bytes
  std::array<int, 3> v{};   ///< point indices, counter-clockwise seen from outside
  std::array<int, 3> nb{};  ///< nb[i]: the face across the edge v[i] → v[i+1]
  Eigen::Vector3d normal;   ///< n = (v1 − v0) × (v2 − v0) in doubles, not normalised
  double bound = 0.0;       ///< CloudBound of the plane (when the cloud is InBoundRange)
  int outside = -1;         ///< first point of the outside list (linked through next_)
  int farthest = -1;        ///< the outside point farthest from the plane
  double farthest_distance = 0.0;  ///< its (p − a)·n
  int generation = 0;       ///< how many faces this slot has held (stale work entries)
  int mark = 0;             ///< epoch of the last visibility test against an eye
  bool visible = false;     ///< its result (valid when mark is the current epoch)
  bool alive = true;
};

class QuickHullBuilder {
 public:
  explicit QuickHullBuilder(const Eigen::Matrix3Xd& points)
      : data_(points.data()),
        n_(static_cast<int>(points.cols())),
        one_bound_per_plane_(InBoundRange(points)),
        extent_(points.rowwise().maxCoeff() - points.rowwise().minCoeff()) {
    next_.assign(static_cast<std::size_t>(n_), -1);
    faces_.reserve(256);
  }

  HullTriangles Run(const CloudSpread& spread) {
    InitialSimplex(spread);
    // A face gets outside points only when it is made; the work heap holds
    // the faces made with some (an entry is stale when its slot was removed
    // or now holds another face: another generation).
    while (!work_.empty()) {
      std::pop_heap(work_.begin(), work_.end());
      const Work next = work_.back();
      work_.pop_back();
      const Face& face = faces_[static_cast<std::size_t>(next.face)];
      if (face.alive && face.generation == next.generation && face.outside >= 0) AddPoint(next.face);
    }
    return Result();
  }

 private:
  [[nodiscard]] const double* P(int i) const { return data_ + 3 * static_cast<std::ptrdiff_t>(i); }
  [[nodiscard]] Eigen::Map<const Eigen::Vector3d> Col(int i) const { return Eigen::Map<const Eigen::Vector3d>(P(i)); }

  /// Whether the point is strictly above the face (exact); `distance` is (p − a)·n.
  [[nodiscard]] bool IsAbove(const Face& face, int point, double& distance) const {
    const double* a = P(face.v[0]);
    if (one_bound_per_plane_) return AboveWithBound(a, P(face.v[1]), P(face.v[2]), P(point), face.normal, face.bound, distance);
    return AboveWithPermanent(a, P(face.v[1]), P(face.v[2]), P(point), face.normal, distance);
  }

  /// A new face (a, b, c), in the slot of a removed one if there is one.
  int MakeFace(int a, int b, int c) {
    Face face;
    face.v = {a, b, c};
    face.normal = Normal(P(a), P(b), P(c));
    if (one_bound_per_plane_) face.bound = CloudBound(Minors(P(a), P(b), P(c)), extent_);
    if (free_.empty()) {
      faces_.push_back(face);
      return static_cast<int>(faces_.size()) - 1;
    }
    const int slot = free_.back();
    free_.pop_back();
    face.mark = faces_[static_cast<std::size_t>(slot)].mark;
    face.generation = faces_[static_cast<std::size_t>(slot)].generation + 1;
    faces_[static_cast<std::size_t>(slot)] = face;
    return slot;
  }

  /// Puts the point on the outside list of the first of the faces that it is
  /// strictly above; false if none (it is inside or on the hull).
  bool Assign(int point, const std::vector<std::pair<int, int>>& faces) {
    for (const auto& [key, f] : faces) {
      Face& face = faces_[static_cast<std::size_t>(f)];
      double distance = 0.0;
      if (!IsAbove(face, point, distance)) continue;
      next_[static_cast<std::size_t>(point)] = face.outside;
      face.outside = point;
      if (face.farthest < 0 || distance > face.farthest_distance) {
        face.farthest = point;
        face.farthest_distance = distance;
      }
      return true;
    }
    return false;
  }

  /// Assign for each point, in order, with the same result (the same outside
  /// lists in the same order, the same farthest points), computed face by
  /// face over the points not yet assigned: the distances in a loop without
  /// branches, then the points above the face and the rest split without a
  /// branch per point (whether a point is above a face is close to random,
  /// so a branch per test would often be mispredicted). The points go in
  /// chunks of kChunk, in order (each face's list still gets its points in
  /// the input order), so the scratch is 16 KiB whatever the cloud: more
  /// would push a 10k-point call past glibc's trim threshold, and every call
  /// in a loop would pay page faults again. Needs one bound per plane;
  /// otherwise one point at a time.
  void AssignAll(const std::vector<int>& points, const std::vector<std::pair<int, int>>& faces) {
    if (!one_bound_per_plane_) {
      for (const int p : points) Assign(p, faces);
      return;
    }
    constexpr std::size_t kChunk = 1024;
    pending_.resize(kChunk);
    distance_.resize(kChunk);
    hits_.resize(kChunk);
    for (std::size_t first = 0; first < points.size(); first += kChunk) {
      std::size_t count = std::min(kChunk, points.size() - first);
      std::copy_n(points.begin() + static_cast<std::ptrdiff_t>(first), count, pending_.begin());
      for (const auto& [key, f] : faces) {
        if (count == 0) break;
        count = AssignToFace(f, count);
      }
    }
  }

  /// AssignAll's step for one face over pending_[0, count): the points above
  /// it join its outside list; returns how many remain (compacted, in order).
  std::size_t AssignToFace(int f, std::size_t count) {
    Face& face = faces_[static_cast<std::size_t>(f)];
    const double* a = P(face.v[0]);
    const double ax = a[0], ay = a[1], az = a[2];
    const double nx = face.normal.x(), ny = face.normal.y(), nz = face.normal.z();
    const double bound = face.bound;
    for (std::size_t k = 0; k < count; ++k) {
      const double* p = P(pending_[k]);
      distance_[k] = (p[0] - ax) * nx + (p[1] - ay) * ny + (p[2] - az) * nz;
    }
    // The points above go to hits_ (their distances to the front of
    // distance_, already read there), the rest stay in pending_, in order:
    // both writes happen, the counters decide which one is kept.
    std::size_t kept = 0, hit_count = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const double d = distance_[k];
      const int point = pending_[k];
      bool above = d > bound;
      if (!(std::abs(d) > bound)) [[unlikely]] {
        above = ExactOrientation(a, P(face.v[1]), P(face.v[2]), P(point)) > 0;
      }
      hits_[hit_count] = point;
      distance_[hit_count] = d;
      hit_count += above ? 1 : 0;
      pending_[kept] = point;
      kept += above ? 0 : 1;
    }
    for (std::size_t h = 0; h < hit_count; ++h) {
      const int point = hits_[h];
      next_[static_cast<std::size_t>(point)] = face.outside;
      face.outside = point;
      if (face.farthest < 0 || distance_[h] > face.farthest_distance) {
        face.farthest = point;
        face.farthest_distance = distance_[h];
      }
    }
    return kept;
  }

  // Four points that span 3-D, MeasureSpread's corners (so a cloud that
  // CheckSpansThreeDimensions passed gives a tetrahedron of volume far above
  // rounding), then the tetrahedron's faces, outward.
  void InitialSimplex(const CloudSpread& spread) {
    const int a = static_cast<int>(spread.corners[0]);
    const int b = static_cast<int>(spread.corners[1]);
    const int c = static_cast<int>(spread.corners[2]);
    int d = static_cast<int>(spread.corners[3]);
    GRASP_CHECK(a != b && b != c && a != c, "QuickHull needs a cloud that spans 3-D (check it first)");
    int orientation = ExactOrientation(P(a), P(b), P(c), P(d));
    // The choices above are made in doubles: on a cloud only just 3-D they
    // could pick a d exactly in the plane abc; then any point off it will do.
    for (int q = 0; orientation == 0 && q < n_; ++q) {
      orientation = ExactOrientation(P(a), P(b), P(c), P(q));
      if (orientation != 0) d = q;
    }
    GRASP_CHECK(orientation != 0, "QuickHull needs a cloud that spans 3-D (check it first)");
    // (a, b, c) outward: d below it.
    const int b1 = orientation > 0 ? c : b;
    const int c1 = orientation > 0 ? b : c;
    const std::array<std::array<int, 3>, 4> tetra = {{{a, b1, c1}, {a, d, b1}, {b1, d, c1}, {a, c1, d}}};
    cone_.clear();
    for (const auto& t : tetra) cone_.push_back({0, MakeFace(t[0], t[1], t[2])});
    LinkByEdges(0, 4);
    orphans_.clear();
    for (int i = 0; i < n_; ++i) {
      if (i != a && i != b && i != c && i != d) orphans_.push_back(i);
    }
    AssignAll(orphans_, cone_);
    for (int f = 0; f < 4; ++f) Schedule(f);
  }

  /// Sets the neighbours of faces [first, end) among themselves by matching
  /// edges (only for the tetrahedron: 12 edges).
  void LinkByEdges(std::size_t first, std::size_t end) {
    for (std::size_t f = first; f < end; ++f) {
      for (int i = 0; i < 3; ++i) {
        const int u = faces_[f].v[static_cast<std::size_t>(i)], w = faces_[f].v[static_cast<std::size_t>((i + 1) % 3)];
        for (std::size_t g = first; g < end; ++g) {
          for (int j = 0; j < 3; ++j) {
            if (faces_[g].v[static_cast<std::size_t>(j)] == w && faces_[g].v[static_cast<std::size_t>((j + 1) % 3)] == u) {
              faces_[f].nb[static_cast<std::size_t>(i)] = static_cast<int>(g);
            }
          }
        }
      }
    }
  }

  /// Puts a face with outside points on the work heap, keyed by its farthest
  /// point's distance from its plane: the farthest points of the whole hull
  /// go first, so fewer inserted points are buried by later ones.
  void Schedule(int f) {
    const Face& face = faces_[static_cast<std::size_t>(f)];
    if (face.outside < 0) return;
    work_.push_back({face.farthest_distance / face.normal.norm(), f, face.generation});
    std::push_heap(work_.begin(), work_.end());
  }

  // Inserts the farthest outside point of face `start`: the faces it sees
  // (a walk over neighbours from `start`), the horizon, the cone of new faces
  // (in the slots of the removed ones), and the outside points of the removed
  // faces re-assigned among the new ones.
  void AddPoint(int start) {
    const int eye = faces_[static_cast<std::size_t>(start)].farthest;
    ++epoch_;
    visible_.clear();
    horizon_.clear();
    faces_[static_cast<std::size_t>(start)].mark = epoch_;
    faces_[static_cast<std::size_t>(start)].visible = true;
    visible_.push_back(start);
    for (std::size_t k = 0; k < visible_.size(); ++k) {
      const Face& face = faces_[static_cast<std::size_t>(visible_[k])];
      for (std::size_t i = 0; i < 3; ++i) {
        Face& other = faces_[static_cast<std::size_t>(face.nb[i])];
        if (other.mark != epoch_) {
          other.mark = epoch_;
          double distance = 0.0;
          other.visible = IsAbove(other, eye, distance);
          if (other.visible) visible_.push_back(face.nb[i]);
        }
        if (!other.visible) horizon_.push_back({face.v[i], face.v[(i + 1) % 3], face.nb[i]});
      }
    }
    // Remove the visible faces, keeping their outside points (but the eye).
    orphans_.clear();
    for (const int f : visible_) {
      Face& old = faces_[static_cast<std::size_t>(f)];
      for (int p = old.outside; p >= 0; p = next_[static_cast<std::size_t>(p)]) {
        if (p != eye) orphans_.push_back(p);
      }
      old.alive = false;
      old.outside = -1;
      free_.push_back(f);
    }
    // The cone: new face (u, w, eye) for each horizon edge u → w, linked to
    // the face g beyond the edge and to the new faces beside it: the one
    // whose horizon edge starts at w (across w → eye) and the one whose edge
    // ends at u (across eye → u).
    cone_.clear();
    for (const HorizonEdge& edge : horizon_) {
      const int made = MakeFace(edge.from, edge.to, eye);
      faces_[static_cast<std::size_t>(made)].nb[0] = edge.beyond;
      Face& outer = faces_[static_cast<std::size_t>(edge.beyond)];
      for (std::size_t j = 0; j < 3; ++j) {
        if (outer.v[j] == edge.to) outer.nb[j] = made;  // its edge w → u
      }
      cone_.push_back({edge.from, made});
    }
    std::sort(cone_.begin(), cone_.end());
    for (std::size_t k = 1; k < cone_.size(); ++k) {
      GRASP_CHECK(cone_[k - 1].first != cone_[k].first, "QuickHull: the horizon passes a vertex twice");
    }
    for (const auto& [from, f] : cone_) {
      const int to = faces_[static_cast<std::size_t>(f)].v[1];
      const auto after = std::lower_bound(cone_.begin(), cone_.end(), std::pair<int, int>(to, -1));
      GRASP_CHECK(after != cone_.end() && after->first == to, "QuickHull: the horizon is not closed");
      faces_[static_cast<std::size_t>(f)].nb[1] = after->second;                     // across w → eye
      faces_[static_cast<std::size_t>(after->second)].nb[2] = f;                     // its edge eye → w
    }
    AssignAll(orphans_, cone_);
    for (const auto& [from, f] : cone_) Schedule(f);
  }

  [[nodiscard]] HullTriangles Result() const {
    HullTriangles hull;
    for (const Face& face : faces_) {
      if (face.alive) hull.triangles.push_back(face.v);
    }
    CanonicalOrder(hull);
    return hull;
  }

  const double* data_;
  int n_;
  bool one_bound_per_plane_;  ///< InBoundRange: each face's test has one error bound (Face::bound)
  Eigen::Vector3d extent_;    ///< the cloud's bounding-box extents [m]
  struct HorizonEdge {
    int from, to;  ///< the edge from → to of a visible face
    int beyond;    ///< the face across it (not visible)
  };

  std::vector<Face> faces_;   ///< live faces and free slots (alive = false)
  std::vector<int> free_;     ///< slots of removed faces
  struct Work {
    double distance;  ///< of the face's farthest outside point from its plane [m]
    int face;
    int generation;
    bool operator<(const Work& other) const {
      if (distance != other.distance) return distance < other.distance;
      return face > other.face;
    }
  };
  std::vector<Work> work_;    ///< a max-heap of the faces that were made with outside points
  std::vector<int> next_;     ///< outside lists: the next point of the same face, -1 at the end
  std::vector<int> visible_;  ///< during one insertion: the faces the eye sees
  std::vector<HorizonEdge> horizon_;
  std::vector<std::pair<int, int>> cone_;  ///< the new faces: (start vertex, face)
  std::vector<int> orphans_;  ///< the outside points of the removed faces
  // AssignAll's scratch (one chunk): the points not yet assigned, their
  // distances from the current face, and the ones above it.
  std::vector<int> pending_;
  std::vector<double> distance_;
  std::vector<int> hits_;
  int epoch_ = 0;
};

}  // namespace

bool StrictlyAbove(const double* a, const double* b, const double* c, const double* p) {
  double distance = 0.0;
  return AboveWithPermanent(a, b, c, p, Normal(a, b, c), distance);
}

bool StrictlyAboveInBox(const double* a, const double* b, const double* c, const double* p,
                        const Eigen::Vector3d& extent) {
  double distance = 0.0;
  return AboveWithBound(a, b, c, p, Normal(a, b, c), CloudBound(Minors(a, b, c), extent), distance);
}

void CanonicalOrder(HullTriangles& hull) {
  // Each triangle rotated to start at its smallest index (orientation kept),
  // then the list sorted: the order no longer depends on how it was built.
  for (auto& t : hull.triangles) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  std::sort(hull.triangles.begin(), hull.triangles.end());
  // The vertices, ascending: flags over the index range instead of a sort.
  int last = -1;
  for (const auto& t : hull.triangles) last = std::max({last, t[0], t[1], t[2]});
  std::vector<char> used(static_cast<std::size_t>(last + 1), 0);
  for (const auto& t : hull.triangles) {
    for (const int v : t) used[static_cast<std::size_t>(v)] = 1;
  }
  hull.vertex_indices.clear();
  for (int v = 0; v <= last; ++v) {
    if (used[static_cast<std::size_t>(v)] != 0) hull.vertex_indices.push_back(v);
  }
}

HullTriangles QuickHull(const Eigen::Matrix3Xd& points, const CloudSpread& spread) {
  GRASP_CHECK(points.cols() >= 4, "QuickHull needs at least 4 points");
  return QuickHullBuilder(points).Run(spread);
}

HullTriangles QuickHull(const Eigen::Matrix3Xd& points) { return QuickHull(points, MeasureSpread(points)); }

}  // namespace grasp::internal

// The only translation unit of libgrasp that includes CGAL (one CGAL TU costs
// ~14 s and ~1 GB to compile): convex_hull_3 on point indices.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Extreme_points_traits_adapter_3.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/Convex_hull_vertex_base_2.h>
#include <CGAL/property_map.h>

#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <cstddef>
#include <functional>
#include <numeric>
#include <type_traits>
#include <vector>

#include "grasp/core/error.hpp"
#include "hull_internal.hpp"

// Determinism. CGAL 5.5's quickhull (ch_quickhull_3_scan, find_visible_set)
// collects the horizon of each new point in a std::map keyed by vertex
// handles, which std::less orders by address, and starts the horizon walk at
// the map's first entry. Where the horizon starts decides the order of the
// new faces, so which face each outside point is assigned to, so the order
// in which points are inserted — and on points that are exactly coplanar
// (sampled faces of a box are, often, in the exact predicates) which hull
// triangulation comes out and which points end as vertices. Addresses depend
// on what the process allocated before, so the hull could depend on process
// history (in its last bits, after the facet merging sums over triangles;
// docs/results.md saw a 8.7e-19 m tip-centre difference). This map is the one
// address-ordered container of CGAL 5.5.1's quickhull path.
// The fix: the hull runs on our own point map type, so its vertex handles are
// types of this program, and std::less for them orders by the input index the
// vertex holds — unique per vertex, independent of addresses. The quickhull
// then depends on the input only (tests/hull/determinism_test.cpp).
namespace grasp::internal {

using HullKernel = CGAL::Exact_predicates_inexact_constructions_kernel;

/// Input index → CGAL point: a readable property map of our own (see above).
struct HullPointMap {
  using key_type = std::size_t;
  using value_type = HullKernel::Point_3;
  using reference = const HullKernel::Point_3&;
  using category = boost::readable_property_map_tag;
  const std::vector<HullKernel::Point_3>* points = nullptr;
  friend reference get(const HullPointMap& map, key_type index) { return (*map.points)[index]; }
};

// The default base traits, as make_extreme_points_traits_adapter chooses them
// (Convex_hull_traits_3 of the kernel: its exact plane-side predicates).
using HullTraits = CGAL::Extreme_points_traits_adapter_3<HullPointMap>;

template <typename T>
struct IsHullVertex : std::false_type {};
template <typename Vb>
struct IsHullVertex<CGAL::Convex_hull_vertex_base_2<CGAL::GT3_for_CH3<HullTraits>, Vb>> : std::true_type {};

}  // namespace grasp::internal

/// Vertex handles of our quickhull ordered by the input index they hold (their
/// point() is that index: Extreme_points_traits_adapter_3's Point_3 is the key).
template <typename DSC, bool Const>
  requires grasp::internal::IsHullVertex<typename DSC::value_type>::value
struct std::less<CGAL::internal::CC_iterator<DSC, Const>> {
  bool operator()(const CGAL::internal::CC_iterator<DSC, Const>& a,
                  const CGAL::internal::CC_iterator<DSC, Const>& b) const {
    return a->point() < b->point();
  }
};

namespace grasp::internal {

HullTriangles CgalConvexHull(const Eigen::Matrix3Xd& points) {
  using Kernel = HullKernel;
  using Index = std::size_t;
  const auto n = static_cast<std::size_t>(points.cols());
  GRASP_CHECK(n >= 4, "CgalConvexHull needs at least 4 points");

  // (Under valgrind this function misbehaves: CGAL's interval filters switch
  // the FPU rounding mode, which valgrind does not emulate, so its "exact"
  // predicates are not. Use AddressSanitizer instead.)
  std::vector<Kernel::Point_3> cgal_points;
  cgal_points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto column = points.col(static_cast<Eigen::Index>(i));
    cgal_points.emplace_back(column.x(), column.y(), column.z());
  }
  std::vector<Index> ids(n);
  std::iota(ids.begin(), ids.end(), Index{0});

  // The adapter lets CGAL's quickhull run on indices, so the output names
  // input points directly (no lookup of coordinates afterwards). Its output
  // goes into an indexed triangle set: `hull_ids` are point indices, `faces`
  // index into `hull_ids`.
  std::vector<Index> hull_ids;
  std::vector<std::array<Index, 3>> faces;
  CGAL::Convex_hull_3::internal::Indexed_triangle_set<std::vector<Index>, std::vector<std::array<Index, 3>>> output(
      hull_ids, faces);
  const HullPointMap point_map{&cgal_points};
  CGAL::convex_hull_3(ids.begin(), ids.end(), output, HullTraits(point_map));
  GRASP_CHECK(faces.size() >= 4, "CGAL returned a hull with fewer than 4 triangles for a 3-D cloud");

  HullTriangles result;
  result.triangles.reserve(faces.size());
  for (const auto& face : faces) {
    result.triangles.push_back({static_cast<int>(hull_ids[face[0]]), static_cast<int>(hull_ids[face[1]]),
                                static_cast<int>(hull_ids[face[2]])});
  }
  // Outward orientation: CGAL 5.5 returns the hull of exactly four points (a
  // tetrahedron, built by a special case) with every triangle inward for some
  // input orders; otherwise its triangles come out consistently oriented (one
  // closed polyhedron). So the orientation is decided once for the whole
  // surface, by the sign of its volume about an interior point (the mean of
  // the hull vertices), and every triangle flipped or none. (Deciding per
  // triangle, as before, flipped the odd sliver — three nearly collinear
  // vertices, whose normal's sign is roundoff — and broke the surface: "an
  // edge has no twin" in the facet merging, seen on a vision model of the hex
  // nut on the flat table.)
  Eigen::Vector3d interior = Eigen::Vector3d::Zero();
  for (const Index id : hull_ids) interior += points.col(static_cast<Eigen::Index>(id));
  interior /= static_cast<double>(hull_ids.size());
  double volume6 = 0.0;
  for (const auto& t : result.triangles) {
    const Eigen::Vector3d a = points.col(t[0]) - interior;
    volume6 += a.dot((points.col(t[1]) - interior).cross(points.col(t[2]) - interior));
  }
  if (volume6 < 0.0) {
    for (auto& t : result.triangles) std::swap(t[1], t[2]);
  }
  // CGAL's output order (of the triangles, and where each starts) depends on
  // where its data structure happened to allocate its faces: the same cloud
  // can come back in another order from call to call in one process. Every
  // sum downstream (facet areas, centroids) depends on the order in its last
  // bits, so the triangles are put in a canonical order.
  CanonicalOrder(result);
  return result;
}

int ExactOrientation(const double* a, const double* b, const double* c, const double* d) {
  const HullKernel::Point_3 pa(a[0], a[1], a[2]), pb(b[0], b[1], b[2]), pc(c[0], c[1], c[2]), pd(d[0], d[1], d[2]);
  return static_cast<int>(CGAL::orientation(pa, pb, pc, pd));
}

}  // namespace grasp::internal

// The flat-face baseline planner after Bone et al. 2008, see grasp_planner.hpp.
//
// The thesis describes its predecessor in one sentence (§2.2.1): "Grasping
// points were based on finding nearly flat, nearly parallel surfaces with a
// common projected area above a certain threshold. They stated that a larger
// common projected area makes the grasp less sensitive to object pose errors
// and external forces or moments." §9.5 times it against the thesis planner
// on the hex nut (Table 9-7: 0.69 s against 0.57 s) and §6.5 says the approach
// vector follows Bone et al.'s code. Everything else here is assumed, and
// docs/planner.md lists it:
//  - the flat surfaces are the facets of the merged convex hull (§6.3), so the
//    two planners see the same model and differ only in how they choose;
//  - "nearly parallel" is an angle of at most parallel_tolerance_rad (10°)
//    between one outward normal and the other reversed;
//  - the common projected area is the overlap of the two polygons projected
//    along the closing axis u, the bisector (n_i − n_j) / |n_i − n_j|, onto a
//    plane normal to it (for exactly parallel facets: the overlap of one with
//    the other's projection onto its plane);
//  - the threshold is the thesis planner's minimum facet area (250 mm²), and
//    the grasp is the pair with the largest common area;
//  - the jaws close along u through the centroid of the overlap, their tip
//    centre halfway between the two planes on that line;
//  - the thesis's pose constraints and execution geometry apply unchanged, as
//    they do for the antipodal baseline, so that the three planners differ in
//    what they choose, not in how the arm executes it.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "grasp/core/error.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "pose_constraints.hpp"

namespace grasp {
namespace {
using internal::GripperRotation;
using internal::NormalRejection;
using internal::SupportRaise;
using internal::TipRejection;

using Polygon2 = std::vector<Eigen::Vector2d>;

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Twice the signed area (shoelace): positive for a counter-clockwise polygon.
double TwiceSignedArea(const Polygon2& polygon) {
  double sum = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) sum += Cross2(polygon[k], polygon[(k + 1) % polygon.size()]);
  return sum;
}

// Sutherland–Hodgman: `subject` clipped by the convex, counter-clockwise
// polygon `clip`. Both are convex here (projections of convex facets), so the
// result is their intersection, empty when they do not overlap.
Polygon2 ClipConvex(Polygon2 subject, const Polygon2& clip) {
  for (std::size_t e = 0; e < clip.size() && !subject.empty(); ++e) {
    const Eigen::Vector2d& a = clip[e];
    const Eigen::Vector2d edge = clip[(e + 1) % clip.size()] - a;
    auto side = [&](const Eigen::Vector2d& p) { return Cross2(edge, p - a); };  // >= 0: inside (left of the edge)
    Polygon2 kept;
    kept.reserve(subject.size() + 1);
    for (std::size_t k = 0; k < subject.size(); ++k) {
      const Eigen::Vector2d& p = subject[k];
      const Eigen::Vector2d& q = subject[(k + 1) % subject.size()];
      const double sp = side(p);
      const double sq = side(q);
      if (sp >= 0.0) kept.push_back(p);
      if ((sp >= 0.0) != (sq >= 0.0)) kept.push_back(p + (q - p) * (sp / (sp - sq)));
    }
    subject = std::move(kept);
  }
  return subject;
}

struct Overlap {
  double area = 0.0;                                      // [m²]
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();     // in the (e1, e2) basis [m]
};

Overlap AreaAndCentroid(const Polygon2& polygon) {
  Overlap out;
  if (polygon.size() < 3) return out;
  double twice_area = 0.0;
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  const Eigen::Vector2d& origin = polygon.front();  // about the first vertex: no cancellation far from 0
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
    const Eigen::Vector2d a = polygon[k] - origin;
    const Eigen::Vector2d b = polygon[k + 1] - origin;
    const double t = Cross2(a, b);
    twice_area += t;
    weighted += t * (a + b) / 3.0;
  }
  out.area = std::abs(twice_area) / 2.0;
  out.centroid = twice_area != 0.0 ? Eigen::Vector2d(origin + weighted / twice_area) : origin;
  return out;
}

// A facet's vertices in the basis (e1, e2) of the plane normal to u, counter-clockwise.
Polygon2 Project(const HullFacet& facet, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  Polygon2 out;
  out.reserve(facet.vertices.size());
  for (const auto& v : facet.vertices) out.emplace_back(e1.dot(v), e2.dot(v));
  if (TwiceSignedArea(out) < 0.0) std::reverse(out.begin(), out.end());
  return out;
}

// A pair that passed the object's own constraints (1–3 of the header).
struct PairCandidate {
  int i;  // the larger facet: u points out of it
  int j;
  Eigen::Vector3d u;
  Eigen::Vector3d p_facet;     // on the plane of i
  Eigen::Vector3d p_opposite;  // on the plane of j
  double width;
  double common_area;
};

}  // namespace

PlanResult PlanFlatFaceGrasps(const ConvexHull& hull, const PlannerOptions& options, const FlatFaceOptions& flat_face) {
  ValidatePlannerOptions(options);
  ValidateFlatFaceOptions(flat_face);
  ValidateHullForPlanning(hull, "PlanFlatFaceGrasps");
  PlanResult result;
  auto reject = [&result](Constraint c) { ++result.rejected[static_cast<std::size_t>(c)]; };
  const auto& facets = hull.facets;
  const double cos_tolerance = std::cos(flat_face.parallel_tolerance_rad);

  // ---- the object's own constraints, per unordered pair ----
  std::vector<PairCandidate> pairs;
  for (std::size_t a = 0; a < facets.size(); ++a) {
    for (std::size_t b = a + 1; b < facets.size(); ++b) {
      ++result.candidates;
      const bool a_larger = facets[a].area >= facets[b].area;
      const int i = static_cast<int>(a_larger ? a : b);
      const int j = static_cast<int>(a_larger ? b : a);
      const HullFacet& fi = facets[static_cast<std::size_t>(i)];
      const HullFacet& fj = facets[static_cast<std::size_t>(j)];
      if (!(-fi.normal.dot(fj.normal) >= cos_tolerance)) {  // angle(n_i, −n_j) ≤ tolerance
        reject(Constraint::kNotParallel);
        continue;
      }
      const Eigen::Vector3d u = (fi.normal - fj.normal).normalized();
      const Eigen::Vector3d e1 = u.unitOrthogonal();
      const Eigen::Vector3d e2 = u.cross(e1);
      const Overlap overlap = AreaAndCentroid(ClipConvex(Project(fi, e1, e2), Project(fj, e1, e2)));
      if (!(overlap.area >= flat_face.min_common_area_m2) || overlap.area == 0.0) {
        reject(Constraint::kCommonArea);
        continue;
      }
      // The line along u through the overlap's centroid meets plane k at
      // P0 + s_k u with s_k = −(n_k · P0 + D_k) / (n_k · u); n_k · u is at
      // least cos 45° in magnitude (u bisects n_i and −n_j, at most 90° apart).
      const Eigen::Vector3d p0 = overlap.centroid.x() * e1 + overlap.centroid.y() * e2;
      const double s_i = -(fi.normal.dot(p0) + fi.offset) / fi.normal.dot(u);
      const double s_j = -(fj.normal.dot(p0) + fj.offset) / fj.normal.dot(u);
      const double width = s_i - s_j;
      if (width < options.gripper.min_opening_m) {
        reject(Constraint::kTooNarrow);
        continue;
      }
      if (width > options.gripper.max_opening_m - options.opening_margin_m) {
        reject(Constraint::kTooWide);
        continue;
      }
      pairs.push_back({i, j, u, p0 + s_i * u, p0 + s_j * u, width, overlap.area});
    }
  }

  // ---- the pose constraints (§6.4.4.3 … 6) and the support collision ----
  std::vector<double> raise(pairs.size(), 0.0);
  std::vector<bool> feasible(pairs.size(), false);
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    const PairCandidate& c = pairs[s];
    std::optional<Constraint> why = NormalRejection(c.u, options);
    if (!why) {
      Eigen::Vector3d tc = 0.5 * (c.p_facet + c.p_opposite);
      bool clears = true;
      if (options.support) {
        const Eigen::Matrix3d R_WG = GripperRotation(c.u);
        const std::optional<double> up = SupportRaise(R_WG, tc, c.width, c.p_facet, c.p_opposite, options);
        clears = up.has_value();
        raise[s] = up.value_or(0.0);
        tc -= raise[s] * R_WG.col(2);
      }
      why = TipRejection(c.u, tc, tc, options);
      if (!why && !clears) why = Constraint::kSupportCollision;
    }
    if (why) {
      reject(*why);
    } else {
      feasible[s] = true;
      ++result.feasible;
    }
  }

  // ---- best first: the largest common area; ties by the facet pair ----
  std::vector<std::size_t> order(pairs.size());
  for (std::size_t s = 0; s < order.size(); ++s) order[s] = s;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    if (pairs[x].common_area != pairs[y].common_area) return pairs[x].common_area > pairs[y].common_area;
    return std::make_pair(pairs[x].i, pairs[x].j) < std::make_pair(pairs[y].i, pairs[y].j);
  });
  const Eigen::Vector3d& com =
      hull.centre(options.use_surface_centroid ? CentreOfMass::kSurface : CentreOfMass::kSolid);
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const std::size_t s = order[rank];
    const PairCandidate& c = pairs[s];
    const double grip_val = hull.area > 0.0 ? c.common_area / hull.area : 0.0;
    GraspClass gc;
    gc.id = static_cast<int>(rank);
    gc.facets = {c.i, c.j};
    gc.normal = facets[static_cast<std::size_t>(c.i)].normal;
    gc.width_m = c.width;
    gc.count = 1;
    gc.feasible = feasible[s];
    if (feasible[s]) gc.best_grip_val = grip_val;
    result.classes.push_back(gc);
    if (!feasible[s] || result.grasps.size() >= static_cast<std::size_t>(options.max_grasps)) continue;

    PlannedGrasp planned;
    GraspCandidate& g = planned.candidate;
    g.facet = c.i;
    g.opposite_point = -1;
    g.normal = c.u;
    g.p_facet = c.p_facet;
    g.p_opposite = c.p_opposite;
    g.width_m = c.width;
    g.facet_area_m2 = c.common_area;
    g.d_com_m = (com - c.p_facet).cross(com - c.p_opposite).norm() / c.width;
    g.grip_val = grip_val;
    g.support_raise_m = raise[s];
    g.tip_centre = 0.5 * (c.p_facet + c.p_opposite);
    if (options.support) g.tip_centre -= raise[s] * GripperRotation(c.u).col(2);
    g.class_id = gc.id;
    planned.pose = ComputeGraspPose(g.normal, g.tip_centre, options);
    result.grasps.push_back(std::move(planned));
  }
  result.status = result.grasps.empty() ? PlanStatus::kNoGrasp : PlanStatus::kOk;
  return result;
}

}  // namespace grasp

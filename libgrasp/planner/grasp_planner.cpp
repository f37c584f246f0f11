// The facet / opposite-point grasp planner (thesis §6.4), see grasp_planner.hpp.
#include "grasp/planner/grasp_planner.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <span>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "pose_constraints.hpp"

namespace grasp {
namespace internal {

std::optional<Constraint> NormalRejection(const Eigen::Vector3d& n, const PlannerOptions& options) {
  constexpr double kPi = std::numbers::pi;
  const double theta = std::acos(std::clamp(n.z(), -1.0, 1.0));  // (6-49)
  // A vertical closing axis has no approach from above (6-63 gives a = 0),
  // whatever the window: it is always outside it.
  const bool vertical = n.x() * n.x() + n.y() * n.y() < 1e-18;
  if (vertical || theta < options.grasp_angle_min_rad || theta > kPi - options.grasp_angle_min_rad) {
    return Constraint::kGraspAngle;
  }
  const double gamma = std::min(theta, kPi - theta);  // from the z_w axis, either direction
  const double alpha = options.error_band_alpha_rad;
  if (options.error_band_beta_rad > 0.0 && gamma > alpha && gamma < alpha + options.error_band_beta_rad) {
    return Constraint::kModellingErrorBand;
  }
  return std::nullopt;
}

std::optional<Constraint> TipRejection(const Eigen::Vector3d& closing_axis, const Eigen::Vector3d& tip_centre,
                                       const Eigen::Vector3d& tip_point, const PlannerOptions& options) {
  const SupportSurface* support = options.support ? &*options.support : nullptr;
  if (options.check_table_collision) {
    // (6-50): d1 = ½ max separation + finger width, the reach of the lower jaw's
    // outer edge from tc along the closing axis; (6-51): its drop below tc is
    // d1 sin θx, where θx here is the elevation of the closing axis above the
    // horizontal (not the gripper angle θx of §6.5.1), so sin θx = |n_z|.
    const Eigen::Vector3d axis = closing_axis.normalized();
    const double d1 = 0.5 * options.gripper.max_opening_m + options.gripper.jaw_thickness_m;
    const double d2 = d1 * std::abs(axis.z());
    // The table's height under that edge: 0 (the thesis), or the support's
    // local height under the lower edge (under both edges of a level axis).
    double floor = 0.0;
    if (support != nullptr) {
      const Eigen::Vector3d down = axis.z() > 0.0 ? Eigen::Vector3d(-axis) : axis;
      floor = SupportHeightAt(*support, (tip_centre + d1 * down).head<2>());
      if (axis.z() == 0.0) floor = std::max(floor, SupportHeightAt(*support, (tip_centre - d1 * down).head<2>()));
    }
    if (!(tip_centre.z() - d2 > floor)) return Constraint::kTableCollision;  // (6-52), (6-56)
  }
  const double floor = support != nullptr ? SupportHeightAt(*support, tip_point.head<2>()) : 0.0;
  if (tip_point.z() - floor < options.min_tip_height_m) return Constraint::kTipHeight;  // §6.4.4.6
  return std::nullopt;
}

}  // namespace internal

namespace {
using internal::GripperRotation;
using internal::NormalRejection;
using internal::SupportRaise;
using internal::TipRejection;


// One edge of a CGF, prepared for the interior test (6-32 … 6-38).
struct PreparedEdge {
  Eigen::Vector3d start;   // p_x
  Eigen::Vector3d inward;  // N × v_x1, see PrepareEdges
};

// Everything PlanGrasps needs to know about one facet, computed once.
struct PreparedFacet {
  std::vector<PreparedEdge> edges;
  double dist_b = 0.0;         // (6-16 … 6-18): farthest cloud point from the plane
  double dist_centre_max = 0.0;  // normaliser of the centre term of (6-43)
  Eigen::Vector3d fa_tc = Eigen::Vector3d::Zero();  // (6-44 … 6-46), on the plane
  Eigen::Vector3d lowest =
      Eigen::Vector3d::Zero();  // (6-44): the facet's lowest vertex, whose z is the tip height of §6.4.4.6
  std::optional<Constraint> pose_rejection;  // grasp angle / error band: the same for all its candidates
  Eigen::Matrix3d R_WG = Eigen::Matrix3d::Identity();  // gripper orientation, for the support collision
  std::span<const int> members;  // facet.member_points, ascending, each once (own_members if they were not)
  std::vector<int> own_members;  // a sorted copy, only for a hull whose member lists are not ascending
  std::size_t next_member = 0;   // the first member not below the points visited so far
};

// Points per block of PlanGrasps' passes over the cloud: 48 KiB of coordinates,
// which stay in the L1/L2 cache while every facet visits them.
constexpr std::size_t kPointBlock = 2048;

// The pair (CGF, p_opposite) (6-28 … 6-31): p_facet, the projection of p_opposite
// onto the facet plane, and the jaw separation dist_a = |p_opposite − p_facet|.
struct Projection {
  Eigen::Vector3d p_facet;
  double width;
};
Projection Project(const HullFacet& facet, const Eigen::Vector3d& p_opposite) {
  const double signed_distance = facet.normal.dot(p_opposite) + facet.offset;  // N unit: N·N = 1 in (6-28)
  // (6-28 … 6-30): t* = −(p_opposite·N + D) / (N·N); p_facet = p_opposite + N t*.
  // (6-31): dist_a = |p_opposite − p_facet| (the thesis drops the squares under the root).
  return {p_opposite - facet.normal * signed_distance, std::abs(signed_distance)};
}

// A candidate that passed the object's own constraints, with its terms.
struct ObjectCandidate {
  int facet;
  int point;
  double width;
  double d_com;
  double dist_centre;
};

// The candidates that passed the object's constraints, facet by facet (each
// facet's in the points' order), numbered 0 … size() − 1 in that order. Only
// their opposite points are stored (4 bytes each: at 10^6 points there are
// ~10^6 of them, and on a virtual machine every fresh page of memory costs
// more than recomputing a candidate); At() recomputes the rest exactly as the
// filter computed it.
class CandidateTable {
 public:
  CandidateTable(const ConvexHull& hull, const Eigen::Vector3d& com, std::vector<std::vector<int>> lists)
      : hull_(hull), com_(com), lists_(std::move(lists)) {
    for (const auto& list : lists_) size_ += list.size();
  }
  std::size_t size() const { return size_; }

  ObjectCandidate At(int facet_index, int point) const {
    const HullFacet& facet = hull_.facets[static_cast<std::size_t>(facet_index)];
    const Eigen::Vector3d p_opposite = hull_.points.col(point);
    const Projection pr = Project(facet, p_opposite);
    // (6-39 … 6-41): d_com = |(p_COM − p_facet) × (p_COM − p_opposite)| / |p_opposite − p_facet|;
    // the thesis's (6-41) omits the norm of the cross product.
    const double d_com = (com_ - pr.p_facet).cross(com_ - p_opposite).norm() / pr.width;
    const double dist_centre = (facet.centroid - pr.p_facet).norm();  // (6-42)
    return {facet_index, point, pr.width, d_com, dist_centre};
  }
  // Calls fn(candidate) for every candidate, in order.
  template <typename Fn>
  void ForEach(Fn&& fn) const {
    for (std::size_t f = 0; f < lists_.size(); ++f) {
      for (const int point : lists_[f]) fn(At(static_cast<int>(f), point));
    }
  }

 private:
  const ConvexHull& hull_;
  Eigen::Vector3d com_;
  std::vector<std::vector<int>> lists_;  // per facet
  std::size_t size_ = 0;
};

// Interior test (6-32 … 6-38). For each edge x the thesis computes
// result = ((p_{x+1} − p_x) × (p_{x+2} − p_x)) · ((p_{x+1} − p_x) × (p_facet − p_x)),
// i.e. a · (v_x1 × v_f) = (a × v_x1) · v_f with a = v_x1 × v_x2. For a planar
// convex polygon listed counter-clockwise about N, a is a positive multiple of
// N. Merged facets are planar only to within the off-plane allowance, and
// where p_x, p_{x+1}, p_{x+2} are nearly collinear (common along a long
// straight edge) those millimetres turn a far from N and the test's sign
// becomes noise. So a = N is used: the same test on the polygon projected into
// the facet plane, exact where the thesis's is. The per-edge vector N × v_x1 is
// computed once per facet. The thesis loops x = 1 … n − 1; the closing edge
// p_n → p_1 must be tested as well (a point beyond it would pass otherwise).
std::vector<PreparedEdge> PrepareEdges(const HullFacet& facet) {
  const auto& v = facet.vertices;
  const std::size_t n = v.size();
  std::vector<PreparedEdge> edges;
  edges.reserve(n);
  for (std::size_t x = 0; x < n; ++x) {
    const Eigen::Vector3d& p0 = v[x];
    const Eigen::Vector3d v1 = v[(x + 1) % n] - p0;  // (6-32)
    edges.push_back({p0, facet.normal.cross(v1)});   // (6-35, 6-36) with a = N
  }
  return edges;
}

bool InsideFacet(const std::vector<PreparedEdge>& edges, const Eigen::Vector3d& p_facet) {
  for (const auto& edge : edges) {
    // (6-36 … 6-38): result ≤ 0 means p_facet is on or beyond this edge.
    if (edge.inward.dot(p_facet - edge.start) <= 0.0) return false;
  }
  return true;
}

// (6-44 … 6-46): x, y at the middle of the facet's x/y extent, z at its lowest
// vertex. That point lies on the facet plane only when the facet is vertical;
// it is projected onto the plane so that the jaw placed there touches the facet.
Eigen::Vector3d FacetTipCentre(const HullFacet& facet) {
  Eigen::Vector3d lo = facet.vertices.front();
  Eigen::Vector3d hi = lo;
  for (const auto& v : facet.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d fa_tc((lo.x() + hi.x()) / 2.0, (lo.y() + hi.y()) / 2.0, lo.z());
  return fa_tc - facet.normal * (facet.normal.dot(fa_tc) + facet.offset);
}

// Opposite contact facet of a candidate, for the grasp classes (§8.1). Only
// facets that could be grasped themselves (area at least min_facet_area) and
// that face against the CGF (normals more than 120° apart: n_j · n_i < −1/2)
// qualify: slivers along the hull's edges would otherwise split a class.
// Among them, the most antiparallel one whose plane passes within `tolerance`
// of p_opposite; if none is that close, the one whose plane is nearest; -1 if
// none qualifies.
int OppositeFacet(const ConvexHull& hull, int cgf, const Eigen::Vector3d& p, double tolerance,
                  double min_area) {
  const Eigen::Vector3d& n_i = hull.facets[static_cast<std::size_t>(cgf)].normal;
  int best_close = -1;
  double best_close_dot = 0.0;
  int best_near = -1;
  double best_near_distance = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < hull.facets.size(); ++j) {
    const auto& f = hull.facets[j];
    const double dot = f.normal.dot(n_i);
    if (dot >= -0.5 || f.area < min_area) continue;
    const double distance = std::abs(f.normal.dot(p) + f.offset);
    if (distance <= tolerance && (best_close < 0 || dot < best_close_dot)) {
      best_close = static_cast<int>(j);
      best_close_dot = dot;
    }
    if (distance < best_near_distance) {
      best_near = static_cast<int>(j);
      best_near_distance = distance;
    }
  }
  return best_close >= 0 ? best_close : best_near;
}

}  // namespace

const char* ConstraintName(Constraint constraint) {
  switch (constraint) {
    case Constraint::kFacetArea: return "facet_area";
    case Constraint::kTooNarrow: return "too_narrow";
    case Constraint::kTooWide: return "too_wide";
    case Constraint::kContactBand: return "contact_band";
    case Constraint::kOutsideFacet: return "outside_facet";
    case Constraint::kGraspAngle: return "grasp_angle";
    case Constraint::kModellingErrorBand: return "modelling_error_band";
    case Constraint::kTableCollision: return "table_collision";
    case Constraint::kTipHeight: return "tip_height";
    case Constraint::kSupportCollision: return "support_collision";
    case Constraint::kNoSecondContact: return "no_second_contact";
    case Constraint::kFrictionCone: return "friction_cone";
    case Constraint::kNotParallel: return "not_parallel";
    case Constraint::kCommonArea: return "common_area";
    case Constraint::kObjectCollision: return "object_collision";
  }
  return "unknown";
}

bool IsObjectConstraint(Constraint constraint) {
  // object_collision depends on the approach, so on the pose: a pose constraint.
  if (constraint == Constraint::kObjectCollision) return false;
  return static_cast<int>(constraint) <= static_cast<int>(Constraint::kOutsideFacet) ||
         static_cast<int>(constraint) >= static_cast<int>(Constraint::kNoSecondContact);
}

const char* PlannerKindName(PlannerKind planner) {
  switch (planner) {
    case PlannerKind::kThesis: return "thesis";
    case PlannerKind::kAntipodal: return "antipodal";
    case PlannerKind::kFlatFace: return "flat_face";
    case PlannerKind::kContact: return "contact";
  }
  return "unknown";
}

namespace {
constexpr PlannerKind kPlannerKinds[] = {PlannerKind::kThesis, PlannerKind::kAntipodal, PlannerKind::kFlatFace,
                                         PlannerKind::kContact};
}  // namespace

std::vector<std::string> PlannerKindNames() {
  std::vector<std::string> names;
  for (const PlannerKind kind : kPlannerKinds) names.emplace_back(PlannerKindName(kind));
  return names;
}

PlannerKind PlannerKindFromName(const std::string& name) {
  for (const PlannerKind kind : kPlannerKinds) {
    if (name == PlannerKindName(kind)) return kind;
  }
  throw InvalidArgumentError(
      fmt::format("planner '{}' is unknown; expected thesis, antipodal, flat_face or contact", name));
}

std::vector<Constraint> PlannerConstraints(PlannerKind planner) {
  // Each planner's own object constraints; the pose constraints (grasp_angle …
  // support_collision) and, but for the thesis planner's facet_area, contact_band
  // and outside_facet, the jaw separation are shared.
  auto counts = [planner](Constraint c) {
    switch (c) {
      case Constraint::kFacetArea:
      case Constraint::kContactBand:
      case Constraint::kOutsideFacet: return planner == PlannerKind::kThesis || planner == PlannerKind::kContact;
      case Constraint::kNoSecondContact:
      case Constraint::kFrictionCone: return planner == PlannerKind::kAntipodal || planner == PlannerKind::kContact;
      case Constraint::kNotParallel:
      case Constraint::kCommonArea: return planner == PlannerKind::kFlatFace;
      case Constraint::kObjectCollision: return planner == PlannerKind::kContact;
      default: return true;
    }
  };
  std::vector<Constraint> list;
  for (std::size_t i = 0; i < kConstraintCount; ++i) {
    if (counts(static_cast<Constraint>(i))) list.push_back(static_cast<Constraint>(i));
  }
  return list;
}

PlanResult PlanWith(PlannerKind kind, const ConvexHull& hull, const PlannerOptions& options,
                    const AntipodalOptions& antipodal, const FlatFaceOptions& flat_face,
                    const Eigen::Matrix3Xd& normals, const ContactPlannerOptions& contact) {
  switch (kind) {
    case PlannerKind::kThesis: return PlanGrasps(hull, options);
    case PlannerKind::kAntipodal: return PlanAntipodalGrasps(hull, options, antipodal, normals);
    case PlannerKind::kFlatFace: return PlanFlatFaceGrasps(hull, options, flat_face);
    case PlannerKind::kContact: return PlanContactGrasps(hull, options, contact, normals);
  }
  throw InvalidArgumentError(fmt::format("PlanWith: planner kind {} is unknown", static_cast<int>(kind)));
}

void ValidateHullForPlanning(const ConvexHull& hull, const char* who) {
  const Eigen::Index n = hull.points.cols();
  auto bad = [who](const std::string& what) { throw InvalidArgumentError(fmt::format("{}: hull.{}", who, what)); };
  auto vector_text = [](const Eigen::Vector3d& v) { return fmt::format("({}, {}, {})", v.x(), v.y(), v.z()); };
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!hull.points.col(i).allFinite()) {
      bad(fmt::format("points column {} = {}: expected finite coordinates", i, vector_text(hull.points.col(i))));
    }
  }
  // `where` names the index, and is called only for a bad one (a hull has an index per cloud point).
  auto check_index = [&](const auto& where, int index) {
    if (index < 0 || index >= n) {
      bad(fmt::format("{} = {}: expected an index into hull.points, in [0, {})", where(), index, n));
    }
  };
  for (std::size_t k = 0; k < hull.vertex_indices.size(); ++k) {
    check_index([k] { return fmt::format("vertex_indices[{}]", k); }, hull.vertex_indices[k]);
  }
  for (std::size_t t = 0; t < hull.triangles.size(); ++t) {
    for (std::size_t k = 0; k < 3; ++k) {
      check_index([t, k] { return fmt::format("triangles[{}][{}]", t, k); }, hull.triangles[t][k]);
    }
  }
  // A unit normal from normalize() is within a few ulps of length 1; 1e-9
  // allows any rounding of a computed normal and catches a scaled or zero one.
  constexpr double kUnitTolerance = 1e-9;
  for (std::size_t f = 0; f < hull.facets.size(); ++f) {
    const HullFacet& facet = hull.facets[f];
    const std::string where = fmt::format("facets[{}]", f);
    if (facet.vertices.size() < 3) {
      bad(fmt::format("{}.vertices has {} vertices: expected a polygon of at least 3", where, facet.vertices.size()));
    }
    for (std::size_t v = 0; v < facet.vertices.size(); ++v) {
      if (!facet.vertices[v].allFinite()) {
        bad(fmt::format("{}.vertices[{}] = {}: expected finite coordinates", where, v, vector_text(facet.vertices[v])));
      }
    }
    const double length = facet.normal.norm();
    if (!(std::abs(length - 1.0) <= kUnitTolerance)) {
      bad(fmt::format("{}.normal = {} has length {}: expected a unit vector (within {})", where,
                      vector_text(facet.normal), length, kUnitTolerance));
    }
    if (!std::isfinite(facet.offset)) bad(fmt::format("{}.offset = {}: expected a finite value", where, facet.offset));
    if (!(std::isfinite(facet.area) && facet.area >= 0.0)) {
      bad(fmt::format("{}.area = {}: expected a finite, non-negative area", where, facet.area));
    }
    if (!facet.centroid.allFinite()) {
      bad(fmt::format("{}.centroid = {}: expected finite coordinates", where, vector_text(facet.centroid)));
    }
    for (std::size_t m = 0; m < facet.member_points.size(); ++m) {
      check_index([&where, m] { return fmt::format("{}.member_points[{}]", where, m); }, facet.member_points[m]);
    }
  }
  if (!(std::isfinite(hull.area) && hull.area >= 0.0)) {
    bad(fmt::format("area = {}: expected a finite, non-negative area", hull.area));
  }
  if (!hull.solid_centroid.allFinite()) {
    bad(fmt::format("solid_centroid = {}: expected finite coordinates", vector_text(hull.solid_centroid)));
  }
  if (!hull.surface_centroid.allFinite()) {
    bad(fmt::format("surface_centroid = {}: expected finite coordinates", vector_text(hull.surface_centroid)));
  }
}

std::string PlanResult::Summary() const {
  if (status == PlanStatus::kOk) {
    return fmt::format("ok: {} feasible of {} candidates", feasible, candidates);
  }
  std::vector<std::pair<std::size_t, std::size_t>> order;  // (count, constraint)
  for (std::size_t c = 0; c < kConstraintCount; ++c) {
    if (rejected[c] > 0) order.emplace_back(rejected[c], c);
  }
  std::stable_sort(order.begin(), order.end(), [](auto a, auto b) { return a.first > b.first; });
  std::string text = fmt::format("no grasp among {} candidates", candidates);
  for (std::size_t i = 0; i < order.size(); ++i) {
    text += fmt::format("{} {} {}", i == 0 ? ":" : ",", order[i].first,
                        ConstraintName(static_cast<Constraint>(order[i].second)));
  }
  return text;
}

PlanResult PlanGrasps(const ConvexHull& hull, const PlannerOptions& options) {
  ValidatePlannerOptions(options);
  ValidateHullForPlanning(hull, "PlanGrasps");
  PlanResult result;
  const Eigen::Matrix3Xd& points = hull.points;
  const auto& facets = hull.facets;
  const Eigen::Vector3d& com = hull.centre(options.use_surface_centroid ? CentreOfMass::kSurface
                                                                        : CentreOfMass::kSolid);
  const auto& gripper = options.gripper;
  const double widest = gripper.max_opening_m - options.opening_margin_m;  // §6.4.4.1b, with the margin (0: the thesis)
  auto reject = [&result](Constraint c, std::size_t count = 1) {
    result.rejected[static_cast<std::size_t>(c)] += count;
  };

  // p_opposite ranges over every cloud point not on the CGF (§6.4.3). (Hull
  // vertices alone would not do: on a box they all project onto the boundary
  // of the opposite facet, which the interior test (6-38) excludes.)
  const std::size_t n_points = static_cast<std::size_t>(points.cols());

  // ---- Pre-planner data (§6.4.2) and the object's own constraints (§6.4.3, §6.4.4) ----
  // Every CGF visits every cloud point twice (dist_b, then the candidates). The
  // points are visited in blocks that stay in cache, every CGF's test on one
  // block before the next block, so the cloud streams from memory twice
  // whatever the number of facets (at 10^6 points it no longer fits in cache).
  // Each facet's candidates keep the points' order and the facets' order, as
  // a facet-by-facet scan would list them.
  std::vector<PreparedFacet> prepared(facets.size());
  std::vector<std::size_t> cgfs;  // the facets large enough to grasp, in order
  for (std::size_t i = 0; i < facets.size(); ++i) {
    const HullFacet& facet = facets[i];
    PreparedFacet& pf = prepared[i];
    // In ascending order, each once. ComputeConvexHull lists them so, and they are
    // used in place (4 MB at 10^6 points); a caller's hull need not: sorted copy.
    const std::vector<int>& given = facet.member_points;
    if (std::adjacent_find(given.begin(), given.end(), std::greater_equal<int>()) == given.end()) {
      pf.members = given;
    } else {
      pf.own_members = given;
      std::sort(pf.own_members.begin(), pf.own_members.end());
      pf.own_members.erase(std::unique(pf.own_members.begin(), pf.own_members.end()), pf.own_members.end());
      pf.members = pf.own_members;
    }
    const std::size_t count = n_points - pf.members.size();  // the CGF's candidates: opposite points not on it
    result.candidates += count;
    if (facet.area < options.min_facet_area_m2) {  // §6.4.4.2
      reject(Constraint::kFacetArea, count);
      continue;
    }
    cgfs.push_back(i);
    pf.edges = PrepareEdges(facet);
    for (const auto& v : facet.vertices) pf.dist_centre_max = std::max(pf.dist_centre_max, (v - facet.centroid).norm());
    pf.fa_tc = FacetTipCentre(facet);
    pf.lowest = facet.vertices.front();
    for (const auto& v : facet.vertices) {
      if (v.z() < pf.lowest.z()) pf.lowest = v;
    }
    pf.pose_rejection = NormalRejection(facet.normal, options);
    if (!pf.pose_rejection && options.support) pf.R_WG = GripperRotation(facet.normal);
  }
  // (6-16 … 6-18): dist_b = max |A x + B y + C z + D| / |N| over every cloud point (N is unit).
  for (std::size_t b0 = 0; b0 < n_points; b0 += kPointBlock) {
    const std::size_t b1 = std::min(n_points, b0 + kPointBlock);
    for (const std::size_t i : cgfs) {
      const Eigen::Vector3d& n = facets[i].normal;
      const double d = facets[i].offset;
      double dist_b = prepared[i].dist_b;
      for (std::size_t j = b0; j < b1; ++j) {
        dist_b = std::max(dist_b, std::abs(n.dot(points.col(static_cast<Eigen::Index>(j))) + d));
      }
      prepared[i].dist_b = dist_b;
    }
  }
  std::vector<std::vector<int>> per_facet(facets.size());
  for (std::size_t b0 = 0; b0 < n_points; b0 += kPointBlock) {
    const std::size_t b1 = std::min(n_points, b0 + kPointBlock);
    for (const std::size_t i : cgfs) {
      const HullFacet& facet = facets[i];
      PreparedFacet& pf = prepared[i];
      for (std::size_t j = b0; j < b1; ++j) {
        // The facet's own points are no opposite points (the members ascend, as j does).
        while (pf.next_member < pf.members.size() && static_cast<std::size_t>(pf.members[pf.next_member]) < j) {
          ++pf.next_member;
        }
        if (pf.next_member < pf.members.size() && static_cast<std::size_t>(pf.members[pf.next_member]) == j) continue;
        const Projection pr = Project(facet, points.col(static_cast<Eigen::Index>(j)));
        if (pr.width < gripper.min_opening_m) {  // §6.4.4.1a
          reject(Constraint::kTooNarrow);
        } else if (pr.width > widest || pf.dist_b - options.contact_band_m > widest) {  // §6.4.4.1b, c
          reject(Constraint::kTooWide);
        } else if (pf.dist_b - pr.width > options.contact_band_m) {  // §6.4.4.1c, Figure 6-34
          reject(Constraint::kContactBand);
        } else if (!InsideFacet(pf.edges, pr.p_facet)) {  // (6-32 … 6-38)
          reject(Constraint::kOutsideFacet);
        } else {
          per_facet[i].push_back(static_cast<int>(j));
        }
      }
    }
  }
  const CandidateTable object_candidates(hull, com, std::move(per_facet));

  // ---- grip_val (6-43) over the set that passed the object's constraints ----
  // d_com_max is the largest d_com in that set (so the term spans [0, 1]); the
  // centre term's maximum is per facet: the farthest vertex from its centroid,
  // the largest distance any interior p_facet can have. Only the returned
  // grasps are expanded into GraspCandidates: at 10^6 points the object-
  // feasible set has ~10^5 members.
  double d_com_max = 0.0;
  object_candidates.ForEach([&d_com_max](const ObjectCandidate& c) { d_com_max = std::max(d_com_max, c.d_com); });
  const auto& w = options.weights;
  auto terms_of = [&](const ObjectCandidate& c) {
    const HullFacet& facet = facets[static_cast<std::size_t>(c.facet)];
    const PreparedFacet& pf = prepared[static_cast<std::size_t>(c.facet)];
    GripTerms terms;
    terms.area = facet.area / hull.area;
    terms.com = d_com_max > 0.0 ? 1.0 - c.d_com / d_com_max : 1.0;
    terms.centre = pf.dist_centre_max > 0.0 ? 1.0 - c.dist_centre / pf.dist_centre_max : 1.0;
    return terms;
  };
  auto grip_val_of = [&](const ObjectCandidate& c) {
    const GripTerms t = terms_of(c);
    return w.area * t.area + w.com * t.com + w.centre * t.centre;
  };
  // (6-47): tc = fa_tc + ½ dist N, taken into the object (−N: N points outward),
  // halfway across the jaw separation.
  auto tip_centre_of = [&](const ObjectCandidate& c) -> Eigen::Vector3d {
    return prepared[static_cast<std::size_t>(c.facet)].fa_tc - 0.5 * c.width * facets[static_cast<std::size_t>(c.facet)].normal;
  };

  // ---- unique grasp classes (§8.1), the pose constraints (§6.4.4.3 … 6) and the support collision ----
  const double class_tolerance = std::max(options.contact_band_m, 1e-6);
  std::map<std::pair<int, int>, std::size_t> class_of_pair;
  struct ClassAccumulator {
    std::array<int, 2> facets;
    std::size_t count = 0;
    double width_sum = 0.0;
    double best_any = -std::numeric_limits<double>::infinity();
    std::optional<double> best_feasible;
  };
  std::vector<ClassAccumulator> accumulators;
  struct Feasible {
    int facet;
    int point;
    double grip_val;
    double raise;  // support_raise_m
    std::size_t class_index;
  };
  std::vector<Feasible> feasible;
  object_candidates.ForEach([&](const ObjectCandidate& c) {
    const double grip_val = grip_val_of(c);
    const int j = OppositeFacet(hull, c.facet, points.col(c.point), class_tolerance, options.min_facet_area_m2);
    std::array<int, 2> pair = {c.facet, j};
    if (j >= 0) {
      const auto area = [&](int f) { return facets[static_cast<std::size_t>(f)].area; };
      // facets[0]: the larger facet of the pair (ties: the lower index), so both
      // orders of one pair give one class.
      if (area(j) > area(c.facet) || (area(j) == area(c.facet) && j < c.facet)) std::swap(pair[0], pair[1]);
    }
    auto [it, inserted] = class_of_pair.try_emplace(std::make_pair(pair[0], pair[1]), accumulators.size());
    if (inserted) {
      accumulators.emplace_back();
      accumulators.back().facets = pair;
    }
    const std::size_t class_index = it->second;
    auto& acc = accumulators[class_index];
    ++acc.count;
    acc.width_sum += c.width;
    acc.best_any = std::max(acc.best_any, grip_val);

    std::optional<Constraint> why = prepared[static_cast<std::size_t>(c.facet)].pose_rejection;
    // The tip height of §6.4.4.6 is z_fa_tc = z_min of the CGF (6-44), the quantity
    // §6.4.5's height filter keeps above 5 mm: measured at tc, the ½ dist N
    // step of (6-47) would dip a fraction of a millimetre below it whenever a
    // noisy side facet leans outward, and discard the grasp "needlessly".
    double raise = 0.0;
    if (!why) {
      const PreparedFacet& pf = prepared[static_cast<std::size_t>(c.facet)];
      const HullFacet& facet = facets[static_cast<std::size_t>(c.facet)];
      Eigen::Vector3d tc = tip_centre_of(c);
      bool clears = true;
      if (options.support) {
        // The contact points of the grasp line: p_opposite and its projection p_facet (6-30).
        const Eigen::Vector3d p_opposite = points.col(c.point);
        const Eigen::Vector3d p_facet = p_opposite - facet.normal * (facet.normal.dot(p_opposite) + facet.offset);
        const std::optional<double> up = SupportRaise(pf.R_WG, tc, c.width, p_facet, p_opposite, options);
        clears = up.has_value();
        raise = up.value_or(0.0);
        tc -= raise * pf.R_WG.col(2);
      }
      why = TipRejection(facet.normal, tc, pf.lowest, options);
      if (!why && !clears) why = Constraint::kSupportCollision;
    }
    if (why) {
      reject(*why);
      return;
    }
    feasible.push_back({c.facet, c.point, grip_val, raise, class_index});
    acc.best_feasible = std::max(acc.best_feasible.value_or(grip_val), grip_val);
  });
  result.feasible = feasible.size();

  // Classes best first (by the best grip_val of any of their candidates), ids in that order.
  std::vector<std::size_t> class_order(accumulators.size());
  for (std::size_t c = 0; c < class_order.size(); ++c) class_order[c] = c;
  std::stable_sort(class_order.begin(), class_order.end(), [&](std::size_t a, std::size_t b) {
    return accumulators[a].best_any > accumulators[b].best_any;
  });
  std::vector<int> class_id(accumulators.size());
  for (std::size_t rank = 0; rank < class_order.size(); ++rank) {
    const auto& acc = accumulators[class_order[rank]];
    class_id[class_order[rank]] = static_cast<int>(rank);
    GraspClass gc;
    gc.id = static_cast<int>(rank);
    gc.facets = acc.facets;
    gc.normal = facets[static_cast<std::size_t>(acc.facets[0])].normal;
    gc.width_m = acc.width_sum / static_cast<double>(acc.count);
    gc.count = acc.count;
    gc.feasible = acc.best_feasible.has_value();
    gc.best_grip_val = acc.best_feasible;
    result.classes.push_back(gc);
  }

  // ---- final selection (6-57): the largest grip_val first; ties by facet, then point ----
  const auto better = [](const Feasible& a, const Feasible& b) {
    if (a.grip_val != b.grip_val) return a.grip_val > b.grip_val;
    if (a.facet != b.facet) return a.facet < b.facet;
    return a.point < b.point;
  };
  const std::size_t keep = std::min(feasible.size(), static_cast<std::size_t>(options.max_grasps));
  std::partial_sort(feasible.begin(), feasible.begin() + static_cast<std::ptrdiff_t>(keep), feasible.end(), better);
  for (std::size_t r = 0; r < keep; ++r) {
    const Feasible& f = feasible[r];
    const ObjectCandidate c = object_candidates.At(f.facet, f.point);
    const HullFacet& facet = facets[static_cast<std::size_t>(c.facet)];
    PlannedGrasp planned;
    GraspCandidate& g = planned.candidate;
    g.facet = c.facet;
    g.opposite_point = c.point;
    g.normal = facet.normal;
    g.p_opposite = points.col(c.point);
    g.p_facet = g.p_opposite - facet.normal * (facet.normal.dot(g.p_opposite) + facet.offset);  // (6-30)
    g.width_m = c.width;
    g.dist_b_minus_dist_a_m = prepared[static_cast<std::size_t>(c.facet)].dist_b - c.width;
    g.facet_area_m2 = facet.area;
    g.d_com_m = c.d_com;
    g.dist_centre_m = c.dist_centre;
    g.terms = terms_of(c);
    g.grip_val = f.grip_val;
    g.support_raise_m = f.raise;
    g.tip_centre = tip_centre_of(c);
    if (options.support) g.tip_centre -= f.raise * prepared[static_cast<std::size_t>(c.facet)].R_WG.col(2);
    g.class_id = class_id[f.class_index];
    planned.pose = ComputeGraspPose(g.normal, g.tip_centre, options);
    result.grasps.push_back(std::move(planned));
  }
  result.status = result.grasps.empty() ? PlanStatus::kNoGrasp : PlanStatus::kOk;
  return result;
}

}  // namespace grasp

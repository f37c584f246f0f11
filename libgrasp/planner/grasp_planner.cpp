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

// The fold acc = std::max(acc, x) that PlanGrasps' classes take of the grip
// values (their best_any and best_feasible), over one class's candidates from
// one CGF. A class has candidates from at most two CGFs (its two facets), and
// the classes are defined by the order CGF by CGF, each CGF's candidates in
// the points' order; the candidates are visited in blocks of points instead,
// so each CGF's part is folded apart, in its own order, and the parts are
// joined CGF by CGF (ClassAccumulator::Join): exactly the fold over the whole
// sequence, NaN included (std::max(acc, NaN) keeps acc, std::max(NaN, x) NaN).
struct MaxFold {
  bool empty = true;
  double first = 0.0;  // the first value (the start of a fold without a start value)
  double max = -std::numeric_limits<double>::infinity();  // the fold from −∞: never NaN
  void Add(double x) {
    if (empty) first = x;
    empty = false;
    max = std::max(max, x);
  }
};

// One grasp class's candidates from one CGF (§8.1): the opposite points, in
// ascending order, whose opposite contact facet (OppositeFacet) is `opposite`.
struct ClassSlot {
  int opposite = -1;
  std::size_t class_index = 0;
  // The CGF of the class's other facet has the lower index, so its candidates
  // come first in the classes' order: this slot's widths are added to the
  // class's sum only after all of that CGF's (in PosePass).
  bool widths_after_other = false;
  std::vector<int> points;
  std::size_t next = 0;  // the first point not below the block visited (second pass)
  MaxFold any;           // grip_val of every candidate
  MaxFold feasible;      // grip_val of those that pass the pose constraints too
};

// A facet that may be the opposite contact facet of a CGF's candidates
// (FacingFacets), with the cosine n_j · n_i between the normals.
struct FacingFacet {
  int index;
  double dot;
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
  std::vector<FacingFacet> facing;  // the facets that may be its candidates' opposite contact facet
  // The candidates that passed the object's constraints, by class (a few per
  // facet). Only their opposite points are stored (4 bytes each: at 10^6
  // points there are ~10^6 of them, and on a virtual machine every fresh page
  // of memory costs more than recomputing a candidate); Describe recomputes
  // the rest exactly as the first pass computed it.
  std::vector<ClassSlot> slots;
  std::size_t last_slot = 0;  // the slot of the previous candidate (most often the next one's too)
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

// (6-39 … 6-41): d_com = |(p_COM − p_facet) × (p_COM − p_opposite)| / |p_opposite − p_facet|;
// the thesis's (6-41) omits the norm of the cross product.
double DCom(const Eigen::Vector3d& com, const Projection& pr, const Eigen::Vector3d& p_opposite) {
  return (com - pr.p_facet).cross(com - p_opposite).norm() / pr.width;
}

// A candidate that passed the object's own constraints, with its terms.
struct ObjectCandidate {
  int facet;
  int point;
  double width;
  double d_com;
  double dist_centre;
};

// The terms of the candidate (CGF facet_index, p_opposite = point), computed
// the same way by every pass that needs them.
ObjectCandidate Describe(const ConvexHull& hull, const Eigen::Vector3d& com, int facet_index, int point) {
  const HullFacet& facet = hull.facets[static_cast<std::size_t>(facet_index)];
  const Eigen::Vector3d p_opposite = hull.points.col(point);
  const Projection pr = Project(facet, p_opposite);
  const double dist_centre = (facet.centroid - pr.p_facet).norm();  // (6-42)
  return {facet_index, point, pr.width, DCom(com, pr, p_opposite), dist_centre};
}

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

// The facets that may be the opposite contact facet of a CGF's candidates,
// for the grasp classes (§8.1), in index order, with n_j · n_i. Only facets
// that could be grasped themselves (area at least min_facet_area) and that
// face against the CGF (normals more than 120° apart: n_j · n_i < −1/2)
// qualify: slivers along the hull's edges would otherwise split a class.
std::vector<FacingFacet> FacingFacets(const ConvexHull& hull, std::size_t cgf, double min_area) {
  const Eigen::Vector3d& n_i = hull.facets[cgf].normal;
  std::vector<FacingFacet> facing;
  for (std::size_t j = 0; j < hull.facets.size(); ++j) {
    const auto& f = hull.facets[j];
    const double dot = f.normal.dot(n_i);
    if (dot >= -0.5 || f.area < min_area) continue;
    facing.push_back({static_cast<int>(j), dot});
  }
  return facing;
}

// Opposite contact facet of a candidate, for the grasp classes (§8.1): among
// its CGF's facing facets (FacingFacets), the most antiparallel one whose
// plane passes within `tolerance` of p_opposite; if none is that close, the
// one whose plane is nearest; -1 if none qualifies.
int OppositeFacet(const ConvexHull& hull, std::span<const FacingFacet> facing, const Eigen::Vector3d& p,
                  double tolerance) {
  int best_close = -1;
  double best_close_dot = 0.0;
  int best_near = -1;
  double best_near_distance = std::numeric_limits<double>::infinity();
  for (const FacingFacet& candidate : facing) {
    const HullFacet& f = hull.facets[static_cast<std::size_t>(candidate.index)];
    const double distance = std::abs(f.normal.dot(p) + f.offset);
    if (distance <= tolerance && (best_close < 0 || candidate.dot < best_close_dot)) {
      best_close = candidate.index;
      best_close_dot = candidate.dot;
    }
    if (distance < best_near_distance) {
      best_near = candidate.index;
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

namespace {

// One grasp class (§8.1) while PlanGrasps builds it.
struct ClassAccumulator {
  std::array<int, 2> facets;
  std::size_t count = 0;
  double width_sum = 0.0;
  double best_any = -std::numeric_limits<double>::infinity();
  std::optional<double> best_feasible;
  std::pair<int, int> first = {std::numeric_limits<int>::max(), 0};  // (CGF, point) of its first candidate
  // Adds one CGF's part of the folds; the parts come CGF by CGF (MaxFold).
  void Join(const ClassSlot& slot) {
    best_any = std::max(best_any, slot.any.max);
    if (slot.feasible.empty) return;
    if (!best_feasible) {
      best_feasible = std::isnan(slot.feasible.first) ? slot.feasible.first : slot.feasible.max;
    } else if (!std::isnan(*best_feasible)) {
      best_feasible = std::max(*best_feasible, slot.feasible.max);
    }
  }
};

// A candidate that passed every constraint.
struct Feasible {
  int facet;
  int point;
  double grip_val;
  double raise;  // support_raise_m
  std::size_t class_index;
};

// What PlanGrasps' steps share. The passes over the cloud are functions of
// their own: in one function of their joint size GCC no longer inlined the
// small geometry helpers (Project, DCom, Eigen's vector operations) of their
// inner loops, +35 % at 2,700 points.
struct Planning {
  Planning(const ConvexHull& hull_in, const PlannerOptions& options_in, PlanResult& result_in)
      : hull(hull_in),
        options(options_in),
        com(hull_in.centre(options_in.use_surface_centroid ? CentreOfMass::kSurface : CentreOfMass::kSolid)),
        result(result_in) {}
  const ConvexHull& hull;
  const PlannerOptions& options;
  Eigen::Vector3d com;
  PlanResult& result;
  std::vector<PreparedFacet> prepared;
  std::vector<std::size_t> cgfs;  // the facets large enough to grasp, in order
  std::vector<ClassAccumulator> classes;
  std::map<std::pair<int, int>, std::size_t> class_of_pair;
  // d_com_max is the largest d_com over the set that passes the object's
  // constraints (so the term of (6-43) spans [0, 1]).
  double d_com_max = 0.0;

  std::size_t points() const { return static_cast<std::size_t>(hull.points.cols()); }
  void Reject(Constraint c, std::size_t count = 1) { result.rejected[static_cast<std::size_t>(c)] += count; }
};

// The facets' data that does not depend on the cloud, the facet-area rule
// (§6.4.4.2), and the count of all candidates.
void PrepareFacets(Planning& plan) {
  const auto& facets = plan.hull.facets;
  const std::size_t n_points = plan.points();
  plan.prepared.resize(facets.size());
  for (std::size_t i = 0; i < facets.size(); ++i) {
    const HullFacet& facet = facets[i];
    PreparedFacet& pf = plan.prepared[i];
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
    plan.result.candidates += count;
    if (facet.area < plan.options.min_facet_area_m2) {  // §6.4.4.2
      plan.Reject(Constraint::kFacetArea, count);
      continue;
    }
    plan.cgfs.push_back(i);
    pf.edges = PrepareEdges(facet);
    for (const auto& v : facet.vertices) pf.dist_centre_max = std::max(pf.dist_centre_max, (v - facet.centroid).norm());
    pf.fa_tc = FacetTipCentre(facet);
    pf.lowest = facet.vertices.front();
    for (const auto& v : facet.vertices) {
      if (v.z() < pf.lowest.z()) pf.lowest = v;
    }
    pf.facing = FacingFacets(plan.hull, i, plan.options.min_facet_area_m2);
    pf.pose_rejection = NormalRejection(facet.normal, plan.options);
    if (!pf.pose_rejection && plan.options.support) pf.R_WG = GripperRotation(facet.normal);
  }
}

// (6-16 … 6-18): dist_b = max |A x + B y + C z + D| / |N| over every cloud point (N is unit).
void DistB(Planning& plan) {
  const Eigen::Matrix3Xd& points = plan.hull.points;
  const std::size_t n_points = plan.points();
  for (std::size_t b0 = 0; b0 < n_points; b0 += kPointBlock) {
    const std::size_t b1 = std::min(n_points, b0 + kPointBlock);
    for (const std::size_t i : plan.cgfs) {
      const Eigen::Vector3d& n = plan.hull.facets[i].normal;
      const double d = plan.hull.facets[i].offset;
      double dist_b = plan.prepared[i].dist_b;
      for (std::size_t j = b0; j < b1; ++j) {
        dist_b = std::max(dist_b, std::abs(n.dot(points.col(static_cast<Eigen::Index>(j))) + d));
      }
      plan.prepared[i].dist_b = dist_b;
    }
  }
}

// The slot of CGF i's candidates whose opposite contact facet is `opposite`,
// made (with its class, if new) at the first of them.
ClassSlot& SlotFor(Planning& plan, std::size_t i, int opposite) {
  PreparedFacet& pf = plan.prepared[i];
  if (pf.last_slot < pf.slots.size() && pf.slots[pf.last_slot].opposite == opposite) return pf.slots[pf.last_slot];
  for (std::size_t s = 0; s < pf.slots.size(); ++s) {
    if (pf.slots[s].opposite == opposite) {
      pf.last_slot = s;
      return pf.slots[s];
    }
  }
  const int cgf = static_cast<int>(i);
  std::array<int, 2> pair = {cgf, opposite};
  if (opposite >= 0) {
    const auto area = [&](int f) { return plan.hull.facets[static_cast<std::size_t>(f)].area; };
    // facets[0]: the larger facet of the pair (ties: the lower index), so both
    // orders of one pair give one class.
    if (area(opposite) > area(cgf) || (area(opposite) == area(cgf) && opposite < cgf)) std::swap(pair[0], pair[1]);
  }
  auto [it, inserted] = plan.class_of_pair.try_emplace(std::make_pair(pair[0], pair[1]), plan.classes.size());
  if (inserted) {
    plan.classes.emplace_back();
    plan.classes.back().facets = pair;
  }
  ClassSlot& slot = pf.slots.emplace_back();
  slot.opposite = opposite;
  slot.class_index = it->second;
  slot.widths_after_other = opposite >= 0 && opposite < cgf;
  pf.last_slot = pf.slots.size() - 1;
  return slot;
}

// The object's own constraints (§6.4.3, §6.4.4.1, the interior test); the
// candidates that pass are sorted into their grasp classes (§8.1) while their
// points are in cache. A class is the unordered pair (CGF, opposite contact
// facet); it is made at its first candidate in the blocks' order, and
// OrderClasses renumbers the classes in the order CGF by CGF.
void ObjectPass(Planning& plan) {
  const Eigen::Matrix3Xd& points = plan.hull.points;
  const PlannerOptions& options = plan.options;
  const std::size_t n_points = plan.points();
  const double widest = options.gripper.max_opening_m - options.opening_margin_m;  // §6.4.4.1b, with the margin (0: the thesis)
  const double class_tolerance = std::max(options.contact_band_m, 1e-6);
  std::vector<int> passed;  // one CGF's candidates in one block that pass
  passed.reserve(kPointBlock);
  for (std::size_t b0 = 0; b0 < n_points; b0 += kPointBlock) {
    const std::size_t b1 = std::min(n_points, b0 + kPointBlock);
    for (const std::size_t i : plan.cgfs) {
      const HullFacet& facet = plan.hull.facets[i];
      PreparedFacet& pf = plan.prepared[i];
      for (std::size_t j = b0; j < b1; ++j) {
        // The facet's own points are no opposite points (the members ascend, as j does).
        while (pf.next_member < pf.members.size() && static_cast<std::size_t>(pf.members[pf.next_member]) < j) {
          ++pf.next_member;
        }
        if (pf.next_member < pf.members.size() && static_cast<std::size_t>(pf.members[pf.next_member]) == j) continue;
        const Projection pr = Project(facet, points.col(static_cast<Eigen::Index>(j)));
        if (pr.width < options.gripper.min_opening_m) {  // §6.4.4.1a
          plan.Reject(Constraint::kTooNarrow);
        } else if (pr.width > widest || pf.dist_b - options.contact_band_m > widest) {  // §6.4.4.1b, c
          plan.Reject(Constraint::kTooWide);
        } else if (pf.dist_b - pr.width > options.contact_band_m) {  // §6.4.4.1c, Figure 6-34
          plan.Reject(Constraint::kContactBand);
        } else if (!InsideFacet(pf.edges, pr.p_facet)) {  // (6-32 … 6-38)
          plan.Reject(Constraint::kOutsideFacet);
        } else {
          passed.push_back(static_cast<int>(j));
        }
      }
      for (const int j : passed) {
        const Eigen::Vector3d p_opposite = points.col(j);
        const Projection pr = Project(facet, p_opposite);
        plan.d_com_max = std::max(plan.d_com_max, DCom(plan.com, pr, p_opposite));
        const int opposite = OppositeFacet(plan.hull, pf.facing, p_opposite, class_tolerance);
        ClassSlot& slot = SlotFor(plan, i, opposite);
        slot.points.push_back(j);
        ClassAccumulator& acc = plan.classes[slot.class_index];
        ++acc.count;
        // The class's width sum in the order CGF by CGF: this CGF's widths in
        // the points' order, the other CGF's after them (PosePass) when that
        // one comes first.
        if (!slot.widths_after_other) acc.width_sum += pr.width;
      }
      passed.clear();
    }
  }
}

// Renumbers the classes in the order of their first candidate CGF by CGF (the
// order their ids' ties follow).
void OrderClasses(Planning& plan) {
  auto& classes = plan.classes;
  for (const std::size_t i : plan.cgfs) {
    for (const ClassSlot& slot : plan.prepared[i].slots) {
      auto& first = classes[slot.class_index].first;
      first = std::min(first, std::make_pair(static_cast<int>(i), slot.points.front()));
    }
  }
  std::vector<std::size_t> order(classes.size());
  for (std::size_t c = 0; c < order.size(); ++c) order[c] = c;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return classes[a].first < classes[b].first; });
  std::vector<std::size_t> index_of(order.size());
  std::vector<ClassAccumulator> sorted;
  sorted.reserve(order.size());
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    index_of[order[rank]] = rank;
    sorted.push_back(classes[order[rank]]);
  }
  classes = std::move(sorted);
  for (const std::size_t i : plan.cgfs) {
    for (ClassSlot& slot : plan.prepared[i].slots) slot.class_index = index_of[slot.class_index];
  }
}

// ---- grip_val (6-43) over the set that passed the object's constraints ----
// The centre term's maximum is per facet: the farthest vertex from its
// centroid, the largest distance any interior p_facet can have.
GripTerms TermsOf(const Planning& plan, const ObjectCandidate& c) {
  const HullFacet& facet = plan.hull.facets[static_cast<std::size_t>(c.facet)];
  const PreparedFacet& pf = plan.prepared[static_cast<std::size_t>(c.facet)];
  GripTerms terms;
  terms.area = facet.area / plan.hull.area;
  terms.com = plan.d_com_max > 0.0 ? 1.0 - c.d_com / plan.d_com_max : 1.0;
  terms.centre = pf.dist_centre_max > 0.0 ? 1.0 - c.dist_centre / pf.dist_centre_max : 1.0;
  return terms;
}

double GripVal(const Planning& plan, const ObjectCandidate& c) {
  const GripTerms t = TermsOf(plan, c);
  const auto& w = plan.options.weights;
  return w.area * t.area + w.com * t.com + w.centre * t.centre;
}

// (6-47): tc = fa_tc + ½ dist N, taken into the object (−N: N points outward),
// halfway across the jaw separation.
Eigen::Vector3d TipCentreOf(const Planning& plan, const ObjectCandidate& c) {
  return plan.prepared[static_cast<std::size_t>(c.facet)].fa_tc -
         0.5 * c.width * plan.hull.facets[static_cast<std::size_t>(c.facet)].normal;
}

// The classes' grip values, the pose constraints (§6.4.4.3 … 6) and the
// support collision: a second pass over the candidates that passed
// ObjectPass, in the same blocks of points (each slot's points ascend), so
// that each is read from cache, where a pass CGF by CGF would stream the
// whole cloud once per CGF. Returns the feasible candidates.
std::vector<Feasible> PosePass(Planning& plan) {
  const Eigen::Matrix3Xd& points = plan.hull.points;
  const PlannerOptions& options = plan.options;
  const std::size_t n_points = plan.points();
  std::vector<Feasible> feasible;
  bool nan_grip_val = false;
  for (std::size_t b0 = 0; b0 < n_points; b0 += kPointBlock) {
    const int b1 = static_cast<int>(std::min(n_points, b0 + kPointBlock));
    for (const std::size_t i : plan.cgfs) {
      PreparedFacet& pf = plan.prepared[i];
      const HullFacet& facet = plan.hull.facets[i];
      for (ClassSlot& slot : pf.slots) {
        ClassAccumulator& acc = plan.classes[slot.class_index];
        for (; slot.next < slot.points.size() && slot.points[slot.next] < b1; ++slot.next) {
          const ObjectCandidate c = Describe(plan.hull, plan.com, static_cast<int>(i), slot.points[slot.next]);
          const double grip_val = GripVal(plan, c);
          if (slot.widths_after_other) acc.width_sum += c.width;
          slot.any.Add(grip_val);

          std::optional<Constraint> why = pf.pose_rejection;
          // The tip height of §6.4.4.6 is z_fa_tc = z_min of the CGF (6-44), the quantity
          // §6.4.5's height filter keeps above 5 mm: measured at tc, the ½ dist N
          // step of (6-47) would dip a fraction of a millimetre below it whenever a
          // noisy side facet leans outward, and discard the grasp "needlessly".
          double raise = 0.0;
          if (!why) {
            Eigen::Vector3d tc = TipCentreOf(plan, c);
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
            plan.Reject(*why);
            continue;
          }
          feasible.push_back({c.facet, c.point, grip_val, raise, slot.class_index});
          slot.feasible.Add(grip_val);
          nan_grip_val = nan_grip_val || std::isnan(grip_val);
        }
      }
    }
  }
  for (const std::size_t i : plan.cgfs) {  // CGF by CGF: each class's parts in the order that defines it
    for (const ClassSlot& slot : plan.prepared[i].slots) plan.classes[slot.class_index].Join(slot);
  }
  // The final selection is the same for any order of `feasible` while its
  // comparison is a strict order; a NaN grip_val (a zero width, possible with
  // gripper.min_opening_m = 0) breaks that, and the order CGF by CGF, the
  // points' order within each, is restored.
  if (nan_grip_val) {
    std::sort(feasible.begin(), feasible.end(), [](const Feasible& a, const Feasible& b) {
      return std::make_pair(a.facet, a.point) < std::make_pair(b.facet, b.point);
    });
  }
  return feasible;
}

}  // namespace

PlanResult PlanGrasps(const ConvexHull& hull, const PlannerOptions& options) {
  ValidatePlannerOptions(options);
  ValidateHullForPlanning(hull, "PlanGrasps");
  PlanResult result;
  Planning plan(hull, options, result);
  const auto& facets = hull.facets;

  // p_opposite ranges over every cloud point not on the CGF (§6.4.3). (Hull
  // vertices alone would not do: on a box they all project onto the boundary
  // of the opposite facet, which the interior test (6-38) excludes.)
  //
  // ---- Pre-planner data (§6.4.2), the object's own constraints (§6.4.3, §6.4.4), the classes ----
  // Every CGF visits every cloud point twice (dist_b, then the candidates), and
  // its candidates that pass the object's constraints once more (grip_val and
  // the pose constraints). The points are visited in blocks that stay in
  // cache, every CGF's test on one block before the next block, so the cloud
  // streams from memory three times whatever the number of facets (at 10^6
  // points it no longer fits in cache). Each facet's candidates keep the
  // points' order; what depends on the order across facets (the classes'
  // order, width sums and best grip values) is made as a scan CGF by CGF makes
  // it. Only the returned grasps are expanded into GraspCandidates: at 10^6
  // points the object-feasible set has ~10^5 members.
  PrepareFacets(plan);
  DistB(plan);
  ObjectPass(plan);
  OrderClasses(plan);
  std::vector<Feasible> feasible = PosePass(plan);
  result.feasible = feasible.size();
  const auto& accumulators = plan.classes;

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
    const ObjectCandidate c = Describe(hull, plan.com, f.facet, f.point);
    const HullFacet& facet = facets[static_cast<std::size_t>(c.facet)];
    const PreparedFacet& pf = plan.prepared[static_cast<std::size_t>(c.facet)];
    PlannedGrasp planned;
    GraspCandidate& g = planned.candidate;
    g.facet = c.facet;
    g.opposite_point = c.point;
    g.normal = facet.normal;
    g.p_opposite = hull.points.col(c.point);
    g.p_facet = g.p_opposite - facet.normal * (facet.normal.dot(g.p_opposite) + facet.offset);  // (6-30)
    g.width_m = c.width;
    g.dist_b_minus_dist_a_m = pf.dist_b - c.width;
    g.facet_area_m2 = facet.area;
    g.d_com_m = c.d_com;
    g.dist_centre_m = c.dist_centre;
    g.terms = TermsOf(plan, c);
    g.grip_val = f.grip_val;
    g.support_raise_m = f.raise;
    g.tip_centre = TipCentreOf(plan, c);
    if (options.support) g.tip_centre -= f.raise * pf.R_WG.col(2);
    g.class_id = class_id[f.class_index];
    planned.pose = ComputeGraspPose(g.normal, g.tip_centre, options);
    result.grasps.push_back(std::move(planned));
  }
  result.status = result.grasps.empty() ? PlanStatus::kNoGrasp : PlanStatus::kOk;
  return result;
}

}  // namespace grasp

#pragma once
// The facet / opposite-point grasp planner of the thesis (§6.3–6.5), the
// antipodal baseline that most peers use, and the flat-face planner of Bone et
// al. 2008 that the thesis compares itself with (§2.2.1, §9.5), behind one
// result type.
//
// Thesis planner, in the order PlanGrasps runs it:
//  1. pre-planner data (§6.4.2): for every facet of the merged convex hull the
//     largest distance dist_b from its plane to any cloud point (6-16 … 6-18);
//  2. for every candidate grasp facet (CGF) and every cloud point p_opposite not
//     on it (§6.4.3): its projection p_facet onto the facet plane (6-19 … 6-30),
//     the jaw separation dist_a = |p_opposite − p_facet| (6-31), whether p_facet
//     lies inside the facet polygon (6-32 … 6-38), the distance d_com from the
//     centre of mass to the grasp line (6-39 … 6-41, with the norm the thesis
//     drops), the distance from the facet centroid to p_facet (6-42), the
//     quality grip_val (6-43) and the tip centre tc (6-44 … 6-47);
//  3. the reductions of §6.4.4 — the object's own constraints (facet area, jaw
//     separation, contact band, interior test) and those of the current pose
//     (grasp-angle window (6-48, 6-49), modelling-error band, table collision
//     (6-50 … 6-56), tip height) and, when PlannerOptions::support describes
//     obstacles under the object, the support collision of the gripper's jaw
//     plates and housing swept along the approach (ours, docs/planner.md),
//     which may raise tc back along the approach until they clear;
//  4. selection of the best grip_val (6-57), or, when nothing survives, the
//     reasons counted per constraint (§6.4.6) — an outcome, not an exception;
//  5. execution geometry (§6.5): approach vector (6-58 … 6-63), gripper angles
//     θx = 0, θy, θz (6-64 … 6-68, folded into [0, π) plus the laser-bracket
//     rule), approach point (6-69) and the full gripper pose X_WG.
// It also groups the candidates into unique grasp classes (§8.1) — one per
// pair of opposing contact facets — and says which classes the current pose
// leaves open, which tells a caller whether tumbling the object could help.
//
// Frames: the hull and every result are in the world frame w (z up, table at
// z = 0). The gripper frame G has its origin at the tip centre tc, x_G along
// the jaw-closing axis (the chosen facet's outward normal, up to the sign the
// θz fold picks), z_G along the approach vector (from the gripper into the
// object), y_G = z_G × x_G. Units: metres and radians.
//
// Embeddable: this header needs only Eigen and grasp::hull.
//
// Embedding contract. The planners check the hull they are given and throw
// InvalidArgumentError naming the first bad field (ValidateHullForPlanning:
// finite points, indices in range, facets with at least 3 finite vertices,
// unit normals, finite non-negative areas) instead of trusting it; both
// planners throw the same type for the same bad input (InvalidArgumentError
// for bad options and bad hulls). Thread safety: PlanGrasps,
// PlanAntipodalGrasps and ComputeGraspPose keep no state between calls (the
// antipodal sampler's Rng is local, seeded by AntipodalOptions::seed) and
// may be called concurrently, also on the same hull and options; a result
// depends only on the arguments.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/planner_options.hpp"

namespace grasp {

/// The §6.4.4 reductions, in the order a candidate meets them. The first four
/// belong to the object (they do not change when it is moved), the rest to its
/// pose on the table.
enum class Constraint {
  kFacetArea,           ///< "facet_area": A_f below min_facet_area_m2 (§6.4.4.2)
  kTooNarrow,           ///< "too_narrow": dist_a below min_opening_m (§6.4.4.1a)
  kTooWide,             ///< "too_wide": dist_a, or dist_b less the contact band, above max_opening_m (§6.4.4.1b, c)
  kContactBand,         ///< "contact_band": dist_b − dist_a above contact_band_m (§6.4.4.1c, Figure 6-34)
  kOutsideFacet,        ///< "outside_facet": p_facet not inside the facet (6-32 … 6-38)
  kGraspAngle,          ///< "grasp_angle": normal inside the no-grasp cone about z_w (6-48, 6-49)
  kModellingErrorBand,  ///< "modelling_error_band": α < γ < α + β (§6.4.4.4)
  kTableCollision,      ///< "table_collision": z_tc − d1 sin θ ≤ 0 (6-50 … 6-56)
  kTipHeight,           ///< "tip_height": z_tc below min_tip_height_m (§6.4.4.6)
  kSupportCollision,    ///< "support_collision": jaws or housing, swept along the approach, within
                        ///< support_clearance_m of PlannerOptions::support (ours; only with a support)
  // The antipodal baseline's own object constraints (it has no facets):
  kNoSecondContact,     ///< "no_second_contact": the closing line from p1 along −n1 meets no cloud surface
  kFrictionCone,        ///< "friction_cone": the grasp axis lies outside a contact's friction cone (§6.3.1)
  // The flat-face baseline's own object constraints (pairs of facets):
  kNotParallel,         ///< "not_parallel": the facets' normals are further than parallel_tolerance_rad from opposite
  kCommonArea,          ///< "common_area": their common projected area is below min_common_area_m2
  // The contact planner's own pose constraint (the jaws' real volume against the cloud):
  kObjectCollision,     ///< "object_collision": a jaw plate (open, swept along the approach) or the housing
                        ///< meets a part of the object other than the contacts
};
inline constexpr std::size_t kConstraintCount = 15;
/// The snake_case name used in JSON output and docs.
const char* ConstraintName(Constraint constraint);
/// True for the constraints that belong to the object, not its pose.
bool IsObjectConstraint(Constraint constraint);

enum class PlannerKind {
  kThesis,     ///< "thesis": PlanGrasps
  kAntipodal,  ///< "antipodal": PlanAntipodalGrasps
  kFlatFace,   ///< "flat_face": PlanFlatFaceGrasps
  kContact,    ///< "contact": PlanContactGrasps
};
/// "thesis", "antipodal", "flat_face" or "contact".
const char* PlannerKindName(PlannerKind planner);
/// Every planner's name, in PlannerKind order (for a CLI's choices).
std::vector<std::string> PlannerKindNames();
/// The planner of that name; throws InvalidArgumentError naming the value
/// and the names expected otherwise.
PlannerKind PlannerKindFromName(const std::string& name);
/// The constraints a planner can count, in Constraint order: the thesis
/// planner's first ten; the contact planner's the thesis planner's ten (its
/// first stage) and no_second_contact, friction_cone, object_collision; the antipodal one's too_narrow, too_wide,
/// no_second_contact, friction_cone and the pose constraints (grasp_angle …
/// support_collision); the flat-face one's too_narrow, too_wide,
/// not_parallel, common_area and the pose constraints. The others are always
/// 0 in its PlanResult.
std::vector<Constraint> PlannerConstraints(PlannerKind planner);

/// The three weighted terms of grip_val (6-43), each before its weight.
struct GripTerms {
  double area = 0.0;    ///< A_f / A_ob, in (0, 1/2)
  double com = 0.0;     ///< 1 − d_com / d_com_max, in [0, 1]
  double centre = 0.0;  ///< 1 − dist(c_f, p_facet) / dist_max, in [0, 1]
};

/// The contact planner's score terms (ContactScoreWeights), each before its weight, in [0, 1].
struct ContactTerms {
  double com = 0.0;        ///< 1 − com_arm_m / d_ref, d_ref = half the cloud's bounding-box diagonal
  double alignment = 0.0;  ///< 1 − (larger contact-normal angle from the closing axis) / atan μ
  double patch = 0.0;      ///< smaller patch area / reference_patch_m2, at most 1
  double depth = 0.0;      ///< shallower contact depth inside the plates / engagement_m, at most 1
  double patch_area_m2[2] = {0.0, 0.0};  ///< patch areas at p_facet and p_opposite [m²]
  double depth_m = 0.0;    ///< the shallower contact's depth inside the plates [m]
  /// Gravity's lever arm about the grasp: the horizontal distance of the centre of mass from the
  /// midpoint of the two patch centroids [m].
  double com_arm_m = 0.0;
};

/// One facet / opposite-point candidate (thesis set S, §6.4.3).
struct GraspCandidate {
  int facet = -1;            ///< index into ConvexHull::facets (the CGF); -1 for antipodal grasps
  int opposite_point = -1;   ///< index into ConvexHull::points of p_opposite
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< outward unit normal N of the CGF
  Eigen::Vector3d p_facet = Eigen::Vector3d::Zero();     ///< (6-30) [m]
  Eigen::Vector3d p_opposite = Eigen::Vector3d::Zero();  ///< [m]
  double width_m = 0.0;               ///< jaw separation dist_a (6-31) [m]
  double dist_b_minus_dist_a_m = 0.0; ///< contact-band measure (Figure 6-34) [m]
  double facet_area_m2 = 0.0;         ///< A_f [m²]
  double d_com_m = 0.0;               ///< (6-41) [m]
  double dist_centre_m = 0.0;         ///< (6-42) [m]
  GripTerms terms;
  double grip_val = 0.0;              ///< (6-43); for antipodal grasps, its own quality
  Eigen::Vector3d tip_centre = Eigen::Vector3d::Zero();  ///< tc (6-44 … 6-47), raised by support_raise_m [m]
  /// How far tc was moved back along the approach (−a) from (6-47) so that the
  /// gripper clears PlannerOptions::support; 0 without a support. [m]
  double support_raise_m = 0.0;
  /// The contact planner's thesis stage: how much further tc was moved back
  /// along the approach so that the housing clears the object's own cloud (the
  /// thesis checks the gripper against the table only; on an object taller than
  /// the plates are deep the housing would come down on its top). [m]
  double housing_raise_m = 0.0;
  int class_id = -1;                  ///< index into PlanResult::classes, -1 if none
  /// Set for grasps of the contact planner's cloud stage (PlanContactGrasps).
  std::optional<ContactTerms> contact;
};

/// Where and how the gripper goes (§6.5).
struct GraspPose {
  Eigen::Vector3d approach = -Eigen::Vector3d::UnitZ();  ///< unit approach vector a (6-58 … 6-63)
  Eigen::Vector3d approach_point = Eigen::Vector3d::Zero();  ///< (6-69) [m]
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();    ///< gripper frame at tc
  double theta_x = 0.0;  ///< always 0 (§6.5.1, Figure 6-46) [rad]
  double theta_y = 0.0;  ///< tilt of the approach from vertical [rad]
  double theta_z = 0.0;  ///< rotation about z_w, folded by the jaw symmetry [rad]
};

struct PlannedGrasp {
  GraspCandidate candidate;
  GraspPose pose;
};

/// A unique grasp (§8.1): the candidates that squeeze the same pair of
/// opposing facets.
struct GraspClass {
  int id = -1;
  std::array<int, 2> facets = {-1, -1};  ///< the CGF and the facet of its opposite points
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< outward normal of facets[0]
  double width_m = 0.0;   ///< mean jaw separation of its candidates [m]
  std::size_t count = 0;  ///< its candidates that pass the object's own constraints
  bool feasible = false;  ///< some candidate also passes the pose constraints
  std::optional<double> best_grip_val;  ///< best grip_val among the feasible ones
};

enum class PlanStatus { kOk, kNoGrasp };

struct PlanResult {
  PlanStatus status = PlanStatus::kNoGrasp;
  /// The best grasps, best first (at most PlannerOptions::max_grasps).
  std::vector<PlannedGrasp> grasps;
  /// Unique grasp classes, best first (thesis planner only).
  std::vector<GraspClass> classes;
  /// How many candidates each constraint removed; a candidate counts under the
  /// first constraint (in Constraint order) that it fails.
  std::array<std::size_t, kConstraintCount> rejected{};
  /// Candidates considered (feasible + rejected).
  std::size_t candidates = 0;
  /// Candidates that passed every constraint.
  std::size_t feasible = 0;

  /// How many candidates `constraint` removed (rejected[constraint]).
  [[nodiscard]] std::size_t Rejected(Constraint constraint) const {
    return rejected[static_cast<std::size_t>(constraint)];
  }

  /// "ok: 412 feasible of 9731" or "no grasp: 8122 too_wide, 1609 grasp_angle".
  [[nodiscard]] std::string Summary() const;
};

/// The checks both planners make on the hull they are given (see the
/// overview): throws InvalidArgumentError naming the field and the value,
/// e.g. "PlanGrasps: hull.facets[2].member_points[5] = 913: expected an index
/// into hull.points, in [0, 120)". `who` prefixes the message.
void ValidateHullForPlanning(const ConvexHull& hull, const char* who);

/// The thesis planner (§6.4, §6.5) on a merged hull. Throws InvalidArgumentError
/// for invalid options or an invalid hull (ValidateHullForPlanning); "no
/// grasp" is a result, not an error.
PlanResult PlanGrasps(const ConvexHull& hull, const PlannerOptions& options = {});

/// The antipodal baseline: samples a first contact p1 on the cloud, casts the
/// closing line along −n1 and pairs p1 with a second contact p2 whose normal
/// opposes it, both inside the friction cone (half-angle atan μ); scores by the
/// larger cone angle used (grip_val = 1 − angle / cone). `normals` (unit, one
/// per column of hull.points, outward) are used when given (3 x N), else they
/// are estimated by a local plane fit oriented away from the hull's interior.
/// The same pose constraints and execution geometry as the thesis planner
/// apply. Seeded by antipodal.seed: same inputs, same result.
///
/// Counts: `candidates` is antipodal.samples (draws with replacement; a point
/// drawn twice counts twice). Its own object constraints (PlannerConstraints):
/// "no_second_contact" — the closing line meets no second contact;
/// "too_narrow" / "too_wide" — the jaw separation |p2 − p1| (too_wide also
/// when the farthest point on the line lies beyond the jaws' reach);
/// "friction_cone" — the axis outside a friction cone. The thesis's
/// facet_area, contact_band and outside_facet are never counted. The pose
/// constraints use n1 as the closing axis and tc = (p1 + p2) / 2.
/// Each grasp is one contact pair: facet = -1, p_facet = p1, p_opposite = p2,
/// opposite_point = index of p2, normal = n1, width_m = |p2 − p1|, d_com_m =
/// distance of the centre of mass from the grasp line, dist_b_minus_dist_a_m =
/// how far p2 lies inside the farthest point on the line; terms, facet_area_m2
/// and dist_centre_m are 0 (GripTerms belong to the thesis's (6-43)). `classes`
/// stays empty and class_id = -1: grasp classes are a thesis-planner concept.
/// Throws InvalidArgumentError for invalid options (either struct), an
/// invalid hull (ValidateHullForPlanning), a `normals` matrix whose column
/// count is neither 0 nor hull.points.cols(), a zero or non-finite normal, or
/// a cloud with fewer than 2 points.
PlanResult PlanAntipodalGrasps(const ConvexHull& hull, const PlannerOptions& options = {},
                               const AntipodalOptions& antipodal = {},
                               const Eigen::Matrix3Xd& normals = Eigen::Matrix3Xd());

/// The flat-face baseline after Bone et al. 2008 ([16], thesis §2.2.1), the
/// planner the thesis compares its own with in §9.5: "nearly flat, nearly
/// parallel surfaces with a common projected area above a certain threshold",
/// the larger that area the better. The flat surfaces are the merged hull's
/// facets (the same model the thesis planner gets). A candidate is an
/// unordered pair of facets {i, j}; in the order checked:
///  1. "not_parallel": angle(n_i, −n_j) above flat_face.parallel_tolerance_rad;
///  2. "common_area": both polygons projected along the closing axis
///     u = (n_i − n_j) / |n_i − n_j| onto a plane normal to it overlap by less
///     than flat_face.min_common_area_m2 (an empty overlap counts here);
///  3. "too_narrow" / "too_wide": the distance between the two facet planes
///     along u through the centroid of the overlap, against the gripper's
///     opening range;
///  4. the thesis's pose constraints (grasp angle … support collision) with
///     closing axis u and tip centre tc halfway between the planes on that
///     line (the tip height is that of tc, as for the antipodal baseline).
/// Best first by common area (ties: the lower facet indices). Each grasp:
/// facet = the pair's larger facet (i), opposite_point = -1, normal = u
/// (outward from facet i), p_facet / p_opposite = where the line meets the
/// planes of i / j, width_m = |p_opposite − p_facet|, facet_area_m2 = the
/// common area, grip_val = common area / hull.area, d_com_m = distance of the
/// centre of mass from the line, terms and dist_centre_m 0. `classes` has one
/// class per pair that passes 1–3 (count 1), so tumbling works as with the
/// thesis planner. `candidates` = F(F − 1) / 2 for F facets. Throws
/// InvalidArgumentError for invalid options (either struct) or an invalid
/// hull (ValidateHullForPlanning).
PlanResult PlanFlatFaceGrasps(const ConvexHull& hull, const PlannerOptions& options = {},
                              const FlatFaceOptions& flat_face = {});

/// The contact planner (docs/planner.md, "The contact planner"), for the
/// objects the hull hides: handles, rims, curved flanks, thin edges.
///  1. With contact.thesis_first, PlanGrasps; its result is returned as it is
///     when it has a grasp (the thesis objects are planned exactly as the
///     thesis plans them).
///  2. Otherwise grasps on the cloud itself. contact.samples first contacts p1
///     whose outward normal n1 passes the grasp-angle window and the
///     modelling-error band are drawn (seeded by contact.seed; normals given
///     or estimated as the antipodal baseline does). The gripper frame has
///     x_G = n1 (its level projection when n1 is within level_snap_rad of
///     horizontal) and the approach of (6-63); the plate tips aim
///     contact.engagement_m past p1. The two plates, each jaw_width ×
///     jaw_depth, close from the open position: each first meets the cloud
///     point farthest out along ±x_G inside the closing box between them, and
///     the frame is moved along x_G until those two contacts are centred (at
///     most three times). Then, in order, a candidate is rejected by
///     "no_second_contact" (the closing box is empty or holds one contact
///     only), "too_narrow" / "too_wide" (the jaw separation against
///     min_opening and max_opening − contact.opening_margin_m), "support_collision" /
///     "table_collision" (the plates and housing, swept along the approach,
///     cannot clear the support or the table by support_clearance_m with the
///     contacts still min_engagement_m inside the plates, after raising the
///     tips back along the approach as SupportRaise does, and above
///     min_tip_height_m), "object_collision" (a cloud point within
///     clearance_m of a plate's open column or of the housing, over the
///     approach sweep: a jaw inside a bowl that would pass through its wall),
///     "friction_cone" (the surface normal at either patch's centre point —
///     its point nearest the patch centroid — further than atan μ from the
///     closing axis, unsigned: a plate meeting a slope or an edge; with
///     plate_face_contacts only patches at the plates' edges are tested).
///  3. The score is the weighted mean of ContactTerms (ContactScoreWeights), best
///     first; one grasp per pair of contact points.
/// Counts: candidates = the thesis stage's candidates (when it ran) + the
/// draws; rejected adds both stages' counts (draws whose normal fails the
/// window count as grasp_angle / modelling_error_band). Each cloud-stage
/// grasp: facet = -1, p_facet = the +x_G patch's centre point (where n1
/// points out), p_opposite = the −x_G one, opposite_point = its index, normal = x_G,
/// width_m = their separation along x_G, tip_centre = the centred, raised
/// frame's origin, support_raise_m = the raise, d_com_m = the distance of the
/// centre of mass from the line through the patch centroids, grip_val and
/// `contact` = the terms; terms (6-43) and facet_area_m2 0. `classes` are the
/// thesis stage's (hull facet pairs, for tumbling). Throws
/// InvalidArgumentError for invalid options (either struct; given normals as
/// PlanAntipodalGrasps checks them) or an invalid hull.
PlanResult PlanContactGrasps(const ConvexHull& hull, const PlannerOptions& options = {},
                             const ContactPlannerOptions& contact = {},
                             const Eigen::Matrix3Xd& normals = Eigen::Matrix3Xd());

/// The planner `kind` on `hull` with its own options (`antipodal` and
/// `normals` for kAntipodal, `flat_face` for kFlatFace, `contact` and
/// `normals` for kContact; the others ignored).
PlanResult PlanWith(PlannerKind kind, const ConvexHull& hull, const PlannerOptions& options,
                    const AntipodalOptions& antipodal = {}, const FlatFaceOptions& flat_face = {},
                    const Eigen::Matrix3Xd& normals = Eigen::Matrix3Xd(), const ContactPlannerOptions& contact = {});

/// Execution geometry (§6.5) for a grasp line with outward normal `normal`
/// through tip centre `tip_centre`: approach vector (6-63), the θz fold and
/// laser-bracket rule, θy, approach point (6-69) and X_WG. Requires a normal
/// that is not vertical (|n_z| < 1).
GraspPose ComputeGraspPose(const Eigen::Vector3d& normal, const Eigen::Vector3d& tip_centre,
                           const PlannerOptions& options = {});

}  // namespace grasp

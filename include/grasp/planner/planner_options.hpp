#pragma once
// Options of the grasp planners (thesis §6.3–6.5).
//
// A default-constructed PlannerOptions reproduces the thesis: jaws 102 × 60 mm
// opening to 70 mm with ~26 N (§3.1), minimum facet area 250 mm² (§6.4.4.2),
// minimum tip height 5 mm (§6.4.4.6) and the 5 mm hull-input filter (§6.4.5),
// approach distance 45 mm (§6.5.2). Where
// the thesis gives no number (minimum separation, finger width, contact-band
// threshold, modelling-error band, the grip_val weights) the default is ours
// and docs/planner.md says why. Every field is in SI units. The antipodal
// baseline's own knobs are AntipodalOptions (YAML group "antipodal"), the
// Bone et al. flat-face baseline's FlatFaceOptions (group "flat_face"), the
// contact planner's ContactPlannerOptions (group "contact").
//
// Thread safety: every function here is pure (no shared state) and may be
// called concurrently.
#include <Eigen/Core>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "grasp/core/options.hpp"
#include "grasp/core/workcell_model.hpp"

namespace grasp {

/// One spherical obstacle of a support surface (a playfield bump), in w.
struct SupportSphere {
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();  ///< [m]
  double radius_m = 0.0;                               ///< [m]
};

/// What the object rests on when that is more than the table plane z_w = 0:
/// a horizontal plane at plane_z_m (the table, or a raised playfield top —
/// the thesis's "height of the playfield, stored as a variable", §6.4.6) and
/// spherical obstacles standing on it (§3.1, Figure 3-2). Scene data, not a
/// tunable: it has no YAML form. The upper surface is the highest of the
/// plane and the spheres' upper caps (SupportHeightAt).
struct SupportSurface {
  /// Height of the support plane. [m]
  double plane_z_m = 0.0;
  std::vector<SupportSphere> spheres;
};

/// Weights of the grasp quality metric grip_val (6-43). §6.3.3 asks that it be
/// "heavily weighted on the facet area": the area term A_f/A_ob is below 1/2
/// (typically 0.1–0.3) while the other two terms lie in (0, 1], so the area
/// weight is 5 to make a larger facet win unless the smaller one is much
/// better centred.
struct GripWeights {
  /// Weight_area on A_f / A_ob (6-43).
  double area = 5.0;
  /// Weight_DCM on 1 − d_com / d_com_max (6-43).
  double com = 1.0;
  /// Weight_dist on 1 − dist(c_f, p_facet) / dist_max (6-43).
  double centre = 1.0;
};

struct PlannerOptions {
  /// The jaws the planner plans for (grasp/core/workcell_model.hpp). In a
  /// workcell, PlannerOptionsFor sets it from the cell's one description.
  GripperModel gripper;
  GripWeights weights;
  /// Which centre the d_com term measures against (see grasp/hull/convex_hull.hpp):
  /// the solid's centre of mass (default) or the thesis's surface centroid (6-13).
  bool use_surface_centroid = false;

  /// Minimum facet area A_f (§6.4.4.2: 250 mm²). [m²]
  double min_facet_area_m2 = 250e-6;
  /// Contact band: a candidate is dropped when dist_b − dist_a exceeds this,
  /// i.e. when some cloud point lies this much farther from the facet than
  /// p_opposite, so the closing jaw would touch it first (§6.4.4.1c, Figure
  /// 6-34; the thesis gives no value). 2 mm, the off-plane allowance: points
  /// of the opposite face of a box scanned with ±0.5 mm noise stay within it. [m]
  double contact_band_m = 0.002;
  /// Grasp-angle window (6-48, 6-49): θ = acos(n_z), the angle of the facet
  /// normal from z_w, must lie in [min, π − min]. The thesis's "±20° from the z
  /// plane … the 20° no grasping zone" (Figure 6-36) is read as a 20° cone
  /// about the vertical in which no normal may lie (docs/planner.md discusses
  /// the other reading, 70°, which keeps only near-horizontal normals). [rad]
  double grasp_angle_min_rad = 20.0 * std::numbers::pi / 180.0;
  /// Modelling-error band (§6.4.4.4, Figure 6-38): a normal whose angle γ from
  /// the z_w axis (either direction) satisfies α < γ < α + β is dropped. The
  /// slanted views look 30° off vertical (§5.2.2: h_c = h cos θ_im with
  /// θ_im = π/6), so the carving's false facets contain rays 30° off vertical
  /// and their normals lie near 60° from z_w: α = 55°, β = 10° brackets them.
  /// β = 0 disables the band. [rad]
  double error_band_alpha_rad = 55.0 * std::numbers::pi / 180.0;
  double error_band_beta_rad = 10.0 * std::numbers::pi / 180.0;
  /// Room kept below the jaws' full opening: a jaw separation above
  /// gripper.max_opening_m − this is too_wide (every planner). 0, the
  /// thesis: anything up to the full opening. (The contact planner's cloud
  /// stage keeps its own ContactPlannerOptions::opening_margin_m.) [m]
  double opening_margin_m = 0.0;
  /// Minimum tip-centre height z_tc (§6.4.4.6: 5 mm). [m]
  double min_tip_height_m = 0.005;
  /// Hull-input filter (§6.4.5): the points less than this above the support
  /// (the table plane z_w = 0 without one) are removed before the hull is
  /// built (PointsAboveSupport), so that a facet reaching down to the table is
  /// cut at the height the jaws can reach instead of being discarded. -inf
  /// keeps every point. (Was hull.min_point_height_m.) [m]
  double min_point_height_m = 0.005;
  /// Table-collision check (6-50 … 6-56) on or off.
  bool check_table_collision = true;

  /// The support surface under the object. Empty (the default): the table
  /// plane z_w = 0 of the thesis, and the planner behaves exactly as the
  /// thesis's. Given: the table collision (6-50 … 6-56) and the tip height
  /// (§6.4.4.6) use the local support height, and the support-collision
  /// constraint checks the jaw plates and the housing, swept along the
  /// approach, against it (docs/planner.md).
  std::optional<SupportSurface> support;
  /// Support collision: the gripper volume must stay this far from the
  /// support (ours: 3 mm, ten times the thesis robot's repeatability,
  /// docs/sim.md). [m]
  double support_clearance_m = 0.003;
  /// Support collision: when the gripper at the tip centre tc (6-47) would
  /// come within the clearance, raise tc back along the approach by the
  /// smallest amount that clears (true), or reject the candidate (false).
  bool support_raise_tip = true;
  /// Support collision: a raised tc must leave both contact points (p_facet,
  /// p_opposite) at least this far inside the jaw plates from their tips
  /// (ours: 10 mm of the 60 mm jaw depth). [m]
  double support_min_engagement_m = 0.010;

  /// Distance of the approach point from the tip centre, d_approach (6-69: 45 mm). [m]
  double approach_distance_m = 0.045;
  /// Laser-bracket rule (§6.5.1, Figures 6-50/6-51): when the tip centre's y_w
  /// is below this, θ_z is folded into [−13π/36, 23π/36) instead of [0, π). [m]
  double laser_bracket_y_m = -0.050;
  /// Lower end of that θ_z window (§6.5.1: −13π/36). [rad]
  double laser_bracket_theta_z_min_rad = -13.0 * std::numbers::pi / 36.0;

  /// How many of the best grasps a planner returns (best first).
  int max_grasps = 10;
};

/// The antipodal baseline's own options (PlanAntipodalGrasps); it shares the
/// gripper, the pose constraints and the execution geometry of PlannerOptions.
struct AntipodalOptions {
  /// Friction coefficient μ of the jaw pads; the friction-cone half-angle is
  /// atan μ (§6.3.1, Figure 6-9). 0.5: rubber-faced jaws on card or plastic.
  double friction_coefficient = 0.5;
  /// Number of sampled first contacts (draws with replacement).
  int samples = 2000;
  /// Seed of its sampler: the same seed, the same result.
  int seed = 1;
};

/// The flat-face baseline's own options (PlanFlatFaceGrasps, after Bone et al.
/// 2008, thesis §2.2.1): which pairs of hull facets count as "nearly parallel"
/// and how large their "common projected area" must be. Neither number is in
/// the thesis; docs/planner.md says where these come from.
struct FlatFaceOptions {
  /// Largest angle between one facet's outward normal and the reverse of the
  /// other's for the pair to count as nearly parallel (ours: 10°). [rad]
  double parallel_tolerance_rad = 10.0 * std::numbers::pi / 180.0;
  /// Smallest common projected area of the pair (ours: the thesis planner's
  /// minimum facet area, 250 mm², §6.4.4.2). [m²]
  double min_common_area_m2 = 250e-6;
};

/// Weights of the contact planner's score (PlanContactGrasps); each term lies
/// in [0, 1] and grip_val is their weighted mean, so it does too.
struct ContactScoreWeights {
  /// On 1 − com_arm / d_ref: the centre of mass near the grasp (gravity's
  /// lever arm about the jaws: a hammer is held near its head's mass, not at
  /// the handle's end). The largest weight: on the YCB objects 8 held 1,161
  /// of 1,200 trials, 2 held 1,144 (the hammer 88 of 100 against 69, the
  /// others within one trial; docs/results.md).
  double com = 8.0;
  /// On 1 − (larger contact angle) / friction cone; a contact on the plate's
  /// face has angle 0, one on its edge the angle of the object's normal.
  double alignment = 1.0;
  /// On the smaller contact patch's area / the reference patch: a face contact
  /// beats a line contact (a cylinder's side), which beats a point (a sphere).
  double patch = 1.0;
  /// On the contacts' depth inside the plates / ContactPlannerOptions::engagement_m.
  double depth = 0.5;
};

/// The contact planner's own options (PlanContactGrasps, YAML group
/// "contact"): the thesis planner first, then grasps found on the cloud itself
/// with the jaws' real geometry (docs/planner.md, "The contact planner").
struct ContactPlannerOptions {
  /// Run the thesis planner first and keep its answer when it has one (true:
  /// the thesis objects are planned exactly as the thesis does).
  bool thesis_first = true;
  /// Friction coefficient μ of the jaw pads: each contact normal must lie
  /// within atan μ of the closing axis (§6.3.1). 0.5, as the antipodal baseline.
  double friction_coefficient = 0.5;
  /// Sampled first contacts whose normal passes the grasp-angle window (drawn
  /// with replacement; at most 8 × samples draws).
  int samples = 1000;
  /// Sampling stops once this many feasible grasps are found (the best of
  /// them is chosen): time goes to objects that need it. 1 … samples.
  int max_feasible = 32;
  /// Seed of its sampler: the same seed, the same result.
  int seed = 1;
  /// The cloud stage's jaws close on at most max_opening − this: an object
  /// that fills the whole opening is met by the plates' edges on the way
  /// down. (The thesis stage uses PlannerOptions::opening_margin_m.) [m]
  double opening_margin_m = 0.005;
  /// Cloud points within this of a plate's or the housing's volume count as
  /// in it (the scan's noise and the model's error). [m]
  double clearance_m = 0.002;
  /// Points within this of a plate's first contact, along the closing axis,
  /// form its contact patch; a patch point this far inside the plate's tip and
  /// side edges touches the plate's face. [m]
  double patch_band_m = 0.002;
  /// The finite plate's contact model: a patch that touches the plate's face
  /// (away from its edges) pushes along the plate's normal, whatever the
  /// object's normal there, so only patches at the plate's edges are checked
  /// against the friction cone (true); or every contact's surface normal is
  /// (false: the antipodal test, stricter on edges and vertices).
  bool plate_face_contacts = false;
  /// A contact normal within this of horizontal gives a level closing axis
  /// (approach straight down) rather than its own tilt. [rad]
  double level_snap_rad = 30.0 * std::numbers::pi / 180.0;
  /// How far past the first contact the plate tips aim, along the approach
  /// (then raised as the support requires). [m]
  double engagement_m = 0.015;
  /// The shallower contact must lie at least this far inside the plates. [m]
  double min_engagement_m = 0.003;
  /// The patch area at which the patch term reaches 1 (25 × 40 mm of face; a
  /// 25 mm ball gives a 2 mm band of 314 mm²: 0.31). [m²]
  double reference_patch_m2 = 1000e-6;
  ContactScoreWeights weights;
};

/// The YAML groups "gripper", "weights" and "planner" of PlannerOptions (see
/// grasp/core/options.hpp); the fields point into `options`. The keys that
/// moved out of "planner" (friction_coefficient, antipodal_samples,
/// antipodal_seed, now in group "antipodal") are refused with a message
/// naming their new place.
std::vector<OptionGroup> DescribePlannerOptions(PlannerOptions& options);

/// The YAML group "antipodal" of AntipodalOptions: friction_coefficient,
/// samples, seed.
OptionGroup DescribeAntipodalOptions(AntipodalOptions& options);

/// Throws InvalidArgumentError naming the first out-of-range field
/// ("antipodal.samples = 0: expected a value in [1, 10000000]").
void ValidateAntipodalOptions(const AntipodalOptions& options);

/// The YAML group "flat_face" of FlatFaceOptions: parallel_tolerance_rad,
/// min_common_area_m2.
OptionGroup DescribeFlatFaceOptions(FlatFaceOptions& options);

/// Throws InvalidArgumentError naming the first out-of-range field
/// ("flat_face.parallel_tolerance_rad = 2: expected a value in [0, 1.5708]").
void ValidateFlatFaceOptions(const FlatFaceOptions& options);

/// The YAML group "contact" of ContactPlannerOptions (the weights as weight_com,
/// weight_alignment, weight_patch, weight_depth).
OptionGroup DescribeContactPlannerOptions(ContactPlannerOptions& options);

/// Throws InvalidArgumentError naming the first out-of-range field, or
/// "contact.min_engagement_m = … must not exceed contact.engagement_m = …",
/// or all four weights zero.
void ValidateContactPlannerOptions(const ContactPlannerOptions& options);

/// Throws InvalidArgumentError naming the first out-of-range field, or a
/// combination that cannot work (gripper.min_opening_m >= max_opening_m), or a
/// support with a non-finite plane or sphere or a radius that is not positive
/// ("support.spheres[3].radius_m = …").
void ValidatePlannerOptions(const PlannerOptions& options);

/// Height of the support's upper surface above (x_w, y_w): the plane or the
/// highest sphere cap covering the point. [m]
double SupportHeightAt(const SupportSurface& support, const Eigen::Vector2d& p_W);

/// The support of a table: the plane z_w = 0 and, on the playfield, its bumps
/// (MakePlayfieldBumps) as spheres.
SupportSurface SupportSurfaceOf(const TableModel& table);

/// `options` planning for the cell's jaws: gripper = cell.gripper and, when
/// `knows_support`, support = SupportSurfaceOf(cell.table) (otherwise the
/// support is left as given). The one way a workcell (simulated or real)
/// turns its description into planner options.
PlannerOptions PlannerOptionsFor(const WorkcellModel& cell, PlannerOptions options, bool knows_support);

/// The hull-input filter of §6.4.5, applied once by whoever builds the hull
/// for planning: indices (ascending) of the points whose height above the
/// support's local upper surface — options.support, else the table plane
/// z_w = 0 — is not below options.min_point_height_m (a point exactly at the
/// threshold is kept; -inf keeps all). SelectPoints(points_W, indices) gives
/// the points to build the hull on, and the hull's indices index that
/// selection. Throws InvalidArgumentError for invalid options
/// (ValidatePlannerOptions).
std::vector<int> PointsAboveSupport(const Eigen::Matrix3Xd& points_W, const PlannerOptions& options);

/// The selected points, as PointsAboveSupport's caller keeps them.
Eigen::Matrix3Xd SelectPoints(const Eigen::Matrix3Xd& points, const std::vector<int>& indices);
/// The same selection from points the caller no longer needs: when the
/// indices ascend strictly (PointsAboveSupport's do) the columns are moved
/// down in place and the buffer shrunk and returned, with no second copy of
/// the cloud; otherwise it copies as above. Same result and same errors as
/// the copying overload; on return `points` is empty.
Eigen::Matrix3Xd SelectPoints(Eigen::Matrix3Xd&& points, const std::vector<int>& indices);

}  // namespace grasp

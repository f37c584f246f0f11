#include "grasp/planner/planner_options.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <utility>

#include "grasp/core/error.hpp"

namespace grasp {

std::vector<OptionGroup> DescribePlannerOptions(PlannerOptions& o) {
  constexpr double kPi = std::numbers::pi;
  auto& w = o.weights;
  return {
      DescribeGripperModel(o.gripper),
      OptionGroup{"weights",
                  {NumberField("area", w.area, 0.0, 1e6, "", "Weight_area of (6-43)"),
                   NumberField("com", w.com, 0.0, 1e6, "", "Weight_DCM of (6-43)"),
                   NumberField("centre", w.centre, 0.0, 1e6, "", "Weight_dist of (6-43)")}},
      OptionGroup{
          "planner",
          {FlagField("use_surface_centroid", o.use_surface_centroid,
                     "measure d_com from the thesis's surface centroid (6-13) instead of the solid's centre of mass"),
           NumberField("min_facet_area_m2", o.min_facet_area_m2, 0.0, 1.0, "m^2",
                       "minimum facet area, §6.4.4.2 (250 mm^2)"),
           NumberField("contact_band_m", o.contact_band_m, 0.0, 1.0, "m",
                       "largest dist_b - dist_a, §6.4.4.1c (ours: 2 mm)"),
           NumberField("grasp_angle_min_rad", o.grasp_angle_min_rad, 0.0, kPi / 2, "rad",
                       "no-grasp cone about z_w, (6-48)/(6-49) (20 deg)"),
           NumberField("error_band_alpha_rad", o.error_band_alpha_rad, 0.0, kPi / 2, "rad",
                       "start alpha of the modelling-error band, §6.4.4.4 (ours: 55 deg)"),
           NumberField("error_band_beta_rad", o.error_band_beta_rad, 0.0, kPi / 2, "rad",
                       "width beta of the modelling-error band, §6.4.4.4 (ours: 10 deg; 0 disables)"),
           NumberField("opening_margin_m", o.opening_margin_m, 0.0, 0.1, "m",
                       "too_wide above gripper.max_opening_m - this (0: the thesis's full opening)"),
           NumberField("min_tip_height_m", o.min_tip_height_m, 0.0, 1.0, "m",
                       "minimum tip-centre height, §6.4.4.6 (5 mm)"),
           NumberField("min_point_height_m", o.min_point_height_m, -std::numeric_limits<double>::infinity(),
                       std::numeric_limits<double>::infinity(), "m",
                       "points less than this above the support are removed before the hull, §6.4.5 (5 mm); "
                       "-.inf keeps all"),
           FlagField("check_table_collision", o.check_table_collision, "table-collision check (6-50 … 6-56)"),
           NumberField("support_clearance_m", o.support_clearance_m, 0.0, 1.0, "m",
                       "support collision: gripper clearance from the support (ours: 3 mm)"),
           FlagField("support_raise_tip", o.support_raise_tip,
                     "support collision: raise tc back along the approach until the gripper clears"),
           NumberField("support_min_engagement_m", o.support_min_engagement_m, 0.0, 1.0, "m",
                       "support collision: contacts at least this far inside the raised jaws (ours: 10 mm)"),
           NumberField("approach_distance_m", o.approach_distance_m, 0.0, 1.0, "m", "d_approach, (6-69) (45 mm)"),
           NumberField("laser_bracket_y_m", o.laser_bracket_y_m, -10.0, 10.0, "m",
                       "tip y_w below which the laser-bracket rule applies, §6.5.1 (-50 mm)"),
           NumberField("laser_bracket_theta_z_min_rad", o.laser_bracket_theta_z_min_rad, -kPi, 0.0, "rad",
                       "lower end of the laser-bracket theta_z window, §6.5.1 (-13 pi/36)"),
           IntegerField("max_grasps", o.max_grasps, 1, 1000000, "how many of the best grasps to return"),
           MovedField("friction_coefficient", "antipodal.friction_coefficient"),
           MovedField("antipodal_samples", "antipodal.samples"),
           MovedField("antipodal_seed", "antipodal.seed")}},
  };
}

OptionGroup DescribeAntipodalOptions(AntipodalOptions& o) {
  return OptionGroup{"antipodal",
                     {NumberField("friction_coefficient", o.friction_coefficient, 0.0, 10.0, "",
                                  "jaw friction coefficient mu; cone half-angle atan mu, §6.3.1 (ours: 0.5)"),
                      IntegerField("samples", o.samples, 1, 10000000, "sampled first contacts"),
                      IntegerField("seed", o.seed, 0, 2147483647, "sampler seed")}};
}

void ValidateAntipodalOptions(const AntipodalOptions& options) {
  AntipodalOptions copy = options;
  const OptionGroup group = DescribeAntipodalOptions(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
}

OptionGroup DescribeFlatFaceOptions(FlatFaceOptions& o) {
  return OptionGroup{
      "flat_face",
      {NumberField("parallel_tolerance_rad", o.parallel_tolerance_rad, 0.0, std::numbers::pi / 2.0, "rad",
                   "largest angle between one facet's normal and the other's reversed (ours: 10 deg)"),
       NumberField("min_common_area_m2", o.min_common_area_m2, 0.0, 1.0, "m^2",
                   "smallest common projected area of the two facets (ours: 250 mm^2, as §6.4.4.2)")}};
}

void ValidateFlatFaceOptions(const FlatFaceOptions& options) {
  FlatFaceOptions copy = options;
  const OptionGroup group = DescribeFlatFaceOptions(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
}

OptionGroup DescribeContactPlannerOptions(ContactPlannerOptions& o) {
  auto& w = o.weights;
  return OptionGroup{
      "contact",
      {FlagField("thesis_first", o.thesis_first, "run the thesis planner first and keep its grasp when it has one"),
       NumberField("friction_coefficient", o.friction_coefficient, 0.0, 10.0, "",
                   "jaw friction coefficient mu; contact normals within atan mu of the closing axis (ours: 0.5)"),
       IntegerField("samples", o.samples, 1, 1000000, "sampled first contacts that pass the grasp-angle window"),
       IntegerField("seed", o.seed, 0, 2147483647, "sampler seed"),
       IntegerField("max_feasible", o.max_feasible, 1, 1000000, "stop sampling after this many feasible grasps"),
       NumberField("opening_margin_m", o.opening_margin_m, 0.0, 0.1, "m",
                   "the jaws close on at most max_opening - this (ours: 5 mm)"),
       NumberField("clearance_m", o.clearance_m, 0.0, 0.05, "m",
                   "cloud points this near a plate or the housing collide with it (ours: 2 mm)"),
       NumberField("patch_band_m", o.patch_band_m, 0.0, 0.05, "m",
                   "points this near a plate's first contact form its patch (ours: 2 mm)"),
       FlagField("plate_face_contacts", o.plate_face_contacts,
                 "only contacts at a plate's edges are checked against the friction cone"),
       NumberField("level_snap_rad", o.level_snap_rad, 0.0, std::numbers::pi / 2.0, "rad",
                   "contact normals this near horizontal close level, approach straight down (ours: 30 deg)"),
       NumberField("engagement_m", o.engagement_m, 0.0, 1.0, "m",
                   "plate tips aim this far past the first contact (ours: 15 mm)"),
       NumberField("min_engagement_m", o.min_engagement_m, 0.0, 1.0, "m",
                   "the shallower contact at least this far inside the plates (ours: 3 mm)"),
       NumberField("reference_patch_m2", o.reference_patch_m2, 1e-9, 1.0, "m^2",
                   "patch area at which the patch term is 1 (ours: 1000 mm^2)"),
       NumberField("weight_com", w.com, 0.0, 1e6, "", "weight of the centre-of-mass term (ours: 8)"),
       NumberField("weight_alignment", w.alignment, 0.0, 1e6, "", "weight of the normal-alignment term (ours: 1)"),
       NumberField("weight_patch", w.patch, 0.0, 1e6, "", "weight of the contact-patch term (ours: 1)"),
       NumberField("weight_depth", w.depth, 0.0, 1e6, "", "weight of the contact-depth term (ours: 0.5)")}};
}

void ValidateContactPlannerOptions(const ContactPlannerOptions& options) {
  ContactPlannerOptions copy = options;
  const OptionGroup group = DescribeContactPlannerOptions(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
  if (options.min_engagement_m > options.engagement_m) {
    throw InvalidArgumentError(fmt::format("contact.min_engagement_m = {} must not exceed contact.engagement_m = {}",
                                           options.min_engagement_m, options.engagement_m));
  }
  const ContactScoreWeights& w = options.weights;
  if (!(w.com + w.alignment + w.patch + w.depth > 0.0)) {
    throw InvalidArgumentError("contact.weight_*: at least one of the four weights must be positive");
  }
}

std::vector<int> PointsAboveSupport(const Eigen::Matrix3Xd& points_W, const PlannerOptions& options) {
  ValidatePlannerOptions(options);
  const SupportSurface table;  // the plane z_w = 0
  const SupportSurface& support = options.support ? *options.support : table;
  std::vector<int> kept;
  kept.reserve(static_cast<std::size_t>(points_W.cols()));
  for (Eigen::Index i = 0; i < points_W.cols(); ++i) {
    const Eigen::Vector3d p = points_W.col(i);
    // Written as "not below" so that a NaN point is kept and the hull names it.
    if (!(p.z() - SupportHeightAt(support, p.head<2>()) < options.min_point_height_m)) {
      kept.push_back(static_cast<int>(i));
    }
  }
  return kept;
}

Eigen::Matrix3Xd SelectPoints(const Eigen::Matrix3Xd& points, const std::vector<int>& indices) {
  Eigen::Matrix3Xd selected(3, static_cast<Eigen::Index>(indices.size()));
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const int i = indices[k];
    if (i < 0 || i >= points.cols()) {
      throw InvalidArgumentError(
          fmt::format("SelectPoints: index {} = {}: expected one in [0, {})", k, i, points.cols()));
    }
    selected.col(static_cast<Eigen::Index>(k)) = points.col(i);
  }
  return selected;
}

Eigen::Matrix3Xd SelectPoints(Eigen::Matrix3Xd&& points, const std::vector<int>& indices) {
  const bool ascending =
      std::adjacent_find(indices.begin(), indices.end(), [](int a, int b) { return a >= b; }) == indices.end();
  const bool in_range = indices.empty() || (indices.front() >= 0 && indices.back() < points.cols());
  if (!ascending || !in_range) {
    Eigen::Matrix3Xd selected = SelectPoints(std::as_const(points), indices);  // throws for an index out of range
    points.resize(3, 0);
    return selected;
  }
  // indices[k] >= k, and every column read is at or after the one written,
  // so no column is overwritten before it is read.
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(indices[k]);
    const auto to = static_cast<Eigen::Index>(k);
    if (i != to) points.col(to) = points.col(i);
  }
  // Shrinks the buffer (realloc: in place, or a remap of its pages), no copy.
  points.conservativeResize(3, static_cast<Eigen::Index>(indices.size()));
  Eigen::Matrix3Xd selected = std::move(points);
  return selected;
}

void ValidatePlannerOptions(const PlannerOptions& options) {
  PlannerOptions copy = options;
  ValidateOptions(DescribePlannerOptions(copy));
  ValidateGripperModel(options.gripper);
  if (!(options.gripper.max_opening_m - options.opening_margin_m > options.gripper.min_opening_m)) {
    throw InvalidArgumentError(fmt::format(
        "planner.opening_margin_m = {}: gripper.max_opening_m - it must stay above gripper.min_opening_m = {}",
        options.opening_margin_m, options.gripper.min_opening_m));
  }
  if (options.support) {
    const SupportSurface& support = *options.support;
    if (!std::isfinite(support.plane_z_m)) {
      throw InvalidArgumentError(fmt::format("support.plane_z_m = {}: must be finite", support.plane_z_m));
    }
    for (std::size_t i = 0; i < support.spheres.size(); ++i) {
      const SupportSphere& s = support.spheres[i];
      if (!s.centre_W.allFinite()) {
        throw InvalidArgumentError(fmt::format("support.spheres[{}].centre_W = ({}, {}, {}): must be finite", i,
                                               s.centre_W.x(), s.centre_W.y(), s.centre_W.z()));
      }
      if (!(std::isfinite(s.radius_m) && s.radius_m > 0.0)) {
        throw InvalidArgumentError(
            fmt::format("support.spheres[{}].radius_m = {}: must be positive and finite", i, s.radius_m));
      }
    }
  }
}

SupportSurface SupportSurfaceOf(const TableModel& table) {
  SupportSurface support;
  support.plane_z_m = 0.0;
  if (table.surface != TableSurface::kPlayfield) return support;
  for (const PlayfieldBump& bump : MakePlayfieldBumps(table.playfield)) {
    support.spheres.push_back({bump.centre_W, bump.radius_m});
  }
  return support;
}

PlannerOptions PlannerOptionsFor(const WorkcellModel& cell, PlannerOptions options, bool knows_support) {
  options.gripper = cell.gripper;
  if (knows_support) options.support = SupportSurfaceOf(cell.table);
  return options;
}

}  // namespace grasp

#pragma once
// The pose constraints of §6.4.4 and the support collision, shared by the
// thesis planner and the antipodal baseline (private to grasp::planner).
#include <optional>

#include <Eigen/Core>

#include "grasp/planner/grasp_planner.hpp"

namespace grasp::internal {

/// The grasp-angle window (6-48, 6-49) and the modelling-error band (§6.4.4.4)
/// for a closing axis with unit direction `n` (either sign).
std::optional<Constraint> NormalRejection(const Eigen::Vector3d& n, const PlannerOptions& options);

/// The table-collision check (6-50 … 6-56) at the tip centre, and the minimum
/// tip height (§6.4.4.6) of `tip_point` (the thesis planner passes the CGF's
/// lowest vertex, (6-44); the antipodal planner the tip centre). Without
/// options.support both heights are measured from z_w = 0, exactly as the
/// thesis; with one, from the support's local height (SupportHeightAt) under
/// the lower jaw's outer edge and under tip_point.
std::optional<Constraint> TipRejection(const Eigen::Vector3d& closing_axis, const Eigen::Vector3d& tip_centre,
                                       const Eigen::Vector3d& tip_point, const PlannerOptions& options);

/// R_WG of a grasp with closing axis `n` (not vertical): x_G = n, z_G = the
/// approach a (6-63), y_G = z_G × x_G. (ComputeGraspPose may flip x_G and y_G
/// by the θz fold; the gripper volume is symmetric under that flip.)
Eigen::Matrix3d GripperRotation(const Eigen::Vector3d& n);

/// The support collision (docs/planner.md): the smallest raise Δ >= 0 of the
/// tip centre back along the approach (tc' = tc − Δ z_G) at which both jaw
/// plates (jaw_width × jaw_thickness × jaw_depth each, swept from the open
/// position in to the contacts at ±width/2 and along the approach from the
/// approach point) and the housing above them keep options.support_clearance_m
/// from options.support (its plane and spheres). Δ is bounded by the
/// engagement of the contact points p_a, p_b (each at least
/// support_min_engagement_m inside the plates) and is 0 when
/// support_raise_tip is false. std::nullopt: no admissible Δ clears.
/// Requires options.support.
std::optional<double> SupportRaise(const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& tip_centre, double width,
                                   const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b,
                                   const PlannerOptions& options);

}  // namespace grasp::internal

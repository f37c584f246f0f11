#pragma once
// The pose constraints of §6.4.4, shared by the thesis planner and the
// antipodal baseline (private to grasp::planner).
#include <optional>

#include <Eigen/Core>

#include "grasp/planner/grasp_planner.hpp"

namespace grasp::internal {

/// The grasp-angle window (6-48, 6-49) and the modelling-error band (§6.4.4.4)
/// for a closing axis with unit direction `n` (either sign).
std::optional<Constraint> NormalRejection(const Eigen::Vector3d& n, const PlannerOptions& options);

/// The table-collision check (6-50 … 6-56) at the tip centre, and the minimum
/// tip height (§6.4.4.6) applied to `tip_height` (the thesis planner passes the
/// CGF's lowest z, (6-44); the antipodal planner the tip centre's z).
std::optional<Constraint> TipRejection(const Eigen::Vector3d& closing_axis, const Eigen::Vector3d& tip_centre,
                                       double tip_height, const PlannerOptions& options);

}  // namespace grasp::internal

#pragma once
// What a trial planned on, for a user who wants to see why a grasp was chosen
// (`grasp report --view`, docs/experiments.md): the cloud of its last attempt
// after the §6.4.5 height cut and that cloud's merged hull, whose facet and
// point indices the record's grasp (candidate.facet, opposite_point) refer to.
//
//   grasp::TrialGeometry geometry;
//   grasp::TrialRecord record = grasp::RunTrial(world, object, seed, options, geometry);
//   // record is the one RunTrial(world, object, seed, options) gives (timings aside)
#include <cstdint>

#include "grasp/workcell/trial.hpp"

namespace grasp {

struct TrialGeometry {
  /// The cloud the last attempt's hull was built on (world frame). [m]
  PointCloud cloud_W;
  /// Its merged hull; no facets when the cloud had none (degenerate_model) or no model was made.
  ConvexHull hull;
};

/// RunTrial, also filling `geometry` with what its last attempt planned on. The record is the same as
/// without it: filling the geometry draws nothing from the trial's Rng.
TrialRecord RunTrial(PhysicsWorld& world, const SimObject& object, std::uint64_t seed, const TrialOptions& options,
                     TrialGeometry& geometry);

}  // namespace grasp

#pragma once
// The "oracle" object model: the true surface of the settled object.
//
// The thesis builds its object model from images and laser stripes (ch. 5)
// and plans on that point cloud (§6.2: 2704 points, Figure 6-4). To measure
// how well the planner and the execution do with a perfect model — the
// ceiling any modelling pipeline can reach — the oracle samples the object's
// own surface mesh, placed where the physics left it, at the thesis's areal
// density (ThesisCloudDensityPerM2, about 2.3e5 points per m², ~2.1 mm
// spacing), in the world frame w (z up, table at z = 0), without noise.
//
// Only points above the table are kept (z > min_height_m, default 0): the
// part of a resting object that touches the table is no more visible to a
// camera than the table itself. Points inside a playfield bump (§3.1) are
// kept: PhysicsWorld does not expose the bump geometry as data, and an object
// rests on the bumps' surface with sub-millimetre contact penetration, so at
// most a few points within that depth lie inside a bump. The hull (§6.2)
// removes points below the 5 mm minimum tip height anyway.
//
//   grasp::Rng rng(7);
//   grasp::PointCloud cloud_W = grasp::OracleCloud(object, drop.X_WO, {}, rng);
#include <cstddef>

#include <Eigen/Geometry>

#include "grasp/core/point_cloud.hpp"
#include "grasp/core/random.hpp"
#include "grasp/sim/sim_object.hpp"

namespace grasp {

struct OracleCloudOptions {
  /// Points drawn over the whole surface; 0 = by density_per_m2.
  std::size_t num_points = 0;
  /// Areal density when num_points is 0 (thesis §6.2.1 via
  /// ThesisCloudDensityPerM2; negative = that default). [1/m²]
  double density_per_m2 = -1.0;
  /// Points at or below this height are dropped (the table top is z = 0). [m]
  double min_height_m = 0.0;
};

/// Samples object.visual_mesh_O uniformly (SampleSurface, no noise) with
/// `num_points` points (or round(area × density)), maps them and their normals
/// by X_WO into w and keeps those with z > min_height_m, in drawing order.
/// The count returned is therefore at most the count drawn. Throws
/// InvalidArgumentError for a negative/non-finite density or an empty mesh.
PointCloud OracleCloud(const SimObject& object, const Eigen::Isometry3d& X_WO, const OracleCloudOptions& options,
                       Rng& rng);

}  // namespace grasp

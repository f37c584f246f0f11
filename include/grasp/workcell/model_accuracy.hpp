#pragma once
// How far a vision model is from the object it models (issue 10's
// `model_accuracy`), measured after the fact against the simulator's true
// surface and never fed to the planner (thesis §9.4: the modelling error is
// the main cause of failed grasps).
//
//  - volume_ratio: volume of the model's convex hull / volume of the true
//    object's convex hull (the planner sees hulls; > 1: the model is fat),
//    over the whole model (the part under the object that the cameras cannot
//    see counts as the model's error);
//  - model_to_surface: for every model point, its distance to the true
//    surface (sampled every ≈ 0.5 mm);
//  - surface_to_model: for every true surface sample, its distance to the
//    model's surface (BeamModel::SurfacePoints, or the model cloud itself).
// The distances count only the points `keep` keeps (the trial's: the §6.4.5
// cut the planner applies, min_point_height_m above the local support, to
// the model and the true surface alike — what lies lower is never planned
// on, and the cameras never see under the object), each as mean, 95th
// percentile and maximum. Deterministic: the surface samples come from the
// given seed.
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Geometry>

#include "grasp/core/mesh.hpp"
#include "grasp/core/point_cloud.hpp"

namespace grasp {

struct DistanceStats {
  double mean_m = 0.0;
  double p95_m = 0.0;
  double max_m = 0.0;
  std::size_t count = 0;
};

struct ModelAccuracy {
  double volume_ratio = 0.0;
  DistanceStats model_to_surface;
  DistanceStats surface_to_model;
};

struct ModelAccuracyOptions {
  /// The points counted, either way (indices of the columns kept); empty: all.
  std::function<std::vector<int>(const Eigen::Matrix3Xd&)> keep;
  /// Areal density of the true-surface samples (4·10⁶ /m²: one per 0.25 mm²). [1/m²]
  double surface_density_per_m2 = 4.0e6;
  /// Seed of the true-surface samples.
  std::uint64_t seed = 1;
};

/// `model_W`: the cloud the planner got; `model_surface_W`: the model's surface
/// (may be `model_W` itself); `mesh_O` at X_WO: the true object. Throws
/// InvalidArgumentError for an empty model or mesh.
ModelAccuracy MeasureModelAccuracy(const PointCloud& model_W, const PointCloud& model_surface_W,
                                   const TriangleMesh& mesh_O, const Eigen::Isometry3d& X_WO,
                                   const ModelAccuracyOptions& options = {});

/// The distances from every column of `from` to the nearest column of `to`
/// (exact: a k-d tree of `to`), as statistics. Throws InvalidArgumentError if `to` is empty.
DistanceStats NearestDistances(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to);

}  // namespace grasp

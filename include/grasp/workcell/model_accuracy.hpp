#pragma once
// How far a vision model is from the object it models (issue 10's
// `model_accuracy`), measured after the fact against the simulator's true
// surface and never fed to the planner (thesis §9.4: the modelling error is
// the main cause of failed grasps).
//
//  - volume_ratio: volume of the model's convex hull / volume of the true
//    object's convex hull (the planner sees hulls; > 1: the model is fat);
//  - model_to_surface: for every model point, its distance to the true
//    surface (sampled every ≈ 0.5 mm);
//  - surface_to_model: for every true surface sample, its distance to the
//    model's surface (BeamModel::SurfacePoints, or the model cloud itself).
// Both directions only count points above `min_height_m` (the §6.4.5 cut the
// planner applies: what lies lower is never planned on), each as mean, 95th
// percentile and maximum. Deterministic: the surface samples come from the
// given seed.
#include <cstdint>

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
  /// Points lower than this (z_w) are not counted, either way. [m]
  double min_height_m = 0.0;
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
/// (a uniform grid of `to`), as statistics. Throws InvalidArgumentError if `to` is empty.
DistanceStats NearestDistances(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to);

}  // namespace grasp

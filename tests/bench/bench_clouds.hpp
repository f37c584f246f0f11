// The benchmarks' thesis-object clouds: the object tilted as on the playfield
// (roll 25°, pitch 10°, yaw 30°), its surface sampled with ±0.5 mm uniform
// noise, seed 42 (bench_planner, bench_cold, bench_io).
#pragma once

#include <cstddef>
#include <numbers>

#include "grasp/core/point_cloud.hpp"
#include "grasp/core/random.hpp"
#include "grasp/core/resting_pose.hpp"
#include "grasp/core/surface_sampling.hpp"
#include "grasp/core/thesis_objects.hpp"

namespace grasp::bench {

inline PointCloud TiltedThesisCloud(ThesisObject object, std::size_t n) {
  const ObjectModel model = MakeThesisObject(object);
  constexpr double kDeg = std::numbers::pi / 180.0;
  const Eigen::Isometry3d X_WO = TiltedPose(model.mesh, 25 * kDeg, 10 * kDeg, 30 * kDeg);
  Rng rng(42);
  SurfaceSamplingOptions options;
  options.num_points = n;
  options.noise = SurfaceNoise::kUniform;
  return SampleSurface(TransformMesh(X_WO, model.mesh), options, rng);
}

}  // namespace grasp::bench

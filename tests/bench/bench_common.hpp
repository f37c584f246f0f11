// What bench_planner, bench_cold and bench_io share: the thesis-object clouds
// and the process's peak resident memory.
#pragma once

#include <cstddef>
#include <fstream>
#include <numbers>
#include <string>

#include "grasp/core/point_cloud.hpp"
#include "grasp/core/random.hpp"
#include "grasp/core/resting_pose.hpp"
#include "grasp/core/surface_sampling.hpp"
#include "grasp/core/thesis_objects.hpp"

namespace grasp::bench {

// The object tilted as on the playfield (roll 25°, pitch 10°, yaw 30°), its
// surface sampled with ±0.5 mm uniform noise, seed 42.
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

// Peak resident memory of this process so far (VmHWM), MiB; run one size per
// process to read it per size.
inline double PeakRssMiB() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

}  // namespace grasp::bench

#include "grasp/workcell/oracle_cloud.hpp"

#include <cmath>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/core/mesh.hpp"
#include "grasp/core/surface_sampling.hpp"
#include "grasp/core/thesis_objects.hpp"

namespace grasp {

PointCloud OracleCloud(const SimObject& object, const Eigen::Isometry3d& X_WO, const OracleCloudOptions& options,
                       Rng& rng) {
  if (object.visual_mesh_O.empty()) {
    throw InvalidArgumentError(fmt::format("oracle cloud: object '{}' has an empty visual mesh", object.name));
  }
  double density = options.density_per_m2;
  if (std::isnan(density) || std::isinf(density)) {
    throw InvalidArgumentError(fmt::format("cloud.density_per_m2 = {}; must be finite", density));
  }
  if (density < 0.0) density = ThesisCloudDensityPerM2();
  if (!std::isfinite(options.min_height_m)) {
    throw InvalidArgumentError(fmt::format("cloud.min_height_m = {}; must be finite", options.min_height_m));
  }
  const std::size_t count =
      options.num_points > 0 ? options.num_points : PointCountForDensity(SurfaceArea(object.visual_mesh_O), density);
  const PointCloud cloud_O = SampleSurface(object.visual_mesh_O, {.num_points = count}, rng);

  const Eigen::Matrix3Xd points_W = X_WO * cloud_O.points;
  const Eigen::Matrix3Xd normals_W = X_WO.linear() * cloud_O.normals;
  std::vector<Eigen::Index> kept;
  kept.reserve(static_cast<std::size_t>(points_W.cols()));
  for (Eigen::Index i = 0; i < points_W.cols(); ++i) {
    if (points_W(2, i) > options.min_height_m) kept.push_back(i);
  }
  PointCloud cloud_W;
  cloud_W.points.resize(3, static_cast<Eigen::Index>(kept.size()));
  cloud_W.normals.resize(3, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) {
    cloud_W.points.col(static_cast<Eigen::Index>(k)) = points_W.col(kept[k]);
    cloud_W.normals.col(static_cast<Eigen::Index>(k)) = normals_W.col(kept[k]);
  }
  return cloud_W;
}

}  // namespace grasp

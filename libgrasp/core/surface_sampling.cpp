#include "grasp/core/surface_sampling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "grasp/core/error.hpp"

namespace grasp {

PointCloud SampleSurface(const TriangleMesh& mesh, const SurfaceSamplingOptions& options, Rng& rng) {
  CheckMesh(mesh, "SampleSurface: mesh");
  const auto check_size = [](double value, const char* name) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      throw InvalidArgumentError(fmt::format("SampleSurface: {} = {}; expected a finite value >= 0 m", name, value));
    }
  };
  check_size(options.uniform_half_width_m, "uniform_half_width_m");
  check_size(options.gaussian_stddev_m, "gaussian_stddev_m");

  PointCloud cloud;
  const auto n = static_cast<Eigen::Index>(options.num_points);
  cloud.points.resize(3, n);
  cloud.normals.resize(3, n);
  if (n == 0) return cloud;

  // Cumulative areas; a triangle is picked where a uniform draw over the total falls.
  std::vector<double> cumulative(mesh.triangles.size());
  double total = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    total += TriangleArea(mesh, t);
    cumulative[t] = total;
  }
  if (!(total > 0.0)) {
    throw DegenerateInputError(fmt::format("SampleSurface: mesh of {} triangles has zero area; cannot draw {} points",
                                           mesh.triangles.size(), options.num_points));
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const double u = rng.Uniform01() * total;
    // First triangle whose cumulative area exceeds u; zero-area triangles can never be chosen.
    auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    if (it == cumulative.end()) --it;  // u == total only by rounding
    const auto t = static_cast<std::size_t>(it - cumulative.begin());
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices.col(tri[0]);
    const Eigen::Vector3d b = mesh.vertices.col(tri[1]);
    const Eigen::Vector3d c = mesh.vertices.col(tri[2]);
    // Uniform on the triangle: barycentric (1 - s, s (1 - r2), s r2) with s = sqrt(r1).
    const double s = std::sqrt(rng.Uniform01());
    const double r2 = rng.Uniform01();
    cloud.points.col(i) = (1.0 - s) * a + (s * (1.0 - r2)) * b + (s * r2) * c;
    cloud.normals.col(i) = TriangleNormal(mesh, t);
  }
  if (options.noise == SurfaceNoise::kNone) return cloud;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      cloud.points(k, i) += options.noise == SurfaceNoise::kUniform
                                ? rng.Uniform(-options.uniform_half_width_m, options.uniform_half_width_m)
                                : rng.Normal(0.0, options.gaussian_stddev_m);
    }
  }
  return cloud;
}

std::size_t PointCountForDensity(double area_m2, double points_per_m2) {
  if (!(area_m2 >= 0.0) || !std::isfinite(area_m2) || !(points_per_m2 >= 0.0) || !std::isfinite(points_per_m2)) {
    throw InvalidArgumentError(
        fmt::format("PointCountForDensity: area {} m², density {} /m²; expected finite values "
                    ">= 0",
                    area_m2, points_per_m2));
  }
  return static_cast<std::size_t>(std::llround(area_m2 * points_per_m2));
}

}  // namespace grasp

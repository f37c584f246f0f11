#pragma once
// Uniform random points on a mesh surface, with optional sensor-like noise.
//
// The thesis plans grasps on point-cloud models of the object (ch. 5; the
// cloud of Figure 6-4 has 2704 points). SampleSurface makes such clouds from a
// known mesh, for tests, benchmarks and the bundled clouds in data/clouds/:
// a triangle is chosen with probability proportional to its area, then a
// point uniform on it (the square-root barycentric map), so the points are
// uniform over the whole surface. Each point's normal is its triangle's unit
// normal.
//
// Noise, per coordinate and independent, is added after all points are drawn:
// with the same seed a noisy cloud is exactly the noise-free cloud plus the
// offsets, so the two can be compared point by point. kUniform offsets lie in
// [-half_width, +half_width) (the "±0.5 mm" of the bundled clouds); kGaussian
// offsets have the given standard deviation.
//
// Draws: 3 uniform draws per point for the position; then, for noise, one
// Rng::Uniform (one draw) or one Rng::Normal (two draws) per coordinate.
//
//   grasp::Rng rng(7);
//   grasp::PointCloud cloud = grasp::SampleSurface(mesh, {.num_points = 2704}, rng);
#include <cstddef>

#include "grasp/core/mesh.hpp"
#include "grasp/core/point_cloud.hpp"
#include "grasp/core/random.hpp"

namespace grasp {

enum class SurfaceNoise {
  kNone,
  kUniform,   ///< each coordinate + U(-uniform_half_width_m, +uniform_half_width_m)
  kGaussian,  ///< each coordinate + N(0, gaussian_stddev_m²)
};

struct SurfaceSamplingOptions {
  /// Number of points to draw.
  std::size_t num_points = 0;
  /// Noise added to each coordinate after sampling.
  SurfaceNoise noise = SurfaceNoise::kNone;
  /// Half width of the uniform noise (bundled clouds: ±0.5 mm). [m]
  double uniform_half_width_m = 0.0005;
  /// Standard deviation of the Gaussian noise. [m]
  double gaussian_stddev_m = 0.0005;
};

/// Points uniform on the surface of `mesh` (in the mesh's frame), with the
/// triangle normals as point normals. Throws InvalidArgumentError for an
/// out-of-range triangle index or a negative/NaN noise size,
/// DegenerateInputError for non-finite vertices or (when points are
/// requested) a mesh of zero area.
PointCloud SampleSurface(const TriangleMesh& mesh, const SurfaceSamplingOptions& options, Rng& rng);

/// round(area * density): the point count that gives a surface of
/// `area_m2` the areal density `points_per_m2`. Throws InvalidArgumentError
/// for negative or non-finite inputs.
std::size_t PointCountForDensity(double area_m2, double points_per_m2);

}  // namespace grasp

// ComputeConvexHull (both backends) on noisy surface scans of the thesis's
// block (85 x 57 x 40 mm) and of a hexagonal prism (50 mm across the flats,
// 20 mm high), from 1k to 1M points, with the thesis options (2 mm
// allowance, 5 mm height filter). docs/performance.md records the
// numbers. The clouds are generated here (benchmarks link only the library).
// BM_HullTriangles times the triangulated hull alone, before culling and
// merging: our quickhull against CGAL's convex_hull_3 on the same cloud.
#include <cmath>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "grasp/core/random.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "hull/hull_internal.hpp"

namespace {

/// Uniform samples on the surface of a right prism over a convex polygon
/// (counter-clockwise, x-y plane) from z = 0 to `height`, plus uniform noise
/// of ±0.5 mm on every coordinate (a laser scan's order of magnitude).
Eigen::Matrix3Xd NoisyPrismSurface(const std::vector<Eigen::Vector2d>& polygon, double height, int count,
                                   std::uint64_t seed) {
  grasp::Rng rng(seed);
  const std::size_t n = polygon.size();
  double cap = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % n];
    cap += 0.5 * (a.x() * b.y() - b.x() * a.y());
  }
  std::vector<double> cumulative = {cap, 2 * cap};
  for (std::size_t i = 0; i < n; ++i) {
    cumulative.push_back(cumulative.back() + (polygon[(i + 1) % n] - polygon[i]).norm() * height);
  }
  constexpr double kNoise = 0.0005;  // [m]
  Eigen::Matrix3Xd points(3, count);
  for (int s = 0; s < count; ++s) {
    const double pick = rng.Uniform(0.0, cumulative.back());
    std::size_t face = 0;
    while (face + 1 < cumulative.size() && pick >= cumulative[face]) ++face;
    Eigen::Vector3d p;
    if (face < 2) {
      // A convex polygon: a fan triangle chosen by area, then a uniform point in it.
      const double target = rng.Uniform(0.0, cap);
      double sum = 0.0;
      std::size_t k = 1;
      for (; k + 1 < n; ++k) {
        const Eigen::Vector2d u = polygon[k] - polygon[0];
        const Eigen::Vector2d v = polygon[k + 1] - polygon[0];
        sum += 0.5 * (u.x() * v.y() - u.y() * v.x());
        if (sum >= target) break;
      }
      k = std::min(k, n - 2);
      double r1 = rng.Uniform01();
      double r2 = rng.Uniform01();
      if (r1 + r2 > 1.0) {
        r1 = 1.0 - r1;
        r2 = 1.0 - r2;
      }
      const Eigen::Vector2d q = polygon[0] + r1 * (polygon[k] - polygon[0]) + r2 * (polygon[k + 1] - polygon[0]);
      p = Eigen::Vector3d(q.x(), q.y(), face == 0 ? 0.0 : height);
    } else {
      const std::size_t i = face - 2;
      const Eigen::Vector2d q = polygon[i] + rng.Uniform01() * (polygon[(i + 1) % n] - polygon[i]);
      p = Eigen::Vector3d(q.x(), q.y(), rng.Uniform(0.0, height));
    }
    for (int k = 0; k < 3; ++k) p[k] += rng.Uniform(-kNoise, kNoise);
    points.col(s) = p;
  }
  return points;
}

enum Shape { kBlock = 0, kHexPrism = 1 };

const Eigen::Matrix3Xd& Cloud(Shape shape, int count) {
  static std::map<std::pair<int, int>, Eigen::Matrix3Xd> cache;
  auto& cloud = cache[{shape, count}];
  if (cloud.cols() == 0) {
    if (shape == kBlock) {
      cloud = NoisyPrismSurface({{-0.0425, -0.0285}, {0.0425, -0.0285}, {0.0425, 0.0285}, {-0.0425, 0.0285}}, 0.040,
                                count, 1);
    } else {
      std::vector<Eigen::Vector2d> hexagon;
      for (int i = 0; i < 6; ++i) {
        const double angle = std::numbers::pi / 3.0 * i;
        hexagon.emplace_back(0.029 * std::cos(angle), 0.029 * std::sin(angle));
      }
      cloud = NoisyPrismSurface(hexagon, 0.020, count, 2);
    }
  }
  return cloud;
}

void BM_ComputeConvexHull(benchmark::State& state, grasp::HullBackend backend, Shape shape) {
  const int count = static_cast<int>(state.range(0));
  const Eigen::Matrix3Xd& points = Cloud(shape, count);
  grasp::HullOptions options;  // thesis defaults: 2 mm allowance, 5 mm height filter
  options.backend = backend;
  std::size_t facets = 0;
  std::size_t large = 0;
  std::size_t vertices = 0;
  for (auto _ : state) {
    const grasp::ConvexHull hull = grasp::ComputeConvexHull(points, options);
    benchmark::DoNotOptimize(hull.volume);
    facets = hull.facets.size();
    vertices = hull.vertex_indices.size();
    large = 0;
    for (const auto& facet : hull.facets) large += facet.area > 250e-6 ? 1 : 0;
  }
  state.SetComplexityN(count);
  state.counters["facets"] = static_cast<double>(facets);
  state.counters["large_facets"] = static_cast<double>(large);
  state.counters["hull_vertices"] = static_cast<double>(vertices);
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (const int n : {1000, 2700, 10000, 100000, 1000000}) b->Arg(n);
  b->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);
}

enum Triangulator { kQuickHull = 0, kCgalQuickhull = 1 };

void BM_HullTriangles(benchmark::State& state, Triangulator triangulator, Shape shape) {
  const int count = static_cast<int>(state.range(0));
  const Eigen::Matrix3Xd& points = Cloud(shape, count);
  std::size_t triangles = 0;
  for (auto _ : state) {
    const grasp::internal::HullTriangles hull = triangulator == kQuickHull ? grasp::internal::QuickHull(points)
                                                                           : grasp::internal::CgalConvexHull(points);
    triangles = hull.triangles.size();
    benchmark::DoNotOptimize(hull.triangles.data());
  }
  state.SetComplexityN(count);
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["us_per_point"] =
      benchmark::Counter(static_cast<double>(count), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

BENCHMARK_CAPTURE(BM_HullTriangles, ours_block, kQuickHull, kBlock)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_HullTriangles, cgal_block, kCgalQuickhull, kBlock)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_HullTriangles, ours_hex_prism, kQuickHull, kHexPrism)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_HullTriangles, cgal_hex_prism, kCgalQuickhull, kHexPrism)->Apply(Sizes);

BENCHMARK_CAPTURE(BM_ComputeConvexHull, cgal_block, grasp::HullBackend::kCgal, kBlock)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_ComputeConvexHull, qhull_block, grasp::HullBackend::kQhull, kBlock)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_ComputeConvexHull, cgal_hex_prism, grasp::HullBackend::kCgal, kHexPrism)->Apply(Sizes);
BENCHMARK_CAPTURE(BM_ComputeConvexHull, qhull_hex_prism, grasp::HullBackend::kQhull, kHexPrism)->Apply(Sizes);

}  // namespace

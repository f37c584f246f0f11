#include "grasp/workcell/model_accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "grasp/core/surface_sampling.hpp"
#include "grasp/hull/convex_hull.hpp"

namespace grasp {
namespace {

/// A uniform grid of points for nearest-neighbour queries.
class PointGridIndex {
 public:
  /// Rings searched before a query falls back to every point (a point 6 cm away at 4 mm cells).
  static constexpr int kMaxRings = 15;

  PointGridIndex(const Eigen::Matrix3Xd& points, double cell_m) : points_(points), cell_(cell_m) {
    for (Eigen::Index i = 0; i < points.cols(); ++i) cells_[Key(Cell(points.col(i)))].push_back(i);
  }

  [[nodiscard]] double Nearest(const Eigen::Vector3d& p) const {
    const Eigen::Vector3i c = Cell(p);
    double best = std::numeric_limits<double>::infinity();
    for (int ring = 0; ring <= kMaxRings; ++ring) {
      // Every point within ring·cell of p lies in the rings searched so far.
      for (int dx = -ring; dx <= ring; ++dx) {
        for (int dy = -ring; dy <= ring; ++dy) {
          for (int dz = -ring; dz <= ring; ++dz) {
            if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != ring) continue;
            const auto it = cells_.find(Key(c + Eigen::Vector3i(dx, dy, dz)));
            if (it == cells_.end()) continue;
            for (const Eigen::Index i : it->second) best = std::min(best, (points_.col(i) - p).squaredNorm());
          }
        }
      }
      if (std::isfinite(best) && std::sqrt(best) <= ring * cell_) return std::sqrt(best);
    }
    // Far from every point: all of them, once.
    return std::sqrt((points_.colwise() - p).colwise().squaredNorm().minCoeff());
  }

 private:
  [[nodiscard]] Eigen::Vector3i Cell(const Eigen::Vector3d& p) const {
    return (p / cell_).array().floor().cast<int>();
  }
  static std::int64_t Key(const Eigen::Vector3i& c) {
    return (static_cast<std::int64_t>(c.x()) * 73856093) ^ (static_cast<std::int64_t>(c.y()) * 19349663) ^
           (static_cast<std::int64_t>(c.z()) * 83492791);
  }

  const Eigen::Matrix3Xd& points_;
  double cell_;
  // Hash collisions only merge buckets: every candidate's distance is computed exactly.
  std::unordered_map<std::int64_t, std::vector<Eigen::Index>> cells_;
};

DistanceStats Stats(std::vector<double> d) {
  DistanceStats s;
  s.count = d.size();
  if (d.empty()) return s;
  std::sort(d.begin(), d.end());
  double sum = 0.0;
  for (const double x : d) sum += x;
  s.mean_m = sum / static_cast<double>(d.size());
  s.p95_m = d[static_cast<std::size_t>(std::floor(0.95 * static_cast<double>(d.size() - 1)))];
  s.max_m = d.back();
  return s;
}

Eigen::Matrix3Xd Kept(const Eigen::Matrix3Xd& points, const ModelAccuracyOptions& options) {
  if (!options.keep) return points;
  const std::vector<int> kept = options.keep(points);
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t k = 0; k < kept.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = points.col(kept[k]);
  return out;
}

}  // namespace

DistanceStats NearestDistances(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to) {
  if (to.cols() == 0) throw InvalidArgumentError("NearestDistances: no points to measure to");
  // 4 mm cells: some tens of surface samples each at the densities used here, and a query 3 cm from
  // the surface (a silhouette model's hat) searches 8 rings (17³ cells), not hundreds.
  constexpr double cell = 0.004;
  const PointGridIndex index(to, cell);
  std::vector<double> d(static_cast<std::size_t>(from.cols()));
  for (Eigen::Index i = 0; i < from.cols(); ++i) d[static_cast<std::size_t>(i)] = index.Nearest(from.col(i));
  return Stats(std::move(d));
}

ModelAccuracy MeasureModelAccuracy(const PointCloud& model_W, const PointCloud& model_surface_W,
                                   const TriangleMesh& mesh_O, const Eigen::Isometry3d& X_WO,
                                   const ModelAccuracyOptions& options) {
  if (model_W.empty() || model_surface_W.empty()) throw InvalidArgumentError("model accuracy: the model has no points");
  if (mesh_O.triangles.empty()) throw InvalidArgumentError("model accuracy: the true mesh has no triangles");
  const TriangleMesh mesh_W = TransformMesh(X_WO, mesh_O);
  Rng rng(options.seed);
  SurfaceSamplingOptions sampling;
  sampling.num_points = std::max<std::size_t>(1000, PointCountForDensity(SurfaceArea(mesh_W), options.surface_density_per_m2));
  const PointCloud truth_W = SampleSurface(mesh_W, sampling, rng);

  ModelAccuracy accuracy;
  const ConvexHull model_hull = ComputeConvexHull(model_W.points);
  const ConvexHull true_hull = ComputeConvexHull(mesh_W.vertices);
  accuracy.volume_ratio = true_hull.volume > 0.0 ? model_hull.volume / true_hull.volume : 0.0;
  const Eigen::Matrix3Xd model_above = Kept(model_W.points, options);
  const Eigen::Matrix3Xd truth_above = Kept(truth_W.points, options);
  if (model_above.cols() > 0 && truth_W.points.cols() > 0) accuracy.model_to_surface = NearestDistances(model_above, truth_W.points);
  const Eigen::Matrix3Xd surface_above = Kept(model_surface_W.points, options);
  if (truth_above.cols() > 0 && surface_above.cols() > 0) {
    accuracy.surface_to_model = NearestDistances(truth_above, surface_above);
  }
  return accuracy;
}

}  // namespace grasp

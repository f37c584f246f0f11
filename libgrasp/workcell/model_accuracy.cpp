#include "grasp/workcell/model_accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "grasp/core/surface_sampling.hpp"
#include "grasp/hull/convex_hull.hpp"

namespace grasp {
namespace {

/// A k-d tree over points for exact nearest-neighbour queries: median splits along the widest axis down to
/// buckets of kLeaf points; a query descends the near side first and visits a far side only while the
/// splitting plane is closer than the best distance found. Far queries (a silhouette model's points
/// inside a bowl, centimetres from any surface sample) cost about as much as near ones. (A uniform
/// grid before it searched (2r + 1)³ cells per ring and every point beyond 6 cm: 45 s of a 55 s bowl trial.)
class KdTree {
 public:
  explicit KdTree(const Eigen::Matrix3Xd& points) : points_(points), order_(static_cast<std::size_t>(points.cols())) {
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<Eigen::Index>(i);
    nodes_.reserve(2 * order_.size() / kLeaf + 2);
    Build(0, order_.size());
  }

  [[nodiscard]] double Nearest(const Eigen::Vector3d& p) const {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d offsets = Eigen::Vector3d::Zero();
    Search(0, p, 0.0, offsets, best);
    return std::sqrt(best);
  }

 private:
  static constexpr std::size_t kLeaf = 16;
  struct Node {
    std::size_t begin = 0, end = 0;  // the points of a leaf: order_[begin, end)
    int axis = -1;                   // -1: a leaf
    double split = 0.0;
    std::size_t left = 0, right = 0;
  };

  std::size_t Build(std::size_t begin, std::size_t end) {
    const std::size_t id = nodes_.size();
    nodes_.push_back({begin, end});
    if (end - begin <= kLeaf) return id;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (std::size_t i = begin; i < end; ++i) {
      lo = lo.cwiseMin(points_.col(order_[i]));
      hi = hi.cwiseMax(points_.col(order_[i]));
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const std::size_t mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + static_cast<std::ptrdiff_t>(begin), order_.begin() + static_cast<std::ptrdiff_t>(mid),
                     order_.begin() + static_cast<std::ptrdiff_t>(end),
                     [&](Eigen::Index a, Eigen::Index b) { return points_(axis, a) < points_(axis, b); });
    const double split = points_(axis, order_[mid]);
    const std::size_t left = Build(begin, mid);
    const std::size_t right = Build(mid, end);
    nodes_[id].axis = axis;
    nodes_[id].split = split;
    nodes_[id].left = left;
    nodes_[id].right = right;
    return id;
  }

  // `cell_d2` is the squared distance from p to the node's cell (a box), kept incrementally from
  // `offsets`, p's signed distance to the cell along each axis (Arya & Mount's incremental distance): a
  // far side is visited only while its cell is nearer than the best point, which keeps far queries cheap.
  void Search(std::size_t id, const Eigen::Vector3d& p, double cell_d2, Eigen::Vector3d& offsets, double& best) const {
    const Node& node = nodes_[id];
    if (node.axis < 0) {
      for (std::size_t i = node.begin; i < node.end; ++i) best = std::min(best, (points_.col(order_[i]) - p).squaredNorm());
      return;
    }
    // Points left of the split have coordinate ≤ split, right ones ≥ split.
    const double offset = p[node.axis] - node.split;
    const std::size_t near = offset < 0.0 ? node.left : node.right;
    const std::size_t far = offset < 0.0 ? node.right : node.left;
    Search(near, p, cell_d2, offsets, best);
    const double old = offsets[node.axis];
    const double far_d2 = cell_d2 - old * old + offset * offset;
    if (far_d2 < best) {
      offsets[node.axis] = offset;
      Search(far, p, far_d2, offsets, best);
      offsets[node.axis] = old;
    }
  }

  const Eigen::Matrix3Xd& points_;
  std::vector<Eigen::Index> order_;
  std::vector<Node> nodes_;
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
  const KdTree index(to);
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

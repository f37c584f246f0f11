// Interior-point culling before the quickhull (an Akl–Toussaint style heuristic).
//
// The quickhull costs ~0.1–0.2 µs per input point, but a surface scan has few
// hull vertices (a few hundred of 10⁶ points). So, for large clouds:
// take an evenly strided subsample S of the candidates, compute its hull (QuickHull),
// and drop every candidate that lies strictly inside conv(S) by a safe
// margin: such a point is interior to conv(all points) and cannot be a hull
// vertex, so the hull of the survivors is exactly the hull of the cloud.
// Repeat while it removes enough. The interior test uses an octree over the
// bounding box: cells entirely inside every plane drop their points without a
// test, cells entirely outside some plane keep theirs, and only the thin
// shell of cells that planes cut tests its points against those planes.
//
// Floating point: a plane through a, b, c is computed in double; its value at
// a point p is wrong by at most about ε·|p − a| / sin(angle at a) plus ε·|p|
// (ε = 2^-53). The margin below is 64 times that bound plus 1e-12 L, so a
// point is only dropped when it is certainly inside.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "grasp/core/error.hpp"
#include "hull_internal.hpp"

namespace grasp::internal {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
/// Stop culling once at most this many candidates remain. On a surface scan
/// every point lies near the hull, so culling a small cloud costs more than it
/// saves (bench_hull at 1k–10k points, with 400: +18 % at 1k and 2.7k, equal at 10k).
constexpr std::size_t kDirectCandidates = 20000;

struct CullPlane {
  Eigen::Vector3d normal;  ///< unit
  double offset = 0.0;     ///< normal·x + offset = 0
  double margin = 0.0;     ///< a point is certainly inside if normal·p + offset < -margin [m]
};

/// Whether the points span 3-D with room to spare (thickness > 1e-6 L): a
/// subsample that is flat or nearly so is not used for culling.
bool ClearlyThreeDimensional(const Eigen::Matrix3Xd& points, double length_scale) {
  if (points.cols() < 4) return false;
  const double tolerance = 1e-6 * length_scale;
  const CloudSpread spread = MeasureSpread(points);
  return spread.extent > tolerance && spread.from_line > tolerance && spread.from_plane > tolerance;
}

/// Octree classification of candidate points against the planes of conv(S).
class InteriorCuller {
 public:
  InteriorCuller(const Eigen::Matrix3Xd& points, const std::vector<int>& candidates, std::vector<CullPlane> planes)
      : points_(points), planes_(std::move(planes)) {
    lo_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo_;
    for (const int i : candidates) {
      lo_ = lo_.cwiseMin(points.col(i));
      hi = hi.cwiseMax(points.col(i));
    }
    // About 32 candidates per leaf (fewer cells to classify, a few more plane
    // tests per point), 4 … 64 leaves per axis (a power of two).
    const double target = std::cbrt(static_cast<double>(candidates.size()) / 32.0);
    leaves_ = 4;
    while (leaves_ < 64 && leaves_ < target) leaves_ *= 2;
    const double extent = (hi - lo_).maxCoeff();
    cell_ = (hi - lo_).cwiseMax(Eigen::Vector3d::Constant(1e-9 * std::max(extent, 1e-300))) / leaves_;
    const std::size_t leaf_count = static_cast<std::size_t>(leaves_) * leaves_ * leaves_;
    status_.assign(leaf_count, kKeep);
    first_.assign(leaf_count, 0);
    count_.assign(leaf_count, 0);
    stack_.reserve(8 * planes_.size());
    for (std::size_t f = 0; f < planes_.size(); ++f) stack_.push_back(static_cast<int>(f));
    Classify(0, 0, 0, leaves_, 0, planes_.size());
  }

  /// True if the point may lie on or outside conv(S) (it must be kept).
  [[nodiscard]] bool MayBeOutside(int index) const {
    const Eigen::Vector3d p = points_.col(index);
    const std::size_t leaf = LeafOf(p);
    if (status_[leaf] == kDrop) return false;
    if (status_[leaf] == kKeep) return true;
    for (std::uint32_t k = first_[leaf]; k < first_[leaf] + count_[leaf]; ++k) {
      const CullPlane& plane = planes_[static_cast<std::size_t>(pool_[k])];
      if (plane.normal.dot(p) + plane.offset >= -plane.margin) return true;
    }
    return false;
  }

 private:
  static constexpr std::uint8_t kDrop = 0;  ///< leaf entirely inside every plane
  static constexpr std::uint8_t kKeep = 1;  ///< leaf entirely outside some plane
  static constexpr std::uint8_t kTest = 2;  ///< leaf cut by the planes in its list

  [[nodiscard]] std::size_t LeafIndex(int ix, int iy, int iz) const {
    return (static_cast<std::size_t>(iz) * static_cast<std::size_t>(leaves_) + static_cast<std::size_t>(iy)) *
               static_cast<std::size_t>(leaves_) +
           static_cast<std::size_t>(ix);
  }

  [[nodiscard]] std::size_t LeafOf(const Eigen::Vector3d& p) const {
    int c[3];
    for (int axis = 0; axis < 3; ++axis) {
      c[axis] = std::clamp(static_cast<int>(std::floor((p[axis] - lo_[axis]) / cell_[axis])), 0, leaves_ - 1);
    }
    return LeafIndex(c[0], c[1], c[2]);
  }

  void Mark(int ix, int iy, int iz, int size, std::uint8_t status) {
    for (int z = iz; z < iz + size; ++z) {
      for (int y = iy; y < iy + size; ++y) {
        for (int x = ix; x < ix + size; ++x) status_[LeafIndex(x, y, z)] = status;
      }
    }
  }

  // Cell of `size` leaves per axis at leaf coordinates (ix, iy, iz); the
  // planes that may cut it are stack_[begin, end). Its own cutting planes are
  // pushed on top of the stack for its children and popped afterwards.
  void Classify(int ix, int iy, int iz, int size, std::size_t begin, std::size_t end) {
    // The cell grown by a hair, so that points on its faces (and points
    // clamped into it) are covered by its classification.
    const Eigen::Vector3d half = 0.5 * size * cell_ * (1.0 + 1e-9);
    const Eigen::Vector3d centre = lo_ + (Eigen::Vector3d(ix, iy, iz) + Eigen::Vector3d::Constant(0.5 * size))
                                             .cwiseProduct(cell_);
    const std::size_t top = stack_.size();
    for (std::size_t k = begin; k < end; ++k) {
      const int f = stack_[k];
      const CullPlane& plane = planes_[static_cast<std::size_t>(f)];
      const double value = plane.normal.dot(centre) + plane.offset;
      const double spread = plane.normal.cwiseAbs().dot(half);
      if (value + spread < -plane.margin) continue;  // the whole cell is certainly inside this plane
      if (value - spread >= -plane.margin) {        // no point of the cell is certainly inside it
        stack_.resize(top);
        Mark(ix, iy, iz, size, kKeep);
        return;
      }
      stack_.push_back(f);
    }
    const std::size_t cut_end = stack_.size();
    if (cut_end == top) {
      Mark(ix, iy, iz, size, kDrop);
    } else if (size == 1) {
      const std::size_t leaf = LeafIndex(ix, iy, iz);
      status_[leaf] = kTest;
      first_[leaf] = static_cast<std::uint32_t>(pool_.size());
      count_[leaf] = static_cast<std::uint32_t>(cut_end - top);
      pool_.insert(pool_.end(), stack_.begin() + static_cast<std::ptrdiff_t>(top),
                   stack_.begin() + static_cast<std::ptrdiff_t>(cut_end));
    } else {
      const int h = size / 2;
      for (int child = 0; child < 8; ++child) {
        Classify(ix + ((child & 1) ? h : 0), iy + ((child & 2) ? h : 0), iz + ((child & 4) ? h : 0), h, top,
                 cut_end);
      }
    }
    stack_.resize(top);
  }

  const Eigen::Matrix3Xd& points_;
  std::vector<CullPlane> planes_;
  Eigen::Vector3d lo_;
  Eigen::Vector3d cell_;
  int leaves_ = 4;
  std::vector<std::uint8_t> status_;
  std::vector<std::uint32_t> first_;
  std::vector<std::uint32_t> count_;
  std::vector<int> pool_;
  std::vector<int> stack_;
};

/// The planes of conv(subsample) with safe margins; empty if a triangle is too
/// thin for its plane to be trusted (then this round culls nothing).
std::vector<CullPlane> PlanesOf(const Eigen::Matrix3Xd& subsample, const HullTriangles& hull, double length_scale,
                                double max_coordinate) {
  std::vector<CullPlane> planes;
  planes.reserve(hull.triangles.size());
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d a = subsample.col(t[0]);
    const Eigen::Vector3d ab = subsample.col(t[1]) - a;
    const Eigen::Vector3d ac = subsample.col(t[2]) - a;
    const Eigen::Vector3d cross = ab.cross(ac);
    const double sine = cross.norm() / (ab.norm() * ac.norm());  // sin of the angle at a
    if (!(sine > 1e-6)) return {};
    CullPlane plane;
    plane.normal = cross.normalized();
    plane.offset = -plane.normal.dot(a);
    plane.margin = 1e-12 * length_scale + 64.0 * kEpsilon * (length_scale / sine + max_coordinate);
    planes.push_back(plane);
  }
  return planes;
}

}  // namespace

std::vector<int> HullVertexCandidates(const Eigen::Matrix3Xd& points, double length_scale) {
  std::vector<int> candidates(static_cast<std::size_t>(points.cols()));
  for (std::size_t i = 0; i < candidates.size(); ++i) candidates[i] = static_cast<int>(i);
  const double max_coordinate = points.cwiseAbs().maxCoeff();
  while (candidates.size() > kDirectCandidates) {
    // Subsample: 1/64 of the candidates (at least 4000; more than
    // kDirectCandidates remain here), so one hull of the subsample stays
    // cheap next to the culling.
    const std::size_t c = candidates.size();
    const std::size_t wanted = std::max<std::size_t>(4000, c / 64);
    const std::size_t stride = std::max<std::size_t>(1, c / wanted);
    Eigen::Matrix3Xd subsample(3, static_cast<Eigen::Index>((c + stride - 1) / stride));
    for (std::size_t k = 0, j = 0; k < c; k += stride, ++j) {
      subsample.col(static_cast<Eigen::Index>(j)) = points.col(candidates[k]);
    }
    if (!ClearlyThreeDimensional(subsample, length_scale)) break;
    const HullTriangles hull = QuickHull(subsample);
    std::vector<CullPlane> planes = PlanesOf(subsample, hull, length_scale, max_coordinate);
    if (planes.empty()) break;
    const InteriorCuller culler(points, candidates, std::move(planes));
    std::vector<int> survivors;
    survivors.reserve(c / 4);
    for (const int i : candidates) {
      if (culler.MayBeOutside(i)) survivors.push_back(i);
    }
    const bool worth_another_round = survivors.size() * 10 < c * 7;  // removed more than 30 %
    candidates = std::move(survivors);
    if (!worth_another_round) break;
  }
  return candidates;
}

}  // namespace grasp::internal

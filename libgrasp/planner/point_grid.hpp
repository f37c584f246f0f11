#pragma once
// Spatial index of a point cloud, private to grasp::planner (the antipodal
// baseline uses it; nothing here belongs to the thesis's method): a uniform
// voxel hash grid with exact ring queries, a quickselect for the k-th
// smallest distance, and the tube search that finds where a line through the
// cloud leaves the object. Eigen only. Not thread-safe per object (TubeSearch
// keeps scratch state); separate objects may be used concurrently.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace grasp::internal {

inline constexpr std::uint64_t kEmptySlot = std::numeric_limits<std::uint64_t>::max();
// Cell coordinates are packed into 21 bits each.
inline constexpr int kMaxCellsPerAxis = (1 << 21) - 1;

// The k-th smallest (0-based) of a[0, n), reordering a: quickselect with a
// branchless partition (a comparison of random distances is a coin flip that
// a branch predictor loses half the time). Median-of-3 pivots; a second pass
// splits off the pivot's equals, so many equal values (a grid) still finish.
double KthSmallest(double* a, std::size_t n, std::size_t k);

// A uniform voxel grid over the cloud's bounding box with an open-addressing
// hash from occupied cells to their points (compressed rows). Building it is
// O(N) expected; only occupied cells take memory, so a fine grid over a
// million surface points, or a coarse one over a room, stays small. When the
// whole box has few cells a dense table of cell ids replaces the hash probes.
class VoxelGrid {
 public:
  /// Builds the grid over the points (kept by reference: they must outlive it).
  VoxelGrid(const Eigen::Matrix3Xd& points, double voxel_size);

  [[nodiscard]] double voxel_size() const { return size_; }
  [[nodiscard]] const Eigen::Vector3i& dims() const { return dims_; }
  [[nodiscard]] int cell_count() const { return static_cast<int>(start_.size()) - 1; }

  // Integer cell of a position, clamped to the grid.
  [[nodiscard]] Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const {
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a) {
      const double f = std::floor((p[a] - lo_[a]) * inverse_size_);
      c[a] = static_cast<int>(std::clamp(f, 0.0, static_cast<double>(dims_[a] - 1)));
    }
    return c;
  }

  // Distance from p (in cell c) to the nearest point of the grid outside the
  // block of cells within Chebyshev distance `ring` of c; infinite when the
  // block covers the whole grid. Every point not yet read lies at least this far.
  [[nodiscard]] double DistanceBeyond(const Eigen::Vector3d& p, const Eigen::Vector3i& c, int ring) const {
    double distance = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (c[a] - ring > 0) distance = std::min(distance, p[a] - (lo_[a] + (c[a] - ring) * size_));
      if (c[a] + ring < dims_[a] - 1) distance = std::min(distance, lo_[a] + (c[a] + ring + 1) * size_ - p[a]);
    }
    return distance;
  }

  // Dense id of an occupied cell, -1 for an empty one (c must lie in the grid).
  [[nodiscard]] int Find(const Eigen::Vector3i& c) const {
    if (!dense_.empty()) return dense_[DenseIndex(c)];
    const std::uint64_t key = Key(c);
    for (std::size_t slot = Slot(key);; slot = (slot + 1) & mask_) {
      if (keys_[slot] == key) return cells_[slot];
      if (keys_[slot] == kEmptySlot) return -1;
    }
  }

  [[nodiscard]] const int* begin(int cell) const { return members_.data() + start_[static_cast<std::size_t>(cell)]; }
  [[nodiscard]] const int* end(int cell) const { return members_.data() + start_[static_cast<std::size_t>(cell) + 1]; }

 private:
  [[nodiscard]] std::size_t DenseIndex(const Eigen::Vector3i& c) const {
    return (static_cast<std::size_t>(c.x()) * static_cast<std::size_t>(dims_.y()) + static_cast<std::size_t>(c.y())) *
               static_cast<std::size_t>(dims_.z()) +
           static_cast<std::size_t>(c.z());
  }
  static std::uint64_t Key(const Eigen::Vector3i& c) {
    return (static_cast<std::uint64_t>(c.x()) << 42) | (static_cast<std::uint64_t>(c.y()) << 21) |
           static_cast<std::uint64_t>(c.z());
  }
  // Fibonacci hashing: the top bits of key × 2^64/φ.
  [[nodiscard]] std::size_t Slot(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> shift_);
  }

  void Rehash(std::size_t capacity);
  int FindOrInsert(std::uint64_t key);

  Eigen::Vector3d lo_;
  double size_ = 0.0;
  double inverse_size_ = 0.0;
  Eigen::Vector3i dims_;
  std::vector<std::uint64_t> keys_;
  std::vector<int> cells_;
  std::size_t mask_ = 0;
  int shift_ = 64;
  int occupied_ = 0;
  std::vector<int> dense_;    // cell id per grid cell (-1: empty), when the grid is small
  std::vector<int> start_;    // points of cell c: members_[start_[c] .. start_[c + 1])
  std::vector<int> members_;
};

// One key for the unordered pair of point indices {a, b} (both >= 0): the
// planners keep one grasp per contact pair.
inline std::uint64_t UnorderedPairKey(int a, int b) {
  const auto [lo, hi] = std::minmax(a, b);
  return (static_cast<std::uint64_t>(lo) << 32) | static_cast<std::uint64_t>(hi);
}

// Where the closing line from p1 along `direction` leaves the object.
struct Exit {
  bool found = false;
  int point = -1;       // p2
  double t_far = 0.0;   // the farthest tube point along the line [m]
  double t_point = 0.0; // p2's distance along the line [m]
};

// The second contact of a closing line. Walks the tube of radius `radius`
// about the ray p1 + t·direction backwards, from where it leaves the cloud's
// bounding box towards p1, and stops once the farthest tube point and
// everything within `band` of it is read (usually two steps of one voxel: the
// walk starts at the far side). Tube points with t up to the larger of the
// tube radius and the contact band are p1's own surface and are ignored (the
// band is how thick the thesis lets a scanned face be, §6.4.4.1c): otherwise a
// noisy face would offer its own skin as an exit. The exit cluster is the tube
// points within `band` of the farthest one (they touch the closing jaw with
// it, as the contact band of §6.4.4.1c has it); p2 is the one of them nearest
// the line (ties: lower index), the best estimate of where the line itself
// crosses that surface.
class TubeSearch {
 public:
  TubeSearch(const Eigen::Matrix3Xd& points, const VoxelGrid& grid, double radius, double band);

  /// The exit of the closing line from point p1_index along the unit `direction`.
  Exit Find(int p1_index, const Eigen::Vector3d& direction);

 private:
  struct TubePoint {
    double t;
    double perpendicular_squared;
    int index;
  };
  const Eigen::Matrix3Xd& points_;
  const VoxelGrid& grid_;
  double radius_;
  double band_;
  double own_surface_;
  Eigen::Array3d lo_, hi_;
  std::vector<std::uint32_t> stamps_;  // ray id that last read each cell
  std::uint32_t ray_ = 0;
  std::vector<TubePoint> found_;
};


}  // namespace grasp::internal

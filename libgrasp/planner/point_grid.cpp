// The voxel grid, quickselect and tube search of point_grid.hpp.
#include "point_grid.hpp"

#include <algorithm>
#include <cmath>

#include "grasp/core/error.hpp"

namespace grasp::internal {

double KthSmallest(double* a, std::size_t n, std::size_t k) {
  std::size_t lo = 0, hi = n;  // invariant: k in [lo, hi)
  const auto partition = [a](std::size_t begin, std::size_t end, auto goes_left) {
    std::size_t store = begin;
    for (std::size_t i = begin; i < end; ++i) {
      const double v = a[i];
      const bool left = goes_left(v);
      a[i] = a[store];
      a[store] = v;
      store += left ? 1 : 0;
    }
    return store;
  };
  while (hi - lo > 16) {
    const double x = a[lo], y = a[lo + (hi - lo) / 2], z = a[hi - 1];
    const double pivot = std::max(std::min(x, y), std::min(std::max(x, y), z));
    const std::size_t less = partition(lo, hi, [pivot](double v) { return v < pivot; });
    if (k < less) {
      hi = less;
      continue;
    }
    const std::size_t equal = partition(less, hi, [pivot](double v) { return v <= pivot; });
    if (k < equal) return pivot;
    lo = equal;
  }
  std::sort(a + lo, a + hi);
  return a[k];
}


VoxelGrid::VoxelGrid(const Eigen::Matrix3Xd& points, double voxel_size) {
  lo_ = points.rowwise().minCoeff();
  const Eigen::Vector3d extent = points.rowwise().maxCoeff() - lo_;
  // The grid never needs more than kMaxCellsPerAxis cells along an axis.
  size_ = std::max(voxel_size, extent.maxCoeff() / (kMaxCellsPerAxis - 1));
  GRASP_CHECK(size_ > 0.0 && std::isfinite(size_), "voxel size must be positive and finite");
  inverse_size_ = 1.0 / size_;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::min(kMaxCellsPerAxis, static_cast<int>(std::floor(extent[a] * inverse_size_)) + 1);
  }

  const Eigen::Index n = points.cols();
  std::size_t capacity = 64;
  while (capacity < static_cast<std::size_t>(n) / 2) capacity *= 2;
  Rehash(capacity);
  std::vector<int> cell_of_point(static_cast<std::size_t>(n));
  std::vector<int> counts;
  for (Eigen::Index i = 0; i < n; ++i) {
    const int cell = FindOrInsert(Key(CellOf(points.col(i))));
    if (static_cast<std::size_t>(cell) == counts.size()) counts.push_back(0);
    ++counts[static_cast<std::size_t>(cell)];
    cell_of_point[static_cast<std::size_t>(i)] = cell;
  }
  start_.assign(counts.size() + 1, 0);
  for (std::size_t c = 0; c < counts.size(); ++c) start_[c + 1] = start_[c] + counts[c];
  // Few cells (any object-sized cloud: the voxel is at least 2 mm): a dense
  // table of cell ids replaces the hash probes; same memory bound, O(N).
  const double cells_in_box = static_cast<double>(dims_.x()) * dims_.y() * dims_.z();
  if (cells_in_box <= std::max(4.0 * static_cast<double>(n), 65536.0)) {
    dense_.assign(static_cast<std::size_t>(cells_in_box), -1);
    for (std::size_t slot = 0; slot < keys_.size(); ++slot) {
      if (keys_[slot] == kEmptySlot) continue;
      const std::uint64_t key = keys_[slot];
      const Eigen::Vector3i c(static_cast<int>(key >> 42), static_cast<int>((key >> 21) & kMaxCellsPerAxis),
                              static_cast<int>(key & kMaxCellsPerAxis));
      dense_[DenseIndex(c)] = cells_[slot];
    }
  }
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  members_.resize(static_cast<std::size_t>(n));
  // Point indices ascend within each cell: every query visits them in one order.
  for (Eigen::Index i = 0; i < n; ++i) {
    members_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of_point[static_cast<std::size_t>(i)])]++)] =
        static_cast<int>(i);
  }
}


void VoxelGrid::Rehash(std::size_t capacity) {
  std::vector<std::uint64_t> old_keys = std::move(keys_);
  std::vector<int> old_cells = std::move(cells_);
  keys_.assign(capacity, kEmptySlot);
  cells_.assign(capacity, -1);
  mask_ = capacity - 1;
  shift_ = 64;
  for (std::size_t c = capacity; c > 1; c /= 2) --shift_;
  for (std::size_t s = 0; s < old_keys.size(); ++s) {
    if (old_keys[s] == kEmptySlot) continue;
    std::size_t slot = Slot(old_keys[s]);
    while (keys_[slot] != kEmptySlot) slot = (slot + 1) & mask_;
    keys_[slot] = old_keys[s];
    cells_[slot] = old_cells[s];
  }
}

int VoxelGrid::FindOrInsert(std::uint64_t key) {
  std::size_t slot = Slot(key);
  for (;; slot = (slot + 1) & mask_) {
    if (keys_[slot] == key) return cells_[slot];
    if (keys_[slot] == kEmptySlot) break;
  }
  const int cell = occupied_++;
  keys_[slot] = key;
  cells_[slot] = cell;
  if (2 * static_cast<std::size_t>(occupied_) > keys_.size()) Rehash(2 * keys_.size());  // load ≤ 1/2
  return cell;
}


TubeSearch::TubeSearch(const Eigen::Matrix3Xd& points, const VoxelGrid& grid, double radius, double band)
    : points_(points), grid_(grid), radius_(radius), band_(band), own_surface_(std::max(radius, band)) {
  lo_ = points.rowwise().minCoeff().array() - radius;
  hi_ = points.rowwise().maxCoeff().array() + radius;
  stamps_.assign(static_cast<std::size_t>(grid.cell_count()), 0);
}

Exit TubeSearch::Find(int p1_index, const Eigen::Vector3d& direction) {
  const Eigen::Vector3d p1 = points_.col(p1_index);
  // Slab exit of the ray from the expanded box: no tube point lies beyond it.
  double t_end = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (direction[a] > 0.0) t_end = std::min(t_end, (hi_[a] - p1[a]) / direction[a]);
    if (direction[a] < 0.0) t_end = std::min(t_end, (lo_[a] - p1[a]) / direction[a]);
  }
  GRASP_CHECK(std::isfinite(t_end) && t_end >= 0.0, "the ray must start inside the cloud's box");

  ++ray_;
  if (ray_ == 0) {  // stamp counter wrapped: forget every stamp
    std::fill(stamps_.begin(), stamps_.end(), 0);
    ray_ = 1;
  }
  found_.clear();
  // Sample j at t_j covers the tube slice |t − t_j| ≤ step/2: every point of it
  // lies within sqrt(r² + step²/4) of the sample, inside the cube read below.
  const double step = grid_.voxel_size();
  const double reach = std::sqrt(radius_ * radius_ + 0.25 * step * step);
  const double radius_squared = radius_ * radius_;
  double t_far = -std::numeric_limits<double>::infinity();
  for (double t_j = t_end;; t_j -= step) {
    const Eigen::Vector3d q = p1 + t_j * direction;
    const Eigen::Vector3i c_lo = grid_.CellOf(q.array() - reach);
    const Eigen::Vector3i c_hi = grid_.CellOf(q.array() + reach);
    for (int x = c_lo.x(); x <= c_hi.x(); ++x) {
      for (int y = c_lo.y(); y <= c_hi.y(); ++y) {
        for (int z = c_lo.z(); z <= c_hi.z(); ++z) {
          const int cell = grid_.Find(Eigen::Vector3i(x, y, z));
          if (cell < 0 || stamps_[static_cast<std::size_t>(cell)] == ray_) continue;
          stamps_[static_cast<std::size_t>(cell)] = ray_;
          for (const int* j = grid_.begin(cell); j != grid_.end(cell); ++j) {
            const Eigen::Vector3d v = points_.col(*j) - p1;
            const double t = v.dot(direction);
            if (t <= own_surface_) continue;  // p1's own surface, or behind it
            const double perpendicular_squared = v.squaredNorm() - t * t;
            if (perpendicular_squared > radius_squared) continue;
            found_.push_back({t, perpendicular_squared, *j});
            t_far = std::max(t_far, t);
          }
        }
      }
    }
    // Everything with t ≥ t_j − step/2 is read now.
    const double covered_down_to = t_j - 0.5 * step;
    const double needed_down_to = found_.empty() ? own_surface_ : t_far - band_;
    if (covered_down_to <= needed_down_to) break;
  }

  Exit exit;
  if (found_.empty()) return exit;
  exit.found = true;
  exit.t_far = t_far;
  double best_perpendicular = std::numeric_limits<double>::infinity();
  for (const auto& f : found_) {
    if (f.t < t_far - band_) continue;
    if (f.perpendicular_squared < best_perpendicular ||
        (f.perpendicular_squared == best_perpendicular && f.index < exit.point)) {
      best_perpendicular = f.perpendicular_squared;
      exit.point = f.index;
      exit.t_point = f.t;
    }
  }
  return exit;
}


}  // namespace grasp::internal

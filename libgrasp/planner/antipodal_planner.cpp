// The antipodal baseline grasp planner, see grasp_planner.hpp.
//
// This is the sampler most parallel-jaw peers use (Dex-Net's antipodal
// sampler, GPD-style candidate generation), set up so that its results can be
// read side by side with the thesis planner's (§6.4): the same result type,
// the same pose constraints (§6.4.4.3 … 6), the same execution geometry (§6.5)
// and, where a thesis constraint has a counterpart, the same constraint name.
//
//  1. Normals. Given normals (one per column of hull.points) are normalised and
//     used as they are. Otherwise each needed normal is estimated, lazily (only
//     at sampled first contacts and their second contacts), as the direction of
//     least variance (PCA) of its kNormalNeighbours = 16 nearest cloud points
//     (at least every point within 2 mm on dense clouds, kMinPatchRadius),
//     found in a uniform voxel hash grid (exact k-nearest neighbours by ring
//     search; building the grid is O(N) expected). A PCA normal has no sign;
//     it is oriented outward by the hull facet the point belongs to, else by
//     the solid centroid (see OrientOutward for why).
//  2. Sampling. options.antipodal_samples first contacts p1 are drawn
//     uniformly, with replacement, from the cloud by grasp::Rng seeded with
//     options.antipodal_seed. The closing line runs from p1 along −n1 into the
//     object; the cloud points within the tube radius (0.6 × the median k-NN
//     radius, kTubeRadiusFactor) of it are the surface it crosses, and the
//     farthest of them is where it leaves the object: the second jaw closes
//     from outside and meets that surface first. The second contact p2 is
//     picked from that exit cluster (TubeSearch).
//  3. Antipodality (§6.3.1, Figure 6-9): with hard-finger contacts a jaw force
//     along the grasp axis p2 − p1 holds without slip when it lies inside both
//     friction cones of half-angle α = atan μ: angle(p2 − p1, −n1) ≤ α and
//     angle(p2 − p1, n2) ≤ α. The quality is the share of the cone left unused,
//     grip_val = 1 − max(angle1, angle2) / α, in [0, 1]. With μ = 0 (Figure
//     6-11, frictionless) only exactly aligned pairs pass, and they get 1.
//  4. Constraints, counted per sample in Constraint order (see the header):
//     contact_band = the line finds no second contact, too_narrow / too_wide =
//     the jaw separation, outside_facet = outside the friction cone; then the
//     thesis's pose constraints on the closing axis n1 and tip centre tc.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <numbers>
#include <optional>
#include <unordered_set>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "pose_constraints.hpp"

namespace grasp {
namespace {
using internal::GripperRotation;
using internal::NormalRejection;
using internal::SupportRaise;
using internal::TipRejection;

// Neighbours of a PCA normal, the point itself included. 16 is the usual choice
// for scanned surfaces (PCL's and Open3D's examples use 10 to 30): with the
// thesis's ±0.5 mm scan noise on a 2.7k-point block (about 3 mm spacing) the
// patch is about 7 mm across, wide enough to average the noise to a degree or
// two and narrow enough to keep the blended normals within one patch of an edge.
constexpr int kNormalNeighbours = 16;

// Smallest radius of a normal's patch. On a dense cloud the 16 nearest points
// can lie closer together than the scan noise is thick (0.2 mm apart at 1M
// points on the block, against ±0.5 mm of noise), and a plane fitted to them
// is noise. A patch is therefore never narrower than 2 mm, the thesis's scale
// of modelling error (§6.2.3, the off-plane allowance): then it holds every
// point within 2 mm (hundreds on a dense cloud). On a cloud of thesis
// density (about 3 mm spacing) the 16 nearest reach farther and decide.
constexpr double kMinPatchRadius = 0.002;

// Tube radius of the closing line, as a multiple of the cloud's k-NN radius
// (the median distance from a sampled p1 to its kNormalNeighbours-th
// neighbour). On a surface sampled at spacing s that radius is about
// s·sqrt(k/π) = 2.3 s, so the tube is about 1.4 s wide and a disc of it holds
// about 6 points of the surface it crosses: enough that the exit is found on
// a sparse cloud, narrow enough that p2 lies close to the line (the axis error
// is at most atan(r / width), about 4° on the 2.7k-point block, 0.3° at 100k).
// Derived from the data rather than fixed (1.5 mm would miss the exit of a
// 2.7k-point cloud about half the time and gather hundreds of points at 1M).
constexpr double kTubeRadiusFactor = 0.6;

// A hull facet decides the sign of a member point's PCA normal only when the
// two agree to within 60° (|cos| ≥ 1/2); at an edge the blended normal is 45°
// from both facets, so either decides it the same way.
constexpr double kFacetAgreement = 0.5;

// A closing axis this close to vertical has no approach from above
// (ComputeGraspPose); reachable only with grasp_angle_min_rad = 0.
constexpr double kVerticalAxisTolerance = 1e-9;

constexpr std::uint64_t kEmptySlot = std::numeric_limits<std::uint64_t>::max();
// Cell coordinates are packed into 21 bits each.
constexpr int kMaxCellsPerAxis = (1 << 21) - 1;

// The k-th smallest (0-based) of a[0, n), reordering a: quickselect with a
// branchless partition (a comparison of random distances is a coin flip that
// a branch predictor loses half the time). Median-of-3 pivots; a second pass
// splits off the pivot's equals, so many equal values (a grid) still finish.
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

// A uniform voxel grid over the cloud's bounding box with an open-addressing
// hash from occupied cells to their points (compressed rows). Building it is
// O(N) expected; only occupied cells take memory, so a fine grid over a
// million surface points, or a coarse one over a room, stays small. When the
// whole box has few cells a dense table of cell ids replaces the hash probes.
class VoxelGrid {
 public:
  VoxelGrid(const Eigen::Matrix3Xd& points, double voxel_size) {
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

  void Rehash(std::size_t capacity) {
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

  int FindOrInsert(std::uint64_t key) {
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

// A point's unit outward normal and the distance to its k-th nearest neighbour.
struct PointNormal {
  Eigen::Vector3d normal;
  double knn_radius;
};

// Normals on demand, each computed once: taken from the caller, or estimated
// by PCA of the point's patch (its k nearest neighbours, at least every point
// within kMinPatchRadius) and oriented outward. The k-NN radius, needed for
// the tube radius, is found either way.
class NormalField {
 public:
  NormalField(const ConvexHull& hull, const Eigen::Matrix3Xd& given, const VoxelGrid& grid)
      : hull_(hull), points_(hull.points), given_(given), grid_(grid) {
    k_ = static_cast<int>(std::min<Eigen::Index>(kNormalNeighbours, points_.cols()));
    slot_of_point_.assign(static_cast<std::size_t>(points_.cols()), -1);
    if (given_.cols() == 0) {
      // The facet each point belongs to (the first one, if several share it).
      member_facet_.assign(static_cast<std::size_t>(points_.cols()), -1);
      for (std::size_t f = 0; f < hull_.facets.size(); ++f) {
        for (int m : hull_.facets[f].member_points) {
          if (m < 0 || m >= points_.cols()) continue;
          int& slot = member_facet_[static_cast<std::size_t>(m)];
          if (slot < 0) slot = static_cast<int>(f);
        }
      }
    }
  }

  const PointNormal& At(int i) {
    int& slot = slot_of_point_[static_cast<std::size_t>(i)];
    if (slot >= 0) return cache_[static_cast<std::size_t>(slot)];
    slot = static_cast<int>(cache_.size());
    PointNormal& result = cache_.emplace_back();
    const double kth_squared = Patch(i);
    result.knn_radius = std::sqrt(kth_squared);
    if (given_.cols() > 0) {
      result.normal = given_.col(i).normalized();
    } else {
      result.normal = OrientOutward(i, PcaNormal(i));
    }
    return result;
  }

 private:
  // Fills neighbours_ with the normal's patch around point i and returns the
  // squared distance to its k-th nearest neighbour (itself included). The patch
  // is the k nearest points, or, when those lie within kMinPatchRadius, every
  // point within kMinPatchRadius. Ring search: the cells within Chebyshev
  // distance R of the query's cell are read, R = 0, 1, …, until the unread part
  // of the grid lies beyond both the k-th neighbour and the radius floor.
  double Patch(int i) {
    const Eigen::Vector3d p = points_.col(i);
    const Eigen::Vector3i centre = grid_.CellOf(p);
    const Eigen::Vector3i& dims = grid_.dims();
    const double floor_squared = kMinPatchRadius * kMinPatchRadius;
    distances_.clear();
    indices_.clear();
    for (int ring = 0;; ++ring) {
      for (int dx = -ring; dx <= ring; ++dx) {
        const int x = centre.x() + dx;
        if (x < 0 || x >= dims.x()) continue;
        for (int dy = -ring; dy <= ring; ++dy) {
          const int y = centre.y() + dy;
          if (y < 0 || y >= dims.y()) continue;
          const bool on_shell_xy = std::abs(dx) == ring || std::abs(dy) == ring;
          // Inside the shell in x and y only the two z faces are new.
          const int dz_step = on_shell_xy ? 1 : std::max(1, 2 * ring);
          for (int dz = -ring; dz <= ring; dz += dz_step) {
            const int z = centre.z() + dz;
            if (z < 0 || z >= dims.z()) continue;
            const int cell = grid_.Find(Eigen::Vector3i(x, y, z));
            if (cell < 0) continue;
            for (const int* j = grid_.begin(cell); j != grid_.end(cell); ++j) {
              distances_.push_back((points_.col(*j) - p).squaredNorm());
              indices_.push_back(*j);
            }
          }
        }
      }
      const double beyond = grid_.DistanceBeyond(p, centre, ring);
      if (static_cast<int>(distances_.size()) < k_) {
        GRASP_CHECK(std::isfinite(beyond), "the grid lost points: fewer than k in the whole grid");
        continue;
      }
      // The k-th smallest squared distance.
      scratch_.assign(distances_.begin(), distances_.end());
      const double kth = KthSmallest(scratch_.data(), scratch_.size(), static_cast<std::size_t>(k_ - 1));
      if (std::max(kth, floor_squared) > beyond * beyond) continue;
      neighbours_.clear();
      if (kth >= floor_squared) {
        // The k nearest: all closer than the k-th, then ties at its distance by
        // index (a strict order, so one set whatever the reading order).
        ties_.clear();
        for (std::size_t c = 0; c < distances_.size(); ++c) {
          if (distances_[c] < kth) {
            neighbours_.push_back(indices_[c]);
          } else if (distances_[c] == kth) {
            ties_.push_back(indices_[c]);
          }
        }
        std::sort(ties_.begin(), ties_.end());
        ties_.resize(static_cast<std::size_t>(k_) - neighbours_.size());
        neighbours_.insert(neighbours_.end(), ties_.begin(), ties_.end());
      } else {
        for (std::size_t c = 0; c < distances_.size(); ++c) {
          if (distances_[c] <= floor_squared) neighbours_.push_back(indices_[c]);
        }
      }
      return kth;
    }
  }

  // Direction of least variance of the neighbourhood (unsigned).
  Eigen::Vector3d PcaNormal(int i) const {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int j : neighbours_) mean += points_.col(j);
    mean /= static_cast<double>(neighbours_.size());
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (int j : neighbours_) {
      const Eigen::Vector3d v = points_.col(j) - mean;
      covariance.noalias() += v * v.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(covariance);  // closed form; eigenvalues ascending
    const Eigen::Vector3d& lambda = solver.eigenvalues();
    // Collinear or coincident neighbours leave the plane undefined: fall back
    // to the direction from the centre of mass.
    if (!(lambda(1) > 1e-12 * lambda(2))) {
      const Eigen::Vector3d radial = points_.col(i) - hull_.solid_centroid;
      return radial.norm() > 0.0 ? Eigen::Vector3d(radial.normalized()) : Eigen::Vector3d::UnitZ();
    }
    return solver.eigenvectors().col(0).normalized();
  }

  // Outward orientation. A point on the hull takes the sign of its facet's
  // outward normal: that is right wherever the cloud touches its hull, even on
  // a long, flat or non-convex object whose centroid is far off the point's
  // normal line or outside the object. Points off the hull (concave parts, or
  // a normal more than 60° from its facet's) fall back to n · (p − c) > 0 with
  // c the solid centroid, which is exact for convex objects (the distance from
  // an interior point to every tangent plane is positive) and a guess inside
  // concavities, where no global rule is right without propagating the sign
  // over the surface.
  Eigen::Vector3d OrientOutward(int i, const Eigen::Vector3d& n) const {
    const int f = member_facet_[static_cast<std::size_t>(i)];
    if (f >= 0) {
      const double agreement = hull_.facets[static_cast<std::size_t>(f)].normal.dot(n);
      if (std::abs(agreement) >= kFacetAgreement) return agreement < 0.0 ? Eigen::Vector3d(-n) : n;
    }
    return n.dot(points_.col(i) - hull_.solid_centroid) < 0.0 ? Eigen::Vector3d(-n) : n;
  }

  const ConvexHull& hull_;
  const Eigen::Matrix3Xd& points_;
  const Eigen::Matrix3Xd& given_;
  const VoxelGrid& grid_;
  int k_ = kNormalNeighbours;
  std::vector<int> member_facet_;
  std::vector<int> slot_of_point_;   // index into cache_, -1 until computed
  std::deque<PointNormal> cache_;    // a deque: references stay valid as it grows
  // Scratch of the neighbour search: candidates read so far (squared distance,
  // index), a copy for selection, ties at the k-th distance, the patch found.
  std::vector<double> distances_;
  std::vector<int> indices_;
  std::vector<double> scratch_;
  std::vector<int> ties_;
  std::vector<int> neighbours_;
};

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
  TubeSearch(const Eigen::Matrix3Xd& points, const VoxelGrid& grid, double radius, double band)
      : points_(points), grid_(grid), radius_(radius), band_(band), own_surface_(std::max(radius, band)) {
    lo_ = points.rowwise().minCoeff().array() - radius;
    hi_ = points.rowwise().maxCoeff().array() + radius;
    stamps_.assign(static_cast<std::size_t>(grid.cell_count()), 0);
  }

  Exit Find(int p1_index, const Eigen::Vector3d& direction) {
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

// Angle between two non-zero vectors, accurate near 0 and π (exactly 0 for
// exactly parallel vectors, which the μ = 0 case relies on).
double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

void CheckGivenNormals(const Eigen::Matrix3Xd& normals, Eigen::Index point_count) {
  if (normals.cols() == 0) return;
  if (normals.cols() != point_count) {
    throw InvalidArgumentError(fmt::format(
        "PlanAntipodalGrasps: normals has {} columns; expected one per hull point ({}), or none to estimate them",
        normals.cols(), point_count));
  }
  for (Eigen::Index i = 0; i < normals.cols(); ++i) {
    const double length = normals.col(i).norm();
    if (!std::isfinite(length) || !(length > 0.0)) {
      throw InvalidArgumentError(fmt::format(
          "PlanAntipodalGrasps: normal {} = ({}, {}, {}) is not a finite non-zero vector", i, normals(0, i),
          normals(1, i), normals(2, i)));
    }
  }
}

}  // namespace

PlanResult PlanAntipodalGrasps(const ConvexHull& hull, const PlannerOptions& options,
                               const Eigen::Matrix3Xd& normals) {
  ValidatePlannerOptions(options);
  const Eigen::Matrix3Xd& points = hull.points;
  const Eigen::Index n = points.cols();
  if (n < 2) {
    throw InvalidArgumentError(fmt::format(
        "PlanAntipodalGrasps: the hull has {} cloud points; two contacts need at least 2", n));
  }
  if (!points.allFinite()) {
    throw InvalidArgumentError("PlanAntipodalGrasps: the hull's cloud has NaN or infinite coordinates");
  }
  CheckGivenNormals(normals, n);
  const auto& gripper = options.gripper;
  const Eigen::Vector3d& com = hull.centre(options.use_surface_centroid ? CentreOfMass::kSurface
                                                                        : CentreOfMass::kSolid);
  // Friction-cone half-angle α = atan μ (§6.3.1, Figure 6-9).
  const double cone = std::atan(options.friction_coefficient);

  // ---- samples: first contacts, uniform with replacement ----
  Rng rng(static_cast<std::uint64_t>(options.antipodal_seed));
  std::vector<int> samples(static_cast<std::size_t>(options.antipodal_samples));
  for (int& s : samples) s = static_cast<int>(rng.UniformInt(0, n - 1));
  // A point drawn twice gives the same outcome: evaluate each distinct p1 once
  // and count it as often as it was drawn.
  std::sort(samples.begin(), samples.end());
  std::vector<std::pair<int, std::size_t>> distinct;  // (p1, times drawn)
  for (int s : samples) {
    if (!distinct.empty() && distinct.back().first == s) {
      ++distinct.back().second;
    } else {
      distinct.emplace_back(s, 1);
    }
  }

  // ---- voxel grid, normals, tube radius ----
  // Voxel edge ≈ the k-NN radius of a surface with the hull's area sampled by
  // these points (spacing sqrt(A/N)), but at least the patch floor, so that a
  // normal's search reads about one ring of cells; the search is exact
  // whatever the edge, this only sets its cost.
  const Eigen::Vector3d extent = points.rowwise().maxCoeff() - points.rowwise().minCoeff();
  const double area = hull.area > 0.0 ? hull.area : extent.squaredNorm();
  const double spacing = std::sqrt(area / static_cast<double>(n));
  const double voxel = std::max({spacing * std::sqrt(kNormalNeighbours / std::numbers::pi), kMinPatchRadius,
                                 1e-9 * extent.norm()});
  const VoxelGrid grid(points, voxel);
  NormalField field(hull, normals, grid);
  std::vector<double> radii;
  radii.reserve(distinct.size());
  for (const auto& [p1, count] : distinct) radii.push_back(field.At(p1).knn_radius);
  const auto median = radii.begin() + static_cast<std::ptrdiff_t>(radii.size() / 2);
  std::nth_element(radii.begin(), median, radii.end());
  const double tube_radius = kTubeRadiusFactor * *median;
  TubeSearch tube(points, grid, tube_radius, options.contact_band_m);

  PlanResult result;
  result.candidates = samples.size();
  struct Feasible {
    int p1;
    int p2;
    double grip_val;
    double band_depth;  // t_far − t(p2) [m]
    double raise;       // support_raise_m [m]
  };
  std::vector<Feasible> feasible;
  for (const auto& [p1_index, draws] : distinct) {
    const auto count = [&result, times = draws](Constraint c) { result.rejected[static_cast<std::size_t>(c)] += times; };
    const Eigen::Vector3d p1 = points.col(p1_index);
    const Eigen::Vector3d n1 = field.At(p1_index).normal;
    const Exit exit = tube.Find(p1_index, -n1);
    // No cloud surface where the closing line should leave the object: the
    // second jaw would find nothing to squeeze within the contact band about
    // the line. The contact band (§6.4.4.1c, Figure 6-34) is the thesis's
    // constraint on where the second jaw touches, so such samples count there.
    if (!exit.found) {
      count(Constraint::kContactBand);
      continue;
    }
    const Eigen::Vector3d p2 = points.col(exit.point);
    const Eigen::Vector3d axis = p2 - p1;
    const double width = axis.norm();
    if (width < gripper.min_opening_m) {  // §6.4.4.1a
      count(Constraint::kTooNarrow);
      continue;
    }
    // §6.4.4.1b: the jaws must open past the farthest point on the line too.
    if (width > gripper.max_opening_m || exit.t_far > gripper.max_opening_m) {
      count(Constraint::kTooWide);
      continue;
    }
    // Antipodal test (§6.3.1): the grasp axis inside both friction cones. This
    // planner has no facet interior test (6-32 … 6-38), and the Constraint enum
    // is shared, so "outside_facet" counts "outside the friction cone" here.
    const Eigen::Vector3d n2 = field.At(exit.point).normal;
    const double angle = std::max(AngleBetween(axis, -n1), AngleBetween(axis, n2));
    if (angle > cone) {
      count(Constraint::kOutsideFacet);
      continue;
    }
    // Pose constraints (§6.4.4.3 … 6) on the closing axis n1 and tc, as in
    // PlanGrasps. An exactly vertical n1 (possible only with a zero grasp-angle
    // window) has no approach from above and counts as grasp_angle.
    Eigen::Vector3d tip_centre = 0.5 * (p1 + p2);
    std::optional<Constraint> why;
    if (!(std::sqrt(std::max(0.0, 1.0 - n1.z() * n1.z())) > kVerticalAxisTolerance)) why = Constraint::kGraspAngle;
    if (!why) why = NormalRejection(n1, options);
    double raise = 0.0;
    if (!why) {
      bool clears = true;
      if (options.support) {
        const Eigen::Matrix3d R_WG = GripperRotation(n1);
        const std::optional<double> up = SupportRaise(R_WG, tip_centre, width, p1, p2, options);
        clears = up.has_value();
        raise = up.value_or(0.0);
        tip_centre -= raise * R_WG.col(2);
      }
      why = TipRejection(n1, tip_centre, tip_centre, options);
      if (!why && !clears) why = Constraint::kSupportCollision;
    }
    if (why) {
      count(*why);
      continue;
    }
    result.feasible += draws;
    feasible.push_back({p1_index, exit.point, cone > 0.0 ? 1.0 - angle / cone : 1.0, exit.t_far - exit.t_point, raise});
  }

  // ---- selection: best grip_val first; ties by p1, then p2 ----
  std::sort(feasible.begin(), feasible.end(), [](const Feasible& a, const Feasible& b) {
    if (a.grip_val != b.grip_val) return a.grip_val > b.grip_val;
    if (a.p1 != b.p1) return a.p1 < b.p1;
    return a.p2 < b.p2;
  });
  // One grasp per contact pair: (a, b) and (b, a) squeeze the same line with
  // the same angles (so the same grip_val); the first in the order above stays.
  std::unordered_set<std::uint64_t> kept_pairs;
  for (const auto& f : feasible) {
    if (result.grasps.size() >= static_cast<std::size_t>(options.max_grasps)) break;
    const auto [a, b] = std::minmax(f.p1, f.p2);
    if (!kept_pairs.insert((static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b)).second) continue;
    PlannedGrasp planned;
    GraspCandidate& g = planned.candidate;
    g.facet = -1;  // no facet: p1 is a cloud point
    g.opposite_point = f.p2;
    g.normal = field.At(f.p1).normal;  // the closing axis, outward at p1
    g.p_facet = points.col(f.p1);
    g.p_opposite = points.col(f.p2);
    const Eigen::Vector3d axis = g.p_opposite - g.p_facet;
    g.width_m = axis.norm();
    // The contact-band measure's counterpart: how far p2 lies inside the
    // farthest tube point, the one the closing jaw meets first.
    g.dist_b_minus_dist_a_m = f.band_depth;
    g.facet_area_m2 = 0.0;
    // Distance of the centre of mass from the grasp line (cf. 6-39 … 6-41).
    g.d_com_m = (com - g.p_facet).cross(axis).norm() / g.width_m;
    g.dist_centre_m = 0.0;
    g.terms = GripTerms{0.0, 0.0, 0.0};  // the weighted terms of (6-43) belong to the thesis planner
    g.grip_val = f.grip_val;
    g.support_raise_m = f.raise;
    g.tip_centre = 0.5 * (g.p_facet + g.p_opposite);
    if (options.support) g.tip_centre -= f.raise * GripperRotation(g.normal).col(2);
    g.class_id = -1;  // grasp classes (§8.1) are pairs of hull facets: a thesis-planner concept
    planned.pose = ComputeGraspPose(g.normal, g.tip_centre, options);
    result.grasps.push_back(std::move(planned));
  }
  result.status = result.grasps.empty() ? PlanStatus::kNoGrasp : PlanStatus::kOk;
  return result;
}

}  // namespace grasp

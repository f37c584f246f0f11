#pragma once
// The contact planner's view of the cloud from one candidate, private to
// grasp::planner (contact_planner.cpp; docs/planner.md, "The contact
// planner"): the points of the slab that the gripper's volumes lie in,
// projected into the candidate's frame and binned along its closing axis.
// Eigen only. Not thread-safe per object (Build rewrites it); separate
// objects may be used concurrently.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace grasp::internal {

// The points near one candidate, in a frame at `origin` (q = R_WGᵀ (p − origin)),
// restricted to the slab |q_y| ≤ slab that every gripper volume lies in and to
// q_z ≤ z_max (nothing below the deepest tips): the set S. They are binned
// along x_G (the closing axis): every query of a candidate is a range of x_G
// (the closing box, a plate's column, a patch), so it visits only the bins of
// that range, and whole bins where a bin's bounds decide. Which points share a
// bin, and their order within it, are not part of the contract: a query's
// answer must be a function of S alone (ties broken by the cloud index).
//
// The cloud is kept in cells of a uniform grid, each with the bounding box of
// its points: a cell whose box lies wholly outside the slab or below z_max is
// skipped without projecting its points (the bowl of docs/performance.md: 70
// of its 173 cells projected per candidate on average, 2,341 of its 7,675
// points in S).
class SlabCloud {
 public:
  // The cloud, in cells of about `cell_m` (larger when the cloud's box would
  // need more than about four cells a point), each cell's points in columns (x,
  // y, z each contiguous, for the projection's vector loads).
  SlabCloud(const Eigen::Matrix3Xd& points, double cell_m);

  // Projects the points of S in the frame (R_WG, origin) and bins them along q_x.
  void Build(const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& origin, double slab, double z_max);

  struct Point {
    double x, y, z;
    int index;  // into the cloud
  };

  // Bin b (b < bins()) holds the points at positions [begin(b), end(b)) of point().
  [[nodiscard]] std::size_t bins() const { return bins_; }
  [[nodiscard]] std::size_t size() const { return points_.size(); }
  [[nodiscard]] std::size_t begin(std::size_t b) const { return start_[b]; }
  [[nodiscard]] std::size_t end(std::size_t b) const { return start_[b + 1]; }
  [[nodiscard]] const Point& point(std::size_t k) const { return points_[k]; }
  [[nodiscard]] double lo_x(std::size_t b) const { return lo_x_[b]; }
  [[nodiscard]] double hi_x(std::size_t b) const { return hi_x_[b]; }
  [[nodiscard]] double min_z(std::size_t b) const { return min_z_[b]; }
  // The bin a point at x falls in (x clamped to the binned range). Monotone in
  // x, so every point with x ≤ a lies in a bin ≤ BinOf(a). No branch (Build
  // bins every point with it): t ≤ 0 or NaN gives 0, t ≥ bins − 1 the last bin.
  [[nodiscard]] std::size_t BinOf(double x) const {
    double t = (x - x0_) * inv_width_;
    t = 0.0 < t ? t : 0.0;
    t = last_bin_ < t ? last_bin_ : t;
    return static_cast<std::size_t>(t);  // truncation is the floor for t ≥ 0
  }
  // The grid's occupied cells, and of them how many the last Build projected.
  [[nodiscard]] std::size_t cells() const { return cell_start_.size() - 1; }
  [[nodiscard]] std::size_t projected_cells() const { return projected_cells_; }

 private:
  static constexpr std::size_t kPointsPerBin = 24;
  static constexpr double kMinBin = 5e-4;  // [m]
  static constexpr std::size_t kLanes = 4;
  // Cells are kept whose bounding box, projected, reaches this close to the
  // slab: far above the rounding of the projection for any cloud within a
  // kilometre of the origin (1e-13 m), so no point of S is skipped. [m]
  static constexpr double kCellSlack = 1e-6;
  // The cloud reordered by cell (ascending index within a cell): coordinates and cloud index.
  std::vector<double> px_, py_, pz_;
  std::vector<int> index_;
  // Cell c: positions [cell_start_[c], cell_start_[c + 1]); its box's centre and half extent.
  std::vector<std::size_t> cell_start_;
  std::vector<Eigen::Vector3d> cell_centre_, cell_half_;
  // The projection of the cells read by the last Build, by position.
  std::vector<double> qx_, qy_, qz_;
  std::vector<int> kept_;  // positions of the points of S
  std::vector<Point> points_;
  std::vector<std::size_t> bin_, start_, count_;
  std::vector<double> lo_x_, hi_x_, min_z_;
  std::size_t bins_ = 0;
  std::size_t projected_cells_ = 0;
  double x0_ = 0.0, inv_width_ = 1.0, last_bin_ = 0.0;
};

}  // namespace grasp::internal

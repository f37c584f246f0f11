#pragma once
// Normal estimation on a point cloud, private to grasp::planner (used by the
// antipodal baseline when no normals are given): the patch of a point — its
// k nearest neighbours, at least every point within a radius floor — found
// exactly by ring search in a VoxelGrid (point_grid.hpp), and the direction
// of least variance (PCA) of a patch. A PCA normal has no sign; orienting it
// is the caller's business (the planner uses the hull). Eigen only. A
// PatchSearch keeps scratch state: one per thread.
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "grasp/hull/convex_hull.hpp"
#include "point_grid.hpp"

namespace grasp::internal {

// Neighbours of a PCA normal, the point itself included. 16 is the usual choice
// for scanned surfaces (PCL's and Open3D's examples use 10 to 30): with the
// thesis's ±0.5 mm scan noise on a 2.7k-point block (about 3 mm spacing) the
// patch is about 7 mm across, wide enough to average the noise to a degree or
// two and narrow enough to keep the blended normals within one patch of an edge.
inline constexpr int kNormalNeighbours = 16;

// Smallest radius of a normal's patch. On a dense cloud the 16 nearest points
// can lie closer together than the scan noise is thick (0.2 mm apart at 1M
// points on the block, against ±0.5 mm of noise), and a plane fitted to them
// is noise. A patch is therefore never narrower than 2 mm, the thesis's scale
// of modelling error (§6.2.3, the off-plane allowance): then it holds every
// point within 2 mm (hundreds on a dense cloud). On a cloud of thesis
// density (about 3 mm spacing) the 16 nearest reach farther and decide.
inline constexpr double kMinPatchRadius = 0.002;

/// The patch of a point: its k nearest neighbours (itself included; ties at
/// the k-th distance broken by index), or, when those lie within
/// `min_radius`, every point within `min_radius`.
class PatchSearch {
 public:
  /// `points` and `grid` (built over the same points) must outlive the search.
  PatchSearch(const Eigen::Matrix3Xd& points, const VoxelGrid& grid, int k, double min_radius)
      : points_(points), grid_(grid), k_(k), min_radius_(min_radius) {}

  /// Finds the patch of point i (neighbours()) and returns the squared
  /// distance to its k-th nearest neighbour. Ring search: the cells within
  /// Chebyshev distance R of the query's cell are read, R = 0, 1, …, until the
  /// unread part of the grid lies beyond both the k-th neighbour and the floor.
  double Find(int i);
  [[nodiscard]] const std::vector<int>& neighbours() const { return neighbours_; }

 private:
  const Eigen::Matrix3Xd& points_;
  const VoxelGrid& grid_;
  int k_;
  double min_radius_;
  // Scratch: candidates read so far (squared distance, index), a copy for
  // selection, ties at the k-th distance, the patch found.
  std::vector<double> distances_;
  std::vector<int> indices_;
  std::vector<double> scratch_;
  std::vector<int> ties_;
  std::vector<int> neighbours_;
};

/// Direction of least variance (unit, unsigned) of the points listed in
/// `neighbours`; empty when they are collinear or coincident (the plane is
/// undefined: second eigenvalue at most 1e-12 of the largest).
std::optional<Eigen::Vector3d> PcaNormal(const Eigen::Matrix3Xd& points, const std::vector<int>& neighbours);

// A point's unit outward normal and the distance to its k-th nearest neighbour.
struct PointNormal {
  Eigen::Vector3d normal;
  double knn_radius;
};

// Normals on demand, each computed once: taken from the caller, or estimated
// by PCA of the point's patch (its k nearest neighbours, at least every point
// within kMinPatchRadius) and oriented outward. The k-NN radius is found
// either way. Used by the antipodal baseline and the contact planner. A PCA
// normal has no sign: a point on the hull takes the sign of its facet's
// outward normal when the two agree to within 60° (that is right wherever the
// cloud touches its hull, even on a long, flat or non-convex object whose
// centroid is far off the point's normal line); points off the hull (concave
// parts) fall back to n · (p − c) > 0 with c the solid centroid, exact for
// convex objects and a guess inside concavities. Not thread-safe (a cache).
class NormalField {
 public:
  /// `given`: one normal per column of hull.points, or none (3 x 0) to estimate
  /// them. hull, given and grid must outlive the field.
  NormalField(const ConvexHull& hull, const Eigen::Matrix3Xd& given, const VoxelGrid& grid);

  const PointNormal& At(int i);

 private:
  Eigen::Vector3d UnsignedNormal(int i) const;
  Eigen::Vector3d OrientOutward(int i, const Eigen::Vector3d& n) const;

  const ConvexHull& hull_;
  const Eigen::Matrix3Xd& points_;
  const Eigen::Matrix3Xd& given_;
  PatchSearch patch_;
  std::vector<int> member_facet_;
  std::vector<int> slot_of_point_;   // index into cache_, -1 until computed
  std::deque<PointNormal> cache_;    // a deque: references stay valid as it grows
};

/// Throws InvalidArgumentError ("WHO: normals has 5 columns; expected one per
/// hull point (9), or none to estimate them", or a zero / non-finite normal
/// named by index) unless `normals` is empty or one finite non-zero column per point.
void CheckGivenNormals(const Eigen::Matrix3Xd& normals, Eigen::Index point_count, const char* who);

/// The voxel edge for a NormalField's grid over `hull.points`: about the k-NN
/// radius of a surface with the hull's area sampled by those points, at least
/// the patch floor (the search is exact whatever the edge; this sets its cost).
double NormalGridVoxel(const ConvexHull& hull);

}  // namespace grasp::internal

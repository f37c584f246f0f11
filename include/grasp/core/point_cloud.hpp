#pragma once
// Point clouds.
//
// A point cloud is a 3 x N matrix of points in metres, in the frame named by
// the code that holds it (for the planner: the world frame w, z up, table at
// z = 0; see docs/architecture.md "Frames"). Optional per-point unit normals
// have the same layout. The planner needs nothing but the points: the thesis
// models (ch. 5) carry no normals.
#include <Eigen/Core>
#include <cstddef>
#include <string>

namespace grasp {

struct PointCloud {
  /// Points, one per column, metres.
  Eigen::Matrix3Xd points;
  /// Unit normals, one per column, or empty (0 columns) when the cloud has none.
  Eigen::Matrix3Xd normals;

  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(points.cols()); }
  [[nodiscard]] bool empty() const { return points.cols() == 0; }
  [[nodiscard]] bool has_normals() const { return normals.cols() == points.cols() && points.cols() > 0; }
};

/// Throws DegenerateInputError naming `what` and the first offending column if
/// any coordinate is NaN or infinite.
void CheckFinite(const Eigen::Matrix3Xd& points, const std::string& what);

}  // namespace grasp

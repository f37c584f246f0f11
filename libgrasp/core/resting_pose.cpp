#include "grasp/core/resting_pose.hpp"

#include <fmt/format.h>

#include <cmath>

#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"

namespace grasp {

Eigen::Isometry3d RestingPoseFlat() { return Eigen::Isometry3d::Identity(); }

Eigen::Isometry3d TiltedPose(const TriangleMesh& mesh_O, double roll_rad, double pitch_rad, double yaw_rad,
                             const Eigen::Vector2d& p_WO_xy) {
  if (!std::isfinite(roll_rad) || !std::isfinite(pitch_rad) || !std::isfinite(yaw_rad) || !p_WO_xy.allFinite()) {
    throw InvalidArgumentError(
        fmt::format("TiltedPose: roll {}, pitch {}, yaw {} rad at ({}, {}) m; expected finite "
                    "values",
                    roll_rad, pitch_rad, yaw_rad, p_WO_xy.x(), p_WO_xy.y()));
  }
  if (mesh_O.vertices.cols() == 0) throw InvalidArgumentError("TiltedPose: mesh has no vertices");
  if (!mesh_O.vertices.allFinite()) throw InvalidArgumentError("TiltedPose: mesh has non-finite vertices");
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = RotationFromRpy(Eigen::Vector3d(roll_rad, pitch_rad, yaw_rad));
  // The rotated vertices' lowest z, before any translation.
  const double lowest = (X_WO.linear().row(2) * mesh_O.vertices).minCoeff();
  X_WO.translation() << p_WO_xy.x(), p_WO_xy.y(), -lowest;
  return X_WO;
}

}  // namespace grasp

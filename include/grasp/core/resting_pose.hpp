#pragma once
// Poses of an object resting on the table, X_WO (object frame o in world w).
//
// The world frame w has z up with the table top at z = 0 (docs/architecture.md).
// A thesis object (grasp/core/thesis_objects.hpp) lies flat when its frame
// coincides with w, so RestingPoseFlat is the identity. On the thesis
// playfield (§3.1) obstacles prop objects up at an angle; TiltedPose models
// that: it rotates the object by roll-pitch-yaw and then lifts it so that its
// lowest vertex just touches the table. (Such a pose is held by the obstacle,
// not by the table alone; the simulator's physics finds truly stable ones.)
//
// Angles follow the roll-pitch-yaw convention of grasp/core/geometry.hpp:
// R_WO = Rz(yaw) * Ry(pitch) * Rx(roll), roll about w's x axis first, then
// pitch about y, then yaw about z.
//
//   const Eigen::Isometry3d X_WO = grasp::TiltedPose(mesh_O, 25 * kDeg, 10 * kDeg, 30 * kDeg);
//   const grasp::TriangleMesh mesh_W = grasp::TransformMesh(X_WO, mesh_O);
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grasp/core/mesh.hpp"

namespace grasp {

/// X_WO of an object lying flat at the world origin: the identity.
Eigen::Isometry3d RestingPoseFlat();

/// X_WO with rotation RotationFromRpy({roll, pitch, yaw}) and translation
/// (p_WO_xy.x, p_WO_xy.y, dz), where dz puts the lowest vertex of the rotated
/// mesh at z = 0. `mesh_O` is the object in its own frame. Throws
/// InvalidArgumentError for non-finite angles or position, or a mesh without
/// vertices.
Eigen::Isometry3d TiltedPose(const TriangleMesh& mesh_O, double roll_rad, double pitch_rad, double yaw_rad,
                             const Eigen::Vector2d& p_WO_xy = Eigen::Vector2d::Zero());

}  // namespace grasp

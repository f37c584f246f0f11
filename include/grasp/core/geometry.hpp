#pragma once
// Rigid-transform vocabulary shared by every module (thesis §4.2): the one
// check of "is this a rigid transform", the one roll-pitch-yaw convention,
// and poses from a translation and those angles.
//
// Roll-pitch-yaw. Angles (r_x, r_y, r_z) [rad] about the FIXED axes x, y, z
// of the parent frame, applied in that order — roll about x first, then pitch
// about y, then yaw about z:
//
//   R = Rz(r_z) · Ry(r_y) · Rx(r_x)
//
// (equivalently: yaw, pitch, roll about the moving axes). It is the
// convention of Willson's Tsai reference code (apply_RPY_transform) that the
// thesis ran, of the CRS controller's (x, y, z, yaw, pitch, roll) positions
// read as in docs/hardware.md, of every `*_rpy_rad` key of the YAML files and
// of the `R_rpy_rad` of calibration files. Table 5-1 prints its angle
// triples yaw first: (yaw, pitch, roll) → RotationFromRpy({roll, pitch, yaw}).
//
//   const Eigen::Isometry3d X_BT = grasp::PoseFromXyzRpy({0.43, 0.0, 0.316}, {0.0, M_PI / 2, 0.0});
//   grasp::CheckRigidTransform(X_BT, "start pose");   // throws InvalidArgumentError naming it if not rigid
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace grasp {

/// R = Rz(rz) · Ry(ry) · Rx(rx) (see the overview), written out as one
/// matrix: a template so that the calibration's optimisers
/// (camera/tsai_model.hpp) differentiate through it.
template <typename T>
Eigen::Matrix<T, 3, 3> RotationFromRpy(const T& rx, const T& ry, const T& rz) {
  using std::cos;
  using std::sin;
  const T sa = sin(rx), ca = cos(rx), sb = sin(ry), cb = cos(ry), sg = sin(rz), cg = cos(rz);
  Eigen::Matrix<T, 3, 3> R;
  R << cb * cg, cg * sa * sb - ca * sg, sa * sg + ca * cg * sb,  //
      cb * sg, sa * sb * sg + ca * cg, ca * sb * sg - cg * sa,   //
      -sb, cb * sa, ca * cb;
  return R;
}

/// The same from (r_x, r_y, r_z) as one vector [rad], composed as three
/// Eigen::AngleAxisd rotations; agrees with the template to rounding (≤ 1 ulp
/// per entry). The poses of the workcell (Table 5-1, (4-1 … 4-4), resting
/// poses) use this one, the camera model's files and optimisers the template.
Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy_rad);

/// (r_x, r_y, r_z) [rad] with RotationFromRpy(result) = R (Willson's
/// solve_RPY_transform, after Paul): r_y in [−π/2, π/2], r_x and r_z in
/// (−π, π]; at r_y = ±π/2 (gimbal lock) only r_x ∓ r_z is determined and the
/// split returned is arbitrary (the rotation is still reproduced).
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R);

/// X with translation xyz_m [m] and rotation RotationFromRpy(rpy_rad).
Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz_m, const Eigen::Vector3d& rpy_rad);

/// How far a rotation may be from orthonormal with det +1 and still count as
/// one: max |R Rᵀ − I|_ij and |det R − 1| ≤ 1e-6. A rotation stored with
/// 7 or more significant digits (every file libgrasp writes stores 17) passes;
/// a typo, a scaled or a sheared matrix does not.
inline constexpr double kRigidTransformTolerance = 1e-6;

/// True if X is finite, its rotation is orthonormal with det +1 within
/// `tolerance` and its last row is (0 0 0 1).
bool IsRigidTransform(const Eigen::Isometry3d& X, double tolerance = kRigidTransformTolerance);
bool IsRotation(const Eigen::Matrix3d& R, double tolerance = kRigidTransformTolerance);

/// Throws InvalidArgumentError "<what>: …" saying which of the conditions of
/// IsRigidTransform fails and by how much.
void CheckRigidTransform(const Eigen::Isometry3d& X, const char* what,
                         double tolerance = kRigidTransformTolerance);
/// The same for a rotation matrix alone.
void CheckRotation(const Eigen::Matrix3d& R, const char* what, double tolerance = kRigidTransformTolerance);

}  // namespace grasp

#pragma once
// The offset between the object frame o and the perfect-pose frame p
// (thesis §7.3.1–7.3.2, (7-1 … 7-9), §7.7).
//
// The thesis forms H_p^o = o · p⁻¹ (7-3 … 7-5) from the two poses in the
// pose camera's frame and reads the angles of H by (7-6 … 7-8):
//   θ_y = −asin(H₃₁),  θ_x = atan2(H₃₂ / cos θ_y, H₃₃ / cos θ_y),
//   θ_z = atan2(H₂₁ / cos θ_y, H₁₁ / cos θ_y),
// the Z-Y-X (yaw-pitch-roll) angles of R = Rz(θ_z) Ry(θ_y) Rx(θ_x); (7-9) is
// the second solution θ_y' = π + asin(H₃₁) (ours normalises it to (−π, π]).
// o · p⁻¹ is the offset expressed in the camera's frame: the same grasp error
// reads differently for a camera placed elsewhere. The frame-free offset is
// X_po = p⁻¹ · o, the object in the perfect-pose frame; ThesisPoseOffset gives
// (7-5)'s, PoseOffsetInPerfectFrame ours, both through the same angle
// reading.
//
// §7.7: the block is symmetric about its three mid-planes, so o and o·Rx(π),
// o·Ry(π), o·Rz(π) (in o's own axes, about its centre) are the same block.
// FoldBoxSymmetry picks among them the one closest in rotation to p, so that
// every angle lies well inside (−π, π) and a half-turn is not an error. The
// object frame's origin is the object's centre (§7.7): give the poses of that
// frame, not of a corner target (the thesis's ID17) — see
// grasp/evaluation/target_model.hpp's `centre_O`.
//
//   Eigen::Isometry3d o = grasp::FoldBoxSymmetry(X_CO_centre, X_CP);
//   grasp::PoseOffset off = grasp::PoseOffsetInPerfectFrame(o, X_CP);
//   // off.translation_m, off.angles_rad = (θx, θy, θz)
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace grasp {

/// (7-6 … 7-8): (θ_x, θ_y, θ_z) of a rotation, R = Rz(θ_z) Ry(θ_y) Rx(θ_x), θ_y in [−π/2, π/2]. [rad]
Eigen::Vector3d OffsetAngles(const Eigen::Matrix3d& H);
/// (7-9): the second set, θ_y' = π + asin(H₃₁) and its θ_x', θ_z', each normalised to (−π, π]. [rad]
Eigen::Vector3d OffsetAnglesSecondSolution(const Eigen::Matrix3d& H);

struct PoseOffset {
  /// The offset transform: o · p⁻¹ (ThesisPoseOffset) or p⁻¹ · o (PoseOffsetInPerfectFrame).
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  /// H's translation. [m]
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  /// (7-6 … 7-8) of H's rotation: (θ_x, θ_y, θ_z) (7-2). [rad]
  Eigen::Vector3d angles_rad = Eigen::Vector3d::Zero();
  /// The angle of H's rotation (axis-angle). [rad]
  double rotation_angle_rad = 0.0;
};

/// (7-3 … 7-8) as the thesis writes them: H = o · p⁻¹, o and p the object and perfect-pose frames in one frame
/// (the pose camera's).
PoseOffset ThesisPoseOffset(const Eigen::Isometry3d& o, const Eigen::Isometry3d& p);
/// Ours: H = p⁻¹ · o, the object in the perfect-pose frame (independent of the frame o and p are given in).
PoseOffset PoseOffsetInPerfectFrame(const Eigen::Isometry3d& o, const Eigen::Isometry3d& p);

/// §7.7: among o, o·Rx(π), o·Ry(π), o·Rz(π) the one whose rotation is closest to p's (smallest angle of
/// p⁻¹·o·S); o's origin is kept (it is the centre).
Eigen::Isometry3d FoldBoxSymmetry(const Eigen::Isometry3d& o, const Eigen::Isometry3d& p);

}  // namespace grasp

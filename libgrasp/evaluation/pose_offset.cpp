#include "grasp/evaluation/pose_offset.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace grasp {
namespace {

/// cos θ_y below which (7-7, 7-8) read only noise (gimbal lock): θ_z is set to 0 and θ_x read from the rest.
constexpr double kGimbalCos = 1e-9;

/// The angle in (−π, π].
double Wrap(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

double RotationAngle(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(Eigen::Quaterniond(R).normalized()).angle(); }

PoseOffset Offset(const Eigen::Isometry3d& H) {
  PoseOffset out;
  out.H = H;
  out.translation_m = H.translation();
  out.angles_rad = OffsetAngles(H.linear());
  out.rotation_angle_rad = RotationAngle(H.linear());
  return out;
}

}  // namespace

Eigen::Vector3d OffsetAngles(const Eigen::Matrix3d& H) {
  // (7-6): θ_y = −asin(H₃₁), taken as atan2(−H₃₁, cos θ_y) with cos θ_y = |(H₁₁, H₂₁)| ≥ 0 — the same angle in
  // [−π/2, π/2] for a rotation, without asin's loss of precision near ±1.
  const double c = std::hypot(H(0, 0), H(1, 0));
  const double theta_y = std::atan2(-H(2, 0), c);
  if (c < kGimbalCos) {
    // Gimbal lock: only θ_x − θ_z (θ_y = π/2) or θ_x + θ_z (θ_y = −π/2) is defined; (7-7, 7-8) would divide
    // zeros. θ_z = 0; then H₁₂ = sin θ_y sin θ_x, H₂₂ = cos θ_x.
    const double sy = theta_y > 0.0 ? 1.0 : -1.0;
    return {std::atan2(sy * H(0, 1), H(1, 1)), theta_y, 0.0};
  }
  // (7-7, 7-8): the division by cos θ_y > 0 does not change atan2.
  return {std::atan2(H(2, 1), H(2, 2)), theta_y, std::atan2(H(1, 0), H(0, 0))};
}

Eigen::Vector3d OffsetAnglesSecondSolution(const Eigen::Matrix3d& H) {
  const Eigen::Vector3d first = OffsetAngles(H);
  const double c = std::hypot(H(0, 0), H(1, 0));
  if (c < kGimbalCos) return first;  // θ_y' = π − (±π/2) = ±π/2: the same set
  // (7-9): θ_y' = π + asin(H₃₁) = π − θ_y, so cos θ_y' = −cos θ_y and (7-7, 7-8) flip both atan2 arguments.
  return {Wrap(std::atan2(-H(2, 1), -H(2, 2))), Wrap(std::numbers::pi - first.y()),
          Wrap(std::atan2(-H(1, 0), -H(0, 0)))};
}

PoseOffset ThesisPoseOffset(const Eigen::Isometry3d& o, const Eigen::Isometry3d& p) { return Offset(o * p.inverse()); }

PoseOffset PoseOffsetInPerfectFrame(const Eigen::Isometry3d& o, const Eigen::Isometry3d& p) {
  return Offset(p.inverse() * o);
}

Eigen::Isometry3d FoldBoxSymmetry(const Eigen::Isometry3d& o, const Eigen::Isometry3d& p) {
  // The proper symmetries of a box about its centre: the identity and the half-turns about its three axes.
  const std::array<Eigen::Matrix3d, 4> symmetries{
      Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal().toDenseMatrix(),
      Eigen::Vector3d(-1.0, 1.0, -1.0).asDiagonal().toDenseMatrix(),
      Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal().toDenseMatrix()};
  const Eigen::Matrix3d R_po = p.linear().transpose() * o.linear();
  Eigen::Isometry3d best = o;
  double best_angle = RotationAngle(R_po);
  for (std::size_t k = 1; k < symmetries.size(); ++k) {
    const double angle = RotationAngle(R_po * symmetries[k]);
    if (angle < best_angle) {
      best_angle = angle;
      best.linear() = o.linear() * symmetries[k];
    }
  }
  return best;
}

}  // namespace grasp

#pragma once
// Synthetic pose-camera data for the pose tests and bench_pose, without the
// simulator: a Tsai camera equal to grasp::sim's SimPoseCamera() (648 × 488,
// f = 25 mm, κ1 = 300 /m², centre (321.4, 246.7), Dragonfly2 sensor; see
// libgrasp/sim/views.cpp) and block poses about 0.6 m away showing the top
// 85 × 57 face (targets 16 … 20) and the +x end face (26, 27): seven targets
// off one plane, projected exactly through the camera (optionally with
// Gaussian pixel noise).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "grasp/camera/sensor.hpp"
#include "grasp/camera/tsai_camera.hpp"
#include "grasp/core/random.hpp"
#include "grasp/evaluation/pose_estimation.hpp"
#include "grasp/evaluation/target_model.hpp"

namespace grasp::testing {

/// The sim pose camera's intrinsics, at a pose in the world that is not the identity (so a method that mixed up
/// the camera frame and the world frame would fail).
inline TsaiCamera PoseTestCamera() {
  TsaiCamera camera = NominalCamera(Dragonfly2Icx424Sensor(), kPoseCameraLensFocalLengthM);
  camera.kappa1_per_m2 = 300.0;
  camera.cx_px = 321.4;
  camera.cy_px = 246.7;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -1.0, 0.5).normalized()).toRotationMatrix();
  X_WC.translation() = Eigen::Vector3d(-0.4, 0.25, 0.3);
  camera.SetPoseInWorld(X_WC);
  return camera;
}

/// Ids of the targets on the top face (z = 40 mm) and on the +x end face.
inline std::vector<int> TopFaceIds() { return {16, 17, 18, 19, 20}; }
inline std::vector<int> EndFaceIds() { return {26, 27}; }
inline std::vector<int> TwoFaceIds() { return {16, 17, 18, 19, 20, 26, 27}; }

/// The matches of `ids` for the block at X_CO (frame c of `camera`), pixel noise σ = sigma_px per axis, or nullopt
/// when a target faces away (tilt over 70°) or falls within 20 px of the image border.
inline std::optional<std::vector<PointMatch>> ProjectTargets(const TsaiCamera& camera, const Eigen::Isometry3d& X_CO,
                                                             const std::vector<int>& ids, double sigma_px = 0.0,
                                                             Rng* rng = nullptr) {
  const TargetModel model = ThesisBlockTargetModel();
  const Eigen::Isometry3d X_WO = camera.X_WC() * X_CO;
  std::vector<PointMatch> out;
  for (const int id : ids) {
    const RingTargetSpec* t = model.Find(id);
    if (t == nullptr) return std::nullopt;
    const Eigen::Vector3d p_C = X_CO * t->centre_O;
    const Eigen::Vector3d n_C = X_CO.linear() * t->normal_O;
    if (!(n_C.dot(-p_C.normalized()) > std::cos(70.0 * std::numbers::pi / 180.0))) return std::nullopt;
    const std::optional<Eigen::Vector2d> px = camera.Project(X_WO * t->centre_O);
    if (!px) return std::nullopt;
    constexpr double kMargin = 20.0;
    if (px->x() < kMargin || px->y() < kMargin || px->x() > camera.sensor.width_px - 1 - kMargin ||
        px->y() > camera.sensor.height_px - 1 - kMargin) {
      return std::nullopt;
    }
    Eigen::Vector2d pixel = *px;
    if (sigma_px > 0.0 && rng != nullptr) pixel += Eigen::Vector2d(rng->Normal(0.0, sigma_px), rng->Normal(0.0, sigma_px));
    out.push_back(PointMatch{id, t->centre_O, pixel});
  }
  return out;
}

/// A random pose of the block, its centre about 0.6 m in front of the camera, in which all TwoFaceIds() targets
/// are seen: the top face and the +x end face turned about 40° and 50° from the line of sight, then a random
/// rotation of up to 20° and a shift of up to ±15 mm sideways and ±50 mm in depth.
inline Eigen::Isometry3d RandomTwoFacePose(const TsaiCamera& camera, Rng& rng) {
  const Eigen::Vector3d centre_O = ThesisBlockCentre();
  for (;;) {
    const Eigen::Matrix3d base = Eigen::AngleAxisd(40.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Vector3d axis = Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const double angle = rng.Uniform(0.0, 20.0 * std::numbers::pi / 180.0);
    Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
    X_CO.linear() = Eigen::AngleAxisd(angle, axis) * base;
    const Eigen::Vector3d c(rng.Uniform(-0.015, 0.015), rng.Uniform(-0.015, 0.015), rng.Uniform(0.55, 0.65));
    X_CO.translation() = c - X_CO.linear() * centre_O;
    if (ProjectTargets(camera, X_CO, TwoFaceIds())) return X_CO;
  }
}

/// The angle of R_a⁻¹ R_b. [rad]
inline double RotationErrorRad(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(Eigen::Quaterniond(a.linear().transpose() * b.linear()).normalized()).angle();
}
/// Distance between where a and b put the block's centre (§7.7's origin). [m]
inline double CentreErrorM(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Vector3d centre_O = ThesisBlockCentre();
  return (a * centre_O - b * centre_O).norm();
}

}  // namespace grasp::testing

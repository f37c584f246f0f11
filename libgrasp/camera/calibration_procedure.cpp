#include "grasp/camera/calibration_procedure.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"

namespace grasp {

double YawOfTargetInWorld(const Eigen::Matrix3d& R_CT, const Eigen::Matrix3d& R_CW_nominal) {
  const Eigen::Matrix3d R_WT = R_CW_nominal.transpose() * R_CT;
  // The rotation about z closest (Frobenius) to R_WT maximises
  // cos θ (R00 + R11) + sin θ (R10 − R01).
  return std::atan2(R_WT(1, 0) - R_WT(0, 1), R_WT(0, 0) + R_WT(1, 1));
}

WorldFrameCalibration CalibrateInWorldFrame(std::span<const Correspondence> points_T, const TsaiCamera& initial,
                                            const Eigen::Matrix3d& R_CW_nominal, const Eigen::Vector3d& p_WTo,
                                            const CalibrationOptions& options) {
  if (!p_WTo.allFinite() || std::abs(p_WTo.z()) > options.max_plane_offset_m) {
    throw InvalidArgumentError(
        fmt::format("CalibrateInWorldFrame: target origin ({}, {}, {}) must be finite and on the table plane z_w = 0",
                    p_WTo.x(), p_WTo.y(), p_WTo.z()));
  }
  if (!IsRotation(R_CW_nominal)) {
    throw InvalidArgumentError("CalibrateInWorldFrame: the nominal camera orientation is not a rotation");
  }
  WorldFrameCalibration out;
  out.temporary = CalibrateCoplanarTsai(points_T, initial, options);
  out.yaw_rad = YawOfTargetInWorld(out.temporary.camera.R_CW, R_CW_nominal);
  out.X_WT = Eigen::Isometry3d::Identity();
  out.X_WT.linear() = Eigen::AngleAxisd(out.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.X_WT.translation() = p_WTo;
  out.points_W.reserve(points_T.size());
  for (const auto& p : points_T) {
    Correspondence q = p;
    q.p_W = out.X_WT * p.p_W;  // a rotation about Z_w keeps the dots on z_w = 0
    q.p_W.z() = 0.0;           // exactly, not to rounding
    out.points_W.push_back(q);
  }
  out.world = CalibrateCoplanarTsai(out.points_W, initial, options);
  return out;
}

LabelResolution ResolveGridLabels(const GridDetection& detection, const DotGridOptions& grid,
                                  const Eigen::Isometry3d& X_WT, const TsaiCamera& predicted_camera) {
  if (!detection.ok() || detection.correspondences.empty()) {
    throw InvalidArgumentError("ResolveGridLabels: the detection found no grid");
  }
  const bool square = grid.rows == grid.cols;
  const int turns = square ? 4 : 2;
  double best = std::numeric_limits<double>::infinity(), second = std::numeric_limits<double>::infinity();
  LabelResolution out;
  for (int t = 0; t < turns; ++t) {
    const int q = square ? t : 2 * t;  // quarter turns
    std::vector<Correspondence> labelled;
    double sse = 0.0;
    for (std::size_t k = 0; k < detection.indices.size(); ++k) {
      int r = detection.indices[k].row, c = detection.indices[k].col;
      if (square) {
        for (int s = 0; s < q; ++s) {  // a quarter turn of the labels: (r, c) → (c, n − 1 − r)
          const int nr = c, nc = grid.rows - 1 - r;
          r = nr;
          c = nc;
        }
      } else if (q == 2) {  // a half turn: (r, c) → (rows − 1 − r, cols − 1 − c)
        r = grid.rows - 1 - r;
        c = grid.cols - 1 - c;
      }
      Correspondence corr;
      corr.pixel = detection.correspondences[k].pixel;
      corr.p_W = X_WT * DotPosition(grid, r, c);
      const auto predicted = predicted_camera.Project(corr.p_W);
      sse += predicted ? (*predicted - corr.pixel).squaredNorm() : 1e12;
      labelled.push_back(corr);
    }
    const double rms = std::sqrt(sse / static_cast<double>(labelled.size()));
    if (rms < best) {
      second = best;
      best = rms;
      out.correspondences = std::move(labelled);
      out.quarter_turns = q;
    } else if (rms < second) {
      second = rms;
    }
  }
  out.rms_px = best;
  out.runner_up_rms_px = second;
  return out;
}

Eigen::Isometry3d VerticalPlaneFrame(double x_plane_m, double y0_m, double z0_m) {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitY();  // x_P along +Y_w
  R.col(1) = Eigen::Vector3d::UnitZ();  // y_P along +Z_w: height
  R.col(2) = Eigen::Vector3d::UnitX();  // z_P = x_P × y_P = +X_w
  X_WP.linear() = R;
  X_WP.translation() = Eigen::Vector3d(x_plane_m, y0_m, z0_m);
  return X_WP;
}

TsaiCamera LaserPlaneCalibration::CameraInWorld() const {
  TsaiCamera camera = camera_P;
  // p_C = R_CP p_P + T_CP with p_P = X_PW p_W.
  const Eigen::Isometry3d X_CW = camera_P.X_CW() * X_WP.inverse();
  camera.R_CW = X_CW.linear();
  camera.T_CW = X_CW.translation();
  return camera;
}

std::optional<Eigen::Vector2d> LaserPlaneCalibration::PixelToPlane(const Eigen::Vector2d& pixel) const {
  const auto p_P = camera_P.IntersectPixelRayWithPlaneZ(pixel, 0.0);
  if (!p_P) return std::nullopt;
  const Eigen::Vector3d p_W = X_WP * *p_P;
  return Eigen::Vector2d(p_W.y(), p_W.z());
}

std::optional<Eigen::Vector3d> LaserPlaneCalibration::PixelToWorld(const Eigen::Vector2d& pixel,
                                                                   const Eigen::Vector3d& displacement_W) const {
  const auto p_P = camera_P.IntersectPixelRayWithPlaneZ(pixel, 0.0);
  if (!p_P) return std::nullopt;
  return Eigen::Vector3d(X_WP * *p_P + displacement_W);
}

LaserPlaneCalibration CalibrateLaserPlane(std::span<const Correspondence> points_P, const TsaiCamera& initial,
                                          const Eigen::Isometry3d& X_WP, const CalibrationOptions& options) {
  if (!IsRigidTransform(X_WP)) {
    throw InvalidArgumentError("CalibrateLaserPlane: X_WP is not a rigid transform");
  }
  LaserPlaneCalibration out;
  out.X_WP = X_WP;
  out.camera_P = CalibrateCoplanarTsai(points_P, initial, options).camera;
  return out;
}

}  // namespace grasp

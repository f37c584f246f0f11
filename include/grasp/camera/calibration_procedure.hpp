#pragma once
// The calibration procedure of thesis §4.4: one calibration per viewpoint.
//
// 1. First overhead view, target frame → world (Figure 4-10). The target is
//    laid on the table with its rows roughly along X_w and Y_w; since that is
//    never exact, the camera is first calibrated in the target's temporary
//    frame t. The rotation about Z_w between t and w then follows from the
//    camera's calibrated orientation in t and its orientation in w known from
//    the robot (X_WC = X_W_Rb X_Rb_R X_RC, frames.hpp): R_WT = R_WC R_CT,
//    reduced to its rotation about z. The dots are rotated into w by it and
//    the camera recalibrated in w (CalibrateInWorldFrame).
// 2. Slanted viewpoints: the target does not move, so its dots' world
//    coordinates are known from step 1; each viewpoint is calibrated on its
//    own. A square grid's labels may come out a quarter turn off in a
//    slanted view; ResolveGridLabels picks, among the grid's symmetric
//    labellings, the one the robot's predicted camera agrees with.
// 3. The laser: the target stands in the laser plane (Figure 4-11), a
//    vertical plane x_w = const. Calibrated in the plane's frame P
//    (x_P = Y_w, y_P = Z_w, z_P = X_w), a laser pixel maps straight to
//    (y_w, z_w) — image y to height — by meeting its ray with the plane
//    (LaserPlaneCalibration::PixelToPlane).
// 4. The initial high overhead view and the pose camera are calibrated like
//    any other viewpoint (CalibrateCoplanarTsai).
//
// An overhead view looks straight down at the table, the degenerate case
// under (4-38): give CalibrationOptions::known_f_m (from a tilted view of the
// same camera) or tilt the target.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <vector>

#include "grasp/camera/calibration.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "grasp/camera/tsai_camera.hpp"

namespace grasp {

/// The angle θ of the rotation about z closest to R_WT = R_CWᵀ R_CT, from the
/// camera's calibrated orientation in t (R_CT) and its nominal one in w (R_CW). [rad]
double YawOfTargetInWorld(const Eigen::Matrix3d& R_CT, const Eigen::Matrix3d& R_CW_nominal);

struct WorldFrameCalibration {
  double yaw_rad = 0.0;                                    ///< rotation about Z_w from t to w
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  ///< the target frame in w
  CalibrationResult temporary;                             ///< the calibration in t
  CalibrationResult world;                                 ///< the recalibration in w
  std::vector<Correspondence> points_W;                    ///< the dots in w
};

/// §4.4 step 1. `points_T` are in the target frame t; `R_CW_nominal` is the
/// camera's orientation from the robot; `p_WTo` the target origin in w (the
/// thesis treats the two frames as sharing their origin: zero).
WorldFrameCalibration CalibrateInWorldFrame(std::span<const Correspondence> points_T, const TsaiCamera& initial,
                                            const Eigen::Matrix3d& R_CW_nominal,
                                            const Eigen::Vector3d& p_WTo = Eigen::Vector3d::Zero(),
                                            const CalibrationOptions& options = {});

struct LabelResolution {
  std::vector<Correspondence> correspondences;  ///< the detection's pixels with world points
  int quarter_turns = 0;                        ///< how far the detector's labels were turned (0–3)
  double rms_px = 0.0;                          ///< RMS distance predicted ↔ detected for the chosen labels
  double runner_up_rms_px = 0.0;                ///< the same for the next best labelling
};

/// §4.4 step 2: the labelling of `detection` (a square grid: 4 quarter turns;
/// otherwise 2 half turns) whose world points X_WT · p_T the predicted camera
/// (extrinsics in w) projects closest to the detected pixels.
LabelResolution ResolveGridLabels(const GridDetection& detection, const DotGridOptions& grid,
                                  const Eigen::Isometry3d& X_WT, const TsaiCamera& predicted_camera);

/// The frame P of a target standing in the vertical plane x_w = x_plane_m,
/// Figure 4-11: origin (x_plane_m, y0, z0), x_P = +Y_w, y_P = +Z_w, z_P = +X_w.
Eigen::Isometry3d VerticalPlaneFrame(double x_plane_m, double y0_m = 0.0, double z0_m = 0.0);

struct LaserPlaneCalibration {
  TsaiCamera camera_P;                                     ///< extrinsics relative to P
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  ///< the laser (target) plane in w

  /// The camera with its extrinsics in w.
  [[nodiscard]] TsaiCamera CameraInWorld() const;
  /// (y_w, z_w) of the laser-plane point imaged at `pixel` — image y to height,
  /// §5.3.2 step 4 — or nullopt if the ray misses the plane. [m]
  [[nodiscard]] std::optional<Eigen::Vector2d> PixelToPlane(const Eigen::Vector2d& pixel) const;
  /// The same point in w, with the plane moved by `displacement_W` (the scan
  /// moves camera and laser together, (5-7)). [m]
  [[nodiscard]] std::optional<Eigen::Vector3d> PixelToWorld(
      const Eigen::Vector2d& pixel, const Eigen::Vector3d& displacement_W = Eigen::Vector3d::Zero()) const;
};

/// §4.4 step 3: calibrate with `points_P` in the plane frame P (z_P = 0).
LaserPlaneCalibration CalibrateLaserPlane(std::span<const Correspondence> points_P, const TsaiCamera& initial,
                                          const Eigen::Isometry3d& X_WP, const CalibrationOptions& options = {});

}  // namespace grasp

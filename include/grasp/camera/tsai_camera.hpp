#pragma once
// A calibrated camera: Tsai's 11-parameter model (thesis §4.3.1–4.3.2).
//
// The five intrinsic parameters f, κ1, s_x, C_x, C_y and the six extrinsic
// ones — the rotation R (three angles R_x, R_y, R_z) and the translation T —
// together with the fixed sensor constants N_cx, N_fx, d_x, d_y
// (sensor.hpp). The extrinsics map world to camera coordinates,
// p_C = R_CW p_W + T_CW (4-5), so the camera's pose in the world is
// X_WC = X_CW⁻¹ (X_WC() below). The camera frame c has z along the optical
// axis (into the scene), x along increasing image columns and y along
// increasing rows.
//
// Forward: Project(p_W) → pixel, through (4-5 … 4-17), solving the radial
// cubic exactly (tsai_model.hpp). Backward: PixelToUndistortedSensor undoes
// (4-22, 4-23) and (4-10 … 4-14); PixelRay gives the back-projected ray of a
// pixel in the world frame; IntersectPixelRayWithPlaneZ meets that ray with
// the plane z_w = const (the table, or a beam end height in carving).
//
//   TsaiCamera camera = …;                      // from CalibrateCoplanarTsai or a file
//   std::optional<Eigen::Vector2d> px = camera.Project(p_W);
//   std::optional<Eigen::Vector3d> p = camera.IntersectPixelRayWithPlaneZ(*px, 0.0);
//
// Units: metres, radians, pixels; κ1 in 1/m².
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "grasp/camera/sensor.hpp"
#include "grasp/core/geometry.hpp"  // RotationFromRpy, RpyFromRotation (the R_rpy_rad convention)

namespace grasp {

/// A ray in the world frame: points p_WO + t · direction_W for t ≥ 0.
struct Ray {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();      ///< the camera's optical centre in w [m]
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitZ();  ///< unit direction in w
};

struct TsaiCamera {
  /// Fixed sensor constants N_cx, N_fx, d_x, d_y (§4.3.2, 4-15 … 4-17).
  SensorConstants sensor;
  /// f: effective focal length (4-8, 4-9). [m]
  double f_m = 8.0e-3;
  /// κ1: first radial distortion coefficient, X_u = X_d (1 + κ1 r²) (4-10 … 4-14). [1/m²]
  double kappa1_per_m2 = 0.0;
  /// s_x: horizontal uncertainty scale factor (4-15). []
  double sx = 1.0;
  /// C_x: image centre column (4-15). [px]
  double cx_px = 323.5;
  /// C_y: image centre row (4-16). [px]
  double cy_px = 243.5;
  /// R: rotation world → camera, rows r1 … r9 (4-6). p_C = R_CW p_W + T_CW (4-5).
  Eigen::Matrix3d R_CW = Eigen::Matrix3d::Identity();
  /// T: translation world → camera, (T_x, T_y, T_z) (4-7). [m]
  Eigen::Vector3d T_CW = Eigen::Vector3d(0.0, 0.0, 0.5);

  /// The world frame's pose in the camera frame, [R | T].
  [[nodiscard]] Eigen::Isometry3d X_CW() const;
  /// The camera frame's pose in the world frame, X_CW⁻¹.
  [[nodiscard]] Eigen::Isometry3d X_WC() const;
  /// Sets R_CW and T_CW from the camera's pose in the world.
  void SetPoseInWorld(const Eigen::Isometry3d& X_WC);
  /// f / d_y: the focal length in pixels along Y (along X it is s_x f / d'_x). [px]
  [[nodiscard]] double FocalLengthYPx() const { return f_m / sensor.dy_m; }
  [[nodiscard]] double FocalLengthXPx() const { return sx * f_m / sensor.EffectiveDxM(); }

  /// (4-5): camera coordinates of a world point.
  [[nodiscard]] Eigen::Vector3d WorldToCamera(const Eigen::Vector3d& p_W) const { return R_CW * p_W + T_CW; }
  /// Pixel (X_f, Y_f) of a world point (4-5 … 4-17), or nullopt if the point
  /// is not in front of the camera or lies beyond the distortion fold.
  [[nodiscard]] std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_W) const;
  /// Project for every column; columns without an image are NaN.
  [[nodiscard]] Eigen::Matrix2Xd ProjectMany(const Eigen::Matrix3Xd& p_W) const;
  /// Pixel of an undistorted sensor-plane point (used to draw the ideal image).
  [[nodiscard]] std::optional<Eigen::Vector2d> UndistortedSensorToPixel(const Eigen::Vector2d& p_u) const;

  /// (4-22, 4-23) then (4-10 … 4-14): the undistorted sensor point [m] of a pixel.
  [[nodiscard]] Eigen::Vector2d PixelToUndistortedSensor(const Eigen::Vector2d& pixel) const;
  /// The pixel with the distortion removed: where an ideal pinhole camera with
  /// the same f, s_x, C_x, C_y would have imaged the point. [px]
  [[nodiscard]] Eigen::Vector2d UndistortPixel(const Eigen::Vector2d& pixel) const;
  /// The inverse of UndistortPixel (nullopt beyond the distortion fold). [px]
  [[nodiscard]] std::optional<Eigen::Vector2d> DistortPixel(const Eigen::Vector2d& undistorted_pixel) const;
  /// The back-projected ray of a pixel, in the world frame.
  [[nodiscard]] Ray PixelRay(const Eigen::Vector2d& pixel) const;
  /// The point where the pixel's ray meets the plane z_w = z_w_m, or nullopt
  /// if the ray is parallel to the plane or meets it behind the camera.
  [[nodiscard]] std::optional<Eigen::Vector3d> IntersectPixelRayWithPlaneZ(const Eigen::Vector2d& pixel,
                                                                           double z_w_m) const;

  /// Willson's roll-pitch-yaw angles (R_x, R_y, R_z) of R_CW, R = Rz Ry Rx. [rad]
  [[nodiscard]] Eigen::Vector3d RpyAngles() const;
};

/// Throws InvalidArgumentError naming the field if a parameter is not finite,
/// f or s_x is not positive, or R_CW is not a rotation (orthonormal within
/// 1e-6, determinant +1).
void ValidateTsaiCamera(const TsaiCamera& camera);

/// A nominal (uncalibrated) camera with the given sensor and focal length:
/// κ1 = 0, s_x = 1, image centre at the middle of the image, identity pose.
TsaiCamera NominalCamera(const SensorConstants& sensor, double f_m);

}  // namespace grasp

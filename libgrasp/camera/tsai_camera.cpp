#include "grasp/camera/tsai_camera.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "grasp/camera/tsai_model.hpp"
#include "grasp/core/error.hpp"

namespace grasp {
namespace {

void RequireFinitePositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw InvalidArgumentError(fmt::format("{} = {}: expected a finite positive value", name, value));
  }
}

}  // namespace

void ValidateSensorConstants(const SensorConstants& sensor) {
  RequireFinitePositive(sensor.ncx, "sensor.Ncx");
  RequireFinitePositive(sensor.nfx, "sensor.Nfx");
  RequireFinitePositive(sensor.dx_m, "sensor.dx_m");
  RequireFinitePositive(sensor.dy_m, "sensor.dy_m");
  if (sensor.width_px < 0) {
    throw InvalidArgumentError(fmt::format("sensor.width_px = {}: expected >= 0 (0 = unknown)", sensor.width_px));
  }
  if (sensor.height_px < 0) {
    throw InvalidArgumentError(fmt::format("sensor.height_px = {}: expected >= 0 (0 = unknown)", sensor.height_px));
  }
}

SensorConstants Dragonfly2Icx424Sensor() {
  SensorConstants sensor;
  sensor.ncx = 648.0;
  sensor.nfx = 648.0;
  sensor.dx_m = 7.4e-6;
  sensor.dy_m = 7.4e-6;
  sensor.width_px = 648;
  sensor.height_px = 488;
  return sensor;
}

TsaiCamera NominalCamera(const SensorConstants& sensor, double f_m) {
  TsaiCamera camera;
  camera.sensor = sensor;
  camera.f_m = f_m;
  camera.kappa1_per_m2 = 0.0;
  camera.sx = 1.0;
  camera.cx_px = sensor.width_px > 0 ? 0.5 * (sensor.width_px - 1) : 0.0;
  camera.cy_px = sensor.height_px > 0 ? 0.5 * (sensor.height_px - 1) : 0.0;
  return camera;
}

void ValidateTsaiCamera(const TsaiCamera& camera) {
  ValidateSensorConstants(camera.sensor);
  RequireFinitePositive(camera.f_m, "camera.f_m");
  RequireFinitePositive(camera.sx, "camera.sx");
  if (!std::isfinite(camera.kappa1_per_m2)) {
    throw InvalidArgumentError(fmt::format("camera.kappa1_per_m2 = {}: expected a finite value", camera.kappa1_per_m2));
  }
  if (!std::isfinite(camera.cx_px) || !std::isfinite(camera.cy_px)) {
    throw InvalidArgumentError(
        fmt::format("camera image centre ({}, {}): expected finite values", camera.cx_px, camera.cy_px));
  }
  if (!camera.R_CW.allFinite() || !camera.T_CW.allFinite()) {
    throw InvalidArgumentError("camera extrinsics R, T: expected finite values");
  }
  CheckRotation(camera.R_CW, "camera.R");
}

Eigen::Isometry3d TsaiCamera::X_CW() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R_CW;
  X.translation() = T_CW;
  return X;
}

Eigen::Isometry3d TsaiCamera::X_WC() const { return X_CW().inverse(); }

void TsaiCamera::SetPoseInWorld(const Eigen::Isometry3d& X_WC) {
  const Eigen::Isometry3d X = X_WC.inverse();
  R_CW = X.linear();
  T_CW = X.translation();
}

std::optional<Eigen::Vector2d> TsaiCamera::Project(const Eigen::Vector3d& p_W) const {
  Eigen::Vector2d pixel;
  if (!WorldToPixel<double>(p_W, R_CW, T_CW, f_m, kappa1_per_m2, sx, cx_px, cy_px, sensor, &pixel)) {
    return std::nullopt;
  }
  return pixel;
}

Eigen::Matrix2Xd TsaiCamera::ProjectMany(const Eigen::Matrix3Xd& p_W) const {
  Eigen::Matrix2Xd pixels(2, p_W.cols());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Eigen::Index i = 0; i < p_W.cols(); ++i) {
    Eigen::Vector2d pixel;
    const Eigen::Vector3d p = p_W.col(i);
    if (WorldToPixel<double>(p, R_CW, T_CW, f_m, kappa1_per_m2, sx, cx_px, cy_px, sensor, &pixel)) {
      pixels.col(i) = pixel;
    } else {
      pixels.col(i).setConstant(nan);
    }
  }
  return pixels;
}

std::optional<Eigen::Vector2d> TsaiCamera::UndistortedSensorToPixel(const Eigen::Vector2d& p_u) const {
  Eigen::Vector2d p_d;
  if (!UndistortedToDistortedSensor<double>(p_u, kappa1_per_m2, &p_d)) return std::nullopt;
  return DistortedSensorToPixel<double>(p_d, sx, cx_px, cy_px, sensor);
}

Eigen::Vector2d TsaiCamera::PixelToUndistortedSensor(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d p_d = PixelToDistortedSensor<double>(pixel, sx, cx_px, cy_px, sensor);  // (4-22, 4-23)
  return DistortedToUndistortedSensor<double>(p_d, kappa1_per_m2);                              // (4-10 … 4-14)
}

Eigen::Vector2d TsaiCamera::UndistortPixel(const Eigen::Vector2d& pixel) const {
  // An ideal camera images the undistorted sensor point with (4-15, 4-16) directly.
  return DistortedSensorToPixel<double>(PixelToUndistortedSensor(pixel), sx, cx_px, cy_px, sensor);
}

std::optional<Eigen::Vector2d> TsaiCamera::DistortPixel(const Eigen::Vector2d& undistorted_pixel) const {
  const Eigen::Vector2d p_u = PixelToDistortedSensor<double>(undistorted_pixel, sx, cx_px, cy_px, sensor);
  return UndistortedSensorToPixel(p_u);
}

Ray TsaiCamera::PixelRay(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d p_u = PixelToUndistortedSensor(pixel);
  // (4-8, 4-9) inverted: the camera-frame direction (X_u, Y_u, f).
  const Eigen::Vector3d direction_C = Eigen::Vector3d(p_u.x(), p_u.y(), f_m).normalized();
  Ray ray;
  ray.origin_W = -R_CW.transpose() * T_CW;
  ray.direction_W = R_CW.transpose() * direction_C;
  return ray;
}

std::optional<Eigen::Vector3d> TsaiCamera::IntersectPixelRayWithPlaneZ(const Eigen::Vector2d& pixel,
                                                                       double z_w_m) const {
  const Ray ray = PixelRay(pixel);
  constexpr double kParallel = 1e-12;  // |cos| of the ray to the plane below which they never meet in practice
  if (std::abs(ray.direction_W.z()) < kParallel) return std::nullopt;
  const double t = (z_w_m - ray.origin_W.z()) / ray.direction_W.z();
  if (!(t > 0.0)) return std::nullopt;
  return Eigen::Vector3d(ray.origin_W + t * ray.direction_W);
}

Eigen::Vector3d TsaiCamera::RpyAngles() const { return RpyFromRotation(R_CW); }

}  // namespace grasp

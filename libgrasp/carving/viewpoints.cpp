#include "grasp/carving/viewpoints.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <span>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

Eigen::Isometry3d RotationAbout(const Eigen::Vector3d& point_W, const Eigen::Vector3d& axis_W, double angle_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle_rad, axis_W.normalized()).toRotationMatrix();
  X.translation() = point_W - X.linear() * point_W;
  return X;
}

Eigen::Vector3d ViewCentre(const Eigen::Vector2d& centre_W, const ViewOptions& o) {
  if (!centre_W.allFinite()) {
    throw InvalidArgumentError(fmt::format("view centre ({}, {}) must be finite", centre_W.x(), centre_W.y()));
  }
  return {centre_W.x(), centre_W.y(), o.z_drop_m};
}

}  // namespace

OptionGroup DescribeViewOptions(ViewOptions& o) {
  return OptionGroup{
      "views",
      {NumberField("h_m", o.h_m, 1e-3, 10.0, "m", "h: camera distance from the view centre (Table 5-1: 309 mm)"),
       NumberField("z_drop_m", o.z_drop_m, -1.0, 1.0, "m", "z_drop: view centre above the table (Table 5-1: 15 mm)"),
       NumberField("theta_im_rad", o.theta_im_rad, 0.0, 1.5707963267948966, "rad",
                   "theta_im: slant of the eight views from vertical (Table 5-1: pi/6)"),
       NumberField("theta_initial_rad", o.theta_initial_rad, -7.0, 7.0, "rad",
                   "theta of the first slanted view (5-6): -1.92"),
       NumberField("theta_step_rad", o.theta_step_rad, -7.0, 7.0, "rad", "step of theta between views (5-6): pi/6"),
       NumberField("overview_height_m", o.overview_height_m, 1e-3, 10.0, "m",
                   "height of the view that sees the whole playfield (ours)"),
       NumberField("laser_height_m", o.laser_height_m, 1e-3, 10.0, "m",
                   "laser scan: emitter height above the table (ours)")}};
}

void ValidateViewOptions(const ViewOptions& options) {
  ViewOptions copy = options;
  const OptionGroup group = DescribeViewOptions(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
}

Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                         const Eigen::Vector3d& x_hint_W) {
  const Eigen::Vector3d line = target_W - eye_W;
  if (!(eye_W.allFinite() && target_W.allFinite() && x_hint_W.allFinite()) || !(line.norm() > 1e-9)) {
    throw InvalidArgumentError("LookAt: eye and target must be finite and distinct");
  }
  const Eigen::Vector3d z = line.normalized();
  const Eigen::Vector3d x_raw = x_hint_W - x_hint_W.dot(z) * z;
  if (!(x_raw.norm() > 1e-9 * std::max(1.0, x_hint_W.norm()))) {
    throw InvalidArgumentError("LookAt: the x hint is parallel to the line of sight");
  }
  const Eigen::Vector3d x = x_raw.normalized();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = z.cross(x);
  X_WC.linear().col(2) = z;
  X_WC.translation() = eye_W;
  return X_WC;
}

Eigen::Isometry3d OverheadCameraPose(const Eigen::Vector2d& centre_W, const ViewOptions& options) {
  ValidateViewOptions(options);
  const Eigen::Vector3d c = ViewCentre(centre_W, options);
  return LookAt(c + options.h_m * Eigen::Vector3d::UnitZ(), c, Eigen::Vector3d::UnitY());
}

Eigen::Isometry3d SlantedCameraPose(int k, const Eigen::Vector2d& centre_W, const ViewOptions& options) {
  if (k < 1 || k > kSlantedViewCount) {
    throw InvalidArgumentError(fmt::format("slanted view {}: expected 1 … {}", k, kSlantedViewCount));
  }
  const Eigen::Isometry3d X_overhead = OverheadCameraPose(centre_W, options);
  const Eigen::Vector3d c = ViewCentre(centre_W, options);
  const double theta = options.theta_initial_rad + (k - 1) * options.theta_step_rad;
  return RotationAbout(c, Eigen::Vector3d::UnitZ(), theta) *
         RotationAbout(c, Eigen::Vector3d::UnitY(), options.theta_im_rad) * X_overhead;
}

Eigen::Isometry3d OverviewCameraPose(const Eigen::Vector2d& centre_W, const ViewOptions& options) {
  ValidateViewOptions(options);
  const Eigen::Vector3d c(centre_W.x(), centre_W.y(), 0.0);
  return LookAt(c + options.overview_height_m * Eigen::Vector3d::UnitZ(), c, Eigen::Vector3d::UnitY());
}

Eigen::Isometry3d LaserPlanePose(double x_plane_m, double y_centre_m, const ViewOptions& options) {
  ValidateViewOptions(options);
  if (!(std::isfinite(x_plane_m) && std::isfinite(y_centre_m))) {
    throw InvalidArgumentError(fmt::format("laser plane x = {}, y = {}: must be finite", x_plane_m, y_centre_m));
  }
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  X_WL.linear().col(0) = -Eigen::Vector3d::UnitZ();  // x_L: the fan's centre, straight down
  X_WL.linear().col(1) = Eigen::Vector3d::UnitY();
  X_WL.linear().col(2) = Eigen::Vector3d::UnitX();  // z_L: the plane's normal
  X_WL.translation() = Eigen::Vector3d(x_plane_m, y_centre_m, options.laser_height_m);
  return X_WL;
}

}  // namespace grasp

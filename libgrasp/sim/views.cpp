#include "grasp/sim/views.hpp"

#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <string>

#include "grasp/camera/sensor.hpp"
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
       NumberField("laser_baseline_m", o.laser_baseline_m, 1e-3, 2.0, "m",
                   "laser scan: camera offset from the laser plane along +x_w (ours)"),
       NumberField("laser_height_m", o.laser_height_m, 1e-3, 10.0, "m",
                   "laser scan: camera and emitter height above the table (ours)")}};
}

void ValidateViewOptions(const ViewOptions& options) {
  ViewOptions copy = options;
  const OptionGroup group = DescribeViewOptions(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
}

TsaiCamera SimEyeInHandCamera() {
  TsaiCamera camera = NominalCamera(Dragonfly2Icx424Sensor(), 6.0e-3);
  camera.kappa1_per_m2 = 2000.0;
  camera.cx_px = 326.3;
  camera.cy_px = 240.8;
  return camera;
}

TsaiCamera SimPoseCamera() {
  TsaiCamera camera = NominalCamera(Dragonfly2Icx424Sensor(), kPoseCameraLensFocalLengthM);
  camera.kappa1_per_m2 = 300.0;
  camera.cx_px = 321.4;
  camera.cy_px = 246.7;
  return camera;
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

LaserScanPose LaserScanView(double x_plane_m, double y_centre_m, const ViewOptions& options) {
  ValidateViewOptions(options);
  if (!(std::isfinite(x_plane_m) && std::isfinite(y_centre_m))) {
    throw InvalidArgumentError(fmt::format("laser view x = {}, y = {}: must be finite", x_plane_m, y_centre_m));
  }
  LaserScanPose pose;
  const Eigen::Vector3d stripe_centre(x_plane_m, y_centre_m, options.z_drop_m);
  const Eigen::Vector3d eye(x_plane_m + options.laser_baseline_m, y_centre_m, options.laser_height_m);
  pose.X_WC = LookAt(eye, stripe_centre, Eigen::Vector3d::UnitY());
  pose.X_WL.linear().col(0) = -Eigen::Vector3d::UnitZ();  // x_L: the fan's centre, straight down
  pose.X_WL.linear().col(1) = Eigen::Vector3d::UnitY();
  pose.X_WL.linear().col(2) = Eigen::Vector3d::UnitX();  // z_L: the plane's normal
  pose.X_WL.translation() = Eigen::Vector3d(x_plane_m, y_centre_m, options.laser_height_m);
  return pose;
}

Eigen::Isometry3d PoseCameraPose(const PoseStationModel& station) {
  if (!(station.pose_position_W.allFinite() && std::isfinite(station.pose_camera_distance_m) &&
        station.pose_camera_distance_m > 0.0)) {
    throw InvalidArgumentError("pose_station: the pose position and the camera distance must be finite, the distance > 0");
  }
  const Eigen::Vector3d& p = station.pose_position_W;
  return LookAt(p - station.pose_camera_distance_m * Eigen::Vector3d::UnitY(), p, Eigen::Vector3d::UnitX());
}

ViewSpec ParseViewSpec(const std::string& text) {
  ViewSpec v;
  if (text == "overhead") return v;
  if (text == "overview") return {ViewKind::kOverview};
  if (text == "pose") return {ViewKind::kPose};
  const auto colon = text.find(':');
  const std::string head = text.substr(0, colon);
  const std::string tail = colon == std::string::npos ? "" : text.substr(colon + 1);
  try {
    std::size_t used = 0;
    if (head == "slanted" && !tail.empty()) {
      v.kind = ViewKind::kSlanted;
      v.slanted = std::stoi(tail, &used);
      if (used == tail.size() && v.slanted >= 1 && v.slanted <= kSlantedViewCount) return v;
    } else if (head == "laser" && !tail.empty()) {
      v.kind = ViewKind::kLaser;
      v.laser_offset_m = std::stod(tail, &used);
      if (used == tail.size() && std::isfinite(v.laser_offset_m) && std::abs(v.laser_offset_m) <= 1.0) return v;
    }
  } catch (const std::exception&) {
    // Not a number: the error below.
  }
  throw InvalidArgumentError(
      fmt::format("view '{}': expected overhead, slanted:K (K = 1 … {}), overview, laser:X (|X| <= 1 m) or pose", text,
                  kSlantedViewCount));
}

Eigen::Isometry3d ViewCameraPose(const ViewSpec& view, const Eigen::Vector2d& centre_W, const ViewOptions& options,
                                 const PoseStationModel& station) {
  switch (view.kind) {
    case ViewKind::kOverhead:
      return OverheadCameraPose(centre_W, options);
    case ViewKind::kSlanted:
      return SlantedCameraPose(view.slanted, centre_W, options);
    case ViewKind::kOverview:
      return OverviewCameraPose(centre_W, options);
    case ViewKind::kLaser:
      return LaserScanView(centre_W.x() + view.laser_offset_m, centre_W.y(), options).X_WC;
    case ViewKind::kPose:
      return PoseCameraPose(station);
  }
  GRASP_CHECK(false, "unknown ViewKind");
  return Eigen::Isometry3d::Identity();
}

}  // namespace grasp

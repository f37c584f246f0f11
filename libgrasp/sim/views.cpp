#include "grasp/sim/views.hpp"

#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <string>

#include "grasp/camera/sensor.hpp"
#include "grasp/core/error.hpp"

namespace grasp {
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

LaserScanPose LaserScanView(double x_plane_m, double y_centre_m, const ViewOptions& options, double baseline_m) {
  if (!(std::isfinite(baseline_m) && baseline_m > 0.0)) {
    throw InvalidArgumentError(fmt::format("laser view baseline = {} m: expected a finite value > 0", baseline_m));
  }
  LaserScanPose pose;
  pose.X_WL = LaserPlanePose(x_plane_m, y_centre_m, options);
  const Eigen::Vector3d stripe_centre(x_plane_m, y_centre_m, options.z_drop_m);
  const Eigen::Vector3d eye(x_plane_m + baseline_m, y_centre_m, options.laser_height_m);
  pose.X_WC = LookAt(eye, stripe_centre, Eigen::Vector3d::UnitY());
  return pose;
}

Eigen::Isometry3d PoseCameraPose(const PoseStationModel& station) {
  if (!(station.pose_position_W.allFinite() && std::isfinite(station.pose_camera_distance_m) &&
        station.pose_camera_distance_m > 0.0 && std::isfinite(station.pose_camera_elevation_rad) &&
        std::abs(station.pose_camera_elevation_rad) < 1.5)) {
    throw InvalidArgumentError(
        "pose_station: the pose position, camera distance and elevation must be finite, the distance > 0, "
        "|elevation| < 1.5 rad");
  }
  if (!std::isfinite(station.pose_camera_aim_height_m)) {
    throw InvalidArgumentError("pose_station: pose_camera_aim_height_m must be finite");
  }
  const Eigen::Vector3d p = station.pose_position_W + Eigen::Vector3d(0.0, 0.0, station.pose_camera_aim_height_m);
  const double e = station.pose_camera_elevation_rad;
  const Eigen::Vector3d sight(0.0, std::cos(e), std::sin(e));  // along +y_w, rising by e
  return LookAt(p - station.pose_camera_distance_m * sight, p, Eigen::Vector3d::UnitX());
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

#include "grasp/hardware/thesis_poses.hpp"

#include <cmath>
#include <numbers>

namespace grasp {
namespace {
constexpr double kMmToM = 1e-3;
constexpr double kDegToRad = std::numbers::pi / 180.0;

// Table 5-1 entries as printed: mm and (yaw, pitch, roll) degrees (see the header).
Eigen::Isometry3d FromTable(double x_mm, double y_mm, double z_mm, double yaw_deg, double pitch_deg, double roll_deg) {
  return PoseFromXyzYpr(Eigen::Vector3d(x_mm, y_mm, z_mm) * kMmToM,
                        Eigen::Vector3d(yaw_deg, pitch_deg, roll_deg) * kDegToRad);
}
}  // namespace

Eigen::Isometry3d PoseFromXyzYpr(const Eigen::Vector3d& xyz_m, const Eigen::Vector3d& yaw_pitch_roll_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw_pitch_roll_rad.x(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(yaw_pitch_roll_rad.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(yaw_pitch_roll_rad.z(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz_m;
  return X;
}

Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz_m, const Eigen::Vector3d& rpy_rad) {
  return PoseFromXyzYpr(xyz_m, Eigen::Vector3d(rpy_rad.z(), rpy_rad.y(), rpy_rad.x()));
}

Eigen::Isometry3d ThesisToolTransform(ThesisTool tool) {
  switch (tool) {
    case ThesisTool::kGrasping: return FromTable(102.24, -102.24, 26.1, -45.0, 0.0, 0.0);
    case ThesisTool::kImageCapture: return FromTable(0.0, 0.0, -10.08, -45.0, 0.0, 0.0);
    case ThesisTool::kPoseImageCapture: return FromTable(88.0, -88.0, 26.9, 0.0, 0.0, 0.0);
  }
  return Eigen::Isometry3d::Identity();
}

Eigen::Isometry3d ThesisStartPose() { return FromTable(430.0, 0.0, 316.0, 0.0, 90.0, 0.0); }

Eigen::Isometry3d ThesisPosePositionPose() { return FromTable(666.0, 20.0, 410.0, 0.0, 90.0, 0.0); }

Eigen::Isometry3d ThesisLaserPose() {
  // (4-4): columns are the laser axes in the robot frame r; L_l = 155 mm.
  const double s = std::sin(std::numbers::pi / 6.0), c = std::cos(std::numbers::pi / 6.0);
  const double offset_m = -0.155 / std::sqrt(2.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << -s, 0.0, c,  //
      c, 0.0, s,             //
      0.0, 1.0, 0.0;
  X.translation() = Eigen::Vector3d(offset_m, offset_m, 0.0);
  return X;
}

}  // namespace grasp

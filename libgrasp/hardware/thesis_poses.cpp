#include "grasp/hardware/thesis_poses.hpp"

#include "grasp/core/workcell_model.hpp"

#include <cmath>
#include <numbers>

namespace grasp {
namespace {
constexpr double kMmToM = 1e-3;
constexpr double kDegToRad = std::numbers::pi / 180.0;

// Table 5-1 entries as printed: mm and (yaw, pitch, roll) degrees (see the header).
Eigen::Isometry3d FromTable(double x_mm, double y_mm, double z_mm, double yaw_deg, double pitch_deg, double roll_deg) {
  return PoseFromXyzRpy(Eigen::Vector3d(x_mm, y_mm, z_mm) * kMmToM,
                        Eigen::Vector3d(roll_deg, pitch_deg, yaw_deg) * kDegToRad);
}
}  // namespace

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

Eigen::Isometry3d ThesisLaserPose() { return LaserInFlange(MountModel{}); }

}  // namespace grasp

#include "grasp/sim/sim_rig.hpp"

#include <fmt/format.h>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

/// X_FL = X_FC X_CL with X_CL the camera-to-laser pose of the scan rig (views.hpp LaserScanView; it does not
/// depend on where the scan is).
Eigen::Isometry3d RigLaserInFlange(const Eigen::Isometry3d& X_FC, const SimRigOptions& o) {
  ViewOptions views;
  views.laser_height_m = o.laser_height_m;
  const LaserScanPose scan = LaserScanView(0.0, 0.0, views, o.laser_baseline_m);
  return X_FC * scan.X_WC.inverse() * scan.X_WL;
}

SimLaserOptions WithMount(SimLaserOptions laser, const Eigen::Isometry3d& X_FL) {
  laser.X_FL = X_FL;
  return laser;
}

}  // namespace

Eigen::Isometry3d SimRigLaserInFlange(const SimRigOptions& options) {
  return RigLaserInFlange(CameraInFlange(options.mounts), options);
}

Status SimRigArm::DoMoveTo(const Eigen::Isometry3d& X_BT, double speed_mps, double timeout_s) {
  const Status status = arm_.MoveTo(X_BT, speed_mps, timeout_s);
  // kOutOfReach leaves the arm where it was; a timeout stops it part way: either way the devices go where it is.
  if (status.code != StatusCode::kOutOfReach) rig_.PlaceDevices();
  return status;
}

Status SimRigArm::DoSetToolTransform(const Eigen::Isometry3d& X_FT) { return arm_.SetToolTransform(X_FT); }

SimRig::SimRig(std::shared_ptr<const Renderer> scene, const SimRigOptions& options, Clock& clock)
    : X_WB_(RobotBaseInWorldPose()),
      X_FC_(CameraInFlange(options.mounts)),
      X_FL_(RigLaserInFlange(X_FC_, options)),
      repeatability_(options.repeatability),
      rng_(options.seed),
      camera_(std::move(scene), options.camera, clock),
      laser_(WithMount(options.laser, X_FL_)),
      arm_(*this, options.arm, clock) {
  ValidateRepeatabilityOptions(options.repeatability);
  camera_.SetLaser(&laser_);
  PlaceDevices();
}

void SimRig::PlaceDevices() {
  const PoseReading reading = arm_.arm_.ReadToolPose();
  GRASP_CHECK(reading.status.IsOk(), "the kinematic arm always knows its pose");
  const Eigen::Isometry3d X_BF = reading.X_BT * arm_.arm_.ToolTransform().inverse();
  const Eigen::Isometry3d delta = PerturbGraspCommand({Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero()},
                                                      repeatability_, rng_)
                                      .X_WG;
  X_WF_true_ = X_WB_ * X_BF * delta;
  camera_.SetPose(X_WF_true_ * X_FC_);
  laser_.SetFlangePose(X_WF_true_);
}

}  // namespace grasp

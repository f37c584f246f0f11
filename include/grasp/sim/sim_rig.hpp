#pragma once
// The simulated eye-in-hand rig: one arm carrying the eye-in-hand camera and
// the line laser, behind the hardware interfaces, so the capture procedure
// (grasp/carving/capture_procedure.hpp) drives it exactly as it drives a real
// cell (thesis §3.1, §3.2 step 1, §5.2.2, §5.3.2).
//
// The arm is grasp::hardware's kinematic arm in the robot base frame rb
// ((4-1) puts it at the world origin, x and y opposed) on the rig's clock.
// After every move the rig places the SimCamera at X_WB X_BF δ X_FC and the
// SimLaser's flange at X_WB X_BF δ, where X_BF is the flange the arm reached
// and δ the robot's repeatability error of that move (RepeatabilityOptions:
// a translation of N(0, σ_p) and a rotation vector of N(0, σ_r) per axis,
// by default kArmRepeatability: 0.27 mm, 0.00087 rad,
// drawn from the rig's own Rng — a new error at every move, so a calibrated
// viewpoint is never quite where the camera returns to, as on the robot).
// The arm reports the pose it was commanded to (its controller knows no
// better).
//
// Mounts: the camera on the flange at X_FC = CameraInFlange(cell.mounts)
// (4-3). The laser: the thesis's (4-4) mount with our 6 mm lens would not see
// the stripe, so the simulated laser sits where the scan rig of
// grasp/sim/views.hpp puts it relative to the camera (LaserScanView:
// kSimLaserBaselineM towards +x_w of the plane, looking at the stripe's
// centre), X_FL = X_FC X_CL. The Laser reports that X_FL (PlanePose), which is
// what the capture procedure uses — as it would use a real cell's.
//
//   grasp::ManualClock clock;
//   grasp::SimRig rig(renderer, {}, clock);
//   grasp::Status s = rig.Arm().MoveTo(X_BT, 0.25);     // the camera follows
//   grasp::CaptureResult shot = rig.Camera().Capture();
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>

#include "grasp/core/random.hpp"
#include "grasp/core/workcell_model.hpp"
#include "grasp/hardware/arm.hpp"
#include "grasp/hardware/clock.hpp"
#include "grasp/hardware/reference_backends.hpp"
#include "grasp/render/renderer.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_devices.hpp"
#include "grasp/sim/views.hpp"

namespace grasp {

struct SimRigOptions {
  /// The arm's workspace and speeds (rb frame).
  KinematicArmOptions arm;
  /// Where the camera sits on the flange: CameraInFlange(mounts) (4-3).
  MountModel mounts;
  /// The eye-in-hand camera: intrinsics (SimEyeInHandCamera by default), noise, supersampling.
  SimCameraOptions camera = [] {
    SimCameraOptions o;
    o.camera = SimEyeInHandCamera();
    return o;
  }();
  /// The laser's light and jitter (its X_FL is the rig's, see the overview).
  SimLaserOptions laser;
  /// The camera's offset from the laser plane in the scan rig (views.hpp). [m]
  double laser_baseline_m = kSimLaserBaselineM;
  /// The emitter's height in the scan of views.hpp LaserScanView (only the camera-to-laser pose is taken from it). [m]
  double laser_height_m = 0.30;
  /// The robot's per-move pose error (default: the arm's own, kArmRepeatability, docs/sim.md); zero both
  /// for a perfect robot.
  RepeatabilityOptions repeatability = kArmRepeatability;
  /// Seed of the per-move errors.
  std::uint64_t seed = 1;
};

class SimRig;

/// X_FL of a rig made with `options` (see the overview): what SimRig::X_FL() returns, without a rig — the
/// laser mount a workcell file gives a static laser to replay the rig's capture.
Eigen::Isometry3d SimRigLaserInFlange(const SimRigOptions& options);

/// The rig's arm: a KinematicArm whose moves carry the camera and the laser.
class SimRigArm final : public Arm {
 public:
  [[nodiscard]] const KinematicArm& Kinematic() const { return arm_; }

 protected:
  Status DoMoveTo(const Eigen::Isometry3d& X_BT, double speed_mps, double timeout_s) override;
  PoseReading DoReadToolPose() override { return arm_.ReadToolPose(); }
  Status DoSetToolTransform(const Eigen::Isometry3d& X_FT) override;
  Eigen::Isometry3d DoToolTransform() const override { return arm_.ToolTransform(); }

 private:
  friend class SimRig;
  SimRigArm(SimRig& rig, const KinematicArmOptions& options, Clock& clock) : rig_(rig), arm_(options, clock) {}
  SimRig& rig_;
  KinematicArm arm_;
};

class SimRig {
 public:
  /// `scene`: what the camera sees (MakeWorkcellRenderScene + the object; or a calibration card). Throws
  /// InvalidArgumentError for a null scene or bad options (naming the field).
  SimRig(std::shared_ptr<const Renderer> scene, const SimRigOptions& options, Clock& clock);
  SimRig(const SimRig&) = delete;
  SimRig& operator=(const SimRig&) = delete;

  [[nodiscard]] grasp::Arm& Arm() { return arm_; }
  [[nodiscard]] SimCamera& Camera() { return camera_; }
  [[nodiscard]] SimLaser& Laser() { return laser_; }
  /// X_WB: the robot base in w (4-1).
  [[nodiscard]] Eigen::Isometry3d X_WB() const { return X_WB_; }
  /// X_FC: the camera on the flange (4-3).
  [[nodiscard]] Eigen::Isometry3d X_FC() const { return X_FC_; }
  /// X_FL: the laser on the flange (see the overview).
  [[nodiscard]] Eigen::Isometry3d X_FL() const { return X_FL_; }
  /// The scene the camera renders from now on.
  void SetScene(std::shared_ptr<const Renderer> scene) { camera_.SetRenderer(std::move(scene)); }
  /// Where the flange really is (with the last move's error). [m]
  [[nodiscard]] const Eigen::Isometry3d& TrueFlangePose() const { return X_WF_true_; }

 private:
  friend class SimRigArm;
  void PlaceDevices();

  Eigen::Isometry3d X_WB_;
  Eigen::Isometry3d X_FC_;
  Eigen::Isometry3d X_FL_;
  RepeatabilityOptions repeatability_;
  Rng rng_;
  SimCamera camera_;
  SimLaser laser_;
  SimRigArm arm_;
  Eigen::Isometry3d X_WF_true_ = Eigen::Isometry3d::Identity();
};

}  // namespace grasp

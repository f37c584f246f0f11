#pragma once
// The built-in reference backends that need no physics: a kinematic arm, a
// kinematic gripper and a static laser. They are honest simple devices — what
// a dry run of the thesis procedure (§3.2) drives, and what the conformance
// suite checks the interfaces against — not the simulated workcell (grasp::sim
// puts MuJoCo behind the same interfaces).
//
// All of them take time from the Clock they are given: with a ManualClock a
// 0.3 m move at 0.03 m/s advances the clock by exactly 10 s and returns at once.
//
// Registry names and YAML parameters (defaults in the options structs below):
//
//   arm "kinematic":      workspace_min_m, workspace_max_m [m, 3-lists], max_speed_mps,
//                         max_angular_speed_radps, initial_xyz_m [m], initial_rpy_rad [rad]
//   gripper "kinematic":  speed_mps (opening range and force: the cell's gripper, BackendContext::model)
//   laser "static":       xyz_m, rpy_rad (X_FL; both or neither), on
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "grasp/hardware/arm.hpp"
#include "grasp/hardware/clock.hpp"
#include "grasp/hardware/gripper.hpp"
#include "grasp/hardware/laser.hpp"
#include "grasp/hardware/registry.hpp"
#include "grasp/hardware/thesis_poses.hpp"

namespace grasp {

struct KinematicArmOptions {
  /// Lower corner of the box the tool-frame origin may reach, in the base frame [m]. The default
  /// box contains Table 5-1's start (0.43, 0, 0.316) m and pose (0.666, 0.02, 0.41) m positions.
  Eigen::Vector3d workspace_min_m{-0.8, -0.8, 0.0};
  /// Upper corner of that box [m].
  Eigen::Vector3d workspace_max_m{0.8, 0.8, 1.0};
  /// Top linear speed of the tool origin [m/s]; faster commands are capped at it (not a thesis value).
  double max_speed_mps = 0.5;
  /// Top rotation speed of the tool frame [rad/s] (not a thesis value).
  double max_angular_speed_radps = 1.0;
  /// X_BT at power-on, with the identity tool: Table 5-1's initial starting position.
  Eigen::Isometry3d initial_X_BT = ThesisStartPose();

  /// Throws InvalidArgumentError "<where>.<field> = value: expected …" for the first bad field.
  void Validate(const std::string& where = "KinematicArmOptions") const;
};

/// A tool frame that moves on a straight line (origin) and a great-circle
/// (rotation, slerp) at bounded speeds inside an axis-aligned box. A move takes
/// max(distance / speed, angle / max_angular_speed) on the clock, where speed
/// is the commanded speed capped at max_speed_mps. A goal outside the box is
/// kOutOfReach (nothing moves, no time passes); the box is convex, so the
/// straight path between two points in it stays in it. A move longer than its
/// timeout stops at the pose reached at the timeout, kTimeout.
/// SetToolTransform keeps the flange still and is kOutOfReach if the tool
/// origin would then lie outside the box.
class KinematicArm final : public Arm {
 public:
  KinematicArm(const KinematicArmOptions& options, Clock& clock);
  /// From the YAML parameters listed in the header overview.
  explicit KinematicArm(const BackendContext& context);

  const KinematicArmOptions& Options() const { return options_; }

 protected:
  Status DoMoveTo(const Eigen::Isometry3d& X_BT, double speed_mps, double timeout_s) override;
  PoseReading DoReadToolPose() override;
  Status DoSetToolTransform(const Eigen::Isometry3d& X_FT) override;
  Eigen::Isometry3d DoToolTransform() const override { return X_FT_; }

 private:
  bool InWorkspace(const Eigen::Vector3d& p_BT) const;
  std::string WorkspaceText() const;

  KinematicArmOptions options_;
  Clock& clock_;
  Eigen::Isometry3d X_BF_;  // flange in base
  Eigen::Isometry3d X_FT_ = Eigen::Isometry3d::Identity();
};

struct KinematicGripperOptions {
  /// The jaws (grasp/core/workcell_model.hpp): they open to
  /// gripper.max_opening_m, close to 0 on nothing, squeeze with at most
  /// gripper.grip_force_n. From a workcell file: the cell's gripper.
  GripperModel gripper;
  /// Speed at which the opening changes [m/s] (not a thesis value; a pneumatic RPL-4 is quick).
  double speed_mps = 0.1;

  void Validate(const std::string& where = "KinematicGripperOptions") const;
};

/// Jaws whose opening moves at a bounded speed to the commanded width (open:
/// gripper.max_opening_m; closed: 0, or an object's width). It holds nothing
/// unless a test or dry run says an object is between the jaws
/// (SetObjectBetweenJaws); closing then stops at the object and holds it.
class KinematicGripper final : public Gripper {
 public:
  KinematicGripper(const KinematicGripperOptions& options, Clock& clock);
  explicit KinematicGripper(const BackendContext& context);

  /// Test/dry-run hook: an object of width width_m [m] is now between the jaws.
  /// Throws InvalidArgumentError unless 0 ≤ width_m ≤ the current opening.
  void SetObjectBetweenJaws(double width_m);
  /// Test/dry-run hook: nothing is between the jaws any more (dropped or taken away).
  void RemoveObject();

  const KinematicGripperOptions& Options() const { return options_; }

 protected:
  Status DoOpen() override;
  Status DoClose(double force_n) override;
  GripperState DoReadState() override;

 private:
  void MoveJawsTo(double width_m);

  KinematicGripperOptions options_;
  Clock& clock_;
  double width_m_;
  std::optional<double> object_width_m_;
  bool closed_ = false;
};

struct StaticLaserOptions {
  /// X_FL, the laser frame in the flange frame: eq. (4-4), L_l = 155 mm.
  Eigen::Isometry3d X_FL = ThesisLaserPose();
  /// On at power-on.
  bool on = false;
};

/// A laser whose plane is fixed to the flange and which switches at once.
/// X_FL from a laser backend's params `xyz_m` and `rpy_rad` (both or neither;
/// neither: `default_X_FL`). Throws InvalidArgumentError naming the source if
/// only one is given or a value is not 3 finite numbers. Shared by the static
/// and the simulated laser.
Eigen::Isometry3d LaserPoseFromParams(const BackendParams& params, const Eigen::Isometry3d& default_X_FL);

class StaticLaser final : public Laser {
 public:
  explicit StaticLaser(const StaticLaserOptions& options);
  explicit StaticLaser(const BackendContext& context);

 protected:
  Status DoSetOn(bool on) override;
  bool DoIsOn() const override { return on_; }
  Eigen::Isometry3d DoPlanePose() const override { return X_FL_; }

 private:
  Eigen::Isometry3d X_FL_;
  bool on_;
};

}  // namespace grasp

#pragma once
// Arm: the hardware interface of the robot arm (thesis §3.1, §4.2).
//
// The thesis drives a 6-DOF CRS F3 through its C500 controller: the PC sends
// a position and roll-pitch-yaw orientation of the tool, and the controller
// solves the joints (§4.2). The controller's "tool" is a transform from the
// flange to the point being positioned; the thesis switches it between tasks
// (Table 5-1: tool translations for grasping, image capture and pose-position
// image capture; thesis_poses.hpp has them). This interface keeps exactly that
// model:
//
//   B  robot base frame (the thesis's rb, Figure 4-1),
//   F  the flange — the thesis's robot frame r,
//   T  the tool frame, X_FT set by SetToolTransform.
//
//   arm.SetToolTransform(ThesisToolTransform(ThesisTool::kImageCapture));
//   Status s = arm.MoveTo(X_BT_goal, /*speed_mps=*/0.03);   // v_laser, Table 5-1
//   if (s.code == StatusCode::kOutOfReach) …
//   PoseReading now = arm.ReadToolPose();                   // now.X_BT
//
// Moves block until the arm stops (on the device's Clock). Argument checks
// throw InvalidArgumentError (status.hpp's rule): a pose with NaN/Inf, a
// rotation that is not orthonormal with determinant +1 (within
// kRigidTransformTolerance, grasp/core/geometry.hpp), a speed or timeout that is not > 0. Everything else is
// a Status.
#include <limits>

#include <Eigen/Geometry>

#include "grasp/core/geometry.hpp"
#include "grasp/hardware/status.hpp"

namespace grasp {

/// The arm's answer to "where is the tool?".
struct PoseReading {
  Status status;
  Eigen::Isometry3d X_BT = Eigen::Isometry3d::Identity();  ///< tool in base; meaningful only if status is ok
};

class Arm {
 public:
  static constexpr double kNoTimeout = std::numeric_limits<double>::infinity();

  virtual ~Arm();
  Arm() = default;
  Arm(const Arm&) = delete;
  Arm& operator=(const Arm&) = delete;

  /// Moves the tool frame to X_BT at speed_mps [m/s] (> 0; a backend may cap it
  /// at its own limit and says so in its docs), giving up after timeout_s [s]
  /// (> 0). kOutOfReach leaves the arm where it was; kTimeout leaves it
  /// wherever it stopped.
  Status MoveTo(const Eigen::Isometry3d& X_BT, double speed_mps, double timeout_s = kNoTimeout);

  /// The current tool pose.
  PoseReading ReadToolPose() { return DoReadToolPose(); }

  /// Sets X_FT, the tool frame in the flange frame (Table 5-1's tool
  /// translations). The arm does not move: the same flange pose now reports a
  /// different tool pose. A backend may refuse (a Status) if the tool would put
  /// the current tool pose outside what it can represent.
  Status SetToolTransform(const Eigen::Isometry3d& X_FT);
  /// The current X_FT (identity until set).
  Eigen::Isometry3d ToolTransform() const { return DoToolTransform(); }

 protected:
  virtual Status DoMoveTo(const Eigen::Isometry3d& X_BT, double speed_mps, double timeout_s) = 0;
  virtual PoseReading DoReadToolPose() = 0;
  virtual Status DoSetToolTransform(const Eigen::Isometry3d& X_FT) = 0;
  virtual Eigen::Isometry3d DoToolTransform() const = 0;
};

}  // namespace grasp

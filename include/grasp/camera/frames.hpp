#pragma once
// The workcell's coordinate frames and their transforms (thesis §4.2, Figure 4-1).
//
// Frames: w world, rb robot base, r robot (end-effector flange), c camera,
// g gripper tip centre, l laser, p pose camera, o object, t a calibration
// target's temporary frame (§4.4).
//
// Poses carry their frames in their type: FramePose<Frame::kWorld,
// Frame::kRobot> is X_WR, the pose of r in w (its columns are r's axes and
// origin expressed in w; the thesis writes the same matrix H_w^r). Composition
// only compiles when the inner frames match, so
//
//   const auto X_WC = X_WR * X_RC;   // FramePose<kWorld, kCamera>
//   const auto bad  = X_WR * X_CR;   // does not compile: r ≠ c
//
// and FramePoint<A> * … likewise. FrameGraph holds the workcell's transforms
// as a tree and composes any X_AB along it in one call,
// graph.Get<Frame::kWorld, Frame::kCamera>().
//
// The thesis transforms (computed once, in grasp/core/workcell_model.hpp,
// from the cell's MountModel; YAML group "mounts"), with its values as the
// defaults (mm → m):
//   (4-1)  X_W_Rb = diag(−1, −1, 1): base and world axes parallel, x and y
//          opposed (printed as H_w^r; it relates w and rb and is its own inverse)
//   (4-2)  X_RG:  Rz(π/4), translation (L_g/√2, L_g/√2, t_zg), t_zg = 26.1 mm, L_g = 144.59 mm
//   (4-3)  X_RC:  camera axes [(0,0,1), (c45, s45, 0), (−s45, c45, 0)], translation
//          (ctc_y/√2, ctc_y/√2, t_zg + ctc_x) with the camera-to-tool-centre offsets
//   (4-4)  X_RL:  laser axes [(−s30, c30, 0), (0, 0, 1), (c30, s30, 0)], translation
//          (−L_l/√2, −L_l/√2, 0), L_l = 155 mm
// The robot pose X_Rb_R comes from the controller (a position and roll-pitch-
// yaw angles, §4.2); RobotInRobotBase builds it with R = Rz(yaw) Ry(pitch) Rx(roll).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "grasp/core/workcell_model.hpp"

namespace grasp {

enum class Frame {
  kWorld,       ///< w
  kRobotBase,   ///< rb
  kRobot,       ///< r: the end-effector flange
  kCamera,      ///< c: the eye-in-hand camera
  kGripper,     ///< g: gripper tip centre
  kLaser,       ///< l
  kPoseCamera,  ///< p
  kObject,      ///< o
  kTarget,      ///< t: a calibration target's temporary frame (§4.4)
};

/// The thesis's short name of a frame: "w", "rb", "r", "c", "g", "l", "p", "o", "t".
const char* FrameName(Frame frame);

/// A point P expressed in frame A: p_AP.
template <Frame A>
struct FramePoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

/// X_AB: the pose of frame B in frame A.
template <Frame A, Frame B>
class FramePose {
 public:
  FramePose() = default;
  explicit FramePose(const Eigen::Isometry3d& X_AB) : X_(X_AB) {}

  [[nodiscard]] const Eigen::Isometry3d& X() const { return X_; }
  [[nodiscard]] Eigen::Matrix4d Matrix() const { return X_.matrix(); }
  [[nodiscard]] FramePose<B, A> inverse() const { return FramePose<B, A>(X_.inverse()); }

  /// X_AC = X_AB * X_BC.
  template <Frame C>
  [[nodiscard]] FramePose<A, C> operator*(const FramePose<B, C>& X_BC) const {
    return FramePose<A, C>(X_ * X_BC.X());
  }
  /// p_AP = X_AB * p_BP.
  [[nodiscard]] FramePoint<A> operator*(const FramePoint<B>& p_BP) const { return FramePoint<A>{X_ * p_BP.p}; }

 private:
  Eigen::Isometry3d X_ = Eigen::Isometry3d::Identity();
};

/// The transforms of a workcell as a tree of frames; Get composes along it.
class FrameGraph {
 public:
  /// Sets X_AB. Replaces an existing transform between a and b (in either
  /// direction); throws InvalidArgumentError if a == b, if X_AB is not a
  /// rigid transform, or if a and b are already joined through other frames
  /// (a loop would make Get ambiguous).
  void Set(Frame a, Frame b, const Eigen::Isometry3d& X_AB);
  template <Frame A, Frame B>
  void Set(const FramePose<A, B>& X_AB) {
    Set(A, B, X_AB.X());
  }
  /// X_AB composed along the path from a to b; throws InvalidArgumentError
  /// naming both frames if they are not connected.
  [[nodiscard]] Eigen::Isometry3d Get(Frame a, Frame b) const;
  template <Frame A, Frame B>
  [[nodiscard]] FramePose<A, B> Get() const {
    return FramePose<A, B>(Get(A, B));
  }
  [[nodiscard]] bool Connected(Frame a, Frame b) const;
  /// The frames from a to b, ends included; empty if not connected.
  [[nodiscard]] std::vector<Frame> Path(Frame a, Frame b) const;

 private:
  // Edge (a, b) with a < b stores X_ab.
  std::map<std::pair<Frame, Frame>, Eigen::Isometry3d> edges_;
};

/// (4-1): X_W_Rb, the robot base in the world.
FramePose<Frame::kWorld, Frame::kRobotBase> RobotBaseInWorld();
/// (4-2): X_RG, the gripper tip centre in the robot frame.
FramePose<Frame::kRobot, Frame::kGripper> GripperInRobot(const MountModel& mounts = {});
/// (4-3): X_RC, the camera in the robot frame.
FramePose<Frame::kRobot, Frame::kCamera> CameraInRobot(const MountModel& mounts = {});
/// (4-4): X_RL, the laser in the robot frame.
FramePose<Frame::kRobot, Frame::kLaser> LaserInRobot(const MountModel& mounts = {});
/// X_Rb_R from the controller's position [m] and roll, pitch, yaw [rad]
/// (R = Rz(yaw) Ry(pitch) Rx(roll)).
FramePose<Frame::kRobotBase, Frame::kRobot> RobotInRobotBase(const Eigen::Vector3d& position_m,
                                                             const Eigen::Vector3d& roll_pitch_yaw_rad);

/// The workcell tree w — rb — r — {g, c, l} for one robot pose.
FrameGraph MakeWorkcellFrameGraph(const MountModel& mounts,
                                  const FramePose<Frame::kRobotBase, Frame::kRobot>& X_RbR);

}  // namespace grasp

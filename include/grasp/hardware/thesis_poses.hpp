#pragma once
// The thesis's tool transforms and robot positions (Table 5-1, §4.2), and the
// position + roll-pitch-yaw form the CRS controller takes them in.
//
// Table 5-1 lists each as a translation in mm and three angles in degrees:
//
//   tool translation for grasping              (102.24, −102.24, 26.1) (−45, 0, 0)
//   tool translation for image capture         (0, 0, −10.08)          (−45, 0, 0)
//   tool translation for pose position image   (88, −88, 26.9)         (0, 0, 0)
//   initial starting position and orientation  (430, 0, 316)           (0, 90, 0)
//   pose position and orientation              (666, 20, 410)          (0, 90, 0)
//
// Reading of the angle triples: (yaw about z, pitch about y, roll about x),
// R = Rz(yaw)·Ry(pitch)·Rx(roll) — the roll-pitch-yaw convention of
// grasp/core/geometry.hpp, printed yaw first. It is the reading under which the tools'
// −45° is the −π/4 rotation about Z_r at which §4.2 says the gripper assembly
// is mounted (the translation (102.24, −102.24) mm lies on that −45° line,
// |·| = L_g = 144.59 mm of eq. 4-2); for the two positions, (0, 90, 0), both
// orders agree. Equation (4-2) prints the mount as +π/4 with translation
// (+L_g/√2, +L_g/√2); we follow the table the robot program was run with.
//
// Frames: tool transforms are X_FT (tool in the flange, the thesis's robot
// frame r); positions are X_BT (tool in the robot base rb, the frame the CRS
// "world" positions are given in, §4.2). All lengths here are in metres.
#include <Eigen/Geometry>

#include "grasp/core/geometry.hpp"  // PoseFromXyzRpy: the one roll-pitch-yaw convention

namespace grasp {

enum class ThesisTool {
  kGrasping,          ///< gripper tip centre (Table 5-1)
  kImageCapture,      ///< eye-in-hand camera (Table 5-1)
  kPoseImageCapture,  ///< the held object presented to the pose camera (Table 5-1)
};

/// X_FT of a Table 5-1 tool translation.
Eigen::Isometry3d ThesisToolTransform(ThesisTool tool);
/// X_BT of Table 5-1's initial starting position: (0.430, 0, 0.316) m, pitch 90°.
Eigen::Isometry3d ThesisStartPose();
/// X_BT of Table 5-1's pose position, where the pose camera sees the held object: (0.666, 0.020, 0.410) m, pitch 90°.
Eigen::Isometry3d ThesisPosePositionPose();
/// X_FL of eq. (4-4) with the thesis's L_l = 155 mm: LaserInFlange(MountModel{})
/// (grasp/core/workcell_model.hpp); the light plane is its X–Y plane (laser.hpp).
Eigen::Isometry3d ThesisLaserPose();

}  // namespace grasp

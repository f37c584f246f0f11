#pragma once
// A capture: everything the modelling of thesis ch. 5 reads — the nine
// images of §5.2.2 with the calibration of each viewpoint (§4.4), and the
// laser-scan frames of §5.3.2 with the vertical laser-plane calibration
// (Figure 4-11) and each frame's scan position ((5-7): the frames are
// d = v_laser / f_laser_cam apart). Made by the capture procedure
// (capture_procedure.hpp) on any backends, stored as a folder
// (capture_io.hpp, docs/formats.md), read by BuildModel (model.hpp).
//
// The calibrations are the ones the calibration procedure produced, never a
// simulator's true cameras: a capture holds nothing a real workcell would not
// know. Every camera's extrinsics are in w.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "grasp/camera/calibration_procedure.hpp"
#include "grasp/camera/tsai_camera.hpp"
#include "grasp/hardware/image.hpp"

namespace grasp {

/// One model-building image (§5.2.2): "overhead" or "slanted_1" … "slanted_8".
struct CaptureView {
  std::string name;
  /// R, G, B (or grey) as the camera delivered it.
  Image image;
  /// The viewpoint's calibration, extrinsics in w.
  TsaiCamera camera;
};

/// One laser-scan image (§5.3.2 step 2).
struct LaserFrame {
  Image image;
  /// Displacement of camera and laser since the calibration pose, in w
  /// (the scan moves along −X_w: (−k·d, 0, 0) for frame k). [m]
  Eigen::Vector3d displacement_W = Eigen::Vector3d::Zero();
};

struct LaserScan {
  /// The vertical-plane calibration (Figure 4-11) at the scan's calibration pose.
  LaserPlaneCalibration calibration;
  std::vector<LaserFrame> frames;
  /// v_laser (Table 5-1: 30 mm/s), as driven. [m/s]
  double speed_mps = 0.03;
  /// f_laser_cam (Table 5-1: 30 frames/s), as driven. [1/s]
  double frame_rate_hz = 30.0;
};

struct Capture {
  /// The view centre c (x_w, y_w over the object) the viewpoints were centred on. [m]
  Eigen::Vector2d centre_W = Eigen::Vector2d::Zero();
  /// The overhead view first, then the slanted views that were reached.
  std::vector<CaptureView> views;
  /// Viewpoints the arm could not reach, by name, with the arm's reason.
  std::vector<std::string> skipped;
  /// The scan; empty for a silhouette-only capture.
  std::optional<LaserScan> laser;
};

}  // namespace grasp

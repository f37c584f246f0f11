#pragma once
// Test and benchmark helper for the laser suites (no simulator): the vertical
// laser plane x_w = 0 calibrated with the simulated scan view's geometry
// (sim/views.hpp LaserScanView, which test_carving must not link): the camera
// 0.15 m towards +x_w of the plane, 0.30 m above the table, looking at the
// stripe's centre 15 mm up, image x along +y_w; f = 6 mm, κ1 = 2000 m⁻².
#include <Eigen/Geometry>

#include "grasp/camera/calibration_procedure.hpp"
#include "grasp/camera/sensor.hpp"
#include "grasp/camera/tsai_camera.hpp"

namespace grasp::testing {

inline LaserPlaneCalibration ScanViewCalibration() {
  TsaiCamera camera = NominalCamera(SensorConstants{}, 6e-3);
  camera.kappa1_per_m2 = 2000.0;
  const Eigen::Vector3d eye(0.15, 0.0, 0.30);
  const Eigen::Vector3d z = (Eigen::Vector3d(0.0, 0.0, 0.015) - eye).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << x, z.cross(x), z;
  X_WC.translation() = eye;
  LaserPlaneCalibration calibration;
  calibration.X_WP = VerticalPlaneFrame(0.0);
  calibration.camera_P = camera;
  calibration.camera_P.SetPoseInWorld(calibration.X_WP.inverse() * X_WC);
  return calibration;
}

}  // namespace grasp::testing

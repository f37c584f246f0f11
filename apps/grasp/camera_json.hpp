#pragma once
// A Tsai camera (thesis §4.3.1, grasp/camera/tsai_camera.hpp) as the `grasp`
// commands print it: `grasp calibrate` (the camera it found) and `grasp render`
// (the simulator's true camera) write the same object, with the keys of the
// calibration YAML (libgrasp/camera/calibration_io.cpp, docs/camera.md) so
// that a printed camera and a saved one read alike.
#include <nlohmann/json.hpp>

#include "grasp/camera/tsai_camera.hpp"

namespace grasp::cli {

/// {sensor: {Ncx, Nfx, dx_m, dy_m, width_px, height_px}, f_m, kappa1_per_m2, sx, Cx_px, Cy_px,
///  R (row-major 3 × 3, R_CW), T_m (T_CW), R_rpy_rad, X_WC (4 × 4: the camera's pose in the world)}.
nlohmann::json CameraJson(const TsaiCamera& camera);

}  // namespace grasp::cli

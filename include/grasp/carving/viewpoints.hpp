#pragma once
// The viewpoints the model is built from (thesis §5.2.2, (5-1 … 5-6),
// Table 5-1, Figure 5-2) and the laser plane of the scan (§5.3.2), in w
// (table top z = 0). Pure geometry: what the capture procedure
// (capture_procedure.hpp) commands the arm to, on a real cell or the simulated one.
//
// The view centre c is z_drop = 15 mm above the table over the object; the
// overhead image looks straight down (z_C = −z_w) from h = 309 mm above c;
// the eight slanted images lie on the circle of radius d_c = h sin θ_im =
// 154.5 mm at h_c = h cos θ_im = 267.6 mm above c (θ_im = π/6, (5-3, 5-4)),
// at θ_k = −1.92 + (k − 1) π/6 rad, k = 1 … 8 (5-6), each looking at c. θ is
// measured about z_w from +x_w, the direction from the drop region towards
// the robot base (eq. 4-1 puts the base at the world origin), so the
// unreachable far side of the object (θ near π) is the gap in (5-6). A
// slanted view is the overhead camera turned rigidly: first about the
// horizontal axis (c, +y_w) by θ_im, then about (c, z_w) by θ_k — the robot's
// tool rotation of §5.2.2. Image axes of the overhead view: x_C (columns)
// along +y_w, y_C (rows) along +x_w. (5-1)'s h = z_i − (z_shift + z_drop) and
// (5-5)'s tool offset t_z_im are the robot program's way to reach these
// poses; with the camera as the arm's tool frame (X_FC, (4-3)) we command the
// poses themselves.
//
// Laser scan (§5.3.2): the wrist is turned so the laser plane is vertical
// and parallel to y_w (the plane x_w = x_plane), the emitter laser_height_m
// above the table over the view centre's y, its fan pointing down.
//
//   const Eigen::Isometry3d X_WC = grasp::SlantedCameraPose(1, {-0.545, 0.0});
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "grasp/core/options.hpp"

namespace grasp {

struct ViewOptions {
  /// h: distance of the overhead and slanted cameras from the view centre (Table 5-1: 309 mm). [m]
  double h_m = 0.309;
  /// z_drop: height of the view centre above the table (Table 5-1: 15 mm). [m]
  double z_drop_m = 0.015;
  /// θ_im: slant of the eight views from the vertical (Table 5-1: π/6). [rad]
  double theta_im_rad = 0.5235987755982988;
  /// θ of the first slanted view (5-6), Table 5-1: −1.92 rad. [rad]
  double theta_initial_rad = -1.92;
  /// Step of θ between slanted views (5-6), Table 5-1: π/6. [rad]
  double theta_step_rad = 0.5235987755982988;
  /// Height of the overview camera that sees the whole playfield (§4.4; ours). [m]
  double overview_height_m = 0.60;
  /// Laser scan: height of the laser emitter above the table (ours). [m]
  double laser_height_m = 0.30;
};

/// The YAML group "views" of ViewOptions.
OptionGroup DescribeViewOptions(ViewOptions& options);
/// Throws InvalidArgumentError naming the field for a non-positive distance or a non-finite value.
void ValidateViewOptions(const ViewOptions& options);

/// Number of slanted views of (5-6).
inline constexpr int kSlantedViewCount = 8;

/// X_WC of the overhead image over `centre_W` (x_w, y_w of the object). [m]
Eigen::Isometry3d OverheadCameraPose(const Eigen::Vector2d& centre_W, const ViewOptions& options = {});
/// X_WC of slanted image k = 1 … 8 (5-6). Throws InvalidArgumentError for another k.
Eigen::Isometry3d SlantedCameraPose(int k, const Eigen::Vector2d& centre_W, const ViewOptions& options = {});
/// X_WC of the overview: straight down from overview_height_m over `centre_W`.
Eigen::Isometry3d OverviewCameraPose(const Eigen::Vector2d& centre_W, const ViewOptions& options = {});
/// X_WL of the scan's laser: the plane x_w = x_plane_m (z_L = +x_w), the fan's
/// centre x_L = −z_w, the emitter laser_height_m above the table at y_w = y_centre_m.
Eigen::Isometry3d LaserPlanePose(double x_plane_m, double y_centre_m, const ViewOptions& options = {});

/// X_WC of a camera at `eye_W` looking at `target_W`, its x axis (image
/// columns) as close as possible to `x_hint_W`. Throws InvalidArgumentError if
/// eye and target coincide or the hint is parallel to the line of sight.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                         const Eigen::Vector3d& x_hint_W);

}  // namespace grasp

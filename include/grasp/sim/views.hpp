#pragma once
// The simulated workcell's cameras and the viewpoints the thesis takes images
// from (thesis §3.1, §4.4, §5.2.2, §5.3.2, §7.3).
//
// Cameras. Both are Point Grey Dragonfly2 units (648 × 488, 7.4 µm, §3.1)
// described by the library's own Tsai model (grasp/camera/tsai_camera.hpp),
// so an image rendered through them and a calibration of that image speak
// the same model. The thesis prints no calibrated values; ours:
//  - eye-in-hand: f = 6 mm (inside the 3.5–8 mm lens range), κ1 = 2000 /m²
//    (barrel distortion of ≈ 1.8 % at the image corner), image centre a few
//    pixels off the middle (326.3, 240.8), s_x = 1;
//  - pose camera: f = 25 mm (§3.1), κ1 = 300 /m², centre (321.4, 246.7).
//
// Viewpoints, all in w (table top z = 0). The §5.2.2 geometry (Figure 5-2,
// Table 5-1): the view centre c is z_drop = 15 mm above the table over the
// object; the overhead image looks straight down (z_C = −z_w) from h = 309 mm
// above c; the eight slanted images lie on the circle of radius
// d_c = h sin θ_im = 154.5 mm at h_c = h cos θ_im = 267.6 mm above c
// (θ_im = π/6, (5-3, 5-4)), at θ_k = −1.92 + (k − 1) π/6 rad, k = 1 … 8 (5-6),
// each looking at c. θ is measured about z_w from +x_w, the direction from
// the drop region towards the robot base (eq. 4-1 puts the base at the world
// origin), so the unreachable far side of the object (θ near π) is the gap
// in (5-6). A slanted view is the overhead camera turned rigidly: first about
// the horizontal axis (c, +y_w) by θ_im, then about (c, z_w) by θ_k — the
// robot's tool rotation of §5.2.2. Image axes of the overhead view: x_C (columns)
// along +y_w, y_C (rows) along +x_w.
//
// We place the cameras by this geometry, not through the arm's kinematic
// chain (4-1 … 4-4): the thesis calibrates every viewpoint separately because
// the robot's positioning was not accurate enough to derive one from another
// (§4.4), and so does the simulated workcell (docs/sim.md).
//
// Laser scan (§5.3.2): the wrist is turned so the laser plane is vertical and
// parallel to y_w (the plane x_w = x_plane); the laser emitter is
// laser_height_m above the table at (x_plane, y_c), its fan pointing down;
// the camera rides on the same end effector laser_baseline_m towards +x_w at
// the same height, looking at the stripe's centre z_drop above the table. Our
// numbers (0.15 m baseline, 0.30 m height: a 27° triangulation angle) stand
// in for the thesis's L_l = 155 mm mount (4-4) at 240°.
//
// Pose camera (§3.1, §7.3): fixed beside the robot controller, looking
// horizontally along +y_w at the pose position (Table 5-1's tip centre
// (666, 20, 410) mm in rb, i.e. (−0.666, −0.020, 0.410) m in w) from
// pose_camera_distance_m — both facts of the cell's PoseStationModel
// (grasp/core/workcell_model.hpp); rows run down z_w. At 0.60 m a 12 mm ring target
// is ≈ 68 px across, inside the 170–280 px boundary lengths of §7.6.2.2.
//
//   grasp::TsaiCamera camera = grasp::SimEyeInHandCamera();
//   camera.SetPoseInWorld(grasp::SlantedCameraPose(1, {-0.545, 0.0}));
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "grasp/camera/tsai_camera.hpp"
#include "grasp/core/options.hpp"
#include "grasp/core/workcell_model.hpp"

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
  /// Laser scan: horizontal offset of the camera from the laser plane, along +x_w (ours). [m]
  double laser_baseline_m = 0.15;
  /// Laser scan: height of the camera and the laser emitter above the table (ours). [m]
  double laser_height_m = 0.30;
};

/// The YAML group "views" of ViewOptions.
OptionGroup DescribeViewOptions(ViewOptions& options);
/// Throws InvalidArgumentError naming the field for a non-positive distance or a non-finite value.
void ValidateViewOptions(const ViewOptions& options);

/// Number of slanted views of (5-6).
inline constexpr int kSlantedViewCount = 8;

/// The eye-in-hand camera's intrinsics (see the overview); pose = identity.
TsaiCamera SimEyeInHandCamera();
/// The pose camera's intrinsics; pose = identity (see PoseCameraPose).
TsaiCamera SimPoseCamera();

/// X_WC of the overhead image over `centre_W` (x_w, y_w of the object). [m]
Eigen::Isometry3d OverheadCameraPose(const Eigen::Vector2d& centre_W, const ViewOptions& options = {});
/// X_WC of slanted image k = 1 … 8 (5-6). Throws InvalidArgumentError for another k.
Eigen::Isometry3d SlantedCameraPose(int k, const Eigen::Vector2d& centre_W, const ViewOptions& options = {});
/// X_WC of the overview: straight down from overview_height_m over `centre_W`.
Eigen::Isometry3d OverviewCameraPose(const Eigen::Vector2d& centre_W, const ViewOptions& options = {});

/// Camera and laser of one laser-scan image.
struct LaserScanPose {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  /// The laser frame: its x–y plane is the light (z_L = +x_w), x_L = −z_w the fan's centre, emitter at the origin.
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
};
/// The laser plane at x_w = x_plane_m, the stripe centred on y_w = y_centre_m.
LaserScanPose LaserScanView(double x_plane_m, double y_centre_m, const ViewOptions& options = {});

/// X_WP: the pose camera, looking along +y_w at the cell's pose position
/// (grasp/core/workcell_model.hpp) from station.pose_camera_distance_m.
Eigen::Isometry3d PoseCameraPose(const PoseStationModel& station = {});

/// A viewpoint by name, as `grasp render --view` and the sim_camera backend take it.
enum class ViewKind {
  kOverhead,  ///< "overhead"
  kSlanted,   ///< "slanted:K", K = 1 … 8
  kOverview,  ///< "overview"
  kLaser,     ///< "laser:X": the laser plane X metres from the view centre along x_w, |X| ≤ 1
  kPose,      ///< "pose": the pose camera
};
struct ViewSpec {
  ViewKind kind = ViewKind::kOverhead;
  int slanted = 0;              ///< K of "slanted:K"
  double laser_offset_m = 0.0;  ///< X of "laser:X" [m]
};
/// Parses a view name; throws InvalidArgumentError "view 'NAME': expected …" otherwise.
ViewSpec ParseViewSpec(const std::string& text);
/// The eye-in-hand camera's X_WC for an overhead, slanted, overview or laser view centred on
/// `centre_W`; the pose camera's for kPose (its pose does not depend on the centre).
Eigen::Isometry3d ViewCameraPose(const ViewSpec& view, const Eigen::Vector2d& centre_W,
                                 const ViewOptions& options = {}, const PoseStationModel& station = {});

/// X_WC of a camera at `eye_W` looking at `target_W`, its x axis (image
/// columns) as close as possible to `x_hint_W`. Throws InvalidArgumentError if
/// eye and target coincide or the hint is parallel to the line of sight.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                         const Eigen::Vector3d& x_hint_W);

}  // namespace grasp

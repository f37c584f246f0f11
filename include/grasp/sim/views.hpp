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
// Viewpoints: grasp/carving/viewpoints.hpp (the §5.2.2 geometry, (5-1 … 5-6),
// the scan's laser plane), shared with the capture procedure. Here the
// simulator's own: ViewCameraPose by name, the pose camera, and the scan
// rig's camera — baseline kSimLaserBaselineM towards +x_w of the laser plane
// at the emitter's height, looking at the stripe's centre z_drop above the
// table (a 27° triangulation angle with the 0.30 m emitter height; ours,
// standing in for the thesis's L_l = 155 mm mount (4-4) at 240°, whose
// camera of (4-3) with our 6 mm lens would not see the stripe).
//
// Pose camera (§3.1, §7.3): fixed beside the robot controller, looking
// along +y_w and up by pose_camera_elevation_rad (35°) at the middle of the
// jaws, pose_camera_aim_height_m (30 mm) above the pose position (Table 5-1's tip centre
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
#include "grasp/carving/viewpoints.hpp"
#include "grasp/core/options.hpp"
#include "grasp/core/workcell_model.hpp"

namespace grasp {

/// The simulated scan rig: the camera's offset from the laser plane along +x_w (ours; see the overview). [m]
inline constexpr double kSimLaserBaselineM = 0.15;



/// The eye-in-hand camera's intrinsics (see the overview); pose = identity.
TsaiCamera SimEyeInHandCamera();
/// The pose camera's intrinsics; pose = identity (see PoseCameraPose).
TsaiCamera SimPoseCamera();


/// Camera and laser of one laser-scan image.
struct LaserScanPose {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  /// The laser frame: its x–y plane is the light (z_L = +x_w), x_L = −z_w the fan's centre, emitter at the origin.
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
};
/// The laser plane at x_w = x_plane_m (LaserPlanePose), the stripe centred on y_w = y_centre_m; the camera
/// baseline_m towards +x_w of the plane at the emitter's height, looking at the stripe's centre z_drop above the table.
LaserScanPose LaserScanView(double x_plane_m, double y_centre_m, const ViewOptions& options = {},
                            double baseline_m = kSimLaserBaselineM);

/// X_WP: the pose camera, looking along +y_w and up by station.pose_camera_elevation_rad at the point
/// station.pose_camera_aim_height_m above the cell's pose position (grasp/core/workcell_model.hpp), from
/// station.pose_camera_distance_m.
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


}  // namespace grasp

#pragma once
// The capture procedure (thesis §3.2 step 1, §4.4, §5.2.2, §5.3.2): drives
// the hardware interfaces — Arm, Camera, Laser (grasp/hardware/) — so it
// runs unchanged on the simulated backends (grasp/sim/sim_rig.hpp) and on
// any plug-in backend of a real cell.
//
// 1. Calibration (§4.4), once per cell, from dot-grid images
//    (CalibrateViewpoints, CalibrateScanLaser). The card lies on the table
//    around the calibration centre c0 (the middle of the drop region), its
//    first dot on a known mark, its yaw about z_w unknown; the arm takes the
//    camera to every viewpoint centred on c0. Step 1: the view closest to
//    "directly forward of the robot" (§4.4; slanted_5, θ = 0.17 rad) is
//    calibrated in the card's temporary frame and the card's yaw in w found
//    from the camera's nominal orientation (CalibrateInWorldFrame). Step 2:
//    every viewpoint (overhead included, with the f of step 1: it looks
//    straight down, the degenerate case under (4-38)) is calibrated on its
//    own with the dots in w, the grid's labels settled against the camera the
//    arm predicts (ResolveGridLabels). Step 3 (Figure 4-11): the card stands
//    in the laser plane at the scan's calibration pose and the camera is
//    calibrated in the plane's frame P (CalibrateLaserPlane).
// 2. Views (§5.2.2): the camera is the arm's tool (X_FC, (4-3)); the arm
//    takes it to the overhead pose and the eight slanted poses (5-1 … 5-6)
//    centred on the object, capturing one image at each. A viewpoint the arm
//    cannot reach is skipped and reported. Each view's calibration is its
//    calibration at c0 moved with the camera by the arm's translation from
//    c0 to the object's centre — the only motion the calibration does not
//    see, a pure translation the arm makes well; the arm's repeatability
//    error (a different error at every move) stays unmodelled, as on the robot.
// 3. Laser scan (§5.3.2): the laser is the arm's tool (X_FL, the Laser's
//    PlanePose()); its plane x_w = const starts at the model's X_w boundary
//    (step 1) plus a margin and steps along −X_w by d = v_laser / f_laser_cam
//    (5-7; Table 5-1: 30 mm/s, 30 frames/s, 1 mm), one frame per step. The
//    Arm interface blocks until a move ends, so the scan is step-and-shoot at
//    v_laser; each frame's displacement from the calibration pose is read
//    back from the arm (ReadToolPose), not assumed.
//
//   grasp::ViewpointCalibration cal = grasp::CalibrateViewpoints(arm, camera, X_FC, card, {});
//   grasp::Capture capture = grasp::CaptureViews(arm, camera, cal, X_FC, centre_W, {});
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "grasp/camera/calibration.hpp"
#include "grasp/camera/calibration_procedure.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "grasp/camera/tsai_camera.hpp"
#include "grasp/carving/capture.hpp"
#include "grasp/carving/model.hpp"
#include "grasp/carving/viewpoints.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/options.hpp"
#include "grasp/hardware/arm.hpp"
#include "grasp/hardware/camera.hpp"
#include "grasp/hardware/laser.hpp"

namespace grasp {

/// Thrown when a device fails in a way the procedure cannot work around (a
/// fault, a timeout, no frame); the message names the step and the device's reason.
class CaptureError : public Error {
 public:
  using Error::Error;
};

struct CaptureOptions {
  /// The viewpoints (Table 5-1).
  ViewOptions views;
  /// Speed of the moves between viewpoints (ours). [m/s]
  double move_speed_mps = 0.25;
  /// v_laser: speed of the scan (Table 5-1: 30 mm/s). [m/s]
  double laser_speed_mps = 0.03;
  /// f_laser_cam: frames per second of the scan (Table 5-1: 30). [1/s]
  double laser_frame_rate_hz = 30.0;
  /// The scan starts this far beyond the model's X_w boundary and ends this far beyond the other (ours). [m]
  double scan_margin_m = 0.005;
  /// Most frames of one scan (a guard against a runaway model). [count]
  int max_laser_frames = 600;
  /// Time limit of one move. [s]
  double move_timeout_s = 60.0;
  /// Time limit of one capture. [s]
  double capture_timeout_s = 1.0;
  /// Largest factor by which RunCapture may move the viewpoints away from the
  /// object (h, d_c and h_c of Table 5-1 scaled alike) when the object does not
  /// fit in the overhead image (ours: Table 5-1's h suits 50–85 mm objects and
  /// sees ≈ 250 × 186 mm of table; 1 = never). [ratio]
  double max_view_scale = 2.0;
};
/// The YAML group "capture".
OptionGroup DescribeCaptureOptions(CaptureOptions& options);
/// Throws InvalidArgumentError naming the field.
void ValidateCaptureOptions(const CaptureOptions& options);

/// d_laser_cam = v_laser / f_laser_cam (5-7). [m]
double LaserFrameSpacing(const CaptureOptions& options);

/// The card for §4.4 steps 1–2, lying on the table: 9 × 7 dots 15 mm apart, 3 mm dots (ours: the
/// thesis's 5 × 5 grid at 20 mm leaves the lens's edges unconstrained, and a 9 × 7 grid at 20 mm
/// does not fit in the slanted views).
DotGridOptions TableCalibrationCard();
/// The card for step 3, standing in the laser plane (Figure 4-11): seen at ≈ 62° from its normal,
/// so 7 × 5 dots 20 mm apart, 4 mm dots, and a lower red threshold (its lowest rows are dimly lit) (ours).
DotGridOptions PlaneCalibrationCard();

/// How the calibration card lies (what the person who laid it knows).
struct CalibrationCard {
  DotGridOptions grid;
  /// Where dot (0, 0) lies on the table (the mark it was put on), in w. [m]
  Eigen::Vector2d first_dot_W = Eigen::Vector2d::Zero();
  /// The yaw the card was meant to be laid at (its rows along x_w: 0); the
  /// procedure finds the actual one (§4.4 step 1). [rad]
  double nominal_yaw_rad = 0.0;
};

struct ViewpointCalibrationOptions {
  /// Views centred on c0.
  ViewOptions views;
  /// The centre c0 of the calibrated viewpoints: the middle of the drop region ((8-1, 8-2) via (4-1)). [m]
  Eigen::Vector2d centre_W{-0.545, 0.0};
  /// The view of §4.4 step 1 ("directly forward of the robot"). []
  std::string world_frame_view = "slanted_5";
  /// The sensor and a nominal lens: the starting point of each calibration.
  TsaiCamera nominal;
  /// Per-view Tsai options (default: Willson's full optimisation).
  CalibrationOptions calibration = [] {
    CalibrationOptions o;
    o.full_optimisation = true;
    return o;
  }();
  /// One lens for every viewpoint (ours, beyond the thesis: the lens is not
  /// touched between views): after the per-view calibrations, f, κ1, C_x, C_y
  /// are refined jointly over the slanted views (CalibrateMultiViewTsai) and
  /// the overhead view is recalibrated with the joint f (starting from the
  /// joint C). A single view pins the image centre
  /// down to a few pixels only (docs/sim-cameras.md), which at the object's
  /// height above the card is a millimetre or more. false: each view on its own, as §4.4.
  bool joint_intrinsics = true;
  double move_speed_mps = 0.25;
  double move_timeout_s = 60.0;
  double capture_timeout_s = 1.0;
};

/// One calibrated viewpoint.
struct CalibratedView {
  std::string name;
  TsaiCamera camera;  ///< extrinsics in w
  CalibrationErrors errors;
  int dots = 0;
};

/// What §4.4 leaves behind for the capture procedure.
struct ViewpointCalibration {
  /// c0. [m]
  Eigen::Vector2d centre_W = Eigen::Vector2d::Zero();
  std::vector<CalibratedView> views;
  /// Views whose pose the arm could not reach or whose grid was not found, with the reason.
  std::vector<std::string> skipped;
  /// The card's frame in w found by step 1.
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  /// The laser plane (step 3), with its x_w = the calibration plane.
  std::optional<LaserPlaneCalibration> laser;
  /// Where the laser frame was at step 3 (the scan's displacements are measured from it). [m]
  Eigen::Isometry3d X_WL_calibration = Eigen::Isometry3d::Identity();
  /// The viewpoint geometry the views were calibrated at (centred on centre_W).
  ViewOptions view_options;

  /// The view by name, or nullptr.
  [[nodiscard]] const CalibratedView* Find(const std::string& name) const;
};

/// §4.4 steps 1–2 (see the overview). `X_FC` is the camera's mount on the
/// flange (the tool transform for image capture), `X_WB` the robot base in w
/// ((4-1): RobotBaseInWorldPose()). Throws CaptureError when step 1 fails
/// (the grid not found in the step-1 view) or a device fails.
ViewpointCalibration CalibrateViewpoints(Arm& arm, Camera& camera, const Eigen::Isometry3d& X_WB,
                                         const Eigen::Isometry3d& X_FC, const CalibrationCard& card,
                                         const ViewpointCalibrationOptions& options = {});

/// §4.4 step 3 (Figure 4-11): the card stands in the plane of the laser at
/// LaserPlanePose(c0.x, c0.y), dot (0, 0) at `first_dot_P` of the plane frame
/// P = VerticalPlaneFrame(c0.x, …) (x_P = +y_w, y_P = +z_w). The laser is the
/// arm's tool (X_FL); the camera rides along. Fills `calibration.laser`.
void CalibrateScanLaser(Arm& arm, Camera& camera, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_FL,
                        const Eigen::Isometry3d& X_FC, const Eigen::Isometry3d& X_WP, const DotGridOptions& grid,
                        ViewpointCalibration& calibration, const ViewpointCalibrationOptions& options = {});

/// The calibrated camera of a viewpoint at c0, moved by `shift_W` (the arm's
/// translation from c0 to the capture's centre). [m]
TsaiCamera ShiftedCamera(const TsaiCamera& camera, const Eigen::Vector3d& shift_W);

/// The calibration of viewpoint `name` carried to the commanded pose `X_WC`:
/// the calibrated camera moved by the translation from the pose it was
/// calibrated at (its viewpoint centred on c0 under `view_options`) to X_WC.
/// A translation is all a calibration may follow: throws InvalidArgumentError
/// when X_WC is turned from the calibrated viewpoint (other θ_im, θ_k) or the
/// view is not calibrated.
TsaiCamera CalibratedCameraAt(const ViewpointCalibration& calibration, const std::string& name,
                              const Eigen::Isometry3d& X_WC);

/// `views` with the viewpoints `scale` times as far from their centre (h_m × scale). Throws
/// InvalidArgumentError unless scale is finite and positive.
ViewOptions ScaledViews(const ViewOptions& views, double scale);

/// §5.2.2: the overhead and eight slanted images centred on `centre_W`, at the
/// viewpoints of `options.views` (which may be farther than the calibrated ones,
/// ScaledViews; the angles must be the calibrated ones). Views the arm cannot
/// reach, or that have no calibration, are skipped and listed. Throws
/// CaptureError when a device fails otherwise.
Capture CaptureViews(Arm& arm, Camera& camera, const ViewpointCalibration& calibration, const Eigen::Isometry3d& X_WB,
                     const Eigen::Isometry3d& X_FC, const Eigen::Vector2d& centre_W, const CaptureOptions& options = {});

/// §5.3.2 steps 1–2: the scan from x_start_m down to x_end_m (x_start > x_end), the
/// stripe centred on y_centre_m; the laser on during the scan, off after.
/// Throws InvalidArgumentError when there is no laser calibration, CaptureError
/// when the start is out of reach or a device fails; a step out of reach ends the scan.
LaserScan ScanLaser(Arm& arm, Camera& camera, Laser& laser, const ViewpointCalibration& calibration,
                    const Eigen::Isometry3d& X_WB, double x_start_m, double x_end_m, double y_centre_m,
                    const CaptureOptions& options = {});


/// Where the object is, from one image: the centroid of its silhouette
/// (silhouette.hpp) met with the plane z_w = z_m through `camera`'s
/// calibration, and the silhouette's status (touches_border: the object may
/// be cut off, look again from the centre found). nullopt when no object.
struct ObjectLocation {
  Eigen::Vector2d centre_W = Eigen::Vector2d::Zero();
  bool whole = false;  ///< the silhouette did not touch the image border
  std::string reason;  ///< the silhouette's status line
  /// The silhouette's bounding box as a fraction of the image's width and height (≤ 1). []
  Eigen::Vector2d extent = Eigen::Vector2d::Zero();
};
std::optional<ObjectLocation> LocateObject(const Image& image, const TsaiCamera& camera, double z_m,
                                           const ModelOptions& model_options);

/// What RunCapture did besides the capture itself.
struct CaptureReport {
  /// The centres the overhead image was taken at while finding the object (c0 first). [m]
  std::vector<Eigen::Vector2d> search_W;
  /// The silhouette model's X_w range the scan was planned from. [m]
  double model_x_min_m = 0.0;
  double model_x_max_m = 0.0;
  /// How many times Table 5-1's distances the views were taken at (1: the object fitted). [ratio]
  double view_scale = 1.0;
  /// The silhouette model the scan was planned from (BuildModel without the laser or diagnostics);
  /// empty without a laser scan.
  std::optional<ModelResult> silhouette_model;
};

/// §3.2 step 1 whole: the overhead image at c0 finds the object (moving over
/// it and looking again, at most `max_search` times, while the object touches
/// the image border or is off centre; when nothing is seen at all, the
/// overhead positions 0.2 m to either side in y_w and 0.15 m in x_w are
/// looked at in turn). An object that touches the border when centred on, in
/// two images in a row, or while its visible part spans 70 % of the image, is
/// too big for the view: the viewpoints move back (ScaledViews, re-centring
/// at the same time) until its box fills at most 80 % of the image, up to
/// `options.max_view_scale` (each step at least 1.25×, one more image each). Then CaptureViews centred on
/// it at that scale; with a laser, the
/// silhouette model (BuildModel without laser) gives the scan's X_w range
/// and ScanLaser scans it (stripe centred on the object's y). Throws
/// CaptureError when the object is not found or a device fails.
Capture RunCapture(Arm& arm, Camera& camera, Laser* laser, const ViewpointCalibration& calibration,
                   const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_FC, const CaptureOptions& options,
                   const ModelOptions& model_options, CaptureReport* report = nullptr, int max_search = 3);

}  // namespace grasp

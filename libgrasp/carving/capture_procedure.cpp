#include "grasp/carving/capture_procedure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "grasp/carving/capture_io.hpp"
#include "grasp/carving/laser_refinement.hpp"
#include "grasp/carving/model.hpp"
#include "grasp/carving/silhouette.hpp"
#include "grasp/core/error.hpp"

namespace grasp {
namespace {

/// The arm's tool (the camera or the laser) to X_WT_goal; the Status of the move.
Status MoveToolTo(Arm& arm, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_FT,
                  const Eigen::Isometry3d& X_WT_goal, double speed_mps, double timeout_s) {
  if (const Status s = arm.SetToolTransform(X_FT); !s.IsOk()) return s;
  return arm.MoveTo(X_WB.inverse() * X_WT_goal, speed_mps, timeout_s);
}

Image CaptureOrThrow(Camera& camera, double timeout_s, const std::string& step) {
  CaptureResult shot = camera.Capture(timeout_s);
  if (!shot.status.IsOk()) throw CaptureError(fmt::format("{}: the camera gave no image: {}", step, shot.status.ToString()));
  return std::move(shot.image);
}

/// The viewpoint poses of a centre, by name, in model-building order.
std::vector<std::pair<std::string, Eigen::Isometry3d>> ViewPoses(const Eigen::Vector2d& centre_W, const ViewOptions& views) {
  std::vector<std::pair<std::string, Eigen::Isometry3d>> poses;
  poses.emplace_back("overhead", OverheadCameraPose(centre_W, views));
  for (int k = 1; k <= kSlantedViewCount; ++k) poses.emplace_back(SlantedViewName(k), SlantedCameraPose(k, centre_W, views));
  return poses;
}

/// The optical axis within 5° of −z_w: the target is parallel to the image plane (the case under (4-38)).
bool LooksStraightDown(const Eigen::Isometry3d& X_WC) {
  return std::abs(X_WC.linear().col(2).z()) > std::cos(5.0 * std::numbers::pi / 180.0);
}

TsaiCamera PredictedCamera(const TsaiCamera& nominal, const Eigen::Isometry3d& X_WC) {
  TsaiCamera camera = nominal;
  camera.SetPoseInWorld(X_WC);
  return camera;
}

}  // namespace

OptionGroup DescribeCaptureOptions(CaptureOptions& o) {
  return OptionGroup{
      "capture",
      {NumberField("move_speed_mps", o.move_speed_mps, 1e-4, 10.0, "m/s", "speed of the moves between viewpoints (ours)"),
       NumberField("laser_speed_mps", o.laser_speed_mps, 1e-4, 1.0, "m/s", "v_laser: scan speed (Table 5-1: 30 mm/s)"),
       NumberField("laser_frame_rate_hz", o.laser_frame_rate_hz, 0.1, 1000.0, "1/s",
                   "f_laser_cam: frames per second of the scan (Table 5-1: 30)"),
       NumberField("scan_margin_m", o.scan_margin_m, 0.0, 0.2, "m", "scan starts and ends this far beyond the model (ours)"),
       IntegerField("max_laser_frames", o.max_laser_frames, 1, 100000, "most frames of one scan"),
       NumberField("move_timeout_s", o.move_timeout_s, 1e-3, 3600.0, "s", "time limit of one move"),
       NumberField("capture_timeout_s", o.capture_timeout_s, 1e-3, 60.0, "s", "time limit of one capture"),
       NumberField("max_view_scale", o.max_view_scale, 1.0, 10.0, "ratio",
                   "farthest the views may move back for an object too big for the overhead image (ours)")}};
}

void ValidateCaptureOptions(const CaptureOptions& options) {
  CaptureOptions copy = options;
  const OptionGroup group = DescribeCaptureOptions(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
  ValidateViewOptions(options.views);
}

double LaserFrameSpacing(const CaptureOptions& options) {
  return LaserFrameSpacing(options.laser_speed_mps, options.laser_frame_rate_hz);
}

DotGridOptions TableCalibrationCard() {
  DotGridOptions grid;
  grid.cols = 9;
  grid.rows = 7;
  grid.spacing_m = 0.015;
  grid.dot_diameter_m = 0.003;
  return grid;
}

DotGridOptions PlaneCalibrationCard() {
  DotGridOptions grid;
  grid.cols = 7;
  grid.rows = 5;
  grid.spacing_m = 0.020;
  grid.dot_diameter_m = 0.004;
  grid.lattice_tolerance = 0.4;
  grid.min_red = 35;
  grid.min_red_margin = 20;
  return grid;
}

const CalibratedView* ViewpointCalibration::Find(const std::string& name) const {
  const auto it = std::find_if(views.begin(), views.end(), [&](const CalibratedView& v) { return v.name == name; });
  return it == views.end() ? nullptr : &*it;
}

TsaiCamera ShiftedCamera(const TsaiCamera& camera, const Eigen::Vector3d& shift_W) {
  // p_C = R (p_W − Δ) + T: the camera moved by Δ sees p_W where the old one saw p_W − Δ.
  TsaiCamera moved = camera;
  moved.T_CW = camera.T_CW - camera.R_CW * shift_W;
  return moved;
}

TsaiCamera CalibratedCameraAt(const ViewpointCalibration& calibration, const std::string& name,
                              const Eigen::Isometry3d& X_WC) {
  const CalibratedView* calibrated = calibration.Find(name);
  if (calibrated == nullptr) throw InvalidArgumentError(fmt::format("capture: view {} is not calibrated", name));
  const auto poses = ViewPoses(calibration.centre_W, calibration.view_options);
  const auto it = std::find_if(poses.begin(), poses.end(), [&](const auto& p) { return p.first == name; });
  if (it == poses.end()) throw InvalidArgumentError(fmt::format("capture: {} is not a viewpoint of §5.2.2", name));
  const Eigen::Isometry3d& X_WC_calibrated = it->second;
  const double turn_rad = Eigen::AngleAxisd(X_WC_calibrated.linear().transpose() * X_WC.linear()).angle();
  if (!(turn_rad < 1e-6)) {
    throw InvalidArgumentError(fmt::format("capture: view {} is turned {:.3g} rad from the pose it was calibrated at "
                                           "(other view angles than the calibration's): recalibrate",
                                           name, turn_rad));
  }
  return ShiftedCamera(calibrated->camera, X_WC.translation() - X_WC_calibrated.translation());
}

ViewOptions ScaledViews(const ViewOptions& views, double scale) {
  if (!(std::isfinite(scale) && scale > 0.0)) {
    throw InvalidArgumentError(fmt::format("view scale {}: expected a finite positive ratio", scale));
  }
  ViewOptions scaled = views;
  scaled.h_m *= scale;
  return scaled;
}

ViewpointCalibration CalibrateViewpoints(Arm& arm, Camera& camera, const Eigen::Isometry3d& X_WB,
                                         const Eigen::Isometry3d& X_FC, const CalibrationCard& card,
                                         const ViewpointCalibrationOptions& options) {
  ViewpointCalibration result;
  result.centre_W = options.centre_W;
  result.view_options = options.views;
  // Every view's image and detection first (one pass of the arm), then the calibrations.
  struct Shot {
    std::string name;
    Eigen::Isometry3d X_WC_nominal;
    GridDetection detection;
  };
  std::vector<Shot> shots;
  for (const auto& [name, X_WC] : ViewPoses(options.centre_W, options.views)) {
    const Status moved =
        MoveToolTo(arm, X_WB, X_FC, X_WC, options.move_speed_mps, options.move_timeout_s);
    if (moved.code == StatusCode::kOutOfReach) {
      result.skipped.push_back(fmt::format("{}: {}", name, moved.ToString()));
      continue;
    }
    if (!moved.IsOk()) throw CaptureError(fmt::format("calibration, view {}: the arm failed: {}", name, moved.ToString()));
    const Image image = CaptureOrThrow(camera, options.capture_timeout_s, "calibration, view " + name);
    GridDetection detection = DetectDotGrid(ImageToMat(image), card.grid);
    if (!detection.ok()) {
      result.skipped.push_back(fmt::format("{}: no dot grid: {}", name, detection.failure));
      continue;
    }
    shots.push_back({name, X_WC, std::move(detection)});
  }

  // Step 1: the card's frame in w from the forward view (its yaw; the origin is the mark).
  const auto first = std::find_if(shots.begin(), shots.end(), [&](const Shot& s) { return s.name == options.world_frame_view; });
  if (first == shots.end()) {
    throw CaptureError(fmt::format("calibration step 1: view {} has no dot-grid image ({})", options.world_frame_view,
                                   result.skipped.empty() ? "not a viewpoint" : result.skipped.back()));
  }
  const Eigen::Vector3d mark_W(card.first_dot_W.x(), card.first_dot_W.y(), 0.0);
  // The dots' temporary frame t has dot (0, 0) at grid origin: put the mark there.
  const Eigen::Vector3d origin_T(card.grid.origin_x_m, card.grid.origin_y_m, 0.0);
  // The detector's labels follow the image; ResolveGridLabels against the nominal card pose
  // puts them in the card's own labelling before step 1 needs them.
  Eigen::Isometry3d X_WT_nominal = Eigen::Isometry3d::Identity();
  X_WT_nominal.linear() = Eigen::AngleAxisd(card.nominal_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WT_nominal.translation() = mark_W - X_WT_nominal.linear() * origin_T;
  const LabelResolution step1_labels = ResolveGridLabels(first->detection, card.grid, X_WT_nominal,
                                                         PredictedCamera(options.nominal, first->X_WC_nominal));
  std::vector<Correspondence> points_T;
  for (const Correspondence& c : step1_labels.correspondences) points_T.push_back({X_WT_nominal.inverse() * c.p_W, c.pixel});
  const WorldFrameCalibration world = CalibrateInWorldFrame(points_T, options.nominal, first->X_WC_nominal.linear().transpose(),
                                                            X_WT_nominal.translation(), options.calibration);
  // The yaw is step 1's; the origin follows from the mark the first dot was laid on.
  result.X_WT.linear() = world.X_WT.linear();
  result.X_WT.translation() = mark_W - result.X_WT.linear() * origin_T;
  const double f_step1 = world.world.camera.f_m;

  // Step 2: every viewpoint on its own, the dots in w.
  std::vector<std::vector<Correspondence>> points_W;
  for (const Shot& shot : shots) {
    const LabelResolution labels =
        ResolveGridLabels(shot.detection, card.grid, result.X_WT, PredictedCamera(options.nominal, shot.X_WC_nominal));
    CalibrationOptions calibration = options.calibration;
    // Straight down at the table: (4-38) cannot separate f from T_z; the lens's f from step 1.
    if (LooksStraightDown(shot.X_WC_nominal)) calibration.known_f_m = f_step1;
    try {
      const CalibrationResult cal =
          CalibrateCoplanarTsai(labels.correspondences, PredictedCamera(options.nominal, shot.X_WC_nominal), calibration);
      result.views.push_back({shot.name, cal.camera, cal.errors, static_cast<int>(labels.correspondences.size())});
      points_W.push_back(labels.correspondences);
    } catch (const Error& e) {
      result.skipped.push_back(fmt::format("{}: calibration failed: {}", shot.name, e.what()));
    }
  }

  // One lens: the slanted views' intrinsics together, then the straight-down views with them.
  if (options.joint_intrinsics) {
    std::vector<std::size_t> slanted;
    for (std::size_t i = 0; i < result.views.size(); ++i) {
      if (!LooksStraightDown(result.views[i].camera.X_WC())) slanted.push_back(i);
    }
    if (slanted.size() >= 2) {
      std::vector<std::vector<Correspondence>> joint_points;
      for (const std::size_t i : slanted) joint_points.push_back(points_W[i]);
      const MultiViewCalibrationResult joint =
          CalibrateMultiViewTsai(joint_points, result.views[slanted.front()].camera, options.calibration);
      for (std::size_t k = 0; k < slanted.size(); ++k) {
        result.views[slanted[k]].camera = joint.cameras[k];
        result.views[slanted[k]].errors = joint.errors[k];
      }
      const TsaiCamera& lens = joint.cameras.front();
      for (std::size_t i = 0; i < result.views.size(); ++i) {
        if (std::find(slanted.begin(), slanted.end(), i) != slanted.end()) continue;
        TsaiCamera start = result.views[i].camera;
        start.cx_px = lens.cx_px;
        start.cy_px = lens.cy_px;
        start.sx = lens.sx;
        CalibrationOptions straight_down = options.calibration;
        straight_down.known_f_m = lens.f_m;
        try {
          const CalibrationResult cal = CalibrateCoplanarTsai(points_W[i], start, straight_down);
          result.views[i].camera = cal.camera;
          result.views[i].errors = cal.errors;
        } catch (const Error& e) {
          result.skipped.push_back(fmt::format("{}: recalibration with the joint lens failed: {}", result.views[i].name, e.what()));
        }
      }
    }
  }
  return result;
}

void CalibrateScanLaser(Arm& arm, Camera& camera, const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_FL,
                        const Eigen::Isometry3d& X_FC, const Eigen::Isometry3d& X_WP, const DotGridOptions& grid,
                        ViewpointCalibration& calibration, const ViewpointCalibrationOptions& options) {
  const Eigen::Isometry3d X_WL = LaserPlanePose(X_WP.translation().x(), calibration.centre_W.y(), options.views);
  const Status moved = MoveToolTo(arm, X_WB, X_FL, X_WL, options.move_speed_mps, options.move_timeout_s);
  if (!moved.IsOk()) throw CaptureError(fmt::format("laser-plane calibration: the arm failed: {}", moved.ToString()));
  const Image image = CaptureOrThrow(camera, options.capture_timeout_s, "laser-plane calibration");
  const GridDetection detection = DetectDotGrid(ImageToMat(image), grid);
  if (!detection.ok()) throw CaptureError(fmt::format("laser-plane calibration: no dot grid: {}", detection.failure));
  // The camera the arm predicts: the laser pose moved back to the flange, then to the camera.
  const Eigen::Isometry3d X_WC_nominal = X_WL * X_FL.inverse() * X_FC;
  const LabelResolution labels = ResolveGridLabels(detection, grid, X_WP, PredictedCamera(options.nominal, X_WC_nominal));
  std::vector<Correspondence> points_P;
  for (const Correspondence& c : labels.correspondences) points_P.push_back({X_WP.inverse() * c.p_W, c.pixel});
  TsaiCamera initial = options.nominal;
  initial.SetPoseInWorld(X_WP.inverse() * X_WC_nominal);
  calibration.laser = CalibrateLaserPlane(points_P, initial, X_WP, options.calibration);
  // Where the laser really is is what the arm reports, not what was asked.
  const PoseReading reading = arm.ReadToolPose();
  if (!reading.status.IsOk()) throw CaptureError(fmt::format("laser-plane calibration: {}", reading.status.ToString()));
  calibration.X_WL_calibration = X_WB * reading.X_BT;
}

Capture CaptureViews(Arm& arm, Camera& camera, const ViewpointCalibration& calibration, const Eigen::Isometry3d& X_WB,
                     const Eigen::Isometry3d& X_FC, const Eigen::Vector2d& centre_W, const CaptureOptions& options) {
  ValidateCaptureOptions(options);
  if (!centre_W.allFinite()) throw InvalidArgumentError("capture: the view centre must be finite");
  Capture capture;
  capture.centre_W = centre_W;
  for (const auto& [name, X_WC] : ViewPoses(centre_W, options.views)) {
    if (calibration.Find(name) == nullptr) {
      capture.skipped.push_back(fmt::format("{}: not calibrated", name));
      continue;
    }
    const TsaiCamera calibrated = CalibratedCameraAt(calibration, name, X_WC);  // before the move: refuses other angles
    const Status moved = MoveToolTo(arm, X_WB, X_FC, X_WC, options.move_speed_mps, options.move_timeout_s);
    if (moved.code == StatusCode::kOutOfReach) {
      capture.skipped.push_back(fmt::format("{}: {}", name, moved.ToString()));
      continue;
    }
    if (!moved.IsOk()) throw CaptureError(fmt::format("capture, view {}: the arm failed: {}", name, moved.ToString()));
    capture.views.push_back(
        {name, CaptureOrThrow(camera, options.capture_timeout_s, "capture, view " + name), calibrated});
  }
  if (capture.views.empty() || capture.views.front().name != "overhead") {
    throw CaptureError(fmt::format("capture: no overhead image ({})",
                                   capture.skipped.empty() ? "none taken" : capture.skipped.front()));
  }
  return capture;
}

LaserScan ScanLaser(Arm& arm, Camera& camera, Laser& laser, const ViewpointCalibration& calibration,
                    const Eigen::Isometry3d& X_WB, double x_start_m, double x_end_m, double y_centre_m,
                    const CaptureOptions& options) {
  ValidateCaptureOptions(options);
  if (!calibration.laser) throw InvalidArgumentError("laser scan: the cell has no laser-plane calibration (§4.4 step 3)");
  if (!(std::isfinite(x_start_m) && std::isfinite(x_end_m) && std::isfinite(y_centre_m) && x_start_m > x_end_m)) {
    throw InvalidArgumentError(fmt::format("laser scan from x = {} to {} m: expected finite values, start > end",
                                           x_start_m, x_end_m));
  }
  const double d = LaserFrameSpacing(options);
  const int frames = static_cast<int>(std::floor((x_start_m - x_end_m) / d)) + 1;
  if (frames > options.max_laser_frames) {
    throw InvalidArgumentError(fmt::format("laser scan of {:.1f} mm at d = {:.2f} mm needs {} frames; "
                                           "capture.max_laser_frames = {}",
                                           1e3 * (x_start_m - x_end_m), 1e3 * d, frames, options.max_laser_frames));
  }
  const Eigen::Isometry3d X_FL = laser.PlanePose();
  LaserScan scan;
  scan.calibration = *calibration.laser;
  scan.speed_mps = options.laser_speed_mps;
  scan.frame_rate_hz = options.laser_frame_rate_hz;

  // §5.3.2 step 1: to the start, at the moving speed.
  Status moved = MoveToolTo(arm, X_WB, X_FL, LaserPlanePose(x_start_m, y_centre_m, options.views),
                            options.move_speed_mps, options.move_timeout_s);
  if (!moved.IsOk()) throw CaptureError(fmt::format("laser scan: cannot reach the start x = {:.4f} m: {}", x_start_m, moved.ToString()));
  if (const Status on = laser.SetOn(true); !on.IsOk()) throw CaptureError(fmt::format("laser scan: laser on: {}", on.ToString()));
  try {
    for (int k = 0; k < frames; ++k) {
      if (k > 0) {
        moved = arm.MoveTo(X_WB.inverse() * LaserPlanePose(x_start_m - k * d, y_centre_m, options.views),
                           options.laser_speed_mps, options.move_timeout_s);
        if (moved.code == StatusCode::kOutOfReach) break;  // the scan ends where the arm does
        if (!moved.IsOk()) throw CaptureError(fmt::format("laser scan, frame {}: the arm failed: {}", k, moved.ToString()));
      }
      const PoseReading reading = arm.ReadToolPose();
      if (!reading.status.IsOk()) throw CaptureError(fmt::format("laser scan, frame {}: {}", k, reading.status.ToString()));
      LaserFrame frame;
      frame.image = CaptureOrThrow(camera, options.capture_timeout_s, fmt::format("laser scan, frame {}", k));
      // The rig's displacement from the calibration pose, in w, as the arm reports it.
      frame.displacement_W = (X_WB * reading.X_BT).translation() - calibration.X_WL_calibration.translation();
      scan.frames.push_back(std::move(frame));
    }
  } catch (...) {
    (void)laser.SetOn(false);
    throw;
  }
  if (const Status off = laser.SetOn(false); !off.IsOk()) throw CaptureError(fmt::format("laser scan: laser off: {}", off.ToString()));
  return scan;
}

std::optional<ObjectLocation> LocateObject(const Image& image, const TsaiCamera& camera, double z_m,
                                           const ModelOptions& model_options) {
  const Silhouette silhouette = ComputeSilhouette(image, model_options.silhouette);
  if (silhouette.mask.empty() || silhouette.area_px <= 0.0) return std::nullopt;
  const cv::Moments m = cv::moments(silhouette.mask, true);
  if (m.m00 <= 0.0) return std::nullopt;
  const auto p_W = camera.IntersectPixelRayWithPlaneZ(Eigen::Vector2d(m.m10 / m.m00, m.m01 / m.m00), z_m);
  if (!p_W) return std::nullopt;
  ObjectLocation location;
  location.centre_W = p_W->head<2>();
  // The largest blob's own border contact: a view of several blobs (a can's dark flank splitting it) may
  // be cut off as well, and moving back is what helps then.
  location.whole = !silhouette.boundary.touches_border;
  location.reason = fmt::format("{}: {}", SilhouetteStatusName(silhouette.status), silhouette.reason);
  location.extent = Eigen::Vector2d(static_cast<double>(silhouette.boundary.box.width) / image.width,
                                    static_cast<double>(silhouette.boundary.box.height) / image.height);
  return location;
}

Capture RunCapture(Arm& arm, Camera& camera, Laser* laser, const ViewpointCalibration& calibration,
                   const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_FC, const CaptureOptions& options,
                   const ModelOptions& model_options, CaptureReport* report, int max_search) {
  ValidateCaptureOptions(options);
  const CalibratedView* overhead = calibration.Find("overhead");
  if (overhead == nullptr) throw CaptureError("capture: the overhead viewpoint is not calibrated");
  CaptureReport local;
  CaptureReport& out = report != nullptr ? *report : local;
  out = {};

  // Find the object: overhead images, moving over what was seen until the object is whole in view. Where
  // nothing is seen, the neighbouring overhead positions of a small search pattern (one image width or
  // height away) are looked at first.
  const std::vector<Eigen::Vector2d> pattern = {{0.0, 0.0}, {0.0, 0.2}, {0.0, -0.2}, {0.15, 0.0}, {-0.15, 0.0}};
  constexpr double kMaxExtent = 0.8;  // the largest share of the image width or height the object may fill
  constexpr double kCutOffExtent = 0.7;  // a cut-off object seen across this share is too big
  Eigen::Vector2d centre = calibration.centre_W;
  CaptureOptions views_here = options;  // options.views moved back when the object is too big
  std::size_t next_in_pattern = 1;
  bool seen_once = false;
  bool cut_off_before = false;
  int zoom_steps = 0;
  for (int search = 0;; ++search) {
    out.search_W.push_back(centre);
    const Eigen::Isometry3d X_WC = OverheadCameraPose(centre, views_here.views);
    const Status moved = MoveToolTo(arm, X_WB, X_FC, X_WC, options.move_speed_mps, options.move_timeout_s);
    if (!moved.IsOk()) throw CaptureError(fmt::format("capture: cannot reach the overhead view over ({:.3f}, {:.3f}) m: {}",
                                                      centre.x(), centre.y(), moved.ToString()));
    const Image image = CaptureOrThrow(camera, options.capture_timeout_s, "capture, finding the object");
    const TsaiCamera camera_here = CalibratedCameraAt(calibration, "overhead", X_WC);
    const std::optional<ObjectLocation> found = LocateObject(image, camera_here, options.views.z_drop_m, model_options);
    if (!found) {
      if (seen_once || next_in_pattern >= pattern.size()) {
        throw CaptureError(fmt::format("capture: no object in the overhead images ({} positions looked at)",
                                       out.search_W.size()));
      }
      centre = calibration.centre_W + pattern[next_in_pattern++];
      continue;
    }
    seen_once = true;
    const bool centred = (found->centre_W - centre).norm() < 0.005;
    centre = found->centre_W;
    // Too big for the view: filling more than kMaxExtent, or cut off by the border although centred
    // on, cut off a second time, or cut off while what is seen already spans kCutOffExtent of the image
    // (the rectangular block, 85 mm long, spans up to 0.56 of Table 5-1's view: it is not moved back). The
    // centroid of a cut-off silhouette lies inside the visible part, so re-centring alone approaches a
    // big object's centre only by a fraction of the hidden part per image (a box lying across the view
    // moved 7 mm a look and was still cut off when the looks ran out): it moves back while it re-centres.
    // A box cut off by the border is smaller than the object, so a cut-off object moves back ≥ 1.25×.
    const double fill = found->extent.maxCoeff() / kMaxExtent;
    const bool cut_off_again = !found->whole && cut_off_before;
    cut_off_before = !found->whole;
    const bool too_big =
        (!found->whole && (centred || cut_off_again || found->extent.maxCoeff() >= kCutOffExtent)) || fill > 1.0;
    if (too_big && out.view_scale < options.max_view_scale) {
      const double step = found->whole ? std::max(fill, 1.05) : std::max(fill, 1.25);
      out.view_scale = std::min(out.view_scale * step, options.max_view_scale);
      views_here.views = ScaledViews(options.views, out.view_scale);
      ++zoom_steps;
      continue;
    }
    if ((found->whole && centred) || search + 1 >= max_search + zoom_steps + static_cast<int>(next_in_pattern) - 1) break;
  }

  Capture capture = CaptureViews(arm, camera, calibration, X_WB, X_FC, centre, views_here);
  if (laser == nullptr || !calibration.laser) return capture;

  // §5.3.2 step 1: the silhouette model's X_w boundary.
  ModelOptions silhouette_only = model_options;
  silhouette_only.use_laser = false;
  silhouette_only.keep_diagnostics = false;
  ModelResult model = BuildModel(capture, silhouette_only);
  if (!model.ok()) {
    capture.skipped.push_back(fmt::format("laser scan: no silhouette model to scan ({})", model.failure));
    return capture;
  }
  const Eigen::Matrix3Xd& p = model.cloud_W.points;
  out.model_x_min_m = p.row(0).minCoeff();
  out.model_x_max_m = p.row(0).maxCoeff();
  out.silhouette_model = std::move(model);
  capture.laser = ScanLaser(arm, camera, *laser, calibration, X_WB, out.model_x_max_m + options.scan_margin_m,
                            out.model_x_min_m - options.scan_margin_m, centre.y(), options);
  return capture;
}

}  // namespace grasp

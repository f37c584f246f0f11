#include "grasp/workcell/pose_evaluation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <tuple>
#include <utility>

#include "grasp/camera/calibration_procedure.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "grasp/carving/capture_io.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"
#include "grasp/core/random.hpp"
#include "grasp/sim/views.hpp"

namespace grasp {
namespace {

/// The frontal diameter, in pixels, of the model's largest target seen square-on from `distance_m`. [px]
double FrontalTargetDiameterPx(const TargetModel& model, const TsaiCamera& camera, double distance_m) {
  double radius = 0.0;
  for (const RingTargetSpec& t : model.targets) radius = std::max(radius, t.outer_radius_m);
  return 2.0 * radius / distance_m * camera.FocalLengthYPx();
}

/// The hand's error at the pose position: PerturbGraspCommand's δ (a translation and a rotation vector in G).
Eigen::Isometry3d HandError(const RepeatabilityOptions& arm, std::uint64_t seed) {
  GraspCommand identity;
  identity.X_WG = Eigen::Isometry3d::Identity();
  identity.approach_point_W = Eigen::Vector3d::Zero();
  Rng rng(seed);
  return PerturbGraspCommand(identity, arm, rng).X_WG;
}

double RotationAngle(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

}  // namespace

void ValidatePoseEvaluationOptions(const PoseEvaluationOptions& options) {
  ValidateTargetDetectionOptions(options.targets);
  ValidatePoseOptions(options.pose);
  ValidateRepeatabilityOptions(options.arm);
  ValidateRenderOptions(options.render);
  if (!(std::isfinite(options.card_tilt_rad) && std::abs(options.card_tilt_rad) > 0.05 &&
        std::abs(options.card_tilt_rad) < 1.3)) {
    throw InvalidArgumentError(fmt::format(
        "pose evaluation: card_tilt_rad = {}; expected 0.05 < |tilt| < 1.3 rad (face-on coplanar calibration is "
        "degenerate, (4-38))",
        options.card_tilt_rad));
  }
}

PoseCameraCalibration CalibrateSimPoseCamera(const SceneOptions& scene, const PoseEvaluationOptions& options) {
  ValidatePoseEvaluationOptions(options);
  WorkcellViewOptions view;
  view.target = WorkcellViewTarget::kDotGrid;
  view.scene = scene;
  view.view = {ViewKind::kPose};
  view.render = options.render;
  view.noise_seed = options.calibration_seed;
  view.pose_card_tilt_rad = options.card_tilt_rad;
  view.grid = options.grid;
  const WorkcellView shot = RenderWorkcellView(view);
  const GridDetection detection = DetectDotGrid(ImageToMat(shot.image), view.grid);
  if (!detection.ok()) {
    throw DegenerateInputError(fmt::format("pose camera calibration: no dot grid in the image: {}", detection.failure));
  }
  // The labels against the camera where it is mounted (nominally): the station's geometry.
  TsaiCamera predicted = SimPoseCamera();
  predicted.SetPoseInWorld(PoseCameraPose(scene.cell.pose_station));
  const LabelResolution labels = ResolveGridLabels(detection, view.grid, *shot.X_WT, predicted);
  // Coplanar Tsai needs the dots on z = 0: calibrate in the card's frame T, then carry the camera into w.
  const Eigen::Isometry3d X_WT = *shot.X_WT;
  std::vector<Correspondence> points_T;
  for (const Correspondence& c : labels.correspondences) points_T.push_back({X_WT.inverse() * c.p_W, c.pixel});
  const TsaiCamera nominal = NominalCamera(predicted.sensor, predicted.f_m);
  const CalibrationResult cal = CalibrateCoplanarTsai(points_T, nominal);
  PoseCameraCalibration out;
  out.camera = cal.camera;
  out.camera.SetPoseInWorld(X_WT * cal.camera.X_WC());
  out.errors = cal.errors;
  out.dots = static_cast<int>(labels.correspondences.size());
  TsaiCamera truth = SimPoseCamera();  // the simulator's own, for the after-the-fact errors only
  truth.SetPoseInWorld(PoseCameraPose(scene.cell.pose_station));
  out.centre_error_m = (out.camera.X_WC().translation() - truth.X_WC().translation()).norm();
  out.rotation_error_rad = RotationAngle(out.camera.R_CW * truth.R_CW.transpose());
  return out;
}

std::optional<TargetModel> SimObjectTargetModel(const SimObject& object) {
  if (object.name == "block") return ThesisBlockTargetModel();
  return std::nullopt;
}

HeldPoseEvaluation EvaluateHeldPose(const SimObject& object, const SceneOptions& scene, const HeldObject& held,
                                    const PoseCameraCalibration& calibration, const PoseEvaluationOptions& options,
                                    std::uint64_t seed) {
  ValidatePoseEvaluationOptions(options);
  const std::optional<TargetModel> model = SimObjectTargetModel(object);
  if (!model) {
    throw InvalidArgumentError(fmt::format("pose evaluation: object '{}' carries no ring targets", object.name));
  }
  HeldPoseEvaluation out;
  out.method = options.method;
  out.X_GO_true = held.X_GO;

  // Seeds: the hand's error and the image's noise, each its own stream of the trial's seed.
  const Eigen::Isometry3d error = HandError(options.arm, seed ^ 0x5d1b0a3c7e9f2468ULL);
  WorkcellViewOptions view;
  view.object = object;
  view.scene = scene;
  view.view = {ViewKind::kPose};
  view.held = held;
  view.render = options.render;
  view.noise_seed = seed ^ 0x2b7e151628aed2a6ULL;
  view.pose_hand_error = error;
  WorkcellView shot = RenderWorkcellView(view);
  out.X_WG = *shot.X_WG;
  out.X_WG_nominal = out.X_WG * error.inverse();

  TargetDetectionOptions detection_options = options.targets;
  if (options.scale_filter_to_camera) {
    detection_options = ScaledTargetFilter(
        detection_options,
        FrontalTargetDiameterPx(*model, calibration.camera, scene.cell.pose_station.pose_camera_distance_m));
  }
  out.detection = DetectTargets(ImageToMat(shot.image), detection_options);
  out.blobs_rejected = static_cast<int>(out.detection.rejected.size());
  const std::vector<PointMatch> matches = MatchTargets(out.detection, *model, &out.unknown_ids);
  for (const PointMatch& m : matches) out.targets_found.push_back(m.id);
  // X_GO from an estimate, and its errors at the object's centre against the truth.
  const auto in_gripper = [&](const PoseEstimate& e) {
    return Eigen::Isometry3d(out.X_WG_nominal.inverse() * calibration.camera.X_WC() * e.X_CO);
  };
  const auto errors = [&](const Eigen::Isometry3d& X_GO) {
    return std::pair{(X_GO * model->centre_O - out.X_GO_true * model->centre_O).norm(),
                     RotationAngle(out.X_GO_true.linear().transpose() * X_GO.linear())};
  };
  // Every method on the same targets (microseconds each); the chosen one is the record's estimate.
  PoseEstimate estimate;
  for (const PoseMethod m : kAllPoseMethods) {
    PoseEstimate e = EstimatePose(matches, calibration.camera, m, options.pose);
    PoseMethodResult r;
    r.method = m;
    r.status = e.status;
    if (e.ok()) {
      std::tie(r.translation_error_m, r.rotation_error_rad) = errors(in_gripper(e));
      r.reprojection_rms_px = e.reprojection_rms_px;
    }
    out.methods.push_back(r);
    if (m == options.method) estimate = std::move(e);
  }
  out.status = estimate.status;
  out.reason = estimate.reason;
  out.image = std::move(shot.image);
  if (!estimate.ok()) return out;
  out.X_CO = estimate.X_CO;
  out.reprojection_rms_px = estimate.reprojection_rms_px;
  out.X_GO = in_gripper(estimate);
  std::tie(out.translation_error_m, out.rotation_error_rad) = errors(out.X_GO);
  return out;
}

}  // namespace grasp

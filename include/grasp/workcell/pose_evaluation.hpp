#pragma once
// Grasp evaluation in the simulated workcell (thesis §7.2, §7.4–7.7, §8.5.3
// steps 8–9): after a lift the held object is shown to the fixed pose camera
// at the pose position, the camera's image is rendered, its ring-barcode
// targets are found and read (grasp/evaluation/target_detection.hpp), and
// POSIT (or PnP) gives the object's pose (grasp/evaluation/pose_estimation.hpp),
// from which the object's pose in the gripper follows:
//   X_GO = X_WG⁻¹ · X_WC · X_CO,
// X_WG the hand where the arm was sent (the pose position; the arm's own
// error, kArmRepeatability, moves the real hand away from it), X_WC the pose
// camera as calibrated, X_CO the estimate. The simulator's true X_GO is kept
// beside it, to say how good the estimate is, after the fact.
//
// Calibration in the loop (§4.4 step 4): the pose camera is calibrated once
// per cell from a rendered dot-grid card held at the pose position, tilted
// pose_card_tilt_rad from square to the camera (coplanar Tsai is degenerate
// face-on), the card's pose known from the arm; CalibratePoseCamera.
//
//   grasp::PoseCameraCalibration cal = grasp::CalibrateSimPoseCamera(scene);
//   grasp::HeldPoseEvaluation e = grasp::EvaluateHeldPose(object, scene, held, cal, {}, seed);
//   if (e.ok()) { … e.X_GO, e.translation_error_m … }
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "grasp/camera/calibration.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "grasp/camera/tsai_camera.hpp"
#include "grasp/evaluation/pose_estimation.hpp"
#include "grasp/evaluation/target_detection.hpp"
#include "grasp/evaluation/target_model.hpp"
#include "grasp/hardware/image.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_devices.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/sim/workcell_view.hpp"

namespace grasp {

struct PoseEvaluationOptions {
  /// Detection (§7.6); its §7.6.2.2 limits are scaled to the pose camera when scale_filter_to_camera.
  TargetDetectionOptions targets;
  /// Scale the boundary-length and extent limits by the frontal diameter, in pixels, of the model's targets
  /// seen from the pose camera's distance (ScaledTargetFilter). []
  bool scale_filter_to_camera = true;
  /// Pose method and its options (§7.5: POSIT; refined by default, the reprojection error minimised).
  PoseMethod method = PoseMethod::kPositRefined;
  PoseOptions pose;
  /// The arm's error at the pose position (default: the arm's own, kArmRepeatability).
  RepeatabilityOptions arm = kArmRepeatability;
  /// Rendering of the pose image; pixel noise kSimPixelNoiseStddev by default.
  RenderOptions render = [] {
    RenderOptions r;
    r.pixel_noise_stddev = kSimPixelNoiseStddev;
    return r;
  }();
  /// The calibration card's tilt from square to the pose camera (WorkcellViewOptions::pose_card_tilt_rad). [rad]
  double card_tilt_rad = -0.5;
  /// The calibration card's grid and its detection. The halogens light the upright card less than the ring light
  /// lights the card on the table: its dots render at R ≈ 60–80, under the table's min_red 80, so the red
  /// thresholds are lowered (50, margin 25).
  DotGridOptions grid = [] {
    DotGridOptions g;
    g.min_red = 50;
    g.min_red_margin = 25;
    return g;
  }();
  /// Seed of the calibration image's pixel noise.
  std::uint64_t calibration_seed = 1;
};
/// Throws InvalidArgumentError naming the field.
void ValidatePoseEvaluationOptions(const PoseEvaluationOptions& options);

struct PoseCameraCalibration {
  /// The calibrated pose camera (its extrinsics in w).
  TsaiCamera camera;
  CalibrationErrors errors;
  /// Dots used. [count]
  int dots = 0;
  /// After the fact: the calibrated camera's centre against the simulator's true one, and the angle between their
  /// orientations. [m], [rad]
  double centre_error_m = 0.0;
  double rotation_error_rad = 0.0;
};

/// §4.4 step 4 for the simulated pose camera (see the overview). Throws CalibrationError-like grasp::Error when the
/// grid is not found or the calibration fails.
PoseCameraCalibration CalibrateSimPoseCamera(const SceneOptions& scene, const PoseEvaluationOptions& options = {});

/// The target model of a simulated object, or nullopt when it carries no targets (only the thesis block does, §7.3).
std::optional<TargetModel> SimObjectTargetModel(const SimObject& object);

/// One pose method on the same matched targets (§7.5: POSIT and OpenCV side by side).
struct PoseMethodResult {
  PoseMethod method = PoseMethod::kPosit;
  PoseStatus status = PoseStatus::kTooFewPoints;
  /// Against the simulator's truth, at the object's centre; 0 without a pose. [m], [rad], [px]
  double translation_error_m = 0.0;
  double rotation_error_rad = 0.0;
  double reprojection_rms_px = 0.0;
};

struct HeldPoseEvaluation {
  /// ok, or why no pose: PoseStatusName of the estimate ("too_few_points", …).
  PoseStatus status = PoseStatus::kTooFewPoints;
  std::string reason;
  PoseMethod method = PoseMethod::kPositRefined;
  /// Ids of the targets found and matched to the model, in detection order.
  std::vector<int> targets_found;
  /// Blobs rejected by the detector, and ids read that the model lacks. [count]
  int blobs_rejected = 0;
  std::vector<int> unknown_ids;
  /// The estimate: the object in the pose camera's frame, and in the gripper's.
  Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_GO = Eigen::Isometry3d::Identity();
  double reprojection_rms_px = 0.0;
  /// The simulator's true X_GO (the physics' held pose), and the estimate's errors at the object's centre
  /// (TargetModel::centre_O, the §7.7 object frame): distance, and the angle of X_GO_true⁻¹ · X_GO. [m], [rad]
  Eigen::Isometry3d X_GO_true = Eigen::Isometry3d::Identity();
  double translation_error_m = 0.0;
  double rotation_error_rad = 0.0;
  /// Every method of PoseMethod on the same matched targets, `method` among them (cheap: microseconds each).
  std::vector<PoseMethodResult> methods;
  /// The hand's true pose when the image was taken (with the arm's error) and where it was sent.
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WG_nominal = Eigen::Isometry3d::Identity();
  /// The pose image (R, G, B), and the detection, for pictures and `grasp render`.
  Image image;
  TargetDetection detection;

  [[nodiscard]] bool ok() const { return status == PoseStatus::kOk; }
};

/// §8.5.3 steps 8–9 for `held` (the grasp's hand pose and the physics' X_GO): the pose image through the true pose
/// camera with the arm's error drawn from Rng(seed), the targets, the pose by `calibration`. Throws
/// InvalidArgumentError when the object carries no targets (SimObjectTargetModel) or for invalid options.
HeldPoseEvaluation EvaluateHeldPose(const SimObject& object, const SceneOptions& scene, const HeldObject& held,
                                    const PoseCameraCalibration& calibration, const PoseEvaluationOptions& options,
                                    std::uint64_t seed);

}  // namespace grasp

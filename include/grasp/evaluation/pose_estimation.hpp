#pragma once
// The object's pose from the targets seen in one image (thesis §7.5, §7.7):
// POSIT (DeMenthon & Davis 1995, "Model-based object pose in 25 lines of
// code") and, beside it, OpenCV's solvePnP, on the same matched points.
//
// Points: each PointMatch pairs a target's centre in the object frame O
// (grasp/evaluation/target_model.hpp) with its centroid in the image. The
// pixels are first undistorted through the calibrated Tsai camera
// (TsaiCamera::PixelToUndistortedSensor, (4-10 … 4-23)) and divided by f:
// every method then works on ideal normalised image coordinates (x/z, y/z in
// the camera frame c), so κ1, s_x and the image centre are the calibration's,
// not the method's.
//
// POSIT needs at least four targets not all in one plane (§7.5 says "3
// non-coplanar"; with three points the object matrix of POSIT is singular —
// four is the least). It starts from the scaled orthographic projection (SOP)
// of the first point as reference and iterates ε_i until the image points
// move less than `posit_tolerance` (normalised units) or posit_max_iterations.
// Coplanar points are refused by POSIT (kDegenerate) — a face-on view of one
// face — while solvePnP handles them.
//
// Methods: kPosit (ours, above), kPnpIterative (cv::SOLVEPNP_ITERATIVE:
// Levenberg–Marquardt from a DLT/homography start), kPnpSqpnp
// (cv::SOLVEPNP_SQPNP, a closed-form global method). kPosit followed by a
// Levenberg–Marquardt refinement of the reprojection error is kPositRefined.
//
//   std::vector<grasp::PointMatch> matches = grasp::MatchTargets(found, model);
//   grasp::PoseEstimate pose = grasp::EstimatePose(matches, pose_camera, grasp::PoseMethod::kPosit);
//   if (pose.ok) { Eigen::Isometry3d X_WO = pose_camera.X_WC() * pose.X_CO; }
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <span>
#include <string>
#include <vector>

#include "grasp/camera/tsai_camera.hpp"
#include "grasp/core/options.hpp"
#include "grasp/evaluation/target_detection.hpp"
#include "grasp/evaluation/target_model.hpp"

namespace grasp {

/// A target's centre on the object and where it was seen.
struct PointMatch {
  int id = 0;
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();       ///< object frame O [m]
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();     ///< distorted image pixel [px]
};

/// The detected targets whose ids the model has, in the detection's order; ids the model lacks are skipped
/// (their ids are appended to `unknown_ids` when it is given).
std::vector<PointMatch> MatchTargets(const TargetDetection& detection, const TargetModel& model,
                                     std::vector<int>* unknown_ids = nullptr);

enum class PoseMethod {
  kPosit,          ///< "posit": DeMenthon & Davis (1995)
  kPositRefined,   ///< "posit_refined": POSIT, then Levenberg–Marquardt on the reprojection error
  kPnpIterative,   ///< "pnp_iterative": cv::solvePnP SOLVEPNP_ITERATIVE
  kPnpSqpnp,       ///< "pnp_sqpnp": cv::solvePnP SOLVEPNP_SQPNP (closed form)
};
/// "posit", "posit_refined", "pnp_iterative", "pnp_sqpnp".
const char* PoseMethodName(PoseMethod method);
/// The method of a name above; throws InvalidArgumentError listing the names.
PoseMethod PoseMethodFromName(const std::string& name);
/// Every method, in the order above (to run them side by side on the same targets).
inline constexpr std::array<PoseMethod, 4> kAllPoseMethods = {PoseMethod::kPosit, PoseMethod::kPositRefined,
                                                              PoseMethod::kPnpIterative, PoseMethod::kPnpSqpnp};

struct PoseOptions {
  /// POSIT stops when no image point moves more than this between iterations (normalised units, ≈ px / f_px). []
  double posit_tolerance = 1e-7;
  /// POSIT's iteration limit (DeMenthon & Davis converge in a few). [count]
  int posit_max_iterations = 100;
  /// Points whose spread off their best plane, over their spread in it, is below this are coplanar for POSIT. []
  double coplanar_ratio = 1e-3;
};
void ValidatePoseOptions(const PoseOptions& options);
/// The "pose" option group.
OptionGroup DescribePoseOptions(PoseOptions& options);

enum class PoseStatus {
  kOk,             ///< "ok"
  kTooFewPoints,   ///< "too_few_points": fewer than 4 matched targets
  kDegenerate,     ///< "degenerate": coplanar points (POSIT), or no finite solution
  kNotConverged,   ///< "not_converged": POSIT hit its iteration limit
  kBehindCamera,   ///< "behind_camera": the solution puts the object behind the camera
};
const char* PoseStatusName(PoseStatus status);

struct PoseEstimate {
  PoseStatus status = PoseStatus::kTooFewPoints;
  PoseMethod method = PoseMethod::kPosit;
  /// The object frame O in the camera frame c (p_C = X_CO p_O). [m]
  Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
  /// RMS and largest distance between the model points projected through the camera and the pixels. [px]
  double reprojection_rms_px = 0.0;
  double reprojection_max_px = 0.0;
  /// Iterations POSIT took (0 for the PnP methods). [count]
  int iterations = 0;
  /// Points used. [count]
  int points = 0;
  /// A one-line reason when status is not kOk.
  std::string reason;

  [[nodiscard]] bool ok() const { return status == PoseStatus::kOk; }
};

/// The pose of the object from `matches` seen by `camera` (a calibrated Tsai camera; its own pose does not enter:
/// the result is in its frame c). Throws InvalidArgumentError for an invalid camera or options or a non-finite
/// point; a pose that cannot be had is a status, not an exception.
PoseEstimate EstimatePose(std::span<const PointMatch> matches, const TsaiCamera& camera, PoseMethod method,
                          const PoseOptions& options = {});

}  // namespace grasp

#pragma once
// Coplanar Tsai calibration (thesis §4.3.3) and Willson's error measures.
//
// Input: N ≥ 6 correspondences between points of a planar target, given in a
// frame whose plane z = 0 holds the target (the world frame w or the
// temporary frame of §4.4), and the pixel (X_f, Y_f) where each was seen.
// The sensor constants and the starting s_x, C_x, C_y come from the
// manufacturer (step 1b/1c).
//
// The steps follow the thesis exactly:
//   1. distorted sensor coordinates (4-22, 4-23 — with C_y where the thesis
//      prints C_x); the five-unknown linear system (4-24), least squares for
//      N > 5; |T_y| from (4-25 … 4-28);
//   2. the sign of T_y from a point far from the image centre (4-29 … 4-35),
//      as the sign of x X + y Y (the thesis's two sign tests in one);
//   3. R by (4-36), or (4-37) if f comes out negative, s = −sgn(r1 r4 + r2 r5),
//      then projected to the nearest rotation (a noisy (4-24) is not exactly
//      orthonormal);
//   4. f and T_z from the linear system (4-38 … 4-40), distortion ignored;
//   5. nonlinear refinement of f, T_z and κ1 from κ1 = 0 (Tsai's step 5; the
//      thesis names steepest descent, Willson's code — which the thesis ran —
//      uses MINPACK's Levenberg–Marquardt, as we do).
// The "full optimisation" mode (Willson's cc_full_optimization) then frees
// C_x, C_y, R and T as well: 10 parameters (s_x stays fixed: one plane cannot
// determine it).
//
// Solver: Eigen's unsupported NonLinearOptimization LevenbergMarquardt, a
// line-by-line port of MINPACK's lmder — the same algorithm as Willson's
// lmdif, with an exact Jacobian from Eigen's AutoDiffScalar through the
// templated model (tsai_model.hpp) instead of finite differences. Ceres would
// add a dependency for a dense problem of at most 10 unknowns.
//
// The objective, as Willson's code has it, is the undistorted image-plane
// error ((4-18), (4-19) in pixels; no cubic to solve). Options select the
// thesis's literal step 5 — (4-19) alone — or the distorted image-plane error,
// the maximum-likelihood objective when the noise is in the measured pixels.
//
// Degenerate data is an error (DegenerateInputError), never a wrong answer:
// fewer than 6 points, non-finite values, points off the plane z = 0,
// collinear points, a rank-deficient (4-24), the target plane (nearly)
// parallel to the image plane — the thesis's note under (4-38), detected from
// the conditioning and the standard error of f in (4-38) and, after the
// refinement, from the standard deviation of f — and a handedness problem:
// data that admits no f > 0 (Willson's "possible handedness problem") or that
// puts the camera on the wrong side of the target plane (mirrored coordinates:
// a coplanar target seen in a mirror is the same target seen from behind).
// When the plane is parallel on purpose (an overhead view), give a known focal
// length: (4-38) then solves for T_z alone.
//
// Willson's accuracy measures, reported for every result: the distorted and
// undistorted image-plane errors [px] and the object-space error [m] (the
// distance of closest approach between each target point and the ray of its
// measured pixel), each as mean, standard deviation and maximum.
//
//   CalibrationOptions options;                 // Tsai's mode
//   options.full_optimisation = true;           // or Willson's full optimisation
//   const CalibrationResult r =
//       CalibrateCoplanarTsai(points, NominalCamera(Dragonfly2Icx424Sensor(), 8e-3), options);
//   r.camera.Project(p_W);  r.errors.distorted_px.mean;
#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "grasp/camera/sensor.hpp"
#include "grasp/camera/tsai_camera.hpp"
#include "grasp/core/options.hpp"

namespace grasp {

/// One calibration point: its position in the calibration frame and its pixel.
struct Correspondence {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();    ///< (x_w, y_w, z_w) [m]; coplanar: z_w = 0
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< (X_f, Y_f): column, row [px]
};

struct CalibrationOptions {
  /// false: Tsai's step 5 (f, T_z, κ1); true: Willson's full optimisation
  /// (f, κ1, C_x, C_y, R, T) after step 5. (§4.3.3 step 5; Willson cc_full_optimization)
  bool full_optimisation = false;
  /// Refine against the distorted image-plane error (measured vs projected
  /// pixels) instead of Willson's undistorted error. Off = Willson.
  bool distorted_objective = false;
  /// Step 5 with equation (4-19) alone (the y residuals), as the thesis words
  /// it; off = both (4-18) and (4-19), as Willson's code does. Tsai mode only.
  bool y_equation_only = false;
  /// Known effective focal length; 0 = estimate it. When set, (4-38) is solved
  /// for T_z alone and f stays fixed in the refinement — the way to calibrate a
  /// view whose target is parallel to the image plane (note under 4-38). [m]
  double known_f_m = 0.0;
  /// Coplanar calibration needs z_w = 0: largest |z_w| accepted. [m]
  double max_plane_offset_m = 1e-9;
  /// Largest relative standard error of f in the linear system (4-38) before
  /// the data is declared too close to a target parallel to the image plane. []
  double max_linear_f_relative_error = 0.5;
  /// Largest relative standard deviation of f after step 5 (f, T_z, κ1; from
  /// the Jacobian and residuals at its solution) before the data is declared
  /// unable to separate f from T_z — the same degeneracy, seen after the
  /// refinement. Measured on a 5 × 5 thesis grid with 0.3 px noise: 0.04–0.05
  /// at 5° of tilt, < 0.01 from 30°. []
  double max_f_relative_stddev = 0.1;
  /// Which side of the target plane the camera must be on: +1 the +z side
  /// (the world z axis points up from the table towards the camera, §4.3.3),
  /// −1 the −z side (e.g. OpenCV's chessboard frame), 0 either. A camera on
  /// the wrong side means mirrored coordinates: a handedness problem. [−1, 0, +1]
  int camera_side = 1;
  /// Levenberg–Marquardt: the most residual evaluations (MINPACK maxfev).
  int max_function_evaluations = 2000;
  /// Levenberg–Marquardt: relative tolerance on the cost (MINPACK ftol;
  /// Willson's REL_SENSOR_TOLERANCE_ftol is 1e-5 — we go to near machine precision). []
  double relative_cost_tolerance = 1e-12;
  /// Levenberg–Marquardt: relative tolerance on the parameters (MINPACK xtol). []
  double relative_parameter_tolerance = 1e-12;
};

/// The YAML group "calibration" of CalibrationOptions (grasp/core/options.hpp).
OptionGroup DescribeCalibrationOptions(CalibrationOptions& options);

/// Mean, sample standard deviation and maximum of a set of error magnitudes,
/// computed as Willson's cal_eval.c does (standard deviation with N − 1).
struct ErrorStats {
  double mean = 0.0;
  double stddev = 0.0;
  double max = 0.0;
};

struct CalibrationErrors {
  ErrorStats distorted_px;    ///< |projected − measured pixel| [px]
  ErrorStats undistorted_px;  ///< the same after removing distortion from both [px]
  ErrorStats object_space_m;  ///< distance from each point to its pixel's ray [m]
  int points = 0;
};

/// What the nonlinear refinement did.
struct RefinementSummary {
  int parameters = 0;            ///< unknowns refined (3 for Tsai's step 5, 10 for full)
  int function_evaluations = 0;  ///< residual evaluations
  int jacobian_evaluations = 0;
  double initial_cost = 0.0;  ///< ½ Σ r², r in pixels, at the start of the refinement
  double final_cost = 0.0;
  /// Standard deviation of f / f from σ² (JᵀJ)⁻¹ at the solution (0 when f is fixed). []
  double f_relative_stddev = 0.0;
  std::string status;  ///< MINPACK's termination reason
};

struct CalibrationResult {
  TsaiCamera camera;                     ///< the calibrated camera
  TsaiCamera linear_estimate;            ///< after steps 1–4 (κ1 = 0)
  CalibrationErrors errors;              ///< of `camera` on the input points
  RefinementSummary step5;               ///< Tsai's step 5 (f, T_z, κ1)
  RefinementSummary full;                ///< full optimisation (parameters = 0 when not run)
  double linear_f_relative_error = 0.0;  ///< standard error of f in (4-38) / f []
  bool used_4_37 = false;                ///< R came from (4-37): f was negative with (4-36)
};

/// Coplanar Tsai calibration (§4.3.3) of the points. `initial` supplies the
/// sensor constants and the fixed s_x and starting C_x, C_y (its other fields
/// are ignored). Throws DegenerateInputError or InvalidArgumentError as the
/// overview lists, naming the problem.
CalibrationResult CalibrateCoplanarTsai(std::span<const Correspondence> points, const TsaiCamera& initial,
                                        const CalibrationOptions& options = {});

/// One camera seen from several viewpoints of planar targets: an extension
/// beyond the thesis (which calibrates each viewpoint on its own, §4.4) for a
/// camera whose lens is not touched between views. Each view is first
/// calibrated alone (CalibrateCoplanarTsai, Tsai's mode); then f, κ1, C_x, C_y
/// shared by all views and every view's R, T are refined together by
/// Levenberg–Marquardt (s_x fixed). `full_optimisation` and `y_equation_only`
/// are ignored; the objective follows `distorted_objective`.
struct MultiViewCalibrationResult {
  std::vector<TsaiCamera> cameras;        ///< per view: the shared intrinsics and that view's R, T
  std::vector<CalibrationErrors> errors;  ///< per view
  CalibrationErrors combined;             ///< over all points of all views
  RefinementSummary refinement;           ///< the joint refinement
};
MultiViewCalibrationResult CalibrateMultiViewTsai(std::span<const std::vector<Correspondence>> views,
                                                  const TsaiCamera& initial, const CalibrationOptions& options = {});

/// Willson's three accuracy measures of a camera on a set of points.
CalibrationErrors ComputeCalibrationErrors(const TsaiCamera& camera, std::span<const Correspondence> points);

namespace internal {
/// (4-25 … 4-28): T_y² from C = [r1' r2'; r4' r5'] = [r1 r2; r4 r5] / T_y —
/// (4-28) with the inverse the thesis omits when a row or column of C
/// vanishes, else (4-26) in the cancellation-free form 2 / (S_r + √(S_r² − 4D²)).
double TySquaredFromC(double r1p, double r2p, double r4p, double r5p);
}  // namespace internal

}  // namespace grasp

// Coplanar Tsai calibration (§4.3): input checks, the linear stage (scaled
// least squares, nearest rotation), the closed-form f and T_z, the
// Levenberg–Marquardt refinement, the error statistics and the options.
// ~880 lines on purpose: the stages share one set of private helpers and the
// residual models of tsai_model.hpp, and reading them in order follows the
// thesis's procedure.
#include "grasp/camera/calibration.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/AutoDiff>
#include <unsupported/Eigen/NonLinearOptimization>
#include <vector>

#include "grasp/camera/tsai_model.hpp"
#include "grasp/core/error.hpp"

namespace grasp {
namespace {

constexpr int kMinPoints = 6;  // §4.3.3 step 1: "N must be greater than five"

// ---------------------------------------------------------------------------
// Input checks

void CheckInput(std::span<const Correspondence> points, const TsaiCamera& initial, const CalibrationOptions& options) {
  ValidateSensorConstants(initial.sensor);
  if (!std::isfinite(initial.sx) || initial.sx <= 0.0) {
    throw InvalidArgumentError(fmt::format("initial sx = {}: expected a finite positive value", initial.sx));
  }
  if (!std::isfinite(initial.cx_px) || !std::isfinite(initial.cy_px)) {
    throw InvalidArgumentError(
        fmt::format("initial image centre ({}, {}): expected finite values", initial.cx_px, initial.cy_px));
  }
  {
    CalibrationOptions copy = options;  // the field table names a bad value
    const std::vector<OptionGroup> groups = {DescribeCalibrationOptions(copy)};
    ValidateOptions(groups);
  }
  if (options.camera_side < -1 || options.camera_side > 1) {
    throw InvalidArgumentError(fmt::format("calibration.camera_side = {}: expected -1, 0 or +1", options.camera_side));
  }
  if (!std::isfinite(options.known_f_m) || options.known_f_m < 0.0) {
    throw InvalidArgumentError(
        fmt::format("calibration.known_f_m = {}: expected 0 (estimate) or a positive focal length", options.known_f_m));
  }
  const int n = static_cast<int>(points.size());
  if (n < kMinPoints) {
    throw DegenerateInputError(fmt::format(
        "coplanar Tsai calibration needs at least {} points (N > 5, §4.3.3 step 1); got {}", kMinPoints, n));
  }
  for (int i = 0; i < n; ++i) {
    if (!points[i].p_W.allFinite() || !points[i].pixel.allFinite()) {
      throw DegenerateInputError(fmt::format("calibration point {}: coordinates are not finite", i));
    }
    if (std::abs(points[i].p_W.z()) > options.max_plane_offset_m) {
      throw DegenerateInputError(
          fmt::format("calibration point {}: z_w = {} m; coplanar calibration needs every point on the plane z_w = 0 "
                      "(|z_w| <= {} m)",
                      i, points[i].p_W.z(), options.max_plane_offset_m));
    }
  }
  // Collinearity: the smaller principal spread of the (x_w, y_w) points.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p.p_W.head<2>();
  mean /= n;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector2d d = p.p_W.head<2>() - mean;
    scatter += d * d.transpose();
  }
  const Eigen::Vector2d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter).eigenvalues();
  constexpr double kCollinear = 1e-12;  // ratio of principal variances: 1e-6 in extent, far below any target
  if (!(spread(1) > 0.0) || spread(0) <= kCollinear * spread(1)) {
    throw DegenerateInputError(
        fmt::format("the {} calibration points are collinear (principal extents {:.3g} m and {:.3g} m); a plane needs "
                    "points spread in two directions",
                    n, std::sqrt(std::max(0.0, spread(0)) / n), std::sqrt(std::max(0.0, spread(1)) / n)));
  }
}

// Solves min |A x − b| with column equilibration; returns the singular-value
// ratio of the equilibrated A in *conditioning.
Eigen::VectorXd ScaledLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double* conditioning) {
  Eigen::VectorXd scale = A.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < scale.size(); ++j) {
    if (!(scale(j) > 0.0)) scale(j) = 1.0;
  }
  const Eigen::MatrixXd As = A * scale.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(As, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  *conditioning = s(0) > 0.0 ? s(s.size() - 1) / s(0) : 0.0;
  return (svd.solve(b).array() / scale.array()).matrix();
}

double Sign(double v) { return v < 0.0 ? -1.0 : 1.0; }

// ---------------------------------------------------------------------------
// Steps 1–4: the closed-form estimate

struct LinearEstimate {
  TsaiCamera camera;
  double f_relative_error = 0.0;
  bool used_4_37 = false;
};

struct FocalSolve {
  double f = 0.0;
  double tz = 0.0;
  double relative_error = std::numeric_limits<double>::infinity();
  double residual = 0.0;
  double conditioning = 0.0;
};

// (4-38 … 4-40): [y_i  −d_y Y_i] [f T_z]ᵀ = w_i d_y Y_i, with d_y Y_i = Y_di.
FocalSolve SolveFocalLengthAndTz(const Eigen::Matrix3d& R, double ty, std::span<const Correspondence> points,
                                 const std::vector<double>& yd, double known_f) {
  const int n = static_cast<int>(points.size());
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double xw = points[i].p_W.x(), yw = points[i].p_W.y();
    const double y = R(1, 0) * xw + R(1, 1) * yw + ty;  // (4-39), z_w = 0
    const double w = R(2, 0) * xw + R(2, 1) * yw;       // (4-40)
    A(i, 0) = y;
    A(i, 1) = -yd[i];
    b(i) = w * yd[i];
  }
  FocalSolve out;
  if (known_f > 0.0) {
    // f known: −Y_di T_z = w_i Y_di − f y_i, one unknown.
    const Eigen::VectorXd rhs = b - known_f * A.col(0);
    const double denom = A.col(1).squaredNorm();
    out.f = known_f;
    out.tz = denom > 0.0 ? A.col(1).dot(rhs) / denom : 0.0;
    out.residual = (A.col(1) * out.tz - rhs).norm();
    out.relative_error = 0.0;
    out.conditioning = 1.0;
    return out;
  }
  const Eigen::VectorXd x = ScaledLeastSquares(A, b, &out.conditioning);
  out.f = x(0);
  out.tz = x(1);
  const Eigen::VectorXd r = A * x - b;
  out.residual = r.norm();
  // Standard error of f from the least-squares covariance σ² (AᵀA)⁻¹.
  const Eigen::Matrix2d AtA = A.transpose() * A;
  const double det = AtA.determinant();
  if (det > 0.0 && n > 2) {
    const double sigma2 = r.squaredNorm() / (n - 2);
    const double var_f = sigma2 * AtA(1, 1) / det;
    out.relative_error =
        std::abs(out.f) > 0.0 ? std::sqrt(var_f) / std::abs(out.f) : std::numeric_limits<double>::infinity();
  }
  return out;
}

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

LinearEstimate LinearTsai(std::span<const Correspondence> points, const TsaiCamera& initial,
                          const CalibrationOptions& options) {
  const int n = static_cast<int>(points.size());
  const SensorConstants& sensor = initial.sensor;

  // Step 1d, (4-22), (4-23): distorted sensor coordinates [m].
  std::vector<double> xd(n), yd(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p_d =
        PixelToDistortedSensor<double>(points[i].pixel, initial.sx, initial.cx_px, initial.cy_px, sensor);
    xd[i] = p_d.x();
    yd[i] = p_d.y();
  }

  // Step 1e, (4-24): [Y_di x_wi, Y_di y_wi, Y_di, −X_di x_wi, −X_di y_wi] U = X_di,
  // U = (T_y⁻¹r1, T_y⁻¹r2, T_y⁻¹T_x, T_y⁻¹r4, T_y⁻¹r5); least squares for N > 5.
  Eigen::MatrixXd M(n, 5);
  Eigen::VectorXd rhs(n);
  for (int i = 0; i < n; ++i) {
    const double xw = points[i].p_W.x(), yw = points[i].p_W.y();
    M.row(i) << yd[i] * xw, yd[i] * yw, yd[i], -xd[i] * xw, -xd[i] * yw;
    rhs(i) = xd[i];
  }
  double conditioning_424 = 0.0;
  const Eigen::VectorXd U = ScaledLeastSquares(M, rhs, &conditioning_424);
  constexpr double kRankTolerance = 1e-10;  // equilibrated singular-value ratio; noise-free data sits near 1e-2
  if (!(conditioning_424 > kRankTolerance) || !U.allFinite()) {
    throw DegenerateInputError(
        fmt::format("the linear system (4-24) is rank-deficient (singular-value ratio {:.3g}): the image points are "
                    "collinear or the target is seen edge-on",
                    conditioning_424));
  }

  // Step 1f, (4-25 … 4-28): |T_y| from C = [r1' r2'; r4' r5'].
  const double ty2 = internal::TySquaredFromC(U(0), U(1), U(3), U(4));

  // Step 2, (4-29 … 4-35): the sign of T_y from the point farthest from the image centre.
  int far = 0;
  double far_r2 = -1.0;
  for (int i = 0; i < n; ++i) {
    const double r2 = xd[i] * xd[i] + yd[i] * yd[i];
    if (r2 > far_r2) {
      far_r2 = r2;
      far = i;
    }
  }
  double ty = std::sqrt(ty2);  // 2a: assume sgn(T_y) = +1
  {
    const double r1 = U(0) * ty, r2 = U(1) * ty, tx = U(2) * ty, r4 = U(3) * ty, r5 = U(4) * ty;  // (4-29 … 4-33)
    const double xw = points[far].p_W.x(), yw = points[far].p_W.y();
    const double x = r1 * xw + r2 * yw + tx;  // (4-34)
    const double y = r4 * xw + r5 * yw + ty;  // (4-35)
    // 2c: (x, y) must point the way (X, Y) does. The thesis tests the two signs
    // separately; their dot product is the same test when both are clear and
    // does not hinge on a coordinate that happens to be near zero.
    if (x * xd[far] + y * yd[far] < 0.0) ty = -ty;
  }

  // Step 3, (4-36): R from the first two rows, s = −sgn(r1 r4 + r2 r5).
  const double r1 = U(0) * ty, r2 = U(1) * ty, tx = U(2) * ty, r4 = U(3) * ty, r5 = U(4) * ty;
  const double s = -Sign(r1 * r4 + r2 * r5);
  Eigen::Matrix3d R;
  R.row(0) << r1, r2, std::sqrt(std::max(0.0, 1.0 - r1 * r1 - r2 * r2));
  R.row(1) << r4, r5, s * std::sqrt(std::max(0.0, 1.0 - r4 * r4 - r5 * r5));
  R.row(2) = R.row(0).cross(R.row(1));  // r7, r8, r9: the right-hand rule
  // The rows are orthonormal only up to the noise of (4-24); the nearest
  // rotation keeps R a rotation (Willson re-derives it from RPY angles).
  R = NearestRotation(R);

  // Step 4, (4-38): f and T_z, distortion ignored; (4-37) if f < 0.
  FocalSolve focal = SolveFocalLengthAndTz(R, ty, points, yd, options.known_f_m);
  bool used_4_37 = false;
  const auto flip_4_37 = [](Eigen::Matrix3d Rm) {
    Rm(0, 2) = -Rm(0, 2);  // −(1 − r1² − r2²)^½
    Rm(1, 2) = -Rm(1, 2);  // −s(1 − r4² − r5²)^½
    Rm(2, 0) = -Rm(2, 0);  // −r7
    Rm(2, 1) = -Rm(2, 1);  // −r8
    return Rm;
  };
  if (options.known_f_m > 0.0) {
    const Eigen::Matrix3d R_alt = flip_4_37(R);
    const FocalSolve alt = SolveFocalLengthAndTz(R_alt, ty, points, yd, options.known_f_m);
    if (alt.residual < focal.residual) {
      R = R_alt;
      focal = alt;
      used_4_37 = true;
    }
  } else {
    constexpr double kParallelConditioning = 1e-9;  // exact dependence of (4-38) in double precision
    const auto tilt_deg = [](const Eigen::Matrix3d& Rm) {
      return std::acos(std::min(1.0, std::abs(Rm(2, 2)))) * 180.0 / M_PI;
    };
    const auto parallel_error = [&](const FocalSolve& fs, const Eigen::Matrix3d& Rm) {
      return DegenerateInputError(fmt::format(
          "the calibration plane is (nearly) parallel to the image plane (tilt about {:.2f} deg): the system "
          "(4-38) cannot separate f from T_z (singular-value ratio {:.3g}, relative standard error of f {:.3g}, "
          "limit {}); tilt the target or give a known focal length",
          tilt_deg(Rm), fs.conditioning, fs.relative_error, options.max_linear_f_relative_error));
    };
    if (!(focal.conditioning > kParallelConditioning)) throw parallel_error(focal, R);
    if (!(focal.f > 0.0)) {
      const Eigen::Matrix3d R_alt = flip_4_37(R);  // step 3: f < 0, so (4-37)
      const FocalSolve alt = SolveFocalLengthAndTz(R_alt, ty, points, yd, 0.0);
      if (alt.f > 0.0) {
        R = R_alt;
        focal = alt;
        used_4_37 = true;
      }
    }
    if (!(focal.relative_error <= options.max_linear_f_relative_error)) throw parallel_error(focal, R);
    if (!(focal.f > 0.0)) {
      throw DegenerateInputError(fmt::format(
          "possible handedness problem with the data: (4-38) gives f = {:.4g} m < 0 for both (4-36) and (4-37); "
          "check that the world frame is right-handed and that Y_f counts rows downwards",
          focal.f));
    }
  }

  LinearEstimate out;
  out.camera = initial;
  out.camera.f_m = focal.f;
  out.camera.kappa1_per_m2 = 0.0;  // the assumption (4-38) was made under
  out.camera.R_CW = R;
  out.camera.T_CW = Eigen::Vector3d(tx, ty, focal.tz);
  out.f_relative_error = focal.relative_error;
  out.used_4_37 = used_4_37;
  return out;
}

// ---------------------------------------------------------------------------
// Step 5 and the full optimisation: Levenberg–Marquardt on the templated model

enum class Objective { kUndistorted, kUndistortedYOnly, kDistorted };

// Which parameters are free, and how the parameter vector maps to the camera.
// Parameters are scaled to order one: f / f0, T / |T0|, κ1 r²_max, C − C0 [px],
// and a rotation perturbation v with R = Q(v) R0.
struct ParameterLayout {
  bool free_f = true;
  bool free_pose_and_centre = false;  // full optimisation
  double f0 = 0.0, t_scale = 1.0, kappa_scale = 1.0;
  TsaiCamera start;

  // κ1, then R, T, C (full) or T_z alone, then f if free.
  [[nodiscard]] int Size() const { return (free_pose_and_centre ? 9 : 2) + (free_f ? 1 : 0); }

  [[nodiscard]] Eigen::VectorXd Pack(const TsaiCamera& c) const {
    Eigen::VectorXd x(Size());
    int k = 0;
    if (free_f) x(k++) = c.f_m / f0;
    x(k++) = c.kappa1_per_m2 * kappa_scale;
    if (free_pose_and_centre) {
      x.segment<3>(k) = Eigen::Vector3d::Zero();  // R = Q(0) R0 = R0 (requires c.R_CW = start.R_CW)
      k += 3;
      x.segment<3>(k) = c.T_CW / t_scale;
      k += 3;
      x(k++) = c.cx_px - start.cx_px;
      x(k++) = c.cy_px - start.cy_px;
    } else {
      x(k++) = c.T_CW.z() / t_scale;
    }
    return x;
  }

  template <typename T>
  struct CameraT {
    T f, kappa1, cx, cy;
    Matrix3T<T> R;
    Vector3T<T> t;
  };

  template <typename T>
  CameraT<T> Unpack(const Eigen::Matrix<T, Eigen::Dynamic, 1>& x) const {
    CameraT<T> c;
    int k = 0;
    c.f = free_f ? T(x(k++) * f0) : T(start.f_m);
    c.kappa1 = x(k++) / kappa_scale;
    if (free_pose_and_centre) {
      const Vector3T<T> v(x(k), x(k + 1), x(k + 2));
      k += 3;
      c.R = QuaternionPerturbation(v) * start.R_CW.cast<T>();
      c.t = Vector3T<T>(x(k) * t_scale, x(k + 1) * t_scale, x(k + 2) * t_scale);
      k += 3;
      c.cx = T(start.cx_px) + x(k++);
      c.cy = T(start.cy_px) + x(k++);
    } else {
      c.R = start.R_CW.cast<T>();
      c.t = Vector3T<T>(T(start.T_CW.x()), T(start.T_CW.y()), x(k++) * t_scale);
      c.cx = T(start.cx_px);
      c.cy = T(start.cy_px);
    }
    return c;
  }

  [[nodiscard]] TsaiCamera ToCamera(const Eigen::VectorXd& x) const {
    const CameraT<double> c = Unpack<double>(x);
    TsaiCamera out = start;
    out.f_m = c.f;
    out.kappa1_per_m2 = c.kappa1;
    out.R_CW = c.R;
    out.T_CW = c.t;
    out.cx_px = c.cx;
    out.cy_px = c.cy;
    return out;
  }
};

struct ResidualModel {
  std::span<const Correspondence> points;
  ParameterLayout layout;
  Objective objective = Objective::kUndistorted;

  [[nodiscard]] int PerPoint() const { return objective == Objective::kUndistortedYOnly ? 1 : 2; }
  [[nodiscard]] int Count() const { return PerPoint() * static_cast<int>(points.size()); }

  // Residuals in pixels: for the undistorted objective Willson's undistorted
  // image-plane error, s_x (X_u,model − X_u,meas)/d'_x and (Y_u,model − Y_u,meas)/d_y —
  // that is, (4-18) and (4-19) with both sides in pixels; for the distorted
  // objective projected minus measured pixel.
  template <typename T>
  void Evaluate(const Eigen::Matrix<T, Eigen::Dynamic, 1>& x, T* r) const {
    const auto c = layout.template Unpack<T>(x);
    const SensorConstants& sensor = layout.start.sensor;
    const T sx(layout.start.sx);
    const double dxp = sensor.EffectiveDxM();
    int k = 0;
    for (const auto& point : points) {
      const Vector3T<T> p_W = point.p_W.cast<T>();
      const Vector3T<T> p_C = WorldToCamera<T>(p_W, c.R, c.t);
      const Vector2T<T> p_u_model = CameraToUndistortedSensor<T>(p_C, c.f);  // (4-8, 4-9)
      if (objective == Objective::kDistorted) {
        Vector2T<T> p_d;
        UndistortedToDistortedSensor<T>(p_u_model, c.kappa1, &p_d);  // fold point when beyond the fold
        const Vector2T<T> pixel = DistortedSensorToPixel<T>(p_d, sx, c.cx, c.cy, sensor);
        r[k++] = pixel.x() - T(point.pixel.x());
        r[k++] = pixel.y() - T(point.pixel.y());
        continue;
      }
      const Vector2T<T> p_d = PixelToDistortedSensor<T>(point.pixel.cast<T>(), sx, c.cx, c.cy, sensor);
      const Vector2T<T> p_u_meas = DistortedToUndistortedSensor<T>(p_d, c.kappa1);  // (4-10 … 4-14)
      if (objective == Objective::kUndistorted) {
        r[k++] = sx * (p_u_model.x() - p_u_meas.x()) / dxp;  // (4-18)
      }
      r[k++] = (p_u_model.y() - p_u_meas.y()) / sensor.dy_m;  // (4-19)
    }
  }
};

// One jet type for every parameter count (at most 10: the full single-view
// layout and a multi-view block): a derivative vector of fixed capacity and
// run-time size allocates nothing, and the residual model is instantiated for
// it once rather than once per count (that instantiation was most of this
// file's compile time: 110 s of a Release build, 345 s under the sanitizers).
constexpr int kMaxLocalParameters = 10;
using Jet = Eigen::AutoDiffScalar<Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxLocalParameters, 1>>;

// MINPACK-style functor with an AutoDiff Jacobian over the layout's parameters.
struct LmFunctor {
  using Scalar = double;
  const ResidualModel* model;

  [[nodiscard]] int values() const { return model->Count(); }
  [[nodiscard]] int inputs() const { return model->layout.Size(); }

  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& fvec) const {
    model->Evaluate<double>(x, fvec.data());
    return fvec.allFinite() ? 0 : -1;
  }

  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& fjac) const {
    const int p = inputs();
    Eigen::Matrix<Jet, Eigen::Dynamic, 1> xj(p);
    for (int i = 0; i < p; ++i) {
      xj(i) = Jet(x(i), p, i);
    }
    std::vector<Jet> r(static_cast<std::size_t>(model->Count()));
    model->Evaluate<Jet>(xj, r.data());
    for (int i = 0; i < model->Count(); ++i) {
      fjac.row(i) = r[static_cast<std::size_t>(i)].derivatives().transpose();
    }
    return fjac.allFinite() ? 0 : -1;
  }
};

const char* StatusText(Eigen::LevenbergMarquardtSpace::Status status) {
  using namespace Eigen::LevenbergMarquardtSpace;
  switch (status) {
    case ImproperInputParameters:
      return "improper input parameters";
    case RelativeReductionTooSmall:
      return "relative reduction of the cost below ftol";
    case RelativeErrorTooSmall:
      return "relative change of the parameters below xtol";
    case RelativeErrorAndReductionTooSmall:
      return "cost and parameters converged";
    case CosinusTooSmall:
      return "residuals orthogonal to the Jacobian";
    case TooManyFunctionEvaluation:
      return "too many function evaluations";
    case FtolTooSmall:
      return "cost at machine precision";
    case XtolTooSmall:
      return "parameters at machine precision";
    case GtolTooSmall:
      return "gradient at machine precision";
    case UserAsked:
      return "non-finite residuals";
    default:
      return "not started";
  }
}

TsaiCamera RunLm(const ResidualModel& model, const CalibrationOptions& options, RefinementSummary* summary) {
  const int P = model.layout.Size();
  GRASP_CHECK(P <= kMaxLocalParameters, "parameter layout larger than the jet's capacity");
  LmFunctor functor{&model};
  Eigen::LevenbergMarquardt<LmFunctor> lm(functor);
  lm.parameters.maxfev = options.max_function_evaluations;
  lm.parameters.ftol = options.relative_cost_tolerance;
  lm.parameters.xtol = options.relative_parameter_tolerance;
  Eigen::VectorXd x = model.layout.Pack(model.layout.start);
  GRASP_CHECK(x.size() == P, "parameter layout size mismatch");
  Eigen::VectorXd r(model.Count());
  functor(x, r);
  summary->parameters = P;
  summary->initial_cost = 0.5 * r.squaredNorm();
  const auto status = lm.minimize(x);
  functor(x, r);
  summary->final_cost = 0.5 * r.squaredNorm();
  if (model.layout.free_f && model.Count() > P) {
    // σ² (JᵀJ)⁻¹ at the solution, σ² = Σ r² / (m − n); x(0) is f / f0.
    Eigen::MatrixXd J(model.Count(), P);
    functor.df(x, J);
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(JtJ);
    const double sigma2 = r.squaredNorm() / (model.Count() - P);
    if (lu.isInvertible()) {
      const double var = sigma2 * lu.inverse()(0, 0);
      summary->f_relative_stddev = std::sqrt(std::max(0.0, var)) / std::abs(x(0));
    } else {
      summary->f_relative_stddev = std::numeric_limits<double>::infinity();
    }
  }
  summary->function_evaluations = static_cast<int>(lm.nfev);
  summary->jacobian_evaluations = static_cast<int>(lm.njev);
  summary->status = StatusText(status);
  if (!x.allFinite() || status == Eigen::LevenbergMarquardtSpace::UserAsked) {
    throw DegenerateInputError(
        "the nonlinear refinement diverged to non-finite parameters: the data does not fit a camera in front of "
        "the target");
  }
  return model.layout.ToCamera(x);
}

TsaiCamera Refine(std::span<const Correspondence> points, const TsaiCamera& start, bool full, Objective objective,
                  const CalibrationOptions& options, RefinementSummary* summary) {
  ResidualModel model;
  model.points = points;
  model.objective = objective;
  ParameterLayout& layout = model.layout;
  layout.start = start;
  layout.free_f = !(options.known_f_m > 0.0);
  layout.free_pose_and_centre = full;
  layout.f0 = start.f_m;
  layout.t_scale = std::max(start.T_CW.norm(), 1e-6);
  double r2max = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector2d p_d =
        PixelToDistortedSensor<double>(p.pixel, start.sx, start.cx_px, start.cy_px, start.sensor);
    r2max = std::max(r2max, p_d.squaredNorm());
  }
  layout.kappa_scale = r2max > 0.0 ? r2max : 1.0;
  if (model.Count() < layout.Size()) {
    throw DegenerateInputError(
        fmt::format("{} residuals cannot determine {} parameters", model.Count(), layout.Size()));
  }
  return RunLm(model, options, summary);
}

// ---------------------------------------------------------------------------
// Several views, shared intrinsics: parameters [f/f0, κ1·r²max, ΔC_x, ΔC_y] then
// per view [v (3), T/|T0| (3)]; each view's residuals depend on its own 10.

struct MultiViewModel {
  std::vector<std::span<const Correspondence>> views;
  std::vector<ResidualModel> per_view;  // layout.start holds the view's starting pose
  double f0 = 1.0, kappa_scale = 1.0;
  TsaiCamera shared_start;
  int residuals = 0;

  [[nodiscard]] int Size() const { return 4 + 6 * static_cast<int>(views.size()); }

  // The 10 local parameters of view v in the layout of ParameterLayout (full):
  // f, κ1, v (3), T (3), ΔC_x, ΔC_y.
  template <typename T>
  Eigen::Matrix<T, Eigen::Dynamic, 1> Local(const Eigen::Matrix<T, Eigen::Dynamic, 1>& x, std::size_t v) const {
    Eigen::Matrix<T, Eigen::Dynamic, 1> local(10);
    local(0) = x(0);
    local(1) = x(1);
    for (int k = 0; k < 6; ++k) local(2 + k) = x(4 + 6 * static_cast<int>(v) + k);
    local(8) = x(2);
    local(9) = x(3);
    return local;
  }
};

struct MultiViewFunctor {
  using Scalar = double;
  const MultiViewModel* model;

  [[nodiscard]] int values() const { return model->residuals; }
  [[nodiscard]] int inputs() const { return model->Size(); }

  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& fvec) const {
    int offset = 0;
    for (std::size_t v = 0; v < model->views.size(); ++v) {
      const ResidualModel& m = model->per_view[v];
      m.Evaluate<double>(model->Local<double>(x, v), fvec.data() + offset);
      offset += m.Count();
    }
    return fvec.allFinite() ? 0 : -1;
  }

  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& fjac) const {
    fjac.setZero();
    int offset = 0;
    for (std::size_t v = 0; v < model->views.size(); ++v) {
      const ResidualModel& m = model->per_view[v];
      const Eigen::VectorXd local = model->Local<double>(x, v);
      Eigen::Matrix<Jet, Eigen::Dynamic, 1> xj(10);
      for (int i = 0; i < 10; ++i) xj(i) = Jet(local(i), 10, i);
      std::vector<Jet> r(static_cast<std::size_t>(m.Count()));
      m.Evaluate<Jet>(xj, r.data());
      const int columns[10] = {0,
                               1,
                               4 + 6 * static_cast<int>(v),
                               5 + 6 * static_cast<int>(v),
                               6 + 6 * static_cast<int>(v),
                               7 + 6 * static_cast<int>(v),
                               8 + 6 * static_cast<int>(v),
                               9 + 6 * static_cast<int>(v),
                               2,
                               3};
      for (int i = 0; i < m.Count(); ++i) {
        const auto& d = r[static_cast<std::size_t>(i)].derivatives();
        for (int k = 0; k < 10; ++k) fjac(offset + i, columns[k]) = d(k);
      }
      offset += m.Count();
    }
    return fjac.allFinite() ? 0 : -1;
  }
};

ErrorStats Stats(const std::vector<double>& e) {
  ErrorStats s;
  if (e.empty()) return s;
  double sum = 0.0, sum2 = 0.0;
  for (double v : e) {
    sum += v;
    sum2 += v * v;
    s.max = std::max(s.max, v);
  }
  const double n = static_cast<double>(e.size());
  s.mean = sum / n;
  s.stddev = e.size() > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1.0))) : 0.0;
  return s;
}

}  // namespace

OptionGroup DescribeCalibrationOptions(CalibrationOptions& o) {
  return OptionGroup{
      "calibration",
      {FlagField("full_optimisation", o.full_optimisation,
                 "free f, kappa1, Cx, Cy, R and T after Tsai's step 5 (Willson's full optimisation)"),
       FlagField("distorted_objective", o.distorted_objective,
                 "refine on the distorted image-plane error instead of Willson's undistorted error"),
       FlagField("y_equation_only", o.y_equation_only,
                 "Tsai step 5 with equation (4-19) alone, as §4.3.3 words it (Tsai mode only)"),
       NumberField("known_f_m", o.known_f_m, 0.0, 1.0, "m",
                   "known effective focal length, 0 = estimate (for targets parallel to the image, note under 4-38)"),
       NumberField("max_plane_offset_m", o.max_plane_offset_m, 0.0, 1.0, "m",
                   "largest |z_w| of a coplanar calibration point (§4.3.3: z_w = 0)"),
       NumberField("max_linear_f_relative_error", o.max_linear_f_relative_error, 0.0, 1e6, "",
                   "largest relative standard error of f in (4-38) before the target counts as parallel"),
       NumberField("max_f_relative_stddev", o.max_f_relative_stddev, 0.0, 1e6, "",
                   "largest relative standard deviation of the refined f before f counts as undetermined"),
       IntegerField("camera_side", o.camera_side, -1, 1,
                    "side of the target plane the camera is on: +1 (+z, world z up), -1 (-z), 0 either"),
       IntegerField("max_function_evaluations", o.max_function_evaluations, 1, 1000000,
                    "Levenberg-Marquardt residual evaluations (MINPACK maxfev)"),
       NumberField("relative_cost_tolerance", o.relative_cost_tolerance, 0.0, 1.0, "", "Levenberg-Marquardt ftol"),
       NumberField("relative_parameter_tolerance", o.relative_parameter_tolerance, 0.0, 1.0, "",
                   "Levenberg-Marquardt xtol")}};
}

CalibrationResult CalibrateCoplanarTsai(std::span<const Correspondence> points, const TsaiCamera& initial,
                                        const CalibrationOptions& options) {
  CheckInput(points, initial, options);
  const LinearEstimate linear = LinearTsai(points, initial, options);

  CalibrationResult result;
  result.linear_estimate = linear.camera;
  result.linear_f_relative_error = linear.f_relative_error;
  result.used_4_37 = linear.used_4_37;

  // Step 5: f, T_z, κ1 from the linear estimate and κ1 = 0.
  Objective objective = Objective::kUndistorted;
  if (options.distorted_objective)
    objective = Objective::kDistorted;
  else if (options.y_equation_only && !options.full_optimisation)
    objective = Objective::kUndistortedYOnly;
  TsaiCamera camera = Refine(points, linear.camera, /*full=*/false, objective, options, &result.step5);
  // Separability of f and T_z, judged on step 5 (f, T_z, κ1 with R and C
  // held): the full optimisation's f deviation also carries the correlation
  // with a free image centre, which is imprecision, not degeneracy.
  const RefinementSummary& last = result.step5;
  if (!(last.f_relative_stddev <= options.max_f_relative_stddev)) {
    throw DegenerateInputError(fmt::format(
        "the data does not determine f (relative standard deviation {:.3g} > {}; f = {:.4g} m): the target is "
        "too close to parallel to the image plane (tilt about {:.2f} deg; note under (4-38)); tilt the target or "
        "give a known focal length",
        last.f_relative_stddev, options.max_f_relative_stddev, camera.f_m,
        std::acos(std::min(1.0, std::abs(camera.R_CW(2, 2)))) * 180.0 / M_PI));
  }

  if (options.full_optimisation) {
    camera = Refine(points, camera, /*full=*/true, objective, options, &result.full);
  }
  if (!(camera.f_m > 0.0)) {
    throw DegenerateInputError(
        fmt::format("the refinement ended at f = {:.4g} m <= 0: the data does not determine a camera", camera.f_m));
  }
  // The optical centre −Rᵀ T, on the side of z_w = 0 the options ask for.
  const double centre_z = -(camera.R_CW.transpose() * camera.T_CW).z();
  if (options.camera_side != 0 && centre_z * options.camera_side <= 0.0) {
    throw DegenerateInputError(fmt::format(
        "handedness problem: the calibrated camera is on the {} side of the target plane (optical centre at z_w = "
        "{:.4g} m) but calibration.camera_side = {}: the target coordinates are mirrored (x and y swapped or one "
        "negated) or the frame's z axis points away from the camera; fix the points or set camera_side",
        centre_z < 0.0 ? "-z" : "+z", centre_z, options.camera_side));
  }
  result.camera = camera;
  result.errors = ComputeCalibrationErrors(camera, points);
  return result;
}

MultiViewCalibrationResult CalibrateMultiViewTsai(std::span<const std::vector<Correspondence>> views,
                                                  const TsaiCamera& initial, const CalibrationOptions& options) {
  if (views.empty()) throw InvalidArgumentError("CalibrateMultiViewTsai: no views");
  if (options.known_f_m > 0.0) {
    throw InvalidArgumentError("CalibrateMultiViewTsai: known_f_m is not supported; calibrate the views alone");
  }
  CalibrationOptions single = options;
  single.full_optimisation = false;
  single.y_equation_only = false;
  std::vector<TsaiCamera> starts;
  std::vector<double> fs, kappas;
  for (std::size_t v = 0; v < views.size(); ++v) {
    try {
      starts.push_back(CalibrateCoplanarTsai(views[v], initial, single).camera);
    } catch (const DegenerateInputError& e) {
      throw DegenerateInputError(fmt::format("view {}: {}", v, e.what()));
    }
    fs.push_back(starts.back().f_m);
    kappas.push_back(starts.back().kappa1_per_m2);
  }
  const auto median = [](std::vector<double> values) {
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    return values[values.size() / 2];
  };
  TsaiCamera shared = initial;
  shared.f_m = median(fs);
  shared.kappa1_per_m2 = median(kappas);

  MultiViewModel model;
  model.shared_start = shared;
  model.f0 = shared.f_m;
  double r2max = 0.0;
  for (const auto& view : views) {
    for (const auto& p : view) {
      r2max = std::max(
          r2max,
          PixelToDistortedSensor<double>(p.pixel, shared.sx, shared.cx_px, shared.cy_px, shared.sensor).squaredNorm());
    }
  }
  model.kappa_scale = r2max > 0.0 ? r2max : 1.0;
  const Objective objective = options.distorted_objective ? Objective::kDistorted : Objective::kUndistorted;
  Eigen::VectorXd x(4 + 6 * static_cast<int>(views.size()));
  x(0) = 1.0;
  x(1) = shared.kappa1_per_m2 * model.kappa_scale;
  x(2) = 0.0;
  x(3) = 0.0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    model.views.emplace_back(views[v]);
    ResidualModel m;
    m.points = views[v];
    m.objective = objective;
    m.layout.free_f = true;
    m.layout.free_pose_and_centre = true;
    m.layout.f0 = model.f0;
    m.layout.kappa_scale = model.kappa_scale;
    m.layout.start = shared;  // shared intrinsics at their start, the view's own pose
    m.layout.start.R_CW = starts[v].R_CW;
    m.layout.start.T_CW = starts[v].T_CW;
    m.layout.t_scale = std::max(starts[v].T_CW.norm(), 1e-6);
    model.residuals += m.Count();
    x.segment<3>(4 + 6 * static_cast<int>(v)).setZero();
    x.segment<3>(7 + 6 * static_cast<int>(v)) = starts[v].T_CW / m.layout.t_scale;
    model.per_view.push_back(m);
  }

  MultiViewFunctor functor{&model};
  Eigen::LevenbergMarquardt<MultiViewFunctor> lm(functor);
  lm.parameters.maxfev = options.max_function_evaluations;
  lm.parameters.ftol = options.relative_cost_tolerance;
  lm.parameters.xtol = options.relative_parameter_tolerance;
  MultiViewCalibrationResult result;
  Eigen::VectorXd r(model.residuals);
  functor(x, r);
  result.refinement.parameters = static_cast<int>(x.size());
  result.refinement.initial_cost = 0.5 * r.squaredNorm();
  const auto status = lm.minimize(x);
  functor(x, r);
  result.refinement.final_cost = 0.5 * r.squaredNorm();
  result.refinement.function_evaluations = static_cast<int>(lm.nfev);
  result.refinement.jacobian_evaluations = static_cast<int>(lm.njev);
  result.refinement.status = StatusText(status);
  if (!x.allFinite() || status == Eigen::LevenbergMarquardtSpace::UserAsked) {
    throw DegenerateInputError("the multi-view refinement diverged to non-finite parameters");
  }
  std::vector<Correspondence> all;
  for (std::size_t v = 0; v < views.size(); ++v) {
    const TsaiCamera camera = model.per_view[v].layout.ToCamera(model.Local<double>(x, v));
    result.cameras.push_back(camera);
    result.errors.push_back(ComputeCalibrationErrors(camera, views[v]));
  }
  // Combined statistics: recompute over every point with its own view's camera.
  std::vector<double> d, u, o;
  for (std::size_t v = 0; v < views.size(); ++v) {
    for (const auto& p : views[v]) {
      const CalibrationErrors e = ComputeCalibrationErrors(result.cameras[v], std::span<const Correspondence>(&p, 1));
      d.push_back(e.distorted_px.mean);
      u.push_back(e.undistorted_px.mean);
      o.push_back(e.object_space_m.mean);
    }
  }
  result.combined.distorted_px = Stats(d);
  result.combined.undistorted_px = Stats(u);
  result.combined.object_space_m = Stats(o);
  result.combined.points = static_cast<int>(d.size());
  return result;
}

namespace internal {

double TySquaredFromC(double r1p, double r2p, double r4p, double r5p) {
  const double largest = std::max({std::abs(r1p), std::abs(r2p), std::abs(r4p), std::abs(r5p)});
  const double vanish = 1e-10 * largest;  // an element "vanishes" when it is at rounding level of the others
  const auto zero = [vanish](double v) { return std::abs(v) <= vanish; };
  // (4-28), T_y² = (r_i'² + r_j'²)⁻¹ — the thesis prints it without the inverse.
  if (zero(r1p) && zero(r2p)) return 1.0 / (r4p * r4p + r5p * r5p);
  if (zero(r4p) && zero(r5p)) return 1.0 / (r1p * r1p + r2p * r2p);
  if (zero(r1p) && zero(r4p)) return 1.0 / (r2p * r2p + r5p * r5p);
  if (zero(r2p) && zero(r5p)) return 1.0 / (r1p * r1p + r4p * r4p);
  const double sr = r1p * r1p + r2p * r2p + r4p * r4p + r5p * r5p;  // (4-27)
  const double det = r1p * r5p - r4p * r2p;
  // (4-26), T_y² = (S_r − √(S_r² − 4 D²)) / (2 D²), evaluated in the equal form
  // 2 / (S_r + √(S_r² − 4 D²)), which does not cancel when D is small.
  const double disc = std::max(0.0, sr * sr - 4.0 * det * det);
  return 2.0 / (sr + std::sqrt(disc));
}

}  // namespace internal

CalibrationErrors ComputeCalibrationErrors(const TsaiCamera& camera, std::span<const Correspondence> points) {
  std::vector<double> distorted, undistorted, object;
  distorted.reserve(points.size());
  undistorted.reserve(points.size());
  object.reserve(points.size());
  const double dxp = camera.sensor.EffectiveDxM();
  for (const auto& point : points) {
    const Eigen::Vector3d p_C = camera.WorldToCamera(point.p_W);
    // Distorted image plane: projected vs measured pixel. A point without an
    // image (behind the camera, beyond the fold) counts with its fold pixel.
    Eigen::Vector2d pixel;
    WorldToPixel<double>(point.p_W, camera.R_CW, camera.T_CW, camera.f_m, camera.kappa1_per_m2, camera.sx, camera.cx_px,
                         camera.cy_px, camera.sensor, &pixel);
    distorted.push_back((pixel - point.pixel).norm());
    // Undistorted image plane, in pixels (Willson's undistorted_image_plane_error_stats).
    const Eigen::Vector2d p_u_model = CameraToUndistortedSensor<double>(p_C, camera.f_m);
    const Eigen::Vector2d p_u_meas = camera.PixelToUndistortedSensor(point.pixel);
    const double ex = camera.sx * (p_u_model.x() - p_u_meas.x()) / dxp;
    const double ey = (p_u_model.y() - p_u_meas.y()) / camera.sensor.dy_m;
    undistorted.push_back(std::hypot(ex, ey));
    // Object space: closest approach of the measured pixel's ray to the point.
    const Eigen::Vector3d d(p_u_meas.x(), p_u_meas.y(), camera.f_m);
    const double t = p_C.dot(d) / d.squaredNorm();
    object.push_back((p_C - t * d).norm());
  }
  CalibrationErrors errors;
  errors.distorted_px = Stats(distorted);
  errors.undistorted_px = Stats(undistorted);
  errors.object_space_m = Stats(object);
  errors.points = static_cast<int>(points.size());
  return errors;
}

}  // namespace grasp

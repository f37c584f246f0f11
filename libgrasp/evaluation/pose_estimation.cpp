#include "grasp/evaluation/pose_estimation.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <optional>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

constexpr int kMinPoints = 4;  // POSIT's object matrix needs three independent vectors from the reference point

/// The matches' model points (3 × N) and normalised image points (2 × N): x/z, y/z in the camera frame.
struct NormalisedPoints {
  Eigen::Matrix3Xd object;
  Eigen::Matrix2Xd image;
};

NormalisedPoints Normalise(std::span<const PointMatch> matches, const TsaiCamera& camera) {
  NormalisedPoints out;
  const Eigen::Index n = static_cast<Eigen::Index>(matches.size());
  out.object.resize(3, n);
  out.image.resize(2, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const PointMatch& m = matches[static_cast<std::size_t>(i)];
    out.object.col(i) = m.p_O;
    // (4-22, 4-23), (4-10 … 4-14): the undistorted sensor point, then (4-8, 4-9) divided by f.
    out.image.col(i) = camera.PixelToUndistortedSensor(m.pixel) / camera.f_m;
  }
  return out;
}

/// The nearest rotation (Frobenius) to M: U Vᵀ with the sign of the last singular vector fixed so det = +1.
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

/// σ3 / σ1 of the centred points: their spread off the best plane over their largest spread in it.
double PlanarityRatio(const Eigen::Matrix3Xd& p) {
  const Eigen::Matrix3Xd centred = p.colwise() - p.rowwise().mean();
  const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues();
  return s(0) > 0.0 ? s(2) / s(0) : 0.0;
}

PoseEstimate Failure(PoseEstimate e, PoseStatus status, std::string reason) {
  e.status = status;
  e.reason = std::move(reason);
  return e;
}

/// DeMenthon & Davis (1995), non-coplanar POSIT on normalised coordinates (focal length 1).
PoseEstimate Posit(const NormalisedPoints& pts, const PoseOptions& options) {
  PoseEstimate e;
  e.method = PoseMethod::kPosit;
  e.points = static_cast<int>(pts.object.cols());
  const double ratio = PlanarityRatio(pts.object);
  if (ratio < options.coplanar_ratio) {
    return Failure(e, PoseStatus::kDegenerate,
                   fmt::format("the {} model points are coplanar (off-plane spread / in-plane spread = {:.3g} < "
                               "pose.coplanar_ratio = {:.3g}): POSIT needs points off one plane",
                               e.points, ratio, options.coplanar_ratio));
  }
  const Eigen::Index n = pts.object.cols() - 1;
  const Eigen::Vector3d M0 = pts.object.col(0);
  // The object matrix A: rows M_i − M_0; B its pseudo-inverse (3 × n).
  Eigen::MatrixX3d A(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) A.row(i) = (pts.object.col(i + 1) - M0).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixX3d> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::Vector3d s = svd.singularValues();
  const Eigen::Matrix3d S_inv = s.cwiseInverse().asDiagonal();
  const Eigen::Matrix3Xd B = svd.matrixV() * S_inv * svd.matrixU().transpose();

  const double x0 = pts.image(0, 0);
  const double y0 = pts.image(1, 0);
  Eigen::VectorXd eps = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd xs(n), ys(n);
  Eigen::Vector3d i_row = Eigen::Vector3d::UnitX();
  Eigen::Vector3d j_row = Eigen::Vector3d::UnitY();
  Eigen::Vector3d k_row = Eigen::Vector3d::UnitZ();
  double Z0 = 0.0;
  bool converged = false;
  for (int it = 1; it <= options.posit_max_iterations; ++it) {
    // SOP image of the points with the current perspective corrections ε_i.
    for (Eigen::Index k = 0; k < n; ++k) {
      xs(k) = pts.image(0, k + 1) * (1.0 + eps(k)) - x0;
      ys(k) = pts.image(1, k + 1) * (1.0 + eps(k)) - y0;
    }
    const Eigen::Vector3d I = B * xs;
    const Eigen::Vector3d J = B * ys;
    const double nI = I.norm();
    const double nJ = J.norm();
    if (!(nI > 0.0 && nJ > 0.0 && std::isfinite(nI) && std::isfinite(nJ))) {
      return Failure(e, PoseStatus::kDegenerate, "POSIT: the image points give no scale (all at one place)");
    }
    const double scale = 0.5 * (nI + nJ);  // s = f / Z0 with f = 1
    i_row = I / nI;
    j_row = J / nJ;
    k_row = i_row.cross(j_row);
    const double nk = k_row.norm();
    if (!(nk > 0.0)) return Failure(e, PoseStatus::kDegenerate, "POSIT: the image rows I and J are parallel");
    k_row /= nk;
    Z0 = 1.0 / scale;
    const Eigen::VectorXd eps_new = (A * k_row) / Z0;
    // How far the corrected image points moved: |x_i| |Δε_i| (normalised units).
    double moved = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      moved = std::max(moved, pts.image.col(k + 1).norm() * std::abs(eps_new(k) - eps(k)));
    }
    eps = eps_new;
    e.iterations = it;
    if (moved < options.posit_tolerance) {
      converged = true;
      break;
    }
  }
  Eigen::Matrix3d R;
  R.row(0) = i_row.transpose();
  R.row(1) = j_row.transpose();
  R.row(2) = k_row.transpose();
  R = NearestRotation(R);
  const Eigen::Vector3d T0(x0 * Z0, y0 * Z0, Z0);  // the reference point in c
  e.X_CO.linear() = R;
  e.X_CO.translation() = T0 - R * M0;
  if (!converged) {
    return Failure(e, PoseStatus::kNotConverged,
                   fmt::format("POSIT did not converge in pose.posit_max_iterations = {} iterations",
                               options.posit_max_iterations));
  }
  e.status = PoseStatus::kOk;
  return e;
}

void ToCv(const Eigen::Isometry3d& X, cv::Mat& rvec, cv::Mat& tvec) {
  cv::Mat R;
  cv::eigen2cv(Eigen::Matrix3d(X.linear()), R);
  cv::Rodrigues(R, rvec);
  tvec = (cv::Mat_<double>(3, 1) << X.translation().x(), X.translation().y(), X.translation().z());
}

Eigen::Isometry3d FromCv(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d R_e;
  cv::cv2eigen(R, R_e);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R_e;
  X.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return X;
}

struct CvPoints {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
};

CvPoints ToCvPoints(const NormalisedPoints& pts) {
  CvPoints out;
  for (Eigen::Index i = 0; i < pts.object.cols(); ++i) {
    out.object.emplace_back(pts.object(0, i), pts.object(1, i), pts.object(2, i));
    out.image.emplace_back(pts.image(0, i), pts.image(1, i));
  }
  return out;
}

/// kPositRefined's LM stops when a step changes (rvec, tvec) by less than this (rad, m), or after so many steps.
/// DBL_EPSILON would never be reached on noisy data (100 steps, 160 µs); 1e-12 is reached in a handful.
constexpr double kLmStep = 1e-12;
constexpr int kLmMaxIterations = 50;

/// Levenberg–Marquardt on the normalised reprojection error from `X_CO` (K = I, no distortion).
Eigen::Isometry3d RefineLm(const CvPoints& cv_pts, const Eigen::Isometry3d& X_CO) {
  cv::Mat rvec, tvec;
  ToCv(X_CO, rvec, tvec);
  cv::solvePnPRefineLM(cv_pts.object, cv_pts.image, cv::Mat::eye(3, 3, CV_64F), cv::noArray(), rvec, tvec,
                       cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, kLmMaxIterations, kLmStep));
  return FromCv(rvec, tvec);
}

/// cv::solvePnP on normalised points. SOLVEPNP_ITERATIVE's own start is a DLT (non-planar points, needs ≥ 6) or a
/// homography (planar points, ≥ 4): with 4 or 5 points off one plane it is started from POSIT instead
/// (useExtrinsicGuess), or from SQPnP when POSIT fails.
PoseEstimate Pnp(const NormalisedPoints& pts, PoseMethod method, const PoseOptions& options) {
  PoseEstimate e;
  e.method = method;
  e.points = static_cast<int>(pts.object.cols());
  const CvPoints cv_pts = ToCvPoints(pts);
  const cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat rvec, tvec;
  try {
    bool solved = false;
    if (method == PoseMethod::kPnpSqpnp) {
      // SQPnP's rank and orthogonality thresholds are absolute: give it the points centred and scaled to unit RMS
      // spread (a pose is the same up to that similarity: p_C = R (p_O − c) + s t').
      const Eigen::Vector3d c = pts.object.rowwise().mean();
      const double spread = std::sqrt((pts.object.colwise() - c).squaredNorm() / static_cast<double>(e.points));
      CvPoints scaled = cv_pts;
      for (std::size_t i = 0; i < scaled.object.size(); ++i) {
        const Eigen::Vector3d q = (pts.object.col(static_cast<Eigen::Index>(i)) - c) / spread;
        scaled.object[i] = cv::Point3d(q.x(), q.y(), q.z());
      }
      solved = cv::solvePnP(scaled.object, scaled.image, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_SQPNP);
      if (solved) {
        rvec.convertTo(rvec, CV_64F);
        tvec.convertTo(tvec, CV_64F);
        Eigen::Isometry3d X = FromCv(rvec, tvec);
        X.translation() = spread * X.translation() - X.linear() * c;
        ToCv(X, rvec, tvec);
      }
    } else {
      constexpr int kDltMinPoints = 6;
      const bool planar = PlanarityRatio(pts.object) < options.coplanar_ratio;
      bool guess = false;
      if (!planar && e.points < kDltMinPoints) {
        const PoseEstimate posit = Posit(pts, options);
        if (posit.ok()) {
          ToCv(posit.X_CO, rvec, tvec);
        } else if (!cv::solvePnP(cv_pts.object, cv_pts.image, K, cv::noArray(), rvec, tvec, false,
                                 cv::SOLVEPNP_SQPNP)) {
          return Failure(e, PoseStatus::kDegenerate, "solvePnP: no start for the iterative method");
        }
        guess = true;
      }
      solved = cv::solvePnP(cv_pts.object, cv_pts.image, K, cv::noArray(), rvec, tvec, guess, cv::SOLVEPNP_ITERATIVE);
    }
    if (!solved || rvec.empty() || tvec.empty()) {
      return Failure(e, PoseStatus::kDegenerate, fmt::format("solvePnP ({}) found no solution", PoseMethodName(method)));
    }
    rvec.convertTo(rvec, CV_64F);
    tvec.convertTo(tvec, CV_64F);
    e.X_CO = FromCv(rvec, tvec);
  } catch (const cv::Exception& ex) {
    return Failure(e, PoseStatus::kDegenerate, fmt::format("solvePnP ({}): {}", PoseMethodName(method), ex.err));
  }
  if (!e.X_CO.matrix().allFinite()) {
    return Failure(e, PoseStatus::kDegenerate, fmt::format("solvePnP ({}) gave a non-finite pose", PoseMethodName(method)));
  }
  e.status = PoseStatus::kOk;
  return e;
}

/// Behind-camera check and the pixel reprojection error through the full Tsai camera.
void Finish(std::span<const PointMatch> matches, const TsaiCamera& camera, PoseEstimate& e) {
  const Eigen::Isometry3d X_WO = camera.X_WC() * e.X_CO;
  double sum2 = 0.0;
  double worst = 0.0;
  for (const PointMatch& m : matches) {
    const Eigen::Vector3d p_C = e.X_CO * m.p_O;
    if (!(p_C.z() > 0.0)) {
      e.status = PoseStatus::kBehindCamera;
      e.reason = fmt::format("target {} would be {:.4g} m behind the camera", m.id, -p_C.z());
      return;
    }
    const std::optional<Eigen::Vector2d> px = camera.Project(X_WO * m.p_O);
    if (!px) {
      e.status = PoseStatus::kDegenerate;
      e.reason = fmt::format("target {} projects beyond the camera's distortion fold", m.id);
      return;
    }
    const double d = (*px - m.pixel).norm();
    sum2 += d * d;
    worst = std::max(worst, d);
  }
  e.reprojection_rms_px = std::sqrt(sum2 / static_cast<double>(matches.size()));
  e.reprojection_max_px = worst;
}

}  // namespace

std::vector<PointMatch> MatchTargets(const TargetDetection& detection, const TargetModel& model,
                                     std::vector<int>* unknown_ids) {
  std::vector<PointMatch> out;
  for (const DetectedTarget& t : detection.targets) {
    const RingTargetSpec* spec = model.Find(t.id);
    if (spec == nullptr) {
      if (unknown_ids != nullptr) unknown_ids->push_back(t.id);
      continue;
    }
    out.push_back(PointMatch{t.id, spec->centre_O, t.centroid_px});
  }
  return out;
}

const char* PoseMethodName(PoseMethod method) {
  switch (method) {
    case PoseMethod::kPosit: return "posit";
    case PoseMethod::kPositRefined: return "posit_refined";
    case PoseMethod::kPnpIterative: return "pnp_iterative";
    case PoseMethod::kPnpSqpnp: return "pnp_sqpnp";
  }
  GRASP_CHECK(false, "unknown PoseMethod");
  return "";
}

PoseMethod PoseMethodFromName(const std::string& name) {
  for (const PoseMethod m : kAllPoseMethods) {
    if (name == PoseMethodName(m)) return m;
  }
  throw InvalidArgumentError(
      fmt::format("pose method '{}': expected one of posit, posit_refined, pnp_iterative, pnp_sqpnp", name));
}

const char* PoseStatusName(PoseStatus status) {
  switch (status) {
    case PoseStatus::kOk: return "ok";
    case PoseStatus::kTooFewPoints: return "too_few_points";
    case PoseStatus::kDegenerate: return "degenerate";
    case PoseStatus::kNotConverged: return "not_converged";
    case PoseStatus::kBehindCamera: return "behind_camera";
  }
  GRASP_CHECK(false, "unknown PoseStatus");
  return "";
}

OptionGroup DescribePoseOptions(PoseOptions& o) {
  return OptionGroup{
      "pose",
      {NumberField("posit_tolerance", o.posit_tolerance, 1e-15, 1e-2, "",
                   "POSIT stops when no image point moves more than this (normalised units, about px / f_px)"),
       IntegerField("posit_max_iterations", o.posit_max_iterations, 1, 100000,
                    "POSIT's iteration limit (DeMenthon & Davis 1995 converge in a few)"),
       NumberField("coplanar_ratio", o.coplanar_ratio, 0.0, 0.5, "",
                   "points whose off-plane spread over in-plane spread is below this are coplanar for POSIT")}};
}

void ValidatePoseOptions(const PoseOptions& options) {
  PoseOptions copy = options;
  const OptionGroup group = DescribePoseOptions(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
}

PoseEstimate EstimatePose(std::span<const PointMatch> matches, const TsaiCamera& camera, PoseMethod method,
                          const PoseOptions& options) {
  ValidateTsaiCamera(camera);
  ValidatePoseOptions(options);
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (!matches[i].p_O.allFinite() || !matches[i].pixel.allFinite()) {
      throw InvalidArgumentError(fmt::format("pose: match {} (target {}) has a non-finite model point or pixel: "
                                             "expected finite values",
                                             i, matches[i].id));
    }
  }
  PoseEstimate e;
  e.method = method;
  e.points = static_cast<int>(matches.size());
  if (e.points < kMinPoints) {
    return Failure(e, PoseStatus::kTooFewPoints,
                   fmt::format("{} matched targets: the pose needs at least {}", e.points, kMinPoints));
  }
  const NormalisedPoints pts = Normalise(matches, camera);
  switch (method) {
    case PoseMethod::kPosit:
      e = Posit(pts, options);
      break;
    case PoseMethod::kPositRefined: {
      e = Posit(pts, options);
      e.method = PoseMethod::kPositRefined;
      if (e.ok()) {
        try {
          e.X_CO = RefineLm(ToCvPoints(pts), e.X_CO);
        } catch (const cv::Exception& ex) {
          return Failure(e, PoseStatus::kDegenerate, fmt::format("solvePnPRefineLM: {}", ex.err));
        }
      }
      break;
    }
    case PoseMethod::kPnpIterative:
    case PoseMethod::kPnpSqpnp:
      e = Pnp(pts, method, options);
      break;
  }
  if (e.ok()) Finish(matches, camera, e);
  return e;
}

}  // namespace grasp

#pragma once
// Synthetic ground truth for the camera tests: a Tsai camera looking at a
// planar grid from a chosen tilt, and its exact or noisy correspondences.
#include <Eigen/Core>
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "grasp/camera/calibration.hpp"
#include "grasp/camera/tsai_camera.hpp"
#include "grasp/core/random.hpp"

namespace grasp::testing {

/// A camera whose optical axis passes through `target_W`, from `distance_m`
/// away, tilted `tilt_rad` from the plane normal (+z) in the azimuth
/// `azimuth_rad`, rolled about its optical axis by `roll_rad`.
inline TsaiCamera LookAtTarget(TsaiCamera camera, const Eigen::Vector3d& target_W, double distance_m, double tilt_rad,
                               double azimuth_rad, double roll_rad) {
  const Eigen::Vector3d eye =
      target_W + distance_m * Eigen::Vector3d(std::sin(tilt_rad) * std::cos(azimuth_rad),
                                              std::sin(tilt_rad) * std::sin(azimuth_rad), std::cos(tilt_rad));
  const Eigen::Vector3d z = (target_W - eye).normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z * z.x();
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitY() - z * z.y();
  x.normalize();
  Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R_WC;
  R_WC.col(0) = x;
  R_WC.col(1) = y;
  R_WC.col(2) = z;
  R_WC = R_WC * Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = R_WC;
  X_WC.translation() = eye;
  camera.SetPoseInWorld(X_WC);
  return camera;
}

/// The thesis camera (Dragonfly2, 648 × 488, 7.4 µm) with an 8 mm lens and
/// mild barrel distortion, image centre off the nominal middle.
inline TsaiCamera TruthCamera() {
  TsaiCamera camera = NominalCamera(Dragonfly2Icx424Sensor(), 8.0e-3);
  camera.kappa1_per_m2 = 1500.0;  // ~1.2 % radial shift at the image corner
  camera.cx_px = 330.2;
  camera.cy_px = 239.7;
  return camera;
}

/// A cols × rows grid with the given spacing in the plane z = 0, starting at `origin`.
inline std::vector<Eigen::Vector3d> GridPoints(int cols, int rows, double spacing_m, const Eigen::Vector2d& origin) {
  std::vector<Eigen::Vector3d> points;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      points.emplace_back(origin.x() + c * spacing_m, origin.y() + r * spacing_m, 0.0);
    }
  }
  return points;
}

/// Correspondences of the points through the camera, with Gaussian pixel noise
/// of `noise_px` per coordinate. Points without an image, or outside it, are skipped.
inline std::vector<Correspondence> Observe(const TsaiCamera& camera, const std::vector<Eigen::Vector3d>& points,
                                           double noise_px, Rng* rng) {
  std::vector<Correspondence> out;
  for (const auto& p : points) {
    const auto pixel = camera.Project(p);
    if (!pixel) continue;
    const auto& sensor = camera.sensor;
    if (pixel->x() < 0.0 || pixel->y() < 0.0 || pixel->x() > sensor.width_px - 1.0 ||
        pixel->y() > sensor.height_px - 1.0) {
      continue;  // outside the image
    }
    Correspondence c;
    c.p_W = p;
    c.pixel = *pixel;
    if (noise_px > 0.0) c.pixel += Eigen::Vector2d(rng->Normal(0.0, noise_px), rng->Normal(0.0, noise_px));
    out.push_back(c);
  }
  return out;
}

/// The standard tilted view of a 10 × 8 grid of 15 mm spacing used by the
/// recovery tests: 35° tilt at 0.4 m; the grid fills most of the image.
inline TsaiCamera StandardView(const TsaiCamera& intrinsics) {
  return LookAtTarget(intrinsics, Eigen::Vector3d(0.0875, 0.0625, 0.0), 0.40, 35.0 * M_PI / 180.0, 200.0 * M_PI / 180.0,
                      0.3);
}

inline std::vector<Eigen::Vector3d> StandardGrid() { return GridPoints(12, 10, 0.016, {0.0, -0.01}); }

/// Sum of squared distorted image-plane errors [px²].
inline double DistortedSse(const TsaiCamera& camera, const std::vector<Correspondence>& points) {
  double sse = 0.0;
  for (const auto& c : points) {
    const auto pixel = camera.Project(c.p_W);
    sse += pixel ? (*pixel - c.pixel).squaredNorm() : 1e12;
  }
  return sse;
}

/// Sum of squared undistorted image-plane errors [px²] (Willson's measure).
inline double UndistortedSse(const TsaiCamera& camera, const std::vector<Correspondence>& points) {
  double sse = 0.0;
  for (const auto& c : points) {
    const Eigen::Vector3d p_C = camera.WorldToCamera(c.p_W);
    const Eigen::Vector2d model(camera.f_m * p_C.x() / p_C.z(), camera.f_m * p_C.y() / p_C.z());
    const Eigen::Vector2d meas = camera.PixelToUndistortedSensor(c.pixel);
    const double ex = camera.sx * (model.x() - meas.x()) / camera.sensor.EffectiveDxM();
    const double ey = (model.y() - meas.y()) / camera.sensor.dy_m;
    sse += ex * ex + ey * ey;
  }
  return sse;
}

// The camera's 10 free parameters of the full optimisation, for the Cramér–Rao
// bound: f, κ1, C_x, C_y, rotation (3, left perturbation), T (3).
inline TsaiCamera Perturb(const TsaiCamera& c, int k, double h) {
  TsaiCamera p = c;
  switch (k) {
    case 0:
      p.f_m += h;
      break;
    case 1:
      p.kappa1_per_m2 += h;
      break;
    case 2:
      p.cx_px += h;
      break;
    case 3:
      p.cy_px += h;
      break;
    case 4:
    case 5:
    case 6:
      p.R_CW = Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(k - 4)).toRotationMatrix() * c.R_CW;
      break;
    default:
      p.T_CW(k - 7) += h;
      break;
  }
  return p;
}

// Standard deviations of the 10 parameters for isotropic pixel noise σ:
// sqrt(diag(σ² (JᵀJ)⁻¹)) with J the Jacobian of the projections (central
// differences through TsaiCamera::Project, independent of the solver's AutoDiff).
inline Eigen::Matrix<double, 10, 1> CramerRaoStddev(const TsaiCamera& truth, const std::vector<Eigen::Vector3d>& points,
                                                    double sigma_px) {
  const double steps[10] = {1e-8, 1e-2, 1e-4, 1e-4, 1e-8, 1e-8, 1e-8, 1e-8, 1e-8, 1e-8};
  Eigen::MatrixXd J(2 * points.size(), 10);
  for (int k = 0; k < 10; ++k) {
    const TsaiCamera plus = Perturb(truth, k, steps[k]), minus = Perturb(truth, k, -steps[k]);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2d d = (*plus.Project(points[i]) - *minus.Project(points[i])) / (2 * steps[k]);
      J.block<2, 1>(2 * i, k) = d;
    }
  }
  const Eigen::MatrixXd cov = sigma_px * sigma_px * (J.transpose() * J).inverse();
  return cov.diagonal().cwiseSqrt();
}

}  // namespace grasp::testing

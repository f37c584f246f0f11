#pragma once
// Test helpers for the carving suites (no simulator): the nine §5.2.2
// viewpoints computed here from Table 5-1 (the same geometry as
// sim/views.hpp, which test_carving must not link), the simulated
// eye-in-hand camera's intrinsics, and exact silhouettes of unions of
// oriented boxes, one ray per pixel centre (TsaiCamera::PixelRay).
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/core.hpp>
#include <vector>

#include "grasp/camera/sensor.hpp"
#include "grasp/camera/tsai_camera.hpp"
#include "grasp/carving/beam_model.hpp"

namespace grasp::testing {

/// A box of half sizes `half_m` centred at X_WB's origin, axes X_WB's. [m]
struct OrientedBox {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_m = Eigen::Vector3d::Constant(0.01);
};

inline Eigen::Isometry3d TestLookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                    const Eigen::Vector3d& x_hint) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = (x_hint - x_hint.dot(z) * z).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
}

inline Eigen::Isometry3d TestRotationAbout(const Eigen::Vector3d& point, const Eigen::Vector3d& axis, double angle) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  X.translation() = point - X.linear() * point;
  return X;
}

/// The overhead camera, then slanted 1 … 8 (Table 5-1: h = 309 mm, z_drop = 15 mm, θ_im = π/6, (5-6)),
/// with the simulated eye-in-hand intrinsics (f = 6 mm, κ1 = 2000 /m², centre (326.3, 240.8)).
inline std::vector<TsaiCamera> ThesisViewCameras(const Eigen::Vector2d& centre_W) {
  TsaiCamera camera = NominalCamera(Dragonfly2Icx424Sensor(), 6.0e-3);
  camera.kappa1_per_m2 = 2000.0;
  camera.cx_px = 326.3;
  camera.cy_px = 240.8;
  const Eigen::Vector3d c(centre_W.x(), centre_W.y(), 0.015);
  const Eigen::Isometry3d X_overhead = TestLookAt(c + 0.309 * Eigen::Vector3d::UnitZ(), c, Eigen::Vector3d::UnitY());
  std::vector<TsaiCamera> cameras;
  camera.SetPoseInWorld(X_overhead);
  cameras.push_back(camera);
  for (int k = 1; k <= 8; ++k) {
    const double theta = -1.92 + (k - 1) * std::numbers::pi / 6.0;
    camera.SetPoseInWorld(TestRotationAbout(c, Eigen::Vector3d::UnitZ(), theta) *
                          TestRotationAbout(c, Eigen::Vector3d::UnitY(), std::numbers::pi / 6.0) * X_overhead);
    cameras.push_back(camera);
  }
  return cameras;
}

/// Whether the ray hits the box (slab test in the box frame).
inline bool RayHitsBox(const Ray& ray, const OrientedBox& box) {
  const Eigen::Isometry3d X_BW = box.X_WB.inverse();
  const Eigen::Vector3d o = X_BW * ray.origin_W, d = X_BW.linear() * ray.direction_W;
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(o[k]) > box.half_m[k]) return false;
      continue;
    }
    double a = (-box.half_m[k] - o[k]) / d[k], b = (box.half_m[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1;
}

/// The exact silhouette (255 where a pixel centre's ray hits a box).
inline cv::Mat BoxesMask(const TsaiCamera& camera, const std::vector<OrientedBox>& boxes) {
  cv::Mat mask = cv::Mat::zeros(camera.sensor.height_px, camera.sensor.width_px, CV_8UC1);
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      const Ray ray = camera.PixelRay(Eigen::Vector2d(x, y));
      for (const OrientedBox& box : boxes) {
        if (RayHitsBox(ray, box)) {
          mask.at<std::uint8_t>(y, x) = 255;
          break;
        }
      }
    }
  }
  return mask;
}

/// Points on the boxes' faces on a grid of `spacing_m` (faces inside another box included: harmless for containment).
inline std::vector<Eigen::Vector3d> BoxSurfacePoints(const std::vector<OrientedBox>& boxes, double spacing_m) {
  std::vector<Eigen::Vector3d> points;
  for (const OrientedBox& box : boxes) {
    for (int axis = 0; axis < 3; ++axis) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      const int na = static_cast<int>(std::ceil(2 * box.half_m[a] / spacing_m));
      const int nb = static_cast<int>(std::ceil(2 * box.half_m[b] / spacing_m));
      for (double sign : {-1.0, 1.0}) {
        for (int i = 0; i <= na; ++i) {
          for (int j = 0; j <= nb; ++j) {
            Eigen::Vector3d p_B;
            p_B[axis] = sign * box.half_m[axis];
            p_B[a] = -box.half_m[a] + 2 * box.half_m[a] * i / na;
            p_B[b] = -box.half_m[b] + 2 * box.half_m[b] * j / nb;
            points.push_back(box.X_WB * p_B);
          }
        }
      }
    }
  }
  return points;
}

/// How far p lies outside the stack's union of beams (0 inside), searching the cells within `reach_m`. [m]
inline double DistanceOutsideStack(const BeamStack& stack, const Eigen::Vector3d& p, double reach_m) {
  const int u_axis = stack.axis == 0 ? 1 : 0;
  const double u = p[u_axis], z = p.z(), t = p[stack.axis];
  const double half = 0.5 * stack.pitch_m;
  double best = std::numeric_limits<double>::infinity();
  const int iu0 = static_cast<int>(std::floor((u - reach_m - stack.origin.x()) / stack.pitch_m));
  const int iz0 = static_cast<int>(std::floor((z - reach_m - stack.origin.y()) / stack.pitch_m));
  const int iu1 = static_cast<int>(std::ceil((u + reach_m - stack.origin.x()) / stack.pitch_m));
  const int iz1 = static_cast<int>(std::ceil((z + reach_m - stack.origin.y()) / stack.pitch_m));
  for (int iz = std::max(0, iz0); iz <= std::min(stack.count_z - 1, iz1); ++iz) {
    for (int iu = std::max(0, iu0); iu <= std::min(stack.count_u - 1, iu1); ++iu) {
      const Beam& beam = stack.beams[stack.Index(iu, iz)];
      if (!beam.exists) continue;
      const Eigen::Vector2d c = stack.CellCentre(stack.Index(iu, iz));
      const double du = std::max(0.0, std::abs(u - c.x()) - half);
      const double dz = std::max(0.0, std::abs(z - c.y()) - half);
      const double dt = std::max({0.0, beam.lo - t, t - beam.hi});
      best = std::min(best, std::sqrt(du * du + dz * dz + dt * dt));
    }
  }
  return best;
}

}  // namespace grasp::testing

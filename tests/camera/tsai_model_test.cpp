// The Tsai camera model (§4.3.1–4.3.2): each equation, the exact radial
// cubic, and the round trips project ↔ back-project, distort ↔ undistort.
#include "grasp/camera/tsai_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <unsupported/Eigen/AutoDiff>

#include "common/eigen_expect.hpp"
#include "common/expect_error.hpp"
#include "grasp/camera/tsai_camera.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "synthetic.hpp"

using grasp::testing::MaxAbsDiffWithin;
using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

TEST(RadialCubic, RootSolvesTheCubicAcrossItsRange) {
  // c u³ + u − 1 = 0 for c from the fold (−4/27) to strong barrel distortion,
  // including both sides of the series/closed-form switch at |c| = 1e-4.
  const double cs[] = {-4.0 / 27.0, -0.1,      -1e-2, -1.0001e-4, -0.9999e-4, -1e-8, 0.0,  1e-12,
                       0.9999e-4,   1.0001e-4, 1e-3,  0.05,       0.3,        1.0,   10.0, 1e4};
  for (double c : cs) {
    double u = 0.0;
    ASSERT_TRUE(internal::SolveRadialCubic(c, &u)) << "c = " << c;
    const double residual = c * u * u * u + u - 1.0;
    // Each term is at most ~1 in magnitude near the root: a few ulps of rounding.
    EXPECT_LE(std::abs(residual), 8 * kEps) << "c = " << c << ", u = " << u;
    EXPECT_GT(u, 0.0);
    if (c > 0.0) {
      EXPECT_LT(u, 1.0);
    }
    if (c < 0.0) {
      EXPECT_LE(u, 1.5 + 1e-12);
    }
  }
}

TEST(RadialCubic, ContinuousAtTheSeriesBoundary) {
  // The series and the closed forms agree where they meet to rounding level.
  for (double sign : {-1.0, 1.0}) {
    double below = 0.0, above = 0.0;
    internal::SolveRadialCubic(sign * (1e-4 - 1e-15), &below);
    internal::SolveRadialCubic(sign * (1e-4 + 1e-15), &above);
    // continuity across the switch of formula: the inputs differ by 2e-15, the roots by about as much.
    EXPECT_NEAR(below, above, 1e-14) << "sign " << sign;
  }
}

TEST(RadialCubic, NoRootBeyondTheFold) {
  double u = 0.0;
  EXPECT_FALSE(internal::SolveRadialCubic(-4.0 / 27.0 - 1e-6, &u));
  EXPECT_DOUBLE_EQ(u, 1.5);
  EXPECT_FALSE(internal::SolveRadialCubic(-1.0, &u));
}

TEST(RadialCubic, AutoDiffDerivativeMatchesImplicitDerivative) {
  // du/dc = −u³ / (3 c u² + 1) by implicit differentiation of c u³ + u − 1 = 0.
  using Jet = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  for (double c : {-0.12, -2e-3, -5e-5, 0.0, 3e-5, 2e-3, 0.4}) {
    Jet cj(c, 1, 0);
    Jet u;
    internal::SolveRadialCubic(cj, &u);
    const double uv = u.value();
    const double expected = -uv * uv * uv / (3.0 * c * uv * uv + 1.0);
    // relative 1e-10: the implicit-function derivative is evaluated at a root found to ~1e-12.
    EXPECT_NEAR(u.derivatives()(0), expected, 1e-10 * std::max(1.0, std::abs(expected))) << "c = " << c;
  }
}

TEST(TsaiEquations, SensorToPixelFollows415To417) {
  // Willson's Sony XC75 + Matrox preset: N_cx = 768, N_fx = 512, d_x = 8.4 µm, d_y = 9.8 µm,
  // so d'_x = 8.4 µm · 768/512 = 12.6 µm (4-17).
  SensorConstants sensor;
  sensor.ncx = 768;
  sensor.nfx = 512;
  sensor.dx_m = 8.4e-6;
  sensor.dy_m = 9.8e-6;
  // 1e-18 m: an ulp of 12.6e-6 m is 1.7e-21; 1e-18 allows the product's rounding.
  EXPECT_NEAR(sensor.EffectiveDxM(), 12.6e-6, 1e-18);
  const double sx = 1.02, cx = 256.0, cy = 240.0;
  const Eigen::Vector2d p_d(1.26e-3, -0.98e-3);
  const Eigen::Vector2d pixel = DistortedSensorToPixel<double>(p_d, sx, cx, cy, sensor);
  EXPECT_NEAR(pixel.x(), sx * 100.0 + cx, 1e-9);  // (4-15): s_x X_d / d'_x + C_x
  EXPECT_NEAR(pixel.y(), -100.0 + cy, 1e-9);      // (4-16): Y_d / d_y + C_y
  const Eigen::Vector2d back = PixelToDistortedSensor<double>(pixel, sx, cx, cy, sensor);  // (4-22, 4-23)
  EXPECT_NEAR((back - p_d).norm(), 0.0, 1e-18);
}

TEST(TsaiEquations, PixelToSensorUsesCyFor423) {
  // The thesis prints C_x in (4-23); with C_x ≠ C_y only C_y maps the centre row to Y_d = 0.
  const SensorConstants sensor = Dragonfly2Icx424Sensor();
  const Eigen::Vector2d p_d = PixelToDistortedSensor<double>({100.0, 243.5}, 1.0, 323.5, 243.5, sensor);
  EXPECT_EQ(p_d.y(), 0.0);
}

TEST(TsaiEquations, DistortionFollows410To414) {
  const double kappa = 2000.0;
  const Eigen::Vector2d p_d(1e-3, -2e-3);
  const Eigen::Vector2d p_u = DistortedToUndistortedSensor<double>(p_d, kappa);
  const double r2 = 1e-6 + 4e-6;                          // (4-14)
  EXPECT_NEAR(p_u.x(), 1e-3 * (1 + kappa * r2), 1e-18);   // (4-10), (4-12)
  EXPECT_NEAR(p_u.y(), -2e-3 * (1 + kappa * r2), 1e-18);  // (4-11), (4-13)
}

TEST(TsaiEquations, PinholeFollows48And49) {
  const Eigen::Vector2d p_u = CameraToUndistortedSensor<double>({0.1, -0.05, 0.5}, 8e-3);
  EXPECT_DOUBLE_EQ(p_u.x(), 8e-3 * 0.1 / 0.5);
  EXPECT_DOUBLE_EQ(p_u.y(), 8e-3 * -0.05 / 0.5);
}

TEST(TsaiEquations, Equation421IsTsaisRotation) {
  // Rows 1 and 3 of (4-21) as printed: [cψcθ, sψcθ, −sθ] and
  // [sψsφ + cψsθcφ, −cψsφ + sψsθcφ, cθcφ].
  const double theta = 0.3, phi = -0.7, psi = 1.1;
  const Eigen::Matrix3d R = RotationFromTsaiAngles(theta, phi, psi);
  const double ct = std::cos(theta), st = std::sin(theta), cp = std::cos(phi), sp = std::sin(phi), cs = std::cos(psi),
               ss = std::sin(psi);
  // 1e-15: a few ulps of the unit-size products of cosines and sines.
  EXPECT_NEAR(R(0, 0), cs * ct, 1e-15);
  EXPECT_NEAR(R(0, 1), ss * ct, 1e-15);
  EXPECT_NEAR(R(0, 2), -st, 1e-15);
  EXPECT_NEAR(R(1, 0), -ss * cp + cs * st * sp, 1e-15);  // printed with a stray cφ; Tsai's term
  EXPECT_NEAR(R(1, 1), cs * cp + ss * st * sp, 1e-15);
  EXPECT_NEAR(R(1, 2), ct * sp, 1e-15);
  EXPECT_NEAR(R(2, 0), ss * sp + cs * st * cp, 1e-15);
  EXPECT_NEAR(R(2, 1), -cs * sp + ss * st * cp, 1e-15);
  EXPECT_NEAR(R(2, 2), ct * cp, 1e-15);
  EXPECT_NEAR((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
}

TEST(TsaiEquations, RpyRoundTrip) {
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d rpy(rng.Uniform(-3.0, 3.0), rng.Uniform(-1.5, 1.5), rng.Uniform(-3.0, 3.0));
    const Eigen::Matrix3d R = RotationFromRpy(rpy.x(), rpy.y(), rpy.z());
    const Eigen::Vector3d back = RpyFromRotation(R);
    // atan2/asin round trip: 1e-12 on R; the angles to 1e-9, as asin loses accuracy near pitch ±π/2 (draws up to 1.5
    // rad).
    EXPECT_NEAR((RotationFromRpy(back.x(), back.y(), back.z()) - R).norm(), 0.0, 1e-12);
    EXPECT_NEAR((back - rpy).norm(), 0.0, 1e-9);
  }
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                             Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                             Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // 1e-15: a few ulps of unit-size rotation entries.
  EXPECT_NEAR((RotationFromRpy(0.9, -0.2, 0.4) - Rz).norm(), 0.0, 1e-15);
}

TEST(TsaiCamera, DistortUndistortRoundTrip) {
  // Over the whole 648 × 488 image, for barrel and pincushion distortion up to
  // ~10 % at the corner: undistort then distort returns the pixel to 1e-9 px.
  Rng rng(11);
  for (double kappa : {-8000.0, -1000.0, 0.0, 1500.0, 12000.0}) {
    TsaiCamera camera = testing::TruthCamera();
    camera.kappa1_per_m2 = kappa;
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector2d pixel(rng.Uniform(0.0, 647.0), rng.Uniform(0.0, 487.0));
      const Eigen::Vector2d undistorted = camera.UndistortPixel(pixel);
      const auto back = camera.DistortPixel(undistorted);
      ASSERT_TRUE(back.has_value()) << "kappa " << kappa;
      // 1e-9 px: the distortion is inverted iteratively (a cubic); a few hundred ulps of ~300 px coordinates.
      EXPECT_NEAR((*back - pixel).norm(), 0.0, 1e-9) << "kappa " << kappa;
    }
  }
}

TEST(TsaiCamera, ProjectThenBackProject) {
  // The ray of a projected point passes through it, and meeting the ray with
  // the point's own plane z_w = const returns the point.
  Rng rng(3);
  TsaiCamera camera = testing::StandardView(testing::TruthCamera());
  camera.kappa1_per_m2 = 4000.0;
  int projected = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p_W(rng.Uniform(-0.1, 0.3), rng.Uniform(-0.1, 0.25), rng.Uniform(-0.05, 0.1));
    const auto pixel = camera.Project(p_W);
    if (!pixel) continue;
    ++projected;
    const Ray ray = camera.PixelRay(*pixel);
    const Eigen::Vector3d d = p_W - ray.origin_W;
    const double miss = (d - d.dot(ray.direction_W) * ray.direction_W).norm();
    EXPECT_LT(miss, 1e-12);  // metres; double rounding of a ~0.5 m chain
    EXPECT_GT(d.dot(ray.direction_W), 0.0);
    const auto hit = camera.IntersectPixelRayWithPlaneZ(*pixel, p_W.z());
    ASSERT_TRUE(hit.has_value());
    // 1e-11 m: the plane intersection divides by the ray's z component, amplifying the chain's rounding.
    EXPECT_LT((*hit - p_W).norm(), 1e-11);
  }
  EXPECT_GT(projected, 1500);
}

TEST(TsaiCamera, PointsBehindTheCameraHaveNoImage) {
  const TsaiCamera camera = testing::StandardView(testing::TruthCamera());
  const Eigen::Vector3d behind = camera.X_WC() * Eigen::Vector3d(0.0, 0.0, -0.1);
  EXPECT_FALSE(camera.Project(behind).has_value());
  const Eigen::Matrix2Xd many = camera.ProjectMany(behind);
  EXPECT_TRUE(std::isnan(many(0, 0)));
  // A ray pointing away from a plane does not meet it.
  EXPECT_FALSE(camera.IntersectPixelRayWithPlaneZ({323.5, 243.5}, 10.0).has_value());
}

TEST(TsaiCamera, PointsBeyondTheFoldHaveNoImage) {
  TsaiCamera camera = testing::TruthCamera();
  camera.kappa1_per_m2 = -20000.0;  // strong pincushion: folds at r_u² = 4/(27 · 20000)
  camera.R_CW.setIdentity();
  camera.T_CW = Eigen::Vector3d(0, 0, 0.5);
  const double ru_fold = std::sqrt(4.0 / 27.0 / 20000.0);
  const double x_fold = ru_fold / camera.f_m * 0.5;  // world x at depth 0.5 m
  EXPECT_TRUE(camera.Project({0.99 * x_fold, 0.0, 0.0}).has_value());
  EXPECT_FALSE(camera.Project({1.01 * x_fold, 0.0, 0.0}).has_value());
}

TEST(TsaiCamera, ProjectManyMatchesProject) {
  Rng rng(5);
  const TsaiCamera camera = testing::StandardView(testing::TruthCamera());
  Eigen::Matrix3Xd points(3, 100);
  for (int i = 0; i < 100; ++i) points.col(i) << rng.Uniform(0, 0.2), rng.Uniform(0, 0.15), 0.0;
  const Eigen::Matrix2Xd pixels = camera.ProjectMany(points);
  for (int i = 0; i < 100; ++i) {
    const auto one = camera.Project(points.col(i));
    ASSERT_TRUE(one.has_value());
    EXPECT_EQ(pixels.col(i), *one);
  }
}

TEST(TsaiCamera, PoseAccessorsAreInverse) {
  const TsaiCamera camera = testing::StandardView(testing::TruthCamera());
  // X_CW is (4-5)'s [R | T] and X_WC takes camera coordinates back to the world; 1e-15 m is a few ulps of
  // the 0.5 m camera distance.
  const Eigen::Vector3d p_W(0.03, -0.02, 0.01);
  EXPECT_TRUE(MaxAbsDiffWithin(camera.X_CW() * p_W, camera.WorldToCamera(p_W), 1e-15));
  EXPECT_TRUE(MaxAbsDiffWithin(camera.X_WC() * camera.WorldToCamera(p_W), p_W, 1e-15));
  // X_WC's translation is the optical centre: the origin of every ray.
  EXPECT_NEAR((camera.X_WC().translation() - camera.PixelRay({10.0, 20.0}).origin_W).norm(), 0.0, 1e-15);
  TsaiCamera copy = camera;
  copy.SetPoseInWorld(camera.X_WC());
  // 1e-15: ulps of the unit-size rotation and of the 0.5 m translation after one inversion.
  EXPECT_NEAR((copy.R_CW - camera.R_CW).norm(), 0.0, 1e-15);
  EXPECT_NEAR((copy.T_CW - camera.T_CW).norm(), 0.0, 1e-15);
}

TEST(TsaiCamera, ValidationNamesTheField) {
  TsaiCamera camera = testing::TruthCamera();
  EXPECT_NO_THROW(ValidateTsaiCamera(camera));
  camera.f_m = -1.0;
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { ValidateTsaiCamera(camera); }, "camera.f_m"));
  camera = testing::TruthCamera();
  camera.R_CW(0, 0) = 1.1;
  EXPECT_THROW(ValidateTsaiCamera(camera), InvalidArgumentError);
  camera = testing::TruthCamera();
  camera.R_CW = -Eigen::Matrix3d::Identity();  // a reflection
  EXPECT_THROW(ValidateTsaiCamera(camera), InvalidArgumentError);
  camera = testing::TruthCamera();
  camera.sensor.dy_m = 0.0;
  EXPECT_THROW(ValidateTsaiCamera(camera), InvalidArgumentError);
}

TEST(Sensor, Dragonfly2PresetMatchesSection31) {
  const SensorConstants s = Dragonfly2Icx424Sensor();
  EXPECT_EQ(s.width_px, 648);
  EXPECT_EQ(s.height_px, 488);
  EXPECT_DOUBLE_EQ(s.dx_m, 7.4e-6);
  EXPECT_DOUBLE_EQ(s.dy_m, 7.4e-6);
  EXPECT_DOUBLE_EQ(s.EffectiveDxM(), 7.4e-6);
  const TsaiCamera nominal = NominalCamera(s, kEyeInHandLensMinFocalLengthM);
  EXPECT_DOUBLE_EQ(nominal.cx_px, 323.5);
  EXPECT_DOUBLE_EQ(nominal.cy_px, 243.5);
  // 1e-9 px: a few ulps of the 473 px quotient.
  EXPECT_NEAR(nominal.FocalLengthYPx(), 3.5e-3 / 7.4e-6, 1e-9);
  EXPECT_DOUBLE_EQ(kPoseCameraLensFocalLengthM, 0.025);
  EXPECT_DOUBLE_EQ(kEyeInHandLensMaxFocalLengthM, 0.008);
}

}  // namespace
}  // namespace grasp

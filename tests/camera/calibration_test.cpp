// Coplanar Tsai calibration (§4.3.3) against synthetic ground truth: exact
// recovery without noise, recovery within the Cramér–Rao bound of the pixel
// noise, image error no larger than the truth's, and every degenerate input
// a clear error.
#include "grasp/camera/calibration.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "common/expect_error.hpp"
#include "grasp/camera/tsai_model.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "synthetic.hpp"

using grasp::testing::ThrownMessage;

namespace grasp {
namespace {

using testing::CramerRaoStddev;
using testing::DistortedSse;
using ::testing::HasSubstr;
using testing::Observe;
using testing::StandardGrid;
using testing::StandardView;
using testing::TruthCamera;
using testing::UndistortedSse;

// Rotation error as a vector (axis · angle) of R_est R_trueᵀ. [rad]
Eigen::Vector3d RotationError(const Eigen::Matrix3d& R_est, const Eigen::Matrix3d& R_true) {
  const Eigen::AngleAxisd aa(R_est * R_true.transpose());
  return aa.angle() * aa.axis();
}

TsaiCamera StartFrom(const TsaiCamera& truth, double dcx, double dcy) {
  TsaiCamera initial = NominalCamera(truth.sensor, 6e-3);  // f, pose, κ1 unused by the calibration
  initial.sx = truth.sx;
  initial.cx_px = truth.cx_px + dcx;
  initial.cy_px = truth.cy_px + dcy;
  return initial;
}

std::vector<Eigen::Vector3d> VisiblePoints(const std::vector<Correspondence>& c) {
  std::vector<Eigen::Vector3d> p;
  for (const auto& x : c) p.push_back(x.p_W);
  return p;
}

TEST(CoplanarTsai, NoiseFreeDataRecoversTheTruthInTsaiMode) {
  // With the true image centre, the radial alignment constraint (4-24) holds
  // exactly despite distortion, so steps 1–5 recover every parameter.
  const TsaiCamera truth = StandardView(TruthCamera());
  Rng rng(1);
  const auto points = Observe(truth, StandardGrid(), 0.0, &rng);
  ASSERT_GE(points.size(), 100u);
  const CalibrationResult result = CalibrateCoplanarTsai(points, StartFrom(truth, 0, 0));
  const TsaiCamera& c = result.camera;
  constexpr double kExact = 1e-8;  // relative; LM tolerances 1e-12 on a well-conditioned problem
  EXPECT_NEAR(c.f_m, truth.f_m, kExact * truth.f_m);
  EXPECT_NEAR(c.kappa1_per_m2, truth.kappa1_per_m2, kExact * 1e3 * truth.kappa1_per_m2);
  // Rotation to 1e-10 rad, reprojection to 1e-6 px and object-space error to 1e-9 m: the converged answer on exact
  // correspondences.
  EXPECT_LT(RotationError(c.R_CW, truth.R_CW).norm(), 1e-10);
  EXPECT_LT((c.T_CW - truth.T_CW).norm(), kExact * truth.T_CW.norm());
  EXPECT_LT(result.errors.distorted_px.max, 1e-6);
  EXPECT_LT(result.errors.object_space_m.max, 1e-9);
  EXPECT_EQ(result.step5.parameters, 3);
  EXPECT_EQ(result.full.parameters, 0);
  // The linear estimate (steps 1–4) already has the exact R and T_x, T_y.
  EXPECT_LT(RotationError(result.linear_estimate.R_CW, truth.R_CW).norm(), 1e-10);
  // exact correspondences: the linear solve is exact up to rounding (1e-12 m on a 0.5 m distance).
  EXPECT_NEAR(result.linear_estimate.T_CW.y(), truth.T_CW.y(), 1e-12);
}

TEST(CoplanarTsai, NoiseFreeDataRecoversTheImageCentreInFullMode) {
  const TsaiCamera truth = StandardView(TruthCamera());
  Rng rng(1);
  const auto points = Observe(truth, StandardGrid(), 0.0, &rng);
  CalibrationOptions options;
  options.full_optimisation = true;
  for (bool distorted : {false, true}) {
    options.distorted_objective = distorted;
    const CalibrationResult result = CalibrateCoplanarTsai(points, StartFrom(truth, -6.0, 5.0), options);
    const TsaiCamera& c = result.camera;
    EXPECT_EQ(result.full.parameters, 10);
    // Exact correspondences and LM tolerances of 1e-12: the relative bounds (1e-9 for f, 1e-6 for C in px and for κ1,
    // the worst conditioned) are the converged solver's accuracy with a margin.
    EXPECT_NEAR(c.cx_px, truth.cx_px, 1e-6) << "distorted objective " << distorted;
    EXPECT_NEAR(c.cy_px, truth.cy_px, 1e-6);
    EXPECT_NEAR(c.f_m, truth.f_m, 1e-9 * truth.f_m);
    EXPECT_NEAR(c.kappa1_per_m2, truth.kappa1_per_m2, 1e-6 * truth.kappa1_per_m2);
    // R, T to 1e-9 and reprojection to 1e-6 px: the converged answer on exact correspondences.
    EXPECT_LT(RotationError(c.R_CW, truth.R_CW).norm(), 1e-9);
    EXPECT_LT((c.T_CW - truth.T_CW).norm(), 1e-9);
    EXPECT_LT(result.errors.distorted_px.max, 1e-6);
  }
}

TEST(CoplanarTsai, FullModeRecoversWithinTheCramerRaoBoundOfThePixelNoise) {
  // 0.2 px Gaussian noise per coordinate; each estimate must lie within 5
  // standard deviations of the truth, the deviations from σ²(JᵀJ)⁻¹. Twenty
  // seeds × 10 parameters at 5σ: a false alarm has probability ~1e-4.
  constexpr double kNoisePx = 0.2;
  constexpr double kSigmas = 5.0;
  const TsaiCamera truth = StandardView(TruthCamera());
  CalibrationOptions options;
  options.full_optimisation = true;
  options.distorted_objective = true;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    const auto points = Observe(truth, StandardGrid(), kNoisePx, &rng);
    const auto sd = CramerRaoStddev(truth, VisiblePoints(points), kNoisePx);
    const TsaiCamera c = CalibrateCoplanarTsai(points, StartFrom(truth, 4.0, -3.0), options).camera;
    EXPECT_LT(std::abs(c.f_m - truth.f_m), kSigmas * sd(0)) << "seed " << seed << " f";
    EXPECT_LT(std::abs(c.kappa1_per_m2 - truth.kappa1_per_m2), kSigmas * sd(1)) << "seed " << seed << " kappa1";
    EXPECT_LT(std::abs(c.cx_px - truth.cx_px), kSigmas * sd(2)) << "seed " << seed << " Cx";
    EXPECT_LT(std::abs(c.cy_px - truth.cy_px), kSigmas * sd(3)) << "seed " << seed << " Cy";
    const Eigen::Vector3d dR = RotationError(c.R_CW, truth.R_CW);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(std::abs(dR(k)), kSigmas * sd(4 + k)) << "seed " << seed << " rotation " << k;
      EXPECT_LT(std::abs(c.T_CW(k) - truth.T_CW(k)), kSigmas * sd(7 + k)) << "seed " << seed << " T " << k;
    }
  }
}

TEST(CoplanarTsai, ImageErrorIsNoLargerThanTheTruthsOnTheSameData) {
  // Least squares cannot end above a feasible point: the true parameters.
  // Each objective is compared on its own error measure.
  constexpr double kNoisePx = 0.3;
  constexpr double kRounding = 1e-9;  // relative slack for the solver's last digits
  const TsaiCamera truth = StandardView(TruthCamera());
  CalibrationOptions options;
  options.full_optimisation = true;
  for (std::uint64_t seed = 100; seed < 110; ++seed) {
    Rng rng(seed);
    const auto points = Observe(truth, StandardGrid(), kNoisePx, &rng);
    options.distorted_objective = true;
    const TsaiCamera d = CalibrateCoplanarTsai(points, StartFrom(truth, 2, 2), options).camera;
    EXPECT_LE(DistortedSse(d, points), DistortedSse(truth, points) * (1 + kRounding)) << "seed " << seed;
    options.distorted_objective = false;
    const TsaiCamera u = CalibrateCoplanarTsai(points, StartFrom(truth, 2, 2), options).camera;
    EXPECT_LE(UndistortedSse(u, points), UndistortedSse(truth, points) * (1 + kRounding)) << "seed " << seed;
  }
}

TEST(CoplanarTsai, TsaiModeIsUnbiasedUnderNoise) {
  // Tsai's mode keeps R, T_x, T_y from the linear steps and C at its given
  // (here true) value: over many seeds its estimates must centre on the truth —
  // mean error within 4 standard errors of the mean, plus 0.1 % for the small
  // bias a fixed R imposes — and spread no wider than 3× the full model's
  // Cramér–Rao deviation (which also pays for the unknown C).
  constexpr double kNoisePx = 0.2;
  const TsaiCamera truth = StandardView(TruthCamera());
  Rng probe(1);
  const auto sd = CramerRaoStddev(truth, VisiblePoints(Observe(truth, StandardGrid(), 0.0, &probe)), kNoisePx);
  const double bound[2] = {3.0 * sd(0) / truth.f_m, 3.0 * sd(1) / truth.kappa1_per_m2};
  std::vector<double> f_err, k_err;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    Rng rng(seed);
    const auto points = Observe(truth, StandardGrid(), kNoisePx, &rng);
    const CalibrationResult r = CalibrateCoplanarTsai(points, StartFrom(truth, 0, 0));
    f_err.push_back(r.camera.f_m / truth.f_m - 1.0);
    k_err.push_back(r.camera.kappa1_per_m2 / truth.kappa1_per_m2 - 1.0);
    // The image error stays at the noise level: a 2-D Gaussian of σ per axis
    // has mean magnitude σ√(π/2) = 1.25σ; allow twice that for the fixed R.
    EXPECT_LT(r.errors.distorted_px.mean, 2.0 * 1.2533 * kNoisePx) << "seed " << seed;
  }
  for (int k = 0; k < 2; ++k) {
    const std::vector<double>& errs = k == 0 ? f_err : k_err;
    double mean = 0.0, var = 0.0;
    for (double e : errs) mean += e / errs.size();
    for (double e : errs) var += (e - mean) * (e - mean) / (errs.size() - 1);
    EXPECT_LT(std::abs(mean), 4.0 * std::sqrt(var / errs.size()) + 1e-3) << (k == 0 ? "f" : "kappa1");
    EXPECT_LT(std::sqrt(var), bound[k]) << (k == 0 ? "f" : "kappa1");
  }
}

TEST(CoplanarTsai, TySquaredFollows425To428) {
  // C = [r1 r2; r4 r5] / T_y of a rotation: (4-26) returns T_y² in general,
  // (4-28) when a row or column of C vanishes.
  Rng rng(31);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(Eigen::Vector4d(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal()).normalized())
            .toRotationMatrix();
    const double ty = rng.Uniform(0.05, 2.0) * (i % 2 ? 1.0 : -1.0);
    const double ty2 = internal::TySquaredFromC(R(0, 0) / ty, R(0, 1) / ty, R(1, 0) / ty, R(1, 1) / ty);
    // relative 1e-9: (4-32) subtracts nearly equal products when |ty| is large; rounding loses ~1e-12.
    EXPECT_NEAR(ty2, ty * ty, 1e-9 * ty * ty);
  }
  // First row of R = (0, 0, 1): r1 = r2 = 0, so (4-28) with r4, r5.
  Eigen::Matrix3d R;
  R << 0, 0, 1, std::cos(0.3), std::sin(0.3), 0, -std::sin(0.3), std::cos(0.3), 0;
  const double ty = 0.4;
  // 1e-15: a few ulps of ty² = 0.16.
  EXPECT_NEAR(internal::TySquaredFromC(0.0, 0.0, R(1, 0) / ty, R(1, 1) / ty), ty * ty, 1e-15);
  // The thesis's printed (4-28), r4'² + r5'², is 1/T_y² instead.
  EXPECT_NEAR((R(1, 0) * R(1, 0) + R(1, 1) * R(1, 1)) / (ty * ty), 1.0 / (ty * ty), 1e-12);
  // First column of R = (0, 0, 1)ᵀ: r1 = r4 = 0.
  EXPECT_NEAR(internal::TySquaredFromC(0.0, R(1, 0) / ty, 0.0, R(1, 1) / ty), ty * ty, 1e-15);
}

TEST(CoplanarTsai, BothSignsOfTyAndBothRotationSolutions) {
  // Step 2 (4-29 … 4-35) must find T_y < 0 as well as T_y > 0, and step 3
  // must take (4-36) or (4-37) as the tilt direction demands: over views all
  // round the target both occur, and every one is recovered exactly.
  const TsaiCamera camera = TruthCamera();
  int negative_ty = 0, positive_ty = 0, used_437 = 0, used_436 = 0;
  for (int k = 0; k < 16; ++k) {
    // Eight azimuths, each with the camera rolled by 0.2 rad and by 0.2 + π.
    const TsaiCamera truth = testing::LookAtTarget(camera, Eigen::Vector3d(0.0875, 0.0625, 0.0), 0.4, 0.5,
                                                   (k / 2) * M_PI / 4, 0.2 + (k % 2) * M_PI);
    Rng rng(1);
    const auto points = Observe(truth, StandardGrid(), 0.0, &rng);
    const CalibrationResult r = CalibrateCoplanarTsai(points, StartFrom(truth, 0, 0));
    (truth.T_CW.y() < 0 ? negative_ty : positive_ty) += 1;
    (r.used_4_37 ? used_437 : used_436) += 1;
    // exact correspondences: the linear steps are exact up to rounding amplified by the view's conditioning.
    EXPECT_NEAR(r.camera.T_CW.y(), truth.T_CW.y(), 1e-10) << "azimuth " << k;
    EXPECT_LT(RotationError(r.camera.R_CW, truth.R_CW).norm(), 1e-9) << "azimuth " << k;
  }
  EXPECT_GT(negative_ty, 0);
  EXPECT_GT(positive_ty, 0);
  EXPECT_GT(used_437, 0);
  EXPECT_GT(used_436, 0);
}

TEST(CoplanarTsai, YEquationOnlyRecoversNoiseFreeData) {
  const TsaiCamera truth = StandardView(TruthCamera());
  Rng rng(1);
  const auto points = Observe(truth, StandardGrid(), 0.0, &rng);
  CalibrationOptions options;
  options.y_equation_only = true;
  const CalibrationResult r = CalibrateCoplanarTsai(points, StartFrom(truth, 0, 0), options);
  // Exact correspondences: the converged LM answer; κ1 is the worst conditioned parameter (1e-5 relative).
  EXPECT_NEAR(r.camera.f_m, truth.f_m, 1e-8 * truth.f_m);
  EXPECT_NEAR(r.camera.kappa1_per_m2, truth.kappa1_per_m2, 1e-5 * truth.kappa1_per_m2);
}

TEST(CoplanarTsai, WorksForTheEyeInHandLensRange) {
  // 3.5 mm and 8 mm eye-in-hand lenses (§3.1) with their stronger barrel
  // distortion, and the 25 mm pose camera further away.
  struct Case {
    double f_m, kappa, distance;
  };
  for (const Case& k : {Case{3.5e-3, 8000.0, 0.2}, Case{8e-3, 1500.0, 0.4}, Case{25e-3, 200.0, 1.2}}) {
    TsaiCamera cam = TruthCamera();
    cam.f_m = k.f_m;
    cam.kappa1_per_m2 = k.kappa;
    const double spacing = 0.016 * k.distance / 0.4 * 8e-3 / k.f_m;  // keep the grid filling the image
    const TsaiCamera truth =
        testing::LookAtTarget(cam, Eigen::Vector3d(5.5 * spacing, 4.5 * spacing, 0.0), k.distance, 0.6, 3.5, 0.2);
    Rng rng(9);
    const auto points = Observe(truth, testing::GridPoints(12, 10, spacing, {0, 0}), 0.0, &rng);
    ASSERT_GE(points.size(), 60u) << "f " << k.f_m;
    CalibrationOptions options;
    options.full_optimisation = true;
    const TsaiCamera c = CalibrateCoplanarTsai(points, StartFrom(truth, 3, -3), options).camera;
    // Exact correspondences: the converged LM answer; κ1 is the worst conditioned parameter (1e-5 relative).
    EXPECT_NEAR(c.f_m, truth.f_m, 1e-8 * truth.f_m) << "f " << k.f_m;
    EXPECT_NEAR(c.kappa1_per_m2, truth.kappa1_per_m2, 1e-5 * truth.kappa1_per_m2) << "f " << k.f_m;
  }
}

// ---- degenerate input: a clear error, never a wrong answer ----

std::string ErrorOf(const std::vector<Correspondence>& points, const TsaiCamera& initial,
                    const CalibrationOptions& options = {}) {
  return ThrownMessage<DegenerateInputError>([&] { CalibrateCoplanarTsai(points, initial, options); });
}

TEST(CoplanarTsaiDegenerate, FewerThanSixPoints) {
  const TsaiCamera truth = StandardView(TruthCamera());
  Rng rng(1);
  auto points = Observe(truth, StandardGrid(), 0.0, &rng);
  points.resize(5);
  EXPECT_THAT(ErrorOf(points, StartFrom(truth, 0, 0)), HasSubstr("at least 6 points"));
  points.resize(0);
  EXPECT_THAT(ErrorOf(points, StartFrom(truth, 0, 0)), HasSubstr("got 0"));
}

TEST(CoplanarTsaiDegenerate, CollinearPoints) {
  const TsaiCamera truth = StandardView(TruthCamera());
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 12; ++i) line.emplace_back(0.01 * i, 0.005 * i + 0.02, 0.0);
  Rng rng(1);
  const auto points = Observe(truth, line, 0.0, &rng);
  ASSERT_GE(points.size(), 6u);
  EXPECT_THAT(ErrorOf(points, StartFrom(truth, 0, 0)), HasSubstr("collinear"));
}

TEST(CoplanarTsaiDegenerate, ImagePointsOnALineMakeTheLinearSystemRankDeficient) {
  // A target seen edge-on: the world points span the plane but their images
  // lie on one line (here the row through C_y), so (4-24) loses rank.
  const TsaiCamera truth = StandardView(TruthCamera());
  Rng rng(1);
  auto points = Observe(truth, StandardGrid(), 0.0, &rng);
  for (auto& p : points) p.pixel.y() = truth.cy_px;
  EXPECT_THAT(ErrorOf(points, StartFrom(truth, 0, 0)), HasSubstr("(4-24) is rank-deficient"));
}

TEST(CoplanarTsaiDegenerate, PointsOffThePlane) {
  const TsaiCamera truth = StandardView(TruthCamera());
  Rng rng(1);
  auto points = Observe(truth, StandardGrid(), 0.0, &rng);
  points[3].p_W.z() = 0.004;
  EXPECT_THAT(ErrorOf(points, StartFrom(truth, 0, 0)), HasSubstr("point 3: z_w = 0.004"));
}

TEST(CoplanarTsaiDegenerate, NonFiniteValues) {
  const TsaiCamera truth = StandardView(TruthCamera());
  Rng rng(1);
  auto points = Observe(truth, StandardGrid(), 0.0, &rng);
  points[7].pixel.x() = std::nan("");
  EXPECT_THAT(ErrorOf(points, StartFrom(truth, 0, 0)), HasSubstr("point 7: coordinates are not finite"));
}

TEST(CoplanarTsaiDegenerate, TargetParallelToTheImagePlane) {
  // The thesis's note under (4-38): f and T_z cannot be separated. Exactly
  // parallel without noise, and parallel with 0.1 px noise.
  TsaiCamera cam = TruthCamera();
  const TsaiCamera truth = testing::LookAtTarget(cam, Eigen::Vector3d(0.09, 0.07, 0), 0.4, 0.0, 0.0, 0.4);
  for (double noise : {0.0, 0.1}) {
    Rng rng(2);
    const auto points = Observe(truth, StandardGrid(), noise, &rng);
    EXPECT_THAT(ErrorOf(points, StartFrom(truth, 0, 0)), HasSubstr("parallel to the image plane")) << "noise " << noise;
  }
}

TEST(CoplanarTsaiDegenerate, AKnownFocalLengthCalibratesAParallelView) {
  // The way out (§4.4's overhead views): with f known, (4-38) gives T_z alone.
  const TsaiCamera truth = testing::LookAtTarget(TruthCamera(), Eigen::Vector3d(0.09, 0.07, 0), 0.4, 0.0, 0.0, 0.4);
  Rng rng(2);
  const auto points = Observe(truth, StandardGrid(), 0.0, &rng);
  CalibrationOptions options;
  options.known_f_m = truth.f_m;
  const CalibrationResult r = CalibrateCoplanarTsai(points, StartFrom(truth, 0, 0), options);
  EXPECT_EQ(r.camera.f_m, truth.f_m);
  // Exact correspondences with f known: T_z and κ1 come from the converged LM (κ1 the worst conditioned, 1e-5
  // relative).
  EXPECT_NEAR(r.camera.T_CW.z(), truth.T_CW.z(), 1e-9);
  EXPECT_NEAR(r.camera.kappa1_per_m2, truth.kappa1_per_m2, 1e-5 * truth.kappa1_per_m2);
  EXPECT_EQ(r.step5.parameters, 2);
  options.full_optimisation = true;
  const CalibrationResult full = CalibrateCoplanarTsai(points, StartFrom(truth, 2, 2), options);
  EXPECT_EQ(full.full.parameters, 9);
  // exact correspondences: the converged full optimisation, C the least well pinned of its parameters.
  EXPECT_NEAR(full.camera.cx_px, truth.cx_px, 1e-5);
}

TEST(CoplanarTsaiDegenerate, MirroredWorldIsAHandednessProblem) {
  // x_w → −x_w: a planar target in a mirror is the same target seen from
  // behind, so the data still fits a camera — below the table. With the world
  // z up towards the camera (camera_side = +1, the default) that is an error;
  // with camera_side = 0 the mirrored calibration is accepted and reprojects.
  const TsaiCamera truth = StandardView(TruthCamera());
  Rng rng(1);
  auto points = Observe(truth, StandardGrid(), 0.0, &rng);
  for (auto& p : points) p.p_W.x() = -p.p_W.x();
  EXPECT_THAT(ErrorOf(points, StartFrom(truth, 0, 0)), HasSubstr("handedness problem"));
  CalibrationOptions either;
  either.camera_side = 0;
  const CalibrationResult r = CalibrateCoplanarTsai(points, StartFrom(truth, 0, 0), either);
  EXPECT_LT(-(r.camera.R_CW.transpose() * r.camera.T_CW).z(), 0.0);
  // 1e-6 px: exact correspondences, the converged answer.
  EXPECT_LT(r.errors.distorted_px.max, 1e-6);
  CalibrationOptions below;
  below.camera_side = -1;
  EXPECT_NO_THROW(CalibrateCoplanarTsai(points, StartFrom(truth, 0, 0), below));
  EXPECT_THAT(ErrorOf(Observe(truth, StandardGrid(), 0.0, &rng), StartFrom(truth, 0, 0), below),
              HasSubstr("handedness problem"));
}

TEST(CoplanarTsaiDegenerate, NearlyParallelWithNoiseLeavesFUndetermined) {
  // 0.5° of tilt and 0.1 px of noise: (4-38) still solves, but the refined f
  // has a large standard deviation — an error, not a wrong f.
  const TsaiCamera truth =
      testing::LookAtTarget(TruthCamera(), Eigen::Vector3d(0.09, 0.07, 0), 0.4, 0.5 * M_PI / 180.0, 0.0, 0.4);
  Rng rng(2);
  const auto points = Observe(truth, StandardGrid(), 0.1, &rng);
  EXPECT_THAT(ErrorOf(points, StartFrom(truth, 0, 0)), HasSubstr("parallel to the image plane"));
}

TEST(CoplanarTsaiDegenerate, BadInitialValuesAreInvalidArguments) {
  const TsaiCamera truth = StandardView(TruthCamera());
  Rng rng(1);
  const auto points = Observe(truth, StandardGrid(), 0.0, &rng);
  TsaiCamera initial = StartFrom(truth, 0, 0);
  initial.sx = 0.0;
  EXPECT_THROW(CalibrateCoplanarTsai(points, initial), InvalidArgumentError);
  initial = StartFrom(truth, 0, 0);
  initial.sensor.dx_m = -1.0;
  EXPECT_THROW(CalibrateCoplanarTsai(points, initial), InvalidArgumentError);
}

// ---- Willson's error measures ----

TEST(CalibrationErrors, FollowWillsonsDefinitions) {
  TsaiCamera camera = TruthCamera();
  camera.kappa1_per_m2 = 0.0;  // distorted = undistorted image plane
  camera.R_CW.setIdentity();
  camera.T_CW = Eigen::Vector3d(0.0, 0.0, 0.5);
  std::vector<Correspondence> points;
  for (const auto& p :
       {Eigen::Vector3d(0.01, 0.02, 0.0), Eigen::Vector3d(-0.03, 0.01, 0.0), Eigen::Vector3d(0.02, -0.02, 0.0)}) {
    points.push_back({p, *camera.Project(p)});
  }
  points[1].pixel += Eigen::Vector2d(3.0, 4.0);  // a 5 px error on one point
  const CalibrationErrors e = ComputeCalibrationErrors(camera, points);
  // 1e-9 px: the error statistics of exact projections plus a (3, 4) px offset; projection round-off only.
  EXPECT_NEAR(e.distorted_px.max, 5.0, 1e-9);
  EXPECT_NEAR(e.distorted_px.mean, 5.0 / 3.0, 1e-9);
  EXPECT_NEAR(e.distorted_px.stddev, std::sqrt((25.0 - 25.0 / 3.0) / 2.0), 1e-9);  // N − 1
  EXPECT_NEAR(e.undistorted_px.max, 5.0, 1e-9);
  // Object space: 5 px at 0.5 m with f/d = 8 mm / 7.4 µm is 5 · 0.5 · 7.4e-6 / 8e-3 m
  // in the image-parallel plane; the closest approach is that times cos of the
  // ray's small angle — within 0.5 %.
  EXPECT_NEAR(e.object_space_m.max, 5.0 * 0.5 * 7.4e-6 / 8e-3, 0.005 * 5.0 * 0.5 * 7.4e-6 / 8e-3);
  EXPECT_EQ(e.points, 3);
}

TEST(CalibrationErrors, DistortionSeparatesTheTwoImagePlaneMeasures) {
  // With κ1 ≠ 0 a pixel error far off-axis is larger in the undistorted plane
  // for barrel distortion (the undistorted plane is stretched outwards).
  TsaiCamera camera = TruthCamera();
  camera.kappa1_per_m2 = 6000.0;
  camera.R_CW.setIdentity();
  camera.T_CW = Eigen::Vector3d(0.0, 0.0, 0.5);
  const Eigen::Vector3d p(0.1, 0.06, 0.0);
  Correspondence c{p, *camera.Project(p) + Eigen::Vector2d(1.0, 0.0)};
  const CalibrationErrors e = ComputeCalibrationErrors(camera, std::vector<Correspondence>{c});
  // 1e-9 px: projection round-off only.
  EXPECT_NEAR(e.distorted_px.mean, 1.0, 1e-9);
  EXPECT_GT(e.undistorted_px.mean, 1.02);
  EXPECT_EQ(e.distorted_px.stddev, 0.0);  // one point: Willson's convention
}

TEST(CalibrationOptionsYaml, RoundTripsAndRejectsUnknownKeys) {
  CalibrationOptions o;
  o.full_optimisation = true;
  o.known_f_m = 0.0123;
  auto groups = std::vector<OptionGroup>{DescribeCalibrationOptions(o)};
  const std::string text = SaveOptionsYamlString(groups);
  CalibrationOptions back;
  auto back_groups = std::vector<OptionGroup>{DescribeCalibrationOptions(back)};
  LoadOptionsYamlString(text, "cal.yaml", back_groups);
  EXPECT_TRUE(back.full_optimisation);
  EXPECT_EQ(back.known_f_m, 0.0123);
  EXPECT_THROW(LoadOptionsYamlString("calibration:\n  ful_optimisation: true\n", "c", back_groups),
               InvalidArgumentError);
}

}  // namespace
}  // namespace grasp

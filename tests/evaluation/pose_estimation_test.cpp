// POSIT and solvePnP on synthetic projections of the block's targets through a Tsai camera like the sim pose
// camera (tests/evaluation/pose_synthetic.hpp), no simulator. docs/evaluation-pose.md derives the noise bounds.
#include "grasp/evaluation/pose_estimation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include <Eigen/SVD>

#include "common/expect_error.hpp"
#include "evaluation/pose_synthetic.hpp"
#include "grasp/core/error.hpp"

namespace grasp {
namespace {

using testing::PoseTestCamera;
using testing::ProjectTargets;
using testing::RandomTwoFacePose;
using testing::ThrowsWithMessage;

constexpr const std::array<PoseMethod, 4>& kMethods = kAllPoseMethods;

std::vector<PointMatch> Exact(const TsaiCamera& camera, const Eigen::Isometry3d& X_CO, const std::vector<int>& ids) {
  const auto matches = ProjectTargets(camera, X_CO, ids);
  GRASP_CHECK(matches.has_value(), "the test pose must show its targets");
  return *matches;
}

/// POSIT run to its numerical limit, for exact data.
PoseOptions Tight() {
  PoseOptions o;
  o.posit_tolerance = 1e-15;
  o.posit_max_iterations = 1000;
  return o;
}

TEST(PoseEstimation, ExactProjectionsGiveThePoseForEveryMethod) {
  const TsaiCamera camera = PoseTestCamera();
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d X_CO = RandomTwoFacePose(camera, rng);
    const std::vector<PointMatch> matches = Exact(camera, X_CO, testing::TwoFaceIds());
    ASSERT_EQ(matches.size(), 7U);
    for (const PoseMethod method : kMethods) {
      SCOPED_TRACE(PoseMethodName(method));
      const PoseEstimate e = EstimatePose(matches, camera, method, Tight());
      ASSERT_TRUE(e.ok()) << e.reason;
      EXPECT_EQ(e.method, method);
      EXPECT_EQ(e.points, 7);
      EXPECT_LT(testing::CentreErrorM(e.X_CO, X_CO), 1e-9);
      EXPECT_LT((e.X_CO.translation() - X_CO.translation()).norm(), 1e-9);
      EXPECT_LT(testing::RotationErrorRad(e.X_CO, X_CO), 1e-9);
      EXPECT_LT(e.reprojection_rms_px, 1e-5);
      EXPECT_LE(e.reprojection_rms_px, e.reprojection_max_px + 1e-15);
      if (method == PoseMethod::kPosit || method == PoseMethod::kPositRefined) {
        EXPECT_GT(e.iterations, 1);
      } else {
        EXPECT_EQ(e.iterations, 0);
      }
    }
  }
}

TEST(PoseEstimation, DefaultPositToleranceIsWithinAMicrometre) {
  // posit_tolerance = 1e-7 (≈ 3e-4 px at f_px = 3378): 1 µm and a few µrad, far under the noise of any real image.
  const TsaiCamera camera = PoseTestCamera();
  Rng rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d X_CO = RandomTwoFacePose(camera, rng);
    const PoseEstimate e = EstimatePose(Exact(camera, X_CO, testing::TwoFaceIds()), camera, PoseMethod::kPosit);
    ASSERT_TRUE(e.ok()) << e.reason;
    EXPECT_LT(testing::CentreErrorM(e.X_CO, X_CO), 1e-6);
    EXPECT_LT(testing::RotationErrorRad(e.X_CO, X_CO), 5e-6);
    EXPECT_LT(e.iterations, 20);
  }
}

struct ErrorStats {
  double mean = 0.0;
  double p95 = 0.0;
};

ErrorStats Stats(std::vector<double> v) {
  ErrorStats s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  std::sort(v.begin(), v.end());
  s.p95 = v[static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size()))) - 1];
  return s;
}

/// The first-order standard deviations of docs/evaluation-pose.md for the matches' geometry at X_CO: lateral
/// σ Z / (f_px √N), depth σ Z² / (f_px d √N) and rotation σ Z / (f_px d √N), d the RMS spread of the points across
/// the line of sight.
struct Predicted {
  double translation_m = 0.0;
  double rotation_rad = 0.0;
};

Predicted Predict(const TsaiCamera& camera, const Eigen::Isometry3d& X_CO, const std::vector<PointMatch>& matches,
                  double sigma_px) {
  const double n = static_cast<double>(matches.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const PointMatch& m : matches) mean += X_CO * m.p_O;
  mean /= n;
  double spread2 = 0.0;
  for (const PointMatch& m : matches) spread2 += (X_CO * m.p_O - mean).head<2>().squaredNorm();
  const double d = std::sqrt(spread2 / n);
  // The thinnest RMS spread of the points (their smallest principal axis): the shortest lever arm of a rotation.
  Eigen::Matrix3Xd centred(3, matches.size());
  for (std::size_t i = 0; i < matches.size(); ++i) centred.col(static_cast<Eigen::Index>(i)) = X_CO * matches[i].p_O - mean;
  const double d_min = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues()(2) / std::sqrt(n);
  const double Z = mean.z();
  const double f_px = camera.FocalLengthYPx();
  const double lateral = sigma_px * Z / (f_px * std::sqrt(n));
  const double depth = sigma_px * Z * Z / (f_px * d * std::sqrt(n));
  return {std::sqrt(2.0 * lateral * lateral + depth * depth), sigma_px * Z / (f_px * d_min * std::sqrt(n))};
}

TEST(PoseEstimation, PixelNoiseGivesErrorsWithinTheDerivedBound) {
  const TsaiCamera camera = PoseTestCamera();
  constexpr int kPoses = 300;
  for (const double sigma : {0.1, 0.3}) {
    Rng rng(sigma == 0.1 ? 21 : 22);
    std::array<std::vector<double>, 4> t_err, r_err, t_ratio, r_ratio;
    double refined_vs_pnp_m = 0.0;
    double refined_vs_pnp_rad = 0.0;
    double predicted_t = 0.0;
    double predicted_r = 0.0;
    for (int trial = 0; trial < kPoses; ++trial) {
      const Eigen::Isometry3d X_CO = RandomTwoFacePose(camera, rng);
      const auto matches = ProjectTargets(camera, X_CO, testing::TwoFaceIds(), sigma, &rng);
      ASSERT_TRUE(matches.has_value());
      const Predicted p = Predict(camera, X_CO, *matches, sigma);
      predicted_t += p.translation_m / kPoses;
      predicted_r += p.rotation_rad / kPoses;
      std::array<PoseEstimate, 4> e;
      for (std::size_t k = 0; k < kMethods.size(); ++k) {
        e[k] = EstimatePose(*matches, camera, kMethods[k]);
        ASSERT_TRUE(e[k].ok()) << PoseMethodName(kMethods[k]) << ": " << e[k].reason;
        t_err[k].push_back(testing::CentreErrorM(e[k].X_CO, X_CO));
        r_err[k].push_back(testing::RotationErrorRad(e[k].X_CO, X_CO));
        t_ratio[k].push_back(t_err[k].back() / p.translation_m);
        r_ratio[k].push_back(r_err[k].back() / p.rotation_rad);
        // Least squares leaves 14 − 6 degrees of freedom: rms ≈ σ √(2 · 8/7) ≈ 1.07 σ. POSIT is not least squares
        // (its reference point keeps its ray exactly): up to about 4 σ here.
        const double limit = kMethods[k] == PoseMethod::kPosit ? 6.0 : 2.5;
        EXPECT_LT(e[k].reprojection_rms_px, limit * sigma) << PoseMethodName(kMethods[k]);
      }
      // POSIT + LM and SOLVEPNP_ITERATIVE minimise the same reprojection error: the same minimum.
      refined_vs_pnp_m = std::max(refined_vs_pnp_m, testing::CentreErrorM(e[1].X_CO, e[2].X_CO));
      refined_vs_pnp_rad = std::max(refined_vs_pnp_rad, testing::RotationErrorRad(e[1].X_CO, e[2].X_CO));
    }
    EXPECT_LT(refined_vs_pnp_m, 1e-8) << "sigma " << sigma;
    EXPECT_LT(refined_vs_pnp_rad, 1e-8) << "sigma " << sigma;
    std::printf("sigma %.1f px: predicted translation %.4f mm, rotation %.4f deg\n", sigma, 1e3 * predicted_t,
                predicted_r * 180.0 / std::numbers::pi);
    for (std::size_t k = 0; k < kMethods.size(); ++k) {
      const ErrorStats t = Stats(t_err[k]);
      const ErrorStats r = Stats(r_err[k]);
      const ErrorStats tr = Stats(t_ratio[k]);
      const ErrorStats rr = Stats(r_ratio[k]);
      std::printf("  %-14s translation mean %.4f p95 %.4f mm (ratio %.2f, %.2f)  rotation mean %.4f p95 %.4f deg "
                  "(ratio %.2f, %.2f)\n",
                  PoseMethodName(kMethods[k]), 1e3 * t.mean, 1e3 * t.p95, tr.mean, tr.p95,
                  r.mean * 180.0 / std::numbers::pi, r.p95 * 180.0 / std::numbers::pi, rr.mean, rr.p95);
      // The prediction is a per-axis standard deviation: the norm of such a 3-D error has a mean of about 1.1–1.6
      // and a 95th percentile of about 2.8 of it. POSIT, not a least-squares estimate, is allowed a wider tail.
      const double p95_limit = kMethods[k] == PoseMethod::kPosit ? 5.0 : 4.0;
      EXPECT_LT(tr.mean, 2.0) << PoseMethodName(kMethods[k]) << " sigma " << sigma;
      EXPECT_LT(tr.p95, p95_limit) << PoseMethodName(kMethods[k]) << " sigma " << sigma;
      EXPECT_LT(rr.mean, 2.0) << PoseMethodName(kMethods[k]) << " sigma " << sigma;
      EXPECT_LT(rr.p95, p95_limit) << PoseMethodName(kMethods[k]) << " sigma " << sigma;
      EXPECT_GT(tr.mean, 0.3) << "the prediction should not be loose either";
    }
    // Refining POSIT does better than POSIT alone, as much as the PnP methods do.
    EXPECT_LT(Stats(r_err[1]).mean, 0.9 * Stats(r_err[0]).mean);
    EXPECT_LT(Stats(t_err[1]).mean, Stats(t_err[0]).mean);
    EXPECT_NEAR(Stats(r_err[3]).mean, Stats(r_err[2]).mean, 0.05 * Stats(r_err[2]).mean);
  }
}

TEST(PoseEstimation, CoplanarPointsAreDegenerateForPositButPnpSolvesThem) {
  const TsaiCamera camera = PoseTestCamera();
  Rng rng(31);
  const Eigen::Isometry3d X_CO = RandomTwoFacePose(camera, rng);
  const std::vector<PointMatch> face = Exact(camera, X_CO, testing::TopFaceIds());
  for (const PoseMethod method : {PoseMethod::kPosit, PoseMethod::kPositRefined}) {
    const PoseEstimate e = EstimatePose(face, camera, method);
    EXPECT_EQ(e.status, PoseStatus::kDegenerate) << PoseMethodName(method);
    EXPECT_THAT(e.reason, ::testing::HasSubstr("coplanar"));
  }
  for (const PoseMethod method : {PoseMethod::kPnpIterative, PoseMethod::kPnpSqpnp}) {
    const PoseEstimate e = EstimatePose(face, camera, method);
    ASSERT_TRUE(e.ok()) << PoseMethodName(method) << ": " << e.reason;
    // SOLVEPNP_ITERATIVE stops its LM at a step of FLT_EPSILON: 1e-8 rad here, not 1e-12.
    EXPECT_LT(testing::CentreErrorM(e.X_CO, X_CO), 1e-7) << PoseMethodName(method);
    EXPECT_LT(testing::RotationErrorRad(e.X_CO, X_CO), 1e-7) << PoseMethodName(method);
  }
  // Lifting one point off the face by more than the ratio allows makes the set usable for POSIT.
  std::vector<PointMatch> lifted = Exact(camera, X_CO, {16, 17, 18, 19, 26});
  EXPECT_TRUE(EstimatePose(lifted, camera, PoseMethod::kPosit).ok());
  PoseOptions strict;
  strict.coplanar_ratio = 0.5;
  EXPECT_EQ(EstimatePose(lifted, camera, PoseMethod::kPosit, strict).status, PoseStatus::kDegenerate);
}

TEST(PoseEstimation, ThreePointsAreTooFewForEveryMethod) {
  const TsaiCamera camera = PoseTestCamera();
  Rng rng(32);
  const Eigen::Isometry3d X_CO = RandomTwoFacePose(camera, rng);
  const std::vector<PointMatch> three = Exact(camera, X_CO, {16, 17, 26});
  for (const PoseMethod method : kMethods) {
    const PoseEstimate e = EstimatePose(three, camera, method);
    EXPECT_EQ(e.status, PoseStatus::kTooFewPoints) << PoseMethodName(method);
    EXPECT_EQ(e.points, 3);
    EXPECT_FALSE(e.reason.empty());
  }
  EXPECT_EQ(EstimatePose({}, camera, PoseMethod::kPnpSqpnp).status, PoseStatus::kTooFewPoints);
}

TEST(PoseEstimation, FourAndFivePointsOffOnePlaneWorkForEveryMethod) {
  // SOLVEPNP_ITERATIVE's DLT start needs 6 points off one plane: with 4 or 5 it is started from POSIT.
  const TsaiCamera camera = PoseTestCamera();
  Rng rng(33);
  for (const std::vector<int>& ids : {std::vector<int>{16, 17, 26, 27}, std::vector<int>{16, 18, 19, 26, 27}}) {
    const Eigen::Isometry3d X_CO = RandomTwoFacePose(camera, rng);
    const std::vector<PointMatch> matches = Exact(camera, X_CO, ids);
    for (const PoseMethod method : kMethods) {
      const PoseEstimate e = EstimatePose(matches, camera, method, Tight());
      ASSERT_TRUE(e.ok()) << PoseMethodName(method) << " with " << ids.size() << ": " << e.reason;
      EXPECT_LT(testing::CentreErrorM(e.X_CO, X_CO), 1e-8) << PoseMethodName(method) << " with " << ids.size();
      EXPECT_LT(testing::RotationErrorRad(e.X_CO, X_CO), 1e-8) << PoseMethodName(method) << " with " << ids.size();
    }
  }
}

TEST(PoseEstimation, TheCamerasDistortionIsUndone) {
  // The same pixels read by a camera that ignores κ1: every method then gets a worse pose.
  const TsaiCamera camera = PoseTestCamera();
  TsaiCamera no_kappa = camera;
  no_kappa.kappa1_per_m2 = 0.0;
  Rng rng(34);
  Eigen::Isometry3d X_CO = RandomTwoFacePose(camera, rng);
  // Moved off the axis, where κ1 moves the image most, as far as the image allows.
  for (double shift = 0.04; shift > 0.0; shift -= 0.005) {
    Eigen::Isometry3d moved = X_CO;
    moved.translation() += Eigen::Vector3d(shift, -0.6 * shift, 0.0);
    if (ProjectTargets(camera, moved, testing::TwoFaceIds())) {
      X_CO = moved;
      break;
    }
  }
  const std::vector<PointMatch> matches = Exact(camera, X_CO, testing::TwoFaceIds());
  for (const PoseMethod method : kMethods) {
    const PoseEstimate right = EstimatePose(matches, camera, method, Tight());
    const PoseEstimate wrong = EstimatePose(matches, no_kappa, method, Tight());
    ASSERT_TRUE(right.ok() && wrong.ok()) << PoseMethodName(method);
    EXPECT_LT(testing::CentreErrorM(right.X_CO, X_CO), 1e-9) << PoseMethodName(method);
    EXPECT_GT(testing::CentreErrorM(wrong.X_CO, X_CO), 1e-4) << PoseMethodName(method);  // 0.45 mm on average
    EXPECT_GT(wrong.reprojection_max_px, 1e-2) << PoseMethodName(method);
  }
}

TEST(PoseEstimation, PositStopsAtItsIterationLimit) {
  const TsaiCamera camera = PoseTestCamera();
  Rng rng(35);
  const std::vector<PointMatch> matches = Exact(camera, RandomTwoFacePose(camera, rng), testing::TwoFaceIds());
  PoseOptions options;
  options.posit_max_iterations = 1;
  options.posit_tolerance = 1e-15;
  for (const PoseMethod method : {PoseMethod::kPosit, PoseMethod::kPositRefined}) {
    const PoseEstimate e = EstimatePose(matches, camera, method, options);
    EXPECT_EQ(e.status, PoseStatus::kNotConverged) << PoseMethodName(method);
    EXPECT_EQ(e.iterations, 1);
    EXPECT_THAT(e.reason, ::testing::HasSubstr("posit_max_iterations"));
  }
}

TEST(PoseEstimation, APoseWithATargetBehindTheCameraIsNeverOk) {
  // Inconsistent data (random model points in a 10 cm cube, random pixels): some fits put a point behind the
  // camera. Those are behind_camera, naming the target; every ok pose has all targets in front.
  const TsaiCamera camera = PoseTestCamera();
  Rng rng(5);
  for (const PoseMethod method : {PoseMethod::kPosit, PoseMethod::kPnpIterative, PoseMethod::kPnpSqpnp}) {
    int behind = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      std::vector<PointMatch> m;
      for (int i = 0; i < 5; ++i) {
        m.push_back({16 + i,
                     Eigen::Vector3d(rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05), rng.Uniform(-0.05, 0.05)),
                     Eigen::Vector2d(rng.Uniform(50, 600), rng.Uniform(50, 440))});
      }
      const PoseEstimate e = EstimatePose(m, camera, method);
      if (e.status == PoseStatus::kBehindCamera) {
        ++behind;
        EXPECT_THAT(e.reason, ::testing::HasSubstr("behind the camera"));
      }
      if (e.ok()) {
        for (const PointMatch& p : m) EXPECT_GT((e.X_CO * p.p_O).z(), 0.0) << PoseMethodName(method);
      }
    }
    EXPECT_GT(behind, 0) << PoseMethodName(method);
  }
}

TEST(PoseEstimation, NamesRoundTripAndBadInputIsRefusedByName) {
  for (const PoseMethod method : kMethods) EXPECT_EQ(PoseMethodFromName(PoseMethodName(method)), method);
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([] { PoseMethodFromName("epnp"); }, "epnp", "posit_refined"));
  EXPECT_STREQ(PoseStatusName(PoseStatus::kOk), "ok");
  EXPECT_STREQ(PoseStatusName(PoseStatus::kTooFewPoints), "too_few_points");
  EXPECT_STREQ(PoseStatusName(PoseStatus::kDegenerate), "degenerate");
  EXPECT_STREQ(PoseStatusName(PoseStatus::kNotConverged), "not_converged");
  EXPECT_STREQ(PoseStatusName(PoseStatus::kBehindCamera), "behind_camera");

  PoseOptions options;
  EXPECT_NO_THROW(ValidatePoseOptions(options));
  EXPECT_EQ(DescribePoseOptions(options).name, "pose");
  options.posit_tolerance = 0.0;
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { ValidatePoseOptions(options); }, "pose.posit_tolerance"));
  options = {};
  options.posit_max_iterations = 0;
  EXPECT_TRUE(
      ThrowsWithMessage<InvalidArgumentError>([&] { ValidatePoseOptions(options); }, "pose.posit_max_iterations"));
  options = {};
  options.coplanar_ratio = std::nan("");
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { ValidatePoseOptions(options); }, "pose.coplanar_ratio"));

  const TsaiCamera camera = PoseTestCamera();
  std::vector<PointMatch> matches(4);
  for (int i = 0; i < 4; ++i) matches[static_cast<std::size_t>(i)] = {16 + i, Eigen::Vector3d(i, i * i, 1.0), {1.0, 2.0}};
  matches[2].pixel.x() = std::nan("");
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] { EstimatePose(matches, camera, PoseMethod::kPosit); }, "target 18", "non-finite"));
  TsaiCamera bad = camera;
  bad.f_m = -1.0;
  matches[2].pixel.x() = 3.0;
  EXPECT_THROW(EstimatePose(matches, bad, PoseMethod::kPosit), InvalidArgumentError);
}

TEST(PoseEstimation, MatchTargetsKeepsTheDetectionOrderAndListsUnknownIds) {
  TargetDetection detection;
  for (const int id : {27, 30, 16, 31, 20}) {
    DetectedTarget t;
    t.id = id;
    t.centroid_px = Eigen::Vector2d(id, 2.0 * id);
    detection.targets.push_back(t);
  }
  const TargetModel model = ThesisBlockTargetModel();
  std::vector<int> unknown;
  const std::vector<PointMatch> matches = MatchTargets(detection, model, &unknown);
  ASSERT_EQ(matches.size(), 3U);
  EXPECT_EQ(matches[0].id, 27);
  EXPECT_EQ(matches[1].id, 16);
  EXPECT_EQ(matches[2].id, 20);
  EXPECT_EQ(matches[1].p_O, model.Find(16)->centre_O);
  EXPECT_EQ(matches[2].pixel, Eigen::Vector2d(20.0, 40.0));
  EXPECT_EQ(unknown, (std::vector<int>{30, 31}));
  EXPECT_EQ(MatchTargets(detection, model).size(), 3U);
}

}  // namespace
}  // namespace grasp

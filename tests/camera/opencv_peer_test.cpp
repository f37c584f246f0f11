// Against a peer: OpenCV's calibrateCamera on the same synthetic planar data,
// and on OpenCV's own sample chessboard images (Debian opencv-doc) against
// its shipped result left_intrinsics.yml.
//
// The models differ. Tsai's has one radial term defined from distorted to
// undistorted (X_u = X_d (1 + κ1 r_d²)) and no tangential terms; OpenCV's
// default has k1, k2, k3 defined from undistorted to distorted plus p1, p2.
// On data made by Tsai's model the two 10-parameter variants (Tsai full; OpenCV
// with k1 only) differ only by that inversion; on the real lens of the sample
// images the 5-coefficient model has more freedom. Tsai calibrates one view;
// OpenCV calibrates the 13 views jointly — CalibrateMultiViewTsai is the
// like-for-like comparison.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "grasp/camera/calibration.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "synthetic.hpp"

namespace grasp {
namespace {

// RMS reprojection error as OpenCV reports it: sqrt(Σ |e|² / N). [px]
double RmsPx(const TsaiCamera& camera, const std::vector<Correspondence>& points) {
  return std::sqrt(testing::DistortedSse(camera, points) / static_cast<double>(points.size()));
}

struct OpenCvResult {
  double rms_px = 0.0;
  cv::Mat K, dist;
};

OpenCvResult CalibrateWithOpenCv(const std::vector<std::vector<cv::Point3f>>& object,
                                 const std::vector<std::vector<cv::Point2f>>& image, cv::Size size, int flags,
                                 const cv::Mat& K_guess = cv::Mat()) {
  OpenCvResult r;
  r.K = K_guess.empty() ? cv::Mat::eye(3, 3, CV_64F) : K_guess.clone();
  r.dist = cv::Mat::zeros(5, 1, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  r.rms_px = cv::calibrateCamera(object, image, size, r.K, r.dist, rvecs, tvecs, flags,
                                 cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12));
  return r;
}

TEST(OpenCvPeer, SyntheticPlanarDataReprojectsAsWellAsCalibrateCamera) {
  // One tilted view of the 12 × 10 grid, 0.2 px noise, the Tsai truth camera.
  constexpr double kNoisePx = 0.2;
  const TsaiCamera truth = testing::StandardView(testing::TruthCamera());
  double ours_sum = 0.0, k1_sum = 0.0, five_sum = 0.0;
  constexpr int kSeeds = 10;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    Rng rng(seed);
    const auto points = testing::Observe(truth, testing::StandardGrid(), kNoisePx, &rng);
    CalibrationOptions options;
    options.full_optimisation = true;
    options.distorted_objective = true;  // OpenCV minimises the distorted (measured-pixel) error too
    const TsaiCamera ours = CalibrateCoplanarTsai(points, NominalCamera(truth.sensor, 6e-3), options).camera;

    std::vector<std::vector<cv::Point3f>> object(1);
    std::vector<std::vector<cv::Point2f>> image(1);
    for (const auto& c : points) {
      object[0].emplace_back(static_cast<float>(c.p_W.x()), static_cast<float>(c.p_W.y()), 0.0f);
      image[0].emplace_back(static_cast<float>(c.pixel.x()), static_cast<float>(c.pixel.y()));
    }
    const cv::Size size(truth.sensor.width_px, truth.sensor.height_px);
    // Like for like: 10 parameters each (f with unit aspect, C, k1; pose).
    const OpenCvResult k1 = CalibrateWithOpenCv(
        object, image, size,
        cv::CALIB_FIX_ASPECT_RATIO | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3);
    // OpenCV's default 5-coefficient model (3 more parameters).
    const OpenCvResult five = CalibrateWithOpenCv(object, image, size, cv::CALIB_FIX_ASPECT_RATIO);
    const double rms = RmsPx(ours, points);
    // Same parameter count, the distortion inverted: on this data (~1.2 % radial
    // distortion at the corner) the two fits differ by noise only — measured
    // within 2e-4 px of each other, either way round.
    EXPECT_NEAR(rms, k1.rms_px, 1e-3) << "seed " << seed;
    // Ours cannot end above the truth (a feasible point of the same model).
    EXPECT_LE(rms, RmsPx(truth, points) * (1 + 1e-9)) << "seed " << seed;
    // Three more parameters fit at least as well (OpenCV's float points add ~1e-5 px).
    EXPECT_LE(five.rms_px, rms + 1e-4) << "seed " << seed;
    // At the noise level: N·RMS²/σ² is χ² with 2N − 10 degrees of freedom;
    // bound it at its mean plus 4 standard deviations.
    const double n = static_cast<double>(points.size()), dof = 2 * n - 10;
    EXPECT_LT(rms, kNoisePx * std::sqrt((dof + 4 * std::sqrt(2 * dof)) / n)) << "seed " << seed;
    ours_sum += rms;
    k1_sum += k1.rms_px;
    five_sum += five.rms_px;
    // The focal lengths agree: ours in pixels is f / d_y.
    EXPECT_NEAR(ours.FocalLengthYPx(), k1.K.at<double>(1, 1), 0.02 * k1.K.at<double>(1, 1)) << "seed " << seed;
  }
  std::printf("[ synthetic ] mean RMS over %d seeds: Tsai full %.5f px, OpenCV k1 %.5f px, OpenCV 5-coeff %.5f px\n",
              kSeeds, ours_sum / kSeeds, k1_sum / kSeeds, five_sum / kSeeds);
  // 2e-4 px: the same one-coefficient radial model fitted to the same points reaches the same minimum; the
  // bound allows only for the two solvers' different stopping rules.
  EXPECT_NEAR(ours_sum / kSeeds, k1_sum / kSeeds, 2e-4);
}

// ---- OpenCV's sample chessboards ----

const std::filesystem::path kOpenCvData = "/usr/share/doc/opencv-doc/examples/data";

struct SampleViews {
  std::vector<std::vector<Correspondence>> ours;
  std::vector<std::vector<cv::Point3f>> object;  // OpenCV's own order: (c·s, r·s, 0)
  std::vector<std::vector<cv::Point2f>> image;
  std::vector<std::string> names;
};

SampleViews LoadSampleViews() {
  SampleViews views;
  constexpr double kSquareM = 0.025;
  for (int i = 1; i <= 14; ++i) {
    if (i == 10) continue;  // the set has no left10
    char name[32];
    std::snprintf(name, sizeof(name), "left%02d.jpg", i);
    const cv::Mat img = LoadImageFile((kOpenCvData / name).string());
    const GridDetection d = DetectChessboard(img, 9, 6, kSquareM);
    EXPECT_TRUE(d.ok()) << name << ": " << d.failure;
    if (!d.ok()) continue;
    views.ours.push_back(d.correspondences);
    views.object.emplace_back();
    views.image.emplace_back();
    for (std::size_t k = 0; k < d.indices.size(); ++k) {
      views.object.back().emplace_back(static_cast<float>(d.indices[k].col * kSquareM),
                                       static_cast<float>(d.indices[k].row * kSquareM), 0.0f);
      views.image.back().emplace_back(static_cast<float>(d.correspondences[k].pixel.x()),
                                      static_cast<float>(d.correspondences[k].pixel.y()));
    }
    views.names.push_back(name);
  }
  return views;
}

TEST(OpenCvPeer, SampleChessboardsAgainstLeftIntrinsics) {
  const auto reference = kOpenCvData / "left_intrinsics.yml";
  // scripts/setup.sh installs opencv-doc: missing data is a failure, not a skip.
  ASSERT_TRUE(std::filesystem::exists(kOpenCvData / "left01.jpg") && std::filesystem::exists(reference))
      << "opencv-doc is not installed (no " << (kOpenCvData / "left01.jpg") << "): apt-get install opencv-doc";
  cv::FileStorage fs(reference.string(), cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat K_ref;
  fs["camera_matrix"] >> K_ref;
  const double fx_ref = K_ref.at<double>(0, 0), cx_ref = K_ref.at<double>(0, 2), cy_ref = K_ref.at<double>(1, 2);
  const double rms_ref = static_cast<double>(fs["avg_reprojection_error"]);
  const int flags_ref = static_cast<int>(fs["flags"]);

  const SampleViews views = LoadSampleViews();
  ASSERT_EQ(views.ours.size(), 13u);
  const cv::Size size(640, 480);

  // 1. Our corners through OpenCV reproduce OpenCV's shipped result (same
  //    detector, same flags): the inputs are the same as the peer's.
  const OpenCvResult cv13 = CalibrateWithOpenCv(views.object, views.image, size, flags_ref);
  // Same corners, same flags: f within 0.5 % and RMS within 0.02 px allow for OpenCV versions' solver differences.
  EXPECT_NEAR(cv13.K.at<double>(0, 0), fx_ref, 0.005 * fx_ref);
  EXPECT_NEAR(cv13.rms_px, rms_ref, 0.02);

  // 2. Tsai, one calibration per view (the thesis's way) in full mode. The
  //    sensor pitch of this camera is unknown; f in pixels does not depend on it.
  SensorConstants sensor;
  sensor.ncx = sensor.nfx = 640;
  sensor.dx_m = sensor.dy_m = 6e-6;
  sensor.width_px = 640;
  sensor.height_px = 480;
  const TsaiCamera initial = NominalCamera(sensor, 3e-3);
  CalibrationOptions options;
  options.full_optimisation = true;
  options.distorted_objective = true;
  std::vector<double> f_px, rms;
  for (std::size_t v = 0; v < views.ours.size(); ++v) {
    const TsaiCamera c = CalibrateCoplanarTsai(views.ours[v], initial, options).camera;
    f_px.push_back(c.FocalLengthYPx());
    rms.push_back(RmsPx(c, views.ours[v]));
    std::printf("[ %s ] Tsai full: f %.1f px, C (%.1f, %.1f), kappa1 %.4g /m^2, RMS %.3f px\n", views.names[v].c_str(),
                f_px.back(), c.cx_px, c.cy_px, c.kappa1_per_m2, rms.back());
  }
  std::vector<double> sorted = f_px;
  std::sort(sorted.begin(), sorted.end());
  const double median_f = sorted[sorted.size() / 2];
  double mean_rms = 0.0;
  for (double e : rms) mean_rms += e / rms.size();
  std::printf("[ per view ] Tsai median f %.1f px (OpenCV %.1f), range %.1f–%.1f px; mean RMS %.3f px (OpenCV %.3f)\n",
              median_f, fx_ref, sorted.front(), sorted.back(), mean_rms, rms_ref);
  // One planar view fixes f only together with C and the tilt: the single-view
  // focal lengths scatter (measured 525–576 px) about OpenCV's; the median
  // (measured 534.0 px, 0.35 % off) is within 3 %. Each view fits its own 10
  // parameters, so its error is below the 13-view joint fit's (measured mean
  // 0.28 px against 0.39; left02 alone 1.10 px, where OpenCV's own per-view
  // error is also its worst, 1.18 px).
  EXPECT_NEAR(median_f, fx_ref, 0.03 * fx_ref);
  EXPECT_LT(mean_rms, rms_ref);

  // 3. Like for like: one Tsai camera for all 13 views.
  const MultiViewCalibrationResult joint = CalibrateMultiViewTsai(views.ours, initial, options);
  double sse = 0.0;
  int n = 0;
  for (std::size_t v = 0; v < views.ours.size(); ++v) {
    sse += testing::DistortedSse(joint.cameras[v], views.ours[v]);
    n += static_cast<int>(views.ours[v].size());
  }
  const double joint_rms = std::sqrt(sse / n);
  const TsaiCamera& j = joint.cameras.front();
  std::printf(
      "[ 13 views ] Tsai joint: f %.2f px (OpenCV %.2f), C (%.1f, %.1f) (OpenCV %.1f, %.1f), kappa1 %.4g /m^2, "
      "RMS %.3f px (OpenCV %.3f)\n",
      j.FocalLengthYPx(), fx_ref, j.cx_px, j.cy_px, cx_ref, cy_ref, j.kappa1_per_m2, joint_rms, rms_ref);
  // One radial term against OpenCV's three plus tangential: measured f 537.85 px
  // (+0.36 %), C (342.5, 234.2) against (342.3, 235.6), RMS 0.427 px against
  // 0.393 px. Bounds: f within 1.5 %, C within 5 px, RMS within 0.15 px.
  EXPECT_NEAR(j.FocalLengthYPx(), fx_ref, 0.015 * fx_ref);
  EXPECT_NEAR(j.cx_px, cx_ref, 5.0);
  EXPECT_NEAR(j.cy_px, cy_ref, 5.0);
  EXPECT_LT(joint_rms, rms_ref + 0.15);
  EXPECT_GT(joint_rms, 0.5 * rms_ref);  // and not suspiciously better than the richer model
}

TEST(MultiViewTsai, RecoversSharedIntrinsicsFromSeveralViews) {
  // Five noisy views of one camera: the joint fit lies closer to the truth
  // than the single views do on average.
  constexpr double kNoisePx = 0.2;
  const TsaiCamera camera = testing::TruthCamera();
  std::vector<std::vector<Correspondence>> views;
  std::vector<TsaiCamera> truths;
  Rng rng(21);
  for (int v = 0; v < 5; ++v) {
    truths.push_back(testing::LookAtTarget(camera, Eigen::Vector3d(0.0875, 0.0625, 0.0), 0.4, 0.45 + 0.05 * v,
                                           0.3 + 1.2 * v, 0.2 * v));
    views.push_back(testing::Observe(truths.back(), testing::StandardGrid(), kNoisePx, &rng));
  }
  CalibrationOptions options;
  options.full_optimisation = true;
  options.distorted_objective = true;
  const TsaiCamera initial = NominalCamera(camera.sensor, 6e-3);
  const MultiViewCalibrationResult joint = CalibrateMultiViewTsai(views, initial, options);
  ASSERT_EQ(joint.cameras.size(), 5u);
  double single_f_error = 0.0, single_c_error = 0.0;
  for (const auto& view : views) {
    const TsaiCamera c = CalibrateCoplanarTsai(view, initial, options).camera;
    single_f_error += std::abs(c.f_m - camera.f_m) / 5;
    single_c_error += std::hypot(c.cx_px - camera.cx_px, c.cy_px - camera.cy_px) / 5;
  }
  const TsaiCamera& j = joint.cameras.front();
  EXPECT_LT(std::abs(j.f_m - camera.f_m), single_f_error);
  EXPECT_LT(std::hypot(j.cx_px - camera.cx_px, j.cy_px - camera.cy_px), single_c_error);
  for (std::size_t v = 0; v < 5; ++v) {
    EXPECT_EQ(joint.cameras[v].f_m, j.f_m);  // shared
    EXPECT_LT(Eigen::AngleAxisd(joint.cameras[v].R_CW * truths[v].R_CW.transpose()).angle(), 0.01);
  }
  EXPECT_LT(joint.combined.distorted_px.mean, 1.2533 * kNoisePx * 1.1);
  int total = 0;
  for (const auto& view : views) total += static_cast<int>(view.size());
  EXPECT_EQ(joint.combined.points, total);
}

}  // namespace
}  // namespace grasp

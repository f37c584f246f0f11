// Calibration in the loop (ARCHITECTURE §6, thesis §4.4): the simulated
// eye-in-hand camera is calibrated by the library itself from its own rendered
// dot-grid images, and the result is compared with the simulator's camera.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "grasp/camera/calibration.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "grasp/render/renderer.hpp"
#include "grasp/sim/render_scene_builder.hpp"
#include "grasp/sim/views.hpp"

namespace grasp {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

cv::Mat ToBgr(const Image& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

struct Recovery {
  TsaiCamera truth;
  TsaiCamera estimate;  // in the world frame: X_WC = X_WT X_TC
  CalibrationErrors errors;
  int dots = 0;
  std::vector<Correspondence> points_W;
};

// A 9 × 7 grid of 2 mm dots 15 mm apart (the Figure 4-8 dots, a larger card) on the bare
// table under slanted view k, rendered with 2 grey levels of noise and 2 × 2 supersampling.
Recovery CalibrateSlantedView(int k) {
  const Eigen::Vector2d centre(-0.545, 0.0);
  DotGridOptions grid;
  grid.cols = 9;
  grid.rows = 7;
  grid.spacing_m = 0.015;  // 120 × 90 mm: inside every slanted view (20 mm clips the far corner)
  SceneOptions scene;
  scene.cell.table.surface = TableSurface::kFlatTable;
  RenderScene render = MakeWorkcellRenderScene(scene);
  const DotGridCard card = DotGridCardOnTable(centre, grid, 0.1);
  render.cards.push_back(card);
  const Renderer renderer(std::move(render));
  Recovery r;
  r.truth = SimEyeInHandCamera();
  r.truth.SetPoseInWorld(SlantedCameraPose(k, centre));
  RenderOptions options;
  options.samples_per_axis = 2;
  options.pixel_noise_stddev = 2.0;
  Rng rng(static_cast<std::uint64_t>(k));
  const Image image = renderer.Render(r.truth, RingLight(r.truth), nullptr, options, &rng);
  const GridDetection detection = DetectDotGrid(ToBgr(image), grid);
  EXPECT_TRUE(detection.ok()) << "view " << k << ": " << detection.failure;
  // Name each detected dot by the true dot that projects nearest to it (the simulator knows the card), so
  // the calibration runs in the world frame directly, as §4.4's recalibration with the dots in w does.
  std::vector<Correspondence> points_W;
  for (const Correspondence& c : detection.correspondences) {
    double best = 1e9;
    Eigen::Vector3d best_W = Eigen::Vector3d::Zero();
    for (int row = 0; row < grid.rows; ++row) {
      for (int col = 0; col < grid.cols; ++col) {
        const Eigen::Vector3d p_W = card.X_WT * Eigen::Vector3d(grid.origin_x_m + col * grid.spacing_m,
                                                                grid.origin_y_m + row * grid.spacing_m, 0.0);
        const auto px = r.truth.Project(p_W);
        if (px && (*px - c.pixel).norm() < best) {
          best = (*px - c.pixel).norm();
          best_W = p_W;
        }
      }
    }
    EXPECT_LT(best, 1.0) << "view " << k << ": a detected dot matches no true dot within 1 px";
    points_W.push_back({best_W, c.pixel});
  }
  r.dots = static_cast<int>(points_W.size());
  r.points_W = points_W;
  CalibrationOptions calibration;
  calibration.full_optimisation = true;
  const CalibrationResult result = CalibrateCoplanarTsai(points_W, NominalCamera(r.truth.sensor, 6e-3), calibration);
  r.errors = result.errors;
  r.estimate = result.camera;
  return r;
}

double RotationErrorRad(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// Single-view coplanar Tsai (§4.3.3, the thesis's per-viewpoint calibration) on views 1, 4 and 7.
// Measured (2 grey levels of noise, 63 dots): f within 0.62 %, κ1 within 0.8 %, C within 3.4 px,
// camera position within 2.1 mm, rotation within 0.25°, image error 0.018 px mean. The tolerances
// are about 2–3× those: C is what one tilted planar view pins down worst (it trades against R and T).
TEST(SimCalibration, RecoversTheSimulatedEyeInHandCamera) {
  for (const int k : {1, 4, 7}) {
    const Recovery r = CalibrateSlantedView(k);
    EXPECT_EQ(r.dots, 63) << "view " << k;
    EXPECT_NEAR(r.estimate.f_m, r.truth.f_m, 0.015 * r.truth.f_m) << "view " << k;
    EXPECT_NEAR(r.estimate.kappa1_per_m2, r.truth.kappa1_per_m2, 0.05 * r.truth.kappa1_per_m2) << "view " << k;
    EXPECT_NEAR(r.estimate.cx_px, r.truth.cx_px, 8.0) << "view " << k;
    EXPECT_NEAR(r.estimate.cy_px, r.truth.cy_px, 8.0) << "view " << k;
    const double position_error = (r.estimate.X_WC().translation() - r.truth.X_WC().translation()).norm();
    const double rotation_error = RotationErrorRad(r.estimate.R_CW, r.truth.R_CW);
    EXPECT_LT(position_error, 0.005) << "view " << k;
    EXPECT_LT(rotation_error, 0.6 * kDeg) << "view " << k;
    EXPECT_LT(r.errors.distorted_px.mean, 0.05) << "view " << k;
    std::printf(
        "view %d: f %+.3f %%, kappa1 %+.2f %%, C (%+.2f, %+.2f) px, position %.3f mm, rotation %.3f deg, "
        "image error mean %.4f px\n",
        k, 100.0 * (r.estimate.f_m / r.truth.f_m - 1.0),
        100.0 * (r.estimate.kappa1_per_m2 / r.truth.kappa1_per_m2 - 1.0), r.estimate.cx_px - r.truth.cx_px,
        r.estimate.cy_px - r.truth.cy_px, 1e3 * position_error, rotation_error / kDeg, r.errors.distorted_px.mean);
  }
}

// The eight slanted views of one lens calibrated together (CalibrateMultiViewTsai: shared f, κ1,
// C): the independent check on the single-view results above and on the renderer's pixel
// convention — a half-pixel shift of the rendered image would show as C off by 0.5 px here.
// Measured: f within 0.07 %, κ1 within 0.21 %, C within 0.24 px; tolerances 2–10× those.
TEST(SimCalibration, EightSlantedViewsTogetherPinDownTheImageCentre) {
  std::vector<std::vector<Correspondence>> views;
  TsaiCamera truth;
  for (int k = 1; k <= kSlantedViewCount; ++k) {
    const Recovery r = CalibrateSlantedView(k);
    views.push_back(r.points_W);
    truth = r.truth;
  }
  const MultiViewCalibrationResult result = CalibrateMultiViewTsai(views, NominalCamera(truth.sensor, 6e-3));
  const TsaiCamera& est = result.cameras.front();
  std::printf("joint: f %+.4f %%, kappa1 %+.3f %%, C (%+.3f, %+.3f) px, image error mean %.4f px\n",
              100.0 * (est.f_m / truth.f_m - 1.0), 100.0 * (est.kappa1_per_m2 / truth.kappa1_per_m2 - 1.0),
              est.cx_px - truth.cx_px, est.cy_px - truth.cy_px, result.combined.distorted_px.mean);
  EXPECT_NEAR(est.f_m, truth.f_m, 0.002 * truth.f_m);
  EXPECT_NEAR(est.kappa1_per_m2, truth.kappa1_per_m2, 0.02 * truth.kappa1_per_m2);
  EXPECT_NEAR(est.cx_px, truth.cx_px, 0.5);
  EXPECT_NEAR(est.cy_px, truth.cy_px, 0.5);
}

}  // namespace
}  // namespace grasp

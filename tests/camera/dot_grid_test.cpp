// Dot-grid detection (§4.3.3, Figure 4-8) on images drawn through our own
// projection with OpenCV (until the simulated camera exists), and the
// chessboard alternative on a drawn board.
#include "grasp/camera/dot_grid.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "grasp/camera/calibration.hpp"
#include "grasp/core/error.hpp"
#include "synthetic.hpp"

namespace grasp {
namespace {

using ::testing::HasSubstr;

// A 2 mm dot drawn 8× supersampled has its centroid within this of the
// projected dot centre: pixelisation of the anti-aliased rim plus the
// perspective shift of a circle's centroid (measured ≤ 0.05 px).
constexpr double kCentroidTolerancePx = 0.1;

TsaiCamera ThesisView(double tilt, double azimuth, double roll, double f = 8e-3, double kappa = 1500.0,
                      double distance = 0.3) {
  TsaiCamera cam = testing::TruthCamera();
  cam.f_m = f;
  cam.kappa1_per_m2 = kappa;
  return testing::LookAtTarget(cam, Eigen::Vector3d(0.04, 0.04, 0.0), distance, tilt, azimuth, roll);
}

// Every labelled dot projects (through the true camera) onto its centroid.
double MaxLabelError(const TsaiCamera& truth, const GridDetection& d) {
  double worst = 0.0;
  for (const auto& c : d.correspondences) {
    const auto p = truth.Project(c.p_W);
    worst = std::max(worst, p ? (*p - c.pixel).norm() : 1e9);
  }
  return worst;
}

TEST(DotGrid, FindsAllTwentyFiveThesisDots) {
  const DotGridOptions grid;  // 5 × 5, 20 mm, 2 mm dots
  const TsaiCamera truth = ThesisView(0.4, 0.3, 0.05);
  const GridDetection d = DetectDotGrid(DrawDotGridImage(truth, grid), grid);
  ASSERT_TRUE(d.ok()) << d.failure;
  EXPECT_EQ(d.correspondences.size(), 25u);
  EXPECT_TRUE(d.missing.empty());
  EXPECT_TRUE(d.rejected.empty());
  EXPECT_EQ(d.blobs, 25);
  EXPECT_LT(MaxLabelError(truth, d), kCentroidTolerancePx);
  EXPECT_FALSE(d.ambiguous_orientation);
  // Row-major order of (row, column).
  EXPECT_EQ(d.indices.front(), (GridIndex{0, 0}));
  EXPECT_EQ(d.indices.back(), (GridIndex{4, 4}));
  EXPECT_EQ(d.correspondences[7].p_W, DotPosition(grid, 1, 2));
}

TEST(DotGrid, LabelsFollowTheImageUnderRotationAndPerspective) {
  // Rolls up to ±40° about the optical axis and tilts up to 55° in several
  // azimuths: columns always grow to the right, rows up the image, and the
  // labels form a proper (right-handed, z to the camera) grid — so a
  // calibration of them fits to the centroid accuracy with the camera on +z.
  const DotGridOptions grid;
  int views = 0;
  for (double roll_deg : {-40.0, -20.0, 0.0, 15.0, 40.0}) {
    for (double tilt_deg : {0.0, 30.0, 55.0}) {
      for (double azimuth : {0.0, 2.0, 4.0}) {
        const TsaiCamera truth = ThesisView(tilt_deg * M_PI / 180, azimuth, roll_deg * M_PI / 180);
        const GridDetection d = DetectDotGrid(DrawDotGridImage(truth, grid), grid);
        ASSERT_TRUE(d.ok()) << d.failure << " roll " << roll_deg << " tilt " << tilt_deg;
        ASSERT_EQ(d.correspondences.size(), 25u);
        ++views;
        const Eigen::Vector2d right = d.correspondences[4].pixel - d.correspondences[0].pixel;  // (0,0)→(0,4)
        const Eigen::Vector2d up = d.correspondences[20].pixel - d.correspondences[0].pixel;    // (0,0)→(4,0)
        EXPECT_GT(right.x(), std::abs(right.y()) * 0.5) << "roll " << roll_deg << " tilt " << tilt_deg;
        EXPECT_LT(right.x() * up.y() - right.y() * up.x(), 0.0) << "rows must grow up the image";
        if (tilt_deg == 0.0) continue;  // a parallel target cannot be calibrated (note under 4-38)
        CalibrationOptions options;
        options.full_optimisation = true;
        const CalibrationResult r =
            CalibrateCoplanarTsai(d.correspondences, NominalCamera(truth.sensor, 6e-3), options);
        EXPECT_LT(r.errors.distorted_px.max, 2 * kCentroidTolerancePx) << "roll " << roll_deg;
      }
    }
  }
  EXPECT_EQ(views, 45);
}

TEST(DotGrid, WithoutRollTheLabelsAreTheTargetsOwn) {
  // Camera x along the target's x: the detector's labels are the truth's.
  const DotGridOptions grid;
  for (double tilt : {0.0, 0.5, 0.9}) {
    const TsaiCamera truth = ThesisView(tilt, M_PI, 0.1);
    const GridDetection d = DetectDotGrid(DrawDotGridImage(truth, grid), grid);
    ASSERT_TRUE(d.ok()) << d.failure;
    EXPECT_LT(MaxLabelError(truth, d), kCentroidTolerancePx) << "tilt " << tilt;
  }
}

TEST(DotGrid, ReportsWhichDotIsMissing) {
  const DotGridOptions grid;
  const TsaiCamera truth = ThesisView(0.5, 0.7, 0.3);
  for (const GridIndex missing : {GridIndex{2, 3}, GridIndex{0, 0}, GridIndex{4, 2}, GridIndex{2, 2}}) {
    DotGridRenderOptions render;
    render.omit = {missing};
    const GridDetection d = DetectDotGrid(DrawDotGridImage(truth, grid, render), grid);
    ASSERT_TRUE(d.ok()) << d.failure;
    ASSERT_EQ(d.missing.size(), 1u);
    EXPECT_EQ(d.missing[0], missing) << "missing " << missing.row << "," << missing.col;
    EXPECT_EQ(d.correspondences.size(), 24u);
    EXPECT_LT(MaxLabelError(truth, d), kCentroidTolerancePx);
  }
  // Two missing, one of them a corner.
  DotGridRenderOptions render;
  render.omit = {{0, 4}, {3, 1}};
  const GridDetection d = DetectDotGrid(DrawDotGridImage(truth, grid, render), grid);
  ASSERT_TRUE(d.ok()) << d.failure;
  EXPECT_THAT(d.missing, ::testing::UnorderedElementsAre(GridIndex{0, 4}, GridIndex{3, 1}));
}

TEST(DotGrid, RejectsRedBlobsOffTheLattice) {
  const DotGridOptions grid;
  const TsaiCamera truth = ThesisView(0.4, 0.3, 0.2);
  cv::Mat image = DrawDotGridImage(truth, grid);
  // A red blob far from the grid and one between two dots.
  cv::circle(image, cv::Point(30, 30), 3, cv::Scalar(30, 30, 220), cv::FILLED);
  const Eigen::Vector2d mid = 0.5 * (*truth.Project(DotPosition(grid, 2, 2)) + *truth.Project(DotPosition(grid, 2, 3)));
  const Eigen::Vector2d off =
      mid + 0.5 * (*truth.Project(DotPosition(grid, 3, 2)) - *truth.Project(DotPosition(grid, 2, 2)));
  cv::circle(image, cv::Point(static_cast<int>(off.x()), static_cast<int>(off.y())), 3, cv::Scalar(30, 30, 220),
             cv::FILLED);
  const GridDetection d = DetectDotGrid(image, grid);
  ASSERT_TRUE(d.ok()) << d.failure;
  EXPECT_EQ(d.correspondences.size(), 25u);
  EXPECT_EQ(d.rejected.size(), 2u);
  EXPECT_EQ(d.blobs, 27);
  EXPECT_LT(MaxLabelError(truth, d), kCentroidTolerancePx);
}

TEST(DotGrid, SurvivesImageNoise) {
  const DotGridOptions grid;
  const TsaiCamera truth = ThesisView(0.6, 1.0, -0.3);
  DotGridRenderOptions render;
  render.noise_stddev = 4.0;  // grey levels
  Rng rng(17);
  const GridDetection d = DetectDotGrid(DrawDotGridImage(truth, grid, render, &rng), grid);
  ASSERT_TRUE(d.ok()) << d.failure;
  EXPECT_EQ(d.correspondences.size(), 25u);
  // Noise of 4 grey levels moves a ~7 px dot's weighted centroid by ~0.03 px.
  EXPECT_LT(MaxLabelError(truth, d), 2 * kCentroidTolerancePx);
}

TEST(DotGrid, EyeInHandWideLensWithStrongDistortion) {
  // 3.5 mm lens at 0.15 m with κ1 = 8000 /m² (~6 % at the corner).
  const DotGridOptions grid;
  const TsaiCamera truth = ThesisView(0.5, 2.5, 0.2, 3.5e-3, 8000.0, 0.15);
  const GridDetection d = DetectDotGrid(DrawDotGridImage(truth, grid), grid);
  ASSERT_TRUE(d.ok()) << d.failure;
  EXPECT_EQ(d.correspondences.size(), 25u);
  EXPECT_LT(MaxLabelError(truth, d), kCentroidTolerancePx);
}

TEST(DotGrid, NonSquareGrids) {
  DotGridOptions grid;
  grid.rows = 4;
  grid.cols = 7;
  grid.spacing_m = 0.015;
  for (double roll : {0.2, 1.4}) {  // 1.4 rad: the long side runs up the image
    const TsaiCamera truth = ThesisView(0.5, 0.4, roll);
    const GridDetection d = DetectDotGrid(DrawDotGridImage(truth, grid), grid);
    ASSERT_TRUE(d.ok()) << d.failure << " roll " << roll;
    EXPECT_EQ(d.correspondences.size(), 28u);
    CalibrationOptions options;
    options.full_optimisation = true;
    EXPECT_LT(
        CalibrateCoplanarTsai(d.correspondences, NominalCamera(truth.sensor, 6e-3), options).errors.distorted_px.max,
        2 * kCentroidTolerancePx);
  }
}

TEST(DotGrid, FlagsTheAmbiguityOfAGridTurnedByFortyFiveDegrees) {
  const DotGridOptions grid;
  const TsaiCamera turned = ThesisView(0.0, 0.0, M_PI / 4 + 0.02);
  const GridDetection d = DetectDotGrid(DrawDotGridImage(turned, grid), grid);
  ASSERT_TRUE(d.ok()) << d.failure;
  EXPECT_TRUE(d.ambiguous_orientation);
}

TEST(DotGrid, RenderedGridsCalibrateBackToTheTruth) {
  // Three slanted views of the thesis target through the 8 mm eye-in-hand
  // camera: detect, calibrate in full mode, and land within 5 Cramér–Rao
  // deviations of the truth for the centroids' own error (≤ 0.05 px RMS,
  // measured; taken as isotropic noise of that size).
  constexpr double kCentroidNoisePx = 0.05;
  const DotGridOptions grid;
  for (double tilt : {0.45, 0.6, 0.8}) {
    const TsaiCamera truth = ThesisView(tilt, 1.3 * tilt, 0.2);
    const GridDetection d = DetectDotGrid(DrawDotGridImage(truth, grid), grid);
    ASSERT_TRUE(d.ok()) << d.failure;
    std::vector<Eigen::Vector3d> points;
    for (const auto& c : d.correspondences) points.push_back(c.p_W);
    const auto sd = testing::CramerRaoStddev(truth, points, kCentroidNoisePx);
    CalibrationOptions options;
    options.full_optimisation = true;
    options.distorted_objective = true;
    const TsaiCamera c = CalibrateCoplanarTsai(d.correspondences, NominalCamera(truth.sensor, 6e-3), options).camera;
    EXPECT_LT(std::abs(c.f_m - truth.f_m), 5 * sd(0)) << "tilt " << tilt;
    EXPECT_LT(std::abs(c.kappa1_per_m2 - truth.kappa1_per_m2), 5 * sd(1)) << "tilt " << tilt;
    EXPECT_LT(std::abs(c.cx_px - truth.cx_px), 5 * sd(2)) << "tilt " << tilt;
    EXPECT_LT(std::abs(c.cy_px - truth.cy_px), 5 * sd(3)) << "tilt " << tilt;
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(c.T_CW(k) - truth.T_CW(k)), 5 * sd(7 + k)) << "tilt " << tilt;
  }
}

TEST(DotGrid, FailuresSayWhy) {
  const DotGridOptions grid;
  const TsaiCamera truth = ThesisView(0.4, 0.3, 0.1);
  DotGridRenderOptions grey;
  grey.dot_bgr = Eigen::Vector3d(60, 60, 60);  // dark grey dots: nothing is red
  EXPECT_THAT(DetectDotGrid(DrawDotGridImage(truth, grid, grey), grid).failure, HasSubstr("found 0 red blobs"));
  DotGridRenderOptions no_edge_row;
  for (int c = 0; c < 5; ++c) no_edge_row.omit.push_back({4, c});
  EXPECT_THAT(DetectDotGrid(DrawDotGridImage(truth, grid, no_edge_row), grid).failure, HasSubstr("a lattice of 5 x 4"));
  // Red speckle all over: refused quickly, not searched.
  cv::Mat speckle(488, 648, CV_8UC3, cv::Scalar(200, 200, 200));
  Rng rng(3);
  for (int k = 0; k < 3000; ++k) {
    speckle.at<cv::Vec3b>(static_cast<int>(rng.UniformInt(0, 487)), static_cast<int>(rng.UniformInt(0, 647))) =
        cv::Vec3b(30, 30, 220);
  }
  DotGridOptions single_pixels = grid;
  single_pixels.min_area_px = 1;
  EXPECT_THAT(DetectDotGrid(speckle, single_pixels).failure, HasSubstr("far more than the 25 dots"));
  cv::Mat grey_image;
  cv::cvtColor(DrawDotGridImage(truth, grid), grey_image, cv::COLOR_BGR2GRAY);
  EXPECT_FALSE(DetectDotGrid(grey_image, grid).ok());
  EXPECT_THROW(DetectDotGrid(cv::Mat(), grid), InvalidArgumentError);
}

TEST(DotGrid, RenderingChecksItsArguments) {
  TsaiCamera truth = ThesisView(0.4, 0.3, 0.1);
  DotGridRenderOptions noisy;
  noisy.noise_stddev = 1.0;
  EXPECT_THROW(DrawDotGridImage(truth, DotGridOptions{}, noisy, nullptr), InvalidArgumentError);
  truth.sensor.width_px = 0;
  EXPECT_THROW(DrawDotGridImage(truth, DotGridOptions{}), InvalidArgumentError);
}

// ---- chessboard ----

// Black squares of a board with cols × rows inner corners, drawn through the
// camera (each square's outline projected edge by edge), 8× supersampled.
cv::Mat DrawChessboard(const TsaiCamera& camera, int cols, int rows, double square) {
  const int k = 8;
  const int w = camera.sensor.width_px, h = camera.sensor.height_px;
  cv::Mat fine(h * k, w * k, CV_8UC1, cv::Scalar(255));
  for (int r = -1; r < rows; ++r) {
    for (int c = -1; c < cols; ++c) {
      if (((r + c) & 1) != 0) continue;
      std::vector<cv::Point> polygon;
      const Eigen::Vector2d corners[4] = {{c, r}, {c + 1, r}, {c + 1, r + 1}, {c, r + 1}};
      for (int e = 0; e < 4; ++e) {
        for (int s = 0; s < 16; ++s) {
          const Eigen::Vector2d q = corners[e] + (corners[(e + 1) % 4] - corners[e]) * (s / 16.0);
          const auto p = camera.Project(Eigen::Vector3d(q.x() * square, q.y() * square, 0.0));
          const double fx = (p->x() + 0.5) * k - 0.5, fy = (p->y() + 0.5) * k - 0.5;
          polygon.emplace_back(static_cast<int>(std::lround(fx * 16)), static_cast<int>(std::lround(fy * 16)));
        }
      }
      const cv::Point* pts = polygon.data();
      const int n = static_cast<int>(polygon.size());
      cv::fillPoly(fine, &pts, &n, 1, cv::Scalar(0), cv::LINE_8, 4);
    }
  }
  cv::Mat image;
  cv::resize(fine, image, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  return image;
}

TEST(Chessboard, DetectsADrawnBoardAndCalibratesIt) {
  const double square = 0.02;
  TsaiCamera cam = testing::TruthCamera();
  cam.f_m = 6e-3;
  const TsaiCamera truth =
      testing::LookAtTarget(cam, Eigen::Vector3d(4 * square, 2.5 * square, 0), 0.35, 0.5, 2.2, 0.15);
  const cv::Mat image = DrawChessboard(truth, 9, 6, square);
  const GridDetection d = DetectChessboard(image, 9, 6, square);
  ASSERT_TRUE(d.ok()) << d.failure;
  ASSERT_EQ(d.correspondences.size(), 54u);
  // cornerSubPix on this drawn, distorted board: corners within 0.06 px mean,
  // 0.13 px max of the truth (measured); the calibration fits to that level.
  constexpr double kCornerMaxPx = 0.2;
  // Tsai's mode with the true image centre: f to 0.2 % (measured 0.02 %).
  TsaiCamera initial = NominalCamera(truth.sensor, 6e-3);
  initial.cx_px = truth.cx_px;
  initial.cy_px = truth.cy_px;
  const CalibrationResult r = CalibrateCoplanarTsai(d.correspondences, initial);  // camera_side +1: z to the camera
  EXPECT_LT(r.errors.distorted_px.max, kCornerMaxPx);
  // Detected (not exact) dot centres: f within 0.2 % with the true C; freeing C in the full mode trades f against C
  // (3 %, 10 px) on one view.
  EXPECT_NEAR(r.camera.f_m, truth.f_m, 0.002 * truth.f_m);
  // The full optimisation also frees C, which one view pins down only to a
  // few pixels (correlated with f: measured 4 px and 1 %).
  CalibrationOptions options;
  options.full_optimisation = true;
  const CalibrationResult full = CalibrateCoplanarTsai(d.correspondences, NominalCamera(truth.sensor, 6e-3), options);
  EXPECT_LT(full.errors.distorted_px.max, kCornerMaxPx);
  EXPECT_LE(full.errors.distorted_px.mean, r.errors.distorted_px.mean);
  EXPECT_NEAR(full.camera.f_m, truth.f_m, 0.03 * truth.f_m);
  EXPECT_NEAR(full.camera.cx_px, truth.cx_px, 10.0);
  EXPECT_THAT(DetectChessboard(image, 8, 6, square).failure, HasSubstr("no chessboard of 8 x 6"));
  EXPECT_THROW(DetectChessboard(image, 9, 6, 0.0), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp

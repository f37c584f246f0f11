// The laser half of the model (thesis §5.3) on synthetic data: stripe
// extraction, table removal, the convex assumption's interpolation and the
// cookie cutter, no simulator (the rendered scans: laser_refinement_sim_test.cpp).
#include "grasp/carving/laser_refinement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <random>

#include "carving/laser_scan_geometry.hpp"
#include "common/expect_error.hpp"

namespace grasp {
namespace {

/// A 3-channel image: a red Gaussian line of standard deviation `sigma_px` centred on row(column), on a grey-ish
/// background (R, G, B ≈ `background`), with Gaussian noise.
Image GaussianLineImage(int width, int height, double sigma_px, double amplitude, int background, double noise,
                        const std::function<double(int)>& row_of_column, std::uint32_t seed = 1) {
  Image image;
  image.width = width;
  image.height = height;
  image.channels = 3;
  image.data.resize(static_cast<std::size_t>(width * height * 3));
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double d = (y - row_of_column(x)) / sigma_px;
      const double red = background + amplitude * std::exp(-0.5 * d * d);
      const auto clamp = [](double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); };
      const std::size_t i = static_cast<std::size_t>((y * width + x) * 3);
      image.data[i] = clamp(red + n(rng));
      image.data[i + 1] = clamp(background + n(rng));
      image.data[i + 2] = clamp(background + n(rng));
    }
  }
  return image;
}

TEST(ExtractStripe, FindsANoisyGaussianLineToASubPixel) {
  // A slanted line, so its centre takes every sub-pixel phase across the columns.
  const auto row = [](int x) { return 100.0 + 0.037 * x; };
  const Image image = GaussianLineImage(320, 240, 1.2, 180.0, 20, 2.0, row);
  const std::vector<StripePeak> peaks = ExtractStripe(image);
  ASSERT_EQ(peaks.size(), 320U);
  double sum_abs = 0.0;
  double max_abs = 0.0;
  for (const StripePeak& peak : peaks) {
    const double error = peak.row_px - row(static_cast<int>(peak.column_px));
    sum_abs += std::abs(error);
    max_abs = std::max(max_abs, std::abs(error));
  }
  EXPECT_LT(sum_abs / 320.0, 0.05);  // mean error [px]
  EXPECT_LT(max_abs, 0.2);
}

TEST(ExtractStripe, IgnoresABrightGreySurfaceAndReportsGapsAsMissingColumns) {
  // Left half: the stripe; right half: no stripe but a bright white patch (light wood under the ring light).
  Image image = GaussianLineImage(200, 100, 1.0, 200.0, 5, 1.0, [](int) { return 50.3; });
  for (int y = 20; y < 80; ++y) {
    for (int x = 100; x < 200; ++x) {
      const std::size_t i = static_cast<std::size_t>((y * 200 + x) * 3);
      image.data[i] = 250;
      image.data[i + 1] = 240;
      image.data[i + 2] = 235;
    }
  }
  const std::vector<StripePeak> peaks = ExtractStripe(image);
  ASSERT_EQ(peaks.size(), 100U);
  EXPECT_DOUBLE_EQ(peaks.back().column_px, 99.0);
  for (const StripePeak& peak : peaks) EXPECT_NEAR(peak.row_px, 50.3, 0.1);
}

TEST(ExtractStripe, ASaturatedStripeOnAWhiteObjectStillHasItsCentre) {
  // A real camera saturates R on the stripe and sees G, B of the light object around it: excess stays positive.
  Image image = GaussianLineImage(50, 60, 2.0, 400.0, 150, 0.0, [](int) { return 30.5; });
  const std::vector<StripePeak> peaks = ExtractStripe(image);
  ASSERT_EQ(peaks.size(), 50U);
  EXPECT_NEAR(peaks[10].row_px, 30.5, 0.05);
  EXPECT_GT(peaks[10].run_px, 3);
}

TEST(ExtractStripe, RejectsABadImageAndBadOptions) {
  Image grey;
  grey.width = 4;
  grey.height = 4;
  grey.channels = 1;
  grey.data.assign(16, 0);
  EXPECT_TRUE(
      testing::ThrowsWithMessage<InvalidArgumentError>([&] { (void)ExtractStripe(grey); }, "ExtractStripe", "R, G, B"));
  Image rgb = grey;
  rgb.channels = 3;
  rgb.data.assign(48, 0);
  StripeOptions bad;
  bad.run_fraction = 1.5;
  EXPECT_TRUE(testing::ThrowsWithMessage<InvalidArgumentError>([&] { (void)ExtractStripe(rgb, bad); },
                                                               "laser.stripe_run_fraction"));
}

TEST(ExtractStripe, ARegionLimitsTheColumnsAndTheRowsSearched) {
  // The stripe at row 60.3; a stronger red line at row 20 in columns 100 … 199 (a reflection). The region
  // rows 40 … 79 (and columns 50 … 149) finds the stripe under the reflection too, and nothing outside its columns.
  Image image = GaussianLineImage(200, 100, 1.0, 150.0, 5, 1.0, [](int) { return 60.3; });
  for (int x = 100; x < 200; ++x) {
    for (int y = 19; y <= 21; ++y) image.data[static_cast<std::size_t>((y * 200 + x) * 3)] = 250;
  }
  const std::vector<StripePeak> whole = ExtractStripe(image);
  ASSERT_EQ(whole.size(), 200U);
  EXPECT_NEAR(whole[150].row_px, 20.0, 0.1);  // the whole image takes the stronger line
  // The default region is the whole image, and so is one larger than it.
  const std::vector<StripePeak> larger = ExtractStripe(image, {}, StripeRegion{-5, 1000, -5, 1000});
  ASSERT_EQ(larger.size(), whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) EXPECT_EQ(larger[i].row_px, whole[i].row_px);
  const StripeRegion region{50, 150, 40, 80};
  EXPECT_EQ(region.Area(200, 100), 100U * 40U);
  const std::vector<StripePeak> peaks = ExtractStripe(image, {}, region);
  ASSERT_EQ(peaks.size(), 100U);
  EXPECT_DOUBLE_EQ(peaks.front().column_px, 50.0);
  EXPECT_DOUBLE_EQ(peaks.back().column_px, 149.0);
  for (const StripePeak& peak : peaks) {
    EXPECT_NEAR(peak.row_px, 60.3, 0.1) << peak.column_px;
    if (peak.column_px < 100.0) {  // where the whole image found the stripe, the region finds the same peak
      EXPECT_EQ(peak.row_px, whole[static_cast<std::size_t>(peak.column_px)].row_px);
    }
  }
  // A region one row tall still finds the peak there; an empty region nothing.
  EXPECT_EQ(ExtractStripe(image, {}, StripeRegion{0, 200, 60, 61}).size(), 200U);
  EXPECT_TRUE(ExtractStripe(image, {}, StripeRegion{0, 0, 0, 100}).empty());
  EXPECT_TRUE(StripeRegion({3, 3, 0, 10}).Empty());
}


TEST(StripeRegionOfBox, HoldsTheStripeOnTheBoxAndWhatItHidesAndIsEmptyWhereThePlaneMissesIt) {
  const LaserPlaneCalibration calibration = testing::ScanViewCalibration();
  const TsaiCamera camera = calibration.CameraInWorld();
  // A 40 × 30 × 60 mm box 20 … 60 mm behind the calibration plane; frame k is displaced by (−k mm, 0, 0).
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-0.06, -0.015, 0.0), Eigen::Vector3d(-0.02, 0.015, 0.06));
  const double margin = 0.005;
  // The plane misses the box grown by the margin before frame 15 and after frame 65.
  EXPECT_TRUE(StripeRegionOfBox(calibration, Eigen::Vector3d(-0.0149, 0.0, 0.0), box, margin, 648, 488).Empty());
  EXPECT_TRUE(StripeRegionOfBox(calibration, Eigen::Vector3d(-0.0651, 0.0, 0.0), box, margin, 648, 488).Empty());
  for (int k = 16; k <= 64; k += 4) {
    const Eigen::Vector3d d(-0.001 * k, 0.0, 0.0);
    const StripeRegion region = StripeRegionOfBox(calibration, d, box, margin, 648, 488);
    ASSERT_FALSE(region.Empty()) << k;
    EXPECT_LT(region.Area(648, 488), 648U * 488U / 4U) << k;
    // Every point of the frame's plane inside the box (what the stripe can light on it) is in the region, and the
    // table's stripe up to the margin beside the box.
    const auto expect_in = [&](const Eigen::Vector3d& p_W) {
      const std::optional<Eigen::Vector2d> px = camera.Project(p_W - d);
      ASSERT_TRUE(px.has_value());
      EXPECT_GE(px->x(), region.x_begin) << k << " " << p_W.transpose();
      EXPECT_LT(px->x(), region.x_end) << k << " " << p_W.transpose();
      EXPECT_GE(px->y(), region.y_begin) << k << " " << p_W.transpose();
      EXPECT_LT(px->y(), region.y_end) << k << " " << p_W.transpose();
    };
    const double x = d.x();  // the frame's plane
    if (x >= box.min().x() && x <= box.max().x()) {
      for (double y = box.min().y(); y <= box.max().y() + 1e-9; y += 0.003) {
        for (double z = 0.0; z <= box.max().z() + 1e-9; z += 0.0025) expect_in(Eigen::Vector3d(x, y, z));
      }
    }
    for (double y = box.min().y() - margin; y <= box.max().y() + margin + 1e-9; y += 0.001) {
      expect_in(Eigen::Vector3d(x, y, 0.0));
    }
    // The table's stripe beside the box that the box hides from the camera (the segment from the camera to it
    // crosses the box): the edge bridges reach across it. In the region even without a margin.
    const StripeRegion tight = StripeRegionOfBox(calibration, d, box, 0.0, 648, 488);
    const auto expect_in_tight = [&](const Eigen::Vector3d& p_W) {
      const std::optional<Eigen::Vector2d> px = camera.Project(p_W - d);
      ASSERT_TRUE(px.has_value());
      EXPECT_TRUE(px->x() >= tight.x_begin && px->x() < tight.x_end && px->y() >= tight.y_begin &&
                  px->y() < tight.y_end)
          << k << " " << p_W.transpose();
    };
    const Eigen::Vector3d eye = camera.X_WC().translation() + d;
    std::size_t hidden = 0;
    for (double y = -0.05; y <= 0.05; y += 0.0005) {
      const Eigen::Vector3d p(x, y, 0.0);
      double t0 = 0.0, t1 = 1.0;
      for (int axis = 0; axis < 3; ++axis) {
        const double delta = p[axis] - eye[axis];
        double ta = (box.min()[axis] - eye[axis]) / delta, tb = (box.max()[axis] - eye[axis]) / delta;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
      const bool crossing = x >= box.min().x() && x <= box.max().x();  // else the margin's frames
      if (crossing && t0 < t1 && !box.contains(p)) {  // beside the box, behind it
        ++hidden;
        expect_in_tight(p);
      }
    }
    if (k >= 40 && k <= 60) {
      EXPECT_GT(hidden, 0U) << k;
    }
    // The table's stripe far beside the box is not.
    const std::optional<Eigen::Vector2d> far = camera.Project(Eigen::Vector3d(x, 0.08, 0.0) - d);
    ASSERT_TRUE(far.has_value());
    EXPECT_TRUE(far->x() < region.x_begin || far->x() >= region.x_end) << k;
  }
  // A box holding the camera cannot be cut down; bad arguments are named.
  const Eigen::AlignedBox3d around_camera(Eigen::Vector3d(-0.1, -0.1, 0.0), Eigen::Vector3d(0.3, 0.1, 0.4));
  const StripeRegion whole = StripeRegionOfBox(calibration, Eigen::Vector3d::Zero(), around_camera, 0.0, 648, 488);
  EXPECT_EQ(whole.Area(648, 488), 648U * 488U);
  EXPECT_TRUE(testing::ThrowsWithMessage<InvalidArgumentError>(
      [&] { (void)StripeRegionOfBox(calibration, Eigen::Vector3d::Zero(), box, -0.001, 648, 488); },
      "StripeRegionOfBox", "margin"));
  EXPECT_TRUE(testing::ThrowsWithMessage<InvalidArgumentError>(
      [&] { (void)StripeRegionOfBox(calibration, Eigen::Vector3d::Zero(), Eigen::AlignedBox3d(), 0.0, 648, 488); },
      "StripeRegionOfBox", "box"));
}

TEST(BeamModelBox, IsTheExistingBeamsSectionsDownToTheTable) {
  BeamModel model =
      MakeBeamModel(Eigen::AlignedBox3d(Eigen::Vector3d(0.0, 0.0, 0.004), Eigen::Vector3d(0.01, 0.02, 0.01)), 0.001);
  for (BeamStack* stack : {&model.along_x, &model.along_y}) {
    for (std::size_t i = 0; i < stack->beams.size(); ++i) {
      if (stack->CellCentre(i).x() > 0.006) stack->beams[i].Remove();  // keep u ≤ 6 mm
    }
  }
  const Eigen::AlignedBox3d box = BeamModelBox(model, 0.0);
  EXPECT_NEAR(box.min().z(), 0.0, 1e-12);  // down to the table
  EXPECT_NEAR(box.max().z(), 0.01, 1e-12);
  EXPECT_NEAR(box.max().x(), 0.01, 1e-12);  // the X stack's beams reach x = 10 mm
  EXPECT_NEAR(box.max().y(), 0.02, 1e-12);  // the Y stack's too, y = 20 mm
  EXPECT_TRUE(BeamModelBox(BeamModel{}, 0.0).isEmpty());
}

TEST(LaserFrameSpacing, IsSpeedOverFrameRate) {
  EXPECT_NEAR(LaserFrameSpacing(0.03, 30.0), 0.001, 1e-15);  // Table 5-1: 1 mm
  const std::vector<Eigen::Vector3d> d = LaserScanDisplacements(3, 0.03, 30.0);
  ASSERT_EQ(d.size(), 3U);
  EXPECT_NEAR(d[2].x(), -0.002, 1e-15);
  EXPECT_TRUE(
      testing::ThrowsWithMessage<InvalidArgumentError>([] { (void)LaserFrameSpacing(0.03, 0.0); }, "f_laser_cam = 0"));
}

TEST(LaserRefinementOptions, DefaultsAreTheThesisValuesAndValidateNamesTheField) {
  LaserRefinementOptions options;
  EXPECT_DOUBLE_EQ(options.cutter.b_short_m, 0.00025);
  EXPECT_DOUBLE_EQ(options.speed_mps, 0.03);
  EXPECT_DOUBLE_EQ(options.frame_rate_hz, 30.0);
  EXPECT_NO_THROW(ValidateLaserRefinementOptions(options));
  const OptionGroup group = DescribeLaserRefinementOptions(options);
  EXPECT_EQ(group.name, "laser");
  for (const OptionField& field : group.fields) EXPECT_FALSE(field.doc.empty()) << field.name;
  options.cutter.b_short_m = -1.0;
  EXPECT_TRUE(testing::ThrowsWithMessage<InvalidArgumentError>([&] { ValidateLaserRefinementOptions(options); },
                                                               "laser.cutter_b_short_m"));
  options = LaserRefinementOptions{};
  options.region_margin_m = -0.001;
  EXPECT_TRUE(testing::ThrowsWithMessage<InvalidArgumentError>([&] { ValidateLaserRefinementOptions(options); },
                                                               "laser.region_margin_m"));
}

TEST(TriangulateStripe, MapsPixelsThroughTheVerticalPlaneAndTheDisplacement) {
  // A camera 0.15 m towards +x of the plane x = −0.5, 0.3 m up, looking at the plane's foot.
  LaserPlaneCalibration calibration;
  calibration.X_WP = VerticalPlaneFrame(-0.5);
  TsaiCamera camera = NominalCamera(SensorConstants{}, 0.006);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d eye(-0.35, 0.0, 0.3);
  const Eigen::Vector3d z = (Eigen::Vector3d(-0.5, 0.0, 0.015) - eye).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY();
  X_WC.linear() << x, z.cross(x), z;
  X_WC.translation() = eye;
  camera.SetPoseInWorld(X_WC);
  calibration.camera_P = camera;
  calibration.camera_P.SetPoseInWorld(calibration.X_WP.inverse() * X_WC);  // the camera relative to P
  const Eigen::Vector3d p_W(-0.5, 0.012, 0.021);
  const Eigen::Vector2d pixel = *camera.Project(p_W);
  const StripePeak peak{pixel.x(), pixel.y(), 200, 3};
  const std::vector<LaserPoint> points =
      TriangulateStripe(std::span(&peak, 1), calibration, Eigen::Vector3d(-0.004, 0.0, 0.0), 7);
  ASSERT_EQ(points.size(), 1U);
  EXPECT_LT((points[0].p_W - (p_W + Eigen::Vector3d(-0.004, 0.0, 0.0))).norm(), 1e-9);
  EXPECT_EQ(points[0].frame, 7);
}

/// One frame's points along y at x, one per column (column = index), z from `height(y)`; NaN heights are missing
/// columns (the stripe broke).
std::vector<LaserPoint> FramePoints(double x, double y0, double dy, int count,
                                    const std::function<double(double)>& height) {
  std::vector<LaserPoint> points;
  for (int i = 0; i < count; ++i) {
    const double y = y0 + i * dy;
    const double z = height(y);
    if (std::isnan(z)) continue;
    points.push_back(LaserPoint{Eigen::Vector3d(x, y, z), LaserPointKind::kObject, 0, static_cast<double>(i)});
  }
  return points;
}

TEST(SelectObjectPoints, RemovesTheTableAndBumpsOutsideTheSilhouetteModel) {
  // The object: a 20 mm box |y| ≤ 10 mm, 12 mm tall; a 15 mm bump at y = 20 … 25 mm, outside the model.
  const BeamModel model =
      MakeBeamModel(Eigen::AlignedBox3d(Eigen::Vector3d(-0.01, -0.01, 0.0), Eigen::Vector3d(0.01, 0.01, 0.012)), 0.001);
  std::vector<LaserPoint> points = FramePoints(0.0, -0.03, 0.0005, 121, [](double y) {
    if (std::abs(y) <= 0.00951) return 0.012;
    if (y >= 0.02 && y <= 0.025) return 0.015;
    return 0.0;
  });
  SelectObjectPoints(points, &model);
  int object = 0;
  for (const LaserPoint& point : points) {
    const bool on_object = std::abs(point.p_W.y()) <= 0.00951;
    EXPECT_EQ(point.kind == LaserPointKind::kObject, on_object) << point.p_W.transpose();
    object += on_object ? 1 : 0;
  }
  EXPECT_EQ(object, 39);
  // Without a model the height rule alone keeps the bump.
  std::vector<LaserPoint> no_model = FramePoints(0.0, 0.02, 0.0005, 5, [](double) { return 0.015; });
  SelectObjectPoints(no_model, nullptr);
  for (const LaserPoint& point : no_model) EXPECT_EQ(point.kind, LaserPointKind::kObject);
}

TEST(SelectObjectPoints, FillsABreakOfTheStripeWithUpperBounds) {
  // A nut-like top at 28 mm with a bore |y| < 7.5 mm where the stripe is missing (occluded) or on the table.
  std::vector<LaserPoint> points = FramePoints(0.0, -0.025, 0.0005, 101, [](double y) {
    if (std::abs(y) > 0.0225) return 0.0;
    if (std::abs(y) < 0.0075) return y < 0.0 ? std::nan("") : 0.0;  // left half occluded, right half the table
    return 0.028 + 0.1 * y;                                         // a slightly tilted top
  });
  SelectObjectPoints(points, nullptr);
  int upper = 0;
  for (std::size_t i = 1; i < points.size(); ++i) EXPECT_LE(points[i - 1].column_px, points[i].column_px);
  for (const LaserPoint& point : points) {
    if (point.kind != LaserPointKind::kUpperBound) continue;
    ++upper;
    EXPECT_LT(std::abs(point.p_W.y()), 0.0076);
    EXPECT_NEAR(point.p_W.z(), 0.028 + 0.1 * point.p_W.y(), 1e-9);  // linear between the two sides
  }
  EXPECT_EQ(upper, 29);  // columns 36 … 64: the bore, both halves
  // A gap wider than max_gap_m stays empty.
  std::vector<LaserPoint> wide = points;
  for (LaserPoint& p : wide) p.kind = LaserPointKind::kObject;
  wide.erase(std::remove_if(wide.begin(), wide.end(), [](const LaserPoint& p) { return std::abs(p.p_W.y()) < 0.0075; }),
             wide.end());
  ObjectSelectionOptions narrow;
  narrow.max_gap_m = 0.01;
  SelectObjectPoints(wide, nullptr, narrow);
  for (const LaserPoint& point : wide) EXPECT_NE(point.kind, LaserPointKind::kUpperBound);
}

TEST(SelectObjectPoints, BridgesTheObjectsShadowToTheTableOnTheShadowRay) {
  // A 20 mm top over |y| ≤ 10 mm; the stripe is missing (the laser shadow) for 10 < y < 13 mm, then the table.
  std::vector<LaserPoint> points = FramePoints(0.0, -0.005, 0.0005, 41, [](double y) {
    if (y <= 0.01) return 0.02;
    return y < 0.013 ? std::nan("") : 0.0;
  });
  SelectObjectPoints(points, nullptr);
  int bridged = 0;
  for (const LaserPoint& point : points) {
    if (point.kind != LaserPointKind::kUpperBound) continue;
    ++bridged;
    EXPECT_GT(point.p_W.y(), 0.01);
    EXPECT_NEAR(point.p_W.z(), 0.02 * (0.013 - point.p_W.y()) / 0.003, 1e-9);  // on the line edge → first table point
  }
  EXPECT_EQ(bridged, 5);
  ObjectSelectionOptions thesis;
  thesis.fill_object_edges = false;
  std::vector<LaserPoint> again = FramePoints(0.0, -0.005, 0.0005, 41, [](double y) {
    if (y <= 0.01) return 0.02;
    return y < 0.013 ? std::nan("") : 0.0;
  });
  SelectObjectPoints(again, nullptr, thesis);
  for (const LaserPoint& point : again) EXPECT_NE(point.kind, LaserPointKind::kUpperBound);
}

/// A box model 40 × 30 mm, 40 mm tall, whose true object is the box up to 20 mm with a "hat" above it; laser points
/// on the true top (z = top(x, y)) every `step` in x and y over the footprint.
struct HatCase {
  BeamModel model = MakeBeamModel(
      Eigen::AlignedBox3d(Eigen::Vector3d(-0.02, -0.015, 0.0), Eigen::Vector3d(0.02, 0.015, 0.04)), 0.001);
  std::vector<LaserPoint> points;
  explicit HatCase(const std::function<double(double, double)>& top, double x_max = 0.02) {
    for (double x = -0.0199; x < x_max; x += 0.001) {
      for (double y = -0.0149; y < 0.015; y += 0.0005) {
        points.push_back(LaserPoint{Eigen::Vector3d(x, y, top(x, y)), LaserPointKind::kObject, 0, 0.0});
      }
    }
  }
};

/// The largest height of the model's end points above `top` (how much excess is left) and the most the true top
/// pokes out of the model's top (over the X stack's columns). [m]
double MaxExcess(const BeamModel& model, const std::function<double(double, double)>& top) {
  double worst = -1.0;
  const PointCloud cloud = model.EndPoints();
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    const Eigen::Vector3d p = cloud.points.col(i);
    worst = std::max(worst, p.z() - top(p.x(), p.y()));
  }
  return worst;
}

TEST(CutWithLaser, TheHeightMapCutsTheHatOffAFlatTop) {
  const auto top = [](double, double) { return 0.0205; };
  HatCase c(top);
  const double before = c.model.Volume();
  const CookieCutterDiagnostics d = CutWithLaser(c.model, c.points);
  EXPECT_NEAR(d.volume_before_m3, before, 1e-15);
  EXPECT_NEAR(d.volume_after_m3, 0.04 * 0.03 * 0.021, 0.04 * 0.03 * 0.0005);  // beams centred up to z = 20.5 mm
  EXPECT_LE(MaxExcess(c.model, top), 1e-9);
  EXPECT_GT(d.beams_removed, 0U);
  EXPECT_EQ(d.beams_shortened, 0U);  // a flat top: every beam above it is above it all along
  EXPECT_EQ(c.model.along_x.beams[c.model.along_x.Index(5, 15)].Length(), 0.04);  // z = 15.5 mm: untouched
}

/// Whether every true surface point of the box under `top` (its top and its four sides, every 0.5 mm) lies within
/// `margin` of the model. [m]
bool TrueSurfaceInside(const BeamModel& model, const std::function<double(double, double)>& top, double margin) {
  bool inside = true;
  for (double x = -0.0195; x < 0.02; x += 0.0005) {
    for (double y = -0.0145; y < 0.015; y += 0.0005) {
      const double t = top(x, y);
      const bool side = std::abs(x) > 0.019 || std::abs(y) > 0.014;
      for (double z = side ? 0.0005 : t; z <= t; z += 0.0005) {
        if (!InsideBeamModel(model, Eigen::Vector3d(x, y, z), margin)) inside = false;
      }
    }
  }
  return inside;
}

TEST(CutWithLaser, BothFormsOnADiagonallyTiltedTopTheHeightMapIsTighter) {
  // The true top rises by 0.3 along x and along y: 9.5 mm at one corner, 30.5 mm at the other.
  const auto top = [](double x, double y) { return 0.02 + 0.3 * x + 0.3 * y; };
  HatCase height_map(top);
  HatCase projections(top);
  CookieCutterOptions thesis;
  thesis.form = CookieCutterForm::kProjections;
  const CookieCutterDiagnostics h = CutWithLaser(height_map.model, height_map.points);
  const CookieCutterDiagnostics p = CutWithLaser(projections.model, projections.points, thesis);
  const double true_volume = 0.04 * 0.03 * 0.02;
  std::printf("diagonal top: true %.2f cm³, height map %.2f cm³ (excess ≤ %.2f mm), projections %.2f cm³ (≤ %.2f mm)\n",
              1e6 * true_volume, 1e6 * h.volume_after_m3, 1e3 * MaxExcess(height_map.model, top),
              1e6 * p.volume_after_m3, 1e3 * MaxExcess(projections.model, top));
  EXPECT_GT(h.beams_shortened, 0U);
  EXPECT_LT(h.volume_after_m3, p.volume_after_m3);
  EXPECT_LT(std::abs(h.volume_after_m3 - true_volume), 0.04 * true_volume);
  EXPECT_GT(p.volume_after_m3, 1.05 * true_volume);  // the envelopes leave a wedge over the lower corner
  EXPECT_LT(MaxExcess(height_map.model, top), 0.001);
  EXPECT_GT(MaxExcess(projections.model, top), 0.004);
  // Neither cuts into the true object by more than b_short + a pitch.
  EXPECT_TRUE(TrueSurfaceInside(height_map.model, top, 0.00025 + 0.001));
  EXPECT_TRUE(TrueSurfaceInside(projections.model, top, 0.00025 + 0.001));
}

TEST(CutWithLaser, DoesNotCutWhereTheLaserHasNoData) {
  // The scan covers x < 0 only: the hat over x > 0 stays.
  const auto top = [](double, double) { return 0.0205; };
  HatCase c(top, 0.0);
  const CookieCutterDiagnostics d = CutWithLaser(c.model, c.points);
  EXPECT_GT(d.ends_without_data, 0U);
  const BeamStack& x = c.model.along_x;
  const Beam& high = x.beams[x.Index(15, 35)];  // y = 0, z = 35.5 mm: above the top
  ASSERT_TRUE(high.exists);
  EXPECT_NEAR(high.hi, 0.02, 1e-12);  // the unscanned end is untouched
  EXPECT_GT(high.lo, -0.0015);        // the scanned end is cut back to about the scan's end (x = 0, filled + 1 cell)
  // Table points cut by default, and not in the thesis's exact procedure.
  HatCase table(top);
  for (LaserPoint& p : table.points) p.kind = LaserPointKind::kTable;
  HatCase table_copy = table;
  CookieCutterOptions without_table;
  without_table.cut_with_table_points = false;
  EXPECT_EQ(CutWithLaser(table.model, table.points, without_table).beams_removed, 0U);
  EXPECT_GT(CutWithLaser(table_copy.model, table_copy.points).beams_removed, 0U);
}

TEST(MeasureLaserScan, CountsEveryFramesPointsByKind) {
  // Two synthetic frames through a calibration whose plane is the image: each column's peak row maps to a height.
  LaserScan scan;
  scan.calibration.X_WP = VerticalPlaneFrame(0.0);
  TsaiCamera camera = NominalCamera(SensorConstants{}, 0.006);
  Eigen::Isometry3d X_PC = Eigen::Isometry3d::Identity();
  X_PC.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // looking along −z_P
  X_PC.translation() = Eigen::Vector3d(0.0, 0.02, 0.3);
  camera.SetPoseInWorld(X_PC);
  scan.calibration.camera_P = camera;
  for (int k = 0; k < 2; ++k) {
    LaserFrame frame;
    frame.image = GaussianLineImage(
        648, 488, 1.2, 200.0, 5, 1.0, [](int) { return 200.0; }, 3 + k);
    frame.displacement_W = Eigen::Vector3d(-0.001 * k, 0.0, 0.0);
    scan.frames.push_back(frame);
  }
  const LaserMeasurement m = MeasureLaserScan(scan, nullptr);
  ASSERT_EQ(m.stripe_points_per_frame.size(), 2U);
  EXPECT_EQ(m.stripe_points_per_frame[0], 648U);
  EXPECT_EQ(m.object_points + m.table_points + m.upper_bound_points, m.points.size());
  EXPECT_EQ(m.points.size(), 2U * 648U);
  EXPECT_NEAR(m.points.back().p_W.x(), -0.001, 1e-12);
  EXPECT_EQ(LaserModelCloud(m.points).size(), m.object_points + m.upper_bound_points);
  // Regions, one per frame: frame 1's empty; any other count is refused.
  const std::vector<StripeRegion> regions = {StripeRegion{100, 200, 150, 250}, StripeRegion{0, 0, 0, 0}};
  const LaserMeasurement r = MeasureLaserScan(scan, nullptr, {}, regions);
  EXPECT_EQ(r.stripe_points_per_frame[0], 100U);
  EXPECT_EQ(r.stripe_points_per_frame[1], 0U);
  EXPECT_TRUE(testing::ThrowsWithMessage<InvalidArgumentError>(
      [&] { (void)MeasureLaserScan(scan, nullptr, {}, std::span(regions).first(1)); }, "1 stripe regions for 2"));
}

}  // namespace
}  // namespace grasp

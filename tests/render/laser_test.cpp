// The line laser (§3.1, §5.3): the stripe against the analytic plane–box intersection, its colour on the black
// cloth, its breaks behind occluders (Figure 5-10), surfaces hidden from the camera, and no aliasing of a thin line.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/render/renderer.hpp"
#include "render_test_util.hpp"

using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

using testing::CentredBoxMesh;
using testing::LookAtCamera;
using testing::Pose;
using testing::Redness;

constexpr double kPlaneX = -0.55;                         // the laser plane x_w = kPlaneX (§5.3.2: parallel to y_w)
constexpr double kEmitterZ = 0.35;                        // the emitter above the table [m]
const Eigen::Vector3d kBlockHalf(0.0425, 0.0285, 0.020);  // the thesis block on the table, centred at (−0.545, 0)

/// The vertical laser sheet x_w = kPlaneX, fanning down from (kPlaneX, 0, kEmitterZ): x_L down, y_L = y_w, z_L = x_w.
LaserSheet VerticalLaser(double line_width_m = 0.001) {
  LaserSheet laser;
  Eigen::Matrix3d R;
  R << Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 0, 0);
  laser.X_WL = Pose({kPlaneX, 0.0, kEmitterZ}, R);
  laser.line_width_m = line_width_m;
  return laser;
}

/// The camera 0.1 m to the +x side of the plane, so that heights shift the stripe sideways; image rows run along
/// −y_w and columns along about +x_w, so the stripe crosses every row once.
TsaiCamera SideCamera() { return LookAtCamera({-0.45, 0.0, 0.30}, {kPlaneX, 0.0, 0.0}, 6e-3, 1500.0); }

/// The analytic stripe point (kPlaneX, y, z) whose projection lies on image row `row`, found by bisection over y
/// (the projected row decreases monotonically with y here), and its projected column; nullopt outside [y_lo, y_hi].
std::optional<std::pair<double, double>> StripeAtRow(const TsaiCamera& camera, double z, double y_lo, double y_hi,
                                                     double row) {
  const auto row_of = [&](double y) { return camera.Project({kPlaneX, y, z})->y(); };
  if (!(row <= row_of(y_lo) && row >= row_of(y_hi))) return std::nullopt;
  double a = y_lo, b = y_hi;
  for (int i = 0; i < 80; ++i) {
    const double m = 0.5 * (a + b);
    (row_of(m) > row ? a : b) = m;
  }
  const double y = 0.5 * (a + b);
  return std::make_pair(y, camera.Project({kPlaneX, y, z})->x());
}

/// The redness-weighted centroid of a row's pixels within ±half_window of a column, and the largest redness there.
std::pair<double, int> RowCentroid(const Image& image, int row, double column, int half_window = 8) {
  double sw = 0.0, sx = 0.0;
  int peak = 0;
  const int c = static_cast<int>(std::lround(column));
  for (int x = std::max(0, c - half_window); x <= std::min(image.width - 1, c + half_window); ++x) {
    const int w = Redness(image, x, row);
    sw += w;
    sx += w * static_cast<double>(x);
    peak = std::max(peak, w);
  }
  return {sw > 0.0 ? sx / sw : std::nan(""), peak};
}

TEST(RenderLaser, StripeFollowsTheAnalyticPlaneBoxIntersection) {
  RenderScene scene;
  scene.meshes.push_back(
      {"block", CentredBoxMesh(kBlockHalf), Pose({-0.545, 0.0, kBlockHalf.z()}), {0.7, 0.7, 0.65}, {}});
  const Renderer renderer(scene);
  const TsaiCamera camera = SideCamera();
  const LaserSheet laser = VerticalLaser();
  const Image image = renderer.Render(camera, RingLight(camera), &laser);
  testing::MaybeWriteImage(image, "laser_block_black_cloth");

  // Where the stripe must be: on the block's top (z = 40 mm) and on the table beyond the block's laser shadow
  // (|y| < 32 mm) and beyond where the block hides the table from the camera (|y| < 33 mm), each 6 mm or more
  // from those breaks so that no pixel straddles one.
  struct Span {
    double z, y_lo, y_hi;
    std::int32_t label;
  };
  const Span spans[] = {{2 * kBlockHalf.z(), -0.022, 0.022, MeshLabel(0)},
                        {0.0, 0.045, 0.15, kLabelTable},
                        {0.0, -0.15, -0.045, kLabelTable}};
  // Half a pixel: a stripe drawn one row or column off (a wrong ray or plane) moves the centroid by a whole pixel,
  // while sampling the 2.7 px wide (FWHM) stripe at pixel centres and rounding it to 8 bits moves it by less.
  constexpr double kCentroidTolerancePx = 0.5;
  int rows_checked = 0;
  double worst_px = 0.0;
  for (const Span& span : spans) {
    for (int row = 0; row < image.height; ++row) {
      const auto expected = StripeAtRow(camera, span.z, span.y_lo, span.y_hi, row);
      if (!expected) continue;
      const auto hit = renderer.CastRay(camera.PixelRay({expected->second, static_cast<double>(row)}));
      ASSERT_TRUE(hit.has_value());
      ASSERT_EQ(hit->label, span.label) << "row " << row;  // the camera sees the surface the stripe is on
      const auto [centroid, peak] = RowCentroid(image, row, expected->second);
      ASSERT_GT(peak, 60) << "no stripe in row " << row;
      worst_px = std::max(worst_px, std::abs(centroid - expected->second));
      EXPECT_NEAR(centroid, expected->second, kCentroidTolerancePx) << "row " << row << " z " << span.z;
      ++rows_checked;
      if (span.label == kLabelTable) {
        // Clearly red on the black cloth: R high, G and B low (the laser floor, §5.3.2's red-channel threshold).
        const int x = static_cast<int>(std::lround(expected->second));
        int best = x;
        for (int dx = -2; dx <= 2; ++dx) best = Redness(image, x + dx, row) > Redness(image, best, row) ? x + dx : best;
        EXPECT_GE(image.At(best, row, 0), 120) << "row " << row;
        EXPECT_GE(Redness(image, best, row), 100) << "row " << row;
      }
    }
  }
  EXPECT_GT(rows_checked, 150);
  RecordProperty("worst_stripe_centroid_error_px", std::to_string(worst_px));
  RecordProperty("stripe_rows_checked", std::to_string(rows_checked));
}

TEST(RenderLaser, StripeBreaksBehindAnOccluderAndReturnsBeyondIt) {
  // A box floating in the laser plane between the emitter and the table, y in [25, 30] mm, z in [150, 200] mm: its
  // laser shadow on the table spans y in [25·0.35/0.20, 30·0.35/0.15] = [43.75, 70] mm.
  RenderScene scene;
  scene.meshes.push_back(
      {"occluder", CentredBoxMesh({0.01, 0.0025, 0.025}), Pose({kPlaneX, 0.0275, 0.175}), {0.7, 0.7, 0.7}, {}});
  const Renderer renderer(scene);
  const TsaiCamera camera = SideCamera();
  const LaserSheet laser = VerticalLaser();
  const Image image = renderer.Render(camera, RingLight(camera), &laser);
  testing::MaybeWriteImage(image, "laser_occluder_break");
  int dark = 0, bright = 0;
  for (int row = 0; row < image.height; ++row) {
    const auto expected = StripeAtRow(camera, 0.0, 0.0, 0.095, row);
    if (!expected) continue;
    const double y = expected->first;
    const auto hit = renderer.CastRay(camera.PixelRay({expected->second, static_cast<double>(row)}));
    ASSERT_TRUE(hit.has_value());
    ASSERT_EQ(hit->label, kLabelTable) << "row " << row;  // the camera sees the table all along
    const int peak = RowCentroid(image, row, expected->second).second;
    if (y > 0.05 && y < 0.064) {  // inside the shadow, 6 mm from its ends
      EXPECT_LT(peak, 5) << "stripe in the shadow at y = " << y;
      ++dark;
    } else if ((y > 0.0 && y < 0.037) || (y > 0.077 && y < 0.095)) {
      EXPECT_GT(peak, 100) << "no stripe at y = " << y;
      ++bright;
    }
  }
  EXPECT_GT(dark, 20);
  EXPECT_GT(bright, 40);
}

TEST(RenderLaser, SurfaceLitByTheLaserButHiddenFromTheCameraShowsNoStripe) {
  // A plate between the camera and the table, clear of the laser plane: the table stripe behind it is lit, unseen.
  RenderScene scene;
  // The plate spans x in [−0.52, −0.48] (clear of the plane x = −0.55), y in [−0.06, −0.02], z = 0.1: from the
  // camera it covers the table stripe for y in about [−0.09, −0.03].
  scene.meshes.push_back(
      {"plate", CentredBoxMesh({0.02, 0.02, 0.001}), Pose({-0.50, -0.04, 0.10}), {0.7, 0.7, 0.7}, {}});
  const Renderer renderer(scene);
  const TsaiCamera camera = SideCamera();
  const LaserSheet laser = VerticalLaser();
  const Image image = renderer.Render(camera, RingLight(camera), &laser);
  int hidden = 0;
  for (int row = 0; row < image.height; ++row) {
    const auto expected = StripeAtRow(camera, 0.0, -0.085, -0.035, row);
    if (!expected) continue;
    const auto hit = renderer.CastRay(camera.PixelRay({expected->second, static_cast<double>(row)}));
    ASSERT_TRUE(hit.has_value());
    if (hit->label != MeshLabel(0)) continue;  // only where the plate hides the stripe
    EXPECT_LT(RowCentroid(image, row, expected->second).second, 5) << "row " << row;
    ++hidden;
  }
  EXPECT_GT(hidden, 20);
  // The laser does reach there: without the plate the same rows show the stripe.
  RenderScene open;
  const Image bare = Renderer(open).Render(camera, RingLight(camera), &laser);
  int shown = 0;
  for (int row = 0; row < image.height; ++row) {
    const auto expected = StripeAtRow(camera, 0.0, -0.085, -0.035, row);
    if (expected && RowCentroid(bare, row, expected->second).second > 100) ++shown;
  }
  EXPECT_GT(shown, 20);
}

TEST(RenderLaser, ThinLineAtGrazingViewDoesNotAlias) {
  // A 0.2 mm line seen at ~14° above the table: the pixel footprint across the line is ~1.5 mm, seven times the
  // line. Point sampling would miss it in most columns; the footprint-averaged profile keeps its energy. Reference:
  // the same image with 8 × 8 samples per pixel (each with its own, 8 times smaller, footprint).
  RenderScene scene;
  const Renderer renderer(scene);
  // Rows 200 … 279 of the frame hold the stripe (it crosses the image centre); the 8 × 8 reference is 64 frames' work.
  const TsaiCamera camera = testing::CropCamera(
      LookAtCamera({-0.26, 0.0, 0.075}, {kPlaneX, 0.0, 0.0}, 6e-3, 1500.0, Eigen::Vector3d::UnitY()), 0, 200, 648, 80);
  const LaserSheet laser = VerticalLaser(0.0002);
  RenderOptions options;
  options.ambient = 0.0;
  const Image one = renderer.Render(camera, {}, &laser, options);
  testing::MaybeWriteImage(one, "laser_thin_grazing_1spp");
  options.samples_per_axis = 8;
  const Image reference = renderer.Render(camera, {}, &laser, options);
  // Per image column (the stripe runs along the columns), the total redness must agree with the reference.
  int columns = 0, worst_column = -1;
  double worst = 0.0;
  for (int x = 20; x < one.width - 20; ++x) {
    double e1 = 0.0, e8 = 0.0;
    for (int y = 0; y < one.height; ++y) {
      e1 += Redness(one, x, y);
      e8 += Redness(reference, x, y);
    }
    if (e8 < 30.0) continue;  // outside the fan or off the table
    ++columns;
    const double error = std::abs(e1 / e8 - 1.0);
    if (error > worst) {
      worst = error;
      worst_column = x;
    }
  }
  EXPECT_GT(columns, 400);
  // The footprint box tiles, so the stripe's energy per column is kept whatever the line's phase within the
  // pixels; what remains is the rounding of the few dim pixels per column (±0.5 each) — 10 % bounds it.
  constexpr double kEnergyTolerance = 0.10;
  EXPECT_LT(worst, kEnergyTolerance) << "column " << worst_column;
}

TEST(RenderLaser, BadSheetThrowsNamingTheField) {
  const Renderer renderer{RenderScene{}};
  const TsaiCamera camera = SideCamera();
  const auto expect_throw = [&](LaserSheet laser, const std::string& field) {
    EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { (void)renderer.Render(camera, {}, &laser); }, field));
  };
  LaserSheet laser = VerticalLaser();
  laser.line_width_m = 0.0;
  expect_throw(laser, "laser.line_width_m");
  laser = VerticalLaser();
  laser.direction_L = {0, 0, 1};
  expect_throw(laser, "laser.direction_L");
  laser = VerticalLaser();
  laser.fan_half_angle_rad = 2.0;
  expect_throw(laser, "laser.fan_half_angle_rad");
  laser = VerticalLaser();
  laser.X_WL.matrix()(0, 0) = NAN;
  expect_throw(laser, "laser.X_WL");
  laser = VerticalLaser();
  laser.intensity = -1.0;
  expect_throw(laser, "laser.intensity");
}

}  // namespace
}  // namespace grasp

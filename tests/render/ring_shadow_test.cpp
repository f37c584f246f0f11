// Interleaved ring-light shadows (RenderOptions::interleaved_shadow_radius_m, docs/render.md "Shadows") against the
// exact model, a shadow ray per LED: the workcell frame of bench_render, a floating plate's shadow fringes, and the
// lights that must stay exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>
#include <vector>

#include "grasp/core/random.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/render/renderer.hpp"
#include "render_test_util.hpp"

namespace grasp {
namespace {

using testing::CentredBoxMesh;
using testing::LookAtCamera;
using testing::Pose;

/// Per pixel, the largest absolute difference over the three channels. [grey levels]
std::vector<int> PixelDifferences(const Image& a, const Image& b) {
  std::vector<int> diff(static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height), 0);
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int{a.At(x, y, c)} - int{b.At(x, y, c)}));
      diff[static_cast<std::size_t>(y * a.width + x)] = d;
    }
  }
  return diff;
}

struct DifferenceStats {
  int max = 0;
  double mean = 0.0;
  double fraction_over_2 = 0.0;  ///< of all pixels, those differing by more than 2 grey levels
};

DifferenceStats Stats(const std::vector<int>& diff) {
  DifferenceStats s;
  long sum = 0, over = 0;
  for (const int d : diff) {
    s.max = std::max(s.max, d);
    sum += d;
    over += d > 2;
  }
  s.mean = static_cast<double>(sum) / static_cast<double>(diff.size());
  s.fraction_over_2 = static_cast<double>(over) / static_cast<double>(diff.size());
  return s;
}

/// The difference image for looking at it: grey = 8 × the difference, clipped at 255 (so 1 level shows as 8).
Image DifferenceImage(const std::vector<int>& diff, int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  image.channels = 3;
  image.data.resize(diff.size() * 3);
  for (std::size_t i = 0; i < diff.size(); ++i) {
    const auto v = static_cast<std::uint8_t>(std::min(255, 8 * diff[i]));
    image.data[3 * i] = image.data[3 * i + 1] = image.data[3 * i + 2] = v;
  }
  return image;
}

/// Pixels within `reach` px along their row of a pixel where `affected` is set.
std::vector<bool> WidenAlongRows(const std::vector<bool>& affected, int width, int height, int reach) {
  std::vector<bool> near(affected.size(), false);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (!affected[static_cast<std::size_t>(y * width + x)]) continue;
      for (int u = std::max(0, x - reach); u <= std::min(width - 1, x + reach); ++u) {
        near[static_cast<std::size_t>(y * width + u)] = true;
      }
    }
  }
  return near;
}

/// bench_render's scene and view: the thesis block on grasp::sim's default playfield (9 × 12 bumps of 15 mm), the
/// §5.2.2 slanted view 0.30 m from the block at 30° off vertical, f = 6 mm, κ1 = 1500 /m².
RenderScene WorkcellScene() {
  RenderScene scene;
  const ObjectModel block = MakeThesisObject(ThesisObject::kRectangularBlock);
  scene.meshes.push_back({"block", block.mesh, Pose({-0.545, 0.0, 0.012}, testing::RotZ(0.4)), {0.7, 0.7, 0.65}, {}});
  Rng rng(31);
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 12; ++j) {
      const double protrusion = rng.Uniform(0.006, 0.022);
      scene.spheres.push_back({"bump",
                               {-0.545 - 0.16 + 0.02 + 0.04 * i + rng.Uniform(-0.005, 0.005),
                                -0.22 + 0.02 + 0.04 * j + rng.Uniform(-0.005, 0.005), protrusion - 0.015},
                               0.015,
                               {0.35, 0.35, 0.35}});
    }
  }
  return scene;
}

TsaiCamera SlantedCamera() {
  TsaiCamera camera = NominalCamera(Dragonfly2Icx424Sensor(), 6e-3);
  camera.kappa1_per_m2 = 1500.0;
  const Eigen::Vector3d target(-0.545, 0.0, 0.02);
  const double a = std::numbers::pi / 6.0;
  const Eigen::Vector3d eye = target + 0.30 * Eigen::Vector3d(0.0, -std::sin(a), std::cos(a));
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << x, z.cross(x), z;
  X_WC.translation() = eye;
  camera.SetPoseInWorld(X_WC);
  return camera;
}

/// Borrowed visibility comes from at most lights − 1 = 3 lanes away along the row.
constexpr int kBorrowReachPx = 3;

TEST(RenderRingShadows, InterleavedAgreesWithPerLedShadowsOnTheWorkcellFrame) {
  const Renderer renderer(WorkcellScene());
  const TsaiCamera camera = SlantedCamera();
  const std::vector<PointLight> lights = RingLight(camera);
  RenderOptions exact_options;
  exact_options.interleaved_shadow_radius_m = 0.0;
  RenderOptions unshadowed_options;
  unshadowed_options.shadows = false;
  const bool write = std::getenv("GRASP_RENDER_IMAGE_DIR") != nullptr;
  for (const int samples : {1, 2}) {
    if (samples == 2 && !write) continue;  // the figures of docs/render.md; the assertions need only 1 spp
    SCOPED_TRACE(samples);
    RenderOptions options;  // the default: interleaved
    options.samples_per_axis = exact_options.samples_per_axis = unshadowed_options.samples_per_axis = samples;
    const Image interleaved = renderer.Render(camera, lights, nullptr, options);
    const Image exact = renderer.Render(camera, lights, nullptr, exact_options);
    const Image unshadowed = renderer.Render(camera, lights, nullptr, unshadowed_options);
    const std::vector<int> diff = PixelDifferences(interleaved, exact);
    const DifferenceStats stats = Stats(diff);
    const DifferenceStats shadow_stats = Stats(PixelDifferences(unshadowed, exact));
    const std::string suffix = samples == 1 ? "_1spp" : "_2spp";
    testing::MaybeWriteImage(interleaved, "ring_shadows_interleaved" + suffix);
    testing::MaybeWriteImage(exact, "ring_shadows_exact" + suffix);
    testing::MaybeWriteImage(DifferenceImage(diff, exact.width, exact.height), "ring_shadows_difference_x8" + suffix);
    if (write) {
      const std::vector<std::int32_t> labels = renderer.Labels(camera);
      int on_block = 0, on_table = 0, on_spheres = 0;
      for (std::size_t i = 0; i < diff.size(); ++i) {
        if (diff[i] <= 2) continue;
        on_block += labels[i] == MeshLabel(0);
        on_table += labels[i] == kLabelTable;
        on_spheres += labels[i] > MeshLabel(0);
      }
      std::cout << "pixels > 2 levels off, at the pixel centre: block " << on_block << ", table " << on_table
                << ", bumps " << on_spheres << "\n";
      std::cout << samples << " spp: interleaved vs exact: max " << stats.max << ", mean " << stats.mean
                << ", > 2 levels " << 100.0 * stats.fraction_over_2 << " %; unshadowed vs exact: max "
                << shadow_stats.max << ", mean " << shadow_stats.mean << ", > 2 levels "
                << 100.0 * shadow_stats.fraction_over_2 << " %\n";
    }
    // The shadows are there to be matched: without them, more of the frame differs.
    EXPECT_GT(shadow_stats.fraction_over_2, 0.01);
    // Measured: 1 spp max 38, mean 0.019, 0.13 % of the pixels > 2 levels; 2 spp max 11, mean 0.019, 0.17 %
    // (without shadows: 1.1 % and 1.2 % > 2 levels, mean 0.15).
    EXPECT_LT(stats.fraction_over_2, 0.003);
    EXPECT_LT(stats.mean, 0.04);

    // Where no pixel within 3 px along the row is shaded differently by the exact model than without shadows (no
    // LED blocked there, to 8 bits), the images are equal to the byte at 1 spp; at 2 × 2 spp a pixel can hide a
    // blocked LED in one of its samples by rounding, so within 1 level (measured: 11 pixels of 286,766 differ, by 1).
    // Within that reach the differences are the borrowed visibilities at shadow edges.
    std::vector<bool> affected(diff.size());
    const std::vector<int> shadow_diff = PixelDifferences(unshadowed, exact);
    for (std::size_t i = 0; i < diff.size(); ++i) affected[i] = shadow_diff[i] > 0;
    const std::vector<bool> near = WidenAlongRows(affected, exact.width, exact.height, kBorrowReachPx);
    int far_pixels = 0, far_different = 0, far_max = 0;
    for (std::size_t i = 0; i < diff.size(); ++i) {
      if (near[i]) continue;
      ++far_pixels;
      far_different += diff[i] != 0;
      far_max = std::max(far_max, diff[i]);
    }
    if (write) {
      std::cout << "far from shadows: " << far_pixels << " pixels, " << far_different << " differ, max " << far_max
                << "\n";
    }
    EXPECT_GT(far_pixels, exact.width * exact.height / 2);
    EXPECT_LE(far_max, samples == 1 ? 0 : 1);
  }
}

TEST(RenderRingShadows, FloatingPlateCastsTheSameFringesAsPerLedShadows) {
  // A small plate 0.1 m above a grey table, the camera 0.3 m up looking down: each LED's shadow of the plate falls
  // 15 mm (on the table) from the part of the table the plate hides from the camera, towards the opposite side of
  // the ring, so a fringe of partial shadow (one or two of the four LEDs blocked) rings the plate's silhouette.
  RenderScene scene;
  scene.table_albedo = Rgb::Constant(0.6);
  const Eigen::Vector3d p_W(-0.545, 0.0, 0.0);
  scene.meshes.push_back({"plate",
                          CentredBoxMesh({0.008, 0.006, 0.001}),
                          Pose(p_W + Eigen::Vector3d(0.04, 0.02, 0.1)),
                          {0.5, 0.5, 0.5},
                          {}});
  const Renderer renderer(scene);
  const TsaiCamera camera = LookAtCamera(p_W + Eigen::Vector3d(0.0, 0.0, 0.3), p_W);
  const std::vector<PointLight> lights = RingLight(camera);
  RenderOptions exact_options;
  exact_options.interleaved_shadow_radius_m = 0.0;
  RenderOptions unshadowed_options;
  unshadowed_options.shadows = false;
  const Image interleaved = renderer.Render(camera, lights);
  const Image exact = renderer.Render(camera, lights, nullptr, exact_options);
  const Image unshadowed = renderer.Render(camera, lights, nullptr, unshadowed_options);
  testing::MaybeWriteImage(interleaved, "ring_shadows_plate_interleaved");
  testing::MaybeWriteImage(exact, "ring_shadows_plate_exact");
  const std::vector<std::int32_t> labels = renderer.Labels(camera);

  // The total shadow (the light the fringes lack) over the table, and per pixel inside the fringes.
  const int w = exact.width;
  double deficit_exact = 0.0, deficit_interleaved = 0.0;
  int fringe_pixels = 0, interior_pixels = 0, interior_different = 0;
  for (int y = 0; y < exact.height; ++y) {
    for (int x = 0; x < w; ++x) {
      if (labels[static_cast<std::size_t>(y * w + x)] != kLabelTable) continue;
      const int lit = unshadowed.At(x, y, 0);
      deficit_exact += lit - exact.At(x, y, 0);
      deficit_interleaved += lit - interleaved.At(x, y, 0);
      if (exact.At(x, y, 0) + 2 >= lit) continue;
      ++fringe_pixels;
      // Inside a fringe: the exact shading is the same (±1) over the pixel's 3 px along the row either way, so every
      // LED's visibility is too, and the borrowed visibility is the pixel's own.
      if (x < kBorrowReachPx || x + kBorrowReachPx >= w) continue;
      bool uniform = true;
      for (int u = x - kBorrowReachPx; u <= x + kBorrowReachPx && uniform; ++u) {
        uniform = labels[static_cast<std::size_t>(y * w + u)] == kLabelTable &&
                  std::abs(int{exact.At(u, y, 0)} - int{exact.At(x, y, 0)}) <= 1;
      }
      if (!uniform) continue;
      ++interior_pixels;
      interior_different += std::abs(int{interleaved.At(x, y, 0)} - int{exact.At(x, y, 0)}) > 1;
    }
  }
  // One LED of four blocked takes a quarter of the direct light: 0.6 · 0.667/4 · 255 ≈ 25 levels.
  ASSERT_GT(fringe_pixels, 1000);
  ASSERT_GT(interior_pixels, fringe_pixels / 2);
  EXPECT_EQ(interior_different, 0);
  // The interleaved shadow has the exact one's energy: edges move by up to 3 px either way, and cancel on average.
  ASSERT_GT(deficit_exact, 1000.0 * 25.0);
  EXPECT_NEAR(deficit_interleaved / deficit_exact, 1.0, 0.02);
}

TEST(RenderRingShadows, SpreadOrManyLightsKeepAShadowRayEach) {
  // Interleaving needs 2 … 8 lights within interleaved_shadow_radius_m of their centroid: the pose camera's
  // halogens (metres apart) and a 30-LED ring render as with the exact model; a ring of 0.03 m under a radius of
  // 0.02 m too.
  RenderScene scene;
  scene.table_albedo = Rgb::Constant(0.6);
  const Eigen::Vector3d p_W(-0.545, 0.0, 0.0);
  scene.meshes.push_back({"plate",
                          CentredBoxMesh({0.008, 0.006, 0.001}),
                          Pose(p_W + Eigen::Vector3d(0.04, 0.02, 0.1)),
                          {0.5, 0.5, 0.5},
                          {}});
  const Renderer renderer(scene);
  const TsaiCamera camera = LookAtCamera(p_W + Eigen::Vector3d(0.0, 0.0, 0.3), p_W);
  RenderOptions exact_options;
  exact_options.interleaved_shadow_radius_m = 0.0;
  const auto halogens = PoseCameraLights(p_W + Eigen::Vector3d(0.3, 0.0, 0.5), p_W + Eigen::Vector3d(-0.3, 0.1, 0.4));
  EXPECT_EQ(renderer.Render(camera, halogens).data, renderer.Render(camera, halogens, nullptr, exact_options).data);
  RingLightOptions thirty;
  thirty.leds = 30;
  const auto ring30 = RingLight(camera, Rgb::Constant(kRingLightIntensity), thirty);
  EXPECT_EQ(renderer.Render(camera, ring30).data, renderer.Render(camera, ring30, nullptr, exact_options).data);
  const auto ring = RingLight(camera);
  RenderOptions small_radius;
  small_radius.interleaved_shadow_radius_m = 0.02;
  const Image exact = renderer.Render(camera, ring, nullptr, exact_options);
  EXPECT_EQ(renderer.Render(camera, ring, nullptr, small_radius).data, exact.data);
  EXPECT_NE(renderer.Render(camera, ring).data, exact.data);  // the default interleaves the ring: fringes move
}

}  // namespace
}  // namespace grasp

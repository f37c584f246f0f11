// Determinism (seeded noise, thread counts) and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/render/renderer.hpp"
#include "render_test_util.hpp"

using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

using testing::LookAtCamera;
using testing::Pose;

RenderScene BlockOnPlayfield() {
  RenderScene scene;
  const ObjectModel block = MakeThesisObject(ThesisObject::kRectangularBlock);
  scene.meshes.push_back({"block", block.mesh, Pose({-0.545, 0.0, 0.01}, testing::RotZ(0.3)), {0.7, 0.7, 0.65}, {}});
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      scene.spheres.push_back({"bump", {-0.645 + 0.04 * i, -0.1 + 0.04 * j, -0.005}, 0.015, {0.4, 0.4, 0.4}});
    }
  }
  return scene;
}

TEST(RenderDeterminism, SameSeedSameBytesWhateverTheThreads) {
  const Renderer renderer(BlockOnPlayfield());
  // A 216 × 162 window around the image centre (the block's edge, bumps, the stripe): the property does not need
  // the whole frame, and the sanitizer build renders this test's five frames 20 times slower.
  const TsaiCamera camera =
      testing::CropCamera(LookAtCamera({-0.50, -0.15, 0.28}, {-0.545, 0.0, 0.0}), 216, 162, 216, 162);
  const auto lights = RingLight(camera);
  LaserSheet laser;
  Eigen::Matrix3d R;
  R << Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 0, 0);
  laser.X_WL = Pose({-0.55, 0.0, 0.3}, R);
  RenderOptions options;
  options.pixel_noise_stddev = 2.0;
  options.samples_per_axis = 2;
  options.threads = 1;
  Rng rng_a(7), rng_b(7), rng_c(7), rng_d(8);
  const Image a = renderer.Render(camera, lights, &laser, options, &rng_a);
  options.threads = 2;
  const Image b = renderer.Render(camera, lights, &laser, options, &rng_b);
  options.threads = 5;
  const Image c = renderer.Render(camera, lights, &laser, options, &rng_c);
  const Image d = renderer.Render(camera, lights, &laser, options, &rng_d);
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(a.data, c.data);
  EXPECT_NE(a.data, d.data);  // another seed, other noise
  // One 64-bit draw per frame: the callers' streams stay in step.
  Rng reference(7);
  reference.NextU64();
  EXPECT_EQ(rng_a.NextU64(), reference.NextU64());
  // Labels do not depend on threads either.
  EXPECT_EQ(renderer.Labels(camera, 1), renderer.Labels(camera, 3));
}

TEST(RenderDeterminism, PixelNoiseHasTheRequestedStandardDeviation) {
  // A uniformly lit grey scene (the table, albedo 0.5, ambient only): noise against the noise-free image.
  RenderScene scene;
  scene.table_albedo = Rgb::Constant(0.5);
  const Renderer renderer(scene);
  const TsaiCamera camera = LookAtCamera({-0.545, 0.0, 0.3}, {-0.545, 0.0, 0.0});
  RenderOptions options;
  options.ambient = 1.0;  // 127.5 grey levels: far from 0 and 255, so nothing clips
  const Image clean = renderer.Render(camera, {}, nullptr, options);
  constexpr double kSigma = 4.0;  // [grey levels]
  options.pixel_noise_stddev = kSigma;
  Rng rng(2024);
  const Image noisy = renderer.Render(camera, {}, nullptr, options, &rng);
  const double exact = 255.0 * 0.5 * options.ambient;  // the unrounded value of every sample
  ASSERT_EQ(clean.data.front(), 128);
  double sum = 0.0, sum2 = 0.0;
  for (const std::uint8_t v : noisy.data) {
    const double e = static_cast<double>(v) - exact;
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(noisy.data.size());
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  // Rounding to 8 bits adds a variance of 1/12 grey level² (0.26 % of σ = 4 in σ); 950k samples give a sampling
  // error of 0.07 %: 5 % is 19 times their sum, and still catches a σ off by √2 or by the rounding step.
  constexpr double kRelativeTolerance = 0.05;
  EXPECT_NEAR(stddev, kSigma, kRelativeTolerance * kSigma);
  EXPECT_NEAR(mean, 0.0, 0.05);  // zero-mean noise, rounding half up of a value with a random fraction
}

/// Expects fn() to throw InvalidArgumentError whose message contains `field`.
template <typename Fn>
void ExpectThrowNaming(const Fn& fn, const std::string& field) {
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { fn(); }, field));
}

TEST(RenderBadInput, ThrowsNamingTheField) {
  RenderScene scene = BlockOnPlayfield();
  scene.meshes[0].X_WM.matrix()(1, 3) = NAN;
  ExpectThrowNaming([&] { Renderer renderer(scene); }, "scene.meshes[0] 'block'.X_WM");
  scene = BlockOnPlayfield();
  scene.meshes[0].X_WM.linear() *= 1.1;  // scaled: not rigid
  ExpectThrowNaming([&] { Renderer renderer(scene); }, "scene.meshes[0] 'block'.X_WM");
  scene = BlockOnPlayfield();
  scene.meshes[0].albedo = {0.5, 1.2, 0.5};
  ExpectThrowNaming([&] { Renderer renderer(scene); }, "albedo");
  scene = BlockOnPlayfield();
  scene.spheres[3].radius_m = -0.01;
  ExpectThrowNaming([&] { Renderer renderer(scene); }, "scene.spheres[3] 'bump'.radius_m");
  scene = BlockOnPlayfield();
  scene.meshes[0].mesh_M.triangles[0][1] = 99;
  ExpectThrowNaming([&] { Renderer renderer(scene); }, "scene.meshes[0] 'block'.mesh_M");
  scene = BlockOnPlayfield();
  scene.table_max_xy_m.x() = scene.table_min_xy_m.x();
  ExpectThrowNaming([&] { Renderer renderer(scene); }, "scene.table_min_xy_m");
  scene = BlockOnPlayfield();
  DotGridCard card;
  card.grid.dot_diameter_m = 0.03;  // wider than the 20 mm spacing
  scene.cards.push_back(card);
  ExpectThrowNaming([&] { Renderer renderer(scene); }, "scene.cards[0] 'dot_grid'.grid.dot_diameter_m");

  Renderer renderer(BlockOnPlayfield());
  const TsaiCamera camera = LookAtCamera({-0.50, -0.15, 0.28}, {-0.545, 0.0, 0.0});
  const auto lights = RingLight(camera);
  RenderOptions options;
  options.pixel_noise_stddev = -1.0;
  ExpectThrowNaming([&] { (void)renderer.Render(camera, lights, nullptr, options); }, "options.pixel_noise_stddev");
  options.pixel_noise_stddev = 1.0;  // positive, but no Rng
  ExpectThrowNaming([&] { (void)renderer.Render(camera, lights, nullptr, options); }, "options.pixel_noise_stddev");
  options = {};
  options.samples_per_axis = 0;
  ExpectThrowNaming([&] { (void)renderer.Render(camera, lights, nullptr, options); }, "options.samples_per_axis");
  options = {};
  options.exposure = NAN;
  ExpectThrowNaming([&] { (void)renderer.Render(camera, lights, nullptr, options); }, "options.exposure");
  options = {};
  options.interleaved_shadow_radius_m = -0.01;
  ExpectThrowNaming([&] { (void)renderer.Render(camera, lights, nullptr, options); },
                    "options.interleaved_shadow_radius_m");
  options.interleaved_shadow_radius_m = NAN;
  ExpectThrowNaming([&] { (void)renderer.Render(camera, lights, nullptr, options); },
                    "options.interleaved_shadow_radius_m");
  options = {};
  options.threads = -2;
  ExpectThrowNaming([&] { (void)renderer.Render(camera, lights, nullptr, options); }, "options.threads");
  TsaiCamera no_size = camera;
  no_size.sensor.width_px = 0;
  ExpectThrowNaming([&] { (void)renderer.Render(no_size, lights); }, "camera.sensor.width_px");
  ExpectThrowNaming([&] { (void)renderer.Labels(no_size); }, "camera.sensor.width_px");
  TsaiCamera bad_f = camera;
  bad_f.f_m = -1.0;
  ExpectThrowNaming([&] { (void)renderer.Render(bad_f, lights); }, "camera.f_m");
  std::vector<PointLight> bad_lights = lights;
  bad_lights[2].intensity.y() = -0.1;
  ExpectThrowNaming([&] { (void)renderer.Render(camera, bad_lights); }, "lights[2].intensity");
  Eigen::Isometry3d bad_pose = Eigen::Isometry3d::Identity();
  bad_pose.translation().x() = INFINITY;
  ExpectThrowNaming([&] { renderer.SetMeshPose(0, bad_pose); }, "SetMeshPose X_WM");
  ExpectThrowNaming([&] { renderer.SetMeshPose(4, Eigen::Isometry3d::Identity()); }, "index 4");
}

}  // namespace
}  // namespace grasp

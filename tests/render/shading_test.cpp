// Shading: the Lambertian cosine law and 1/d², point-light shadows, the black cloth under the ring light.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/eigen_expect.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/render/renderer.hpp"
#include "render_test_util.hpp"

using grasp::testing::IsApprox;

namespace grasp {
namespace {

using testing::CentredBoxMesh;
using testing::LookAtCamera;
using testing::Pose;

/// A flat square plate (a thin box) of side 0.04 m whose +z face has normal n_W, centred at c_W.
RenderMesh Plate(const std::string& name, const Eigen::Vector3d& c_W, const Eigen::Vector3d& n_W, double albedo) {
  const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n_W).toRotationMatrix();
  const Eigen::Vector3d half(0.02, 0.02, 0.001);
  return {name, CentredBoxMesh(half), Pose(c_W - R * Eigen::Vector3d(0, 0, half.z()), R), Rgb::Constant(albedo), {}};
}

/// The pixel nearest the projection of p_W.
Eigen::Vector2i NearestPixel(const TsaiCamera& camera, const Eigen::Vector3d& p_W) {
  const auto px = camera.Project(p_W);
  EXPECT_TRUE(px.has_value());
  return {static_cast<int>(std::lround(px->x())), static_cast<int>(std::lround(px->y()))};
}

TEST(RenderShading, LambertCosineLawAndInverseSquare) {
  // One light; two plates at the same distance from it, one facing it, one turned 60° away.
  const Eigen::Vector3d light_W(-0.545, 0.0, 0.45);
  const double distance = 0.25;
  const Eigen::Vector3d u_a = Eigen::Vector3d(-0.35, -0.2, -1.0).normalized();
  const Eigen::Vector3d u_b = Eigen::Vector3d(0.35, -0.2, -1.0).normalized();
  const Eigen::Vector3d c_a = light_W + distance * u_a, c_b = light_W + distance * u_b;
  const Eigen::Vector3d axis = u_b.cross(Eigen::Vector3d::UnitY()).normalized();  // tilt B about an axis ⊥ u_b
  const Eigen::Vector3d n_b = Eigen::AngleAxisd(std::numbers::pi / 3.0, axis) * Eigen::Vector3d(-u_b);
  RenderScene scene;
  scene.table = false;
  constexpr double kAlbedo = 0.8;
  scene.meshes.push_back(Plate("facing", c_a, -u_a, kAlbedo));
  scene.meshes.push_back(Plate("turned", c_b, n_b, kAlbedo));
  const Renderer renderer(scene);
  const TsaiCamera camera = LookAtCamera({-0.545, -0.25, 0.40}, {-0.545, 0.0, 0.22});
  const std::vector<PointLight> lights = {{light_W, Rgb::Constant(0.06)}};
  RenderOptions options;
  options.ambient = 0.0;
  const Image image = renderer.Render(camera, lights, nullptr, options);
  testing::MaybeWriteImage(image, "shading_cosine");

  // The value at each plate's centre pixel against the analytic irradiance at the point that pixel sees.
  double values[2];
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d c = i == 0 ? c_a : c_b;
    const Eigen::Vector2i px = NearestPixel(camera, c);
    const auto hit = renderer.CastRay(camera.PixelRay(px.cast<double>()));
    ASSERT_TRUE(hit.has_value());
    ASSERT_EQ(hit->label, MeshLabel(static_cast<std::size_t>(i)));
    const Eigen::Vector3d l = light_W - hit->p_W;
    const double expected = 255.0 * kAlbedo * 0.06 * hit->normal_W.dot(l.normalized()) / l.squaredNorm();
    values[i] = image.At(px.x(), px.y(), 0);
    constexpr double kQuantisationGreyLevels = 0.5 + 1e-9;  // rounding to 8 bits
    EXPECT_NEAR(values[i], expected, kQuantisationGreyLevels) << "plate " << i;
    EXPECT_EQ(image.At(px.x(), px.y(), 1), image.At(px.x(), px.y(), 0));  // grey light on grey plates
  }
  // The ratio is cos 60° = 0.5: both centres are 0.25 m from the light; the sampled points are within a pixel
  // (~0.3 mm) of them, which changes cos and 1/d² by < 0.3 %, and each value (≈ 200 and 100) is rounded to ±0.5.
  constexpr double kRatioTolerance = 0.01;
  EXPECT_NEAR(values[1] / values[0], 0.5, kRatioTolerance);
  EXPECT_GT(values[0], 150.0);  // a meaningful level, far from 0 and 255
}

/// A horizontal square of half side `half` at z = 0 in its frame, normal +z: an open surface (not a solid).
TriangleMesh OpenSquare(double half) {
  TriangleMesh mesh;
  mesh.vertices.resize(3, 4);
  mesh.vertices << -half, half, half, -half, -half, -half, half, half, 0, 0, 0, 0;
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

TEST(RenderShading, PointLightShadowBehindAnOccluder) {
  // A light straight above a table point P; a small floating occluder halfway; the camera off to the side. Twice:
  // a closed box (a convex solid: its shadow segments are clipped analytically) and an open square (Embree).
  const Eigen::Vector3d p_W(-0.545, 0.0, 0.0);
  const Eigen::Vector3d light_W = p_W + Eigen::Vector3d(0, 0, 0.5);
  for (const bool solid : {true, false}) {
    SCOPED_TRACE(solid ? "closed box" : "open square");
    RenderScene scene;
    scene.table_albedo = Rgb::Constant(0.5);
    const Eigen::Vector3d half(0.02, 0.02, 0.01);
    scene.meshes.push_back({"occluder",
                            solid ? CentredBoxMesh(half) : OpenSquare(half.x()),
                            Pose(p_W + Eigen::Vector3d(0, 0, 0.1)),
                            Rgb::Constant(0.5),
                            {}});
    const Renderer renderer(scene);
    const TsaiCamera camera = LookAtCamera(p_W + Eigen::Vector3d(0.0, -0.25, 0.25), p_W);
    const std::vector<PointLight> lights = {{light_W, Rgb::Constant(0.15)}};
    RenderOptions options;
    const Image lit = renderer.Render(camera, lights, nullptr, options);
    if (solid) testing::MaybeWriteImage(lit, "shading_shadow");
    options.shadows = false;
    const Image unshadowed = renderer.Render(camera, lights, nullptr, options);

    // The shadow of the 40 mm square 0.1 m up (0.09 m for the box's bottom), light 0.5 m up: a square of at least
    // 50 mm around P (scale 0.5/0.4).
    const Eigen::Vector2i in_shadow = NearestPixel(camera, p_W + Eigen::Vector3d(0.01, 0.015, 0.0));
    const Eigen::Vector2i outside = NearestPixel(camera, p_W + Eigen::Vector3d(0.0, 0.06, 0.0));
    const auto hit = renderer.CastRay(camera.PixelRay(in_shadow.cast<double>()));
    ASSERT_TRUE(hit.has_value());
    ASSERT_EQ(hit->label, kLabelTable);  // the camera sees the shadowed table, not the occluder
    const double ambient_only = 255.0 * 0.5 * options.ambient;
    constexpr double kQuantisationGreyLevels = 0.5 + 1e-9;
    EXPECT_NEAR(lit.At(in_shadow.x(), in_shadow.y(), 0), ambient_only, kQuantisationGreyLevels);
    EXPECT_GT(unshadowed.At(in_shadow.x(), in_shadow.y(), 0), ambient_only + 50.0);  // without shadows: lit
    EXPECT_GT(lit.At(outside.x(), outside.y(), 0), ambient_only + 50.0);             // beyond the shadow: lit
    EXPECT_EQ(lit.At(outside.x(), outside.y(), 0), unshadowed.At(outside.x(), outside.y(), 0));
  }
}

TEST(RenderShading, BlackClothIsDarkUnderTheRingLight) {
  // §5.2.3: the black cloth as background, the ring light at the camera, the overhead view 0.3 m up.
  RenderScene scene;
  const ObjectModel block = MakeThesisObject(ThesisObject::kRectangularBlock);
  scene.meshes.push_back({"block", block.mesh, Pose({-0.545, 0.0, 0.0}), {0.7, 0.7, 0.65}, {}});
  const Renderer renderer(scene);
  const TsaiCamera camera = LookAtCamera({-0.545, 0.0, 0.30}, {-0.545, 0.0, 0.0}, 6e-3, 1500.0);
  const Image image = renderer.Render(camera, RingLight(camera));
  testing::MaybeWriteImage(image, "ring_light_block_on_black_cloth");
  const std::vector<std::int32_t> labels = renderer.Labels(camera);
  int cloth_max = 0, cloth_pixels = 0, block_min = 255;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::int32_t label = labels[static_cast<std::size_t>(y * image.width + x)];
      if (label == kLabelTable) {
        ++cloth_pixels;
        for (int c = 0; c < 3; ++c) cloth_max = std::max(cloth_max, static_cast<int>(image.At(x, y, c)));
      } else if (label == MeshLabel(0)) {
        block_min = std::min(block_min, static_cast<int>(image.At(x, y, 0)));
      }
    }
  }
  ASSERT_GT(cloth_pixels, 100000);
  constexpr int kDarkCloth = 20;  // the thesis's threshold background: well below any object
  EXPECT_LT(cloth_max, kDarkCloth);
  // The grey block's top, 0.26 m from the ring light: Σ I cos / d² over the four LEDs, plus the ambient.
  const Eigen::Vector3d top_W(-0.545, 0.0, 0.04);
  const Eigen::Vector2i top = NearestPixel(camera, top_W);
  double irradiance = RenderOptions{}.ambient;
  for (const PointLight& led : RingLight(camera)) {
    const Eigen::Vector3d l = led.position_W - top_W;
    irradiance += led.intensity.x() * l.normalized().z() / l.squaredNorm();
  }
  constexpr double kQuantisationGreyLevels = 0.5 + 1e-9;  // the top is flat: only rounding remains
  EXPECT_NEAR(image.At(top.x(), top.y(), 0), 255.0 * 0.7 * irradiance, kQuantisationGreyLevels);
  // Seen from straight above, only the top face shows; it is far brighter than the cloth.
  EXPECT_GT(block_min, 5 * kDarkCloth);
}

TEST(RenderShading, RingLightAndPoseCameraLightsPresets) {
  const TsaiCamera camera = LookAtCamera({-0.5, 0.1, 0.3}, {-0.545, 0.0, 0.0});
  const std::vector<PointLight> ring = RingLight(camera);
  ASSERT_EQ(ring.size(), 4u);
  Rgb total = Rgb::Zero();
  for (const PointLight& led : ring) {
    const Eigen::Vector3d p_C = camera.WorldToCamera(led.position_W);
    EXPECT_NEAR(p_C.z(), 0.0, 1e-12);  // in the plane of the optical centre
    EXPECT_NEAR(p_C.head<2>().norm(), RingLightOptions{}.radius_m, 1e-12);
    total += led.intensity;
  }
  EXPECT_TRUE(IsApprox(total, Rgb::Constant(kRingLightIntensity)));
  const auto halogens = PoseCameraLights({0, 0, 1}, {0, 0, -1});
  ASSERT_EQ(halogens.size(), 2u);
  EXPECT_GT(halogens[0].intensity.x(), halogens[0].intensity.z());  // warm
  RingLightOptions bad;
  bad.leds = 0;
  EXPECT_THROW(RingLight(camera, Rgb::Constant(0.06), bad), InvalidArgumentError);
  EXPECT_THROW(RingLight(camera, Rgb(-1, 0, 0)), InvalidArgumentError);
  EXPECT_THROW(PoseCameraLights({0, 0, NAN}, {0, 0, -1}), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp

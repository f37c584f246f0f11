// Visibility: Labels() and CastRay() against independent analytic intersections through TsaiCamera::PixelRay.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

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

/// Slab test of a ray against the box |p_B| ≤ half in the box frame; the entry distance or nullopt.
std::optional<double> SlabEntry(const Ray& ray_W, const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& half) {
  const Eigen::Vector3d o = X_WB.inverse() * ray_W.origin_W;
  const Eigen::Vector3d d = X_WB.linear().transpose() * ray_W.direction_W;
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (std::abs(o[a]) > half[a]) return std::nullopt;
      continue;
    }
    double ta = (-half[a] - o[a]) / d[a], tb = (half[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return std::nullopt;
  return t0;
}

/// Distance of a ray from the box's surface edges is what makes a pixel ambiguous; this is how far (along the
/// slab test's own margin) the ray is from changing its answer: min over axes of the slab overlap. [m]
double SlabMargin(const Ray& ray_W, const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& half) {
  const Eigen::Vector3d o = X_WB.inverse() * ray_W.origin_W;
  const Eigen::Vector3d d = X_WB.linear().transpose() * ray_W.direction_W;
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    double ta = (-half[a] - o[a]) / d[a], tb = (half[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return std::abs(t1 - t0);  // the chord length: near 0 for rays that graze an edge
}

struct BoxView {
  Eigen::Vector3d half{0.0425, 0.0285, 0.020};  // the thesis block, 85 × 57 × 40 mm (§8.2)
  Eigen::Isometry3d X_WB = Pose({-0.535, 0.008, 0.070}, testing::RotZ(0.45) * testing::RotX(0.18));
  TsaiCamera camera = LookAtCamera({-0.47, -0.16, 0.31}, {-0.545, 0.0, 0.03}, 6e-3, 1500.0);
};

TEST(RenderLabels, BoxCoverageMatchesAnalyticSlabTestThroughDistortedCamera) {
  const BoxView view;
  RenderScene scene;
  scene.meshes.push_back({"box", CentredBoxMesh(view.half), view.X_WB, {0.7, 0.7, 0.7}, {}});
  const Renderer renderer(scene);
  const std::vector<std::int32_t> labels = renderer.Labels(view.camera);
  const int w = view.camera.sensor.width_px, h = view.camera.sensor.height_px;
  ASSERT_EQ(labels.size(), static_cast<std::size_t>(w * h));

  int box_pixels = 0, mismatches = 0, table_mismatches = 0;
  double worst_mismatch_chord_m = 0.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Ray ray = view.camera.PixelRay(Eigen::Vector2d(x, y));
      const bool analytic_box = SlabEntry(ray, view.X_WB, view.half).has_value();
      const std::int32_t label = labels[static_cast<std::size_t>(y * w + x)];
      box_pixels += analytic_box;
      if (analytic_box != (label == MeshLabel(0))) {
        ++mismatches;
        worst_mismatch_chord_m = std::max(worst_mismatch_chord_m, SlabMargin(ray, view.X_WB, view.half));
      }
      if (!analytic_box) {
        // Elsewhere the ray meets the table top z_w = 0 (inside its rectangle) or nothing.
        const auto p = view.camera.IntersectPixelRayWithPlaneZ(Eigen::Vector2d(x, y), 0.0);
        const bool on_table = p && p->x() >= scene.table_min_xy_m.x() && p->x() <= scene.table_max_xy_m.x() &&
                              p->y() >= scene.table_min_xy_m.y() && p->y() <= scene.table_max_xy_m.y();
        table_mismatches += (label == kLabelTable) != on_table;
      }
    }
  }
  ASSERT_GT(box_pixels, 10000);  // the view is a real test: the block covers a good part of the image
  // Embree intersects in float: a ray passing within ~1e-7 m (float rounding at 0.3 m) of an edge may go either
  // way, and only such rays may disagree — at most 0.1 % of the box's pixels, each with a chord below 10 µm.
  constexpr double kMaxMismatchFraction = 1e-3;
  constexpr double kEdgeChordM = 1e-5;
  EXPECT_LE(mismatches, kMaxMismatchFraction * box_pixels) << mismatches << " of " << box_pixels;
  EXPECT_LE(worst_mismatch_chord_m, kEdgeChordM);
  EXPECT_EQ(table_mismatches, 0);

  // The silhouette's corners: the box corners on the convex hull of their projections lie within 1 px of a pixel
  // where the label changes (pixel centres are 1 px apart, so a corner is at most √2/2 px from the nearest one).
  std::vector<cv::Point2f> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c((i & 1) ? view.half.x() : -view.half.x(), (i & 2) ? view.half.y() : -view.half.y(),
                            (i & 4) ? view.half.z() : -view.half.z());
    const auto px = view.camera.Project(view.X_WB * c);
    ASSERT_TRUE(px.has_value());
    corners.emplace_back(static_cast<float>(px->x()), static_cast<float>(px->y()));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(corners, hull);
  ASSERT_GE(hull.size(), 4u);
  const auto label_at = [&](int x, int y) { return labels[static_cast<std::size_t>(y * w + x)]; };
  for (const cv::Point2f& corner : hull) {
    double nearest = 1e9;
    for (int y = std::max(1, static_cast<int>(corner.y) - 3); y <= std::min(h - 2, static_cast<int>(corner.y) + 3);
         ++y) {
      for (int x = std::max(1, static_cast<int>(corner.x) - 3); x <= std::min(w - 2, static_cast<int>(corner.x) + 3);
           ++x) {
        const bool box = label_at(x, y) == MeshLabel(0);
        const bool boundary =
            box != (label_at(x + 1, y) == MeshLabel(0)) || box != (label_at(x - 1, y) == MeshLabel(0)) ||
            box != (label_at(x, y + 1) == MeshLabel(0)) || box != (label_at(x, y - 1) == MeshLabel(0));
        if (boundary) nearest = std::min(nearest, std::hypot(x - double{corner.x}, y - double{corner.y}));
      }
    }
    // One pixel: the corner projects to a sub-pixel point; the nearest boundary pixel centre is within √2/2 px of it
    // unless the silhouette is misplaced.
    constexpr double kCornerTolerancePx = 1.0;
    EXPECT_LE(nearest, kCornerTolerancePx) << "corner at (" << corner.x << ", " << corner.y << ")";
  }
}

TEST(RenderLabels, SpheresAreExactAndSunkIntoTheTable) {
  // Playfield bumps: spheres whose centres lie below the table, so only a cap shows.
  const TsaiCamera camera = LookAtCamera({-0.50, -0.10, 0.30}, {-0.545, 0.0, 0.0});
  RenderScene scene;
  std::vector<RenderSphere> spheres;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      scene.spheres.push_back(
          {"bump", {-0.625 + 0.04 * i, -0.08 + 0.04 * j, -0.015 + 0.003 * (i + j)}, 0.015, {0.5, 0.5, 0.5}});
    }
  }
  const Renderer renderer(scene);
  const std::vector<std::int32_t> labels = renderer.Labels(camera);
  const int w = camera.sensor.width_px, h = camera.sensor.height_px;
  int sphere_pixels = 0, mismatches = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Ray ray = camera.PixelRay(Eigen::Vector2d(x, y));
      // Analytic: the nearest sphere hit above the table (z > 0), else the table.
      std::int32_t expected = kLabelTable;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t s = 0; s < scene.spheres.size(); ++s) {
        const Eigen::Vector3d oc = ray.origin_W - scene.spheres[s].centre_W;
        const double b = oc.dot(ray.direction_W);
        const double c = oc.squaredNorm() - std::pow(scene.spheres[s].radius_m, 2);
        const double disc = b * b - c;
        if (disc < 0.0) continue;
        const double t = -b - std::sqrt(disc);
        if (t > 0.0 && t < best && (ray.origin_W + t * ray.direction_W).z() > 0.0) {
          best = t;
          expected = SphereLabel(scene, s);
        }
      }
      sphere_pixels += expected != kLabelTable;
      mismatches += labels[static_cast<std::size_t>(y * w + x)] != expected;
    }
  }
  ASSERT_GT(sphere_pixels, 5000);
  // Float rounding at the rim and where a cap meets the table (kTableTieM = 20 µm of depth): a few pixels.
  constexpr double kMaxMismatchFraction = 2e-3;
  EXPECT_LE(mismatches, kMaxMismatchFraction * sphere_pixels) << mismatches << " of " << sphere_pixels;
}

TEST(RenderCastRay, RefinedHitPointsLieOnTheSurface) {
  RenderScene scene;
  const Eigen::Vector3d half(0.0425, 0.0285, 0.020);
  const Eigen::Isometry3d X_WB = Pose({-0.545, 0.0, 0.020}, testing::RotZ(0.3));
  scene.meshes.push_back({"block", CentredBoxMesh(half), X_WB, {0.7, 0.7, 0.7}, {}});
  scene.spheres.push_back({"bump", {-0.40, 0.0, -0.005}, 0.015, {0.5, 0.5, 0.5}});
  const Renderer renderer(scene);

  // Straight down onto the block's top face: distance, point, normal in double precision.
  const std::optional<Renderer::Hit> top = renderer.CastRay({{-0.54, 0.003, 0.5}, {0.0, 0.0, -2.0}});
  ASSERT_TRUE(top.has_value());
  constexpr double kDoubleTolerance = 1e-12;  // refined analytically on the face's plane, in double
  EXPECT_NEAR(top->distance_m, 0.5 - 0.04, kDoubleTolerance);
  EXPECT_NEAR(top->p_W.z(), 0.04, kDoubleTolerance);
  EXPECT_NEAR((top->normal_W - Eigen::Vector3d::UnitZ()).norm(), 0.0, kDoubleTolerance);
  EXPECT_EQ(top->label, MeshLabel(0));
  EXPECT_GE(top->triangle, 0);

  // A slanted ray onto the sphere's cap.
  const Eigen::Vector3d o(-0.30, 0.02, 0.2);
  const Eigen::Vector3d d = (Eigen::Vector3d(-0.40, 0.003, 0.005) - o).normalized();
  const auto cap = renderer.CastRay({o, d});
  ASSERT_TRUE(cap.has_value());
  EXPECT_EQ(cap->label, SphereLabel(renderer.Scene(), 0));
  EXPECT_NEAR((cap->p_W - scene.spheres[0].centre_W).norm(), 0.015, kDoubleTolerance);
  // 1e-9: the hit point is exact to kDoubleTolerance (1e-12 m); divided by the 15 mm radius, ~1e-10 on the unit
  // normal.
  EXPECT_NEAR((cap->normal_W - (cap->p_W - scene.spheres[0].centre_W) / 0.015).norm(), 0.0, 1e-9);

  // The table, and nothing beyond its rectangle or upwards.
  const auto table = renderer.CastRay({{0.0, 0.5, 0.3}, {0.0, 0.0, -1.0}});
  ASSERT_TRUE(table.has_value());
  EXPECT_EQ(table->label, kLabelTable);
  EXPECT_NEAR(table->distance_m, 0.3, kDoubleTolerance);
  EXPECT_FALSE(renderer.CastRay({{0.0, 0.9, 0.3}, {0.0, 0.0, -1.0}}).has_value());  // off the table (|y| > 0.7)
  EXPECT_FALSE(renderer.CastRay({{0.0, 0.0, 0.3}, {0.0, 0.0, 1.0}}).has_value());
  EXPECT_THROW((void)renderer.CastRay({{0.0, 0.0, 0.3}, {0.0, 0.0, 0.0}}), InvalidArgumentError);
}

TEST(RenderSetMeshPose, MatchesARendererBuiltAtThatPose) {
  const TsaiCamera camera = LookAtCamera({-0.50, -0.12, 0.30}, {-0.545, 0.0, 0.02});
  const ObjectModel block = MakeThesisObject(ThesisObject::kRectangularBlock);
  RenderScene scene;
  scene.meshes.push_back({"block", block.mesh, Pose({-0.545, 0.0, 0.0}), {0.7, 0.7, 0.65}, {}});
  Renderer moved(scene);
  const Eigen::Isometry3d X_WM = Pose({-0.52, 0.03, 0.01}, testing::RotZ(0.7) * testing::RotY(0.2));
  moved.SetMeshPose(0, X_WM);
  scene.meshes[0].X_WM = X_WM;
  const Renderer fresh(scene);
  EXPECT_TRUE(IsApprox(moved.Scene().meshes[0].X_WM, X_WM));
  EXPECT_EQ(moved.Labels(camera), fresh.Labels(camera));
  const auto lights = RingLight(camera);
  EXPECT_EQ(moved.Render(camera, lights).data, fresh.Render(camera, lights).data);
  EXPECT_THROW(moved.SetMeshPose(1, X_WM), InvalidArgumentError);
}

TEST(RenderLabels, CardOnTheTableWinsOverTheCoplanarTable) {
  const TsaiCamera camera = LookAtCamera({-0.545, -0.10, 0.30}, {-0.545, 0.0, 0.0});
  RenderScene scene;
  DotGridCard card;
  card.X_WT = Pose({-0.585, -0.04, 0.0});  // z_T = z_w: lying on the table, printed side up
  scene.cards.push_back(card);
  const Renderer renderer(scene);
  const std::vector<std::int32_t> labels = renderer.Labels(camera);
  const int w = camera.sensor.width_px;
  // Every pixel whose ray meets z = 0 inside the card's rectangle (10 µm inside, clear of float rounding) is the card.
  int inside = 0, wrong = 0;
  for (int y = 0; y < camera.sensor.height_px; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto p = camera.IntersectPixelRayWithPlaneZ(Eigen::Vector2d(x, y), 0.0);
      const double cx = p->x() + 0.585, cy = p->y() + 0.04;
      if (cx > -0.015 + 1e-5 && cx < 0.095 - 1e-5 && cy > -0.015 + 1e-5 && cy < 0.095 - 1e-5) {
        ++inside;
        wrong += labels[static_cast<std::size_t>(y * w + x)] != CardLabel(scene, 0);
      }
    }
  }
  EXPECT_GT(inside, 10000);
  EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace grasp

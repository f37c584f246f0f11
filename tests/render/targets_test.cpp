// Ring-barcode targets (§7.6.2.3, eq. 7-10, Figures 7-13, 7-14) and the dot-grid card through DetectDotGrid (§4.3.3).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "common/expect_error.hpp"
#include "grasp/camera/dot_grid.hpp"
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

const Eigen::Vector3d kBlockHalf(0.0425, 0.0285, 0.020);
constexpr int kThesisIds[] = {16, 17, 20, 21, 31};  // Figure 7-13 (16, 17, 20, 21) and the full disc

/// The thesis block on the table with five targets in a row on its top face (normal +z_M).
RenderScene BlockWithTargets() {
  RenderScene scene;
  RenderMesh block{"block", CentredBoxMesh(kBlockHalf), Pose({-0.545, 0.0, kBlockHalf.z()}), {0.7, 0.7, 0.65}, {}};
  for (int i = 0; i < 5; ++i) {
    RingTarget target;
    target.centre_M = Eigen::Vector3d(-0.030 + 0.015 * i, 0.0, kBlockHalf.z());
    target.normal_M = Eigen::Vector3d::UnitZ();
    target.id = kThesisIds[i];
    block.targets.push_back(target);
  }
  scene.meshes.push_back(block);
  return scene;
}

TEST(RenderRingTargets, CentroidAndBitsReadBackHeadOn) {
  const RenderScene scene = BlockWithTargets();
  const Renderer renderer(scene);
  const TsaiCamera camera = LookAtCamera({-0.545, 0.0, 0.29}, {-0.545, 0.0, 0.0}, 6e-3, 1500.0);
  const Image image = renderer.Render(camera, RingLight(camera));
  testing::MaybeWriteImage(image, "ring_targets_head_on");
  const Eigen::Isometry3d& X_WM = scene.meshes[0].X_WM;
  for (const RingTarget& target : scene.meshes[0].targets) {
    const Eigen::Vector2d centre = *camera.Project(X_WM * target.centre_M);
    // Redness-weighted centroid over a window that holds the whole disc (6 mm at 0.25 m: ~16 px radius).
    constexpr int kWindow = 22;
    double sw = 0.0, sx = 0.0, sy = 0.0;
    for (int y = static_cast<int>(centre.y()) - kWindow; y <= static_cast<int>(centre.y()) + kWindow; ++y) {
      for (int x = static_cast<int>(centre.x()) - kWindow; x <= static_cast<int>(centre.x()) + kWindow; ++x) {
        const double w = Redness(image, x, y);
        sw += w;
        sx += w * x;
        sy += w * y;
      }
    }
    ASSERT_GT(sw, 0.0) << "id " << target.id;
    // Head-on, the rings are concentric circles to within the perspective of a 6 mm disc at 0.25 m (< 0.01 px);
    // 0.3 px leaves room for the 8-bit rounding of the discs' anti-aliased rims and still catches a centre
    // projected one pixel off.
    constexpr double kCentroidTolerancePx = 0.3;
    EXPECT_NEAR(sx / sw, centre.x(), kCentroidTolerancePx) << "id " << target.id;
    EXPECT_NEAR(sy / sw, centre.y(), kCentroidTolerancePx) << "id " << target.id;
    // Read the id back (7-10): sample each ring's mid-radius in the four directions of §7.6.2.3 (±x, ±y).
    const double width = target.outer_radius_m / target.rings;
    int id = 0;
    for (int ring = 0; ring < target.rings; ++ring) {
      int painted = 0;
      for (const Eigen::Vector3d& dir :
           {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, -1, 0)}) {
        const Eigen::Vector2d px = *camera.Project(X_WM * (target.centre_M + (ring + 0.5) * width * dir));
        painted += Redness(image, static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y()))) > 60;
      }
      EXPECT_TRUE(painted == 0 || painted == 4) << "id " << target.id << " ring " << ring << ": " << painted << "/4";
      if (painted >= 3) id |= 1 << ring;
    }
    EXPECT_EQ(id, target.id);
  }
}

TEST(RenderRingTargets, ReadableTiltedAndOnlyOnTheirFace) {
  // 50° of tilt (the thesis reads targets up to about 70°, §7.6.2.3): the bits still read along the tilt axis.
  const RenderScene scene = BlockWithTargets();
  const Renderer renderer(scene);
  const double tilt = 50.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d centre_W(-0.545, 0.0, 0.04);
  const TsaiCamera camera =
      LookAtCamera(centre_W + 0.25 * Eigen::Vector3d(0.0, -std::sin(tilt), std::cos(tilt)), centre_W, 6e-3, 1500.0);
  const Image image = renderer.Render(camera, RingLight(camera));
  testing::MaybeWriteImage(image, "ring_targets_tilted");
  const Eigen::Isometry3d& X_WM = scene.meshes[0].X_WM;
  for (const RingTarget& target : scene.meshes[0].targets) {
    const double width = target.outer_radius_m / target.rings;
    int id = 0;
    for (int ring = 0; ring < target.rings; ++ring) {
      // Along x_M, the axis the tilt does not foreshorten.
      const Eigen::Vector2d px =
          *camera.Project(X_WM * (target.centre_M + (ring + 0.5) * width * Eigen::Vector3d::UnitX()));
      if (Redness(image, static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y()))) > 40)
        id |= 1 << ring;
    }
    EXPECT_EQ(id, target.id);
  }
  // No red off the top face: the block's side faces (normals ⊥ the targets') carry none.
  const std::vector<std::int32_t> labels = renderer.Labels(camera);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const auto hit = labels[static_cast<std::size_t>(y * image.width + x)] == MeshLabel(0)
                           ? renderer.CastRay(camera.PixelRay({static_cast<double>(x), static_cast<double>(y)}))
                           : std::nullopt;
      if (hit && hit->normal_W.z() < 0.5) {
        ASSERT_LT(Redness(image, x, y), 3) << x << ", " << y;
      }
    }
  }
}

TEST(RenderRingTargets, ValidationNamesTheField) {
  const auto expect_throw = [](RingTarget target, const std::string& field) {
    EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { ValidateRingTarget(target, "t"); }, field));
  };
  RingTarget target;
  EXPECT_NO_THROW(ValidateRingTarget(target));
  for (const int id : kThesisIds) {
    target.id = id;
    EXPECT_NO_THROW(ValidateRingTarget(target)) << id;
  }
  target.id = 15;  // outer ring (bit 4) not painted: the thesis could not find it
  expect_throw(target, "t.id");
  target.id = 32;  // needs six rings
  expect_throw(target, "t.id");
  target.id = 31;
  target.outer_radius_m = 0.0;
  expect_throw(target, "t.outer_radius_m");
  target.outer_radius_m = NAN;
  expect_throw(target, "t.outer_radius_m");
  target.outer_radius_m = 0.006;
  target.rings = 0;
  expect_throw(target, "t.rings");
  target.rings = 5;
  target.normal_M = {0, 0, 2};
  expect_throw(target, "t.normal_M");
  target.normal_M = {0, 0, 1};
  target.colour = {1.5, 0, 0};
  expect_throw(target, "t.colour");

  // In a scene: a target off every face of its mesh, and targets on an empty mesh.
  RenderScene scene = BlockWithTargets();
  scene.meshes[0].targets[2].centre_M.z() += 0.002;  // 2 mm above the top face
  EXPECT_THROW(Renderer{scene}, InvalidArgumentError);
  scene = BlockWithTargets();
  scene.meshes[0].targets[1].normal_M = Eigen::Vector3d::UnitX();  // no face of that normal through the centre
  EXPECT_THROW(Renderer{scene}, InvalidArgumentError);
  scene = BlockWithTargets();
  scene.meshes[0].mesh_M = TriangleMesh{};
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { Renderer renderer(scene); }, "empty mesh"));
}

TEST(RenderDotGridCard, DetectDotGridFindsEveryDotAtItsProjection) {
  // The thesis target (§4.3.3: 5 × 5 dots of 2 mm, 20 mm apart) lying on the table, seen 0.3 m away at 30° of tilt
  // through the distorted 6 mm camera under the ring light; origin off the centre as §4.3.3 asks.
  RenderScene scene;
  DotGridCard card;
  card.grid.origin_x_m = 0.01;
  card.grid.origin_y_m = 0.01;
  card.X_WT = Pose({-0.595, -0.05, 0.0});  // the grid's centre at (−0.545, 0)
  scene.cards.push_back(card);
  const Renderer renderer(scene);
  const Eigen::Vector3d centre_W(-0.545, 0.0, 0.0);
  const double tilt = std::numbers::pi / 6.0;
  // Image +X along x_T and image up along y_T, so DetectDotGrid labels the dots as the card does.
  const TsaiCamera camera =
      LookAtCamera(centre_W + 0.30 * Eigen::Vector3d(0.0, -std::sin(tilt), std::cos(tilt)), centre_W, 6e-3, 1500.0);
  const Image image = renderer.Render(camera, RingLight(camera));
  testing::MaybeWriteImage(image, "dot_grid_card");
  const GridDetection detection = DetectDotGrid(testing::ToBgr(image), card.grid);
  ASSERT_TRUE(detection.ok()) << detection.failure;
  ASSERT_EQ(detection.correspondences.size(), 25u);
  EXPECT_TRUE(detection.missing.empty());
  double worst = 0.0, sum2 = 0.0;
  for (std::size_t k = 0; k < detection.correspondences.size(); ++k) {
    const GridIndex index = detection.indices[k];
    const Eigen::Vector3d p_T = DotPosition(card.grid, index.row, index.col);
    // 1e-12 m: the same grid formula, ulps of 0.1 m.
    EXPECT_LT((detection.correspondences[k].p_W - p_T).norm(), 1e-12) << "labels differ from the card's";
    const Eigen::Vector2d expected = *camera.Project(card.X_WT * p_T);
    const double error = (detection.correspondences[k].pixel - expected).norm();
    worst = std::max(worst, error);
    sum2 += error * error;
  }
  // Measured: worst 0.03 px, RMS 0.02 px — as DrawDotGridImage's 8× supersampled dots (docs/camera.md: 0.035 px).
  // The rest is the centroid of a projected disc not being the projection of its centre (< 0.01 px here), the
  // ring light's falloff across a dot and 8-bit rounding. 0.1 px keeps a margin and is what calibration needs.
  constexpr double kDotTolerancePx = 0.1;
  EXPECT_LT(worst, kDotTolerancePx) << "RMS " << std::sqrt(sum2 / 25);
  RecordProperty("dot_centroid_worst_px", std::to_string(worst));
  RecordProperty("dot_centroid_rms_px", std::to_string(std::sqrt(sum2 / 25)));
}

}  // namespace
}  // namespace grasp

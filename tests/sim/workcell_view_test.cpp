// RenderWorkcellView (grasp/sim/workcell_view.hpp): the composed looks at the
// simulated workcell that `grasp render` prints — the image sizes, the true
// cameras at the views' poses (§5.2.2, §7.3), the object's pixels labelled
// where the camera projects it, the pose image's hand turned and moved to the
// pose position (Figure 7-2), the dot-grid card facing the pose camera (§4.4),
// and the refused combinations.
#include "grasp/sim/workcell_view.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "grasp/core/error.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/render/render_scene.hpp"

namespace grasp {
namespace {

// Poses are copied or built from the same exact rotations: they agree to rounding.
constexpr double kPoseTol = 1e-12;

// The thesis block, noise-free, one sample per pixel (fast; the composition is what is tested).
WorkcellViewOptions BlockOptions(ViewSpec view) {
  WorkcellViewOptions options;
  options.object = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  options.seed = 3;
  options.view = view;
  options.render.samples_per_axis = 1;
  options.render.pixel_noise_stddev = 0.0;
  return options;
}

void ExpectSamePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_LE((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), kPoseTol) << a.matrix() << "\nvs\n" << b.matrix();
}

// The label image's grey level where the camera projects p_W.
int GreyAt(const WorkcellView& view, const Eigen::Vector3d& p_W) {
  const auto px = view.cameras.front().Project(p_W);
  EXPECT_TRUE(px.has_value());
  if (!px) return -1;
  const int x = static_cast<int>(std::lround(px->x())), y = static_cast<int>(std::lround(px->y()));
  EXPECT_TRUE(x >= 0 && x < view.labels.width && y >= 0 && y < view.labels.height) << x << ", " << y;
  if (!(x >= 0 && x < view.labels.width && y >= 0 && y < view.labels.height)) return -1;
  return view.labels.At(x, y);
}

TEST(WorkcellView, OverheadViewOfTheDroppedBlockLabelsItWhereTheCameraProjectsIt) {
  WorkcellViewOptions options = BlockOptions({ViewKind::kOverhead});
  options.labels = true;
  options.ring_targets = false;  // plain faces: the brightness check below must not land on a target's black ring
  const WorkcellView view = RenderWorkcellView(options);
  ASSERT_TRUE(view.X_WO && view.drop);
  EXPECT_FALSE(view.X_WG || view.X_WL || view.X_WT);
  ExpectSamePose(*view.X_WO, view.drop->X_WO);
  // The eye-in-hand camera's 648 × 488 R, G, B frame and a grey label image of the same size.
  EXPECT_EQ(view.image.width, 648);
  EXPECT_EQ(view.image.height, 488);
  EXPECT_EQ(view.image.channels, 3);
  EXPECT_EQ(view.image.data.size(), 648u * 488u * 3u);
  EXPECT_EQ(view.labels.width, 648);
  EXPECT_EQ(view.labels.height, 488);
  EXPECT_EQ(view.labels.channels, 1);
  // The true camera is the overhead view over the block's resting position.
  ASSERT_EQ(view.cameras.size(), 1u);
  ExpectSamePose(view.cameras.front().X_WC(), OverheadCameraPose(view.X_WO->translation().head<2>()));
  // The block's middle (frame o is at its bottom face's centre, 40 mm high) is labelled as the object, and so is
  // a solid patch of the image; the table is seen around it.
  EXPECT_EQ(GreyAt(view, *view.X_WO * Eigen::Vector3d(0.0, 0.0, 0.020)), 255);
  int object = 0, table = 0;
  for (const std::uint8_t g : view.labels.data) {
    object += g == 255;
    table += g == 40;
  }
  EXPECT_GT(object, 5000);
  EXPECT_GT(table, 5000);
  // The lit, light block is brighter than the black cloth.
  const auto px = view.cameras.front().Project(*view.X_WO * Eigen::Vector3d(0.0, 0.0, 0.020));
  ASSERT_TRUE(px.has_value());
  EXPECT_GT(view.image.At(static_cast<int>(std::lround(px->x())), static_cast<int>(std::lround(px->y())), 1),
            view.image.At(2, 2, 1) + 50);
}

TEST(WorkcellView, NineViewsAreAThreeByThreeSheetOfHalfSizeFramesInReadingOrder) {
  const WorkcellView view = RenderWorkcellView(BlockOptions({}));
  WorkcellViewOptions options = BlockOptions({});
  options.nine_views = true;
  const WorkcellView sheet = RenderWorkcellView(options);
  EXPECT_EQ(sheet.image.width, 3 * 324);
  EXPECT_EQ(sheet.image.height, 3 * 244);
  EXPECT_EQ(sheet.image.channels, 3);
  EXPECT_TRUE(sheet.labels.IsEmpty());
  ASSERT_TRUE(sheet.X_WO.has_value());
  const Eigen::Vector2d centre_W = sheet.X_WO->translation().head<2>();
  ASSERT_EQ(sheet.cameras.size(), 9u);
  ExpectSamePose(sheet.cameras[0].X_WC(), OverheadCameraPose(centre_W));
  for (int k = 1; k <= kSlantedViewCount; ++k) {
    ExpectSamePose(sheet.cameras[static_cast<std::size_t>(k)].X_WC(), SlantedCameraPose(k, centre_W));
  }
  // The first tile is the overhead frame at half size: 2 × 2 pixel means (noise-free, so within rounding).
  int worst = 0;
  for (int y = 0; y < 244; ++y) {
    for (int x = 0; x < 324; ++x) {
      for (int c = 0; c < 3; ++c) {
        const int mean = (view.image.At(2 * x, 2 * y, c) + view.image.At(2 * x + 1, 2 * y, c) +
                          view.image.At(2 * x, 2 * y + 1, c) + view.image.At(2 * x + 1, 2 * y + 1, c) + 2) /
                         4;
        worst = std::max(worst, std::abs(mean - sheet.image.At(x, y, c)));
      }
    }
  }
  EXPECT_LE(worst, 1);
}

TEST(WorkcellView, PoseViewTurnsTheHeldBlockToThePoseCameraAtThePosePosition) {
  WorkcellViewOptions options = BlockOptions({ViewKind::kPose});
  options.labels = true;
  // A grasp across the block's 57 mm width (y_o along x_G), the hand yawed by 0.7 rad at the table.
  HeldObject held;
  held.X_WG.linear() =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  held.X_WG.translation() = Eigen::Vector3d(-0.5, 0.05, 0.03);
  held.X_GO.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  held.X_GO.translation() = Eigen::Vector3d(0.0, 0.0, -0.04);  // the block's middle 20 mm up the jaws
  held.jaw_opening_m = 0.057;
  options.held = held;
  const WorkcellView view = RenderWorkcellView(options);
  ASSERT_TRUE(view.X_WG && view.X_WO);
  EXPECT_FALSE(view.drop.has_value());
  // At the pose position, x_G along +x_w (the pose camera's image x axis), the approach z_G as held.
  EXPECT_LE((view.X_WG->translation() - PoseStationModel{}.pose_position_W).norm(), kPoseTol);
  EXPECT_NEAR(view.X_WG->linear().col(0).dot(Eigen::Vector3d::UnitX()), 1.0, 1e-12);
  EXPECT_NEAR(view.X_WG->linear().col(2).dot(held.X_WG.linear().col(2)), 1.0, 1e-12);
  ExpectSamePose(*view.X_WO, *view.X_WG * held.X_GO);
  ASSERT_EQ(view.cameras.size(), 1u);
  ExpectSamePose(view.cameras.front().X_WC(), PoseCameraPose());
  // The block's middle, between the jaws, is what the pose camera sees there.
  EXPECT_EQ(GreyAt(view, *view.X_WO * Eigen::Vector3d(0.0, 0.0, 0.020)), 255);
  // The jaws (label 120: another mesh) are left and right of it.
  const Eigen::Vector3d jaw_W = *view.X_WG * Eigen::Vector3d(0.057 / 2 + 0.004, 0.0, -0.01);
  EXPECT_EQ(GreyAt(view, jaw_W), 120);
}

TEST(WorkcellView, DotGridForThePoseCameraFacesItTiltedCentredWhereItLooks) {
  WorkcellViewOptions options;
  options.target = WorkcellViewTarget::kDotGrid;
  options.view = {ViewKind::kPose};
  options.grid.cols = 9;
  options.grid.rows = 7;
  options.grid.spacing_m = 0.015;
  options.render.samples_per_axis = 1;
  options.render.pixel_noise_stddev = 0.0;
  options.labels = true;
  const WorkcellView view = RenderWorkcellView(options);
  ASSERT_TRUE(view.X_WT.has_value());
  EXPECT_FALSE(view.X_WO || view.drop);
  // The printed side faces the camera, turned pose_card_tilt_rad from square to its line of sight.
  const Eigen::Vector3d to_camera = -PoseCameraPose().linear().col(2);
  EXPECT_NEAR(std::acos(view.X_WT->linear().col(2).dot(to_camera)), std::abs(options.pose_card_tilt_rad), 1e-9);
  EXPECT_NEAR(view.X_WT->linear().col(0).dot(Eigen::Vector3d::UnitX()), 1.0, 1e-12);
  const Eigen::Vector3d middle_W = *view.X_WT * DotPosition(options.grid, 3, 4);
  const PoseStationModel station;
  EXPECT_LE((middle_W - station.pose_position_W - Eigen::Vector3d(0, 0, station.pose_camera_aim_height_m)).norm(),
            1e-12);
  ExpectSamePose(view.cameras.front().X_WC(), PoseCameraPose());
  EXPECT_EQ(GreyAt(view, middle_W), 255);  // the card: label 1, the scene's first thing after the table
  // The middle dot is dark on the white card, the card between dots light.
  const auto dot = view.cameras.front().Project(middle_W);
  const auto between =
      view.cameras.front().Project(*view.X_WT * (DotPosition(options.grid, 3, 4) + Eigen::Vector3d(0.0075, 0.0, 0.0)));
  ASSERT_TRUE(dot && between);
  EXPECT_LT(view.image.At(static_cast<int>(std::lround(dot->x())), static_cast<int>(std::lround(dot->y())), 1) + 60,
            view.image.At(static_cast<int>(std::lround(between->x())), static_cast<int>(std::lround(between->y())), 1));
}

TEST(WorkcellView, RefusesAMissingObjectAMissingHeldObjectAndLabelsOfNineViews) {
  WorkcellViewOptions no_object;
  EXPECT_THROW(RenderWorkcellView(no_object), InvalidArgumentError);
  EXPECT_THROW(RenderWorkcellView(BlockOptions({ViewKind::kPose})), InvalidArgumentError);
  WorkcellViewOptions nine = BlockOptions({});
  nine.nine_views = true;
  nine.labels = true;
  EXPECT_THROW(RenderWorkcellView(nine), InvalidArgumentError);
}

TEST(WorkcellView, LabelGreyLevelsAreTheDocumentedOnes) {
  EXPECT_EQ(LabelGreyLevel(kLabelNone), 0);
  EXPECT_EQ(LabelGreyLevel(kLabelTable), 40);
  EXPECT_EQ(LabelGreyLevel(MeshLabel(0)), 255);
  EXPECT_EQ(LabelGreyLevel(MeshLabel(1)), 120);
}

}  // namespace
}  // namespace grasp

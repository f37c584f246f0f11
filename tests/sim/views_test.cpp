#include "grasp/sim/views.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"

using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

// Poses are built from exact rotations: positions agree to rounding.
constexpr double kPoseTol = 1e-9;
// The principal point maps to itself through the distortion (r = 0): within rounding of the cubic solve.
constexpr double kPrincipalTolPx = 1e-6;

const Eigen::Vector2d kCentre(-0.545, 0.031);

Eigen::Vector2d PrincipalPoint(const TsaiCamera& camera) { return {camera.cx_px, camera.cy_px}; }

TEST(Views, OverheadLooksStraightDownFromHAboveTheViewCentre) {
  const ViewOptions options;
  TsaiCamera camera = SimEyeInHandCamera();
  camera.SetPoseInWorld(OverheadCameraPose(kCentre, options));
  const Eigen::Vector3d c(kCentre.x(), kCentre.y(), options.z_drop_m);
  EXPECT_NEAR((camera.X_WC().translation() - (c + Eigen::Vector3d(0, 0, 0.309))).norm(), 0.0, kPoseTol);
  EXPECT_NEAR(camera.X_WC().linear().col(2).dot(-Eigen::Vector3d::UnitZ()), 1.0, kPoseTol);
  const auto px = camera.Project(c);
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR((*px - PrincipalPoint(camera)).norm(), 0.0, kPrincipalTolPx);
  // Columns grow along +y_w, rows along +x_w.
  const auto right = camera.Project(c + Eigen::Vector3d(0.0, 0.01, 0.0));
  const auto down = camera.Project(c + Eigen::Vector3d(0.01, 0.0, 0.0));
  ASSERT_TRUE(right && down);
  EXPECT_GT(right->x(), px->x() + 10.0);
  EXPECT_GT(down->y(), px->y() + 10.0);
}

TEST(Views, SlantedViewsLieOnTheTable51Circle) {
  const ViewOptions options;
  const Eigen::Vector3d c(kCentre.x(), kCentre.y(), options.z_drop_m);
  for (int k = 1; k <= kSlantedViewCount; ++k) {
    TsaiCamera camera = SimEyeInHandCamera();
    camera.SetPoseInWorld(SlantedCameraPose(k, kCentre, options));
    const Eigen::Vector3d d = camera.X_WC().translation() - c;
    // (5-3, 5-4): d_c = h sin θ_im = 154.5 mm, h_c = h cos θ_im = 267.6 mm.
    EXPECT_NEAR(d.head<2>().norm(), 0.309 * std::sin(std::numbers::pi / 6), kPoseTol) << "view " << k;
    EXPECT_NEAR(d.z(), 0.309 * std::cos(std::numbers::pi / 6), kPoseTol) << "view " << k;
    // (5-6): θ_k = −1.92 + (k − 1) π/6 about z_w from +x_w.
    const double theta = -1.92 + (k - 1) * std::numbers::pi / 6;
    // 1e-9 rad: atan2 of a direction exact to kPoseTol.
    EXPECT_NEAR(std::remainder(std::atan2(d.y(), d.x()) - theta, 2 * std::numbers::pi), 0.0, 1e-9) << "view " << k;
    const auto px = camera.Project(c);
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR((*px - PrincipalPoint(camera)).norm(), 0.0, kPrincipalTolPx) << "view " << k;
  }
  EXPECT_THROW(SlantedCameraPose(0, kCentre), InvalidArgumentError);
  EXPECT_THROW(SlantedCameraPose(9, kCentre), InvalidArgumentError);
}

TEST(Views, LaserPlaneIsVerticalParallelToYwAndSeenByTheCamera) {
  const ViewOptions options;
  const LaserScanPose pose = LaserScanView(-0.52, 0.01, options);
  const Eigen::Vector3d normal = pose.X_WL.linear().col(2);
  EXPECT_NEAR(normal.dot(Eigen::Vector3d::UnitX()), 1.0, kPoseTol);
  EXPECT_NEAR(pose.X_WL.translation().x(), -0.52, kPoseTol);
  EXPECT_NEAR(pose.X_WL.linear().col(0).dot(-Eigen::Vector3d::UnitZ()), 1.0, kPoseTol);  // fan points down
  EXPECT_NEAR(pose.X_WL.linear().determinant(), 1.0, kPoseTol);
  TsaiCamera camera = SimEyeInHandCamera();
  camera.SetPoseInWorld(pose.X_WC);
  // The camera is off the plane (triangulation), towards +x_w.
  EXPECT_NEAR(camera.X_WC().translation().x() + 0.52, kSimLaserBaselineM, kPoseTol);
  const auto px = camera.Project(Eigen::Vector3d(-0.52, 0.01, options.z_drop_m));
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR((*px - PrincipalPoint(camera)).norm(), 0.0, kPrincipalTolPx);
}

TEST(Views, PoseCameraLooksUpAtTheMiddleOfTheJawsFromBelow) {
  const PoseStationModel options;
  TsaiCamera camera = SimPoseCamera();
  camera.SetPoseInWorld(PoseCameraPose(options));
  const Eigen::Vector3d aim = options.pose_position_W + Eigen::Vector3d(0, 0, options.pose_camera_aim_height_m);
  EXPECT_NEAR((camera.X_WC().translation() - aim).norm(), 0.60, kPoseTol);
  // Along +y_w, rising by the elevation (30°): below the pose position, looking up.
  const Eigen::Vector3d z_C = camera.X_WC().linear().col(2);
  EXPECT_NEAR(z_C.z(), std::sin(options.pose_camera_elevation_rad), kPoseTol);
  EXPECT_NEAR(z_C.x(), 0.0, kPoseTol);
  EXPECT_GT(z_C.y(), 0.8);
  EXPECT_LT(camera.X_WC().translation().z(), options.pose_position_W.z() - 0.25);
  EXPECT_GT(camera.X_WC().translation().z(), 0.05);  // above the table top
  const auto px = camera.Project(aim);
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR((*px - PrincipalPoint(camera)).norm(), 0.0, kPrincipalTolPx);
  // Up in the world is up in the image (rows grow down z_w), and x_w is the image's x.
  const auto above = camera.Project(aim + Eigen::Vector3d(0, 0, 0.01));
  const auto right = camera.Project(aim + Eigen::Vector3d(0.01, 0, 0));
  ASSERT_TRUE(above.has_value() && right.has_value());
  EXPECT_LT(above->y(), px->y() - 10.0);
  EXPECT_GT(right->x(), px->x() + 10.0);
}

TEST(Views, BadInputNamesTheProblem) {
  ViewOptions options;
  options.h_m = -0.3;
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { OverheadCameraPose(kCentre, options); }, "h_m"));
  EXPECT_THROW(OverheadCameraPose({std::nan(""), 0.0}), InvalidArgumentError);
  EXPECT_THROW(LookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()),
               InvalidArgumentError);
  EXPECT_THROW(LookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX()),
               InvalidArgumentError);
}

}  // namespace
}  // namespace grasp

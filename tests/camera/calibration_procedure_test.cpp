// The §4.4 calibration procedure: temporary frame → world by a rotation about
// Z_w, slanted viewpoints with their labels resolved by the predicted camera,
// and the vertical laser-plane calibration of Figure 4-11.
#include "grasp/camera/calibration_procedure.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "grasp/camera/frames.hpp"
#include "grasp/core/error.hpp"
#include "synthetic.hpp"

namespace grasp {
namespace {

Eigen::Isometry3d YawAbout(double yaw, const Eigen::Vector3d& origin) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = origin;
  return X;
}

TEST(YawOfTargetInWorld, RecoversARotationAboutZ) {
  const TsaiCamera camera_W = testing::StandardView(testing::TruthCamera());
  for (double yaw : {-0.3, 0.0, 0.07, 1.2, 3.0}) {
    // The same camera described in a target frame t with X_WT = Rz(yaw): R_CT = R_CW R_WT.
    const Eigen::Matrix3d R_CT = camera_W.R_CW * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    // exact input: 1e-12 rad is atan2 of products of unit-size entries, a few thousand ulps.
    EXPECT_NEAR(YawOfTargetInWorld(R_CT, camera_W.R_CW), yaw, 1e-12);
  }
  // A small error in the nominal orientation leaks into the yaw only through
  // its own z component.
  const Eigen::Matrix3d tilted_nominal =
      camera_W.R_CW * Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // 1e-4 rad: a 0.01 rad tilt leaks into the yaw only at second order (0.01² / 2 = 5e-5 rad).
  EXPECT_NEAR(YawOfTargetInWorld(camera_W.R_CW, tilted_nominal), 0.0, 1e-4);
}

TEST(CalibrateInWorldFrame, RotatesTheDotsIntoTheWorldAndRecalibrates) {
  // The target lies 4° off the world axes (§4.4: "never exactly correct").
  // Noise-free: with the exact nominal orientation the yaw is exact and the
  // world calibration is the true camera in w.
  const double yaw = 4.0 * M_PI / 180.0;
  const Eigen::Isometry3d X_WT = YawAbout(yaw, Eigen::Vector3d::Zero());
  const TsaiCamera truth_W =
      testing::LookAtTarget(testing::TruthCamera(), Eigen::Vector3d(0.04, 0.04, 0.0), 0.3, 0.45, 0.9, 0.1);
  TsaiCamera truth_T = truth_W;  // the same camera with the target frame as its world
  truth_T.SetPoseInWorld(X_WT.inverse() * truth_W.X_WC());
  Rng rng(1);
  const auto points_T = testing::Observe(truth_T, testing::GridPoints(5, 5, 0.02, {0.0, 0.0}), 0.0, &rng);
  ASSERT_EQ(points_T.size(), 25u);
  TsaiCamera initial = NominalCamera(truth_W.sensor, 6e-3);
  initial.cx_px = truth_W.cx_px;  // Tsai's mode holds C: give it the true one for an exact answer
  initial.cy_px = truth_W.cy_px;
  const WorldFrameCalibration cal = CalibrateInWorldFrame(points_T, initial, truth_W.R_CW, Eigen::Vector3d::Zero());
  // Noise-free points and the true C: the solver's converged answer, limited by its 1e-12 tolerances (1e-9 leaves
  // room for the conditioning of the pose).
  EXPECT_NEAR(cal.yaw_rad, yaw, 1e-9);
  for (const auto& p : cal.points_W) EXPECT_EQ(p.p_W.z(), 0.0);
  EXPECT_NEAR((cal.world.camera.R_CW - truth_W.R_CW).norm(), 0.0, 1e-9);
  EXPECT_NEAR((cal.world.camera.T_CW - truth_W.T_CW).norm(), 0.0, 1e-9);
  EXPECT_NEAR(cal.world.camera.f_m, truth_W.f_m, 1e-9 * truth_W.f_m);
  // The temporary calibration is the camera in t: same intrinsics, other pose.
  EXPECT_NEAR((cal.temporary.camera.R_CW - truth_T.R_CW).norm(), 0.0, 1e-9);
}

TEST(CalibrateInWorldFrame, RobotOrientationErrorBoundsTheYawError) {
  // With 0.2 px noise and a nominal orientation 0.5° off (robot repeatability
  // scale), the yaw is recovered to about that half degree.
  const double yaw = -3.0 * M_PI / 180.0;
  const Eigen::Isometry3d X_WT = YawAbout(yaw, Eigen::Vector3d(0.01, -0.02, 0.0));
  const TsaiCamera truth_W =
      testing::LookAtTarget(testing::TruthCamera(), Eigen::Vector3d(0.05, 0.03, 0.0), 0.3, 0.5, 2.0, -0.2);
  TsaiCamera truth_T = truth_W;
  truth_T.SetPoseInWorld(X_WT.inverse() * truth_W.X_WC());
  Rng rng(5);
  const auto points_T = testing::Observe(truth_T, testing::GridPoints(5, 5, 0.02, {0.0, 0.0}), 0.2, &rng);
  const Eigen::Matrix3d nominal =
      Eigen::AngleAxisd(0.5 * M_PI / 180.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() * truth_W.R_CW;
  const WorldFrameCalibration cal =
      CalibrateInWorldFrame(points_T, NominalCamera(truth_W.sensor, 6e-3), nominal, X_WT.translation());
  // Bound: the nominal's 0.5° plus the calibrated orientation's own error
  // (a 5 × 5 grid at 0.2 px: ~0.3°).
  EXPECT_NEAR(cal.yaw_rad, yaw, 1.0 * M_PI / 180.0);
  EXPECT_LT(cal.world.errors.distorted_px.mean, 2.0 * 1.2533 * 0.2);  // the noise level, as in Tsai mode
  EXPECT_NEAR((cal.X_WT.translation() - X_WT.translation()).norm(), 0.0, 1e-15);
}

TEST(CalibrateInWorldFrame, RejectsBadArguments) {
  const TsaiCamera truth = testing::StandardView(testing::TruthCamera());
  Rng rng(1);
  const auto points = testing::Observe(truth, testing::StandardGrid(), 0.0, &rng);
  EXPECT_THROW(CalibrateInWorldFrame(points, truth, 2.0 * Eigen::Matrix3d::Identity()), InvalidArgumentError);
  EXPECT_THROW(CalibrateInWorldFrame(points, truth, truth.R_CW, Eigen::Vector3d(0, 0, 0.01)), InvalidArgumentError);
}

TEST(ResolveGridLabels, PicksTheQuarterTurnThePredictedCameraSees) {
  // A slanted view rolled by ~90°: the detector labels by image direction, a
  // quarter turn from the target's own labels; the robot's predicted camera
  // (here the truth with a 1° / 5 mm error) picks the right ones.
  const DotGridOptions grid;
  const Eigen::Isometry3d X_WT = YawAbout(0.05, Eigen::Vector3d(0.02, 0.01, 0.0));
  for (double roll : {0.0, M_PI / 2, M_PI, -M_PI / 2}) {
    const TsaiCamera truth_W = testing::LookAtTarget(testing::TruthCamera(), X_WT * Eigen::Vector3d(0.04, 0.04, 0.0),
                                                     0.3, 0.6, 1.0, roll + 0.1);
    TsaiCamera truth_T = truth_W;
    truth_T.SetPoseInWorld(X_WT.inverse() * truth_W.X_WC());
    const GridDetection d = DetectDotGrid(DrawDotGridImage(truth_T, grid), grid);
    ASSERT_TRUE(d.ok()) << d.failure;
    TsaiCamera predicted = truth_W;
    Eigen::Isometry3d X_WC = truth_W.X_WC();
    X_WC.linear() = Eigen::AngleAxisd(M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix() * X_WC.linear();
    X_WC.translation() += Eigen::Vector3d(0.005, 0.0, 0.0);
    predicted.SetPoseInWorld(X_WC);
    const LabelResolution res = ResolveGridLabels(d, grid, X_WT, predicted);
    ASSERT_EQ(res.correspondences.size(), 25u);
    double worst = 0.0;
    for (const auto& c : res.correspondences) worst = std::max(worst, (*truth_W.Project(c.p_W) - c.pixel).norm());
    EXPECT_LT(worst, 0.1) << "roll " << roll;  // the centroid accuracy: the labels are right
    EXPECT_LT(res.rms_px * 3.0, res.runner_up_rms_px) << "roll " << roll;
  }
}

TEST(LaserPlane, ImageYMapsStraightToHeight) {
  // Figure 4-11: the target stands in the laser plane x_w = 0.25 m; the camera
  // looks at it obliquely from the +x side. Calibrated in the plane's frame,
  // every laser pixel maps back to its (y_w, z_w) exactly.
  const Eigen::Isometry3d X_WP = VerticalPlaneFrame(0.25, -0.04, 0.01);
  EXPECT_NEAR((X_WP.linear().col(1) - Eigen::Vector3d::UnitZ()).norm(), 0.0, 0.0);  // y_P is height
  const TsaiCamera truth_P =
      testing::LookAtTarget(testing::TruthCamera(), Eigen::Vector3d(0.04, 0.03, 0.0), 0.3, 0.5, -2.0, 0.05);
  Rng rng(1);
  const auto points_P = testing::Observe(truth_P, testing::GridPoints(5, 5, 0.02, {0.0, 0.0}), 0.0, &rng);
  TsaiCamera initial = NominalCamera(truth_P.sensor, 6e-3);
  initial.cx_px = truth_P.cx_px;
  initial.cy_px = truth_P.cy_px;
  const LaserPlaneCalibration laser = CalibrateLaserPlane(points_P, initial, X_WP);
  const TsaiCamera camera_W = laser.CameraInWorld();
  EXPECT_GT(camera_W.X_WC().translation().x(), 0.25);  // in front of the plane, on its +x side
  for (double y : {-0.03, 0.0, 0.05}) {
    for (double z : {0.012, 0.03, 0.07}) {
      const Eigen::Vector3d p_W(0.25, y, z);
      const auto pixel = camera_W.Project(p_W);
      ASSERT_TRUE(pixel.has_value());
      const auto yz = laser.PixelToPlane(*pixel);
      ASSERT_TRUE(yz.has_value());
      EXPECT_NEAR((*yz - Eigen::Vector2d(y, z)).norm(), 0.0, 1e-9);  // metres
      const Eigen::Vector3d moved(-0.03, 0.0, 0.0);  // the scan moved camera and laser by d_laser_cam (5-7)
      EXPECT_NEAR((*laser.PixelToWorld(*pixel, moved) - (p_W + moved)).norm(), 0.0, 1e-9);
    }
  }
  EXPECT_THROW(CalibrateLaserPlane(points_P, truth_P, Eigen::Isometry3d(Eigen::Scaling(2.0))), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp

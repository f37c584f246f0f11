// The reference backends' own behaviour beyond the conformance suite: exact
// timing on a ManualClock, speed caps, timeouts, the workspace box, the
// gripper's object hook, the static laser's parameters, the thesis poses.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "common/eigen_expect.hpp"
#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/hardware/reference_backends.hpp"
#include "grasp/hardware/status.hpp"
#include "grasp/hardware/thesis_poses.hpp"

using grasp::testing::IsApprox;
using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

// Durations are one division of exactly representable metres by m/s: a few ulps.
constexpr double kTimeTolerance = 1e-12;
// Positions pass through X_BF · X_FT products.
constexpr double kPositionTolerance = 1e-12;
// Table 5-1 prints lengths to 0.01 mm.
constexpr double kTableRoundingM = 1e-5;

Eigen::Isometry3d At(double x, double y, double z) {
  return PoseFromXyzRpy({x, y, z}, {0.0, std::numbers::pi / 2.0, 0.0});
}

TEST(KinematicArm, MoveTakesDistanceOverSpeed) {
  ManualClock clock(5.0);
  KinematicArm arm(KinematicArmOptions{}, clock);  // starts at (0.43, 0, 0.316), pitch 90°
  ASSERT_TRUE(arm.MoveTo(At(0.43, 0.3, 0.316), 0.03).IsOk());  // v_laser = 30 mm/s, Table 5-1
  EXPECT_NEAR(clock.NowS(), 5.0 + 10.0, kTimeTolerance);
}

TEST(KinematicArm, SpeedIsCappedAtTheMaximum) {
  ManualClock clock;
  KinematicArmOptions options;
  options.max_speed_mps = 0.5;
  KinematicArm arm(options, clock);
  ASSERT_TRUE(arm.MoveTo(At(0.43, 0.3, 0.316), 10.0).IsOk());
  EXPECT_NEAR(clock.NowS(), 0.3 / 0.5, kTimeTolerance);
}

TEST(KinematicArm, PureRotationIsLimitedByAngularSpeed) {
  ManualClock clock;
  KinematicArmOptions options;
  options.max_angular_speed_radps = 0.5;
  KinematicArm arm(options, clock);
  const Eigen::Isometry3d goal = PoseFromXyzRpy({0.43, 0.0, 0.316}, {0.0, std::numbers::pi / 2.0, std::numbers::pi / 2.0});
  ASSERT_TRUE(arm.MoveTo(goal, 0.1).IsOk());
  EXPECT_NEAR(clock.NowS(), (std::numbers::pi / 2.0) / 0.5, 1e-9);  // angle from a quaternion: ~1e-15 rad
}

TEST(KinematicArm, TimeoutStopsPartWayWithAStatus) {
  ManualClock clock;
  KinematicArm arm(KinematicArmOptions{}, clock);
  const Status status = arm.MoveTo(At(0.43, 0.3, 0.316), 0.03, 4.0);
  EXPECT_EQ(status.code, StatusCode::kTimeout);
  EXPECT_NE(status.reason.find("timeout 4 s"), std::string::npos) << status.reason;
  EXPECT_NEAR(clock.NowS(), 4.0, kTimeTolerance);
  const Eigen::Vector3d p = arm.ReadToolPose().X_BT.translation();
  EXPECT_NEAR(p.y(), 0.12, kPositionTolerance);  // 4 s at 30 mm/s
  EXPECT_NEAR(p.x(), 0.43, kPositionTolerance);
}

TEST(KinematicArm, OutOfReachTakesNoTimeAndNamesTheGoal) {
  ManualClock clock;
  KinematicArmOptions options;
  options.workspace_min_m = {-0.4, -0.4, 0.0};
  options.workspace_max_m = {0.5, 0.4, 0.6};
  KinematicArm arm(options, clock);
  const Status status = arm.MoveTo(At(0.45, 0.0, 0.7), 0.1);
  EXPECT_EQ(status.code, StatusCode::kOutOfReach);
  EXPECT_NE(status.reason.find("0.7000"), std::string::npos) << status.reason;
  EXPECT_EQ(clock.NowS(), 0.0);
}

TEST(KinematicArm, ToolThatLeavesTheBoxIsRefused) {
  ManualClock clock;
  KinematicArm arm(KinematicArmOptions{}, clock);
  Eigen::Isometry3d long_tool = Eigen::Isometry3d::Identity();
  long_tool.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);  // tool x points down at the start pose
  const Status status = arm.SetToolTransform(long_tool);
  EXPECT_EQ(status.code, StatusCode::kOutOfReach) << status.ToString();
  EXPECT_TRUE(IsApprox(arm.ToolTransform(), Eigen::Isometry3d::Identity()));
}

TEST(KinematicArm, OptionsAreValidatedByName) {
  ManualClock clock;
  KinematicArmOptions inverted;
  inverted.workspace_min_m = {0.0, 0.0, 0.5};
  inverted.workspace_max_m = {1.0, 1.0, 0.4};
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { KinematicArm arm(inverted, clock); }, "workspace_min_m"));
  KinematicArmOptions outside;
  outside.initial_X_BT = At(2.0, 0.0, 0.3);
  EXPECT_THROW(KinematicArm(outside, clock), InvalidArgumentError);
  KinematicArmOptions slow;
  slow.max_speed_mps = 0.0;
  EXPECT_THROW(KinematicArm(slow, clock), InvalidArgumentError);
}

TEST(KinematicGripper, JawsMoveAtTheirSpeed) {
  ManualClock clock;
  KinematicGripperOptions options;
  options.speed_mps = 0.07;
  KinematicGripper gripper(options, clock);
  ASSERT_TRUE(gripper.Close(26.0).IsOk());
  EXPECT_NEAR(clock.NowS(), 1.0, kTimeTolerance);  // 70 mm at 70 mm/s
  EXPECT_EQ(gripper.ReadState().width_m, 0.0);
  ASSERT_TRUE(gripper.Open().IsOk());
  EXPECT_NEAR(clock.NowS(), 2.0, kTimeTolerance);
}

TEST(KinematicGripper, HoldsAnObjectPlacedBetweenTheJaws) {
  ManualClock clock;
  KinematicGripper gripper(KinematicGripperOptions{}, clock);
  gripper.SetObjectBetweenJaws(0.0505);  // the thesis's 50.5 mm cube, §8.2
  EXPECT_FALSE(gripper.ReadState().holding) << "open jaws hold nothing";
  ASSERT_TRUE(gripper.Close(26.0).IsOk());
  GripperState state = gripper.ReadState();
  EXPECT_TRUE(state.holding);
  EXPECT_DOUBLE_EQ(state.width_m, 0.0505);
  ASSERT_TRUE(gripper.Open().IsOk());
  state = gripper.ReadState();
  EXPECT_FALSE(state.holding);
  EXPECT_DOUBLE_EQ(state.width_m, 0.070);
  gripper.RemoveObject();
  ASSERT_TRUE(gripper.Close(26.0).IsOk());
  EXPECT_FALSE(gripper.ReadState().holding);
}

TEST(KinematicGripper, TooMuchForceIsOutOfRangeAndNothingMoves) {
  ManualClock clock;
  KinematicGripper gripper(KinematicGripperOptions{}, clock);
  const Status status = gripper.Close(40.0);
  EXPECT_EQ(status.code, StatusCode::kOutOfRange);
  EXPECT_NE(status.reason.find("26 N"), std::string::npos) << status.reason;
  EXPECT_DOUBLE_EQ(gripper.ReadState().width_m, 0.070);
  EXPECT_EQ(clock.NowS(), 0.0);
}

TEST(KinematicGripper, HookRejectsAnObjectWiderThanTheOpening) {
  ManualClock clock;
  KinematicGripper gripper(KinematicGripperOptions{}, clock);
  EXPECT_THROW(gripper.SetObjectBetweenJaws(0.085), InvalidArgumentError);  // the 85 mm block face
  ASSERT_TRUE(gripper.Close(10.0).IsOk());
  EXPECT_THROW(gripper.SetObjectBetweenJaws(0.02), InvalidArgumentError);
  KinematicGripperOptions bad;
  bad.gripper.max_opening_m = -0.01;
  EXPECT_THROW(KinematicGripper(bad, clock), InvalidArgumentError);
}

TEST(StaticLaser, ParametersNeedBothPositionAndOrientation) {
  ManualClock clock;
  BackendParams params("test.laser");
  params.SetList("xyz_m", {"0", "0", "0.1"});
  EXPECT_THROW(StaticLaser(BackendContext{params, clock, {}}), InvalidArgumentError);
  BackendParams on("test.laser");
  on.SetScalar("on", "true");
  EXPECT_TRUE(StaticLaser(BackendContext{on, clock, {}}).IsOn());
}

TEST(ThesisPoses, Table51ToolTranslations) {
  const Eigen::Isometry3d grasping = ThesisToolTransform(ThesisTool::kGrasping);
  EXPECT_TRUE(IsApprox(grasping.translation(), Eigen::Vector3d(0.10224, -0.10224, 0.0261), 1e-12));
  // |(x, y)| is L_g = 144.59 mm of eq. (4-2).
  EXPECT_NEAR(grasping.translation().head<2>().norm(), 0.14459, kTableRoundingM);
  // −45° about z: x maps to (cos 45°, −sin 45°, 0).
  const Eigen::Vector3d x_axis = grasping.linear() * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(IsApprox(x_axis, Eigen::Vector3d(std::sqrt(0.5), -std::sqrt(0.5), 0.0), 1e-12));
  EXPECT_TRUE(IsApprox(ThesisToolTransform(ThesisTool::kImageCapture).translation(),
                       Eigen::Vector3d(0.0, 0.0, -0.01008), 1e-12));
  const Eigen::Isometry3d pose_tool = ThesisToolTransform(ThesisTool::kPoseImageCapture);
  EXPECT_TRUE(IsApprox(pose_tool.linear(), Eigen::Matrix3d::Identity(), 1e-15));
  EXPECT_TRUE(IsApprox(pose_tool.translation(), Eigen::Vector3d(0.088, -0.088, 0.0269), 1e-12));
}

TEST(ThesisPoses, StartAndPosePositionsPointTheToolDown) {
  for (const Eigen::Isometry3d& X : {ThesisStartPose(), ThesisPosePositionPose()}) {
    // Pitch 90°: the tool's x axis (CRS approach) points along −z of the base.
    EXPECT_TRUE(IsApprox(X.linear() * Eigen::Vector3d::UnitX(), Eigen::Vector3d(0, 0, -1), 1e-12));
  }
  EXPECT_TRUE(IsApprox(ThesisStartPose().translation(), Eigen::Vector3d(0.430, 0.0, 0.316), 1e-12));
  EXPECT_TRUE(IsApprox(ThesisPosePositionPose().translation(), Eigen::Vector3d(0.666, 0.020, 0.410), 1e-12));
}

TEST(ThesisPoses, LaserPoseIsEquation44) {
  const Eigen::Isometry3d X = ThesisLaserPose();
  // 1e-12: a determinant of cos/sin entries rounded to double, a few ulps of 1.
  EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-12);
  EXPECT_NEAR(X.translation().head<2>().norm(), 0.155, 1e-12);  // L_l
  // The plane normal z_L is (cos 30°, sin 30°, 0) in the flange frame.
  EXPECT_TRUE(IsApprox(X.linear().col(2), Eigen::Vector3d(std::sqrt(3.0) / 2.0, 0.5, 0.0), 1e-12));
}

TEST(Status, NamesTheCodeAndReason) {
  EXPECT_EQ(Status::Ok().ToString(), "ok");
  EXPECT_EQ(Status::Failure(StatusCode::kNoFrame, "folder empty").ToString(), "no frame: folder empty");
  EXPECT_FALSE(Status::Failure(StatusCode::kFault, "x").IsOk());
}

TEST(ManualClock, WaitsAdvanceTimeAndNeverGoBack) {
  ManualClock clock(1.0);
  clock.SleepFor(0.5);
  EXPECT_EQ(clock.NowS(), 1.5);
  clock.SleepUntil(1.0);  // already past
  EXPECT_EQ(clock.NowS(), 1.5);
  clock.Advance(0.25);
  EXPECT_EQ(clock.NowS(), 1.75);
  EXPECT_THROW(clock.Advance(-1.0), InvalidArgumentError);
  EXPECT_THROW(clock.SleepUntil(std::numeric_limits<double>::infinity()), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp

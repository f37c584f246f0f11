// Workcell frames (§4.2): the thesis transforms (4-1 … 4-4), the typed
// composition and the frame graph.
#include "grasp/camera/frames.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <concepts>

#include "common/eigen_expect.hpp"
#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"

using grasp::testing::IsApprox;
using grasp::testing::MaxAbsDiffWithin;
using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

using ::testing::HasSubstr;
constexpr double kTight = 1e-15;  // exact values from cos/sin of π/4, π/6 in double

// Built from exact cos/sin of π/4 and π/6: orthonormal to a few ulps.
constexpr double kRotationRoundoff = 1e-14;

TEST(WorkcellFrames, WorldRobotBaseIs41) {
  const Eigen::Matrix4d H = RobotBaseInWorld().Matrix();
  Eigen::Matrix4d expected = Eigen::Matrix4d::Identity();
  expected(0, 0) = -1.0;
  expected(1, 1) = -1.0;
  EXPECT_EQ(H, expected);
  // Its own inverse: the x and y axes are opposed, z shared.
  EXPECT_TRUE(MaxAbsDiffWithin(RobotBaseInWorld().X() * RobotBaseInWorld().X(), Eigen::Matrix4d::Identity(), kTight));
}

TEST(WorkcellFrames, GripperIs42WithThesisValues) {
  const Eigen::Matrix4d H = GripperInRobot().Matrix();
  const double c = std::sqrt(0.5);
  EXPECT_NEAR(H(0, 0), c, kTight);
  EXPECT_NEAR(H(0, 1), -c, kTight);
  EXPECT_NEAR(H(1, 0), c, kTight);
  EXPECT_NEAR(H(1, 1), c, kTight);
  EXPECT_EQ(H(2, 2), 1.0);
  EXPECT_NEAR(H(0, 3), 0.14459 / std::sqrt(2.0), kTight);  // L_g/√2
  EXPECT_NEAR(H(1, 3), 0.14459 / std::sqrt(2.0), kTight);
  EXPECT_EQ(H(2, 3), 0.0261);                                 // t_zg = 26.1 mm
  EXPECT_NEAR(std::hypot(H(0, 3), H(1, 3)), 0.14459, 1e-15);  // L_g in the Z_r plane
  EXPECT_TRUE(IsRotation(H.topLeftCorner<3, 3>(), kRotationRoundoff));
}

TEST(WorkcellFrames, CameraIs43WithOffsets) {
  MountModel o;
  o.camera_to_tool_centre_x_m = 0.012;
  o.camera_to_tool_centre_y_m = -0.034;
  const Eigen::Matrix4d H = CameraInRobot(o).Matrix();
  const double c = std::sqrt(0.5);
  Eigen::Matrix3d R;
  R << 0, c, -c, 0, c, c, 1, 0, 0;
  EXPECT_NEAR((H.topLeftCorner<3, 3>() - R).norm(), 0.0, kTight);
  EXPECT_NEAR(H(0, 3), -0.034 / std::sqrt(2.0), kTight);
  EXPECT_NEAR(H(1, 3), -0.034 / std::sqrt(2.0), kTight);
  EXPECT_NEAR(H(2, 3), 0.0261 + 0.012, kTight);  // t_zg + cameraToToolCenter_x
  // Defaults: no offsets, the camera at t_zg on Z_r.
  EXPECT_NEAR((CameraInRobot().X().translation() - Eigen::Vector3d(0, 0, 0.0261)).norm(), 0.0, kTight);
}

TEST(WorkcellFrames, LaserIs44WithThesisValues) {
  const Eigen::Matrix4d H = LaserInRobot().Matrix();
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  Eigen::Matrix3d R;
  R << -s, 0, c, c, 0, s, 0, 1, 0;
  EXPECT_NEAR((H.topLeftCorner<3, 3>() - R).norm(), 0.0, kTight);
  EXPECT_NEAR(H(0, 3), -0.155 / std::sqrt(2.0), kTight);  // −L_l/√2, L_l = 155 mm
  EXPECT_NEAR(H(1, 3), -0.155 / std::sqrt(2.0), kTight);
  EXPECT_EQ(H(2, 3), 0.0);
}

TEST(WorkcellFrames, OptionsRoundTripThroughYaml) {
  MountModel o;
  o.camera_to_tool_centre_x_m = 0.0105;
  const auto groups = std::vector<OptionGroup>{DescribeMountModel(o)};
  const std::string text = SaveOptionsYamlString(groups);
  MountModel back;
  back.gripper_length_m = 0.0;
  auto back_groups = std::vector<OptionGroup>{DescribeMountModel(back)};
  LoadOptionsYamlString(text, "frames.yaml", back_groups);
  EXPECT_EQ(back.camera_to_tool_centre_x_m, 0.0105);
  EXPECT_EQ(back.gripper_length_m, 0.14459);
  EXPECT_THROW(LoadOptionsYamlString("mounts:\n  laser_length_m: -1\n", "f", back_groups), InvalidArgumentError);
}

// ---- typed composition ----

template <typename A, typename B>
concept Composable = requires(const A& a, const B& b) {
  a* b;
};

using X_WR_t = FramePose<Frame::kWorld, Frame::kRobot>;
using X_RC_t = FramePose<Frame::kRobot, Frame::kCamera>;
using X_CR_t = FramePose<Frame::kCamera, Frame::kRobot>;

static_assert(Composable<X_WR_t, X_RC_t>, "X_WR * X_RC composes");
static_assert(!Composable<X_WR_t, X_CR_t>, "X_WR * X_CR must not compile");
static_assert(!Composable<X_RC_t, X_WR_t>, "X_RC * X_WR must not compile");
static_assert(std::same_as<decltype(X_WR_t() * X_RC_t()), FramePose<Frame::kWorld, Frame::kCamera>>);
static_assert(std::same_as<decltype(X_RC_t().inverse()), X_CR_t>);
static_assert(Composable<X_RC_t, FramePoint<Frame::kCamera>>);
static_assert(!Composable<X_RC_t, FramePoint<Frame::kRobot>>, "a point in r cannot be mapped by X_RC");

TEST(FramePose, ComposesAndMapsPoints) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  a.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  a.translation() << 1, 2, 3;
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.rotate(Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitX()));
  b.translation() << -0.5, 0.1, 0.2;
  const X_WR_t X_WR(a);
  const X_RC_t X_RC(b);
  const auto X_WC = X_WR * X_RC;
  EXPECT_TRUE(IsApprox(X_WC.X(), a * b, 1e-15));
  const FramePoint<Frame::kCamera> p_C{Eigen::Vector3d(0.1, -0.2, 0.3)};
  const FramePoint<Frame::kWorld> p_W = X_WC * p_C;
  // 1e-15 m: a few ulps of the 0.3 m coordinates.
  EXPECT_NEAR((p_W.p - a * (b * p_C.p)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(((X_WC.inverse() * p_W).p - p_C.p).norm(), 0.0, 1e-15);
}

// ---- the frame graph ----

TEST(FrameGraph, ComposesAlongTheWorkcellTree) {
  const auto X_RbR = RobotInRobotBase({0.3, -0.1, 0.45}, {M_PI, 0.2, -0.4});
  const FrameGraph graph = MakeWorkcellFrameGraph({}, X_RbR);
  const auto X_WC = graph.Get<Frame::kWorld, Frame::kCamera>();
  const auto expected = RobotBaseInWorld() * X_RbR * CameraInRobot();
  EXPECT_TRUE(IsApprox(X_WC.X(), expected.X(), 1e-14));
  // Reverse direction and sibling frames.
  EXPECT_TRUE(IsApprox(graph.Get(Frame::kCamera, Frame::kWorld), expected.X().inverse(), 1e-14));
  const Eigen::Isometry3d X_GL = graph.Get(Frame::kGripper, Frame::kLaser);
  EXPECT_TRUE(IsApprox(X_GL, GripperInRobot().X().inverse() * LaserInRobot().X(), 1e-14));
  const std::vector<Frame> path = graph.Path(Frame::kWorld, Frame::kLaser);
  EXPECT_EQ(path, (std::vector<Frame>{Frame::kWorld, Frame::kRobotBase, Frame::kRobot, Frame::kLaser}));
  EXPECT_TRUE(IsApprox(graph.Get(Frame::kRobot, Frame::kRobot), Eigen::Isometry3d::Identity()));
}

TEST(FrameGraph, RejectsLoopsDisconnectedFramesAndNonRigidTransforms) {
  FrameGraph graph = MakeWorkcellFrameGraph({}, RobotInRobotBase({0, 0, 0.5}, {0, 0, 0}));
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { (void)graph.Get(Frame::kWorld, Frame::kObject); },
                                                      "no chain of transforms from w to o"));
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] { graph.Set(Frame::kWorld, Frame::kCamera, Eigen::Isometry3d::Identity()); }, "w - rb - r - c", "loop"));
  Eigen::Isometry3d shear = Eigen::Isometry3d::Identity();
  shear.matrix()(0, 1) = 0.1;
  EXPECT_THROW(graph.Set(Frame::kWorld, Frame::kObject, shear), InvalidArgumentError);
  EXPECT_THROW(graph.Set(Frame::kWorld, Frame::kWorld, Eigen::Isometry3d::Identity()), InvalidArgumentError);
  // Replacing an existing transform (in the other direction) is allowed.
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation() << 0.1, 0.2, 0.3;
  graph.Set(Frame::kRobot, Frame::kRobotBase, moved);
  EXPECT_TRUE(IsApprox(graph.Get(Frame::kRobotBase, Frame::kRobot), moved.inverse(), 1e-15));
  graph.Set(Frame::kWorld, Frame::kObject, moved);
  EXPECT_TRUE(graph.Connected(Frame::kObject, Frame::kCamera));
}

TEST(FrameGraph, FrameNamesAreTheThesisLetters) {
  EXPECT_STREQ(FrameName(Frame::kWorld), "w");
  EXPECT_STREQ(FrameName(Frame::kRobotBase), "rb");
  EXPECT_STREQ(FrameName(Frame::kGripper), "g");
  EXPECT_STREQ(FrameName(Frame::kPoseCamera), "p");
  EXPECT_STREQ(FrameName(Frame::kTarget), "t");
}

TEST(FrameGraph, RobotPoseFromControllerAngles) {
  // R = Rz(yaw) Ry(pitch) Rx(roll).
  const auto X = RobotInRobotBase({1, 2, 3}, {0.1, 0.2, 0.3});
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  // 1e-15: a few ulps of unit-size rotation entries.
  EXPECT_NEAR((X.X().linear() - R).norm(), 0.0, 1e-15);
  EXPECT_EQ(X.X().translation(), Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(RobotInRobotBase({std::nan(""), 0, 0}, {0, 0, 0}), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp

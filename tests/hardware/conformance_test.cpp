// The conformance suite: the same properties of each device interface, run
// against every backend — the built-in reference ones (kinematic arm and
// gripper, static laser), the replay camera, and the devices of a test
// plug-in loaded by path (test_plugin/). A new backend joins by adding a case.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "device_conformance.hpp"
#include "grasp/core/error.hpp"
#include "grasp/hardware/reference_backends.hpp"
#include "grasp/hardware/registry.hpp"
#include "grasp/hardware/replay_camera.hpp"
#include "grasp/hardware/thesis_poses.hpp"
#include "test_util.hpp"

namespace grasp {
namespace {

// Backends registered by the built-ins plus the test plug-in, loaded by path once.
const BackendRegistry& AllBackends() {
  static const BackendRegistry registry = [] {
    BackendRegistry r = BuiltinBackends();
    r.LoadPlugin(GRASP_TEST_PLUGIN_PATH);
    return r;
  }();
  return registry;
}

BackendParams Params(std::vector<std::pair<std::string, std::string>> scalars) {
  BackendParams params("conformance");
  for (auto& [key, value] : scalars) params.SetScalar(key, value);
  return params;
}

// ---------------------------------------------------------------- Arm

struct ArmCase {
  std::string name;
  std::function<std::unique_ptr<Arm>(Clock&)> make;
  Eigen::Isometry3d reachable_X_BT;    // a goal every instance of this backend can reach from power-on
  Eigen::Isometry3d unreachable_X_BT;  // a goal it cannot
};

std::vector<ArmCase> ArmCases() {
  return {
      {"kinematic_builtin", [](Clock& clock) { return std::make_unique<KinematicArm>(KinematicArmOptions{}, clock); },
       PoseFromXyzRpy({0.35, 0.10, 0.20}, {0.1, 1.4, -0.3}), PoseFromXyzRpy({0.0, 0.0, -0.2}, {0.0, 0.0, 0.0})},
      {"kinematic_registry",
       [](Clock& clock) {
         const BackendParams params = Params({});
         return AllBackends().MakeArm("kinematic", BackendContext{params, clock, {}});
       },
       ThesisPosePositionPose(), PoseFromXyzRpy({2.0, 0.0, 0.3}, {0.0, 0.0, 0.0})},
      {"plugin_arm",
       [](Clock& clock) {
         const BackendParams params = Params({{"reach_m", "0.8"}});
         return AllBackends().MakeArm("plugin_arm", BackendContext{params, clock, {}});
       },
       PoseFromXyzRpy({0.2, -0.2, 0.4}, {0.0, 0.5, 0.0}), PoseFromXyzRpy({0.0, 0.0, 1.5}, {0.0, 0.0, 0.0})},
  };
}

class ArmConformance : public ::testing::TestWithParam<ArmCase> {
 protected:
  void SetUp() override { arm_ = GetParam().make(clock_); }
  ManualClock clock_;
  std::unique_ptr<Arm> arm_;
};

TEST_P(ArmConformance, ReportsARigidPoseAtPowerOn) {
  const PoseReading reading = arm_->ReadToolPose();
  ASSERT_TRUE(reading.status.IsOk()) << reading.status.ToString();
  EXPECT_TRUE(IsRigid(reading.X_BT));
  EXPECT_TRUE(PosesNear(arm_->ToolTransform(), Eigen::Isometry3d::Identity(), 0.0));
}

TEST_P(ArmConformance, ArrivesAtAReachableGoal) {
  const double start_s = clock_.NowS();
  const Status status = arm_->MoveTo(GetParam().reachable_X_BT, 0.1);
  ASSERT_TRUE(status.IsOk()) << status.ToString();
  const PoseReading reading = arm_->ReadToolPose();
  ASSERT_TRUE(reading.status.IsOk());
  EXPECT_TRUE(PosesNear(reading.X_BT, GetParam().reachable_X_BT, kPoseTolerance));
  EXPECT_GT(clock_.NowS(), start_s) << "a move of non-zero length takes time on the clock";
}

TEST_P(ArmConformance, OutOfReachIsAStatusAndTheArmStays) {
  const Eigen::Isometry3d before = arm_->ReadToolPose().X_BT;
  const Status status = arm_->MoveTo(GetParam().unreachable_X_BT, 0.1);
  EXPECT_EQ(status.code, StatusCode::kOutOfReach) << status.ToString();
  EXPECT_FALSE(status.reason.empty());
  EXPECT_TRUE(PosesNear(arm_->ReadToolPose().X_BT, before, 0.0));
}

TEST_P(ArmConformance, InvalidArgumentsThrowAndTheArmStays) {
  const Eigen::Isometry3d before = arm_->ReadToolPose().X_BT;
  const Eigen::Isometry3d goal = GetParam().reachable_X_BT;
  Eigen::Isometry3d nan_pose = goal;
  nan_pose.translation().x() = kNaN;
  Eigen::Isometry3d scaled = goal;
  scaled.linear() *= 1.01;
  Eigen::Isometry3d sheared = goal;
  sheared.linear()(0, 1) += 0.05;
  Eigen::Isometry3d mirrored = goal;
  mirrored.linear().col(0) *= -1.0;  // orthonormal but det = -1
  EXPECT_THROW((void)arm_->MoveTo(nan_pose, 0.1), InvalidArgumentError);
  EXPECT_THROW((void)arm_->MoveTo(scaled, 0.1), InvalidArgumentError);
  EXPECT_THROW((void)arm_->MoveTo(sheared, 0.1), InvalidArgumentError);
  EXPECT_THROW((void)arm_->MoveTo(mirrored, 0.1), InvalidArgumentError);
  for (const double speed : {0.0, -0.1, kNaN, kInf}) {
    EXPECT_THROW((void)arm_->MoveTo(goal, speed), InvalidArgumentError) << "speed " << speed;
  }
  for (const double timeout : {0.0, -1.0, kNaN}) {
    EXPECT_THROW((void)arm_->MoveTo(goal, 0.1, timeout), InvalidArgumentError) << "timeout " << timeout;
  }
  EXPECT_THROW((void)arm_->SetToolTransform(scaled), InvalidArgumentError);
  EXPECT_TRUE(PosesNear(arm_->ReadToolPose().X_BT, before, 0.0));
}

TEST_P(ArmConformance, ToolTransformMovesTheToolNotTheFlange) {
  const Eigen::Isometry3d X_BT_before = arm_->ReadToolPose().X_BT;
  const Eigen::Isometry3d X_FT = ThesisToolTransform(ThesisTool::kImageCapture);
  const Status status = arm_->SetToolTransform(X_FT);
  ASSERT_TRUE(status.IsOk()) << status.ToString();
  EXPECT_TRUE(PosesNear(arm_->ToolTransform(), X_FT, 0.0));
  // Old tool was the identity, so the flange is X_BT_before.
  EXPECT_TRUE(PosesNear(arm_->ReadToolPose().X_BT, X_BT_before * X_FT, kPoseTolerance));
  // And moves now position the new tool.
  ASSERT_TRUE(arm_->MoveTo(GetParam().reachable_X_BT, 0.1).IsOk());
  EXPECT_TRUE(PosesNear(arm_->ReadToolPose().X_BT, GetParam().reachable_X_BT, kPoseTolerance));
}

INSTANTIATE_TEST_SUITE_P(Backends, ArmConformance, ::testing::ValuesIn(ArmCases()),
                         [](const auto& case_info) { return case_info.param.name; });

// ---------------------------------------------------------------- Gripper

struct GripperCase {
  std::string name;
  std::function<std::unique_ptr<Gripper>(Clock&)> make;
  double open_width_m;
};

std::vector<GripperCase> GripperCases() {
  return {
      {"kinematic_builtin",
       [](Clock& clock) { return std::make_unique<KinematicGripper>(KinematicGripperOptions{}, clock); }, 0.070},
      {"kinematic_registry",
       [](Clock& clock) {
         // The opening is the cell's: a cell with 65 mm jaws.
         static const WorkcellModel cell = [] {
           WorkcellModel m;
           m.gripper.max_opening_m = 0.065;
           return m;
         }();
         const BackendParams params = Params({{"speed_mps", "0.2"}});
         return AllBackends().MakeGripper("kinematic", BackendContext{params, clock, {}, cell});
       },
       0.065},
      {"plugin_gripper",
       [](Clock& clock) {
         const BackendParams params = Params({{"open_width_m", "0.06"}});
         return AllBackends().MakeGripper("plugin_gripper", BackendContext{params, clock, {}});
       },
       0.06},
  };
}

// Widths are assigned, never accumulated.
constexpr double kWidthTolerance = 1e-12;

class GripperConformance : public ::testing::TestWithParam<GripperCase> {
 protected:
  void SetUp() override { gripper_ = GetParam().make(clock_); }
  ManualClock clock_;
  std::unique_ptr<Gripper> gripper_;
};

TEST_P(GripperConformance, OpensToItsOpenWidth) {
  ASSERT_TRUE(gripper_->Close(20.0).IsOk());
  const Status status = gripper_->Open();
  ASSERT_TRUE(status.IsOk()) << status.ToString();
  const GripperState state = gripper_->ReadState();
  ASSERT_TRUE(state.status.IsOk());
  EXPECT_NEAR(state.width_m, GetParam().open_width_m, kWidthTolerance);
  EXPECT_FALSE(state.holding);
}

TEST_P(GripperConformance, ClosingOnNothingNarrowsAndHoldsNothing) {
  ASSERT_TRUE(gripper_->Open().IsOk());
  const double open_width = gripper_->ReadState().width_m;
  const Status status = gripper_->Close(26.0);  // the thesis's grip force, §3.1
  ASSERT_TRUE(status.IsOk()) << status.ToString();
  const GripperState state = gripper_->ReadState();
  ASSERT_TRUE(state.status.IsOk());
  EXPECT_LT(state.width_m, open_width);
  EXPECT_GE(state.width_m, 0.0);
  EXPECT_FALSE(state.holding);
}

TEST_P(GripperConformance, InvalidForceThrows) {
  for (const double force : {0.0, -5.0, kNaN, kInf}) {
    EXPECT_THROW((void)gripper_->Close(force), InvalidArgumentError) << "force " << force;
  }
  EXPECT_NEAR(gripper_->ReadState().width_m, GetParam().open_width_m, kWidthTolerance) << "jaws must not have moved";
}

INSTANTIATE_TEST_SUITE_P(Backends, GripperConformance, ::testing::ValuesIn(GripperCases()),
                         [](const auto& case_info) { return case_info.param.name; });

// ---------------------------------------------------------------- Laser

std::vector<LaserCase> LaserCases() {
  const Eigen::Isometry3d custom = PoseFromXyzRpy({0.01, -0.1, 0.02}, {0.0, 0.5, 2.0});
  return {
      {"static_builtin", [] { return std::make_unique<StaticLaser>(StaticLaserOptions{}); }, ThesisLaserPose()},
      {"static_registry",
       [] {
         ManualClock unused;
         BackendParams params("conformance");
         params.SetList("xyz_m", {"0.01", "-0.1", "0.02"});
         params.SetList("rpy_rad", {"0.0", "0.5", "2.0"});
         return AllBackends().MakeLaser("static", BackendContext{params, unused, {}});
       },
       custom},
  };
}

INSTANTIATE_TEST_SUITE_P(Backends, LaserConformance, ::testing::ValuesIn(LaserCases()),
                         [](const auto& case_info) { return case_info.param.name; });

// ---------------------------------------------------------------- Camera

// A folder of four 16 × 12 PNGs, written once for the whole suite.
std::filesystem::path ReplayFolder() {
  static const std::filesystem::path folder = [] {
    // One folder per process: ctest runs every case in a process of its own, in parallel.
    const std::filesystem::path dir =
        std::filesystem::path(::testing::TempDir()) / ("grasp_hw_conformance_replay_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    for (int i = 0; i < 4; ++i) {
      test::WriteSolidPng(dir / ("frame_" + std::to_string(i) + ".png"), 16, 12, 10 * i, 100, 200);
    }
    return dir;
  }();
  return folder;
}

std::vector<CameraCase> CameraCases() {
  return {
      {"replay_builtin",
       [](Clock& clock) {
         ReplayCameraOptions options;
         options.folder = ReplayFolder();
         options.calibration = {"eye_in_hand.yaml", "overhead"};
         return std::make_unique<ReplayCamera>(options, clock);
       },
       {"eye_in_hand.yaml", "overhead"}},
      {"replay_registry",
       [](Clock& clock) {
         BackendParams params = Params({{"folder", ReplayFolder().filename().string()}, {"grey", "true"}});
         return AllBackends().MakeCamera("replay", BackendContext{params, clock, ReplayFolder().parent_path()});
       },
       {}},
      {"plugin_camera",
       [](Clock& clock) {
         const BackendParams params = Params({{"width_px", "32"}});
         return AllBackends().MakeCamera("plugin_camera", BackendContext{params, clock, {}});
       },
       {}},
  };
}

INSTANTIATE_TEST_SUITE_P(Backends, CameraConformance, ::testing::ValuesIn(CameraCases()),
                         [](const auto& case_info) { return case_info.param.name; });

}  // namespace
}  // namespace grasp

// The workcell YAML: a full file with every device and a plug-in, relative
// paths, and each kind of bad input named by file and key.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/hardware/thesis_poses.hpp"
#include "grasp/hardware/workcell.hpp"
#include "test_util.hpp"

using grasp::testing::ThrownMessage;

namespace grasp {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& yaml) {
  return ThrownMessage([&] { (void)LoadWorkcellString(yaml, "cell.yaml", "/tmp", BuiltinBackends()); });
}

TEST(Workcell, LoadsEveryDeviceAndAPlugin) {
  const auto dir = test::ScratchDir();
  std::filesystem::create_directories(dir / "images");
  test::WriteSolidPng(dir / "images" / "view_0.png", 6, 4, 9, 8, 7);
  test::WriteText(dir / "cell.yaml", std::string(R"(
workcell:
  clock: manual
  plugins: [)") + GRASP_TEST_PLUGIN_PATH + R"(]
  arm: {backend: kinematic, params: {max_speed_mps: 0.25, workspace_min_m: [-0.4, -0.4, 0.0],
        workspace_max_m: [0.5, 0.4, 0.6]}}
  gripper: {backend: kinematic, params: {speed_mps: 0.1}}
  laser: {backend: static, params: {on: true}}
  cameras:
    eye_in_hand: {backend: replay, params: {folder: images, calibration_file: cal.yaml, calibration_name: overhead}}
    pose: {backend: plugin_camera, params: {width_px: 20, height_px: 10}}
)");
  const Workcell cell = LoadWorkcell(dir / "cell.yaml");
  EXPECT_EQ(cell.source, dir / "cell.yaml");
  // The arm's parameters were applied: 0.1 m at the capped 0.25 m/s, and the smaller box.
  const double start_s = cell.clock->NowS();
  ASSERT_TRUE(cell.GetArm().MoveTo(PoseFromXyzRpy({0.43, 0.1, 0.316}, {0, 1.5707963267948966, 0}), 1.0).IsOk());
  EXPECT_NEAR(cell.clock->NowS() - start_s, 0.1 / 0.25, 1e-12);  // manual clock: exact
  EXPECT_EQ(cell.GetArm().MoveTo(ThesisPosePositionPose(), 0.1).code, StatusCode::kOutOfReach);
  EXPECT_DOUBLE_EQ(cell.GetGripper().ReadState().width_m, 0.07);
  EXPECT_TRUE(cell.GetLaser().IsOn());
  const CaptureResult view = cell.GetCamera("eye_in_hand").Capture();
  ASSERT_TRUE(view.status.IsOk()) << view.status.ToString();
  EXPECT_EQ(view.image.At(0, 0, 0), 9);
  EXPECT_EQ(cell.GetCamera("eye_in_hand").Calibration().file, dir / "cal.yaml");
  EXPECT_EQ(cell.GetCamera("eye_in_hand").Calibration().name, "overhead");
  const CaptureResult pose_view = cell.GetCamera("pose").Capture();
  ASSERT_TRUE(pose_view.status.IsOk());
  EXPECT_EQ(pose_view.image.width, 20);
  EXPECT_THAT(cell.registry.PluginPaths(), ::testing::SizeIs(1));
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([&] { (void)cell.GetCamera("overhead"); }),
              HasSubstr("no camera 'overhead' (cameras: eye_in_hand, pose)"));
}

TEST(Workcell, DevicesAreOptional) {
  const Workcell cell = LoadWorkcellString("workcell: {laser: {backend: static}}", "cell.yaml", "/tmp", BuiltinBackends());
  EXPECT_EQ(cell.arm, nullptr);
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([&] { (void)cell.GetArm(); }),
              HasSubstr("cell.yaml: the workcell has no arm"));
  EXPECT_NE(dynamic_cast<SteadyClock*>(cell.clock.get()), nullptr) << "steady is the default clock";
}

TEST(Workcell, AGivenClockIsUsed) {
  auto clock = std::make_unique<ManualClock>(42.0);
  const Workcell cell = LoadWorkcellString("workcell: {clock: steady, gripper: {backend: kinematic}}", "cell.yaml",
                                           "/tmp", BuiltinBackends(), std::move(clock));
  ASSERT_TRUE(cell.GetGripper().Close(10.0).IsOk());
  // 1e-12 s: one division and one sum, a few ulps of 42 s.
  EXPECT_NEAR(cell.clock->NowS(), 42.0 + 0.070 / 0.1, 1e-12);
}

TEST(Workcell, UnknownKeysAreRejectedByName) {
  EXPECT_THAT(ErrorOf("robot: {}"), HasSubstr("cell.yaml: robot: unknown key (expected one of: cell, workcell)"));
  EXPECT_THAT(ErrorOf("workcell: {arms: {backend: kinematic}}"), HasSubstr("cell.yaml: workcell.arms: unknown key"));
  EXPECT_THAT(ErrorOf("workcell: {arm: {backend: kinematic, param: {}}}"),
              HasSubstr("cell.yaml: workcell.arm.param: unknown key (expected one of: backend, params)"));
  EXPECT_THAT(ErrorOf("workcell: {arm: {backend: kinematic, params: {max_sped_mps: 1}}}"),
              HasSubstr("cell.yaml: workcell.arm.params.max_sped_mps: unknown parameter for backend 'kinematic'"));
}

TEST(Workcell, BadValuesAreRejectedByName) {
  EXPECT_THAT(ErrorOf("workcell: {arm: {backend: kinematic, params: {max_speed_mps: fast}}}"),
              HasSubstr("cell.yaml: workcell.arm.params.max_speed_mps = fast: expected"));
  EXPECT_THAT(ErrorOf("workcell: {arm: {backend: kinematic, params: {max_speed_mps: -1}}}"),
              HasSubstr("cell.yaml: workcell.arm.params.max_speed_mps = -1: expected a finite value > 0 m/s"));
  EXPECT_THAT(ErrorOf("workcell: {arm: {backend: kinematic, params: {workspace_min_m: [0, 0]}}}"),
              HasSubstr("workcell.arm.params.workspace_min_m = [0, 0]: expected a list of 3 finite numbers"));
  EXPECT_THAT(ErrorOf("workcell: {arm: {backend: kinematic, params: {initial_xyz_m: {x: 1}}}}"),
              HasSubstr("workcell.arm.params.initial_xyz_m: expected a scalar or a flat list"));
  EXPECT_THAT(ErrorOf("workcell: {arm: {backend: mujoco}}"),
              HasSubstr("cell.yaml: workcell.arm.backend = mujoco: unknown arm backend (registered: kinematic)"));
  EXPECT_THAT(ErrorOf("workcell: {arm: {params: {}}}"), HasSubstr("cell.yaml: workcell.arm: missing key 'backend'"));
  EXPECT_THAT(ErrorOf("workcell: {clock: fast}"), HasSubstr("workcell.clock = fast: expected steady or manual"));
  EXPECT_THAT(ErrorOf("workcell: {plugins: lib.so}"), HasSubstr("workcell.plugins: expected a list of paths"));
  EXPECT_THAT(ErrorOf("workcell: {cameras: {eye: {backend: replay}}}"),
              HasSubstr("workcell.cameras.eye.params.folder is missing"));
  EXPECT_THAT(ErrorOf("workcell: [1, 2]"), HasSubstr("cell.yaml: workcell: expected a mapping"));
  EXPECT_THAT(ErrorOf("- 1"), HasSubstr("cell.yaml: expected a mapping with the key 'workcell'"));
}

// Found by the workcell_yaml fuzz target (tests/fuzz/regressions/workcell_yaml/):
// a key that is a mapping or a list escaped as yaml-cpp's "bad conversion".
TEST(Workcell, KeysThatAreNotTextAreRejectedByName) {
  EXPECT_THAT(ErrorOf("{{}}"), HasSubstr("cell.yaml: expected text keys"));
  EXPECT_THAT(ErrorOf("workcell: {cameras: {[eye]: {backend: replay}}}"),
              HasSubstr("cell.yaml: workcell.cameras: expected text keys"));
  EXPECT_THAT(ErrorOf("workcell: {arm: {backend: kinematic, params: {? [a]: 1}}}"),
              HasSubstr("cell.yaml: workcell.arm.params: expected text keys"));
  EXPECT_THROW((void)LoadWorkcellString("workcell: {clock: steady, {a: 1}: {backend: kinematic}}", "cell.yaml", "/tmp",
                                        BuiltinBackends()),
               InvalidArgumentError);
}

TEST(Workcell, FileProblemsAreFileErrors) {
  EXPECT_THROW((void)LoadWorkcell("/no/such/cell.yaml"), FileError);
  EXPECT_THAT(ErrorOf("workcell: {arm: [unclosed"), HasSubstr("cell.yaml: YAML error at line 1"));
  EXPECT_THROW((void)LoadWorkcellString("workcell: {arm: [unclosed", "x", "/tmp", BuiltinBackends()), FileError);
  EXPECT_THAT(ErrorOf("workcell: {plugins: [missing_plugin.so]}"),
              HasSubstr("/tmp/missing_plugin.so: plug-in file does not exist"));
  EXPECT_THAT(ErrorOf("workcell: {cameras: {eye: {backend: replay, params: {folder: no_such_images}}}}"),
              HasSubstr("/tmp/no_such_images: replay image folder does not exist"));
}

}  // namespace
}  // namespace grasp

// BackendRegistry, BackendParams and the plug-in loader, including every
// refusal of the loader: missing file, not a library, missing symbols, ABI.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/hardware/reference_backends.hpp"
#include "grasp/hardware/registry.hpp"
#include "test_util.hpp"

using grasp::testing::ThrownMessage;

namespace grasp {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A user's own laser, registered by type.
class BlinkLaser final : public Laser {
 public:
  explicit BlinkLaser(const BackendContext& context) : power_mw_(context.params.Number("power_mw", 5.0, 0.0, 100.0)) {}
  double power_mw_;

 protected:
  Status DoSetOn(bool on) override {
    if (on && power_mw_ == 0.0) return Status::Failure(StatusCode::kFault, "no power");
    on_ = on;
    return Status::Ok();
  }
  bool DoIsOn() const override { return on_; }
  Eigen::Isometry3d DoPlanePose() const override { return Eigen::Isometry3d::Identity(); }

 private:
  bool on_ = false;
};

std::unique_ptr<Gripper> MakeUserGripper(const BackendContext& context) {
  KinematicGripperOptions options;
  options.gripper.max_opening_m = context.params.Number("opening_m", 0.05);
  return std::make_unique<KinematicGripper>(options, context.clock);
}

TEST(BackendRegistry, BuiltinsAreRegistered) {
  const BackendRegistry registry = BuiltinBackends();
  EXPECT_THAT(registry.ArmNames(), ElementsAre("kinematic"));
  EXPECT_THAT(registry.GripperNames(), ElementsAre("kinematic"));
  EXPECT_THAT(registry.LaserNames(), ElementsAre("static"));
  EXPECT_THAT(registry.CameraNames(), ElementsAre("replay"));
}

TEST(BackendRegistry, UsersRegisterByTypeAndByFunction) {
  BackendRegistry registry = BuiltinBackends();
  registry.Register<BlinkLaser>("blink");
  registry.RegisterGripper("user_gripper", &MakeUserGripper);
  ManualClock clock;
  BackendParams laser_params("test");
  laser_params.SetScalar("power_mw", "0");
  const auto laser = registry.MakeLaser("blink", BackendContext{laser_params, clock, {}});
  EXPECT_EQ(laser->SetOn(true).code, StatusCode::kFault);
  BackendParams gripper_params("test");
  gripper_params.SetScalar("opening_m", "0.04");
  const auto gripper = registry.MakeGripper("user_gripper", BackendContext{gripper_params, clock, {}});
  EXPECT_DOUBLE_EQ(gripper->ReadState().width_m, 0.04);
  EXPECT_THAT(registry.LaserNames(), ElementsAre("blink", "static"));
}

TEST(BackendRegistry, BadRegistrationsThrow) {
  BackendRegistry registry = BuiltinBackends();
  EXPECT_THAT(ThrownMessage([&] { registry.Register<KinematicArm>("kinematic"); }), HasSubstr("already registered"));
  EXPECT_THROW(registry.Register<BlinkLaser>(""), InvalidArgumentError);
  EXPECT_THROW(registry.Register<BlinkLaser>("two words"), InvalidArgumentError);
  EXPECT_THROW(registry.RegisterArm("empty", nullptr), InvalidArgumentError);
}

TEST(BackendRegistry, UnknownBackendListsTheRegisteredOnes) {
  const BackendRegistry registry = BuiltinBackends();
  ManualClock clock;
  const BackendParams params("test");
  EXPECT_THAT(ThrownMessage([&] {
                (void)registry.MakeArm("mujoco", BackendContext{params, clock, {}});
              }),
              HasSubstr("unknown arm backend 'mujoco' (registered: kinematic)"));
}

TEST(BackendRegistry, UnknownParameterIsRejectedByName) {
  const BackendRegistry registry = BuiltinBackends();
  ManualClock clock;
  BackendParams params("cell.yaml: workcell.gripper.params");
  params.SetScalar("speed_mpps", "0.06");
  const std::string message = ThrownMessage([&] {
    (void)registry.MakeGripper("kinematic", BackendContext{params, clock, {}});
  });
  EXPECT_THAT(message, HasSubstr("cell.yaml: workcell.gripper.params.speed_mpps: unknown parameter"));
  EXPECT_THAT(message, HasSubstr("speed_mps"));  // listed among the known ones
}

TEST(BackendParams, ValuesAreCheckedAndNamed) {
  BackendParams params("src");
  params.SetScalar("speed", "fast");
  params.SetScalar("count", "2.5");
  params.SetScalar("flag", "maybe");
  params.SetList("corner", {"1", "2"});
  params.SetList("bad_corner", {"1", "x", "3"});
  params.SetScalar("big", "7");
  params.SetScalar("plus", "+0.5");
  EXPECT_THAT(ThrownMessage([&] { (void)params.Number("speed", 1.0); }),
              HasSubstr("src.speed = fast: expected a finite number"));
  EXPECT_THAT(ThrownMessage([&] { (void)params.Integer("count", 1, 0, 10); }), HasSubstr("src.count = 2.5"));
  EXPECT_THAT(ThrownMessage([&] { (void)params.Flag("flag", false); }), HasSubstr("expected true or false"));
  EXPECT_THAT(ThrownMessage([&] { (void)params.Vector3("corner", Eigen::Vector3d::Zero()); }),
              HasSubstr("src.corner = [1, 2]: expected a list of 3 finite numbers"));
  EXPECT_THROW((void)params.Vector3("bad_corner", Eigen::Vector3d::Zero()), InvalidArgumentError);
  EXPECT_THAT(ThrownMessage([&] { (void)params.Number("big", 1.0, 0.0, 5.0); }),
              HasSubstr("expected a number in [0, 5]"));
  EXPECT_THROW((void)params.Number("corner", 1.0), InvalidArgumentError);  // a list is not a number
  EXPECT_DOUBLE_EQ(params.Number("plus", 0.0), 0.5);
  EXPECT_DOUBLE_EQ(params.Number("absent", 0.25), 0.25);
  EXPECT_EQ(params.Path("rel", "d", "/base"), "d");  // absent → default, untouched
  params.SetScalar("rel", "images");
  EXPECT_EQ(params.Path("rel", "", "/base"), std::filesystem::path("/base/images"));
}

TEST(PluginLoader, LoadsBackendsByPathOnce) {
  BackendRegistry registry = BuiltinBackends();
  registry.LoadPlugin(GRASP_TEST_PLUGIN_PATH);
  EXPECT_THAT(registry.CameraNames(), ElementsAre("plugin_camera", "replay"));
  EXPECT_THAT(registry.ArmNames(), ElementsAre("kinematic", "plugin_arm"));
  EXPECT_THAT(registry.GripperNames(), ElementsAre("kinematic", "plugin_gripper"));
  registry.LoadPlugin(GRASP_TEST_PLUGIN_PATH);  // again: nothing happens
  EXPECT_EQ(registry.PluginPaths().size(), 1u);
  // A copy keeps the library, so its devices work after the original is gone.
  std::unique_ptr<Camera> camera;
  ManualClock clock;
  const BackendParams params("test");
  {
    const BackendRegistry copy = registry;
    registry = BackendRegistry();
    camera = copy.MakeCamera("plugin_camera", BackendContext{params, clock, {}});
    const CaptureResult shot = camera->Capture();
    ASSERT_TRUE(shot.status.IsOk());
    EXPECT_EQ(shot.image.width, 64);
    camera.reset();  // before the last registry holding the plug-in goes
  }
}

TEST(PluginLoader, MissingFileNamesThePath) {
  BackendRegistry registry;
  const std::string message = ThrownMessage([&] { registry.LoadPlugin("/no/such/libplugin.so"); });
  EXPECT_THAT(message, HasSubstr("/no/such/libplugin.so: plug-in file does not exist"));
  EXPECT_THROW(registry.LoadPlugin("/no/such/libplugin.so"), FileError);
}

TEST(PluginLoader, NotASharedLibraryReportsDlerror) {
  const auto dir = test::ScratchDir();
  test::WriteText(dir / "libfake.so", "just text");
  BackendRegistry registry;
  EXPECT_THROW(registry.LoadPlugin(dir / "libfake.so"), FileError);
  const std::string message = ThrownMessage([&] { registry.LoadPlugin(dir / "libfake.so"); });
  EXPECT_THAT(message, HasSubstr("libfake.so: not a loadable shared library: "));
  EXPECT_THAT(message, HasSubstr("libfake.so"));
}

TEST(PluginLoader, LibraryWithoutTheVersionSymbolIsRefused) {
  BackendRegistry registry;
  EXPECT_THROW(registry.LoadPlugin(GRASP_NOT_A_PLUGIN_PATH), InvalidArgumentError);
  EXPECT_THAT(ThrownMessage([&] { registry.LoadPlugin(GRASP_NOT_A_PLUGIN_PATH); }),
              HasSubstr("missing entry point grasp_plugin_abi_version()"));
  EXPECT_TRUE(registry.PluginPaths().empty());
}

TEST(PluginLoader, MissingEntryPointIsRefused) {
  BackendRegistry registry;
  const std::string message = ThrownMessage([&] { registry.LoadPlugin(GRASP_TEST_PLUGIN_NO_ENTRY_PATH); });
  EXPECT_THAT(message, HasSubstr("grasp_test_plugin_no_entry"));
  EXPECT_THAT(message, HasSubstr("missing entry point grasp_register_backends"));
  EXPECT_TRUE(registry.PluginPaths().empty());
}

TEST(PluginLoader, AbiMismatchIsRefusedBeforeItsCodeRuns) {
  BackendRegistry registry;
  // The bad plug-in's entry point aborts: reaching it would kill the test.
  EXPECT_THAT(ThrownMessage([&] { registry.LoadPlugin(GRASP_TEST_PLUGIN_BAD_ABI_PATH); }),
              HasSubstr("plug-in ABI version 999, expected 2"));
  EXPECT_THROW(registry.LoadPlugin(GRASP_TEST_PLUGIN_BAD_ABI_PATH), InvalidArgumentError);
}

TEST(PluginLoader, FailedRegistrationLeavesTheRegistryUnchanged) {
  BackendRegistry registry = BuiltinBackends();
  registry.Register<BlinkLaser>("blink");
  registry.RegisterCamera("plugin_camera", [](const BackendContext&) -> std::unique_ptr<Camera> { return nullptr; });
  const std::string message = ThrownMessage([&] { registry.LoadPlugin(GRASP_TEST_PLUGIN_PATH); });
  EXPECT_THAT(message, HasSubstr("registering its backends failed"));
  EXPECT_THAT(message, HasSubstr("camera backend 'plugin_camera' is already registered"));
  EXPECT_THAT(registry.ArmNames(), ElementsAre("kinematic"));
  EXPECT_TRUE(registry.PluginPaths().empty());
}

TEST(BackendRegistry, FactoryReturningNothingIsAnError) {
  BackendRegistry registry;
  registry.RegisterCamera("null", [](const BackendContext&) -> std::unique_ptr<Camera> { return nullptr; });
  ManualClock clock;
  const BackendParams params("test");
  EXPECT_THROW((void)registry.MakeCamera("null", BackendContext{params, clock, {}}), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp

// The device conformance suite (tests/hardware/device_conformance.hpp) on the
// simulated camera and laser, made directly and through the registry.
#include <memory>
#include <vector>

#include "../hardware/device_conformance.hpp"
#include "common/expect_error.hpp"
#include "grasp/hardware/thesis_poses.hpp"
#include "grasp/sim/render_scene_builder.hpp"
#include "grasp/sim/sim_backends.hpp"
#include "grasp/sim/sim_devices.hpp"
#include "grasp/sim/views.hpp"

using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

const BackendRegistry& SimBackends() {
  static const BackendRegistry registry = [] {
    BackendRegistry r;
    RegisterSimBackends(r);
    return r;
  }();
  return registry;
}

// A small camera (64 × 48 px of 74 µm: the Dragonfly2's field at a tenth of the pixels) over the bare table.
SimCameraOptions SmallCamera() {
  SensorConstants sensor = Dragonfly2Icx424Sensor();
  sensor.width_px = 64;
  sensor.height_px = 48;
  sensor.ncx = sensor.nfx = 64;
  sensor.dx_m = sensor.dy_m = 74e-6;
  SimCameraOptions options;
  options.camera = NominalCamera(sensor, 6e-3);
  options.camera.SetPoseInWorld(OverheadCameraPose({-0.545, 0.0}));
  options.calibration = {"sim_cell.yaml", "overhead"};
  return options;
}

std::vector<CameraCase> SimCameraCases() {
  return {
      {"sim_camera_direct",
       [](Clock& clock) {
         SceneOptions scene;
         scene.cell.table.surface = TableSurface::kFlatTable;
         auto renderer = std::make_shared<const Renderer>(MakeWorkcellRenderScene(scene));
         return std::make_unique<SimCamera>(renderer, SmallCamera(), clock);
       },
       {"sim_cell.yaml", "overhead"}},
      {"sim_camera_registry",
       [](Clock& clock) {
         BackendParams params("conformance");
         params.SetScalar("object", "cube");
         params.SetScalar("seed", "2");
         params.SetScalar("view", "slanted:3");
         params.SetScalar("calibration_file", "cell.yaml");
         params.SetScalar("calibration_name", "slanted_3");
         static const WorkcellModel flat_cell = [] {  // the table is the cell's, not a camera parameter
           WorkcellModel cell;
           cell.table.surface = TableSurface::kFlatTable;
           return cell;
         }();
         return SimBackends().MakeCamera("sim_camera", BackendContext{params, clock, "/cells", flat_cell});
       },
       {"/cells/cell.yaml", "slanted_3"}},
  };
}

std::vector<LaserCase> SimLaserCases() {
  const Eigen::Isometry3d custom = PoseFromXyzRpy({0.02, -0.1, 0.03}, {0.0, 0.4, 1.0});
  return {
      {"sim_laser_direct",
       [] {
         SimLaserOptions options;
         options.X_FL = ThesisLaserPose();
         return std::make_unique<SimLaser>(options);
       },
       ThesisLaserPose()},
      {"sim_laser_registry",
       [] {
         ManualClock unused;
         BackendParams params("conformance");
         params.SetList("xyz_m", {"0.02", "-0.1", "0.03"});
         params.SetList("rpy_rad", {"0.0", "0.4", "1.0"});
         return SimBackends().MakeLaser("sim_laser", BackendContext{params, unused, {}});
       },
       custom},
  };
}

INSTANTIATE_TEST_SUITE_P(Sim, CameraConformance, ::testing::ValuesIn(SimCameraCases()),
                         [](const auto& case_info) { return case_info.param.name; });
INSTANTIATE_TEST_SUITE_P(Sim, LaserConformance, ::testing::ValuesIn(SimLaserCases()),
                         [](const auto& case_info) { return case_info.param.name; });

TEST(SimBackends, BadParametersNameTheKey) {
  ManualClock clock;
  BackendParams params("cell.yaml: workcell.camera.params");
  params.SetScalar("view", "slanted:12");
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] {
        (void)SimBackends().MakeCamera("sim_camera", BackendContext{params, clock, {}});
      },
      "cell.yaml: workcell.camera.params", "slanted:12"));
  BackendParams object("p");
  object.SetScalar("object", "teapot");
  EXPECT_THROW((void)SimBackends().MakeCamera("sim_camera", BackendContext{object, clock, {}}), InvalidArgumentError);
  BackendParams half("p");
  half.SetList("xyz_m", {"0", "0", "0"});
  EXPECT_THROW((void)SimBackends().MakeLaser("sim_laser", BackendContext{half, clock, {}}), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp

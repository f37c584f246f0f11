#include "grasp/sim/sim_backends.hpp"

#include <fmt/format.h>

#include <memory>
#include <string>

#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/hardware/reference_backends.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/render_scene_builder.hpp"
#include "grasp/sim/sim_devices.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/sim/views.hpp"

namespace grasp {
namespace {

std::unique_ptr<Camera> MakeSimCamera(const BackendContext& context) {
  const BackendParams& p = context.params;
  const std::string which = p.Text("camera", "eye_in_hand");
  if (which != "eye_in_hand" && which != "pose") {
    throw InvalidArgumentError(fmt::format("{}.camera = {}: expected eye_in_hand or pose", p.Source(), which));
  }
  const std::string object_name = p.Text("object", "block");
  ThesisObject object_id{};
  try {
    object_id = ThesisObjectFromName(object_name);
  } catch (const Error&) {
    throw InvalidArgumentError(fmt::format("{}.object = {}: expected a thesis object name", p.Source(), object_name));
  }
  const int seed = p.Integer("seed", 1, 0, 1 << 30);
  if (p.Has("surface")) {
    throw InvalidArgumentError(fmt::format(
        "{}.surface: the table is the cell's (set cell.table.surface: playfield or flat in the workcell file)",
        p.Source()));
  }
  ViewSpec view;
  try {
    view = ParseViewSpec(p.Text("view", which == "pose" ? "pose" : "overhead"));
  } catch (const InvalidArgumentError& e) {
    throw InvalidArgumentError(fmt::format("{}.{}", p.Source(), e.what()));
  }
  SimCameraOptions options;
  options.camera = which == "pose" ? SimPoseCamera() : SimEyeInHandCamera();
  options.render.pixel_noise_stddev = p.Number("pixel_noise", kSimPixelNoiseStddev, 0.0, 100.0);
  options.render.samples_per_axis = p.Integer("samples_per_axis", 1, 1, 16);
  options.noise_seed = static_cast<std::uint64_t>(p.Integer("noise_seed", 1, 0, 1 << 30));
  options.frame_period_s = p.Number("frame_period_s", options.frame_period_s, 1e-6, 10.0);
  if (p.Has("calibration_file")) {
    options.calibration.file = p.Path("calibration_file", {}, context.base_dir);
    options.calibration.name = p.Text("calibration_name", "");
  }

  SceneOptions scene;
  scene.cell = context.model;  // the table, the playfield and the pose station of the cell
  const SimObject object = MakeSimThesisObject(object_id);
  PhysicsWorld world(object, scene);
  Rng rng(static_cast<std::uint64_t>(seed));
  const DropResult drop = world.Drop(rng);
  RenderScene render = MakeWorkcellRenderScene(scene);
  render.meshes.push_back(ObjectRenderMesh(object, drop.X_WO));
  options.camera.SetPoseInWorld(ViewCameraPose(view, drop.X_WO.translation().head<2>(), {}, scene.cell.pose_station));
  if (which == "pose") options.lights = SimPoseCameraLights(options.camera);
  return std::make_unique<SimCamera>(std::make_shared<const Renderer>(std::move(render)), std::move(options),
                                     context.clock);
}

std::unique_ptr<Laser> MakeSimLaser(const BackendContext& context) {
  const BackendParams& p = context.params;
  SimLaserOptions options;
  options.X_FL = LaserPoseFromParams(p, LaserInFlange(context.model.mounts));
  options.jitter_stddev_m = p.Number("jitter_stddev_m", options.jitter_stddev_m, 0.0, 0.1);
  options.jitter_seed = static_cast<std::uint64_t>(p.Integer("jitter_seed", 1, 0, 1 << 30));
  options.sheet.line_width_m = p.Number("line_width_m", options.sheet.line_width_m, 1e-6, 0.1);
  auto laser = std::make_unique<SimLaser>(options);
  if (p.Flag("on", false)) {
    const Status status = laser->SetOn(true);
    GRASP_CHECK(status.IsOk(), "a SimLaser always switches on");
  }
  return laser;
}

}  // namespace

void RegisterSimBackends(BackendRegistry& registry) {
  registry.RegisterCamera("sim_camera", MakeSimCamera);
  registry.RegisterLaser("sim_laser", MakeSimLaser);
}

}  // namespace grasp

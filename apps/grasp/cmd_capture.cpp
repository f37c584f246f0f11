// grasp capture --object NAME --seed N --output CAPTURE_DIR [--surface playfield|flat] [--no-laser]
//               [--repeatability on|off] [--overwrite]
// The capture procedure of thesis §3.2 step 1 (§4.4, §5.2.2, §5.3.2) in the
// simulated workcell: the object dropped by seed N exactly as `grasp sim trial
// --seeds N` drops it, the rig calibrated from rendered dot grids (§4.4), then the
// nine views centred on the object and the laser scan, written as a capture folder
// (docs/formats.md) that `grasp model` reads. A JSON summary on stdout.
#include <memory>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "grasp/carving/capture_io.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/workcell/vision.hpp"
#include "sim_args.hpp"

namespace grasp::cli {
namespace {

struct CaptureArgs {
  ObjectArgs object;
  std::uint64_t seed = 0;
  std::string output;
  bool no_laser = false;
  bool overwrite = false;
  std::string repeatability = "on";
};

int RunCaptureCommand(const CaptureArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  if (std::filesystem::exists(args.output, ec) && !args.overwrite) {
    throw FileError(fmt::format("{}: --output already exists (give --overwrite to replace it)", args.output));
  }
  const SimObject object = ResolveObject(args.object);
  const SceneOptions scene = MakeScene(args.object);
  VisionOptions vision;
  if (args.repeatability == "off") vision.rig.repeatability = {0.0, 0.0};
  PhysicsWorld world(object, scene);
  Rng rng(args.seed);  // the first draws of `grasp sim trial --seeds N`: the same resting pose
  const DropResult drop = world.Drop(rng);
  const ViewpointCalibration calibration = CalibrateSimCell(scene, vision);
  ViewpointCalibration used = calibration;
  if (args.no_laser) used.laser.reset();
  const SimCaptureResult captured = CaptureInSim(object, drop.X_WO, scene, vision, used, CaptureSeed(args.seed));
  SaveCapture(args.output, captured.capture, {.overwrite = args.overwrite});

  nlohmann::json views = nlohmann::json::array();
  for (const CaptureView& view : captured.capture.views) views.push_back(view.name);
  nlohmann::json calibrated = nlohmann::json::array();
  for (const CalibratedView& view : calibration.views) {
    calibrated.push_back({{"name", view.name}, {"dots", view.dots}, {"error_px_mean", view.errors.distorted_px.mean}});
  }
  nlohmann::json search = nlohmann::json::array();
  for (const Eigen::Vector2d& c : captured.report.search_W) search.push_back({c.x(), c.y()});
  const nlohmann::json out = {
      {"output", args.output},
      {"object", object.name},
      {"seed", args.seed},
      {"surface", args.object.surface},
      {"drop_status", DropStatusName(drop.status)},
      {"X_WO_true", ToJson(drop.X_WO)},  // the simulator's truth: printed here, never written to the capture
      {"centre_W", {captured.capture.centre_W.x(), captured.capture.centre_W.y()}},
      {"search_W", search},
      {"view_scale", captured.report.view_scale},
      {"views", views},
      {"skipped", captured.capture.skipped},
      {"laser_frames", captured.capture.laser ? captured.capture.laser->frames.size() : 0},
      {"calibration", {{"views", calibrated}, {"skipped", calibration.skipped}, {"laser_plane", calibration.laser.has_value()}}},
      {"timing_s", {{"capture", captured.capture_s}, {"total", SecondsSince(start)}}}};
  WriteOutput("", out.dump(2));
  return kExitOk;
}

}  // namespace

Command CaptureCommand() {
  return {"capture", "capture an object for modelling (thesis §3.2 step 1): nine views and a laser scan, as a folder",
          [](CLI::App& sub) -> std::function<int()> {
            auto args = std::make_shared<CaptureArgs>();
            AddObjectOptions(sub, args->object);
            sub.add_option("--seed", args->seed, "seed of the drop (as for `grasp sim trial --seeds N`)")
                ->required()
                ->check(SeedNumber());
            sub.add_option("--output", args->output, "the capture folder to write (must not exist)")->required();
            sub.add_flag("--no-laser", args->no_laser, "the nine views only, no laser scan");
            sub.add_flag("--overwrite", args->overwrite, "replace an existing --output folder");
            sub.add_option("--repeatability", args->repeatability,
                           "the robot's per-move error moving the camera (on: the thesis's sizes; off: perfect)")
                ->capture_default_str()
                ->check(CLI::IsMember({"on", "off"}));
            return [args] { return RunCaptureCommand(*args); };
          }};
}

}  // namespace grasp::cli

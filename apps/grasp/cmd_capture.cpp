// grasp capture --object NAME --seed N --output CAPTURE_DIR [--surface playfield|flat] [--no-laser]
//               [--repeatability on|off] [--calibration FILE] [--calibration-out FILE] [--frames-out DIR]
//               [--overwrite]
// grasp capture --workcell WORKCELL.yaml --calibration FILE --output CAPTURE_DIR [--camera NAME] [--no-laser]
//               [--overwrite]
// The capture procedure of thesis §3.2 step 1 (§4.4, §5.2.2, §5.3.2), written
// as a capture folder (docs/formats.md) that `grasp model` reads, with a JSON
// summary on stdout. Two modes:
//  - the simulated workcell: the object dropped by seed N exactly as `grasp sim
//    trial --seeds N` drops it, the rig calibrated from rendered dot grids
//    (§4.4; or the calibration of --calibration), then the nine views centred
//    on the object and the laser scan. --calibration-out keeps the cell's
//    viewpoint calibration, --frames-out every image the camera served, in
//    order, so that the capture can be replayed through --workcell;
//  - any workcell file (docs/hardware.md): its arm, the camera NAME and its
//    laser, calibrated as the viewpoint-calibration file says — the same
//    procedure on the devices' interfaces only.
#include <unistd.h>

#include <atomic>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "grasp/carving/capture_io.hpp"
#include "grasp/carving/viewpoint_calibration_io.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/core/geometry.hpp"
#include "grasp/core/options.hpp"
#include "grasp/core/random.hpp"
#include "grasp/core/workcell_model.hpp"
#include "grasp/hardware/workcell.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/workcell/vision.hpp"
#include "sim_args.hpp"

namespace grasp::cli {
namespace {

namespace fs = std::filesystem;

struct CaptureArgs {
  ObjectArgs object;
  std::uint64_t seed = 0;
  std::string output;
  bool no_laser = false;
  bool overwrite = false;
  std::string repeatability = "on";
  std::string calibration;      // --calibration: a viewpoint-calibration file to capture with
  std::string calibration_out;  // --calibration-out (sim mode)
  std::string frames_out;       // --frames-out (sim mode)
  std::string workcell;         // --workcell: the workcell mode
  std::string camera = "eye_in_hand";
  std::string config;           // --config: groups capture, silhouette, carve, laser, model
};

/// The options given on the command line, for the mode checks.
struct GivenOptions {
  std::vector<std::pair<std::string, const CLI::Option*>> sim_only;  // meaningless with --workcell
  const CLI::Option* seed = nullptr;
  const CLI::Option* camera = nullptr;
};

/// `path` is `folder` or lies inside it (after resolving what exists).
bool Inside(const fs::path& path, const fs::path& folder) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  const fs::path f = fs::weakly_canonical(fs::absolute(folder, ec), ec);
  const fs::path relative = p.lexically_relative(f);
  return !relative.empty() && *relative.begin() != "..";
}

/// --frames-out: the images go to a temporary sibling folder as they come and
/// are renamed into place by Commit; a command that fails leaves nothing behind.
class FramesFolder {
 public:
  FramesFolder(fs::path folder, bool overwrite) : folder_(std::move(folder)) {
    if (folder_.filename().empty()) folder_ = folder_.parent_path();  // "frames/"
    std::error_code ec;
    exists_ = fs::exists(folder_, ec);
    if (exists_ && !overwrite) {
      throw FileError(fmt::format("{}: --frames-out already exists (give --overwrite to replace it)", folder_.string()));
    }
    if (exists_ && !fs::is_directory(folder_, ec)) {
      throw FileError(fmt::format("{}: --frames-out exists and is not a folder; it is not replaced", folder_.string()));
    }
    const fs::path parent = folder_.has_parent_path() ? folder_.parent_path() : fs::path(".");
    if (!fs::is_directory(parent, ec)) {
      throw FileError(fmt::format("{}: --frames-out: the parent folder does not exist", folder_.string()));
    }
    temporary_ = parent / fmt::format(".{}.{}-{}.tmp", folder_.filename().string(), ::getpid(), counter_++);
    fs::remove_all(temporary_, ec);
    fs::create_directories(temporary_, ec);
    if (ec) throw FileError(fmt::format("{}: --frames-out: cannot create {}: {}", folder_.string(), temporary_.string(), ec.message()));
  }
  FramesFolder(const FramesFolder&) = delete;
  FramesFolder& operator=(const FramesFolder&) = delete;
  ~FramesFolder() {
    std::error_code ec;
    if (!committed_) fs::remove_all(temporary_, ec);
  }

  void Save(const Image& image) {
    SaveImageFile((temporary_ / fmt::format("frame_{:04d}.png", count_++)).string(), ImageToMat(image));
  }
  [[nodiscard]] int Count() const { return count_; }

  void Commit() {
    std::error_code ec;
    const fs::path& target = folder_;
    if (exists_) {
      const fs::path old = fs::path(target.string() + fmt::format(".{}-{}.old", ::getpid(), counter_++));
      fs::rename(target, old, ec);
      if (ec) throw FileError(fmt::format("{}: --frames-out: cannot replace it: {}", folder_.string(), ec.message()));
      fs::rename(temporary_, target, ec);
      fs::remove_all(old, ec);
    } else {
      fs::rename(temporary_, target, ec);
    }
    if (ec) throw FileError(fmt::format("{}: --frames-out: cannot write it: {}", folder_.string(), ec.message()));
    committed_ = true;
  }

 private:
  static inline std::atomic<int> counter_{0};
  fs::path folder_;
  fs::path temporary_;
  bool exists_ = false;
  bool committed_ = false;
  int count_ = 0;
};

/// The checks every output gets before any work: --output (and --frames-out) must not exist unless
/// --overwrite, and no output may name an input, another output, or lie inside an output folder.
void CheckOutputs(const CaptureArgs& args, const std::vector<std::string>& inputs, OutputFiles& files,
                  fs::path* calibration_tmp) {
  std::error_code ec;
  if (std::filesystem::exists(args.output, ec) && !args.overwrite) {
    throw FileError(fmt::format("{}: --output already exists (give --overwrite to replace it)", args.output));
  }
  std::vector<std::pair<std::string, std::string>> folders = {{"--output", args.output}};
  if (!args.frames_out.empty()) folders.emplace_back("--frames-out", args.frames_out);
  for (const auto& [option, folder] : folders) {
    for (const std::string& input : inputs) {
      if (!input.empty() && (SameFile(folder, input) || Inside(input, folder))) {
        throw InvalidArgumentError(fmt::format("{} {}: would replace the input {}", option, folder, input));
      }
    }
  }
  if (folders.size() == 2 && (Inside(args.frames_out, args.output) || Inside(args.output, args.frames_out))) {
    throw InvalidArgumentError(
        fmt::format("--frames-out {}: expected a folder apart from --output {}", args.frames_out, args.output));
  }
  if (!args.calibration_out.empty()) {
    for (const auto& [option, folder] : folders) {
      if (Inside(args.calibration_out, folder)) {
        throw InvalidArgumentError(
            fmt::format("--calibration-out {}: expected a file outside {} {}", args.calibration_out, option, folder));
      }
    }
  }
  for (const std::string& input : inputs) files.AddInput(input);
  *calibration_tmp = files.Add(args.calibration_out, "--calibration-out");
}

/// --config: the groups "capture" (CaptureOptions but its views: those are the calibration's) and the
/// model's (silhouette, carve, laser, model: the silhouette model that plans the scan).
void LoadCaptureConfig(const std::string& path, CaptureOptions& capture, ModelOptions& model) {
  if (path.empty()) return;
  std::vector<OptionGroup> groups = DescribeModelOptions(model);
  groups.push_back(DescribeCaptureOptions(capture));
  LoadOptionsYamlFile(path, groups);
}

nlohmann::json CalibrationSummary(const ViewpointCalibration& calibration) {
  nlohmann::json calibrated = nlohmann::json::array();
  for (const CalibratedView& view : calibration.views) {
    calibrated.push_back({{"name", view.name}, {"dots", view.dots}, {"error_px_mean", view.errors.distorted_px.mean}});
  }
  return {{"views", calibrated}, {"skipped", calibration.skipped}, {"laser_plane", calibration.laser.has_value()}};
}

/// The keys both modes print, in order after the mode's own.
void AddCaptureSummary(nlohmann::json& out, const Capture& capture, const CaptureReport& report,
                       const ViewpointCalibration& calibration) {
  nlohmann::json views = nlohmann::json::array();
  for (const CaptureView& view : capture.views) views.push_back(view.name);
  nlohmann::json search = nlohmann::json::array();
  for (const Eigen::Vector2d& c : report.search_W) search.push_back({c.x(), c.y()});
  out["centre_W"] = {capture.centre_W.x(), capture.centre_W.y()};
  out["search_W"] = search;
  out["view_scale"] = report.view_scale;
  out["views"] = views;
  out["skipped"] = capture.skipped;
  out["laser_frames"] = capture.laser ? capture.laser->frames.size() : 0;
  out["calibration"] = CalibrationSummary(calibration);
}

int RunSimCapture(const CaptureArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  OutputFiles files;
  fs::path calibration_tmp;
  CheckOutputs(args, {args.calibration, ObjectFile(args.object), args.config}, files, &calibration_tmp);
  VisionOptions vision;
  LoadCaptureConfig(args.config, vision.capture, vision.model);
  std::optional<FramesFolder> frames;
  if (!args.frames_out.empty()) frames.emplace(args.frames_out, args.overwrite);

  const SimObject object = ResolveObject(args.object);
  const SceneOptions scene = MakeScene(args.object);
  if (args.repeatability == "off") vision.rig.repeatability = {0.0, 0.0};
  PhysicsWorld world(object, scene);
  Rng rng(args.seed);  // the first draws of `grasp sim trial --seeds N`: the same resting pose
  const DropResult drop = world.Drop(rng);
  const ViewpointCalibration calibration =
      args.calibration.empty() ? CalibrateSimCell(scene, vision) : LoadViewpointCalibration(args.calibration);
  vision.capture.views = calibration.view_options;  // the viewpoints the cell was calibrated at
  ViewpointCalibration used = calibration;
  if (args.no_laser) used.laser.reset();
  ServedImageHook keep;
  if (frames) keep = [&frames](const Image& image) { frames->Save(image); };
  const SimCaptureResult captured =
      CaptureInSim(object, drop.X_WO, scene, vision, used, CaptureSeed(args.seed), keep);
  if (!calibration_tmp.empty()) SaveViewpointCalibration(calibration_tmp, calibration);
  SaveCapture(args.output, captured.capture, {.overwrite = args.overwrite});
  if (frames) frames->Commit();
  files.Commit();

  const Eigen::Isometry3d X_FL = SimRigLaserInFlange(vision.rig);
  nlohmann::json out = {
      {"output", args.output},
      {"object", object.name},
      {"seed", args.seed},
      {"surface", args.object.surface},
      {"drop_status", DropStatusName(drop.status)},
      {"X_WO_true", ToJson(drop.X_WO)},  // the simulator's truth: printed here, never written to the capture
      // The rig's laser mount: a static laser's xyz_m and rpy_rad to replay this capture (docs/cli.md).
      {"X_FL", {{"xyz_m", ToJson(Eigen::Vector3d(X_FL.translation()))}, {"rpy_rad", ToJson(RpyFromRotation(X_FL.linear()))}}}};
  AddCaptureSummary(out, captured.capture, captured.report, calibration);
  if (frames) out["frames_out"] = {{"folder", args.frames_out}, {"frames", frames->Count()}};
  if (!args.calibration_out.empty()) out["calibration_out"] = args.calibration_out;
  out["timing_s"] = {{"capture", captured.capture_s}, {"total", SecondsSince(start)}};
  WriteOutput("", out.dump(2));
  return kExitOk;
}

int RunWorkcellCapture(const CaptureArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  if (args.calibration.empty()) {
    throw InvalidArgumentError(fmt::format(
        "--workcell {}: give --calibration FILE, the cell's viewpoint calibration (grasp capture --calibration-out, "
        "docs/formats.md)",
        args.workcell));
  }
  OutputFiles files;
  fs::path calibration_tmp;
  CheckOutputs(args, {args.workcell, args.calibration, args.config}, files, &calibration_tmp);
  CaptureOptions options;
  ModelOptions model;
  LoadCaptureConfig(args.config, options, model);

  const ViewpointCalibration calibration = LoadViewpointCalibration(args.calibration);
  if (!args.no_laser && !calibration.laser) {
    throw InvalidArgumentError(fmt::format(
        "{}: laser is missing: the laser plane is not calibrated (give --no-laser for the views only)", args.calibration));
  }
  Workcell cell = LoadWorkcell(args.workcell);
  Arm& arm = cell.GetArm();
  Camera& camera = cell.GetCamera(args.camera);
  Laser* laser = nullptr;
  if (!args.no_laser) {
    if (!cell.laser) {
      throw InvalidArgumentError(fmt::format(
          "{}: workcell.laser is missing: the scan needs a laser (give --no-laser for the views only)", args.workcell));
    }
    laser = cell.laser.get();
  }
  ViewpointCalibration used = calibration;
  if (args.no_laser) used.laser.reset();
  options.views = calibration.view_options;  // the viewpoints the cell was calibrated at
  CaptureReport report;
  const auto capture_start = std::chrono::steady_clock::now();
  const Capture capture = RunCapture(arm, camera, laser, used, RobotBaseInWorldPose(), CameraInFlange(cell.model.mounts),
                                     options, model, &report);
  const double capture_s = SecondsSince(capture_start);
  if (!calibration_tmp.empty()) SaveViewpointCalibration(calibration_tmp, calibration);
  SaveCapture(args.output, capture, {.overwrite = args.overwrite});
  files.Commit();

  nlohmann::json out = {{"output", args.output}, {"workcell", args.workcell}, {"camera", args.camera}};
  AddCaptureSummary(out, capture, report, calibration);
  out["timing_s"] = {{"capture", capture_s}, {"total", SecondsSince(start)}};
  WriteOutput("", out.dump(2));
  return kExitOk;
}

int RunCaptureCommand(const CaptureArgs& args, const GivenOptions& given) {
  if (!args.workcell.empty()) {
    for (const auto& [name, option] : given.sim_only) {
      if (option->count() > 0) {
        throw InvalidArgumentError(
            fmt::format("{}: an option of the simulated rig; --workcell {} captures on the workcell's devices", name,
                        args.workcell));
      }
    }
    return RunWorkcellCapture(args);
  }
  if (args.object.object.empty() || given.seed->count() == 0) {
    throw InvalidArgumentError(
        "grasp capture: give --object NAME --seed N (the simulated rig) or --workcell FILE --calibration FILE");
  }
  if (given.camera->count() > 0) {
    throw InvalidArgumentError("--camera: an option of --workcell (the simulated rig has one camera)");
  }
  return RunSimCapture(args);
}

}  // namespace

Command CaptureCommand() {
  return {"capture", "capture an object for modelling (thesis §3.2 step 1): nine views and a laser scan, as a folder",
          [](CLI::App& sub) -> std::function<int()> {
            auto args = std::make_shared<CaptureArgs>();
            auto given = std::make_shared<GivenOptions>();
            AddObjectOptions(sub, args->object, /*object_required=*/false);
            given->seed = sub.add_option("--seed", args->seed, "seed of the drop (as for `grasp sim trial --seeds N`)")
                              ->check(SeedNumber());
            sub.add_option("--output", args->output, "the capture folder to write (must not exist)")->required();
            sub.add_flag("--no-laser", args->no_laser, "the nine views only, no laser scan");
            sub.add_flag("--overwrite", args->overwrite, "replace an existing --output folder (and --frames-out, --calibration-out)");
            const CLI::Option* repeatability =
                sub.add_option("--repeatability", args->repeatability,
                               "the robot's per-move error moving the camera (on: the thesis's sizes; off: perfect)")
                    ->capture_default_str()
                    ->check(CLI::IsMember({"on", "off"}));
            sub.add_option("--calibration", args->calibration,
                           "the cell's viewpoint calibration (docs/formats.md); required with --workcell, "
                           "else instead of calibrating the simulated cell");
            sub.add_option("--calibration-out", args->calibration_out,
                           "also write the viewpoint calibration used, for a later --calibration");
            const CLI::Option* frames_out =
                sub.add_option("--frames-out", args->frames_out,
                               "simulated rig: also write every image the camera served, in order, as "
                               "frame_NNNN.png in this new folder (a replay camera serves them back)");
            sub.add_option("--workcell", args->workcell,
                           "capture on this workcell file's arm, camera and laser (docs/hardware.md) instead of "
                           "the simulated rig");
            sub.add_option("--config", args->config,
                           "YAML groups capture, silhouette, carve, laser, model (docs/cli.md; the viewpoints are "
                           "the calibration's)");
            given->camera = sub.add_option("--camera", args->camera, "with --workcell: the eye-in-hand camera's name")
                                ->capture_default_str();
            given->sim_only = {{"--object", sub.get_option("--object")},
                               {"--seed", given->seed},
                               {"--repeatability", repeatability},
                               {"--frames-out", frames_out},
                               {"--surface", sub.get_option("--surface")},
                               {"--ycb-dir", sub.get_option("--ycb-dir")},
                               {"--mass-kg", sub.get_option("--mass-kg")},
                               {"--gripper-max-opening-m", sub.get_option("--gripper-max-opening-m")}};
            return [args, given] { return RunCaptureCommand(*args, *given); };
          }};
}

}  // namespace grasp::cli

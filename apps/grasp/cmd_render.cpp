// grasp render — look at the simulated workcell (docs/sim.md, docs/render.md):
// one PNG of the object resting where a seeded drop left it, through the
// simulated eye-in-hand camera (overhead, slanted:K of §5.2.2, overview,
// laser:X of §5.3.2, or all nine model-building views as one contact sheet
// like Figure 5-4), or through the pose camera with the object held at the
// pose position (Figure 7-2). `--target dot_grid` renders the §4.3.3 dot-grid
// card instead, for calibrating the simulated cameras with `grasp calibrate`
// (§4.4). The scene is composed by grasp::RenderWorkcellView
// (grasp/sim/workcell_view.hpp); this file fills its options from the command
// line, runs the trial the pose image needs, writes the files and prints one
// JSON object: the view, the true camera (the simulator's Tsai parameters, to
// compare a calibration with, keys as in the calibration YAML), the object's pose.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <tuple>

#include "camera_json.hpp"
#include "cli_common.hpp"
#include "grasp/camera/calibration_io.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "grasp/carving/capture_io.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/sim/views.hpp"
#include "grasp/sim/workcell_view.hpp"
#include "grasp/workcell/trial.hpp"
#include "sim_args.hpp"

namespace grasp::cli {
namespace {

struct RenderArgs {
  ObjectArgs object;
  std::uint64_t seed = 1;
  std::string view;
  std::string out;
  std::string target = "object";
  std::string grid = "5x5";
  double spacing_m = 0.020;
  double pixel_noise = 2.0;
  std::uint64_t noise_seed = 1;
  int samples = 2;
  std::string labels_out;
  std::string camera_out;
  bool no_targets = false;
};

// A single view (views.hpp) or Figure 5-4's nine.
struct ParsedView {
  bool nine = false;
  ViewSpec spec;
};

ParsedView ParseView(const std::string& text) {
  if (text == "nine") return {true, {}};
  try {
    return {false, ParseViewSpec(text)};
  } catch (const InvalidArgumentError& e) {
    throw InvalidArgumentError(fmt::format("--{} (or nine)", e.what()));
  }
}

std::pair<int, int> ParseGrid(const std::string& text) {
  int cols = 0, rows = 0;
  char x = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &cols, &x, &rows, &extra) != 3 || (x != 'x' && x != 'X') || cols < 2 ||
      rows < 2 || cols > 64 || rows > 64) {
    throw InvalidArgumentError(fmt::format("--grid {}: expected COLSxROWS with 2 … 64 each, e.g. 5x5", text));
  }
  return {cols, rows};
}

// The pose image needs a held object: a real (simulated) grasp of the seeded drop, planned on the oracle cloud
// (grasp::workcell, which comes after grasp::sim: hence here, not in RenderWorkcellView).
HeldObject HoldAfterOracleTrial(const SimObject& object, const SceneOptions& scene, std::uint64_t seed) {
  PhysicsWorld world(object, scene);
  TrialOptions options;
  options.evaluate_pose = false;  // the image is the output here, not its measurement
  const TrialRecord record = RunTrial(world, object, seed, options);
  if (!record.held || !record.grasp || !record.execution) {
    throw InvalidArgumentError(fmt::format("--view pose: seed {} ends {} ({}); the pose image needs a held object",
                                           seed, record.held ? "held" : "not held",
                                           record.reason.empty() ? TrialStatusName(record.status) : record.reason));
  }
  return {record.grasp->pose.X_WG, record.execution->X_GO, record.execution->jaw_opening_m};
}

int RunRender(const RenderArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const ParsedView view = ParseView(args.view);
  const bool dot_grid = args.target == "dot_grid";
  if (!dot_grid && args.object.object.empty()) {
    throw InvalidArgumentError("--object is required (or --target dot_grid)");
  }
  if (view.nine && !args.labels_out.empty()) {
    throw InvalidArgumentError("--labels-out needs a single view, not nine");
  }
  for (const auto& [option, path] : {std::pair{"--out", &args.out}, std::pair{"--labels-out", &args.labels_out}}) {
    const std::string extension = std::filesystem::path(*path).extension().string();
    if (!path->empty() && extension != ".png" && extension != ".PNG") {
      throw InvalidArgumentError(fmt::format("{} {}: expected a .png file", option, *path));
    }
  }
  // All outputs are written to temporaries and renamed together at the end: a failed render leaves none.
  OutputFiles outputs;
  outputs.AddInput(ObjectFile(args.object));
  const std::string out_path = outputs.Add(args.out, "--out").string();
  const std::string labels_path = outputs.Add(args.labels_out, "--labels-out").string();
  const std::string camera_path = outputs.Add(args.camera_out, "--camera-out").string();

  WorkcellViewOptions options;
  options.scene = MakeScene(args.object);
  options.seed = args.seed;
  options.nine_views = view.nine;
  options.view = view.spec;
  options.ring_targets = !args.no_targets;
  options.render.samples_per_axis = args.samples;
  options.render.pixel_noise_stddev = args.pixel_noise;
  options.noise_seed = args.noise_seed;
  options.labels = !args.labels_out.empty();
  nlohmann::json out = {{"view", args.view}, {"out", args.out}, {"target", args.target}};
  if (dot_grid) {
    options.target = WorkcellViewTarget::kDotGrid;
    std::tie(options.grid.cols, options.grid.rows) = ParseGrid(args.grid);
    options.grid.spacing_m = args.spacing_m;
    out["grid"] = {{"cols", options.grid.cols}, {"rows", options.grid.rows}, {"spacing_m", options.grid.spacing_m}};
  } else {
    options.object = ResolveObject(args.object);
    out["object"] = options.object->name;
    out["seed"] = args.seed;
    out["surface"] = args.object.surface;
    if (!view.nine && view.spec.kind == ViewKind::kPose) {
      options.held = HoldAfterOracleTrial(*options.object, options.scene, args.seed);
    }
  }

  const WorkcellView result = RenderWorkcellView(options);
  if (result.X_WT) out["X_WT"] = ToJson(*result.X_WT);
  if (result.X_WO) out["X_WO"] = ToJson(*result.X_WO);
  if (result.X_WG) out["X_WG"] = ToJson(*result.X_WG);
  if (result.X_WL) out["X_WL"] = ToJson(*result.X_WL);
  if (result.drop) {
    out["tilt_rad"] = result.drop->tilt_rad;
    out["settled"] = result.drop->settled;
  }
  if (view.nine) {
    nlohmann::json cameras = nlohmann::json::array();
    for (const TsaiCamera& camera : result.cameras) cameras.push_back(CameraJson(camera));
    out["cameras"] = cameras;  // overhead, then slanted:1 … 8, in the sheet's reading order
  } else {
    out["camera"] = CameraJson(result.cameras.front());
    if (!args.labels_out.empty()) {
      SaveImageFile(labels_path, ImageToMat(result.labels));
      out["labels_out"] = args.labels_out;
    }
    if (!args.camera_out.empty()) {
      NamedCalibration truth;
      truth.name = args.view;
      truth.camera = result.cameras.front();
      SaveCalibrationFile(camera_path, {truth});
      out["camera_out"] = args.camera_out;
    }
  }
  SaveImageFile(out_path, ImageToMat(result.image));
  outputs.Commit();
  out["image"] = {{"width_px", result.image.width}, {"height_px", result.image.height}};
  out["timing_s"] = SecondsSince(start);
  WriteOutput("", out.dump(2) + "\n");
  return kExitOk;
}

}  // namespace

Command RenderCommand() {
  return {
      "render", "render the simulated workcell through its cameras (docs/render.md): writes a PNG, prints JSON",
      [](CLI::App& sub) -> std::function<int()> {
        auto args = std::make_shared<RenderArgs>();
        AddObjectOptions(sub, args->object, /*object_required=*/false);
        sub.add_option("--seed", args->seed, "seed of the drop (8-1 … 8-4) that places the object")
            ->capture_default_str()
            ->check(SeedNumber());
        sub.add_option("--view", args->view,
                       "overhead | slanted:K (K = 1 … 8, §5.2.2) | overview | laser:X (plane X m from the "
                       "object's centre along x_w, §5.3.2) | pose (Figure 7-2) | nine (Figure 5-4's nine views)")
            ->required();
        sub.add_option("--out", args->out, "PNG file to write")->required();
        sub.add_option("--target", args->target, "what to render: the object, or the dot-grid card (§4.3.3)")
            ->check(CLI::IsMember({"object", "dot_grid"}))
            ->capture_default_str();
        sub.add_option("--grid", args->grid, "dot grid COLSxROWS (Figure 4-8: 5x5)")->capture_default_str();
        sub.add_option("--spacing-m", args->spacing_m, "dot spacing [m] (§4.3.3: 0.020)")
            ->check(FiniteNumber(0.002, 0.2, "m"))
            ->capture_default_str();
        sub.add_option("--pixel-noise", args->pixel_noise, "Gaussian pixel noise [grey levels]")
            ->capture_default_str()
            ->check(FiniteNumber(0.0, 100.0, "grey levels"));
        sub.add_option("--noise-seed", args->noise_seed, "seed of the pixel noise")->capture_default_str()->check(SeedNumber());
        sub.add_option("--samples", args->samples, "supersampling per pixel axis (anti-aliasing)")
            ->capture_default_str()
            ->check(CLI::Range(1, 8));
        sub.add_option("--labels-out", args->labels_out,
                       "also write what each pixel sees (0 nothing, 40 table, 255 object, 120 other) as a PNG");
        sub.add_option("--camera-out", args->camera_out,
                       "also write the simulator's true camera as a calibration YAML (grasp calibrate's format)");
        sub.add_flag("--no-targets", args->no_targets, "leave the ring-barcode targets off the block");
        return [args] { return RunRender(*args); };
      }};
}

}  // namespace grasp::cli

// grasp render — look at the simulated workcell (docs/sim.md, docs/render.md):
// one PNG of the object resting where a seeded drop left it, through the
// simulated eye-in-hand camera (overhead, slanted:K of §5.2.2, overview,
// laser:X of §5.3.2, or all nine model-building views as one contact sheet
// like Figure 5-4), or through the pose camera with the object held at the
// pose position (Figure 7-2). `--target dot_grid` renders the §4.3.3 dot-grid
// card instead, for calibrating the simulated cameras with `grasp calibrate`
// (§4.4). Prints one JSON object: the view, the true camera (the simulator's
// Tsai parameters, to compare a calibration with), the object's pose.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "grasp/camera/calibration_io.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/render/renderer.hpp"
#include "grasp/sim/render_scene_builder.hpp"
#include "grasp/sim/views.hpp"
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

cv::Mat ToBgr(const Image& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

nlohmann::json CameraJson(const TsaiCamera& c) {
  return {{"f_m", c.f_m},
          {"kappa1_per_m2", c.kappa1_per_m2},
          {"sx", c.sx},
          {"Cx_px", c.cx_px},
          {"Cy_px", c.cy_px},
          {"R", ToJsonRowMajor(c.R_CW)},
          {"T_m", ToJson(c.T_CW)},
          {"X_WC", ToJson(c.X_WC())}};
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

  SceneOptions scene = MakeScene(args.object);
  nlohmann::json out = {{"view", args.view}, {"out", args.out}, {"target", args.target}};
  RenderScene render_scene;
  const DropOptions drop_region;  // (8-1, 8-2): the dot-grid card lies in its middle
  Eigen::Vector2d centre_W(0.5 * (drop_region.x_min_m + drop_region.x_max_m),
                           0.5 * (drop_region.y_min_m + drop_region.y_max_m));
  const ViewOptions views;
  if (dot_grid) {
    // §4.4: the pattern lies flat on the bare table (the pose camera's is held at the pose position).
    const auto [cols, rows] = ParseGrid(args.grid);
    DotGridOptions grid;
    grid.cols = cols;
    grid.rows = rows;
    grid.spacing_m = args.spacing_m;
    scene.cell.table.surface = TableSurface::kFlatTable;
    render_scene = MakeWorkcellRenderScene(scene);
    DotGridCard card = DotGridCardOnTable(centre_W, grid);
    if (view.spec.kind == ViewKind::kPose) {
      // Facing the pose camera (z_T = −y_w), rows up, centred on the pose position.
      card.X_WT.linear().col(0) = Eigen::Vector3d::UnitX();
      card.X_WT.linear().col(1) = Eigen::Vector3d::UnitZ();
      card.X_WT.linear().col(2) = -Eigen::Vector3d::UnitY();
      const Eigen::Vector3d middle_T(grid.origin_x_m + 0.5 * (cols - 1) * grid.spacing_m,
                                     grid.origin_y_m + 0.5 * (rows - 1) * grid.spacing_m, 0.0);
      card.X_WT.translation() = scene.cell.pose_station.pose_position_W - card.X_WT.linear() * middle_T;
    }
    out["X_WT"] = ToJson(card.X_WT);
    out["grid"] = {{"cols", cols}, {"rows", rows}, {"spacing_m", grid.spacing_m}};
    render_scene.cards.push_back(card);
  } else {
    const SimObject object = ResolveObject(args.object);
    out["object"] = object.name;
    out["seed"] = args.seed;
    out["surface"] = args.object.surface;
    render_scene = MakeWorkcellRenderScene(scene);
    if (view.spec.kind == ViewKind::kPose) {
      // Figure 7-2: the object as the gripper holds it at the pose position after a real (simulated) grasp.
      PhysicsWorld world(object, scene);
      const TrialRecord record = RunOracleTrial(world, object, args.seed);
      if (!record.held || !record.grasp || !record.execution) {
        throw InvalidArgumentError(fmt::format("--view pose: seed {} ends {} ({}); the pose image needs a held object",
                                               args.seed, record.held ? "held" : "not held",
                                               record.reason.empty() ? TrialStatusName(record.status) : record.reason));
      }
      // At the pose position the wrist turns the hand about z_w so that the jaws are left and right of the
      // object in the pose camera's image (its x axis is +x_w): the faces between them face the camera.
      Eigen::Isometry3d X_WG = record.grasp->pose.X_WG;
      const Eigen::Vector3d x_G = X_WG.linear().col(0);
      const double yaw = std::atan2(x_G.y(), x_G.x());
      X_WG.linear() = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X_WG.linear();
      X_WG.translation() = scene.cell.pose_station.pose_position_W;
      const Eigen::Isometry3d X_WO = X_WG * record.execution->X_GO;
      render_scene.meshes.push_back(ObjectRenderMesh(object, X_WO, !args.no_targets));
      for (RenderMesh& jaw : GripperJawMeshes(X_WG, record.execution->jaw_opening_m, scene.cell.gripper)) {
        render_scene.meshes.push_back(std::move(jaw));
      }
      render_scene.table = false;  // the table is far below the pose camera's view
      out["X_WO"] = ToJson(X_WO);
      out["X_WG"] = ToJson(X_WG);
    } else {
      PhysicsWorld world(object, scene);
      Rng rng(args.seed);
      const DropResult drop = world.Drop(rng);
      render_scene.meshes.push_back(ObjectRenderMesh(object, drop.X_WO, !args.no_targets));
      centre_W = drop.X_WO.translation().head<2>();
      out["X_WO"] = ToJson(drop.X_WO);
      out["tilt_rad"] = drop.tilt_rad;
      out["settled"] = drop.settled;
    }
  }

  const Renderer renderer(std::move(render_scene));
  RenderOptions options;
  options.samples_per_axis = args.samples;
  options.pixel_noise_stddev = args.pixel_noise;
  Rng noise(args.noise_seed);

  auto render_one = [&](TsaiCamera camera, const LaserSheet* laser, const std::vector<PointLight>& lights) {
    return renderer.Render(camera, lights, laser, options, &noise);
  };
  TsaiCamera camera = view.spec.kind == ViewKind::kPose ? SimPoseCamera() : SimEyeInHandCamera();
  cv::Mat picture;
  if (view.nine) {
    // Figure 5-4: the overhead view and the eight slanted views, each at half size, in a 3 × 3 sheet.
    std::vector<cv::Mat> tiles;
    nlohmann::json cameras = nlohmann::json::array();
    for (int k = 0; k <= kSlantedViewCount; ++k) {
      camera.SetPoseInWorld(k == 0 ? OverheadCameraPose(centre_W, views) : SlantedCameraPose(k, centre_W, views));
      cameras.push_back(CameraJson(camera));
      cv::Mat tile;
      cv::resize(ToBgr(render_one(camera, nullptr, RingLight(camera))), tile, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
      tiles.push_back(tile);
    }
    std::vector<cv::Mat> rows;
    for (int r = 0; r < 3; ++r) {
      cv::Mat row;
      cv::hconcat(std::vector<cv::Mat>{tiles[3 * r], tiles[3 * r + 1], tiles[3 * r + 2]}, row);
      rows.push_back(row);
    }
    cv::vconcat(rows, picture);
    out["cameras"] = cameras;  // overhead, then slanted:1 … 8, in the sheet's reading order
  } else {
    LaserSheet sheet;
    const LaserSheet* laser = nullptr;
    std::vector<PointLight> lights;
    camera.SetPoseInWorld(ViewCameraPose(view.spec, centre_W, views, scene.cell.pose_station));
    if (view.spec.kind == ViewKind::kLaser) {
      const LaserScanPose pose = LaserScanView(centre_W.x() + view.spec.laser_offset_m, centre_W.y(), views);
      sheet.X_WL = pose.X_WL;
      laser = &sheet;
      out["X_WL"] = ToJson(pose.X_WL);
    }
    lights = view.spec.kind == ViewKind::kPose ? SimPoseCameraLights(camera) : RingLight(camera);
    // The laser scan is taken with the ring light off (§5.3.2: the red stripe is thresholded in the red channel).
    if (laser != nullptr) lights.clear();
    picture = ToBgr(render_one(camera, laser, lights));
    out["camera"] = CameraJson(camera);
    if (!args.labels_out.empty()) {
      const std::vector<std::int32_t> labels = renderer.Labels(camera);
      cv::Mat grey(camera.sensor.height_px, camera.sensor.width_px, CV_8UC1);
      for (int i = 0; i < grey.rows * grey.cols; ++i) {
        const std::int32_t l = labels[static_cast<std::size_t>(i)];
        grey.data[i] = static_cast<std::uint8_t>(l == kLabelNone ? 0 : l == kLabelTable ? 40 : l == 1 ? 255 : 120);
      }
      SaveImageFile(labels_path, grey);
      out["labels_out"] = args.labels_out;
    }
    if (!args.camera_out.empty()) {
      NamedCalibration truth;
      truth.name = args.view;
      truth.camera = camera;
      SaveCalibrationFile(camera_path, {truth});
      out["camera_out"] = args.camera_out;
    }
  }
  SaveImageFile(out_path, picture);
  outputs.Commit();
  out["image"] = {{"width_px", picture.cols}, {"height_px", picture.rows}};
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

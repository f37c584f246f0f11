// grasp calibrate (--points FILE | --image FILE.png) [--units mm|m] [--sensor FILE.yaml]
//                 [--pattern dots|chessboard] [--grid COLSxROWS] [--spacing S] [--mode tsai|full]
//                 [--objective undistorted|distorted] [--known-f-m F] [--camera-side 1|-1|0]
//                 [--options FILE.yaml]
//                 [--output CAL.yaml] [--name VIEWPOINT]
// Coplanar Tsai calibration (thesis §4.3.3): prints one JSON object with the
// 11 parameters (camera_json.hpp: the calibration YAML's keys) and Willson's
// error measures; writes the calibration YAML.
#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "camera_json.hpp"
#include "cli_common.hpp"
#include "grasp/camera/calibration.hpp"
#include "grasp/camera/calibration_io.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"

namespace grasp::cli {
namespace {

struct CalibrateArgs {
  std::string points;
  std::string image;
  std::string units = "m";
  std::string sensor;
  std::string pattern = "dots";
  std::string grid;
  double spacing = 0.0;  // in `units`; 0 = the pattern's default
  std::string mode = "tsai";
  std::string objective = "undistorted";
  double known_f_m = 0.0;
  int camera_side = 2;  // 2 = not given: keep the options' value (default +1)
  std::string options;
  std::string output;
  std::string name;
};

nlohmann::json StatsJson(const ErrorStats& s) { return {{"mean", s.mean}, {"stddev", s.stddev}, {"max", s.max}}; }

// "COLSxROWS" → (cols, rows); throws InvalidArgumentError naming the option.
std::pair<int, int> ParseGrid(const std::string& text) {
  int cols = 0, rows = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> cols >> x >> rows) || (x != 'x' && x != 'X') || !in.eof() || cols < 2 || rows < 2) {
    throw InvalidArgumentError(fmt::format("--grid '{}': expected COLSxROWS with both at least 2, e.g. 5x5", text));
  }
  return {cols, rows};
}

int RunCalibrate(const CalibrateArgs& args) {
  const double unit_m = args.units == "mm" ? 1e-3 : 1.0;
  OutputFiles outputs;
  for (const std::string* input : {&args.points, &args.image, &args.sensor, &args.options}) outputs.AddInput(*input);
  const std::string output = outputs.Add(args.output, "--output").string();
  if (args.spacing * unit_m > 1.0) {
    throw InvalidArgumentError(fmt::format("--spacing {} {}: expected at most 1 m", args.spacing, args.units));
  }

  CalibrationOptions options;
  DotGridOptions dots;
  if (!args.options.empty()) {
    std::vector<OptionGroup> groups = {DescribeCalibrationOptions(options), DescribeDotGridOptions(dots)};
    LoadOptionsYamlFile(args.options, groups);
  }
  options.full_optimisation = args.mode == "full";
  options.distorted_objective = args.objective == "distorted";
  if (args.known_f_m > 0.0) options.known_f_m = args.known_f_m;
  if (args.camera_side != 2) options.camera_side = args.camera_side;

  TsaiCamera initial =
      args.sensor.empty() ? NominalCamera(Dragonfly2Icx424Sensor(), 8e-3) : LoadSensorFile(args.sensor);

  std::vector<Correspondence> points;
  nlohmann::json detection = nullptr;
  if (!args.points.empty()) {
    points = LoadCorrespondenceFile(args.points, unit_m);
  } else {
    const cv::Mat image = LoadImageFile(args.image);
    const SensorConstants& s = initial.sensor;
    if (!args.sensor.empty() && s.width_px > 0 && s.height_px > 0 &&
        (s.width_px != image.cols || s.height_px != image.rows)) {
      throw InvalidArgumentError(fmt::format("{}: the image is {} x {} pixels but {} gives width_px {}, height_px {}",
                                             args.image, image.cols, image.rows, args.sensor, s.width_px, s.height_px));
    }
    if (args.sensor.empty()) {
      // No sensor file: the Dragonfly2 pixel pitch, the image's own size and centre.
      initial.sensor.width_px = image.cols;
      initial.sensor.height_px = image.rows;
      initial.sensor.ncx = initial.sensor.nfx = image.cols;
      initial.cx_px = 0.5 * (image.cols - 1);
      initial.cy_px = 0.5 * (image.rows - 1);
    }
    GridDetection found;
    if (args.pattern == "chessboard") {
      if (args.grid.empty() || !(args.spacing > 0.0)) {
        throw InvalidArgumentError(
            "--pattern chessboard needs --grid COLSxROWS (inner corners) and --spacing (square size)");
      }
      const auto [cols, rows] = ParseGrid(args.grid);
      found = DetectChessboard(image, cols, rows, args.spacing * unit_m);
    } else {
      if (!args.grid.empty()) std::tie(dots.cols, dots.rows) = ParseGrid(args.grid);
      if (args.spacing > 0.0) dots.spacing_m = args.spacing * unit_m;
      found = DetectDotGrid(image, dots);
    }
    if (!found.ok()) {
      throw DegenerateInputError(fmt::format("{}: {}", args.image, found.failure));
    }
    points = found.correspondences;
    nlohmann::json missing = nlohmann::json::array();
    for (const auto& m : found.missing) missing.push_back({m.row, m.col});
    detection = {{"pattern", args.pattern},
                 {"found", found.correspondences.size()},
                 {"blobs", found.blobs},
                 {"missing", missing},
                 {"rejected", found.rejected.size()},
                 {"ambiguous_orientation", found.ambiguous_orientation}};
  }

  const CalibrationResult result = WithErrorContext(args.points.empty() ? args.image : args.points, [&] {
    return CalibrateCoplanarTsai(points, initial, options);
  });
  const TsaiCamera& c = result.camera;

  nlohmann::json out = CameraJson(c);  // the calibration YAML's keys (and X_WC)
  out["errors"] = {{"distorted_px", StatsJson(result.errors.distorted_px)},
                   {"undistorted_px", StatsJson(result.errors.undistorted_px)},
                   {"object_space_m", StatsJson(result.errors.object_space_m)}};
  out["points"] = result.errors.points;
  out["mode"] = args.mode;
  out["objective"] = args.objective;
  out["f_px"] = c.FocalLengthYPx();
  out["linear_f_relative_error"] = result.linear_f_relative_error;
  if (!detection.is_null()) out["detection"] = detection;

  if (!args.output.empty()) {
    NamedCalibration entry{args.name, c, true, result.errors};
    std::vector<NamedCalibration> set;
    std::error_code ec;
    if (!args.name.empty() && std::filesystem::is_regular_file(args.output, ec)) {
      // Add or replace one viewpoint of an existing set (§4.4: one calibration per viewpoint).
      set = LoadCalibrationFile(args.output);
      if (set.size() == 1 && set.front().name.empty()) {
        throw InvalidArgumentError(
            fmt::format("{}: holds a single camera, not a set of viewpoints; --name {} cannot be added to it",
                        args.output, args.name));
      }
      bool replaced = false;
      for (auto& existing : set) {
        if (existing.name == args.name) {
          existing = entry;
          replaced = true;
        }
      }
      if (!replaced) set.push_back(entry);
    } else {
      set.push_back(entry);
    }
    SaveCalibrationFile(output, set);
  }
  outputs.Commit();
  WriteOutput("", out.dump(2));
  return kExitOk;
}

}  // namespace

Command CalibrateCommand() {
  return {"calibrate", "coplanar Tsai camera calibration (thesis §4.3.3): prints one JSON object",
          [](CLI::App& sub) -> std::function<int()> {
            auto args = std::make_shared<CalibrateArgs>();
            auto* points = sub.add_option("--points", args->points,
                                          "correspondences, one 'xw yw zw Xf Yf' row per point (Willson's format); "
                                          "world columns in --units, zw = 0");
            auto* image = sub.add_option("--image", args->image, "image of a dot grid or chessboard (PNG, JPEG)");
            points->excludes(image);
            image->excludes(points);
            sub.add_option("--units", args->units, "unit of the world columns and of --spacing")
                ->check(CLI::IsMember({"mm", "m"}));
            sub.add_option("--sensor", args->sensor,
                           "sensor YAML: Ncx, Nfx, dx_m, dy_m, Cx_px, Cy_px, sx [, width_px, height_px]; "
                           "default the Dragonfly2 / ICX424AL of §3.1");
            sub.add_option("--pattern", args->pattern, "target in --image: dots (Figure 4-8) or chessboard")
                ->check(CLI::IsMember({"dots", "chessboard"}));
            sub.add_option("--grid", args->grid, "COLSxROWS: dots (default 5x5) or chessboard inner corners");
            sub.add_option("--spacing", args->spacing,
                           "dot spacing or square size in --units (dots default 20 mm), at most 1 m")
                ->check(FiniteNumber(0.0, 1000.0, "(in --units)", /*min_open=*/true));
            sub.add_option("--mode", args->mode, "tsai (f, T_z, kappa1; §4.3.3 step 5) or full (also C, R, T)")
                ->check(CLI::IsMember({"tsai", "full"}));
            sub.add_option("--objective", args->objective,
                           "refinement error: undistorted (Willson) or distorted image plane")
                ->check(CLI::IsMember({"undistorted", "distorted"}));
            sub.add_option("--known-f-m", args->known_f_m,
                           "known focal length in metres (for a target parallel to the image plane)")
                ->check(FiniteNumber(0.0, 1.0, "m", /*min_open=*/true));
            sub.add_option("--camera-side", args->camera_side,
                           "side of the target plane the camera is on: 1 (+z, world z up; default), -1, 0 (either)")
                ->check(CLI::IsMember({-1, 0, 1}));
            sub.add_option("--options", args->options, "YAML with groups calibration and dot_grid");
            sub.add_option("--output", args->output, "write the calibration YAML here");
            sub.add_option("--name", args->name,
                           "viewpoint name: --output becomes (or gains) a named set of viewpoints");
            return [args, points, image] {
              if (points->count() == 0 && image->count() == 0) {
                throw InvalidArgumentError("give --points FILE or --image FILE");
              }
              return RunCalibrate(*args);
            };
          }};
}

}  // namespace grasp::cli

// grasp model CAPTURE_DIR --output CLOUD.ply [--no-laser] [--debug DIR] [--config FILE.yaml]
//                         [--mode stepped|exact] [--pitch-m P]
// The model of thesis ch. 5 from a capture folder (docs/formats.md): the cloud of
// beam end points, and a JSON summary on stdout (points, per-view status, timings).
// With --debug: every silhouette, the model after each view drawn over a slanted
// image (Figure 5-8), and every laser frame with its stripe points, as PNG.
#include <unistd.h>

#include <filesystem>

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include "cli_common.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "grasp/carving/capture_io.hpp"
#include "grasp/carving/model.hpp"
#include "grasp/core/cloud_io.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/core/options.hpp"

namespace grasp::cli {
namespace {

namespace fs = std::filesystem;

struct ModelArgs {
  std::string capture;
  std::string output;
  std::string config;
  std::string debug;
  std::string mode;
  double pitch_m = 0.0;
  bool no_laser = false;
  bool overwrite = false;
};

/// The model's surface points drawn over a view's image (green), the silhouette's outline (blue).
cv::Mat DrawStage(const CaptureView& view, const BeamModel& stage, const cv::Mat* mask) {
  cv::Mat image = ImageToMat(view.image);
  if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  const PointCloud surface = stage.SurfacePoints();
  const Eigen::Matrix2Xd pixels = view.camera.ProjectMany(surface.points);
  for (Eigen::Index i = 0; i < pixels.cols(); ++i) {
    if (!pixels.col(i).allFinite()) continue;
    const cv::Point p(static_cast<int>(std::lround(pixels(0, i))), static_cast<int>(std::lround(pixels(1, i))));
    if (p.x >= 0 && p.y >= 0 && p.x < image.cols && p.y < image.rows) image.at<cv::Vec3b>(p) = cv::Vec3b(60, 220, 60);
  }
  if (mask != nullptr && !mask->empty()) {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask->clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    cv::drawContours(image, contours, -1, cv::Scalar(255, 120, 0), 1);
  }
  return image;
}

void WriteDebug(const fs::path& dir, const Capture& capture, const ModelResult& model) {
  fs::create_directories(dir / "silhouettes");
  fs::create_directories(dir / "stages");
  for (std::size_t i = 0; i < model.views.size() && i < model.silhouettes.size(); ++i) {
    const Silhouette& s = model.silhouettes[i];
    const std::string& name = model.views[i].name;
    if (!s.mask.empty()) SaveImageFile((dir / "silhouettes" / (name + "_mask.png")).string(), s.mask);
    if (!s.thresholded.empty()) SaveImageFile((dir / "silhouettes" / (name + "_edges.png")).string(), s.thresholded);
  }
  // Figure 5-8: the model after each carving view (and after the laser), drawn over the first slanted view.
  const CaptureView* reference = capture.views.size() > 1 ? &capture.views[1] : &capture.views.front();
  const cv::Mat* reference_mask = nullptr;
  for (std::size_t i = 0; i < model.views.size() && i < model.silhouettes.size(); ++i) {
    if (model.views[i].name == reference->name) reference_mask = &model.silhouettes[i].mask;
  }
  std::size_t stage = 0;
  std::vector<cv::Mat> drawn;
  for (const ModelViewReport& view : model.views) {
    if (!view.used || stage >= model.stages.size()) continue;
    drawn.push_back(DrawStage(*reference, model.stages[stage], reference_mask));
    SaveImageFile((dir / "stages" / fmt::format("{:02d}_after_{}.png", stage, view.name)).string(), drawn.back());
    ++stage;
  }
  if (model.laser && stage < model.stages.size()) {
    drawn.push_back(DrawStage(*reference, model.stages[stage], reference_mask));
    SaveImageFile((dir / "stages" / fmt::format("{:02d}_after_laser.png", stage)).string(), drawn.back());
  }
  // Figure 5-8 as one sheet: the stages cropped to the object (its silhouette's box in the reference
  // view, grown by half on each side), three to a row, in order, at half size.
  if (!drawn.empty()) {
    cv::Rect crop(0, 0, drawn.front().cols, drawn.front().rows);
    if (reference_mask != nullptr && !reference_mask->empty() && cv::countNonZero(*reference_mask) > 0) {
      const cv::Rect box = cv::boundingRect(*reference_mask);
      const int grow = std::max(box.width, box.height) / 2;
      crop = cv::Rect(box.x - grow, box.y - grow, box.width + 2 * grow, box.height + 2 * grow) & crop;
    }
    const int rows = static_cast<int>((drawn.size() + 2) / 3);
    cv::Mat sheet(rows * crop.height, 3 * crop.width, CV_8UC3, cv::Scalar(0, 0, 0));
    for (std::size_t i = 0; i < drawn.size(); ++i) {
      drawn[i](crop).copyTo(sheet(cv::Rect(static_cast<int>(i % 3) * crop.width, static_cast<int>(i / 3) * crop.height,
                                           crop.width, crop.height)));
    }
    cv::Mat small;  // half size: a sheet of a whole pitch of stages stays small enough to look at
    cv::resize(sheet, small, cv::Size(sheet.cols / 2, sheet.rows / 2), 0, 0, cv::INTER_AREA);
    SaveImageFile((dir / "stages" / "sheet.png").string(), small);
  }
  if (capture.laser) {
    fs::create_directories(dir / "laser");
    for (std::size_t k = 0; k < capture.laser->frames.size(); ++k) {
      cv::Mat image = ImageToMat(capture.laser->frames[k].image);
      for (const StripePeak& peak : ExtractStripe(capture.laser->frames[k].image, ModelOptions{}.laser.stripe)) {
        cv::circle(image, cv::Point2d(peak.column_px, peak.row_px), 1, cv::Scalar(60, 220, 60), cv::FILLED);
      }
      SaveImageFile((dir / "laser" / fmt::format("frame_{:04d}.png", k)).string(), image);
    }
  }
}

int RunModel(const ModelArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  OutputFiles outputs;
  outputs.AddInput(fs::path(args.capture) / "capture.yaml");
  outputs.AddInput(args.config);
  const fs::path cloud_path = outputs.Add(args.output, "--output");
  CloudFormatFromPath(args.output);  // a bad extension fails before the work
  std::error_code ec;
  if (!args.debug.empty() && fs::exists(args.debug, ec) && !args.overwrite) {
    throw FileError(fmt::format("{}: --debug folder already exists (give --overwrite to replace it)", args.debug));
  }

  ModelOptions options;
  if (!args.config.empty()) {
    const std::vector<OptionGroup> groups = DescribeModelOptions(options);
    LoadOptionsYamlFile(args.config, groups);
  }
  if (args.no_laser) options.use_laser = false;
  if (!args.mode.empty()) options.carve.mode = args.mode == "exact" ? CarveMode::kExact : CarveMode::kStepped;
  if (args.pitch_m > 0.0) options.carve.pitch_m = args.pitch_m;
  options.keep_diagnostics = !args.debug.empty();
  ValidateModelOptions(options);

  const Capture capture = LoadCapture(args.capture);
  const double load_s = SecondsSince(start);
  if (options.use_laser && !capture.laser) {
    throw InvalidArgumentError(fmt::format("{}: the capture has no laser scan (give --no-laser for the silhouette model)",
                                           args.capture));
  }
  const ModelResult model = BuildModel(capture, options);
  if (!model.ok()) throw InvalidArgumentError(fmt::format("{}: no model: {}", args.capture, model.failure));
  if (model.laser && model.laser->measurement.object_points == 0) {
    throw InvalidArgumentError(fmt::format("{}: no laser stripe on the object in any of the {} frames (give --no-laser "
                                           "for the silhouette model)",
                                           args.capture, capture.laser->frames.size()));
  }

  WritePointCloud(cloud_path, model.cloud_W);
  if (!args.debug.empty()) {
    // The debug folder is made beside its target and renamed into place: all of it or none.
    const fs::path target(args.debug);
    const fs::path temporary = (target.has_parent_path() ? target.parent_path() : fs::path(".")) /
                               fmt::format(".{}.{}.tmp", target.filename().string(), ::getpid());
    fs::remove_all(temporary, ec);
    try {
      WriteDebug(temporary, capture, model);
      if (fs::exists(target, ec)) fs::remove_all(target);
      fs::rename(temporary, target);
    } catch (...) {
      fs::remove_all(temporary, ec);
      throw;
    }
  }

  nlohmann::json views = nlohmann::json::array();
  for (const ModelViewReport& v : model.views) {
    views.push_back({{"name", v.name},
                     {"status", SilhouetteStatusName(v.status)},
                     {"reason", v.reason},
                     {"area_px", v.area_px},
                     {"used", v.used},
                     {"beams_shortened", v.carve.beams_shortened},
                     {"beams_removed", v.carve.beams_removed},
                     {"volume_after_m3", v.used ? nlohmann::json(v.carve.volume_m3) : nlohmann::json(nullptr)}});
  }
  nlohmann::json laser = nullptr;
  if (model.laser) {
    const LaserRefinementDiagnostics& l = *model.laser;
    laser = {{"frames", capture.laser->frames.size()},
             {"object_points", l.measurement.object_points},
             {"table_points", l.measurement.table_points},
             {"upper_bound_points", l.measurement.upper_bound_points},
             {"beams_shortened", l.cutter.beams_shortened},
             {"beams_removed", l.cutter.beams_removed},
             {"volume_before_m3", l.cutter.volume_before_m3},
             {"volume_after_m3", l.cutter.volume_after_m3}};
  }
  const Eigen::AlignedBox3d& b = model.block_W;
  nlohmann::json out = {
      {"capture", args.capture},
      {"output", args.output},
      {"points", model.cloud_W.size()},
      {"beams", model.beams.ExistingBeams()},
      {"volume_m3", model.beams.Volume()},
      {"pitch_m", options.carve.pitch_m},
      {"mode", CarveModeName(options.carve.mode)},
      {"starting_block_W", {{"min", ToJson(Eigen::Vector3d(b.min()))}, {"max", ToJson(Eigen::Vector3d(b.max()))}}},
      {"views", views},
      {"skipped_at_capture", capture.skipped},
      {"laser", laser},
      {"debug", args.debug.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.debug)},
      {"timing_s",
       {{"load", load_s},
        {"silhouettes", model.timing.silhouettes_s},
        {"carve", model.timing.carve_s},
        {"laser", model.timing.laser_s},
        {"model", model.timing.total_s},
        {"total", SecondsSince(start)}}}};
  outputs.Commit();
  WriteOutput("", out.dump(2));
  return kExitOk;
}

}  // namespace

Command ModelCommand() {
  return {"model", "the model of an unknown object from a capture folder (thesis ch. 5): a cloud and a JSON summary",
          [](CLI::App& sub) -> std::function<int()> {
            auto args = std::make_shared<ModelArgs>();
            sub.add_option("CAPTURE_DIR", args->capture, "capture folder (docs/formats.md, `grasp capture`)")->required();
            sub.add_option("--output", args->output, "the model's cloud (.ply, .pcd, .xyz)")->required();
            sub.add_flag("--no-laser", args->no_laser, "the silhouette model only (§5.2), no laser refinement (§5.3)");
            sub.add_option("--debug", args->debug, "write silhouettes, model stages (Figure 5-8) and stripe overlays here");
            sub.add_flag("--overwrite", args->overwrite, "replace an existing --debug folder");
            sub.add_option("--config", args->config, "YAML groups silhouette, carve, laser, model (docs/cli.md)");
            sub.add_option("--mode", args->mode, "carving: stepped (the thesis, Figure 5-7) or exact")
                ->check(CLI::IsMember({"stepped", "exact"}));
            sub.add_option("--pitch-m", args->pitch_m, "beam pitch [m] (default: the carve group's)")
                ->check(FiniteNumber(1e-4, 0.02, "m"));
            return [args] { return RunModel(*args); };
          }};
}

}  // namespace grasp::cli

// grasp pose IMAGE --calibration CAL.yaml --targets MODEL.txt [--camera NAME] [--method M]
//                  [--config FILE.yaml] [--expected-diameter-px D] [--debug OVERLAY.png]
// The object's pose from one pose-camera image (thesis §7.4–7.7): the ring
// targets found and read (§7.6), matched to the target model (Figure 7-16),
// and POSIT or PnP (§7.5) through the calibrated camera. One JSON object on
// stdout: the targets (id, centroid, box, boundary length), every rejected
// blob with its reason, and the pose (X_CO, X_WO, method, reprojection
// error) or null with the reason. "no pose" is an outcome: exit 0 with
// "status" saying why (docs/cli.md's rule for outcomes).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <opencv2/imgproc.hpp>

#include "camera_json.hpp"
#include "cli_common.hpp"
#include "grasp/camera/calibration_io.hpp"
#include "grasp/camera/dot_grid.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/core/options.hpp"
#include "grasp/evaluation/pose_estimation.hpp"
#include "grasp/evaluation/target_detection.hpp"
#include "grasp/evaluation/target_model.hpp"

namespace grasp::cli {
namespace {

struct PoseArgs {
  std::string image;
  std::string calibration;
  std::string camera;
  std::string targets;
  std::string method = PoseMethodName(PoseMethod::kPositRefined);
  std::string config;
  std::string debug;
  double expected_diameter_px = 0.0;
};

TsaiCamera PickCamera(const PoseArgs& args) {
  const std::vector<NamedCalibration> calibrations = LoadCalibrationFile(args.calibration);
  if (args.camera.empty()) {
    if (calibrations.size() == 1) return calibrations.front().camera;
    std::string names;
    for (const NamedCalibration& c : calibrations) names += (names.empty() ? "" : ", ") + c.name;
    throw InvalidArgumentError(
        fmt::format("{}: holds {} calibrations ({}); name one with --camera", args.calibration, calibrations.size(), names));
  }
  for (const NamedCalibration& c : calibrations) {
    if (c.name == args.camera) return c.camera;
  }
  throw InvalidArgumentError(fmt::format("{}: no calibration named '{}'", args.calibration, args.camera));
}

nlohmann::json Vec2(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }
nlohmann::json Box(const cv::Rect& r) { return {r.x, r.y, r.width, r.height}; }

void DrawOverlay(const std::string& path, cv::Mat image, const TargetDetection& found, const PoseEstimate& pose,
                 const TsaiCamera& camera) {
  for (const RejectedBlob& b : found.rejected) cv::rectangle(image, b.box, cv::Scalar(0, 160, 255), 1);
  for (const DetectedTarget& t : found.targets) {
    cv::rectangle(image, t.box, cv::Scalar(60, 220, 60), 1);
    cv::putText(image, std::to_string(t.id), cv::Point(t.box.x, t.box.y - 3), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(60, 220, 60), 1);
  }
  if (pose.ok()) {
    // The object frame's axes, 20 mm long: x red, y green, z blue (Figure 7-18).
    const Eigen::Isometry3d X_WO = camera.X_WC() * pose.X_CO;
    const auto px = [&](const Eigen::Vector3d& p_O) { return camera.Project(X_WO * p_O); };
    const std::optional<Eigen::Vector2d> o = px(Eigen::Vector3d::Zero());
    const cv::Scalar colours[3] = {cv::Scalar(0, 0, 255), cv::Scalar(0, 255, 0), cv::Scalar(255, 0, 0)};
    for (int k = 0; k < 3 && o; ++k) {
      if (const std::optional<Eigen::Vector2d> tip = px(0.02 * Eigen::Vector3d::Unit(k))) {
        cv::line(image, cv::Point2d(o->x(), o->y()), cv::Point2d(tip->x(), tip->y()), colours[k], 2);
      }
    }
  }
  SaveImageFile(path, image);
}

int RunPose(const PoseArgs& args) {
  OutputFiles outputs;
  for (const std::string* input : {&args.image, &args.calibration, &args.targets, &args.config}) outputs.AddInput(*input);
  const std::filesystem::path debug_path = outputs.Add(args.debug, "--debug");
  const PoseMethod method = PoseMethodFromName(args.method);
  TargetDetectionOptions detection_options;
  PoseOptions pose_options;
  if (!args.config.empty()) {
    std::vector<OptionGroup> groups = {DescribeTargetDetectionOptions(detection_options),
                                       DescribePoseOptions(pose_options)};
    LoadOptionsYamlFile(args.config, groups);
  }
  if (args.expected_diameter_px > 0.0) {
    detection_options = ScaledTargetFilter(detection_options, args.expected_diameter_px);
  }
  ValidateTargetDetectionOptions(detection_options);
  ValidatePoseOptions(pose_options);
  const TsaiCamera camera = PickCamera(args);
  const TargetModel model = LoadTargetModel(args.targets);
  const cv::Mat image = LoadImageFile(args.image);
  if (image.channels() != 3) {
    throw InvalidArgumentError(fmt::format("{}: a {}-channel image; the targets are found by colour (expected RGB)",
                                           args.image, image.channels()));
  }
  if (camera.sensor.width_px > 0 && (image.cols != camera.sensor.width_px || image.rows != camera.sensor.height_px)) {
    throw InvalidArgumentError(fmt::format("{}: the image is {} x {} pixels but the calibration's sensor is {} x {}",
                                           args.image, image.cols, image.rows, camera.sensor.width_px,
                                           camera.sensor.height_px));
  }

  const auto start = std::chrono::steady_clock::now();
  const TargetDetection found = DetectTargets(image, detection_options);
  std::vector<int> unknown;
  const std::vector<PointMatch> matches = MatchTargets(found, model, &unknown);
  const PoseEstimate pose = EstimatePose(matches, camera, method, pose_options);
  const double elapsed_s = SecondsSince(start);

  nlohmann::json targets = nlohmann::json::array();
  for (const DetectedTarget& t : found.targets) {
    targets.push_back({{"id", t.id},
                       {"in_model", model.Find(t.id) != nullptr},
                       {"centroid_px", Vec2(t.centroid_px)},
                       {"box_px", Box(t.box)},
                       {"boundary_px", t.boundary_px}});
  }
  nlohmann::json rejected = nlohmann::json::array();
  for (const RejectedBlob& b : found.rejected) {
    rejected.push_back({{"reason", BlobRejectionName(b.reason)},
                        {"id", b.id >= 0 ? nlohmann::json(b.id) : nlohmann::json(nullptr)},
                        {"centroid_px", Vec2(b.centroid_px)},
                        {"box_px", Box(b.box)},
                        {"boundary_px", b.boundary_px}});
  }
  nlohmann::json pose_json = nullptr;
  if (pose.ok()) {
    pose_json = {{"X_CO", ToJson(pose.X_CO)},
                 {"X_WO", ToJson(camera.X_WC() * pose.X_CO)},
                 {"centre_C", ToJson(Eigen::Vector3d(pose.X_CO * model.centre_O))},
                 {"reprojection_rms_px", pose.reprojection_rms_px},
                 {"reprojection_max_px", pose.reprojection_max_px},
                 {"iterations", pose.iterations}};
  }
  if (!debug_path.empty()) DrawOverlay(debug_path.string(), image.clone(), found, pose, camera);
  outputs.Commit();
  std::cout << nlohmann::json{{"image", args.image},
                              {"status", PoseStatusName(pose.status)},
                              {"reason", pose.ok() ? nlohmann::json(nullptr) : nlohmann::json(pose.reason)},
                              {"method", PoseMethodName(method)},
                              {"points", pose.points},
                              {"targets", targets},
                              {"unknown_ids", unknown},
                              {"rejected", rejected},
                              {"pose", pose_json},
                              {"time_s", elapsed_s}}
                   .dump()
            << '\n';
  CheckStdout();
  return kExitOk;
}

}  // namespace

Command PoseCommand() {
  return {"pose", "the object's pose from one pose-camera image: ring targets, then POSIT or PnP (ch. 7)",
          [](CLI::App& sub) -> std::function<int()> {
            auto args = std::make_shared<PoseArgs>();
            sub.add_option("IMAGE", args->image, "the pose image (PNG, RGB)")->required();
            sub.add_option("--calibration", args->calibration, "calibration YAML of the camera (grasp calibrate)")
                ->required();
            sub.add_option("--camera", args->camera, "the calibration's name when the file holds several");
            sub.add_option("--targets", args->targets, "target-model file (grasp targets --model-out)")->required();
            sub.add_option("--method", args->method, "posit | posit_refined | pnp_iterative | pnp_sqpnp")
                ->capture_default_str()
                ->check(CLI::IsMember({"posit", "posit_refined", "pnp_iterative", "pnp_sqpnp"}));
            sub.add_option("--config", args->config, "YAML with the groups 'targets' and 'pose'");
            sub.add_option("--expected-diameter-px", args->expected_diameter_px,
                           "a target's diameter seen face-on, to scale the §7.6.2.2 size limits (thesis: 89 px)")
                ->check(FiniteNumber(1.0, 10000.0, "px"));
            sub.add_option("--debug", args->debug, "write the image with the targets and the pose axes drawn (PNG)");
            return [args] { return RunPose(*args); };
          }};
}

}  // namespace grasp::cli

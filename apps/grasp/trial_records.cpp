#include "trial_records.hpp"

#include <memory>
#include <optional>

#include "cli_common.hpp"
#include "grasp/workcell/pose_evaluation.hpp"
#include "grasp/workcell/vision.hpp"

namespace grasp::cli {
namespace {

nlohmann::json VisionJson(const TrialRecord& r) {
  if (!r.vision) return nullptr;
  return {{"views_used", r.vision->views_used},
          {"views_skipped", r.vision->views_skipped},
          {"laser_frames", r.vision->laser_frames},
          {"model_points", r.vision->model_points},
          {"view_scale", r.vision->view_scale},
          {"rig_repeatability",
           {{"position_stddev_m", r.vision->rig_repeatability.position_stddev_m},
            {"rotation_stddev_rad", r.vision->rig_repeatability.rotation_stddev_rad}}},
          {"failure", r.vision->failure.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.vision->failure)}};
}

nlohmann::json ModelAccuracyJson(const std::optional<ModelAccuracy>& accuracy) {
  if (!accuracy) return nullptr;
  auto stats = [](const DistanceStats& d) { return nlohmann::json{{"mean", d.mean_m}, {"p95", d.p95_m}, {"max", d.max_m}}; };
  return {{"volume_ratio", accuracy->volume_ratio},
          {"model_to_surface_m", stats(accuracy->model_to_surface)},
          {"surface_to_model_m", stats(accuracy->surface_to_model)}};
}

nlohmann::json PoseEstimateJson(const std::optional<HeldPoseEvaluation>& pose) {
  if (!pose) return nullptr;
  const bool ok = pose->ok();
  nlohmann::json methods = nlohmann::json::object();
  for (const PoseMethodResult& m : pose->methods) {
    const bool has = m.status == PoseStatus::kOk;
    methods[PoseMethodName(m.method)] = {
        {"status", PoseStatusName(m.status)},
        {"translation_error_m", has ? nlohmann::json(m.translation_error_m) : nlohmann::json(nullptr)},
        {"rotation_error_rad", has ? nlohmann::json(m.rotation_error_rad) : nlohmann::json(nullptr)},
        {"reprojection_rms_px", has ? nlohmann::json(m.reprojection_rms_px) : nlohmann::json(nullptr)}};
  }
  return {{"status", PoseStatusName(pose->status)},
          {"reason", ok ? nlohmann::json(nullptr) : nlohmann::json(pose->reason)},
          {"method", PoseMethodName(pose->method)},
          {"targets_found", pose->targets_found},
          {"blobs_rejected", pose->blobs_rejected},
          {"unknown_ids", pose->unknown_ids},
          {"X_GO", ok ? ToJson(pose->X_GO) : nlohmann::json(nullptr)},
          {"X_GO_true", ToJson(pose->X_GO_true)},
          {"reprojection_rms_px", ok ? nlohmann::json(pose->reprojection_rms_px) : nlohmann::json(nullptr)},
          {"translation_error_m", ok ? nlohmann::json(pose->translation_error_m) : nlohmann::json(nullptr)},
          {"rotation_error_rad", ok ? nlohmann::json(pose->rotation_error_rad) : nlohmann::json(nullptr)},
          {"methods", methods}};
}

}  // namespace

nlohmann::json DropJson(const DropResult& drop) {
  return {{"X_WO", ToJson(drop.X_WO)},
          {"X_WO_initial", ToJson(drop.X_WO_initial)},
          {"tilt_rad", drop.tilt_rad},
          {"z_axis_tilt_rad", drop.z_axis_tilt_rad},
          {"settled", drop.settled},
          {"status", DropStatusName(drop.status)},
          {"sim_time_s", drop.sim_time_s}};
}

nlohmann::json ExecutionJson(const ExecutionResult& run) {
  nlohmann::json contacts = nlohmann::json::array();
  for (const auto& c : run.contacts) {
    contacts.push_back({{"phase", c.phase},
                        {"gripper_geom", c.gripper_geom},
                        {"surface_geom", c.surface_geom},
                        {"first_time_s", c.first_time_s},
                        {"max_normal_force_n", c.max_normal_force_n}});
  }
  return {{"held", run.held},
          {"reason", run.held ? nlohmann::json(nullptr) : nlohmann::json(ExecutionOutcomeName(run.reason))},
          {"lift_m", run.lift_m},
          {"X_GO", ToJson(run.X_GO)},
          {"slip_m", run.slip_m},
          {"slip_angle_rad", run.slip_angle_rad},
          {"jaw_opening_m", run.jaw_opening_m},
          {"housing_force_n", run.housing_force_n},
          {"sim_time_s", run.sim_time_s},
          {"contacts", contacts}};
}

nlohmann::json TrialJson(const TrialRecord& r) {
  nlohmann::json rejected = nlohmann::json::object();
  for (const Constraint c : PlannerConstraints(r.planner)) {
    rejected[ConstraintName(c)] = r.rejected[static_cast<std::size_t>(c)];
  }
  nlohmann::json alternatives = nlohmann::json::array();
  for (const auto& g : r.alternatives) alternatives.push_back(GraspJson(g, r.planner));
  nlohmann::json execution = nullptr;
  if (r.execution) {
    execution = ExecutionJson(*r.execution);
    execution.erase("held");
    execution.erase("reason");
  }
  return {
      {"seed", r.seed},
      {"object", r.object},
      {"surface", TableSurfaceName(r.surface)},
      {"model", TrialModelName(r.model)},
      {"vision", VisionJson(r)},
      {"model_accuracy", ModelAccuracyJson(r.model_accuracy)},
      {"silhouette_accuracy", ModelAccuracyJson(r.silhouette_accuracy)},
      {"planner", TrialPlannerName(r.planner)},
      {"planner_support", r.planner_support},
      {"repeatability",
       {{"position_stddev_m", r.repeatability.position_stddev_m},
        {"rotation_stddev_rad", r.repeatability.rotation_stddev_rad}}},
      {"X_WG_executed", r.X_WG_executed ? ToJson(*r.X_WG_executed) : nlohmann::json(nullptr)},
      {"X_WO", ToJson(r.drop.X_WO)},
      {"tilt_rad", r.drop.tilt_rad},
      {"settled", r.drop.settled},
      {"drop_status", DropStatusName(r.drop.status)},
      {"attempts", r.attempts},
      {"cloud_points", r.cloud_points},
      {"hull_facets", r.hull_facets},
      {"status", TrialStatusName(r.status)},
      {"held", r.held},
      {"reason", r.reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.reason)},
      {"grasp", r.grasp ? GraspJson(*r.grasp, r.planner) : nlohmann::json(nullptr)},
      {"alternatives", alternatives},
      {"plan",
       {{"summary", r.plan_summary}, {"candidates", r.candidates}, {"feasible", r.feasible}, {"rejected", rejected}}},
      {"execution", execution},
      {"pose_estimate", PoseEstimateJson(r.pose_estimate)},
      {"timing_s",
       {{"drop", r.timing.drop_s},
        {"capture", r.timing.capture_s},
        {"cloud", r.timing.cloud_s},
        {"hull", r.timing.hull_s},
        {"plan", r.timing.plan_s},
        {"execute", r.timing.execute_s},
        {"evaluate", r.timing.evaluate_s},
        {"total", r.timing.total_s}}},
  };
}

TrialOptions MakeTrialOptions(const TrialSettings& s, const PlanningConfig& config) {
  TrialOptions options;
  options.planner = s.planner;
  options.model = s.model;
  options.hull = config.hull;
  options.planner_options = config.planner;
  options.antipodal = config.antipodal;
  options.flat_face = config.flat_face;
  options.contact = config.contact;
  options.max_tumbles = s.max_tumbles;
  options.planner_knows_support = s.planner_knows_support;
  options.repeatability = s.repeatability ? s.grasp_error : RepeatabilityOptions{0.0, 0.0};
  // The same robot carries the camera: the same position error per move, and the arm's own rotation
  // error (kArmRepeatability: the grasp's larger one includes the object turning in the jaws).
  options.vision.rig.repeatability = s.repeatability
                                         ? RepeatabilityOptions{s.grasp_error.position_stddev_m, s.camera_rotation_stddev_rad}
                                         : RepeatabilityOptions{0.0, 0.0};
  options.vision.rig.camera.render.pixel_noise_stddev = s.pixel_noise_stddev;
  options.pose_evaluation.render.pixel_noise_stddev = s.pixel_noise_stddev;
  options.evaluate_pose = s.evaluate_pose;
  options.pose_evaluation.method = s.pose_method;
  return options;
}

std::string TrialOutcomeText(const TrialRecord& record) {
  if (record.status == TrialStatus::kNoGrasp) return "no_grasp (" + record.reason + ")";
  return record.held ? std::string("held") : "failed (" + record.reason + ")";
}

void CalibrateCellForTrials(const SceneOptions& scene, const SimObject& object, TrialOptions& options) {
  if (options.evaluate_pose && SimObjectTargetModel(object)) {
    options.pose_camera =
        std::make_shared<const PoseCameraCalibration>(CalibrateSimPoseCamera(scene, options.pose_evaluation));
  }
  if (options.model == TrialModel::kVision) {
    options.calibration = std::make_shared<const ViewpointCalibration>(CalibrateSimCell(scene, options.vision));
  }
}

}  // namespace grasp::cli

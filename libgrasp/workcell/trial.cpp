#include "grasp/workcell/trial.hpp"

#include "grasp/workcell/trial_geometry.hpp"

#include <algorithm>
#include <chrono>
#include <map>

#include <fmt/format.h>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

using WallClock = std::chrono::steady_clock;

double SecondsSince(WallClock::time_point start) {
  return std::chrono::duration<double>(WallClock::now() - start).count();
}

void ValidateTrialOptions(const TrialOptions& options) {
  if (options.max_alternatives < 0) {
    throw InvalidArgumentError(fmt::format("max_alternatives = {}; must be >= 0", options.max_alternatives));
  }
  if (options.max_tumbles < 0) {
    throw InvalidArgumentError(fmt::format("max_tumbles = {}; must be >= 0", options.max_tumbles));
  }
  ValidateRepeatabilityOptions(options.repeatability);
}

/// The points of the cloud (and their normals) at the given indices.
PointCloud SelectCloud(const PointCloud& cloud_W, const std::vector<int>& kept) {
  PointCloud out;
  out.points = SelectPoints(cloud_W.points, kept);
  if (cloud_W.has_normals()) out.normals = SelectPoints(cloud_W.normals, kept);
  return out;
}

/// Why a pose has no grasp: the pose constraint (grasp angle … support
/// collision) that removed the most candidates when any candidate passed the
/// object's own constraints — those are the ones that decided it — else the
/// object constraint that removed the most (first in Constraint order on ties).
std::string DominantConstraint(const PlanResult& plan) {
  auto best_of = [&plan](bool object) {
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < kConstraintCount; ++i) {
      if (IsObjectConstraint(static_cast<Constraint>(i)) != object || plan.rejected[i] == 0) continue;
      if (!best || plan.rejected[i] > plan.rejected[*best]) best = i;
    }
    return best;
  };
  std::optional<std::size_t> best = best_of(false);
  if (!best) best = best_of(true);
  if (!best) return "no_candidates";
  return ConstraintName(static_cast<Constraint>(*best));
}

TrialRecord RunTrialImpl(PhysicsWorld& world, const SimObject& object, std::uint64_t seed, const TrialOptions& options,
                         TrialGeometry* geometry);

}  // namespace

const char* TrialPlannerName(TrialPlanner planner) { return PlannerKindName(planner); }

TrialPlanner TrialPlannerFromName(const std::string& name) { return PlannerKindFromName(name); }

const char* TrialModelName(TrialModel model) { return model == TrialModel::kOracle ? "oracle" : "vision"; }

TrialModel TrialModelFromName(const std::string& name) {
  if (name == "oracle") return TrialModel::kOracle;
  if (name == "vision") return TrialModel::kVision;
  throw InvalidArgumentError(fmt::format("model '{}' is unknown; expected oracle or vision", name));
}

const char* TrialStatusName(TrialStatus status) { return status == TrialStatus::kOk ? "ok" : "no_grasp"; }

OracleObservation DropAndObserve(PhysicsWorld& world, const SimObject& object, std::uint64_t seed,
                                 const TrialOptions& options) {
  Rng rng(seed);
  OracleObservation observation;
  observation.drop = world.Drop(rng, options.drop);
  observation.cloud_W = OracleCloud(object, observation.drop.X_WO, options.cloud, rng);
  if (options.planner_knows_support) {
    const PlannerOptions planner_options = PlannerOptionsFor(world.Scene().cell, options.planner_options, true);
    observation.cloud_W =
        SelectCloud(observation.cloud_W, PointsAboveSupport(observation.cloud_W.points, planner_options));
  }
  return observation;
}

TrialRecord RunTrial(PhysicsWorld& world, const SimObject& object, std::uint64_t seed,
                           const TrialOptions& options) {
  return RunTrialImpl(world, object, seed, options, nullptr);
}

TrialRecord RunTrial(PhysicsWorld& world, const SimObject& object, std::uint64_t seed, const TrialOptions& options,
                     TrialGeometry& geometry) {
  geometry = TrialGeometry{};
  return RunTrialImpl(world, object, seed, options, &geometry);
}

namespace {

TrialRecord RunTrialImpl(PhysicsWorld& world, const SimObject& object, std::uint64_t seed, const TrialOptions& options,
                         TrialGeometry* geometry) {
  ValidateTrialOptions(options);
  const auto start = WallClock::now();
  // The planner plans for the simulated cell's own jaws (and support): one description for both.
  PlannerOptions planner_options =
      PlannerOptionsFor(world.Scene().cell, options.planner_options, options.planner_knows_support);
  planner_options.max_grasps = std::max(planner_options.max_grasps, 1 + options.max_alternatives);

  TrialRecord record;
  record.seed = seed;
  record.object = object.name;
  record.surface = world.Scene().cell.table.surface;
  record.planner = options.planner;
  record.repeatability = options.repeatability;
  record.attempts = 0;
  record.planner_support = planner_options.support.has_value();
  record.model = options.model;

  std::shared_ptr<const ViewpointCalibration> calibration = options.calibration;
  if (options.model == TrialModel::kVision) {
    ValidateModelOptions(options.vision.model);
    ValidateCaptureOptions(options.vision.capture);
    if (calibration == nullptr) {
      const auto t = WallClock::now();
      calibration = std::make_shared<const ViewpointCalibration>(CalibrateSimCell(world.Scene(), options.vision));
      record.timing.capture_s += SecondsSince(t);
    }
  }

  Rng rng(seed);
  PlanResult plan;
  for (int attempt = 0; attempt <= options.max_tumbles; ++attempt) {
    ++record.attempts;
    auto t = WallClock::now();
    record.drop = world.Drop(rng, options.drop);
    record.timing.drop_s += SecondsSince(t);

    t = WallClock::now();
    PointCloud observed_W;
    BeamModel vision_beams;
    std::optional<ModelResult> silhouette_model;
    double capture_s = 0.0;  // inside this stage's wall time, counted apart
    if (options.model == TrialModel::kOracle) {
      observed_W = OracleCloud(object, record.drop.X_WO, options.cloud, rng);
    } else {
      VisionObservation seen;
      try {
        seen = ObserveWithVision(object, record.drop.X_WO, world.Scene(), options.vision, *calibration,
                                 CaptureSeed(seed + static_cast<std::uint64_t>(attempt)));
      } catch (const CaptureError& e) {
        // The procedure found no object to capture (or could not centre on it): an outcome, not a fault.
        seen.model.failure = e.what();
      }
      capture_s = seen.capture_s;
      record.timing.capture_s += capture_s;
      TrialRecord::VisionSummary summary;
      for (const ModelViewReport& view : seen.model.views) {
        if (view.used) {
          summary.views_used.push_back(view.name);
        } else {
          summary.views_skipped.push_back(fmt::format("{}: {}", view.name, SilhouetteStatusName(view.status)));
        }
      }
      for (const std::string& skipped : seen.capture.skipped) summary.views_skipped.push_back(skipped);
      summary.laser_frames = seen.capture.laser ? seen.capture.laser->frames.size() : 0;
      summary.model_points = seen.model.cloud_W.size();
      summary.view_scale = seen.report.view_scale;
      summary.rig_repeatability = options.vision.rig.repeatability;
      summary.failure = seen.model.failure;
      record.vision = std::move(summary);
      observed_W = seen.model.cloud_W;
      vision_beams = seen.model.beams;
      silhouette_model = seen.silhouette_model;
    }
    // §6.4.5, the one height filter: the points min_point_height_m above the
    // support the planner knows (the table plane z_w = 0 without one). The
    // hull is built on exactly these, so its indices index cloud_W and its normals.
    const PointCloud cloud_W = SelectCloud(observed_W, PointsAboveSupport(observed_W.points, planner_options));
    record.timing.cloud_s += SecondsSince(t) - capture_s;
    if (options.model == TrialModel::kVision) {
      record.model_accuracy.reset();
      if (!cloud_W.empty()) {
        ModelAccuracyOptions accuracy;
        accuracy.keep = [&planner_options](const Eigen::Matrix3Xd& points) {
          return PointsAboveSupport(points, planner_options);
        };
        accuracy.seed = seed;
        record.model_accuracy = MeasureModelAccuracy(observed_W, vision_beams.SurfacePoints(), object.visual_mesh_O,
                                                     record.drop.X_WO, accuracy);
        record.silhouette_accuracy.reset();
        if (silhouette_model && silhouette_model->ok()) {
          record.silhouette_accuracy = MeasureModelAccuracy(silhouette_model->cloud_W, silhouette_model->beams.SurfacePoints(),
                                                            object.visual_mesh_O, record.drop.X_WO, accuracy);
        }
      }
    }
    record.cloud_points = planner_options.support ? cloud_W.size() : observed_W.size();

    t = WallClock::now();
    ConvexHull hull;
    bool hull_ok = true;
    try {
      hull = ComputeConvexHull(cloud_W.points, options.hull);
    } catch (const DegenerateInputError&) {
      hull_ok = false;  // e.g. almost nothing above the minimum tip height: nothing to grasp
    }
    record.timing.hull_s += SecondsSince(t);
    if (geometry != nullptr) {
      geometry->cloud_W = cloud_W;
      geometry->hull = hull_ok ? hull : ConvexHull{};
    }
    if (!hull_ok) {
      plan = PlanResult{};
      record.hull_facets = 0;
      continue;
    }
    record.hull_facets = hull.facets.size();

    t = WallClock::now();
    plan = PlanWith(options.planner, hull, planner_options, options.antipodal, options.flat_face, cloud_W.normals,
                    options.contact);
    record.timing.plan_s += SecondsSince(t);
    if (plan.status == PlanStatus::kOk && !plan.grasps.empty()) break;
  }

  record.plan_summary = plan.Summary();
  record.rejected = plan.rejected;
  record.candidates = plan.candidates;
  record.feasible = plan.feasible;
  if (plan.status != PlanStatus::kOk || plan.grasps.empty()) {
    record.status = TrialStatus::kNoGrasp;
    record.reason = record.vision && !record.vision->failure.empty() ? "no_model"
                    : record.hull_facets == 0                         ? "degenerate_model"
                                                                      : DominantConstraint(plan);
    record.timing.total_s = SecondsSince(start);
    return record;
  }

  record.status = TrialStatus::kOk;
  record.grasp = plan.grasps.front();
  for (std::size_t i = 1; i < plan.grasps.size() && static_cast<int>(i) <= options.max_alternatives; ++i) {
    record.alternatives.push_back(plan.grasps[i]);
  }
  const GraspCommand command =
      PerturbGraspCommand({record.grasp->pose.X_WG, record.grasp->pose.approach_point}, options.repeatability, rng);
  record.X_WG_executed = command.X_WG;
  const auto t = WallClock::now();
  record.execution = world.ExecuteGrasp(record.drop.X_WO, command, options.execution);
  record.timing.execute_s = SecondsSince(t);
  record.held = record.execution->held;
  if (!record.held) record.reason = ExecutionOutcomeName(record.execution->reason);
  if (record.held && options.evaluate_pose && SimObjectTargetModel(object)) {
    const auto t_pose = WallClock::now();
    std::shared_ptr<const PoseCameraCalibration> pose_camera = options.pose_camera;
    if (!pose_camera) {
      pose_camera = std::make_shared<const PoseCameraCalibration>(
          CalibrateSimPoseCamera(world.Scene(), options.pose_evaluation));
    }
    const HeldObject held{command.X_WG, record.execution->X_GO, record.execution->jaw_opening_m};
    HeldPoseEvaluation pose =
        EvaluateHeldPose(object, world.Scene(), held, *pose_camera, options.pose_evaluation, seed);
    pose.image = Image{};
    pose.detection.mask.release();
    record.pose_estimate = std::move(pose);
    record.timing.evaluate_s = SecondsSince(t_pose);
  }
  record.timing.total_s = SecondsSince(start);
  return record;
}

}  // namespace

TrialRecord RunTrial(const SimObject& object, const SceneOptions& scene, std::uint64_t seed,
                           const TrialOptions& options) {
  PhysicsWorld world(object, scene);
  TrialRecord record = RunTrial(world, object, seed, options);
  record.surface = scene.cell.table.surface;
  return record;
}

void TrialSummary::Add(const TrialRecord& record) {
  ++trials;
  auto bump = [](std::vector<std::pair<std::string, int>>& tally, const std::string& name) {
    auto it = std::find_if(tally.begin(), tally.end(), [&](const auto& entry) { return entry.first == name; });
    if (it == tally.end()) {
      tally.emplace_back(name, 1);
      std::sort(tally.begin(), tally.end());
    } else {
      ++it->second;
    }
  };
  if (record.status == TrialStatus::kNoGrasp) {
    ++no_grasp;
    bump(no_grasp_reasons, record.reason);
  } else if (record.held) {
    ++held;
  } else {
    ++failed;
    bump(failure_reasons, record.reason);
  }
}

std::string TrialSummary::Line(const std::string& label) const {
  std::string line = fmt::format("{}: {}/{} held, {} no_grasp", label, held, trials, no_grasp);
  auto list = [](const std::vector<std::pair<std::string, int>>& tally) {
    std::string text;
    for (const auto& [name, count] : tally) text += fmt::format("{}{} {}", text.empty() ? "" : ", ", count, name);
    return text;
  };
  if (no_grasp > 0) line += fmt::format(" ({})", list(no_grasp_reasons));
  line += fmt::format(", {} failed", failed);
  if (failed > 0) line += fmt::format(" ({})", list(failure_reasons));
  return line;
}

}  // namespace grasp

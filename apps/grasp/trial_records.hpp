#pragma once
// What `grasp sim trial` and `grasp experiment` share: a trial's record as the
// JSON line both write (docs/results.md lists its keys), its outcome in words,
// and the cell's calibrations made once for many trials.
#include <nlohmann/json.hpp>

#include <string>

#include "cli_common.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_devices.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/workcell/trial.hpp"

namespace grasp::cli {

/// What `grasp sim trial` sets of a trial, and an experiment too (its file's keys).
struct TrialSettings {
  TrialPlanner planner = TrialPlanner::kThesis;
  TrialModel model = TrialModel::kOracle;
  int max_tumbles = 0;
  bool planner_knows_support = true;
  /// The robot's error at the grasp; off: a perfect robot, the camera's moves included.
  bool repeatability = true;
  RepeatabilityOptions grasp_error;
  /// The arm's own rotation error at every move of the camera and laser. [rad]
  double camera_rotation_stddev_rad = kArmRepeatability.rotation_stddev_rad;
  bool evaluate_pose = true;
  PoseMethod pose_method = PoseEvaluationOptions{}.method;
  /// Every simulated camera's pixel noise (the eye-in-hand and pose cameras). [grey levels]
  double pixel_noise_stddev = kSimPixelNoiseStddev;
};
/// The trial options of `settings` and a `--config` file's planning options.
TrialOptions MakeTrialOptions(const TrialSettings& settings, const PlanningConfig& config);

nlohmann::json DropJson(const DropResult& drop);
nlohmann::json ExecutionJson(const ExecutionResult& run);
/// One trial's record (one JSONL line of `sim trial --output`).
nlohmann::json TrialJson(const TrialRecord& record);
/// "held", "no_grasp (grasp_angle)" or "failed (slipped)".
std::string TrialOutcomeText(const TrialRecord& record);
/// §4.4 once for the cell, as on the robot: the pose camera's calibration when
/// the options evaluate the pose of an object with ring targets, and the
/// viewpoint and laser calibrations for the vision model; every trial run
/// with `options` then uses them.
void CalibrateCellForTrials(const SceneOptions& scene, const SimObject& object, TrialOptions& options);

}  // namespace grasp::cli

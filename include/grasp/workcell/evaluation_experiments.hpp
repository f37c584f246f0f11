#pragma once
// The thesis's three pose-repeatability experiments in the simulated workcell
// (§8.4.1, §8.4.2, §9.1–9.3, Tables 9-1 … 9-5), reproducible by seed:
//
//  - stationary (§8.4.1, Tables 9-1, 9-2): the block held in the jaws at the
//    pose position, the arm still, `images` pose images that differ only in
//    their pixel noise: the spread of each target's centroid and of the pose
//    is the camera's own;
//  - robot (§8.4.2, Table 9-3): the block inserted in the jaws, the arm sent
//    to the pose position `images` times, each move with its own repeatability
//    error (kArmRepeatability), and fresh noise;
//  - grasp (§9.3, Tables 9-4 flat table, 9-5 playfield): trials (RunTrial,
//    seeds first … first + images − 1), each held grasp's pose estimate set
//    against the perfect pose p — the block put in the jaws by hand
//    (PerfectBlockInJaws), measured through the same camera — by (7-3 … 7-8)
//    with the §7.7 symmetry folded.
//
// Poses are those of the §7.7 object frame (the block's centre) in the pose
// camera's frame c: its translation and the (7-6 … 7-8) angles of its
// rotation. Their means depend on where our camera stands, not the thesis's;
// the standard deviations are what compares. Each row carries the thesis's
// value beside ours.
//
//   grasp::EvaluationExperimentOptions options;          // 200 images, seed 1
//   options.test = grasp::EvaluationTest::kStationary;
//   grasp::EvaluationExperiment e = grasp::RunEvaluationExperiment(scene, options);
//   fmt::print("{}", grasp::EvaluationExperimentTable(e));
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "grasp/evaluation/pose_offset.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/workcell/pose_evaluation.hpp"
#include "grasp/workcell/trial.hpp"

namespace grasp {

enum class EvaluationTest {
  kStationary,  ///< "stationary": §8.4.1, Tables 9-1, 9-2
  kRobot,       ///< "robot": §8.4.2, Table 9-3
  kGrasp,       ///< "grasp": §9.3, Tables 9-4 (flat), 9-5 (playfield)
};
const char* EvaluationTestName(EvaluationTest test);
EvaluationTest EvaluationTestFromName(const std::string& name);

struct EvaluationExperimentOptions {
  EvaluationTest test = EvaluationTest::kStationary;
  /// Images (stationary, robot) or trials (grasp); the thesis took 200. [count]
  int images = 200;
  /// Seed of the first image or trial; image k uses seed + k.
  std::uint64_t seed = 1;
  /// The pose image, its targets and the pose method.
  PoseEvaluationOptions evaluation;
  /// The grasp test's trials (model, planner, tumbling; evaluate_pose is forced on).
  TrialOptions trial;
};

/// The block as a person puts it in the jaws (§7.3.1's perfect pose): its 57 mm width across the jaws (y_o along
/// x_G), its length along y_G, upright (z_o = −z_G), its underside level with the jaws' tips (o's origin, the
/// underside's centre, at G's), the jaws closed on it. (`gripper` is kept for a cell whose jaws need another
/// placement; the thesis block fits the default jaws.)
HeldObject PerfectBlockInJaws(const GripperModel& gripper);

/// One image's measurement (or one trial's).
struct EvaluationSample {
  std::uint64_t seed = 0;
  bool ok = false;
  std::string reason;  ///< why no pose (PoseStatusName: reason), or the trial's outcome
  /// The object's centre frame in the pose camera's frame (the estimate), and its (7-6 … 7-8) angles. [m], [rad]
  Eigen::Isometry3d X_C_centre = Eigen::Isometry3d::Identity();
  Eigen::Vector3d angles_rad = Eigen::Vector3d::Zero();
  /// Grasp test: the offsets from the perfect pose, (7-5)'s o·p⁻¹ and ours p⁻¹·o, symmetry folded (§7.7).
  std::optional<PoseOffset> thesis_offset;
  std::optional<PoseOffset> offset;
  /// Target centroids by id (Table 9-1). [px]
  std::map<int, Eigen::Vector2d> centroids_px;
  /// The estimate's errors against the simulator's truth. [m], [rad]
  double translation_error_m = 0.0;
  double rotation_error_rad = 0.0;
  /// Every pose method on the same targets (HeldPoseEvaluation::methods).
  std::vector<PoseMethodResult> methods;
};

/// One method's errors against the simulator's truth over the samples it gave a pose for.
struct MethodErrorStats {
  PoseMethod method = PoseMethod::kPosit;
  int poses = 0;
  double translation_mean_m = 0.0, translation_p95_m = 0.0;
  double rotation_mean_rad = 0.0, rotation_p95_rad = 0.0;
};

/// One row of a table: our mean and standard deviation beside the thesis's (NaN where the thesis has none).
struct EvaluationRow {
  std::string variable;
  std::string unit;
  double mean = 0.0;
  double stddev = 0.0;
  double thesis_mean = 0.0;
  double thesis_stddev = 0.0;
  int samples = 0;
};

struct EvaluationExperiment {
  EvaluationTest test = EvaluationTest::kStationary;
  TableSurface surface = TableSurface::kFlatTable;
  std::string table;  ///< "Table 9-2", …
  std::vector<EvaluationSample> samples;
  /// The pose rows (translation in mm, angles in rad), and for stationary the centroid rows (Table 9-1).
  std::vector<EvaluationRow> rows;
  std::vector<EvaluationRow> centroid_rows;
  /// Estimate against the simulator's truth over the samples with a pose: mean and 95th percentile. [m], [rad]
  double translation_error_mean_m = 0.0, translation_error_p95_m = 0.0;
  double rotation_error_mean_rad = 0.0, rotation_error_p95_rad = 0.0;
  int poses = 0;
  /// The same for every pose method, side by side.
  std::vector<MethodErrorStats> methods;
  /// The perfect pose as measured (grasp test).
  std::optional<Eigen::Isometry3d> X_C_perfect;
  PoseCameraCalibration calibration;
};

/// Runs one experiment (see the overview) in `scene`'s cell; the grasp test drops the block onto scene's surface.
EvaluationExperiment RunEvaluationExperiment(const SceneOptions& scene, const EvaluationExperimentOptions& options);

/// Tables 9-4 (flat table) and 9-5 (playfield) of any set of held grasps: the six rows (translation in mm, angles
/// in rad) of the offsets p⁻¹·o, beside the thesis's table for `surface`.
std::vector<EvaluationRow> GraspOffsetRows(const std::vector<PoseOffset>& offsets, TableSurface surface);
/// The thesis's name of that table: "Table 9-4" (flat table) or "Table 9-5".
const char* GraspOffsetTableName(TableSurface surface);

/// A held block's offset p⁻¹·o from the perfect pose (§7.3.1, PerfectBlockInJaws(gripper)), both poses those of
/// the block's centre frame (§7.7) in the gripper frame, §7.7's symmetry folded. X_GO: the block's frame (its
/// target model's frame, SimObjectTargetModel) in the gripper frame — a trial's pose estimate or the truth.
/// Frame-free, so it equals the grasp test's offset up to that test's measuring of p through the camera.
PoseOffset HeldBlockOffset(const Eigen::Isometry3d& X_GO, const GripperModel& gripper);

/// The experiment's table(s) as Markdown: variable, ours (mean, std), the thesis's (mean, std), samples.
std::string EvaluationExperimentTable(const EvaluationExperiment& experiment);

}  // namespace grasp

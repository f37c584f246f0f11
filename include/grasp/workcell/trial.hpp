#pragma once
// One trial of the thesis's testing procedure (§8.5.3) in the simulated
// workcell, with the oracle object model (grasp/workcell/oracle_cloud.hpp)
// or the vision model of ch. 5 (grasp/workcell/vision.hpp).
//
// §8.5.3: the object is dropped onto the playfield from a random pose
// (8-1 … 8-4), modelled, a grasp is planned and executed, and the trial is
// judged by whether the object is still held at the pose position. Here:
//  1. drop: PhysicsWorld::Drop with Rng(seed) (grasp/sim/physics.hpp);
//  2. model: OracleCloud of the settled object, drawn from the same Rng
//     right after the drop (so one seed fixes the whole trial); or, with
//     TrialModel::kVision, the capture of the object by the simulated rig
//     and BuildModel on it (seeded by CaptureSeed(seed + attempt), not from
//     the trial's Rng), then model_accuracy against the true surface, after
//     the fact;
//  3. hull with 2 mm facet merging (§6.2), then the thesis planner (§6.4,
//     §6.5) or the antipodal baseline;
//  4. execute the best grasp only (the thesis never retries a second class)
//     with the protocol of docs/sim.md (§3.2 steps 7–8), perturbed by the
//     robot's repeatability (RepeatabilityOptions, drawn from the same Rng
//     after the last cloud).
// The planner is told the support by default (planner_knows_support): the
// table plane and the playfield's bumps as PlannerOptions::support, and the
// cloud cut §6.4.5-style 5 mm above the local support instead of above
// z_w = 0 (PointsAboveSupport, applied once, before the hull; the hull's
// indices then index that cut cloud and its normals) — the perfect model includes the known playfield, as the thesis's
// program kept "the height of the playfield, stored as a variable" (§6.4.6).
// When the planner finds no grasp the trial's status is no_grasp and its
// reason is the pose constraint that removed the most candidates, or, when
// no candidate passed the object's own constraints, the object constraint
// that removed the most (§6.4.6 names the reasons). Tumbling (§6.4.6: re-drop the object and try again) is
// optional: with max_tumbles > 0 a no-grasp pose is followed by up to that
// many further drops from the same Rng, and `attempts` counts the drops.
//
// Everything except the wall-clock timings is a function of (object, scene,
// seed, options): the same inputs give the same record bit for bit, whatever
// the process ran before or in between (tests/workcell/oracle_trial_test.cpp,
// OracleTrial.RecordDoesNotDependOnProcessHistory).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

// First: grasp/sim/physics.hpp and the planner headers (see that header for why).
#include "grasp/planner/grasp_planner.hpp"
#include "grasp/planner/planner_options.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"
// Then the rest.
#include "grasp/core/point_cloud.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "grasp/workcell/model_accuracy.hpp"
#include "grasp/workcell/oracle_cloud.hpp"
#include "grasp/workcell/pose_evaluation.hpp"
#include "grasp/workcell/vision.hpp"

namespace grasp {

/// The planner of a trial: "thesis" (PlanGrasps, §6.4), "antipodal"
/// (PlanAntipodalGrasps), "flat_face" (PlanFlatFaceGrasps, Bone et al. 2008)
/// or "contact" (PlanContactGrasps: the thesis planner, then cloud contacts).
using TrialPlanner = PlannerKind;
const char* TrialPlannerName(TrialPlanner planner);
/// Throws InvalidArgumentError naming the value unless "thesis", "antipodal", "flat_face" or "contact".
TrialPlanner TrialPlannerFromName(const std::string& name);

/// What the planner plans on.
enum class TrialModel {
  kOracle,  ///< "oracle": the object's true surface (OracleCloud)
  kVision,  ///< "vision": the model from the capture (ch. 5; vision.hpp)
};
const char* TrialModelName(TrialModel model);
/// Throws InvalidArgumentError naming the value unless "oracle" or "vision".
TrialModel TrialModelFromName(const std::string& name);

struct TrialOptions {
  TrialPlanner planner = TrialPlanner::kThesis;
  TrialModel model = TrialModel::kOracle;
  /// The vision model's rig, capture and modelling (model = kVision).
  VisionOptions vision;
  /// The cell's §4.4 calibration (model = kVision); null: CalibrateSimCell(scene, vision) at every trial —
  /// give one made once to run many trials.
  std::shared_ptr<const ViewpointCalibration> calibration;
  HullOptions hull;
  /// Planner options; max_grasps is raised to 1 + max_alternatives if lower.
  /// Its min_point_height_m is the §6.4.5 hull-input filter. The gripper
  /// (and, with planner_knows_support, the support) are the world's cell's
  /// (PlannerOptionsFor): planner_options.gripper is not used — the planner
  /// plans for the jaws the simulator closes.
  PlannerOptions planner_options;
  /// The antipodal baseline's own options (planner = kAntipodal).
  AntipodalOptions antipodal;
  /// The flat-face baseline's own options (planner = kFlatFace).
  FlatFaceOptions flat_face;
  /// The contact planner's own options (planner = kContact).
  ContactPlannerOptions contact;
  OracleCloudOptions cloud;
  DropOptions drop;
  ExecutionOptions execution;
  /// How many next-best grasps (rank 2, 3, …) to record, not execute.
  int max_alternatives = 2;
  /// Re-drops after a no-grasp pose (§6.4.6 tumbling); 0 = none (default).
  int max_tumbles = 0;
  /// Give the planner the support (SupportSurfaceOf(cell.table): the table plane and, on
  /// the playfield, the bumps) and cut the cloud
  /// planner_options.min_point_height_m above the local support (§6.4.5 measured from the playfield). Default true: the
  /// perfect model knows the playfield. false reproduces the thesis planner,
  /// which knows only the table plane z_w = 0 and keeps no clearance from it.
  bool planner_knows_support = true;
  /// Robot repeatability noise on the executed grasp. Default: the thesis's
  /// sizes (docs/sim.md); zero both deviations for a perfect robot.
  RepeatabilityOptions repeatability;
  /// Grasp evaluation (§7.2, §8.5.3 steps 8–9) after a held grasp of an object that carries ring targets (the
  /// block): the pose image, its targets, the pose (grasp/workcell/pose_evaluation.hpp). Default on.
  bool evaluate_pose = true;
  PoseEvaluationOptions pose_evaluation;
  /// The pose camera's calibration; null: CalibrateSimPoseCamera(scene, pose_evaluation) at every trial that needs
  /// it — give one made once to run many trials.
  std::shared_ptr<const PoseCameraCalibration> pose_camera;
};

enum class TrialStatus {
  kOk,       ///< "ok": a grasp was planned and executed (held or not)
  kNoGrasp,  ///< "no_grasp": the planner found none (after any tumbles)
};
const char* TrialStatusName(TrialStatus status);

/// Wall-clock time of each stage (not deterministic). [s]
struct TrialTiming {
  double drop_s = 0.0;     ///< all drops, including tumbles
  double cloud_s = 0.0;    ///< oracle cloud(s), or the vision model(s) from their captures
  double capture_s = 0.0;  ///< vision: the capture(s), rendering included
  double hull_s = 0.0;     ///< convex hull(s)
  double plan_s = 0.0;     ///< planner run(s)
  double execute_s = 0.0;  ///< grasp execution
  double evaluate_s = 0.0;  ///< grasp evaluation: the pose image, its targets and the pose
  double total_s = 0.0;
};

struct TrialRecord {
  std::uint64_t seed = 0;
  std::string object;
  TableSurface surface = TableSurface::kPlayfield;
  TrialPlanner planner = TrialPlanner::kThesis;
  TrialModel model = TrialModel::kOracle;
  /// Vision: how the last model was made (views used and skipped, laser frames) and, after the fact, how far
  /// it is from the true surface (never given to the planner).
  struct VisionSummary {
    std::vector<std::string> views_used;
    std::vector<std::string> views_skipped;  ///< "name: reason"
    std::size_t laser_frames = 0;
    std::size_t model_points = 0;
    /// The rig's per-move error the capture was made with (VisionOptions::rig.repeatability).
    RepeatabilityOptions rig_repeatability;
    /// How many times Table 5-1's distances the views were taken at (CaptureReport::view_scale). [ratio]
    double view_scale = 1.0;
    /// Empty when a model was made.
    std::string failure;
  };
  std::optional<VisionSummary> vision;
  std::optional<ModelAccuracy> model_accuracy;
  /// Vision: the same for the silhouette-only model of the same capture (VisionOptions::silhouette_model_too).
  std::optional<ModelAccuracy> silhouette_accuracy;
  /// Whether the planner was given the support (planner_knows_support).
  bool planner_support = false;
  /// The repeatability noise the execution used.
  RepeatabilityOptions repeatability;
  /// The last drop (the pose that was planned on).
  DropResult drop;
  /// Drops made: 1 + tumbles.
  int attempts = 1;
  /// Points of the observed cloud: cut above the support when the planner
  /// knows it (what it plans on), uncut otherwise (the thesis's scan; the
  /// planner then drops the points below min_point_height_m itself).
  std::size_t cloud_points = 0;
  std::size_t hull_facets = 0;
  TrialStatus status = TrialStatus::kNoGrasp;
  bool held = false;
  /// Empty when held; ExecutionOutcomeName of a failed execution; for
  /// no_grasp the ConstraintName that decided it (see the overview),
  /// "degenerate_model" when the cloud had no hull, or "no_model" when the
  /// vision model could not be made (vision->failure says why).
  std::string reason;
  /// PlanResult::Summary() of the last plan.
  std::string plan_summary;
  std::array<std::size_t, kConstraintCount> rejected{};
  std::size_t candidates = 0;
  std::size_t feasible = 0;
  /// The executed (best) grasp; empty for no_grasp.
  std::optional<PlannedGrasp> grasp;
  /// Ranks 2 … 1 + max_alternatives of the plan, not executed.
  std::vector<PlannedGrasp> alternatives;
  /// The tip frame actually commanded (the planned X_WG with the
  /// repeatability error); empty for no_grasp.
  std::optional<Eigen::Isometry3d> X_WG_executed;
  /// The execution's result; empty for no_grasp.
  std::optional<ExecutionResult> execution;
  /// Grasp evaluation of a held object with targets (TrialOptions::evaluate_pose): the pose from the pose image
  /// beside the simulator's truth (its image and mask dropped); empty when not held, off, or no targets.
  std::optional<HeldPoseEvaluation> pose_estimate;
  TrialTiming timing;
};

/// Drop (Rng(seed)) and oracle cloud (the same Rng, next) of one trial —
/// cut above the playfield's support when planner_knows_support — i.e. what
/// RunTrial plans on at its first attempt.
struct OracleObservation {
  DropResult drop;
  PointCloud cloud_W;
};
OracleObservation DropAndObserve(PhysicsWorld& world, const SimObject& object, std::uint64_t seed,
                                 const TrialOptions& options = {});

/// One trial (see the overview), planned on options.model's cloud (oracle or vision), in `world`, which must have been built from
/// `object` (reuse one world for many seeds: each Drop starts from a reset
/// state). record.surface is the world's. Throws InvalidArgumentError for
/// bad options (naming the field).
TrialRecord RunTrial(PhysicsWorld& world, const SimObject& object, std::uint64_t seed,
                           const TrialOptions& options = {});
/// The same, building the world from `scene` (and setting record.surface).
TrialRecord RunTrial(const SimObject& object, const SceneOptions& scene, std::uint64_t seed,
                           const TrialOptions& options = {});

/// Tally of a set of trials: "block playfield: 96/100 held, 2 no_grasp,
/// 2 failed (1 slipped, 1 jaw_hit_table)".
struct TrialSummary {
  int trials = 0;
  int held = 0;
  int no_grasp = 0;
  int failed = 0;
  /// Failed executions per reason, and no-grasp trials per reason, sorted by name.
  std::vector<std::pair<std::string, int>> failure_reasons;
  std::vector<std::pair<std::string, int>> no_grasp_reasons;

  void Add(const TrialRecord& record);
  [[nodiscard]] std::string Line(const std::string& label) const;
};

}  // namespace grasp

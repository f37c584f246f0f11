#pragma once
// Physics of the simulated workcell: the table and playfield (thesis §3.1,
// Figure 3-2), random placement of the object by (8-1 … 8-4) (§8.5), and the
// grasp execution protocol (§3.2 steps 7–8; docs/sim.md). MuJoCo 2.2.2 runs
// it; no MuJoCo type appears here (the world is a pimpl).
//
// World frame w: z up, the table top at z = 0. The thesis gives the drop
// region in the robot's base frame rb; eq. (4-1) relates the two (x and y
// opposed, same origin), so (8-1) 510 < x_rb < 580 mm and (8-2)
// −100 < y_rb < 100 mm become −0.580 < x_w < −0.510 m and −0.1 < y_w < 0.1 m;
// (8-3) 230 < z < 250 mm is the height of the object's centre of mass at
// release; (8-4) |θz| < 0.873 rad is a rotation about z_w (unchanged by the
// mapping). The playfield is centred under that region.
//
// Playfield (§3.1: "obstacles" that stop objects resting flat): a square grid
// (pitch 40 mm) of spherical bumps of radius 15 mm sunk into the table, each
// protruding a different height (6 … 16 mm, drawn once from a fixed layout
// seed) with ±5 mm jitter of position. The gaps (≈14 mm) are narrower than any
// thesis object, so an object rests on three or more bumps of unequal height:
// tilted. The flat-table variant has no bumps.
//
// Tilt of a resting object: the smallest angle between an outward support
// normal (sim_object.hpp) and −z_w, i.e. how far the object is from lying flat
// on any face; 0 on a flat table whichever face it lies on. Also reported: the
// angle between z_o and z_w.
//
// Gripper (§3.1: RPL-4, two 102 × 60 mm jaws, ~26 N): a hand body with
// free joint, welded by an equality constraint to a mocap target that is the
// "arm" (moved kinematically with bounded speed; a moved mocap body itself
// would not drag a held object, DEPENDENCIES.md). Two jaw plates slide along
// x_G, coupled by a joint equality (a synchronised parallel gripper), each
// pushed by a position actuator whose target lies past full closure and whose
// force range ±grip_force_n sets the squeeze. The hand frame is the gripper
// frame G of grasp/planner/grasp_planner.hpp: origin at the jaw tip centre
// tc, x_G the closing axis, z_G the approach (into the object); the jaws
// extend from z_G = −jaw_depth to 0.
//
//   grasp::PhysicsWorld world(grasp::MakeSimThesisObject(grasp::ThesisObject::kRectangularBlock), {});
//   grasp::Rng rng(7);
//   const grasp::DropResult drop = world.Drop(rng);
//   const grasp::ExecutionResult run = world.ExecuteGrasp(drop.X_WO, grasp_command);
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "grasp/core/workcell_model.hpp"
#include "grasp/sim/sim_object.hpp"

namespace grasp {

/// The simulation cannot go on: MuJoCo's state became unstable (a NaN, Inf or
/// huge value in qpos, qvel, qacc or ctrl — MuJoCo then resets its state and
/// clock —) or MuJoCo reported an error. The message is one line naming the
/// object, the phase, the simulated time and MuJoCo's warning. It derives from
/// InvalidArgumentError: with the options in their stated ranges it means the
/// input (object, pose, grasp) is beyond what the simulator handles.
///
/// MuJoCo's own warning and error handlers are replaced (once per process,
/// when the first PhysicsWorld is built) so that MuJoCo never writes
/// MUJOCO_LOG.TXT, never prints and never calls exit(): warnings are
/// collected and checked after every step, errors are thrown as this class.
class SimulationError : public InvalidArgumentError {
 public:
  using InvalidArgumentError::InvalidArgumentError;
};

// Valid ranges of the options (checked when a world is built or a call
// starts, before any MuJoCo model exists; InvalidArgumentError naming the
// field, the value and the range; NaN and ±Inf are outside every range).
// docs/sim.md, "Valid ranges", gives the reasons.

/// Contact and solver settings (DEPENDENCIES.md, "MuJoCo traps for grasping").
struct ContactOptions {
  /// Integration step. [s]
  double timestep_s = 0.001;
  /// solref time constant of every contact (stiff: 4 steps). [s]
  double solref_timeconst_s = 0.004;
  /// solref damping ratio (1: critically damped, no bounce). [-]
  double solref_dampratio = 1.0;
  /// Ratio of frictional to normal impedance (elliptic cones). [-]
  double impratio = 10.0;
  /// Noslip solver iterations (removes creep of held objects). [-]
  int noslip_iterations = 3;
  /// Sliding friction of the table/playfield (black cloth) and of the object;
  /// MuJoCo takes the larger of the two geoms'. [-]
  double table_friction = 0.6;
  double object_friction = 0.5;
  /// Sliding friction of the rubber-faced jaw plates. [-]
  double jaw_friction = 1.0;
  /// Torsional friction of the jaw plates (torque ≤ this × normal force). [m]
  double jaw_torsional_friction_m = 0.005;
};

/// How the simulated jaws move; their geometry and force are the cell's
/// (SceneOptions::cell.gripper, grasp/core/workcell_model.hpp).
struct JawDynamicsOptions {
  /// Position-actuator gain (saturates at the grip force well before contact). [N/m]
  double jaw_gain_n_per_m = 2000.0;
  /// Jaw slide damping; closing speed ≈ grip force / this. [N·s/m]
  double jaw_damping_n_s_per_m = 150.0;
  /// Mass of each jaw plate. [kg]
  double jaw_mass_kg = 0.1;
  /// Mass of the hand housing above the jaws. [kg]
  double hand_mass_kg = 1.0;
  /// Time constant of the jaws' travel limit (open at max_opening_m, closed
  /// at 0): 0 = two time steps, the stiffest MuJoCo takes, so that an object
  /// wider than the jaws cannot push them open. Larger values make the limit
  /// soft (a test of the held verdict uses one). [s]
  double jaw_limit_timeconst_s = 0.0;
};

/// The simulated workcell: the cell's one description plus what only a
/// simulator needs. The simulator builds its jaws (plates, housing, opening,
/// force) and its table and playfield from `cell`; a planner in the same
/// trial plans for the same jaws (PlannerOptionsFor). Valid ranges of the
/// jaws in the simulator (MuJoCo's contacts stay stable): max_opening_m in
/// [0.005, 0.3] m, jaw_depth_m and jaw_width_m in [0.005, 0.3] m,
/// jaw_thickness_m in [0.001, 0.05] m, grip_force_n in (0, 500] N,
/// housing_height_m in [0.005, 0.3] m.
struct SceneOptions {
  WorkcellModel cell;
  ContactOptions contact;
  JawDynamicsOptions jaws;
};

/// When an object counts as at rest.
struct SettleOptions {
  /// Speed of the centre of mass below which the object may be at rest. [m/s]
  double linear_speed_tol_mps = 0.005;
  /// Angular speed below which the object may be at rest. [rad/s]
  double angular_speed_tol_radps = 0.05;
  /// How long both must hold without a break. [s]
  double quiet_time_s = 0.2;
  /// Give up (settled = false) after this much simulated time. [s]
  double max_time_s = 5.0;
};

/// Random placement (8-1 … 8-4), in w (see the overview for the mapping).
struct DropOptions {
  /// (8-1) via (4-1): x of the centre of mass at release. [m]
  double x_min_m = -0.580, x_max_m = -0.510;
  /// (8-2) via (4-1). [m]
  double y_min_m = -0.100, y_max_m = 0.100;
  /// (8-3): height of the centre of mass at release. [m]
  double z_min_m = 0.230, z_max_m = 0.250;
  /// (8-4): rotation about z_w. [rad]
  double theta_z_min_rad = -0.873, theta_z_max_rad = 0.873;
  /// Before the θz rotation the object is tipped about a horizontal axis of
  /// uniform direction by an angle uniform in [0, this]: the thesis robot
  /// released the object from its grasp, so not exactly upright. [rad]
  double initial_tilt_max_rad = 0.785;
  SettleOptions settle;
};

/// How a drop ended.
enum class DropStatus {
  kSettled,       ///< "settled": at rest (on the playfield when there is one)
  kNotSettled,    ///< "not_settled": still moving after SettleOptions::max_time_s
  kOffPlayfield,  ///< "off_playfield": at rest, but beside the playfield's bumps on the bare table
  kOffTable,      ///< "off_table": left the 4 × 4 m table (or went through it); the drop stopped there
};
const char* DropStatusName(DropStatus status);

struct DropResult {
  Eigen::Isometry3d X_WO_initial = Eigen::Isometry3d::Identity();  ///< pose at release
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();          ///< resting pose
  double tilt_rad = 0.0;         ///< smallest support-normal angle to −z_w [rad]
  double z_axis_tilt_rad = 0.0;  ///< angle between z_o and z_w [rad]
  bool settled = false;          ///< at rest before SettleOptions::max_time_s
  DropStatus status = DropStatus::kNotSettled;
  double sim_time_s = 0.0;       ///< simulated time to rest (or the cap) [s]
};

/// A grasp to execute: the planner's GraspPose (grasp_planner.hpp) gives
/// X_WG (tip centre tc and orientation) and approach_point; the approach is z_G.
struct GraspCommand {
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  Eigen::Vector3d approach_point_W = Eigen::Vector3d::Zero();  ///< [m]
};

/// Robot repeatability (thesis §9.2): a seeded random rigid error of the
/// executed tip frame. The defaults are the thesis's measured sizes, the
/// standard deviations of the robot repeatability test (Table 9-3) less those
/// of the stationary test (Table 9-2, the pose camera's own noise) in
/// quadrature, the largest axis of each applied to every axis (docs/sim.md:
/// Z translation sqrt(0.318² − 0.167²) = 0.27 mm, θx sqrt(0.008² − 0.004²) =
/// 0.0069 rad). Zero both to switch the noise off.
struct RepeatabilityOptions {
  /// Standard deviation of the tip position error along each axis of G. [m]
  double position_stddev_m = 0.27e-3;
  /// Standard deviation of the rotation error about each axis of G. [rad]
  double rotation_stddev_rad = 0.0069;
};

/// The arm's own per-move error, for what is bolted to the flange (the
/// eye-in-hand camera and laser of SimRig): 0.27 mm per axis as above, and
/// the rotation of Table 9-3's θy row, sqrt(0.001² − 0.0005²) = 0.00087 rad.
/// Table 9-3's larger θx, θz rows are the *block's* rotation in the pneumatic
/// jaws after the arm's moves, seen by POSIT at its weakest: a flange rotation
/// of 0.0069 rad would move the block's targets ≈ 0.1 m from the flange by
/// ≈ 0.7 mm, yet the same test's X/Y translations vary by 0.004 mm
/// (docs/sim.md, "The camera on the arm").
inline constexpr RepeatabilityOptions kArmRepeatability{0.27e-3, 0.00087};

/// Throws InvalidArgumentError naming the field unless both are finite and >= 0.
void ValidateRepeatabilityOptions(const RepeatabilityOptions& options);

/// The command the robot actually executes: X_WG' = X_WG · δ with δ a
/// translation of N(0, position_stddev_m) per axis and a rotation vector of
/// N(0, rotation_stddev_rad) per axis, both in G, drawn from `rng` in the
/// order δp_x, δp_y, δp_z, δθ_x, δθ_y, δθ_z; the approach point moves rigidly
/// with the tip frame (the arm's error at the grasp, not along the path).
/// With both deviations 0 nothing is drawn and the command is returned as is.
GraspCommand PerturbGraspCommand(const GraspCommand& command, const RepeatabilityOptions& options, Rng& rng);

/// The execution protocol (docs/sim.md).
struct ExecutionOptions {
  /// Object at rest before the approach starts (gripper at the approach point). [s]
  double pre_settle_s = 0.1;
  /// Peak speed of the mocap target along the approach. [m/s]
  double approach_speed_mps = 0.1;
  /// Time given to the jaws to close. [s]
  double close_time_s = 0.5;
  /// Lift straight up along z_w after closing. [m]
  double lift_m = 0.10;
  /// Peak speed of the lift. [m/s]
  double lift_speed_mps = 0.1;
  /// Peak speed of the move to the pose position. [m/s]
  double transit_speed_mps = 0.2;
  /// Peak angular speed of any move. [rad/s]
  double angular_speed_radps = 1.0;
  /// Hold at the pose position before judging. [s]
  double hold_time_s = 2.0;
  /// A jaw/hand contact with the table or playfield pushing harder than this
  /// during approach or closing is a collision: the attempt stops. [N]
  double table_hit_force_n = 2.0;
  /// The housing (the gripper body above the plates) pressing on the object
  /// harder than this during approach or closing is a collision too: the arm
  /// stops, as a real arm's protective stop would, instead of driving on into
  /// the object and pressing it into the table (housing_force_n). [N]
  double housing_hit_force_n = 10.0;
};

enum class ExecutionOutcome {
  kHeld,               ///< "held"
  kNothingBetweenJaws, ///< "nothing_between_jaws": jaws closed without touching the object with both plates
  kJawHitTable,        ///< "jaw_hit_table": jaw or hand pressed into table/playfield during approach or close
  kSlipped,            ///< "slipped": lost during the lift or the hold
  kDroppedInTransit,   ///< "dropped_in_transit": lost on the way to the pose position
  kJawsForcedOpen,     ///< "jaws_forced_open": the jaws ended a phase more than 0.5 mm past their opening
                       ///< range (max_opening_m): the object pushed them apart, so it is not held
  kHousingHitObject,   ///< "housing_hit_object": the housing pressed on the object during approach or close
};
// Instability during an execution is not an outcome: it throws SimulationError.
const char* ExecutionOutcomeName(ExecutionOutcome outcome);

/// A gripper geom touching the table or playfield, aggregated per phase.
struct GripperSurfaceContact {
  std::string phase;          ///< "approach", "close", "lift", "transit", "hold"
  std::string gripper_geom;   ///< "jaw_left", "jaw_right" or "hand"
  std::string surface_geom;   ///< "table" or "bump_<i>"
  double first_time_s = 0.0;  ///< [s]
  double max_normal_force_n = 0.0;  ///< [N]
};

struct ExecutionResult {
  bool held = false;
  ExecutionOutcome reason = ExecutionOutcome::kNothingBetweenJaws;
  /// Rise of the object's centre of mass from its start. [m]
  double lift_m = 0.0;
  /// Object in the (actual) gripper frame at the end. [m]
  Eigen::Isometry3d X_GO = Eigen::Isometry3d::Identity();
  /// Displacement of the object in G from the end of closing to the end. [m]
  double slip_m = 0.0;
  /// Rotation of the object in G over the same span. [rad]
  double slip_angle_rad = 0.0;
  /// Opening between the jaw plates at the end. [m]
  double jaw_opening_m = 0.0;
  /// The largest normal force of the housing (the gripper body above the
  /// plates) on the object over the whole execution; 0: they never touched. A
  /// grasp planned with the plates' tips so low that the housing comes down on
  /// the object's top presses the object into the table, then out of the jaws
  /// on the lift (docs/sim.md, "The housing on the object"). [N]
  double housing_force_n = 0.0;
  std::vector<GripperSurfaceContact> contacts;
  double sim_time_s = 0.0;  ///< [s]
};

/// One object in the workcell. Not copyable (a moved-from world is unusable);
/// each Drop/DropFrom/ExecuteGrasp starts from a reset MuJoCo state.
class PhysicsWorld {
 public:
  /// Builds the MuJoCo model. Throws InvalidArgumentError for bad options
  /// (naming the field and its range) or if MuJoCo rejects the model (one line).
  PhysicsWorld(const SimObject& object, const SceneOptions& options);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;
  PhysicsWorld(PhysicsWorld&&) noexcept;
  PhysicsWorld& operator=(PhysicsWorld&&) noexcept;

  /// Random placement (8-1 … 8-4) drawn from `rng` (x, y, z, θz, tip axis
  /// direction, tip angle, in that order), then DropFrom.
  DropResult Drop(Rng& rng, const DropOptions& options = {});
  /// Releases the object at rest from X_WO_initial and lets it settle: at most
  /// ceil(max_time_s / timestep) + 2 steps. Throws InvalidArgumentError for a
  /// pose or options out of range, SimulationError if the simulation goes unstable.
  DropResult DropFrom(const Eigen::Isometry3d& X_WO_initial, const SettleOptions& options = {});
  /// Places the object at X_WO (at rest) and runs the execution protocol. Every
  /// phase's length is known before the first step; a phase of more than
  /// 600 s of simulated time (or poses farther than 5 m from the origin) is
  /// refused with InvalidArgumentError naming it. Throws SimulationError if
  /// the simulation goes unstable.
  ExecutionResult ExecuteGrasp(const Eigen::Isometry3d& X_WO, const GraspCommand& grasp,
                               const ExecutionOptions& options = {});

  /// DropResult::tilt_rad of this world's object at X_WO. [rad]
  double Tilt(const Eigen::Isometry3d& X_WO) const;
  /// The generated MJCF (for inspection and the renderer).
  const std::string& Mjcf() const;
  /// The scene it was built with (surface, playfield, contact, gripper).
  const SceneOptions& Scene() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// `count` drops of `object` with one Rng(seed) in sequence.
std::vector<DropResult> RunDrops(const SimObject& object, const SceneOptions& scene, std::uint64_t seed, int count,
                                 const DropOptions& options = {});
/// The tilt_rad of RunDrops. [rad]
std::vector<double> RestingTilts(const SimObject& object, const SceneOptions& scene, std::uint64_t seed, int count,
                                 const DropOptions& options = {});

/// Distribution of resting tilts (DropResult::tilt_rad) over a set of drops:
/// the "a dropped block comes to rest tilted most of the time".
struct TiltDistribution {
  int drops = 0;
  int settled = 0;
  /// Drops with tilt_rad > tilted_threshold_rad: resting more than that from every face.
  int tilted = 0;
  double tilted_threshold_rad = 0.0;  ///< [rad]
  /// Minimum, 10th, 25th, 50th, 75th, 90th percentile and maximum (linear
  /// interpolation between order statistics); all 0 for no drops. [rad]
  double min_rad = 0.0, p10_rad = 0.0, p25_rad = 0.0, median_rad = 0.0, p75_rad = 0.0, p90_rad = 0.0, max_rad = 0.0;
  double mean_rad = 0.0;  ///< [rad]
  /// Histogram: counts[i] drops with tilt in [i, i + 1) × bin_width_rad (the
  /// last bin also takes everything above).
  double bin_width_rad = 0.0;  ///< [rad]
  std::vector<int> counts;
};

/// Summarises `drops`. Throws InvalidArgumentError unless tilted_threshold_rad
/// >= 0, bin_width_rad > 0 and bins >= 1.
/// Defaults: 5° threshold, 5° bins, 10 bins (0 … 45° and above).
TiltDistribution SummarizeTilts(const std::vector<DropResult>& drops,
                                double tilted_threshold_rad = std::numbers::pi / 36.0,
                                double bin_width_rad = std::numbers::pi / 36.0, int bins = 10);

namespace internal {
/// Vertices of one collision piece as MuJoCo gets them. MuJoCo collides a
/// mesh through its convex hull, and MuJoCo 2.2.2's mesh compiler is
/// quadratic in the vertex count (20k vertices 0.7 s, 80k 7.8 s, 10^6 hours).
/// Pieces of at most `max_vertices` are passed unchanged (every thesis and
/// YCB object); a larger one is reduced by vertex clustering to at most
/// `max_vertices` of its own vertices, the one farthest from the centre per
/// cell, so its hull shrinks by less than a cell's diagonal (under 0.2 mm for
/// a 60 mm sphere of 10^6 triangles).
Eigen::Matrix3Xd MujocoCollisionVertices(const Eigen::Matrix3Xd& vertices, Eigen::Index max_vertices = 20000);
}  // namespace internal

}  // namespace grasp

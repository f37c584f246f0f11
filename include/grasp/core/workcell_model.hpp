#pragma once
// The physical workcell, described once (thesis §3.1, §4.2, Table 5-1).
//
// One owner per fact (docs/architecture.md): the gripper's jaws, the mounts of
// the gripper, camera and laser on the robot flange (4-2 … 4-4), the table
// and its playfield, and the pose station (Table 5-1's pose position and the
// fixed pose camera) live here, below every module that uses them. The
// planner's gripper constraints (grasp/planner/planner_options.hpp,
// PlannerOptionsFor), the simulator's jaws and scene (grasp/sim/physics.hpp)
// and the hardware backends (grasp/hardware/registry.hpp, BackendContext::model)
// are all made from a WorkcellModel; nothing copies one of its numbers.
//
// YAML: the groups "gripper", "mounts", "table", "playfield" and
// "pose_station" (DescribeWorkcellModel), under the key `cell:` of a workcell
// file (grasp/hardware/workcell.hpp; docs/hardware.md). The group "gripper"
// is the same in a planning options file (`grasp plan --config`).
//
//   cell:
//     gripper: {max_opening_m: 0.100}
//     table:   {surface: flat}
//
// A default-constructed WorkcellModel is the thesis's cell.
//
//   grasp::WorkcellModel cell;
//   cell.gripper.max_opening_m = 0.100;        // planner, simulator and kinematic backend all follow
//   const Eigen::Isometry3d X_RL = grasp::LaserInFlange(cell.mounts);   // (4-4)
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "grasp/core/options.hpp"

namespace grasp {

/// The parallel-jaw gripper (§3.1: a Robohand RPL-4 with two 102 × 60 mm
/// jaws). The jaws close along x_G, approach along z_G; the plates span
/// z_G ∈ [−jaw_depth_m, 0] and the housing sits above them.
struct GripperModel {
  /// Narrowest opening the jaws still squeeze firmly, "min gripper separation"
  /// (§6.4.4.1a; the thesis gives no value). 5 mm: thinner features are within
  /// the 2 mm modelling allowance of vanishing. The jaws themselves close to 0. [m]
  double min_opening_m = 0.005;
  /// Widest opening between the jaw plates, "max gripper separation"
  /// (§6.4.4.1b; §10.2: about 70 mm). [m]
  double max_opening_m = 0.070;
  /// Thickness of one jaw plate along the closing axis x_G, "gripper finger
  /// width" of (6-50) (not given in the thesis; 10 mm, an aluminium plate). [m]
  double jaw_thickness_m = 0.010;
  /// Jaw extent along the approach z_G (§3.1: 60 mm). [m]
  double jaw_depth_m = 0.060;
  /// Jaw extent across, along y_G (§3.1: 102 mm). [m]
  double jaw_width_m = 0.102;
  /// Height of the gripper body above the jaws, along −z_G, as wide as the
  /// open jaws (not in the thesis; 50 mm, the simulated hand). [m]
  double housing_height_m = 0.050;
  /// Closing force of each jaw (§3.1: 40 psi, ~26 N). [N]
  double grip_force_n = 26.0;
};

/// The group "gripper": ranges of a parallel-jaw gripper for table-top
/// objects (opening up to 0.3 m, plates up to 1 m, force up to 10 kN).
OptionGroup DescribeGripperModel(GripperModel& gripper);
/// Throws InvalidArgumentError naming the first bad field, or
/// "gripper.min_opening_m = … must be below gripper.max_opening_m = …".
void ValidateGripperModel(const GripperModel& gripper);

/// Where the gripper, the eye-in-hand camera and the laser sit on the robot
/// flange r (§4.2, equations 4-2 … 4-4).
struct MountModel {
  /// t_zg: Z_r distance from the flange to the gripper tip centre (4-2), 26.1 mm. [m]
  double gripper_tip_offset_z_m = 0.0261;
  /// L_g: distance from the flange axis to the gripper tip centre in the Z_r plane (4-2), 144.59 mm. [m]
  double gripper_length_m = 0.14459;
  /// cameraToToolCenter_x: offset of the optical axis from the gripper centre (4-3);
  /// the thesis measured it per setup and prints no value. [m]
  double camera_to_tool_centre_x_m = 0.0;
  /// cameraToToolCenter_y (4-3); no value printed in the thesis. [m]
  double camera_to_tool_centre_y_m = 0.0;
  /// L_l: flange-to-laser distance (4-4), 155 mm. [m]
  double laser_length_m = 0.155;
};

/// The group "mounts".
OptionGroup DescribeMountModel(MountModel& mounts);

/// (4-1): X_W_Rb, the robot base in the world: diag(−1, −1, 1) (base and world
/// axes parallel, x and y opposed; its own inverse).
Eigen::Isometry3d RobotBaseInWorldPose();
/// (4-2): X_RG, the gripper tip centre in the flange: Rz(π/4), translation
/// (L_g/√2, L_g/√2, t_zg).
Eigen::Isometry3d GripperInFlange(const MountModel& mounts);
/// (4-3): X_RC, the eye-in-hand camera in the flange: axes [(0,0,1), (c45, s45, 0),
/// (−s45, c45, 0)], translation (ctc_y/√2, ctc_y/√2, t_zg + ctc_x).
Eigen::Isometry3d CameraInFlange(const MountModel& mounts);
/// (4-4): X_RL, the laser in the flange: axes [(−s30, c30, 0), (0, 0, 1),
/// (c30, s30, 0)], translation (−L_l/√2, −L_l/√2, 0). The light plane is the
/// laser frame's x–y plane (grasp/hardware/laser.hpp).
Eigen::Isometry3d LaserInFlange(const MountModel& mounts);

/// What the object is dropped on.
enum class TableSurface {
  kPlayfield,  ///< "playfield": the bumps of §3.1 (Figure 3-2) on the table
  kFlatTable,  ///< "flat": the bare table top
};
/// "playfield" or "flat".
const char* TableSurfaceName(TableSurface surface);
/// Throws InvalidArgumentError "surface 'NAME' is unknown; expected playfield or flat".
TableSurface TableSurfaceFromName(const std::string& name);

/// The playfield (§3.1, Figure 3-2): a square grid of spherical bumps sunk into
/// the table, each protruding a different height drawn once from a fixed
/// layout seed, with jitter of position (docs/sim.md).
struct PlayfieldOptions {
  /// Centre of the bump grid on the table: under the (8-1, 8-2) drop region. [m]
  Eigen::Vector2d centre_W{-0.545, 0.0};
  /// Extent of the grid along x_w, y_w (covers the drop region + bounce). [m]
  Eigen::Vector2d size_m{0.32, 0.44};
  /// Grid pitch. [m]
  double bump_pitch_m = 0.040;
  /// Radius of the spherical bumps. [m]
  double bump_radius_m = 0.015;
  /// Protrusion above the table, uniform in [min, max] per bump. 6–16 mm:
  /// most blocks rest tilted (> 5°), and the 25 mm thin L- and T-blocks still
  /// stand far enough above the bumps for the jaw plates (docs/sim.md). [m]
  double bump_height_min_m = 0.006;
  double bump_height_max_m = 0.016;
  /// Uniform jitter of each bump's x and y, ±. [m]
  double bump_jitter_m = 0.005;
  /// Seed of the fixed bump layout (heights, jitter).
  std::uint64_t layout_seed = 31;
};

/// One spherical bump of the playfield, in w. Its top is at centre_W.z() + radius_m.
struct PlayfieldBump {
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();  ///< [m]
  double radius_m = 0.0;                               ///< [m]
};

/// Valid playfields (ValidatePlayfieldOptions; docs/sim.md, "Valid ranges"):
/// centre within ±kMaxPlayfieldCentreM, size in (0, kMaxPlayfieldSizeM] per
/// axis (the table is 4 × 4 m), at most kMaxPlayfieldBumps bumps (the pitch
/// bounds the count), 0 < radius <= pitch / 2 (neighbours on the grid do not
/// overlap), 0 < height_min <= height_max <= 2 × radius (a bump is at most a
/// whole sphere on the table), 0 <= jitter <= pitch / 2.
inline constexpr double kMaxPlayfieldCentreM = 2.0;
inline constexpr double kMaxPlayfieldSizeM = 4.0;
inline constexpr int kMaxPlayfieldBumps = 10000;

/// Throws InvalidArgumentError naming the field (playfield.…), its value and
/// its range for bad options; NaN and ±Inf are refused.
void ValidatePlayfieldOptions(const PlayfieldOptions& options);

/// The bumps of a playfield: deterministic for PlayfieldOptions::layout_seed.
/// Validates the options first.
std::vector<PlayfieldBump> MakePlayfieldBumps(const PlayfieldOptions& options);

/// The table top at z_w = 0 and what lies on it.
struct TableModel {
  TableSurface surface = TableSurface::kPlayfield;
  PlayfieldOptions playfield;  ///< used when surface is kPlayfield
};

/// Where the held object is shown to the fixed pose camera (§7.3, Table 5-1).
struct PoseStationModel {
  /// The pose position: Table 5-1's tip centre (666, 20, 410) mm in rb, i.e.
  /// (−0.666, −0.020, 0.410) m in w through (4-1). [m]
  Eigen::Vector3d pose_position_W{-0.666, -0.020, 0.410};
  /// Distance of the pose camera from the pose position, looking along +y_w
  /// (ours: at 0.60 m a 12 mm ring target is ≈ 68 px across). [m]
  double pose_camera_distance_m = 0.60;
  /// How far the pose camera's line of sight rises above the horizontal: the camera sits below the pose position
  /// and looks up at it, so that it sees the face of a held block towards it and the block's underside, two faces
  /// of targets, as POSIT needs points in more than one plane (§7.5). Ours: 35° (Table 9-2's pose, θx = 0.595 rad,
  /// suggests the thesis's camera saw its block at about 34°). [rad]
  double pose_camera_elevation_rad = 0.5235987755982988;
  /// The point the pose camera looks at: this far above the pose position (the tip centre), the middle of the
  /// jaws, where a held object is (ours: half the 60 mm jaw depth). [m]
  double pose_camera_aim_height_m = 0.010;
};

/// The whole cell. A default-constructed one is the thesis's.
struct WorkcellModel {
  GripperModel gripper;
  MountModel mounts;
  TableModel table;
  PoseStationModel pose_station;
};

/// The groups "gripper", "mounts", "table" (surface), "playfield" (centre_x_m,
/// centre_y_m, size_x_m, size_y_m, bump_*; the layout seed is not a YAML
/// field) and "pose_station"; the fields point into `model`.
std::vector<OptionGroup> DescribeWorkcellModel(WorkcellModel& model);
/// Field ranges (ValidateOptions), the gripper's opening order and the
/// playfield's consistency (ValidatePlayfieldOptions); InvalidArgumentError
/// naming the field.
void ValidateWorkcellModel(const WorkcellModel& model);
/// The model of YAML text holding (some of) the groups, the rest default;
/// `source` names the text in messages. Throws as LoadOptionsYamlString.
WorkcellModel WorkcellModelFromYaml(const std::string& text, const std::string& source);

}  // namespace grasp

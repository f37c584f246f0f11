#include "grasp/core/workcell_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"

namespace grasp {
namespace {

Eigen::Isometry3d FromRotationAndTranslation(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = t;
  return X;
}

void RequirePositive(double value, const char* field) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw InvalidArgumentError(fmt::format("{} = {}; must be positive and finite", field, value));
  }
}

}  // namespace

// ---------------------------------------------------------------- gripper

OptionGroup DescribeGripperModel(GripperModel& g) {
  return OptionGroup{
      "gripper",
      {NumberField("max_opening_m", g.max_opening_m, 1e-3, 1.0, "m", "widest jaw opening, §6.4.4.1b (thesis 70 mm)"),
       NumberField("min_opening_m", g.min_opening_m, 0.0, 1.0, "m", "narrowest firm grip, §6.4.4.1a (ours: 5 mm)"),
       NumberField("jaw_thickness_m", g.jaw_thickness_m, 0.0, 0.2, "m",
                   "jaw plate thickness along the closing axis, (6-50) (ours: 10 mm)"),
       NumberField("jaw_depth_m", g.jaw_depth_m, 1e-3, 1.0, "m", "jaw extent along the approach, §3.1 (60 mm)"),
       NumberField("jaw_width_m", g.jaw_width_m, 1e-3, 1.0, "m", "jaw extent across, §3.1 (102 mm)"),
       NumberField("grip_force_n", g.grip_force_n, 0.0, 1e4, "N", "closing force of each jaw, §3.1 (~26 N)"),
       NumberField("housing_height_m", g.housing_height_m, 0.0, 1.0, "m",
                   "gripper body above the jaws (ours: 50 mm)"),
       // The planner's former names of the same facts (one vocabulary since issue 9).
       MovedField("max_separation_m", "gripper.max_opening_m"),
       MovedField("min_separation_m", "gripper.min_opening_m"),
       MovedField("finger_width_m", "gripper.jaw_thickness_m")}};
}

void ValidateGripperModel(const GripperModel& gripper) {
  GripperModel copy = gripper;
  const OptionGroup group = DescribeGripperModel(copy);
  ValidateOptions(std::span<const OptionGroup>(&group, 1));
  if (gripper.min_opening_m >= gripper.max_opening_m) {
    throw InvalidArgumentError(fmt::format("gripper.min_opening_m = {} m must be below gripper.max_opening_m = {} m",
                                           gripper.min_opening_m, gripper.max_opening_m));
  }
}

// ---------------------------------------------------------------- mounts (4-1 … 4-4)

OptionGroup DescribeMountModel(MountModel& o) {
  return OptionGroup{
      "mounts",
      {NumberField("gripper_tip_offset_z_m", o.gripper_tip_offset_z_m, -1.0, 1.0, "m",
                   "t_zg: flange to gripper tip centre along Z_r (4-2), 26.1 mm"),
       NumberField("gripper_length_m", o.gripper_length_m, 0.0, 2.0, "m",
                   "L_g: flange axis to gripper tip centre in the Z_r plane (4-2), 144.59 mm"),
       NumberField("camera_to_tool_centre_x_m", o.camera_to_tool_centre_x_m, -1.0, 1.0, "m",
                   "cameraToToolCenter_x (4-3), measured per setup"),
       NumberField("camera_to_tool_centre_y_m", o.camera_to_tool_centre_y_m, -1.0, 1.0, "m",
                   "cameraToToolCenter_y (4-3), measured per setup"),
       NumberField("laser_length_m", o.laser_length_m, 0.0, 2.0, "m", "L_l: flange to laser (4-4), 155 mm")}};
}

Eigen::Isometry3d RobotBaseInWorldPose() {
  // (4-1): axes parallel, x and y opposed; the origins coincide.
  const Eigen::Matrix3d R = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
  return FromRotationAndTranslation(R, Eigen::Vector3d::Zero());
}

Eigen::Isometry3d GripperInFlange(const MountModel& o) {
  const double c = std::cos(std::numbers::pi / 4.0), s = std::sin(std::numbers::pi / 4.0);
  Eigen::Matrix3d R;
  R << c, -s, 0.0,    //
      s, c, 0.0,      //
      0.0, 0.0, 1.0;  // (4-2)
  const double lg = o.gripper_length_m / std::sqrt(2.0);
  return FromRotationAndTranslation(R, Eigen::Vector3d(lg, lg, o.gripper_tip_offset_z_m));
}

Eigen::Isometry3d CameraInFlange(const MountModel& o) {
  const double c = std::cos(std::numbers::pi / 4.0), s = std::sin(std::numbers::pi / 4.0);
  Eigen::Matrix3d R;
  R << 0.0, c, -s,    //
      0.0, s, c,      //
      1.0, 0.0, 0.0;  // (4-3)
  const double ty = o.camera_to_tool_centre_y_m / std::sqrt(2.0);
  return FromRotationAndTranslation(R, Eigen::Vector3d(ty, ty, o.gripper_tip_offset_z_m + o.camera_to_tool_centre_x_m));
}

Eigen::Isometry3d LaserInFlange(const MountModel& o) {
  const double c = std::cos(std::numbers::pi / 6.0), s = std::sin(std::numbers::pi / 6.0);
  Eigen::Matrix3d R;
  R << -s, 0.0, c,    //
      c, 0.0, s,      //
      0.0, 1.0, 0.0;  // (4-4): columns are the laser axes in r
  const double ll = o.laser_length_m / std::sqrt(2.0);
  return FromRotationAndTranslation(R, Eigen::Vector3d(-ll, -ll, 0.0));
}

// ---------------------------------------------------------------- table and playfield

const char* TableSurfaceName(TableSurface surface) {
  return surface == TableSurface::kPlayfield ? "playfield" : "flat";
}

TableSurface TableSurfaceFromName(const std::string& name) {
  if (name == "playfield") return TableSurface::kPlayfield;
  if (name == "flat") return TableSurface::kFlatTable;
  throw InvalidArgumentError(fmt::format("surface '{}' is unknown; expected playfield or flat", name));
}

void ValidatePlayfieldOptions(const PlayfieldOptions& p) {
  if (!(p.centre_W.allFinite() && p.centre_W.cwiseAbs().maxCoeff() <= kMaxPlayfieldCentreM)) {
    throw InvalidArgumentError(fmt::format("playfield.centre_W = ({}, {}); each coordinate must be in [-{}, {}] m",
                                           p.centre_W.x(), p.centre_W.y(), kMaxPlayfieldCentreM, kMaxPlayfieldCentreM));
  }
  for (const auto& [value, field] : {std::pair{p.size_m.x(), "playfield.size_m.x"}, std::pair{p.size_m.y(), "playfield.size_m.y"}}) {
    if (!(std::isfinite(value) && value > 0.0 && value <= kMaxPlayfieldSizeM)) {
      throw InvalidArgumentError(fmt::format("{} = {}; must be in (0, {}] m (the table is {} m wide)", field, value,
                                             kMaxPlayfieldSizeM, kMaxPlayfieldSizeM));
    }
  }
  RequirePositive(p.bump_pitch_m, "playfield.bump_pitch_m");
  // The grid's size, counted in doubles (a tiny pitch must not overflow an int).
  const double nx = std::floor(p.size_m.x() / p.bump_pitch_m) + 1.0;
  const double ny = std::floor(p.size_m.y() / p.bump_pitch_m) + 1.0;
  if (!(nx * ny <= static_cast<double>(kMaxPlayfieldBumps))) {
    throw InvalidArgumentError(fmt::format(
        "playfield.bump_pitch_m = {}; gives {:.3g} x {:.3g} bumps over {} x {} m, at most {} allowed", p.bump_pitch_m,
        nx, ny, p.size_m.x(), p.size_m.y(), kMaxPlayfieldBumps));
  }
  if (!(std::isfinite(p.bump_radius_m) && p.bump_radius_m > 0.0 && p.bump_radius_m <= 0.5 * p.bump_pitch_m)) {
    throw InvalidArgumentError(fmt::format(
        "playfield.bump_radius_m = {}; must be in (0, bump_pitch_m / 2 = {}] m so that neighbouring bumps do not "
        "overlap",
        p.bump_radius_m, 0.5 * p.bump_pitch_m));
  }
  if (!(std::isfinite(p.bump_height_min_m) && std::isfinite(p.bump_height_max_m) && p.bump_height_min_m > 0.0 &&
        p.bump_height_min_m <= p.bump_height_max_m && p.bump_height_max_m <= 2.0 * p.bump_radius_m)) {
    throw InvalidArgumentError(fmt::format(
        "playfield.bump_height_min_m = {}, bump_height_max_m = {}; need 0 < min <= max <= 2 * bump_radius_m = {} m",
        p.bump_height_min_m, p.bump_height_max_m, 2.0 * p.bump_radius_m));
  }
  if (!(std::isfinite(p.bump_jitter_m) && p.bump_jitter_m >= 0.0 && p.bump_jitter_m <= 0.5 * p.bump_pitch_m)) {
    throw InvalidArgumentError(fmt::format("playfield.bump_jitter_m = {}; must be in [0, bump_pitch_m / 2 = {}] m",
                                           p.bump_jitter_m, 0.5 * p.bump_pitch_m));
  }
}

std::vector<PlayfieldBump> MakePlayfieldBumps(const PlayfieldOptions& p) {
  ValidatePlayfieldOptions(p);
  std::vector<PlayfieldBump> bumps;
  Rng rng(p.layout_seed);
  const int nx = std::max(1, static_cast<int>(std::floor(p.size_m.x() / p.bump_pitch_m)) + 1);
  const int ny = std::max(1, static_cast<int>(std::floor(p.size_m.y() / p.bump_pitch_m)) + 1);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double x =
          p.centre_W.x() + (i - 0.5 * (nx - 1)) * p.bump_pitch_m + rng.Uniform(-1.0, 1.0) * p.bump_jitter_m;
      const double y =
          p.centre_W.y() + (j - 0.5 * (ny - 1)) * p.bump_pitch_m + rng.Uniform(-1.0, 1.0) * p.bump_jitter_m;
      const double h = rng.Uniform(p.bump_height_min_m, p.bump_height_max_m);
      bumps.push_back({Eigen::Vector3d(x, y, h - p.bump_radius_m), p.bump_radius_m});
    }
  }
  return bumps;
}

// ---------------------------------------------------------------- the whole cell

std::vector<OptionGroup> DescribeWorkcellModel(WorkcellModel& m) {
  PlayfieldOptions& p = m.table.playfield;
  PoseStationModel& s = m.pose_station;
  constexpr double kC = kMaxPlayfieldCentreM, kS = kMaxPlayfieldSizeM;
  return {
      DescribeGripperModel(m.gripper),
      DescribeMountModel(m.mounts),
      OptionGroup{"table",
                  {ChoiceField("surface", m.table.surface, {"playfield", "flat"},
                               "what objects rest on: the §3.1 playfield of bumps, or the flat table")}},
      OptionGroup{
          "playfield",
          {NumberField("centre_x_m", p.centre_W.x(), -kC, kC, "m", "x_w of the bump grid's centre (ours: -0.545 m)"),
           NumberField("centre_y_m", p.centre_W.y(), -kC, kC, "m", "y_w of the bump grid's centre (ours: 0)"),
           NumberField("size_x_m", p.size_m.x(), 1e-3, kS, "m", "grid extent along x_w (ours: 0.32 m)"),
           NumberField("size_y_m", p.size_m.y(), 1e-3, kS, "m", "grid extent along y_w (ours: 0.44 m)"),
           NumberField("bump_pitch_m", p.bump_pitch_m, 1e-3, kS, "m", "grid pitch (ours: 40 mm)"),
           NumberField("bump_radius_m", p.bump_radius_m, 1e-4, kS, "m", "bump sphere radius (ours: 15 mm)"),
           NumberField("bump_height_min_m", p.bump_height_min_m, 1e-4, kS, "m", "lowest protrusion (ours: 6 mm)"),
           NumberField("bump_height_max_m", p.bump_height_max_m, 1e-4, kS, "m", "highest protrusion (ours: 16 mm)"),
           NumberField("bump_jitter_m", p.bump_jitter_m, 0.0, kS, "m", "± jitter of each bump's x, y (ours: 5 mm)")}},
      OptionGroup{"pose_station",
                  {NumberField("pose_position_x_m", s.pose_position_W.x(), -2.0, 2.0, "m",
                               "pose position in w, Table 5-1 via (4-1): -0.666 m"),
                   NumberField("pose_position_y_m", s.pose_position_W.y(), -2.0, 2.0, "m", "(Table 5-1: -0.020 m)"),
                   NumberField("pose_position_z_m", s.pose_position_W.z(), 0.0, 2.0, "m", "(Table 5-1: 0.410 m)"),
                   NumberField("pose_camera_distance_m", s.pose_camera_distance_m, 0.05, 5.0, "m",
                               "pose camera to pose position along +y_w (ours: 0.60 m)"),
                   NumberField("pose_camera_elevation_rad", s.pose_camera_elevation_rad, -1.4, 1.4, "rad",
                               "rise of the pose camera's line of sight above the horizontal; it looks up at the "
                               "held object from below (ours: 0.611 rad = 35°)"),
                   NumberField("pose_camera_aim_height_m", s.pose_camera_aim_height_m, -0.5, 0.5, "m",
                               "the pose camera looks at this height above the pose position (ours: 0.030 m, the "
                               "middle of the jaws)")}},
  };
}

void ValidateWorkcellModel(const WorkcellModel& model) {
  WorkcellModel copy = model;
  ValidateOptions(DescribeWorkcellModel(copy));
  ValidateGripperModel(model.gripper);
  ValidatePlayfieldOptions(model.table.playfield);
}

WorkcellModel WorkcellModelFromYaml(const std::string& text, const std::string& source) {
  WorkcellModel model;
  LoadOptionsYamlString(text, source, DescribeWorkcellModel(model));
  WithErrorContext(source, [&] { ValidateWorkcellModel(model); });
  return model;
}

}  // namespace grasp

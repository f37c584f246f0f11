#include "grasp/sim/render_scene_builder.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <string>

#include "grasp/core/error.hpp"
#include "grasp/core/ring_targets.hpp"

namespace grasp {
RenderScene MakeWorkcellRenderScene(const SceneOptions& scene, const WorkcellLook& look) {
  RenderScene render;
  if (scene.cell.table.surface == TableSurface::kPlayfield) {
    const std::vector<PlayfieldBump> bumps = MakePlayfieldBumps(scene.cell.table.playfield);
    render.spheres.reserve(bumps.size());
    for (std::size_t i = 0; i < bumps.size(); ++i) {
      render.spheres.push_back({fmt::format("bump_{}", i), bumps[i].centre_W, bumps[i].radius_m, look.bump_albedo});
    }
  }
  return render;
}

RenderMesh ObjectRenderMesh(const SimObject& object, const Eigen::Isometry3d& X_WO, bool targets,
                            const WorkcellLook& look) {
  RenderMesh mesh;
  mesh.name = object.name;
  mesh.mesh_M = object.visual_mesh_O;
  mesh.X_WM = X_WO;
  mesh.albedo = look.object_albedo;
  if (targets && object.name == "block") mesh.targets = ThesisBlockRingTargets();
  return mesh;
}

std::vector<RingTarget> ThesisBlockRingTargets() {
  std::vector<RingTarget> targets;
  for (const RingTargetSpec& spec : ThesisBlockTargets()) {
    RingTarget target;
    target.centre_M = spec.centre_O;
    target.normal_M = spec.normal_O;
    target.outer_radius_m = spec.outer_radius_m;
    target.rings = spec.rings;
    target.id = spec.id;
    target.colour = kThesisTargetPaint;
    targets.push_back(target);
  }
  return targets;
}

std::vector<RenderMesh> GripperJawMeshes(const Eigen::Isometry3d& X_WG, double opening_m,
                                         const GripperModel& gripper, const WorkcellLook& look) {
  if (!(opening_m >= 0.0 && std::isfinite(opening_m))) {
    throw InvalidArgumentError(fmt::format("jaw opening {} m: must be finite and >= 0", opening_m));
  }
  const Eigen::Vector3d half(gripper.jaw_thickness_m / 2, gripper.jaw_width_m / 2, gripper.jaw_depth_m / 2);
  std::vector<RenderMesh> jaws;
  for (const double side : {-1.0, 1.0}) {
    RenderMesh jaw;
    jaw.name = side < 0.0 ? "jaw_left" : "jaw_right";
    jaw.mesh_M = MakeBoxMesh(Eigen::AlignedBox3d(-half, half));
    Eigen::Isometry3d X_GJ = Eigen::Isometry3d::Identity();
    X_GJ.translation() = Eigen::Vector3d(side * (opening_m / 2 + half.x()), 0.0, -half.z());
    jaw.X_WM = X_WG * X_GJ;
    jaw.albedo = look.jaw_albedo;
    jaws.push_back(std::move(jaw));
  }
  return jaws;
}

std::vector<PointLight> SimPoseCameraLights(const TsaiCamera& pose_camera, const PoseStationModel& station) {
  // The top light beside the camera (camera frame: x right, y down, z forward); the bottom one under the held
  // object, in front of it and to the right, so that its underside (the camera looks up at it) is lit too.
  const Eigen::Isometry3d X_WC = pose_camera.X_WC();
  const Eigen::Vector3d aim_W = station.pose_position_W + Eigen::Vector3d(0.0, 0.0, station.pose_camera_aim_height_m);
  return PoseCameraLights(X_WC * Eigen::Vector3d(-0.25, -0.30, 0.0), aim_W + Eigen::Vector3d(0.15, -0.30, -0.38));
}

DotGridCard DotGridCardOnTable(const Eigen::Vector2d& centre_W, const DotGridOptions& grid, double yaw_rad) {
  if (!(centre_W.allFinite() && std::isfinite(yaw_rad))) {
    throw InvalidArgumentError("dot-grid card: centre and yaw must be finite");
  }
  DotGridCard card;
  card.grid = grid;
  // The grid's middle in T: origin + ((cols − 1)/2, (rows − 1)/2) · spacing.
  const Eigen::Vector3d middle_T(grid.origin_x_m + 0.5 * (grid.cols - 1) * grid.spacing_m,
                                 grid.origin_y_m + 0.5 * (grid.rows - 1) * grid.spacing_m, 0.0);
  card.X_WT.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  card.X_WT.translation() = Eigen::Vector3d(centre_W.x(), centre_W.y(), 0.0) - card.X_WT.linear() * middle_T;
  return card;
}

}  // namespace grasp

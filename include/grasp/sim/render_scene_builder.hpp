#pragma once
// The simulated workcell as the renderer sees it (grasp/render/render_scene.hpp):
// the table under its black cloth, the playfield's bumps exactly where the
// physics has them (grasp/sim/scene.hpp), the object at its pose, the
// repeatability block's ring-barcode targets (thesis §8.2, Appendix B), the
// gripper's jaws for the pose image (§7.3, Figure 7-2) and the dot-grid card
// of §4.3.3 (Figure 4-8) lying on the table for calibration (§4.4).
//
// Colours are ours (linear RGB reflectances): a light painted-wood object,
// playfield bumps covered in the same black cloth as the table but a little
// less dark so the pictures show them, grey aluminium jaws.
//
//   grasp::RenderScene scene = grasp::MakeWorkcellRenderScene(scene_options);
//   scene.meshes.push_back(grasp::ObjectRenderMesh(object, drop.X_WO));
//   grasp::Renderer renderer(std::move(scene));
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "grasp/camera/dot_grid.hpp"
#include "grasp/render/render_scene.hpp"
#include "grasp/render/renderer.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"

namespace grasp {

struct WorkcellLook {
  /// The object's reflectance (a light, painted block). []
  Rgb object_albedo{0.72, 0.66, 0.52};
  /// The playfield's bumps (black cloth over foam, a little lighter than the table). []
  Rgb bump_albedo{0.06, 0.06, 0.06};
  /// The gripper jaws (aluminium). []
  Rgb jaw_albedo{0.45, 0.45, 0.47};
};

/// Table (and, for TableSurface::kPlayfield, every bump of MakePlayfieldBumps) of `scene`.
RenderScene MakeWorkcellRenderScene(const SceneOptions& scene, const WorkcellLook& look = {});

/// The object's visual mesh at X_WO; the thesis block (name "block") carries
/// ThesisBlockRingTargets() when `targets` is true.
RenderMesh ObjectRenderMesh(const SimObject& object, const Eigen::Isometry3d& X_WO, bool targets = true,
                            const WorkcellLook& look = {});

/// The paint of the block's targets: a crimson whose rendered saturation under the pose camera's lights is ≈ 0.58,
/// H just below 360°, inside the S ranges of both Table 7-2 and Table 7-3 (the renderer's default decal red renders
/// at S ≈ 0.94, outside both: docs/evaluation-detection.md, "Paint"). [linear RGB]
inline const Rgb kThesisTargetPaint{0.80, 0.36, 0.47};

/// The repeatability block's ring-barcode targets, ThesisBlockTargets() (grasp/core/ring_targets.hpp: ids 16 … 29 on
/// the two 85 × 57 mm faces and the two end faces), as decals in the block's frame o, painted kThesisTargetPaint.
std::vector<RingTarget> ThesisBlockRingTargets();

/// The two jaw plates of the gripper at X_WG (grasp/sim/physics.hpp's frame G:
/// x_G closing, z_G approach, jaws from z_G = −jaw_depth to 0), `opening_m` apart.
std::vector<RenderMesh> GripperJawMeshes(const Eigen::Isometry3d& X_WG, double opening_m,
                                         const GripperModel& gripper = {}, const WorkcellLook& look = {});

/// The pose station's two halogen lights (§3.1, §7.2: "from both the top side and bottom"; positions ours): one
/// 0.25 m to the left of and 0.30 m above the camera, one under the held object — 0.38 m below, 0.30 m towards the
/// camera and 0.15 m to the right of the point the camera looks at (4 cm above the table, about as far from the
/// object as the other) — so that the underside the camera looks up at is lit (with both lights beside the camera it was lit at 60° off its normal, its targets dark and broken).
std::vector<PointLight> SimPoseCameraLights(const TsaiCamera& pose_camera, const PoseStationModel& station = {});

/// The dot-grid card lying on the table, printed side up, its grid centred on
/// (x_w, y_w) = centre_W and its rows along x_w: X_WT has z_T = z_w and the
/// origin of T where DotGridOptions puts it, so the dots' world positions are
/// X_WT · (origin_x + c·spacing, origin_y + r·spacing, 0).
DotGridCard DotGridCardOnTable(const Eigen::Vector2d& centre_W, const DotGridOptions& grid, double yaw_rad = 0.0);

}  // namespace grasp

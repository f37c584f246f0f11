#pragma once
// One look at the simulated workcell, composed from its parts (`grasp render`,
// docs/render.md, docs/sim-cameras.md): the object resting where a seeded drop
// (8-1 … 8-4) left it, seen through the simulated eye-in-hand camera — the
// overhead view or slanted view K of §5.2.2, the overview, a laser-scan frame
// of §5.3.2 (the stripe, ring light off) — or all nine model-building views
// (overhead, slanted 1 … 8) at half size as one 3 × 3 contact sheet like
// Figure 5-4; or the object held by the gripper at the pose position, through
// the pose camera (§7.3, Figure 7-2). With WorkcellViewTarget::kDotGrid the
// §4.3.3 dot-grid card (Figure 4-8) lies on the bare table instead (held at
// the pose position, facing the pose camera, for the pose view), for
// calibrating the simulated cameras (§4.4).
//
// The pose image needs the grasp a trial executed (HeldObject): planning it
// is grasp::workcell's job (RunTrial), which comes after grasp::sim, so
// the caller runs the trial and passes what it held. At the pose position the
// wrist turns the hand about z_w so that the jaws are left and right of the
// object in the pose camera's image (its x axis is +x_w).
//
//   grasp::WorkcellViewOptions options;
//   options.object = grasp::MakeSimThesisObject(grasp::ThesisObject::kRectangularBlock);
//   options.seed = 3;
//   options.view = {grasp::ViewKind::kSlanted, 3};   // slanted:3
//   const grasp::WorkcellView view = grasp::RenderWorkcellView(options);
//   // view.image: 648 × 488 R, G, B; view.cameras[0]: the true camera
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <vector>

#include "grasp/camera/dot_grid.hpp"
#include "grasp/camera/tsai_camera.hpp"
#include "grasp/hardware/image.hpp"
#include "grasp/render/renderer.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/sim/views.hpp"

namespace grasp {

/// What lies in the workcell.
enum class WorkcellViewTarget {
  kObject,   ///< the object (dropped, or held for the pose view)
  kDotGrid,  ///< the dot-grid card on the bare, flat table
};

/// The object as the gripper holds it after a grasp (an ExecutionResult of PhysicsWorld::ExecuteGrasp).
struct HeldObject {
  /// The executed tip frame G; only its orientation is used (the hand is moved to the pose position). [m]
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  /// The object in the gripper (ExecutionResult::X_GO). [m]
  Eigen::Isometry3d X_GO = Eigen::Isometry3d::Identity();
  /// The jaws' opening on the object (ExecutionResult::jaw_opening_m). [m]
  double jaw_opening_m = 0.0;
};

struct WorkcellViewOptions {
  WorkcellViewTarget target = WorkcellViewTarget::kObject;
  /// The object (target kObject).
  std::optional<SimObject> object;
  /// Surface, playfield and gripper; the dot-grid card always lies on the flat table.
  SceneOptions scene;
  /// Seed of the drop that places the object (not used for the pose view: the held object is given). []
  std::uint64_t seed = 1;
  /// The viewpoint (views.hpp), unless nine_views.
  ViewSpec view;
  /// Figure 5-4's nine views as one contact sheet instead of `view`.
  bool nine_views = false;
  /// The object in the gripper: required for the pose view of the object.
  std::optional<HeldObject> held;
  /// The dot grid of target kDotGrid (cols, rows, spacing; the rest as DotGridOptions).
  DotGridOptions grid;
  /// The ring-barcode targets on the thesis block (ObjectRenderMesh).
  bool ring_targets = true;
  /// Pose view: the arm's error at the pose position, X_WG = X_WG_nominal · pose_hand_error (the hand's error, in
  /// G; grasp/sim/physics.hpp PerturbGraspCommand's form). Identity: exactly at the pose position.
  Eigen::Isometry3d pose_hand_error = Eigen::Isometry3d::Identity();
  /// Pose view of the dot grid (target kDotGrid): the card turned about its x axis from square to the camera's
  /// line of sight, so that coplanar calibration can separate f from T_z ((4-38) is degenerate face-on); negative
  /// turns its face up, towards the horizontal (−0.5 rad: the card stands nearly upright, the camera below sees it
  /// 29° off its normal, and the halogens still light it). [rad]
  double pose_card_tilt_rad = -0.5;
  /// Samples per axis, pixel noise and the rest; threads default to all cores.
  RenderOptions render;
  /// Seed of the pixel noise: one Rng for the frame (or the nine frames, in order). []
  std::uint64_t noise_seed = 1;
  /// Also the label image of a single view (WorkcellView::labels).
  bool labels = false;
  ViewOptions views;
};

struct WorkcellView {
  /// 3 channels R, G, B: the camera's image, or the 3 × 3 sheet of the nine views at half size.
  Image image;
  /// When options.labels: what each pixel's centre ray sees as a grey image (LabelGreyLevel) — 0 nothing, 40 the
  /// table, 255 the object (label 1: the object, or the dot-grid card when there is no object), 120 anything else
  /// (the playfield's bumps, the jaws). Empty otherwise.
  Image labels;
  /// The true camera of the image; for the sheet, the nine in reading order (overhead, slanted 1 … 8).
  std::vector<TsaiCamera> cameras;
  /// The object's pose (target kObject): where it rests, or where it is held. [m]
  std::optional<Eigen::Isometry3d> X_WO;
  /// The gripper at the pose position (the pose view of the object). [m]
  std::optional<Eigen::Isometry3d> X_WG;
  /// The laser frame (a laser view). [m]
  std::optional<Eigen::Isometry3d> X_WL;
  /// The dot-grid card's frame T (target kDotGrid). [m]
  std::optional<Eigen::Isometry3d> X_WT;
  /// The drop that placed the object (target kObject, every view but the pose view).
  std::optional<DropResult> drop;
};

/// Drops the object, places the cameras (and the laser, the card, the held object) and renders (see the
/// overview). Throws InvalidArgumentError for target kObject without an object, the pose view of the object
/// without `held`, labels with nine_views, or bad grid, view or render options (naming the field).
WorkcellView RenderWorkcellView(const WorkcellViewOptions& options);

/// The grey level of WorkcellView::labels for a render label (render_scene.hpp).
std::uint8_t LabelGreyLevel(std::int32_t label);

}  // namespace grasp

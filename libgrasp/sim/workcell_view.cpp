#include "grasp/sim/workcell_view.hpp"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"
#include "grasp/core/random.hpp"
#include "grasp/render/render_scene.hpp"
#include "grasp/sim/render_scene_builder.hpp"

namespace grasp {
namespace {

/// The drop region's middle (8-1, 8-2): where the dot-grid card lies.
Eigen::Vector2d DropRegionCentre() {
  const DropOptions drop_region;
  return {0.5 * (drop_region.x_min_m + drop_region.x_max_m), 0.5 * (drop_region.y_min_m + drop_region.y_max_m)};
}

/// §4.4: the card lies flat on the bare table; for the pose camera it is held at the pose position instead, facing
/// the camera (z_T back along its line of sight, then tilted), rows up, centred where the camera looks.
DotGridCard PlaceCard(const WorkcellViewOptions& options) {
  const DotGridOptions& grid = options.grid;
  DotGridCard card = DotGridCardOnTable(DropRegionCentre(), grid);
  if (!options.nine_views && options.view.kind == ViewKind::kPose) {
    // Square to the camera's line of sight (PoseCameraPose): z_T back along it, x_T = +x_w; then tilted about x_T.
    const double e = options.scene.cell.pose_station.pose_camera_elevation_rad;
    Eigen::Matrix3d R_square;
    R_square.col(0) = Eigen::Vector3d::UnitX();
    R_square.col(1) = Eigen::Vector3d(0.0, -std::sin(e), std::cos(e));
    R_square.col(2) = Eigen::Vector3d(0.0, -std::cos(e), -std::sin(e));
    card.X_WT.linear() = R_square * Eigen::AngleAxisd(options.pose_card_tilt_rad, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Vector3d middle_T(grid.origin_x_m + 0.5 * (grid.cols - 1) * grid.spacing_m,
                                   grid.origin_y_m + 0.5 * (grid.rows - 1) * grid.spacing_m, 0.0);
    const PoseStationModel& station = options.scene.cell.pose_station;
    const Eigen::Vector3d aim_W = station.pose_position_W + Eigen::Vector3d(0.0, 0.0, station.pose_camera_aim_height_m);
    card.X_WT.translation() = aim_W - card.X_WT.linear() * middle_T;
  }
  return card;
}

/// Figure 7-2: the hand at the pose position, turned about z_w so that x_G (the closing direction) is +x_w, the
/// pose camera's image x axis: the jaws are left and right of the object, the faces between them face the camera.
Eigen::Isometry3d HandAtPosePosition(const HeldObject& held, const Eigen::Vector3d& pose_position_W) {
  Eigen::Isometry3d X_WG = held.X_WG;
  const Eigen::Vector3d x_G = X_WG.linear().col(0);
  const double yaw = std::atan2(x_G.y(), x_G.x());
  X_WG.linear() = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X_WG.linear();
  X_WG.translation() = pose_position_W;
  return X_WG;
}

/// An image's samples as an OpenCV matrix (no copy; 1 or 3 channels in the image's order).
cv::Mat AsMat(Image& image) { return {image.height, image.width, CV_8UC(image.channels), image.data.data()}; }

Image FromMat(const cv::Mat& mat) {
  GRASP_CHECK(mat.isContinuous() && mat.depth() == CV_8U, "contact sheet: expected a continuous 8-bit matrix");
  Image image;
  image.width = mat.cols;
  image.height = mat.rows;
  image.channels = mat.channels();
  image.data.assign(mat.data, mat.data + mat.total() * mat.elemSize());
  return image;
}

}  // namespace

std::uint8_t LabelGreyLevel(std::int32_t label) {
  return static_cast<std::uint8_t>(label == kLabelNone ? 0 : label == kLabelTable ? 40 : label == 1 ? 255 : 120);
}

WorkcellView RenderWorkcellView(const WorkcellViewOptions& options) {
  const bool dot_grid = options.target == WorkcellViewTarget::kDotGrid;
  const bool pose = !options.nine_views && options.view.kind == ViewKind::kPose;
  if (!dot_grid && !options.object) {
    throw InvalidArgumentError("workcell view: target object needs an object (options.object is empty)");
  }
  if (options.nine_views && options.labels) {
    throw InvalidArgumentError("workcell view: labels need a single view, not nine_views");
  }
  CheckRigidTransform(options.pose_hand_error, "workcell view: pose_hand_error");
  if (!(std::isfinite(options.pose_card_tilt_rad) && std::abs(options.pose_card_tilt_rad) < 1.4)) {
    throw InvalidArgumentError(
        fmt::format("workcell view: pose_card_tilt_rad = {}; expected |tilt| < 1.4 rad", options.pose_card_tilt_rad));
  }
  if (!dot_grid && pose && !options.held) {
    throw InvalidArgumentError("workcell view: the pose view of the object needs the held object (options.held)");
  }

  WorkcellView result;
  RenderScene render_scene;
  Eigen::Vector2d centre_W = DropRegionCentre();
  if (dot_grid) {
    SceneOptions scene = options.scene;
    scene.cell.table.surface = TableSurface::kFlatTable;
    render_scene = MakeWorkcellRenderScene(scene);
    const DotGridCard card = PlaceCard(options);
    result.X_WT = card.X_WT;
    render_scene.cards.push_back(card);
  } else {
    const SimObject& object = *options.object;
    render_scene = MakeWorkcellRenderScene(options.scene);
    if (pose) {
      // Figure 7-2: the object as the gripper holds it at the pose position after a real (simulated) grasp.
      const Eigen::Isometry3d X_WG =
          HandAtPosePosition(*options.held, options.scene.cell.pose_station.pose_position_W) * options.pose_hand_error;
      const Eigen::Isometry3d X_WO = X_WG * options.held->X_GO;
      render_scene.meshes.push_back(ObjectRenderMesh(object, X_WO, options.ring_targets));
      for (RenderMesh& jaw : GripperJawMeshes(X_WG, options.held->jaw_opening_m, options.scene.cell.gripper)) {
        render_scene.meshes.push_back(std::move(jaw));
      }
      render_scene.table = false;  // the table is far below the pose camera's view
      result.X_WO = X_WO;
      result.X_WG = X_WG;
    } else {
      PhysicsWorld world(object, options.scene);
      Rng rng(options.seed);
      const DropResult drop = world.Drop(rng);
      render_scene.meshes.push_back(ObjectRenderMesh(object, drop.X_WO, options.ring_targets));
      centre_W = drop.X_WO.translation().head<2>();
      result.X_WO = drop.X_WO;
      result.drop = drop;
    }
  }

  const Renderer renderer(std::move(render_scene));
  Rng noise(options.noise_seed);
  const ViewOptions& views = options.views;
  TsaiCamera camera = pose ? SimPoseCamera() : SimEyeInHandCamera();
  if (options.nine_views) {
    // Figure 5-4: the overhead view and the eight slanted views, each at half size, in a 3 × 3 sheet.
    std::vector<cv::Mat> tiles;
    for (int k = 0; k <= kSlantedViewCount; ++k) {
      camera.SetPoseInWorld(k == 0 ? OverheadCameraPose(centre_W, views) : SlantedCameraPose(k, centre_W, views));
      result.cameras.push_back(camera);
      Image frame = renderer.Render(camera, RingLight(camera), nullptr, options.render, &noise);
      cv::Mat tile;
      cv::resize(AsMat(frame), tile, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
      tiles.push_back(tile);
    }
    std::vector<cv::Mat> rows;
    for (int r = 0; r < 3; ++r) {
      cv::Mat row;
      cv::hconcat(std::vector<cv::Mat>{tiles[3 * r], tiles[3 * r + 1], tiles[3 * r + 2]}, row);
      rows.push_back(row);
    }
    cv::Mat sheet;
    cv::vconcat(rows, sheet);
    result.image = FromMat(sheet);
    return result;
  }

  camera.SetPoseInWorld(ViewCameraPose(options.view, centre_W, views, options.scene.cell.pose_station));
  LaserSheet sheet;
  const LaserSheet* laser = nullptr;
  if (options.view.kind == ViewKind::kLaser) {
    const LaserScanPose scan = LaserScanView(centre_W.x() + options.view.laser_offset_m, centre_W.y(), views);
    sheet.X_WL = scan.X_WL;
    laser = &sheet;
    result.X_WL = scan.X_WL;
  }
  std::vector<PointLight> lights =
      pose ? SimPoseCameraLights(camera, options.scene.cell.pose_station) : RingLight(camera);
  // The laser scan is taken with the ring light off (§5.3.2: the red stripe is thresholded in the red channel).
  if (laser != nullptr) lights.clear();
  result.image = renderer.Render(camera, lights, laser, options.render, &noise);
  result.cameras.push_back(camera);
  if (options.labels) {
    const std::vector<std::int32_t> labels = renderer.Labels(camera, options.render.threads);
    result.labels.width = camera.sensor.width_px;
    result.labels.height = camera.sensor.height_px;
    result.labels.channels = 1;
    result.labels.data.resize(labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i) result.labels.data[i] = LabelGreyLevel(labels[i]);
  }
  return result;
}

}  // namespace grasp

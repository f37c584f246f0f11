#include "grasp/workcell/vision.hpp"

#include <chrono>
#include <memory>

#include "grasp/camera/calibration_procedure.hpp"
#include "grasp/render/renderer.hpp"
#include "grasp/sim/render_scene_builder.hpp"
#include "grasp/sim/views.hpp"

namespace grasp {
namespace {

std::shared_ptr<const Renderer> BareTableWith(const SceneOptions& scene, const DotGridCard& card) {
  SceneOptions flat = scene;
  flat.cell.table.surface = TableSurface::kFlatTable;  // §4.4: the card lies on the bare table
  RenderScene render = MakeWorkcellRenderScene(flat);
  render.cards.push_back(card);
  return std::make_shared<const Renderer>(std::move(render));
}

/// The rig's camera, showing every image it serves to a hook first.
class ServingCamera final : public Camera {
 public:
  ServingCamera(Camera& inner, const ServedImageHook& on_image) : inner_(inner), on_image_(on_image) {}

 protected:
  CaptureResult DoCapture(double timeout_s) override {
    CaptureResult shot = inner_.Capture(timeout_s);
    if (shot.status.IsOk() && on_image_) on_image_(shot.image);
    return shot;
  }
  CameraCalibration DoCalibration() const override { return inner_.Calibration(); }

 private:
  Camera& inner_;
  const ServedImageHook& on_image_;
};

}  // namespace

std::uint64_t CaptureSeed(std::uint64_t trial_seed) {
  // SplitMix64's finaliser: nearby trial seeds give unrelated capture seeds.
  std::uint64_t z = trial_seed + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

ViewpointCalibration CalibrateSimCell(const SceneOptions& scene, const VisionOptions& options) {
  ViewpointCalibrationOptions cal_options;
  cal_options.views = options.capture.views;
  cal_options.nominal = SimEyeInHandCamera();
  cal_options.nominal.f_m = options.nominal_f_m;
  cal_options.nominal.kappa1_per_m2 = 0.0;
  const Eigen::Vector2d c0 = cal_options.centre_W;

  // Steps 1–2: the card on the table, its middle near c0, laid turned by table_card_yaw_rad.
  const DotGridOptions& grid = options.table_card;
  CalibrationCard card;
  card.grid = grid;
  card.first_dot_W = c0 - 0.5 * Eigen::Vector2d((grid.cols - 1) * grid.spacing_m, (grid.rows - 1) * grid.spacing_m);
  DotGridCard table_card;
  table_card.grid = grid;
  table_card.X_WT.linear() = Eigen::AngleAxisd(options.table_card_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  table_card.X_WT.translation() = Eigen::Vector3d(card.first_dot_W.x(), card.first_dot_W.y(), 0.0) -
                                  table_card.X_WT.linear() * Eigen::Vector3d(grid.origin_x_m, grid.origin_y_m, 0.0);

  ManualClock clock;
  SimRigOptions rig_options = options.rig;
  rig_options.seed = options.calibration_seed;
  rig_options.camera.noise_seed = options.calibration_seed;
  SimRig rig(BareTableWith(scene, table_card), rig_options, clock);
  ViewpointCalibration calibration =
      CalibrateViewpoints(rig.Arm(), rig.Camera(), rig.X_WB(), rig.X_FC(), card, cal_options);

  // Step 3: the card standing in the laser plane at c0, its lowest row 6 mm above the table.
  const DotGridOptions& plane = options.plane_card;
  const Eigen::Isometry3d X_WP =
      VerticalPlaneFrame(c0.x(), c0.y() - 0.5 * (plane.cols - 1) * plane.spacing_m, 0.006);
  DotGridCard plane_card;
  plane_card.grid = plane;
  plane_card.X_WT = X_WP;
  plane_card.margin_m = 0.004;
  rig.SetScene(BareTableWith(scene, plane_card));
  CalibrateScanLaser(rig.Arm(), rig.Camera(), rig.X_WB(), rig.Laser().PlanePose(), rig.X_FC(), X_WP, plane,
                     calibration, cal_options);
  return calibration;
}

SimCaptureResult CaptureInSim(const SimObject& object, const Eigen::Isometry3d& X_WO, const SceneOptions& scene,
                              const VisionOptions& options, const ViewpointCalibration& calibration, std::uint64_t seed,
                              const ServedImageHook& on_image) {
  const auto start = std::chrono::steady_clock::now();
  RenderScene render = MakeWorkcellRenderScene(scene);
  render.meshes.push_back(ObjectRenderMesh(object, X_WO));
  ManualClock clock;
  SimRigOptions rig_options = options.rig;
  rig_options.seed = seed;
  rig_options.camera.noise_seed = seed ^ 0x5bd1e995ULL;
  rig_options.laser.jitter_seed = seed ^ 0x27d4eb2fULL;
  SimRig rig(std::make_shared<const Renderer>(std::move(render)), rig_options, clock);
  SimCaptureResult result;
  ServingCamera camera(rig.Camera(), on_image);
  result.capture = RunCapture(rig.Arm(), camera, &rig.Laser(), calibration, rig.X_WB(), rig.X_FC(), options.capture,
                              options.model, &result.report);
  result.capture_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

VisionObservation ObserveWithVision(const SimObject& object, const Eigen::Isometry3d& X_WO, const SceneOptions& scene,
                                    const VisionOptions& options, const ViewpointCalibration& calibration,
                                    std::uint64_t seed) {
  SimCaptureResult captured = CaptureInSim(object, X_WO, scene, options, calibration, seed);
  VisionObservation seen;
  seen.model = BuildModel(captured.capture, options.model);
  if (options.silhouette_model_too && options.model.use_laser) {
    if (captured.report.silhouette_model) {
      // RunCapture made it to plan the scan from: the same capture, the same options.
      seen.silhouette_model = std::move(*captured.report.silhouette_model);
      captured.report.silhouette_model.reset();
    } else {
      ModelOptions silhouettes = options.model;
      silhouettes.use_laser = false;
      silhouettes.keep_diagnostics = false;
      seen.silhouette_model = BuildModel(captured.capture, silhouettes);
    }
  }
  seen.capture = std::move(captured.capture);
  seen.report = std::move(captured.report);
  seen.capture_s = captured.capture_s;
  return seen;
}

}  // namespace grasp

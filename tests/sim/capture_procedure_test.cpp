// The capture procedure (grasp/carving/capture_procedure.hpp) driving the
// simulated rig (grasp/sim/sim_rig.hpp): §4.4 calibration in the loop from
// rendered dot-grid images, the nine views, the laser scan.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>
#include <memory>

#include "common/expect_error.hpp"
#include "grasp/carving/capture_io.hpp"
#include "grasp/carving/capture_procedure.hpp"
#include "grasp/carving/model.hpp"
#include "grasp/hardware/reference_backends.hpp"
#include "grasp/hardware/replay_camera.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/render/renderer.hpp"
#include "grasp/sim/render_scene_builder.hpp"
#include "grasp/sim/sim_rig.hpp"

namespace grasp {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

DotGridOptions CardGrid() { return TableCalibrationCard(); }

/// The flat table with the card lying on it, its first dot on `mark`, turned by `yaw`.
std::shared_ptr<const Renderer> CardOnTable(const Eigen::Vector2d& mark, double yaw) {
  SceneOptions scene;
  scene.cell.table.surface = TableSurface::kFlatTable;
  RenderScene render = MakeWorkcellRenderScene(scene);
  DotGridCard card;
  card.grid = CardGrid();
  card.X_WT.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  card.X_WT.translation() = Eigen::Vector3d(mark.x(), mark.y(), 0.0);
  render.cards.push_back(card);
  return std::make_shared<const Renderer>(std::move(render));
}

DotGridOptions PlaneGrid() { return PlaneCalibrationCard(); }

/// The card standing in the plane frame P (Figure 4-11).
std::shared_ptr<const Renderer> CardInPlane(const Eigen::Isometry3d& X_WP) {
  SceneOptions scene;
  scene.cell.table.surface = TableSurface::kFlatTable;
  RenderScene render = MakeWorkcellRenderScene(scene);
  DotGridCard card;
  card.grid = CardGrid();
  card.grid = PlaneGrid();
  card.X_WT = X_WP;
  card.margin_m = 0.004;  // stands on the table: the lowest row 5 mm above it
  render.cards.push_back(card);
  return std::make_shared<const Renderer>(std::move(render));
}

SimRigOptions PerfectRig() {
  SimRigOptions options;
  options.repeatability.position_stddev_m = 0.0;
  options.repeatability.rotation_stddev_rad = 0.0;
  options.camera.render.samples_per_axis = 2;
  return options;
}

ViewpointCalibrationOptions CalibrationOptionsFor(const SimRig& rig) {
  ViewpointCalibrationOptions options;
  options.nominal = SimEyeInHandCamera();  // sensor and C; f and κ1 are calibrated
  options.nominal.f_m = 6.3e-3;
  options.nominal.kappa1_per_m2 = 0.0;
  (void)rig;
  return options;
}

const Eigen::Vector2d kMark(-0.545 - 0.06, -0.045);  // the 9 × 7 card's middle near c0

double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

struct PoseTolerance {
  double position_m;
  double rotation_rad;
  double f_relative;
};

/// §4.4 steps 1–2 on the rendered card (laid at 2°, meant at 0°); every view against the camera the
/// simulator really placed there.
void CheckViewpointCalibration(bool joint_intrinsics, const PoseTolerance& tolerance) {
  ManualClock clock;
  SimRig rig(CardOnTable(kMark, 2.0 * kDegree), PerfectRig(), clock);
  CalibrationCard card;
  card.grid = CardGrid();
  card.first_dot_W = kMark;
  ViewpointCalibrationOptions options = CalibrationOptionsFor(rig);
  options.joint_intrinsics = joint_intrinsics;
  const ViewpointCalibration cal = CalibrateViewpoints(rig.Arm(), rig.Camera(), rig.X_WB(), rig.X_FC(), card, options);
  ASSERT_EQ(cal.views.size(), 9u) << (cal.skipped.empty() ? "" : cal.skipped.front());
  const double yaw = std::atan2(cal.X_WT.linear()(1, 0), cal.X_WT.linear()(0, 0));
  EXPECT_NEAR(yaw, 2.0 * kDegree, 0.1 * kDegree);
  for (const CalibratedView& view : cal.views) {
    const Eigen::Isometry3d X_WC =
        view.name == "overhead" ? OverheadCameraPose(options.centre_W)
                                : SlantedCameraPose(std::stoi(view.name.substr(8)), options.centre_W);
    const double position = (view.camera.X_WC().translation() - X_WC.translation()).norm();
    const double rotation = AngleBetween(view.camera.X_WC().linear(), X_WC.linear());
    EXPECT_LT(position, tolerance.position_m) << view.name;
    EXPECT_LT(rotation, tolerance.rotation_rad) << view.name;
    EXPECT_NEAR(view.camera.f_m / 6.0e-3, 1.0, tolerance.f_relative) << view.name;
    EXPECT_LT(view.errors.distorted_px.mean, 0.1) << view.name;
    std::printf("%s %-10s position %.2f mm, rotation %.3f°, f %+.2f %%, C (%.2f, %.2f) px (true 326.3, 240.8)\n",
                joint_intrinsics ? "joint" : "alone", view.name.c_str(), 1e3 * position, rotation / kDegree,
                100.0 * (view.camera.f_m / 6e-3 - 1.0), view.camera.cx_px, view.camera.cy_px);
  }
}

// Measured (joint): every view within 0.43 mm and 0.024°, f +0.04 %, C within 0.3 px on the slanted views.
TEST(CaptureProcedure, CalibratesEveryViewpointWithOneLensFromRenderedDotGrids) {
  CheckViewpointCalibration(true, {1.0e-3, 0.1 * kDegree, 0.005});
}

// The thesis's form, each view on its own: the image centre trades against R and T (docs/sim-cameras.md).
TEST(CaptureProcedure, CalibratesEveryViewpointOnItsOwnAsTheThesisDoes) {
  CheckViewpointCalibration(false, {4.0e-3, 0.4 * kDegree, 0.02});
}

TEST(CaptureProcedure, CalibratesTheLaserPlaneWithTheCardStandingInIt) {
  ManualClock clock;
  const Eigen::Vector2d c0(-0.545, 0.0);
  const Eigen::Isometry3d X_WP = VerticalPlaneFrame(c0.x(), c0.y() - 0.06, 0.006);
  SimRig rig(CardInPlane(X_WP), PerfectRig(), clock);
  ViewpointCalibration cal;
  cal.centre_W = c0;
  if (const char* dump = std::getenv("GRASP_DUMP_LASER_CARD")) {
    (void)rig.Arm().SetToolTransform(rig.Laser().PlanePose());
    (void)rig.Arm().MoveTo(rig.X_WB().inverse() * LaserPlanePose(c0.x(), c0.y()), 0.25);
    SaveImageFile(dump, ImageToMat(rig.Camera().Capture().image));
  }
  CalibrateScanLaser(rig.Arm(), rig.Camera(), rig.X_WB(), rig.Laser().PlanePose(), rig.X_FC(), X_WP, PlaneGrid(), cal,
                     CalibrationOptionsFor(rig));
  ASSERT_TRUE(cal.laser.has_value());
  const TsaiCamera truth = rig.Camera().Model();
  EXPECT_LT((cal.laser->CameraInWorld().X_WC().translation() - truth.X_WC().translation()).norm(), 0.004);
  // A pixel's point in the plane: the true camera's ray met with x_w = c0.x, against the calibration's answer.
  const Eigen::Vector3d p_W(c0.x(), 0.01, 0.03);
  const auto pixel = truth.Project(p_W);
  ASSERT_TRUE(pixel.has_value());
  const auto back = cal.laser->PixelToWorld(*pixel);
  ASSERT_TRUE(back.has_value());
  EXPECT_LT((*back - p_W).norm(), 0.5e-3);
  EXPECT_TRUE(cal.X_WL_calibration.isApprox(LaserPlanePose(c0.x(), c0.y()), 1e-9));
}

TEST(CaptureProcedure, ViewsFollowTheObjectAndCarryTheirShiftedCalibrations) {
  ManualClock clock;
  SimRig rig(CardOnTable(kMark, 0.0), PerfectRig(), clock);
  CalibrationCard card;
  card.grid = CardGrid();
  card.first_dot_W = kMark;
  const ViewpointCalibration cal =
      CalibrateViewpoints(rig.Arm(), rig.Camera(), rig.X_WB(), rig.X_FC(), card, CalibrationOptionsFor(rig));
  const Eigen::Vector2d centre(-0.53, 0.04);
  const Capture capture = CaptureViews(rig.Arm(), rig.Camera(), cal, rig.X_WB(), rig.X_FC(), centre);
  ASSERT_EQ(capture.views.size(), 9u);
  EXPECT_EQ(capture.views.front().name, "overhead");
  EXPECT_TRUE(capture.centre_W.isApprox(centre));
  for (const CaptureView& view : capture.views) {
    const Eigen::Isometry3d X_WC = view.name == "overhead" ? OverheadCameraPose(centre)
                                                           : SlantedCameraPose(std::stoi(view.name.substr(8)), centre);
    EXPECT_LT((view.camera.X_WC().translation() - X_WC.translation()).norm(), 0.004) << view.name;
    EXPECT_EQ(view.image.width, 648);
  }
}

TEST(CaptureProcedure, AViewpointTheArmCannotReachIsSkippedAndReported) {
  ManualClock clock;
  SimRigOptions options = PerfectRig();
  // A workspace that ends short of the view farthest from the robot: slanted_1 (θ = −1.92 rad) puts the
  // camera at rb x = 0.545 − 0.1545 cos θ = 0.598 m.
  options.arm.workspace_max_m.x() = 0.58;
  SimRig rig(CardOnTable(kMark, 0.0), options, clock);
  ViewpointCalibration cal;
  cal.centre_W = {-0.545, 0.0};
  for (int k = 0; k <= 8; ++k) cal.views.push_back({k == 0 ? "overhead" : "slanted_" + std::to_string(k), SimEyeInHandCamera(), {}, 0});
  const Capture capture = CaptureViews(rig.Arm(), rig.Camera(), cal, rig.X_WB(), rig.X_FC(), cal.centre_W);
  ASSERT_EQ(capture.views.size(), 8u);
  ASSERT_EQ(capture.skipped.size(), 1u);
  EXPECT_EQ(capture.skipped.front().rfind("slanted_1: out of reach", 0), 0u) << capture.skipped.front();
}

TEST(CaptureProcedure, TheLaserScanStepsByVOverFAndTurnsTheLaserOff) {
  ManualClock clock;
  SimRig rig(CardOnTable(kMark, 0.0), PerfectRig(), clock);
  ViewpointCalibration cal;
  cal.centre_W = {-0.545, 0.0};
  cal.laser = LaserPlaneCalibration{};
  cal.laser->camera_P = SimEyeInHandCamera();
  cal.X_WL_calibration = LaserPlanePose(-0.545, 0.0);
  CaptureOptions options;
  EXPECT_DOUBLE_EQ(LaserFrameSpacing(options), 0.001);  // (5-7): 30 mm/s at 30 frames/s
  const LaserScan scan = ScanLaser(rig.Arm(), rig.Camera(), rig.Laser(), cal, rig.X_WB(), -0.50, -0.52, 0.01, options);
  ASSERT_EQ(scan.frames.size(), 21u);
  for (std::size_t k = 0; k < scan.frames.size(); ++k) {
    EXPECT_NEAR(scan.frames[k].displacement_W.x(), 0.045 - 0.001 * static_cast<double>(k), 1e-9);
    EXPECT_NEAR(scan.frames[k].displacement_W.y(), 0.01, 1e-9);
  }
  EXPECT_FALSE(rig.Laser().IsOn());
  // Step-and-shoot at v_laser: 20 steps of 1 mm at 30 mm/s take at least 0.667 s of the rig's clock.
  EXPECT_GE(scan.frames.back().image.stamp_s - scan.frames.front().image.stamp_s, 20.0 / 30.0 - 1e-9);
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>(
      [&] { (void)ScanLaser(rig.Arm(), rig.Camera(), rig.Laser(), cal, rig.X_WB(), -0.52, -0.50, 0.0, options); },
      "start > end"));
}

/// A calibration of the nine viewpoints as the procedure would leave it: the cameras' truth at c0 (for
/// speed; calibration is tested above).
ViewpointCalibration TrueViewCalibration(SimRig& rig) {
  ViewpointCalibration cal;
  cal.centre_W = {-0.545, 0.0};
  cal.views.push_back({"overhead", rig.Camera().Model(), {}, 0});
  cal.views.back().camera.SetPoseInWorld(OverheadCameraPose(cal.centre_W));
  for (int k = 1; k <= kSlantedViewCount; ++k) {
    cal.views.push_back({SlantedViewName(k), rig.Camera().Model(), {}, 0});
    cal.views.back().camera.SetPoseInWorld(SlantedCameraPose(k, cal.centre_W));
  }
  return cal;
}

TEST(CaptureProcedure, ACalibrationFollowsTheCameraMovedBackButNotTurned) {
  ViewpointCalibration cal;
  cal.centre_W = {-0.545, 0.0};
  for (int k = 0; k <= kSlantedViewCount; ++k) {
    const std::string name = k == 0 ? "overhead" : SlantedViewName(k);
    cal.views.push_back({name, SimEyeInHandCamera(), {}, 0});
    cal.views.back().camera.SetPoseInWorld(k == 0 ? OverheadCameraPose(cal.centre_W) : SlantedCameraPose(k, cal.centre_W));
  }
  const Eigen::Vector2d centre(-0.51, 0.03);
  const ViewOptions farther = ScaledViews(ViewOptions{}, 1.6);
  EXPECT_DOUBLE_EQ(farther.h_m, 1.6 * 0.309);
  for (int k = 0; k <= kSlantedViewCount; ++k) {
    const Eigen::Isometry3d X_WC = k == 0 ? OverheadCameraPose(centre, farther) : SlantedCameraPose(k, centre, farther);
    const TsaiCamera moved = CalibratedCameraAt(cal, k == 0 ? "overhead" : SlantedViewName(k), X_WC);
    EXPECT_LT((moved.X_WC().translation() - X_WC.translation()).norm(), 1e-12) << k;
    EXPECT_LT(AngleBetween(moved.X_WC().linear(), X_WC.linear()), 1e-9) << k;
  }
  ViewOptions turned;
  turned.theta_im_rad = 0.6;
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>(
      [&] { (void)CalibratedCameraAt(cal, "slanted_2", SlantedCameraPose(2, centre, turned)); }, "recalibrate"));
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>(
      [&] { (void)CalibratedCameraAt(cal, "slanted_9", OverheadCameraPose(centre)); }, "not calibrated"));
  EXPECT_TRUE(testing::ThrowsWithOneLineMessage<InvalidArgumentError>([] { (void)ScaledViews(ViewOptions{}, 0.0); },
                                                                      "view scale 0"));
}

// Table 5-1's h sees ≈ 250 × 186 mm of table: a 200 × 150 mm box does not fit in the overhead image. The
// procedure moves the views back until it does, and the model is whole; with max_view_scale = 1 it is not.
TEST(CaptureProcedure, AnObjectTooBigForTheViewIsSeenFromFarther) {
  SceneOptions scene;
  scene.cell.table.surface = TableSurface::kFlatTable;
  RenderScene render = MakeWorkcellRenderScene(scene);
  const Eigen::AlignedBox3d box_O(Eigen::Vector3d(-0.100, -0.075, -0.02), Eigen::Vector3d(0.100, 0.075, 0.02));
  const SimObject big = MakeSimObject("big_box", MakeBoxMesh(box_O), {MakeBoxMesh(box_O)}, 0.5);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(-0.54, 0.01, 0.02);  // on the table
  render.meshes.push_back(ObjectRenderMesh(big, X_WO, false));
  ManualClock clock;
  SimRigOptions rig_options = PerfectRig();
  rig_options.camera.render.samples_per_axis = 1;
  SimRig rig(std::make_shared<const Renderer>(std::move(render)), rig_options, clock);
  const ViewpointCalibration cal = TrueViewCalibration(rig);
  ModelOptions model;
  model.use_laser = false;

  CaptureReport report;
  const Capture capture = RunCapture(rig.Arm(), rig.Camera(), nullptr, cal, rig.X_WB(), rig.X_FC(), {}, model, &report);
  EXPECT_GT(report.view_scale, 1.2);
  EXPECT_LE(report.view_scale, CaptureOptions{}.max_view_scale);
  ASSERT_EQ(capture.views.size(), 9u);
  const ViewOptions farther = ScaledViews(ViewOptions{}, report.view_scale);
  EXPECT_LT((capture.views.front().camera.X_WC().translation() -
             OverheadCameraPose(capture.centre_W, farther).translation()).norm(), 1e-9);
  const ModelResult built = BuildModel(capture, model);
  ASSERT_TRUE(built.ok()) << built.failure;
  EXPECT_EQ(built.views.front().status, SilhouetteStatus::kOk) << built.views.front().reason;
  // The silhouette model holds the box (its top seen from above, its sides from the slanted views).
  const Eigen::Vector3d extent = built.cloud_W.points.rowwise().maxCoeff() - built.cloud_W.points.rowwise().minCoeff();
  Eigen::AlignedBox3d box_W;
  for (int corner = 0; corner < 8; ++corner) {
    box_W.extend(X_WO * box_O.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)));
  }
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_GT(extent[axis], 0.98 * box_W.sizes()[axis]) << axis;
    EXPECT_LT(extent[axis], 1.10 * box_W.sizes()[axis]) << axis;
  }

  CaptureOptions fixed;
  fixed.max_view_scale = 1.0;
  CaptureReport fixed_report;
  const Capture cut_off = RunCapture(rig.Arm(), rig.Camera(), nullptr, cal, rig.X_WB(), rig.X_FC(), fixed, model, &fixed_report);
  EXPECT_EQ(fixed_report.view_scale, 1.0);
  const ModelResult no_model = BuildModel(cut_off, model);
  EXPECT_FALSE(no_model.ok());
  EXPECT_NE(no_model.failure.find("touches_border"), std::string::npos) << no_model.failure;
}

// A box as big as the YCB sugar box (176 × 94 × 35 mm) lying far off the overhead view's centre (where
// seed 2 drops it): the first image cuts it off, and the centroid of a cut-off silhouette is inside the
// visible part, so re-centring alone moved 7 mm a look and the three looks ran out with the box still cut
// off (no_model in 13 of 25 sugar-box trials). Moving back while re-centring gives the nine views whole.
TEST(CaptureProcedure, ABigObjectFarOffCentreIsMovedBackWhileReCentring) {
  SceneOptions scene;
  scene.cell.table.surface = TableSurface::kFlatTable;
  RenderScene render = MakeWorkcellRenderScene(scene);
  const Eigen::AlignedBox3d box_O(Eigen::Vector3d(-0.088, -0.047, -0.0175), Eigen::Vector3d(0.088, 0.047, 0.0175));
  const SimObject box = MakeSimObject("sugar_box_sized", MakeBoxMesh(box_O), {MakeBoxMesh(box_O)}, 0.5);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(2.07, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(-0.43, 0.12, 0.0175);  // without moving back: view scale 1.10, cut off
  render.meshes.push_back(ObjectRenderMesh(box, X_WO, false));
  ManualClock clock;
  SimRigOptions rig_options = PerfectRig();
  rig_options.camera.render.samples_per_axis = 1;
  SimRig rig(std::make_shared<const Renderer>(std::move(render)), rig_options, clock);
  const ViewpointCalibration cal = TrueViewCalibration(rig);
  ModelOptions model;
  model.use_laser = false;

  CaptureReport report;
  const Capture capture = RunCapture(rig.Arm(), rig.Camera(), nullptr, cal, rig.X_WB(), rig.X_FC(), {}, model, &report);
  EXPECT_GT(report.view_scale, 1.2);
  EXPECT_LE(report.search_W.size(), 7u);
  ASSERT_EQ(capture.views.size(), 9u);
  const ModelResult built = BuildModel(capture, model);
  ASSERT_TRUE(built.ok()) << built.failure;
  for (const auto& view : built.views) EXPECT_EQ(view.status, SilhouetteStatus::kOk) << view.name << ": " << view.reason;
  EXPECT_LT((capture.centre_W - X_WO.translation().head<2>()).norm(), 0.02);
}

/// A camera that keeps every image it passes on, in order, as PNG files — what a replay camera serves back.
class RecordingCamera final : public Camera {
 public:
  RecordingCamera(Camera& inner, std::filesystem::path folder) : inner_(inner), folder_(std::move(folder)) {}

 protected:
  CaptureResult DoCapture(double timeout_s) override {
    CaptureResult shot = inner_.Capture(timeout_s);
    if (shot.status.IsOk()) {
      SaveImageFile((folder_ / fmt::format("frame_{:04d}.png", count_++)).string(), ImageToMat(shot.image));
    }
    return shot;
  }
  CameraCalibration DoCalibration() const override { return inner_.Calibration(); }

 private:
  Camera& inner_;
  std::filesystem::path folder_;
  int count_ = 0;
};

// The procedure needs nothing but the interfaces: the images the simulated rig gave, replayed by the replay
// camera on the reference kinematic arm and static laser, make the same capture.
TEST(CaptureProcedure, RunsUnchangedOnTheReferenceBackends) {
  namespace fs = std::filesystem;
  SceneOptions scene;
  RenderScene render = MakeWorkcellRenderScene(scene);
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(-0.53, 0.03, 0.035);
  render.meshes.push_back(ObjectRenderMesh(block, X_WO));
  ManualClock clock;
  SimRig rig(std::make_shared<const Renderer>(std::move(render)), PerfectRig(), clock);

  ViewpointCalibration cal = TrueViewCalibration(rig);
  cal.laser = LaserPlaneCalibration{};
  cal.laser->X_WP = VerticalPlaneFrame(-0.545);
  TsaiCamera laser_camera = rig.Camera().Model();
  laser_camera.SetPoseInWorld(cal.laser->X_WP.inverse() * LaserScanView(-0.545, 0.0).X_WC);
  cal.laser->camera_P = laser_camera;
  cal.X_WL_calibration = LaserPlanePose(-0.545, 0.0);

  // Per process: two builds' suites (Release, ASan) may run on one machine at once.
  const fs::path folder = fs::temp_directory_path() / ("grasp_capture_procedure_replay." + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  RecordingCamera recorder(rig.Camera(), folder);
  const ModelOptions model;
  const Capture simulated = RunCapture(rig.Arm(), recorder, &rig.Laser(), cal, rig.X_WB(), rig.X_FC(), {}, model);
  ASSERT_EQ(simulated.views.size(), 9u);
  ASSERT_TRUE(simulated.laser.has_value());

  ManualClock replay_clock;
  KinematicArm arm(KinematicArmOptions{}, replay_clock);
  ReplayCameraOptions replay;
  replay.folder = folder;
  replay.frame_rate_hz = 60.0;
  ReplayCamera camera(replay, replay_clock);
  StaticLaser laser(StaticLaserOptions{rig.X_FL(), false});
  const Capture replayed = RunCapture(arm, camera, &laser, cal, rig.X_WB(), rig.X_FC(), {}, model);
  ASSERT_EQ(replayed.views.size(), simulated.views.size());
  for (std::size_t i = 0; i < replayed.views.size(); ++i) {
    EXPECT_EQ(replayed.views[i].name, simulated.views[i].name);
    EXPECT_EQ(replayed.views[i].image.data, simulated.views[i].image.data) << replayed.views[i].name;
  }
  ASSERT_TRUE(replayed.laser.has_value());
  ASSERT_EQ(replayed.laser->frames.size(), simulated.laser->frames.size());
  for (std::size_t k = 0; k < replayed.laser->frames.size(); ++k) {
    EXPECT_TRUE(replayed.laser->frames[k].displacement_W.isApprox(simulated.laser->frames[k].displacement_W, 1e-12));
  }
  EXPECT_EQ(camera.NextIndex(), camera.Files().size());  // every recorded image was asked for, in order
  EXPECT_FALSE(laser.IsOn());
  fs::remove_all(folder);
}

}  // namespace
}  // namespace grasp

// Target detection (thesis §7.6.1–7.6.2) on rendered pose images: a card
// carrying four ring targets held at the pose position in front of
// SimPoseCamera() (648 × 488, f = 25 mm, 0.60 m: a 12 mm target is ≈ 68 px
// across), tilted 0 … 75° about axes at many image angles, with the
// simulator's pixel noise. The readability table of
// docs/evaluation-detection.md is printed by ReadabilityFallsOffPastSixtyDegrees.
//
// GRASP_DETECT_DUMP=/some/dir writes the images, masks and overlays as PNGs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/block_pose_image.hpp"
#include "grasp/core/mesh.hpp"
#include "grasp/core/random.hpp"
#include "grasp/core/ring_targets.hpp"
#include "grasp/evaluation/target_detection.hpp"
#include "grasp/render/renderer.hpp"
#include "grasp/sim/render_scene_builder.hpp"
#include "grasp/sim/sim_devices.hpp"
#include "grasp/sim/views.hpp"

namespace grasp {
namespace {

constexpr double kTargetRadiusM = 0.006;
constexpr double kSpacingM = 0.022;  // between target centres on the card

using testing::kBlockTargetPaint;

TsaiCamera PoseCamera() { return testing::PoseStationCamera(); }

double ExpectedDiameterPx(const TsaiCamera& camera) {
  return testing::PoseImageTargetDiameterPx(camera, kTargetRadiusM);
}

/// A 70 × 70 × 2 mm card with four targets (a 2 × 2 grid, kSpacingM apart) on its +z face, the first id `first_id`.
RenderMesh Card(int first_id) {
  RenderMesh card;
  card.name = "card";
  card.mesh_M =
      MakeBoxMesh(Eigen::AlignedBox3d(Eigen::Vector3d(-0.035, -0.035, -0.002), Eigen::Vector3d(0.035, 0.035, 0.0)));
  card.albedo = WorkcellLook{}.object_albedo;
  int k = 0;
  for (const double y : {-0.5, 0.5}) {
    for (const double x : {-0.5, 0.5}) {
      RingTarget t;
      t.centre_M = Eigen::Vector3d(x * kSpacingM, y * kSpacingM, 0.0);
      t.normal_M = Eigen::Vector3d::UnitZ();
      t.outer_radius_m = kTargetRadiusM;
      t.rings = 5;
      t.id = 16 + (first_id - 16 + k++) % 16;
      t.colour = kBlockTargetPaint;
      card.targets.push_back(t);
    }
  }
  return card;
}

/// The card's pose: facing the camera at the pose position, spun by `spin` about its normal, then tilted by `tilt`
/// about the axis at `axis_angle` from the image's x axis.
Eigen::Isometry3d CardPose(const TsaiCamera& camera, double tilt, double axis_angle, double spin) {
  const Eigen::Isometry3d X_WC = camera.X_WC();
  const Eigen::Matrix3d R_WC = X_WC.linear();
  // Frame F: x_F = x_C, y_F = −y_C, z_F = −z_C (towards the camera).
  Eigen::Matrix3d R_WF;
  R_WF.col(0) = R_WC.col(0);
  R_WF.col(1) = -R_WC.col(1);
  R_WF.col(2) = -R_WC.col(2);
  const Eigen::Vector3d axis_W = std::cos(axis_angle) * R_WC.col(0) + std::sin(axis_angle) * R_WC.col(1);
  Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
  X_WM.linear() = Eigen::AngleAxisd(tilt, axis_W).toRotationMatrix() * R_WF *
                  Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WM.translation() = PoseStationModel{}.pose_position_W;
  return X_WM;
}

cv::Mat ToBgr(const Image& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

struct Truth {
  int id = 0;
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
};

/// The targets' projected true centres (all four face the camera for tilts < 90°).
std::vector<Truth> TrueTargets(const TsaiCamera& camera, const RenderMesh& card) {
  std::vector<Truth> truth;
  for (const RingTarget& t : card.targets) {
    const std::optional<Eigen::Vector2d> px = camera.Project(card.X_WM * t.centre_M);
    if (px) truth.push_back({t.id, *px});
  }
  return truth;
}

/// The detection nearest a true centre, within a third of the target's frontal radius · 2, or nullptr.
const DetectedTarget* Nearest(const TargetDetection& found, const Eigen::Vector2d& centre_px, double radius_px) {
  const DetectedTarget* best = nullptr;
  double best_d = radius_px;
  for (const DetectedTarget& t : found.targets) {
    const double d = (t.centroid_px - centre_px).norm();
    if (d < best_d) {
      best_d = d;
      best = &t;
    }
  }
  return best;
}

void Dump(const std::string& name, const cv::Mat& bgr, const TargetDetection& found) {
  const char* dir = std::getenv("GRASP_DETECT_DUMP");
  if (dir == nullptr) return;
  cv::imwrite(std::string(dir) + "/" + name + "_image.png", bgr);
  cv::imwrite(std::string(dir) + "/" + name + "_mask.png", found.mask);
  cv::Mat overlay = bgr.clone();
  for (const DetectedTarget& t : found.targets) {
    cv::rectangle(overlay, t.box, cv::Scalar(0, 255, 0), 1);
    cv::circle(
        overlay,
        cv::Point(static_cast<int>(std::lround(t.centroid_px.x())), static_cast<int>(std::lround(t.centroid_px.y()))),
        2, cv::Scalar(255, 255, 0), -1);
    cv::putText(overlay, std::to_string(t.id), t.box.tl() + cv::Point(0, -3), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(0, 255, 0), 1);
  }
  for (const RejectedBlob& r : found.rejected) {
    if (r.boundary_px >= 20) cv::rectangle(overlay, r.box, cv::Scalar(0, 0, 255), 1);
  }
  cv::imwrite(std::string(dir) + "/" + name + "_overlay.png", overlay);
}

struct Tally {
  int visible = 0;
  int found = 0;
  int correct = 0;
  double max_centroid_error_px = 0.0;
  double sum_centroid_error_px = 0.0;
  double sum_boundary_px = 0.0;
  std::map<std::string, int> missed;  ///< the nearest rejected blob's reason for each target not found
};

/// Renders `rotations` tilt axes (and spins) at `tilt_deg` with the simulator's pixel noise and tallies the targets.
Tally RunTilt(const TsaiCamera& camera, const TargetDetectionOptions& options, double tilt_deg, int rotations, Rng& rng,
              int& next_id) {
  Tally tally;
  RenderOptions render;
  render.pixel_noise_stddev = kSimPixelNoiseStddev;
  const std::vector<PointLight> lights = SimPoseCameraLights(camera);
  const double diameter = ExpectedDiameterPx(camera);
  for (int k = 0; k < rotations; ++k) {
    const double axis_angle = std::numbers::pi * (k + 0.37) / rotations;  // axes over 180°
    const double spin = 2.0 * std::numbers::pi * ((k * 7) % rotations + 0.5) / rotations;
    RenderMesh card = Card(next_id);
    next_id = 16 + (next_id - 16 + 4) % 16;
    card.X_WM = CardPose(camera, tilt_deg * std::numbers::pi / 180.0, axis_angle, spin);
    // The ids change with every image, so every image has its own (tiny) scene.
    RenderScene scene;
    scene.meshes.push_back(card);
    const Renderer renderer(std::move(scene));
    const cv::Mat bgr = ToBgr(renderer.Render(camera, lights, nullptr, render, &rng));
    const TargetDetection found = DetectTargets(bgr, options);
    if (k == 0) Dump("tilt" + std::to_string(static_cast<int>(tilt_deg)), bgr, found);
    for (const Truth& truth : TrueTargets(camera, card)) {
      ++tally.visible;
      const DetectedTarget* t = Nearest(found, truth.centre_px, diameter / 3.0);
      if (t == nullptr) {
        const RejectedBlob* nearest = nullptr;
        for (const RejectedBlob& r : found.rejected) {
          if (nearest == nullptr ||
              (r.centroid_px - truth.centre_px).norm() < (nearest->centroid_px - truth.centre_px).norm()) {
            nearest = &r;
          }
        }
        ++tally.missed[nearest != nullptr ? BlobRejectionName(nearest->reason) : "no_blob"];
        continue;
      }
      ++tally.found;
      if (t->id == truth.id) ++tally.correct;
      const double e = (t->centroid_px - truth.centre_px).norm();
      tally.max_centroid_error_px = std::max(tally.max_centroid_error_px, e);
      tally.sum_centroid_error_px += e;
      tally.sum_boundary_px += t->boundary_px;
    }
  }
  return tally;
}

TEST(TargetDetectionSim, ExpectedDiameterIsSixtyEightPixels) {
  EXPECT_NEAR(ExpectedDiameterPx(PoseCamera()), 67.6, 0.5);
}

TEST(TargetDetectionSim, ReadabilityFallsOffPastSixtyDegrees) {
  const TsaiCamera camera = PoseCamera();
  TargetDetectionOptions options = ScaledTargetFilter({}, ExpectedDiameterPx(camera));
  EXPECT_EQ(options.morphology_size_px, 1);
  // GRASP_DETECT_MORPH=3 measures the thesis's 3 × 3 element at our scale (docs/evaluation-detection.md).
  if (const char* m = std::getenv("GRASP_DETECT_MORPH")) options.morphology_size_px = std::atoi(m);
  Rng rng(20121);
  int next_id = 16;
  int visible_to_60 = 0, correct_to_60 = 0;
  double centroid_max_to_60 = 0.0;
  std::printf("limits: boundary %.1f ... %.1f px, extent %.1f px, element %d\n", options.min_boundary_px,
              options.max_boundary_px, options.min_extent_px, options.morphology_size_px);
  std::printf("tilt_deg visible found%% correct%% centroid_err_mean_px centroid_err_max_px boundary_mean_px\n");
  for (const double tilt : {0.0, 10.0, 20.0, 30.0, 40.0, 45.0, 50.0, 55.0, 60.0, 65.0, 70.0, 75.0}) {
    const Tally t = RunTilt(camera, options, tilt, 12, rng, next_id);
    std::printf("%5.0f %4d %6.1f %6.1f %6.2f %6.2f %6.1f\n", tilt, t.visible, 100.0 * t.found / t.visible,
                100.0 * t.correct / t.visible, t.found > 0 ? t.sum_centroid_error_px / t.found : 0.0,
                t.max_centroid_error_px, t.found > 0 ? t.sum_boundary_px / t.found : 0.0);
    for (const auto& [reason, n] : t.missed) std::printf("      missed: %s %d\n", reason.c_str(), n);
    if (tilt <= 60.0) {
      visible_to_60 += t.visible;
      correct_to_60 += t.correct;
      centroid_max_to_60 = std::max(centroid_max_to_60, t.max_centroid_error_px);
    }
  }
  ASSERT_GT(visible_to_60, 0);
  // 432 targets: two misses would already fail.
  EXPECT_GE(static_cast<double>(correct_to_60) / visible_to_60, 0.995) << correct_to_60 << " / " << visible_to_60;
  // The filled boundary's centroid against the projected true centre (perspective moves the ellipse's centre off the
  // projected centre by a fraction of a pixel at these sizes).
  EXPECT_LT(centroid_max_to_60, 0.5);
}

TEST(TargetDetectionSim, BlockPoseImageShowsItsSevenTargets) {
  const testing::BlockPoseImage image = testing::RenderBlockPoseImage();
  const TargetDetection found = DetectTargets(image.bgr, ScaledTargetFilter({}, ExpectedDiameterPx(image.camera)));
  Dump("block", image.bgr, found);
  // The visible targets: facing the camera, centre in the image.
  const Eigen::Vector3d eye = image.camera.X_WC().translation();
  int visible = 0;
  for (const RingTargetSpec& spec : ThesisBlockTargets()) {
    const Eigen::Vector3d p_W = image.X_WO * spec.centre_O;
    const Eigen::Vector3d n_W = image.X_WO.linear() * spec.normal_O;
    const double facing = n_W.dot((eye - p_W).normalized());
    if (facing <= 0.0) continue;
    const std::optional<Eigen::Vector2d> px = image.camera.Project(p_W);
    ASSERT_TRUE(px.has_value());
    ++visible;
    const DetectedTarget* t = Nearest(found, *px, ExpectedDiameterPx(image.camera) / 3.0);
    ASSERT_NE(t, nullptr) << "id " << spec.id << " at " << px->transpose() << ", "
                          << std::acos(facing) * 180.0 / std::numbers::pi << " deg off";
    EXPECT_EQ(t->id, spec.id);
    EXPECT_LT((t->centroid_px - *px).norm(), 0.5) << "id " << spec.id;
  }
  EXPECT_EQ(visible, 7);
  EXPECT_EQ(found.targets.size(), 7U);  // nothing else reads as a target
}

}  // namespace
}  // namespace grasp

#pragma once
// The repeatability block (thesis §7.3, §8.2) carrying its ring targets
// (ThesisBlockTargets(): ids 16 … 29) at the pose position, rendered through
// the pose camera (SimPoseCamera() at PoseCameraPose(), 648 × 488, f = 25 mm,
// 0.60 m) under its two halogen lights with the simulator's pixel noise: the
// pose image of test_evaluation_sim and bench_evaluation. The block is turned
// so that its top face (five targets) faces the camera 40° off and its +x end
// face (two targets) 50° off.
//
// The targets carry the simulator's kThesisTargetPaint, not the renderer's
// default decal red: that one renders at S ≈ 0.94 under the warm halogens,
// outside both thesis threshold sets (docs/evaluation-detection.md, "Paint").
#include <Eigen/Geometry>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>
#include <vector>

#include "grasp/core/random.hpp"
#include "grasp/core/ring_targets.hpp"
#include "grasp/render/renderer.hpp"
#include "grasp/sim/render_scene_builder.hpp"
#include "grasp/sim/sim_devices.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/sim/views.hpp"

namespace grasp::testing {

/// The block's paint (grasp/sim/render_scene_builder.hpp): its union of Tables 7-2 and 7-3 covers every V from 25
/// (a target tilted 75°) up.
inline const Rgb kBlockTargetPaint = kThesisTargetPaint;

/// The pose camera at its station.
inline TsaiCamera PoseStationCamera() {
  TsaiCamera camera = SimPoseCamera();
  camera.SetPoseInWorld(PoseCameraPose());
  return camera;
}

/// A target of `radius_m` seen face-on from the pose camera's 0.60 m: 2 R f / d. [px]
inline double PoseImageTargetDiameterPx(const TsaiCamera& camera, double radius_m = 0.006) {
  return 2.0 * radius_m * camera.FocalLengthYPx() / PoseStationModel{}.pose_camera_distance_m;
}

struct BlockPoseImage {
  cv::Mat bgr;
  TsaiCamera camera;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
};

/// X_WO of the block as the overview describes, its centre at the pose position.
inline Eigen::Isometry3d BlockPoseAtStation() {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  // Rx(90°) turns z_o to −y_w (towards the camera); Rz(−40°) then turns the +x end face towards it too.
  X_WO.linear() = (Eigen::AngleAxisd(-40.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(std::numbers::pi / 2.0, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  X_WO.translation() = PoseStationModel{}.pose_position_W - X_WO.linear() * ThesisBlockCentre();
  return X_WO;
}

inline BlockPoseImage RenderBlockPoseImage(std::uint64_t seed = 11) {
  BlockPoseImage out;
  out.camera = PoseStationCamera();
  out.X_WO = BlockPoseAtStation();
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  RenderMesh mesh = ObjectRenderMesh(block, out.X_WO);
  RenderScene scene;
  scene.meshes.push_back(std::move(mesh));
  const Renderer renderer(std::move(scene));
  RenderOptions options;
  options.pixel_noise_stddev = kSimPixelNoiseStddev;
  Rng rng(seed);
  const Image image = renderer.Render(out.camera, SimPoseCameraLights(out.camera), nullptr, options, &rng);
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::cvtColor(rgb, out.bgr, cv::COLOR_RGB2BGR);
  return out;
}

}  // namespace grasp::testing

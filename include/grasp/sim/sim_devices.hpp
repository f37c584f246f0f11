#pragma once
// The simulated workcell's camera and line laser behind the hardware
// interfaces (grasp/hardware/camera.hpp, laser.hpp), so the code that drives
// a real robot drives the simulator unchanged (ARCHITECTURE §5–6).
//
// SimCamera renders the scene (grasp/render/renderer.hpp) through its Tsai
// model at the pose it was last given — the eye-in-hand camera of §3.1 with
// the red LED ring light at the lens (RingLight, moving with the camera), or
// the pose camera with its two halogen lights (explicit lights). Frames come
// at the Dragonfly2's 60 frames/s (§3.1): a Capture waits on the Clock for
// the next frame boundary after the previous frame and stamps the image with
// it; a boundary farther away than the timeout is a kTimeout status. Pixel
// noise (RenderOptions::pixel_noise_stddev) is drawn from the camera's own
// Rng(noise_seed), one frame after another: the same seed gives the same
// image sequence.
//
// SimLaser is the 5 mW line laser of §3.1 fixed to the flange at X_FL (4-4):
// on/off, its plane pose, and — for the renderer — the light sheet in the
// world for the flange pose it was last given, with a seeded per-frame jitter
// of the plane along its normal (laser noise, ARCHITECTURE §6). A SimCamera
// given a laser (SetLaser) draws its stripe while the laser is on: red on the
// black cloth, breaking behind occluders (Figure 5-10).
//
// Noise defaults (ours; the thesis measured only their effect, Tables 9-1 …
// 9-3): pixel noise 2 grey levels, laser plane jitter 0.2 mm, line width 1 mm.
//
//   auto renderer = std::make_shared<grasp::Renderer>(scene);
//   grasp::SimCamera camera(renderer, {.camera = model}, clock);
//   camera.SetPose(grasp::SlantedCameraPose(1, centre));
//   grasp::CaptureResult shot = camera.Capture();
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "grasp/camera/tsai_camera.hpp"
#include "grasp/core/random.hpp"
#include "grasp/hardware/camera.hpp"
#include "grasp/hardware/clock.hpp"
#include "grasp/hardware/laser.hpp"
#include "grasp/render/renderer.hpp"

namespace grasp {

/// Default pixel noise of the simulated cameras (ours). [grey levels]
inline constexpr double kSimPixelNoiseStddev = 2.0;
/// Default per-frame jitter of the simulated laser plane (ours). [m]
inline constexpr double kSimLaserJitterStddevM = 0.0002;

struct SimCameraOptions {
  /// Intrinsics and initial pose (grasp/sim/views.hpp: SimEyeInHandCamera, SimPoseCamera).
  TsaiCamera camera;
  /// Lights fixed in the world; empty = a RingLight at the camera, moving with it (§3.1).
  std::vector<PointLight> lights;
  /// Shading, supersampling and noise; pixel_noise_stddev defaults to kSimPixelNoiseStddev.
  RenderOptions render = [] {
    RenderOptions options;
    options.pixel_noise_stddev = kSimPixelNoiseStddev;
    return options;
  }();
  /// Time between frames (Dragonfly2: 60 frames/s, §3.1). [s]
  double frame_period_s = 1.0 / 60.0;
  /// Where this camera's calibration is stored (empty: not calibrated).
  CameraCalibration calibration;
  /// Seed of the pixel noise.
  std::uint64_t noise_seed = 1;
  /// While the laser is on, render with no lights but the laser (the scan images of §5.3.2: the ring
  /// light off, so the red stripe is all a red threshold sees).
  bool lights_off_while_laser_on = true;
};

struct SimLaserOptions {
  /// X_FL: the laser frame in the flange (4-4: the sim_laser backend sets LaserInFlange(cell.mounts)).
  Eigen::Isometry3d X_FL = Eigen::Isometry3d::Identity();
  /// Fan, width, colour, intensity of the light; its X_WL and offset_m are set per frame.
  LaserSheet sheet;
  /// Standard deviation of the per-frame shift of the plane along its normal, ≥ 0. [m]
  double jitter_stddev_m = kSimLaserJitterStddevM;
  /// Seed of the jitter.
  std::uint64_t jitter_seed = 1;
};

class SimLaser final : public Laser {
 public:
  /// Throws InvalidArgumentError for a non-rigid X_FL, a bad sheet or a negative jitter.
  explicit SimLaser(SimLaserOptions options);
  /// Where the flange is (the arm moves it).
  void SetFlangePose(const Eigen::Isometry3d& X_WF);
  /// Sets the flange pose so that the laser frame is at X_WL (X_WF = X_WL X_FL⁻¹).
  void SetPlaneInWorld(const Eigen::Isometry3d& X_WL);
  /// The laser frame in the world, X_WF X_FL.
  [[nodiscard]] Eigen::Isometry3d PlaneInWorld() const;
  /// The light of the next frame (a new jitter draw), or nullopt while the laser is off.
  std::optional<LaserSheet> NextFrameSheet();

 protected:
  Status DoSetOn(bool on) override;
  bool DoIsOn() const override { return on_; }
  Eigen::Isometry3d DoPlanePose() const override { return options_.X_FL; }

 private:
  SimLaserOptions options_;
  Eigen::Isometry3d X_WF_ = Eigen::Isometry3d::Identity();
  bool on_ = false;
  Rng jitter_rng_;
};

class SimCamera final : public Camera {
 public:
  /// Throws InvalidArgumentError for a null renderer, a bad camera model, bad
  /// render options or a non-positive frame period.
  SimCamera(std::shared_ptr<const Renderer> renderer, SimCameraOptions options, Clock& clock);
  /// Moves the camera (X_WC); the intrinsics stay.
  void SetPose(const Eigen::Isometry3d& X_WC);
  /// What the camera sees from now on (another scene: the object, or the calibration card). Throws
  /// InvalidArgumentError for a null renderer.
  void SetRenderer(std::shared_ptr<const Renderer> renderer);
  /// The camera model the images are rendered through (the simulator's truth).
  [[nodiscard]] const TsaiCamera& Model() const { return options_.camera; }
  /// The laser whose stripe the images show while it is on; nullptr for none. Not owned: it must outlive the camera's
  /// captures.
  void SetLaser(SimLaser* laser) { laser_ = laser; }

 protected:
  CaptureResult DoCapture(double timeout_s) override;
  CameraCalibration DoCalibration() const override { return options_.calibration; }

 private:
  std::shared_ptr<const Renderer> renderer_;
  SimCameraOptions options_;
  Clock& clock_;
  SimLaser* laser_ = nullptr;
  Rng noise_rng_;
  bool has_previous_ = false;
  double previous_stamp_s_ = 0.0;
};

}  // namespace grasp

#include "grasp/sim/sim_devices.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"

namespace grasp {
SimLaser::SimLaser(SimLaserOptions options) : options_(std::move(options)), jitter_rng_(options_.jitter_seed) {
  CheckRigidTransform(options_.X_FL, "SimLaserOptions.X_FL");
  ValidateLaserSheet(options_.sheet);
  if (!(options_.jitter_stddev_m >= 0.0 && std::isfinite(options_.jitter_stddev_m))) {
    throw InvalidArgumentError(
        fmt::format("SimLaserOptions.jitter_stddev_m = {}; must be finite and >= 0", options_.jitter_stddev_m));
  }
}

void SimLaser::SetFlangePose(const Eigen::Isometry3d& X_WF) {
  CheckRigidTransform(X_WF, "SimLaser flange pose X_WF");
  X_WF_ = X_WF;
}

void SimLaser::SetPlaneInWorld(const Eigen::Isometry3d& X_WL) {
  CheckRigidTransform(X_WL, "SimLaser plane pose X_WL");
  X_WF_ = X_WL * options_.X_FL.inverse();
}

Eigen::Isometry3d SimLaser::PlaneInWorld() const { return X_WF_ * options_.X_FL; }

std::optional<LaserSheet> SimLaser::NextFrameSheet() {
  if (!on_) return std::nullopt;
  LaserSheet sheet = options_.sheet;
  sheet.X_WL = PlaneInWorld();
  sheet.offset_m = options_.jitter_stddev_m > 0.0 ? jitter_rng_.Normal(0.0, options_.jitter_stddev_m) : 0.0;
  return sheet;
}

Status SimLaser::DoSetOn(bool on) {
  on_ = on;
  return Status::Ok();
}

SimCamera::SimCamera(std::shared_ptr<const Renderer> renderer, SimCameraOptions options, Clock& clock)
    : renderer_(std::move(renderer)), options_(std::move(options)), clock_(clock), noise_rng_(options_.noise_seed) {
  if (renderer_ == nullptr) throw InvalidArgumentError("SimCamera: the renderer is null");
  ValidateTsaiCamera(options_.camera);
  if (options_.camera.sensor.width_px <= 0 || options_.camera.sensor.height_px <= 0) {
    throw InvalidArgumentError(fmt::format("SimCameraOptions.camera.sensor: image size {} x {} px; must be positive",
                                           options_.camera.sensor.width_px, options_.camera.sensor.height_px));
  }
  ValidateRenderOptions(options_.render);
  if (!(options_.frame_period_s > 0.0 && std::isfinite(options_.frame_period_s))) {
    throw InvalidArgumentError(
        fmt::format("SimCameraOptions.frame_period_s = {}; must be finite and > 0", options_.frame_period_s));
  }
}

void SimCamera::SetPose(const Eigen::Isometry3d& X_WC) {
  CheckRigidTransform(X_WC, "SimCamera pose X_WC");
  options_.camera.SetPoseInWorld(X_WC);
}

void SimCamera::SetRenderer(std::shared_ptr<const Renderer> renderer) {
  if (renderer == nullptr) throw InvalidArgumentError("SimCamera::SetRenderer: the renderer is null");
  renderer_ = std::move(renderer);
}

CaptureResult SimCamera::DoCapture(double timeout_s) {
  const double period = options_.frame_period_s;
  const double now = clock_.NowS();
  // The next frame boundary at or after now, and strictly after the previous frame.
  double k = std::ceil(now / period);
  if (has_previous_) k = std::max(k, std::floor(previous_stamp_s_ / period + 0.5) + 1.0);
  const double stamp = k * period;
  if (stamp - now > timeout_s) {
    return {Status::Failure(StatusCode::kTimeout,
                            fmt::format("next frame at {:.4f} s is {:.4f} s away, beyond the {:.4f} s timeout", stamp,
                                        stamp - now, timeout_s)),
            {}};
  }
  clock_.SleepUntil(stamp);
  const std::optional<LaserSheet> sheet = laser_ != nullptr ? laser_->NextFrameSheet() : std::nullopt;
  std::vector<PointLight> lights = options_.lights.empty() ? RingLight(options_.camera) : options_.lights;
  if (sheet && options_.lights_off_while_laser_on) lights.clear();
  CaptureResult result;
  result.image = renderer_->Render(options_.camera, lights, sheet ? &*sheet : nullptr, options_.render,
                                   options_.render.pixel_noise_stddev > 0.0 ? &noise_rng_ : nullptr);
  result.image.stamp_s = stamp;
  has_previous_ = true;
  previous_stamp_s_ = stamp;
  return result;
}

}  // namespace grasp

// Lights, the laser sheet and the render options: presets and validation.
#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>

#include "grasp/core/error.hpp"
#include "grasp/render/renderer.hpp"
#include "render_internal.hpp"

namespace grasp {
namespace {

void CheckIntensity(const Rgb& intensity, const std::string& what) {
  if (!intensity.allFinite() || (intensity.array() < 0.0).any()) {
    throw InvalidArgumentError(fmt::format("{} = ({}, {}, {}): expected finite values >= 0", what, intensity.x(),
                                           intensity.y(), intensity.z()));
  }
}

}  // namespace

std::vector<PointLight> RingLight(const TsaiCamera& camera, const Rgb& intensity, const RingLightOptions& ring) {
  ValidateTsaiCamera(camera);
  CheckIntensity(intensity, "RingLight intensity");
  if (ring.leds < 1) {
    throw InvalidArgumentError(fmt::format("RingLightOptions.leds = {}: expected at least 1", ring.leds));
  }
  if (!(ring.radius_m >= 0.0) || !std::isfinite(ring.radius_m)) {
    throw InvalidArgumentError(
        fmt::format("RingLightOptions.radius_m = {}: expected a finite value >= 0 m", ring.radius_m));
  }
  const Eigen::Isometry3d X_WC = camera.X_WC();
  std::vector<PointLight> lights;
  lights.reserve(static_cast<std::size_t>(ring.leds));
  for (int k = 0; k < ring.leds; ++k) {
    // Half a step off the image axes, so that no LED sits on the camera's x or y axis.
    const double phi = 2.0 * std::numbers::pi * (k + 0.5) / ring.leds;
    const Eigen::Vector3d p_C(ring.radius_m * std::cos(phi), ring.radius_m * std::sin(phi), 0.0);
    lights.push_back({X_WC * p_C, intensity / ring.leds});
  }
  return lights;
}

std::vector<PointLight> PoseCameraLights(const Eigen::Vector3d& top_light_W, const Eigen::Vector3d& bottom_light_W,
                                         const Rgb& intensity) {
  internal::CheckFiniteVector(top_light_W, "PoseCameraLights top_light_W");
  internal::CheckFiniteVector(bottom_light_W, "PoseCameraLights bottom_light_W");
  CheckIntensity(intensity, "PoseCameraLights intensity");
  return {PointLight{top_light_W, intensity}, PointLight{bottom_light_W, intensity}};
}

void ValidateLaserSheet(const LaserSheet& laser) {
  internal::CheckPose(laser.X_WL, "laser.X_WL");
  constexpr double kUnitTolerance = 1e-6;  // typed or computed in double
  if (!laser.direction_L.allFinite() || std::abs(laser.direction_L.norm() - 1.0) > kUnitTolerance ||
      std::abs(laser.direction_L.z()) > kUnitTolerance) {
    throw InvalidArgumentError(
        fmt::format("laser.direction_L = ({}, {}, {}): expected a unit vector in the laser plane (x–y of L, z = 0)",
                    laser.direction_L.x(), laser.direction_L.y(), laser.direction_L.z()));
  }
  if (!(laser.fan_half_angle_rad > 0.0 && laser.fan_half_angle_rad <= 0.5 * std::numbers::pi)) {
    throw InvalidArgumentError(
        fmt::format("laser.fan_half_angle_rad = {}: expected a value in (0, π/2] rad", laser.fan_half_angle_rad));
  }
  if (!(laser.line_width_m > 0.0) || !std::isfinite(laser.line_width_m)) {
    throw InvalidArgumentError(
        fmt::format("laser.line_width_m = {}: expected a finite value > 0 m", laser.line_width_m));
  }
  if (!std::isfinite(laser.offset_m)) {
    throw InvalidArgumentError(fmt::format("laser.offset_m = {}: expected a finite value", laser.offset_m));
  }
  internal::CheckColour(laser.colour, "laser.colour");
  if (!(laser.intensity >= 0.0) || !std::isfinite(laser.intensity)) {
    throw InvalidArgumentError(fmt::format("laser.intensity = {}: expected a finite value >= 0", laser.intensity));
  }
  if (!(laser.albedo_floor >= 0.0 && laser.albedo_floor <= 1.0)) {
    throw InvalidArgumentError(fmt::format("laser.albedo_floor = {}: expected a value in [0, 1]", laser.albedo_floor));
  }
}

void ValidateRenderOptions(const RenderOptions& options) {
  constexpr int kMaxSamplesPerAxis = 16;  // 256 samples per pixel: beyond that the image no longer changes
  if (options.samples_per_axis < 1 || options.samples_per_axis > kMaxSamplesPerAxis) {
    throw InvalidArgumentError(
        fmt::format("options.samples_per_axis = {}: expected 1 to {}", options.samples_per_axis, kMaxSamplesPerAxis));
  }
  if (!(options.ambient >= 0.0) || !std::isfinite(options.ambient)) {
    throw InvalidArgumentError(fmt::format("options.ambient = {}: expected a finite value >= 0", options.ambient));
  }
  if (!(options.interleaved_shadow_radius_m >= 0.0) || !std::isfinite(options.interleaved_shadow_radius_m)) {
    throw InvalidArgumentError(fmt::format("options.interleaved_shadow_radius_m = {}: expected a finite value >= 0 m",
                                           options.interleaved_shadow_radius_m));
  }
  if (!(options.pixel_noise_stddev >= 0.0) || !std::isfinite(options.pixel_noise_stddev)) {
    throw InvalidArgumentError(fmt::format("options.pixel_noise_stddev = {}: expected a finite value >= 0 grey levels",
                                           options.pixel_noise_stddev));
  }
  if (!(options.exposure >= 0.0) || !std::isfinite(options.exposure)) {
    throw InvalidArgumentError(fmt::format("options.exposure = {}: expected a finite value >= 0", options.exposure));
  }
  if (options.threads < 0) {
    throw InvalidArgumentError(
        fmt::format("options.threads = {}: expected >= 0 (0 = hardware concurrency)", options.threads));
  }
}

}  // namespace grasp

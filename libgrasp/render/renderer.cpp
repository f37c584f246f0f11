// The frame driver behind grasp::Renderer (render_engine.hpp; docs/render.md explains the choices and records the
// measured speed): the public functions, rows spread over threads, the n × n samples of each pixel, the laser term,
// pixel noise and quantisation, labels and single rays. Each row is computed by one thread in one piece, so images
// do not depend on the thread count.
#include "grasp/render/renderer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numbers>
#include <string>
#include <thread>
#include <utility>

#include "grasp/core/error.hpp"
#include "render_engine.hpp"
#include "render_internal.hpp"

namespace grasp {
namespace internal {
namespace {

/// SplitMix64 (Steele, Lea, Flood 2014): the per-row noise streams.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t Next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in (0, 1), never 0 (for the logarithm of Box–Muller).
  double Uniform() { return (static_cast<double>(Next() >> 11) + 0.5) * 0x1.0p-53; }
};

/// Runs body(row) for every row on `threads` threads (0 = hardware concurrency). Each row is done by one thread in
/// one piece, so the result does not depend on the number of threads.
template <typename Body>
void ParallelRows(int rows, int threads, const Body& body) {
  int n = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  n = std::min(n, (rows + kRowsPerTask - 1) / kRowsPerTask);
  if (n <= 1) {
    for (int r = 0; r < rows; ++r) body(r);
    return;
  }
  std::atomic<int> next{0};
  const auto worker = [&] {
    for (;;) {
      const int first = next.fetch_add(kRowsPerTask);
      if (first >= rows) return;
      for (int r = first; r < std::min(rows, first + kRowsPerTask); ++r) body(r);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n - 1));
  for (int i = 0; i + 1 < n; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

void CheckCamera(const TsaiCamera& camera) {
  ValidateTsaiCamera(camera);
  if (camera.sensor.width_px <= 0 || camera.sensor.height_px <= 0) {
    throw InvalidArgumentError(
        fmt::format("camera.sensor.width_px × height_px = {} × {}: expected a positive image size to render",
                    camera.sensor.width_px, camera.sensor.height_px));
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// Rows

void RenderEngine::RenderRow(const Frame& frame, int y, std::uint8_t* out) const {
  const RenderOptions& options = *frame.options;
  const int n = frame.samples;
  const double weight = 1.0 / (n * n);
  const double scale = 255.0 * options.exposure;
  std::vector<Rgb> row(static_cast<std::size_t>(frame.width), Rgb::Zero());
  std::array<LaneState, kPacket> lanes;
  std::vector<char> lit(static_cast<std::size_t>(kPacket) * frame.lights.size());
  for (int x0 = 0; x0 < frame.width; x0 += kPacket) {
    const int count = std::min(kPacket, frame.width - x0);
    for (int sy = 0; sy < n; ++sy) {
      for (int sx = 0; sx < n; ++sx) {
        // A regular n × n grid of sample centres inside the pixel [x − ½, x + ½) × [y − ½, y + ½).
        const double ox = (sx + 0.5) * frame.step - 0.5, oy = (sy + 0.5) * frame.step - 0.5;
        ShadePacket(frame, x0, y, count, ox, oy, y + sy * n + sx, lanes, lit.data());
        for (int k = 0; k < count; ++k) {
          const LaneState& lane = lanes[static_cast<std::size_t>(k)];
          Rgb value;
          if (lane.hit.kind == Kind::kNone) {
            value = scene.background;
          } else {
            value = lane.albedo.cwiseProduct(lane.irradiance + Rgb::Constant(options.ambient));
            if (frame.laser.sheet != nullptr) {
              const LaserSheet& sheet = *frame.laser.sheet;
              const double e = LaserIrradiance(frame, lane);
              const Rgb reflect = lane.albedo.cwiseMax(Rgb::Constant(sheet.albedo_floor)).cwiseProduct(sheet.colour);
              if (e * reflect.maxCoeff() * scale > kLaserNegligibleGreyLevels &&
                  !SegmentOccluded(lane.hit.p_W + kShadowBiasM * lane.facing_n_W, frame.laser.emitter_W, lane.hit)) {
                value += e * reflect;
              }
            }
          }
          row[static_cast<std::size_t>(x0 + k)] += weight * value;
        }
      }
    }
  }
  // Quantisation, with the row's own noise stream.
  SplitMix64 noise{frame.noise_seed ^ (0xD1B54A32D192ED03ULL * static_cast<std::uint64_t>(y + 1))};
  double spare = 0.0;
  bool have_spare = false;
  const auto normal = [&] {
    if (have_spare) {
      have_spare = false;
      return spare;
    }
    // Box–Muller, both outputs used.
    const double radius = std::sqrt(-2.0 * std::log(noise.Uniform()));
    const double angle = 2.0 * std::numbers::pi * noise.Uniform();
    spare = radius * std::sin(angle);
    have_spare = true;
    return radius * std::cos(angle);
  };
  const double sigma = options.pixel_noise_stddev;
  for (int x = 0; x < frame.width; ++x) {
    for (int c = 0; c < 3; ++c) {
      double q = scale * row[static_cast<std::size_t>(x)][c];
      if (sigma > 0.0) q += sigma * normal();
      // Round half up; q is clamped first, so the truncation of a non-negative value is the floor.
      out[3 * x + c] = static_cast<std::uint8_t>(std::clamp(q, 0.0, 255.0) + 0.5);
    }
  }
}

void RenderEngine::LabelRow(const CameraRays& rays, int y, int width, std::int32_t* out) const {
  std::array<Eigen::Vector3d, kPacket> D;
  D.fill(Eigen::Vector3d::Zero());  // lanes beyond count stay defined
  std::array<double, kPacket> norms{};
  std::array<SurfaceHit, kPacket> hits;
  for (int x0 = 0; x0 < width; x0 += kPacket) {
    const int count = std::min(kPacket, width - x0);
    for (int k = 0; k < count; ++k) {
      D[static_cast<std::size_t>(k)] = rays.Direction(x0 + k, y);
      norms[static_cast<std::size_t>(k)] = D[static_cast<std::size_t>(k)].norm();
    }
    Trace(rays.origin_W, D.data(), norms.data(), count, hits.data());
    for (int k = 0; k < count; ++k) out[x0 + k] = Label(hits[static_cast<std::size_t>(k)]);
  }
}

}  // namespace internal

using internal::CameraRays;
using internal::Kind;
using internal::LaserFrame;
using internal::SurfaceHit;

struct Renderer::Impl : internal::RenderEngine {
  using RenderEngine::RenderEngine;
};

// ---------------------------------------------------------------------------

Renderer::Renderer(RenderScene scene) : impl_(std::make_unique<Impl>(std::move(scene))) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

const RenderScene& Renderer::Scene() const { return impl_->scene; }

void Renderer::SetMeshPose(std::size_t index, const Eigen::Isometry3d& X_WM) {
  Impl& impl = *impl_;
  if (index >= impl.scene.meshes.size()) {
    throw InvalidArgumentError(
        fmt::format("SetMeshPose: index {} is out of range: the scene has {} meshes", index, impl.scene.meshes.size()));
  }
  internal::CheckPose(X_WM,
                      fmt::format("SetMeshPose X_WM of scene.meshes[{}] '{}'", index, impl.scene.meshes[index].name));
  impl.scene.meshes[index].X_WM = X_WM;
  impl.meshes[index].R_WM = X_WM.linear();
  impl.meshes[index].p_WM = X_WM.translation();
  impl.UpdateMeshBox(index);  // the BVH lives in M: nothing else changes
}

Image Renderer::Render(const TsaiCamera& camera, std::span<const PointLight> lights, const LaserSheet* laser,
                       const RenderOptions& options, Rng* rng) const {
  internal::CheckCamera(camera);
  ValidateRenderOptions(options);
  if (options.pixel_noise_stddev > 0.0 && rng == nullptr) {
    throw InvalidArgumentError(
        fmt::format("options.pixel_noise_stddev = {}: noise needs an Rng (rng is null)", options.pixel_noise_stddev));
  }
  for (std::size_t i = 0; i < lights.size(); ++i) {
    internal::CheckFiniteVector(lights[i].position_W, fmt::format("lights[{}].position_W", i));
    if (!lights[i].intensity.allFinite() || (lights[i].intensity.array() < 0.0).any()) {
      throw InvalidArgumentError(fmt::format("lights[{}].intensity = ({}, {}, {}): expected finite values >= 0", i,
                                             lights[i].intensity.x(), lights[i].intensity.y(),
                                             lights[i].intensity.z()));
    }
  }
  const CameraRays rays(camera);
  internal::Frame frame{&rays,
                        lights,
                        {},
                        &options,
                        options.samples_per_axis,
                        1.0 / options.samples_per_axis,
                        camera.sensor.width_px,
                        camera.sensor.height_px,
                        0};
  if (laser != nullptr) {
    ValidateLaserSheet(*laser);
    LaserFrame& L = frame.laser;
    L.sheet = laser;
    L.emitter_W = laser->X_WL * Eigen::Vector3d(0.0, 0.0, laser->offset_m);
    L.normal_W = laser->X_WL.linear().col(2);
    L.R_LW = laser->X_WL.linear().transpose();
    L.direction_xy = laser->direction_L.head<2>().normalized();
    L.cos_half_angle = std::cos(laser->fan_half_angle_rad);
    const double sigma = laser->line_width_m / (2.0 * std::sqrt(2.0 * std::numbers::ln2));  // FWHM = 2√(2 ln 2) σ
    L.sigma2_m2 = sigma * sigma;
  }
  for (const PointLight& light : lights) frame.light_centroid += light.position_W / static_cast<double>(lights.size());
  for (const PointLight& light : lights) {
    frame.light_rho_m = std::max(frame.light_rho_m, (light.position_W - frame.light_centroid).norm());
  }
  // At most half a packet of lights, so that every light is traced by two lanes of a packet around each lane
  // that borrows it (with more, one lane alone would decide a light for the whole packet).
  frame.interleaved_shadows = options.shadows && options.interleaved_shadow_radius_m > 0.0 && lights.size() >= 2 &&
                              lights.size() <= static_cast<std::size_t>(internal::kPacket / 2) &&
                              frame.light_rho_m <= options.interleaved_shadow_radius_m;
  if (options.pixel_noise_stddev > 0.0) frame.noise_seed = rng->NextU64();  // one draw per frame

  Image image;
  image.width = frame.width;
  image.height = frame.height;
  image.channels = 3;
  image.data.assign(static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height) * 3, 0);
  internal::ParallelRows(frame.height, options.threads, [&](int y) {
    impl_->RenderRow(frame, y,
                     image.data.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(frame.width) * 3);
  });
  return image;
}

std::vector<std::int32_t> Renderer::Labels(const TsaiCamera& camera, int threads) const {
  internal::CheckCamera(camera);
  if (threads < 0) {
    throw InvalidArgumentError(fmt::format("Labels threads = {}: expected >= 0 (0 = hardware concurrency)", threads));
  }
  const CameraRays rays(camera);
  const int width = camera.sensor.width_px, height = camera.sensor.height_px;
  std::vector<std::int32_t> labels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), kLabelNone);
  internal::ParallelRows(height, threads, [&](int y) {
    impl_->LabelRow(rays, y, width, labels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width));
  });
  return labels;
}

std::optional<Renderer::Hit> Renderer::CastRay(const Ray& ray) const {
  if (!ray.origin_W.allFinite() || !ray.direction_W.allFinite() || !(ray.direction_W.norm() > 0.0)) {
    throw InvalidArgumentError(fmt::format(
        "CastRay: ray origin ({}, {}, {}), direction ({}, {}, {}): expected finite values and a non-zero direction",
        ray.origin_W.x(), ray.origin_W.y(), ray.origin_W.z(), ray.direction_W.x(), ray.direction_W.y(),
        ray.direction_W.z()));
  }
  const Eigen::Vector3d D = ray.direction_W.normalized();
  const double norm = 1.0;
  SurfaceHit h;
  impl_->Trace(ray.origin_W, &D, &norm, 1, &h);
  if (h.kind == Kind::kNone) return std::nullopt;
  Hit hit;
  hit.distance_m = h.t;
  hit.p_W = h.p_W;
  hit.normal_W = h.n_W;
  hit.label = impl_->Label(h);
  hit.triangle = h.triangle;
  return hit;
}

}  // namespace grasp

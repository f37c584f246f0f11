// Speed of grasp::Renderer (docs/render.md records the numbers): one 648 × 488 frame of the thesis block on the
// playfield (~100 spherical bumps, §3.1, Figure 3-2) under the ring light, seen by the eye-in-hand camera from a
// slanted viewpoint (§5.2.2), plain, with the laser stripe (§5.3), 2 × 2 supersampled, its labels, the BVH build,
// and a SetMeshPose + render; the ring light's shadows interleaved (the default) and exact (a ray per LED). Times are
// wall-clock (UseRealTime) with the process's CPU time alongside (MeasureProcessCPUTime), because the machine may be
// shared.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "grasp/camera/sensor.hpp"
#include "grasp/core/random.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/render/renderer.hpp"

namespace grasp {
namespace {

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

/// The §5.2.2 slanted view: 0.30 m from the block, 30° off vertical, f = 6 mm, κ1 = 1500 /m² (the Dragonfly2).
TsaiCamera SlantedCamera() {
  TsaiCamera camera = NominalCamera(Dragonfly2Icx424Sensor(), 6e-3);
  camera.kappa1_per_m2 = 1500.0;
  const Eigen::Vector3d target(-0.545, 0.0, 0.02);
  const double a = std::numbers::pi / 6.0;
  const Eigen::Vector3d eye = target + 0.30 * Eigen::Vector3d(0.0, -std::sin(a), std::cos(a));
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() << x, z.cross(x), z;
  X_WC.translation() = eye;
  camera.SetPoseInWorld(X_WC);
  return camera;
}

/// The playfield of grasp::sim's defaults (9 × 12 bumps of 15 mm radius, 40 mm pitch, 6–22 mm proud, ±5 mm jitter).
RenderScene WorkcellScene() {
  RenderScene scene;
  const ObjectModel block = MakeThesisObject(ThesisObject::kRectangularBlock);
  scene.meshes.push_back({"block",
                          block.mesh,
                          Pose({-0.545, 0.0, 0.012}, Eigen::Matrix3d(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()))),
                          {0.7, 0.7, 0.65},
                          {}});
  Rng rng(31);
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 12; ++j) {
      const double protrusion = rng.Uniform(0.006, 0.022);
      scene.spheres.push_back({"bump",
                               {-0.545 - 0.16 + 0.02 + 0.04 * i + rng.Uniform(-0.005, 0.005),
                                -0.22 + 0.02 + 0.04 * j + rng.Uniform(-0.005, 0.005), protrusion - 0.015},
                               0.015,
                               {0.35, 0.35, 0.35}});
    }
  }
  return scene;
}

LaserSheet ScanLaser() {
  // A vertical sheet x_w = −0.55 (§5.3.2: parallel to y_w), fanning downwards from 0.30 m above the table.
  LaserSheet laser;
  Eigen::Matrix3d R;
  R << Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 0, 0);  // x_L down, y_L = y_w
  laser.X_WL = Pose({-0.55, 0.0, 0.30}, R);
  return laser;
}

void BM_RenderFrame(benchmark::State& state) {
  const Renderer renderer(WorkcellScene());
  const TsaiCamera camera = SlantedCamera();
  const std::vector<PointLight> lights = RingLight(camera);
  const LaserSheet laser = ScanLaser();
  RenderOptions options;
  options.samples_per_axis = static_cast<int>(state.range(1));
  options.threads = static_cast<int>(state.range(2));
  const bool with_laser = state.range(0) != 0;
  for (auto _ : state) {
    Image image = renderer.Render(camera, lights, with_laser ? &laser : nullptr, options);
    benchmark::DoNotOptimize(image.data.data());
  }
}
// (laser, samples per axis, threads)
BENCHMARK(BM_RenderFrame)
    ->ArgNames({"laser", "spp_axis", "threads"})
    ->Args({0, 1, 1})
    ->Args({0, 1, 2})
    ->Args({1, 1, 2})
    ->Args({0, 2, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

void BM_RenderFrameExactShadows(benchmark::State& state) {
  // The same frames with a shadow ray per LED and sample (interleaved_shadow_radius_m = 0), today's default before
  // interleaved shadows: the two models side by side in one run.
  const Renderer renderer(WorkcellScene());
  const TsaiCamera camera = SlantedCamera();
  const std::vector<PointLight> lights = RingLight(camera);
  const LaserSheet laser = ScanLaser();
  RenderOptions options;
  options.interleaved_shadow_radius_m = 0.0;
  options.samples_per_axis = static_cast<int>(state.range(1));
  options.threads = static_cast<int>(state.range(2));
  const bool with_laser = state.range(0) != 0;
  for (auto _ : state) {
    Image image = renderer.Render(camera, lights, with_laser ? &laser : nullptr, options);
    benchmark::DoNotOptimize(image.data.data());
  }
}
BENCHMARK(BM_RenderFrameExactShadows)
    ->ArgNames({"laser", "spp_axis", "threads"})
    ->Args({0, 1, 1})
    ->Args({0, 1, 2})
    ->Args({1, 1, 2})
    ->Args({0, 2, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

void BM_RenderNoShadows(benchmark::State& state) {
  const Renderer renderer(WorkcellScene());
  const TsaiCamera camera = SlantedCamera();
  const std::vector<PointLight> lights = RingLight(camera);
  RenderOptions options;
  options.shadows = false;
  options.threads = 2;
  for (auto _ : state) benchmark::DoNotOptimize(renderer.Render(camera, lights, nullptr, options).data.data());
}
BENCHMARK(BM_RenderNoShadows)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_Labels(benchmark::State& state) {
  const Renderer renderer(WorkcellScene());
  const TsaiCamera camera = SlantedCamera();
  for (auto _ : state) benchmark::DoNotOptimize(renderer.Labels(camera, static_cast<int>(state.range(0))).data());
}
BENCHMARK(BM_Labels)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_BuildScene(benchmark::State& state) {
  const RenderScene scene = WorkcellScene();
  for (auto _ : state) {
    Renderer renderer(scene);
    benchmark::DoNotOptimize(&renderer);
  }
}
BENCHMARK(BM_BuildScene)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_SetMeshPoseAndRender(benchmark::State& state) {
  Renderer renderer(WorkcellScene());
  const TsaiCamera camera = SlantedCamera();
  const std::vector<PointLight> lights = RingLight(camera);
  RenderOptions options;
  options.threads = 2;
  double angle = 0.0;
  for (auto _ : state) {
    angle += 0.01;
    renderer.SetMeshPose(
        0, Pose({-0.545, 0.0, 0.012}, Eigen::Matrix3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()))));
    benchmark::DoNotOptimize(renderer.Render(camera, lights, nullptr, options).data.data());
  }
}
BENCHMARK(BM_SetMeshPoseAndRender)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_SetMeshPoseOnly(benchmark::State& state) {
  Renderer renderer(WorkcellScene());
  double angle = 0.0;
  for (auto _ : state) {
    angle += 0.01;
    renderer.SetMeshPose(
        0, Pose({-0.545, 0.0, 0.012}, Eigen::Matrix3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()))));
  }
}
BENCHMARK(BM_SetMeshPoseOnly)->Unit(benchmark::kMicrosecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_PixelRays(benchmark::State& state) {
  // What a per-intrinsics cache of ray directions would save: the Tsai back-projection of every pixel (closed form,
  // 4-22, 4-23, 4-10 … 4-14), here through the public TsaiCamera::PixelRay, which also normalises.
  const TsaiCamera camera = SlantedCamera();
  for (auto _ : state) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int y = 0; y < camera.sensor.height_px; ++y) {
      for (int x = 0; x < camera.sensor.width_px; ++x) sum += camera.PixelRay(Eigen::Vector2d(x, y)).direction_W;
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_PixelRays)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace
}  // namespace grasp

// grasp::camera benchmarks (docs/performance.md): the full-optimisation Tsai
// calibration on 100 points, and projecting 10⁶ points through the model.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "grasp/camera/calibration.hpp"
#include "grasp/camera/tsai_camera.hpp"
#include "grasp/core/random.hpp"

namespace grasp {
namespace {

// The thesis camera (Dragonfly2, 8 mm lens, κ1 = 1500 /m²) 0.4 m from a
// 10 × 10 grid of 16 mm, tilted 35°.
TsaiCamera BenchCamera() {
  TsaiCamera camera = NominalCamera(Dragonfly2Icx424Sensor(), 8e-3);
  camera.kappa1_per_m2 = 1500.0;
  camera.cx_px = 330.2;
  camera.cy_px = 239.7;
  const Eigen::Vector3d target(0.072, 0.072, 0.0);
  const double tilt = 35.0 * M_PI / 180.0;
  const Eigen::Vector3d eye = target + 0.4 * Eigen::Vector3d(std::sin(tilt), 0.0, std::cos(tilt));
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = (Eigen::Vector3d::UnitY().cross(z)).normalized();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = z.cross(x);
  X_WC.linear().col(2) = z;
  X_WC.translation() = eye;
  camera.SetPoseInWorld(X_WC);
  return camera;
}

std::vector<Correspondence> HundredPoints(const TsaiCamera& camera, Rng* rng) {
  std::vector<Correspondence> points;
  for (int r = 0; r < 10; ++r) {
    for (int c = 0; c < 10; ++c) {
      Correspondence p;
      p.p_W = Eigen::Vector3d(0.016 * c, 0.016 * r, 0.0);
      p.pixel = *camera.Project(p.p_W) + Eigen::Vector2d(rng->Normal(0.0, 0.2), rng->Normal(0.0, 0.2));
      points.push_back(p);
    }
  }
  return points;
}

void BM_CalibrateFullOptimisation100Points(benchmark::State& state) {
  const TsaiCamera truth = BenchCamera();
  Rng rng(1);
  const auto points = HundredPoints(truth, &rng);
  CalibrationOptions options;
  options.full_optimisation = true;
  options.distorted_objective = state.range(0) != 0;
  const TsaiCamera initial = NominalCamera(truth.sensor, 6e-3);
  int evaluations = 0;
  for (auto _ : state) {
    const CalibrationResult result = CalibrateCoplanarTsai(points, initial, options);
    evaluations = result.step5.function_evaluations + result.full.function_evaluations;
    benchmark::DoNotOptimize(result.camera.f_m);
  }
  state.counters["residual_evaluations"] = evaluations;
  state.SetLabel(options.distorted_objective ? "distorted objective" : "undistorted objective (Willson)");
}
BENCHMARK(BM_CalibrateFullOptimisation100Points)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_CalibrateTsaiMode100Points(benchmark::State& state) {
  const TsaiCamera truth = BenchCamera();
  Rng rng(1);
  const auto points = HundredPoints(truth, &rng);
  TsaiCamera initial = NominalCamera(truth.sensor, 6e-3);
  for (auto _ : state) {
    benchmark::DoNotOptimize(CalibrateCoplanarTsai(points, initial).camera.f_m);
  }
}
BENCHMARK(BM_CalibrateTsaiMode100Points)->Unit(benchmark::kMillisecond);

Eigen::Matrix3Xd MillionPoints() {
  Rng rng(2);
  Eigen::Matrix3Xd points(3, 1000000);
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    points.col(i) << rng.Uniform(-0.05, 0.2), rng.Uniform(-0.05, 0.2), rng.Uniform(0.0, 0.1);
  }
  return points;
}

void BM_ProjectMillionPoints(benchmark::State& state) {
  const TsaiCamera camera = BenchCamera();
  const Eigen::Matrix3Xd points = MillionPoints();
  for (auto _ : state) {
    const Eigen::Matrix2Xd pixels = camera.ProjectMany(points);
    benchmark::DoNotOptimize(pixels.data());
  }
  state.SetItemsProcessed(state.iterations() * points.cols());
}
BENCHMARK(BM_ProjectMillionPoints)->Unit(benchmark::kMillisecond);

void BM_BackProjectMillionPixelsToTable(benchmark::State& state) {
  const TsaiCamera camera = BenchCamera();
  Rng rng(3);
  std::vector<Eigen::Vector2d> pixels(1000000);
  for (auto& p : pixels) p = Eigen::Vector2d(rng.Uniform(0.0, 647.0), rng.Uniform(0.0, 487.0));
  for (auto _ : state) {
    double sum = 0.0;
    for (const auto& p : pixels) {
      const auto hit = camera.IntersectPixelRayWithPlaneZ(p, 0.0);
      if (hit) sum += hit->x();
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(pixels.size()));
}
BENCHMARK(BM_BackProjectMillionPixelsToTable)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace grasp

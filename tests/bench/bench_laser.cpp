// grasp::carving laser benchmarks (docs/performance.md): a whole laser scan of
// thesis §5.3.2 — 100 frames of 648 × 488 R, G, B (1 mm apart, (5-7)) — through
// stripe extraction, triangulation and the table/convex-assumption selection
// (MeasureLaserScan, over every pixel and over each frame's region around the silhouette model), and the §5.3.4
// cookie cutter on a 1 mm beam model. Wall-clock time with the process's CPU time alongside (the machine may be
// shared).
// The frames are synthetic (no simulator): a Gaussian stripe on a dark noisy
// background, raised where it crosses a 28 mm "object" and broken over a bore.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "carving/laser_scan_geometry.hpp"
#include "grasp/carving/laser_refinement.hpp"
#include "grasp/core/random.hpp"

namespace grasp {
namespace {


LaserScan BenchScan(int frames) {
  LaserScan scan;
  scan.calibration = testing::ScanViewCalibration();
  const TsaiCamera camera = scan.calibration.CameraInWorld();
  Rng rng(5);
  for (int k = 0; k < frames; ++k) {
    LaserFrame frame;
    frame.displacement_W = Eigen::Vector3d(-0.001 * k, 0.0, 0.0);
    Image& image = frame.image;
    image.width = 648;
    image.height = 488;
    image.channels = 3;
    image.data.resize(648U * 488U * 3U);
    for (std::uint8_t& v : image.data) v = static_cast<std::uint8_t>(rng.NextU64() % 6);  // dark noisy cloth
    for (int column = 0; column < 648; ++column) {
      // The stripe's height on the plane: a 28 mm top over |y| < 30 mm, the bore |y| < 15 mm missing, in the
      // middle 50 frames.
      const double y = (column - 324) * 0.0004;
      const bool on_object = k >= 25 && k < 75 && std::abs(y) < 0.03;
      if (on_object && std::abs(y) < 0.015) continue;
      const auto row = camera.Project(Eigen::Vector3d(-0.001 * k * 0.0, y, on_object ? 0.028 : 0.0));
      if (!row) continue;
      for (int r = std::max(0, static_cast<int>(row->y()) - 5); r < std::min(488, static_cast<int>(row->y()) + 6);
           ++r) {
        const double d = (r - row->y()) / 1.2;
        const double red = 600.0 * std::exp(-0.5 * d * d);
        std::uint8_t& R = image.data[(static_cast<std::size_t>(r) * 648U + static_cast<std::size_t>(column)) * 3U];
        R = static_cast<std::uint8_t>(std::min(255.0, R + red));
      }
    }
    scan.frames.push_back(std::move(frame));
  }
  return scan;
}

// range(0) = 0: every pixel of every frame (MeasureLaserScan's default); 1: each frame's region around the silhouette
// model (StripeRegionsOfModel, computed in the loop, with LaserRefinementOptions::region_margin_m = 10 mm), as
// BuildModel reads the scan.
void BM_MeasureLaserScan100Frames(benchmark::State& state) {
  const LaserScan scan = BenchScan(100);
  const BeamModel silhouette =
      MakeBeamModel(Eigen::AlignedBox3d(Eigen::Vector3d(-0.1, -0.035, 0.0), Eigen::Vector3d(0.0, 0.035, 0.045)), 0.001);
  const LaserRefinementOptions options;
  const bool regions = state.range(0) == 1;
  std::size_t points = 0;
  std::size_t object_points = 0;
  std::size_t area = 0;
  for (auto _ : state) {
    std::vector<StripeRegion> region;
    if (regions) {
      region = StripeRegionsOfModel(scan, silhouette, options.region_margin_m, options.selection.table_z_m);
    }
    const LaserMeasurement m = MeasureLaserScan(scan, &silhouette, options, region);
    points = m.points.size();
    object_points = m.object_points;
    area = 0;
    for (std::size_t k = 0; k < scan.frames.size(); ++k) {
      area += regions ? region[k].Area(648, 488) : 648U * 488U;
    }
    benchmark::DoNotOptimize(points);
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["object_points"] = static_cast<double>(object_points);
  state.counters["frames"] = 100;
  state.counters["pixels_read"] = static_cast<double>(area) / (100.0 * 648.0 * 488.0);  // fraction searched
}
BENCHMARK(BM_MeasureLaserScan100Frames)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("model_region")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

void BM_ExtractAndTriangulate100Frames(benchmark::State& state) {
  const LaserScan scan = BenchScan(100);
  for (auto _ : state) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < scan.frames.size(); ++k) {
      const std::vector<StripePeak> peaks = ExtractStripe(scan.frames[k].image);
      if (state.range(0) == 1) {
        n += TriangulateStripe(peaks, scan.calibration, scan.frames[k].displacement_W, static_cast<int>(k)).size();
      } else {
        n += peaks.size();
      }
    }
    benchmark::DoNotOptimize(n);
  }
}
BENCHMARK(BM_ExtractAndTriangulate100Frames)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

void BM_ExtractStripeOneFrame(benchmark::State& state) {
  const LaserScan scan = BenchScan(1);
  for (auto _ : state) benchmark::DoNotOptimize(ExtractStripe(scan.frames[0].image));
}
BENCHMARK(BM_ExtractStripeOneFrame)->Unit(benchmark::kMicrosecond);

void BM_CutWithLaser(benchmark::State& state) {
  const LaserScan scan = BenchScan(100);
  const BeamModel start =
      MakeBeamModel(Eigen::AlignedBox3d(Eigen::Vector3d(-0.1, -0.035, 0.0), Eigen::Vector3d(0.0, 0.035, 0.045)), 0.001);
  const LaserMeasurement m = MeasureLaserScan(scan, &start);
  CookieCutterOptions options;
  options.form = static_cast<CookieCutterForm>(state.range(0));
  for (auto _ : state) {
    state.PauseTiming();
    BeamModel model = start;
    state.ResumeTiming();
    benchmark::DoNotOptimize(CutWithLaser(model, m.points, options));
  }
}
BENCHMARK(BM_CutWithLaser)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace grasp

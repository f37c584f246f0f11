// Speed of the silhouette and visual-hull half of grasp::carving (thesis §5.2.3, §5.2.4): the silhouettes of the
// nine §5.2.2 views (648 × 488 R, G, B; also at twice the size), and carving the beam model with the nine
// silhouettes, stepped (the thesis's b_short steps) and exact, at pitches 0.5, 1 and 2 mm. The scene is the thesis
// block (60 × 40 × 25 mm) projected exactly through the simulated eye-in-hand camera (tests/carving/
// synthetic_views.hpp), drawn light (128) on dark cloth (5) with 2-grey-level noise — no simulator. Times are
// wall-clock (UseRealTime) with the process's CPU time alongside, because the machine may be shared.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "carving/synthetic_views.hpp"
#include "grasp/carving/silhouette.hpp"
#include "grasp/carving/visual_hull.hpp"

namespace grasp {
namespace {

const Eigen::Vector2d kCentre(-0.545, 0.01);

std::vector<testing::OrientedBox> Block() {
  testing::OrientedBox box;
  box.X_WB.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.X_WB.translation() = Eigen::Vector3d(kCentre.x(), kCentre.y(), 0.0125);
  box.half_m = Eigen::Vector3d(0.03, 0.02, 0.0125);
  return {box};
}

struct Scene {
  std::vector<SilhouetteView> views;  // exact masks
  std::vector<Image> images;          // 648 × 488 R, G, B
};

const Scene& TheScene() {
  static const Scene scene = [] {
    Scene s;
    const std::vector<TsaiCamera> cameras = testing::ThesisViewCameras(kCentre);
    cv::RNG rng(3);
    for (std::size_t k = 0; k < cameras.size(); ++k) {
      const cv::Mat mask = testing::BoxesMask(cameras[k], Block());
      s.views.push_back({k == 0 ? "overhead" : "slanted_" + std::to_string(k), mask, cameras[k]});
      cv::Mat grey(mask.size(), CV_16S, cv::Scalar(5));
      grey.setTo(cv::Scalar(128), mask);
      cv::Mat noise(mask.size(), CV_16S);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, 2.0);
      grey += noise;
      cv::Mat grey8, rgb;
      grey.convertTo(grey8, CV_8UC1);
      cv::cvtColor(grey8, rgb, cv::COLOR_GRAY2RGB);
      Image image;
      image.width = rgb.cols;
      image.height = rgb.rows;
      image.channels = 3;
      image.data.assign(rgb.data, rgb.data + rgb.total() * 3);
      s.images.push_back(std::move(image));
    }
    return s;
  }();
  return scene;
}

Image Scaled(const Image& image, int factor) {
  if (factor == 1) return image;
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat big;
  cv::resize(rgb, big, cv::Size(), factor, factor, cv::INTER_LINEAR);
  Image out;
  out.width = big.cols;
  out.height = big.rows;
  out.channels = 3;
  out.data.assign(big.data, big.data + big.total() * 3);
  return out;
}

// Nine silhouettes; range(0) = image scale (1: 648 × 488, 2: 1296 × 976).
void BM_NineSilhouettes(benchmark::State& state) {
  std::vector<Image> images;
  for (const Image& image : TheScene().images) images.push_back(Scaled(image, static_cast<int>(state.range(0))));
  for (auto _ : state) {
    for (const Image& image : images) benchmark::DoNotOptimize(ComputeSilhouette(image).area_px);
  }
}
BENCHMARK(BM_NineSilhouettes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// Starting block + nine views; range(0) = mode (0 stepped, 1 exact), range(1) = pitch in 0.1 mm.
void BM_CarveNineViews(benchmark::State& state) {
  CarveOptions options;
  options.mode = state.range(0) == 0 ? CarveMode::kStepped : CarveMode::kExact;
  options.pitch_m = 1e-4 * static_cast<double>(state.range(1));
  std::size_t beams = 0;
  double volume = 0.0;
  for (auto _ : state) {
    const CarveResult hull = CarveVisualHull(TheScene().views, options);
    beams = hull.model.along_x.beams.size() + hull.model.along_y.beams.size();
    volume = hull.model.Volume();
    benchmark::DoNotOptimize(volume);
  }
  state.counters["beams"] = static_cast<double>(beams);
  state.counters["volume_ratio"] = volume / (0.06 * 0.04 * 0.025);  // the model over the true block
}
BENCHMARK(BM_CarveNineViews)
    ->ArgsProduct({{0, 1}, {5, 10, 20}})
    ->ArgNames({"exact", "pitch_0.1mm"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace
}  // namespace grasp

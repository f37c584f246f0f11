// Speed of grasp::evaluation (docs/evaluation-detection.md records the numbers): target detection (§7.6.1–7.6.2) on
// one rendered 648 × 488 pose image of the repeatability block with seven targets visible
// (tests/evaluation/block_pose_image.hpp), whole and step by step. Issue 11's budget: detection + identification +
// pose ≤ 5 ms, so detection should take ≲ 4 ms. Wall-clock (UseRealTime) with the process's CPU time alongside
// (MeasureProcessCPUTime): the machine may be shared.
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "evaluation/block_pose_image.hpp"
#include "grasp/camera/boundary.hpp"
#include "grasp/evaluation/target_detection.hpp"

namespace grasp {
namespace {

const testing::BlockPoseImage& PoseImage() {
  static const testing::BlockPoseImage image = testing::RenderBlockPoseImage();
  return image;
}

TargetDetectionOptions Options() {
  return ScaledTargetFilter({}, testing::PoseImageTargetDiameterPx(PoseImage().camera));
}

void BM_DetectTargets(benchmark::State& state) {
  const cv::Mat& bgr = PoseImage().bgr;
  const TargetDetectionOptions options = Options();
  std::size_t found = 0;
  for (auto _ : state) {
    const TargetDetection detection = DetectTargets(bgr, options);
    found = detection.targets.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["targets"] = static_cast<double>(found);
}
BENCHMARK(BM_DetectTargets)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

/// The thesis's 3 × 3 open-close kept (ScaledTargetFilter drops it at our scale).
void BM_DetectTargetsWithOpenClose(benchmark::State& state) {
  const cv::Mat& bgr = PoseImage().bgr;
  TargetDetectionOptions options = Options();
  options.morphology_size_px = 3;
  for (auto _ : state) benchmark::DoNotOptimize(DetectTargets(bgr, options));
}
BENCHMARK(BM_DetectTargetsWithOpenClose)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

/// Steps 1–2 alone.
void BM_SegmentTargets(benchmark::State& state) {
  const cv::Mat& bgr = PoseImage().bgr;
  const TargetDetectionOptions options = Options();
  for (auto _ : state) benchmark::DoNotOptimize(SegmentTargets(bgr, options));
}
BENCHMARK(BM_SegmentTargets)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

/// For comparison: OpenCV's full-image float HSV conversion, which SegmentTargets avoids.
void BM_OpenCvFloatHsv(benchmark::State& state) {
  const cv::Mat& bgr = PoseImage().bgr;
  cv::Mat f, hsv;
  for (auto _ : state) {
    bgr.convertTo(f, CV_32F, 1.0 / 255.0);
    cv::cvtColor(f, hsv, cv::COLOR_BGR2HSV);
    benchmark::DoNotOptimize(hsv.data);
  }
}
BENCHMARK(BM_OpenCvFloatHsv)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

/// Step 3 alone, on the mask.
void BM_TraceOuterBoundaries(benchmark::State& state) {
  const cv::Mat mask = SegmentTargets(PoseImage().bgr, Options());
  for (auto _ : state) benchmark::DoNotOptimize(TraceOuterBoundaries(mask, 1));
}
BENCHMARK(BM_TraceOuterBoundaries)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

}  // namespace
}  // namespace grasp

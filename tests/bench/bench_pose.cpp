// Speed of the pose methods of grasp::evaluation (thesis §7.5, §7.7) on one image's worth of matches: the block's
// seven targets of two faces (top and +x end) projected through a camera like the sim pose camera
// (tests/evaluation/pose_synthetic.hpp) with 0.3 px noise. Issue 11's budget is 5 ms for detection, identification
// and pose together, so the pose should take well under 1 ms. Wall-clock (UseRealTime) with CPU time alongside.
#include <benchmark/benchmark.h>

#include <vector>

#include "evaluation/pose_synthetic.hpp"
#include "grasp/evaluation/pose_estimation.hpp"

namespace grasp {
namespace {

struct Scene {
  TsaiCamera camera;
  std::vector<std::vector<PointMatch>> images;  // several poses, cycled, so no one pose is favoured
};

const Scene& TheScene() {
  static const Scene scene = [] {
    Scene s;
    s.camera = testing::PoseTestCamera();
    Rng rng(7);
    for (int i = 0; i < 64; ++i) {
      const Eigen::Isometry3d X_CO = testing::RandomTwoFacePose(s.camera, rng);
      s.images.push_back(*testing::ProjectTargets(s.camera, X_CO, testing::TwoFaceIds(), 0.3, &rng));
    }
    return s;
  }();
  return scene;
}

void BM_EstimatePose(benchmark::State& state) {
  const Scene& scene = TheScene();
  const auto method = static_cast<PoseMethod>(state.range(0));
  std::size_t i = 0;
  for (auto _ : state) {
    const PoseEstimate e = EstimatePose(scene.images[i++ % scene.images.size()], scene.camera, method);
    if (!e.ok()) state.SkipWithError(e.reason.c_str());
    benchmark::DoNotOptimize(e.X_CO);
  }
  state.SetLabel(PoseMethodName(method));
}
BENCHMARK(BM_EstimatePose)
    ->Arg(static_cast<int>(PoseMethod::kPosit))
    ->Arg(static_cast<int>(PoseMethod::kPositRefined))
    ->Arg(static_cast<int>(PoseMethod::kPnpIterative))
    ->Arg(static_cast<int>(PoseMethod::kPnpSqpnp))
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace
}  // namespace grasp

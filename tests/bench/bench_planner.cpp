// Hull + thesis planner at 1k, 2.7k (the thesis's hex-nut model, §6.2), 10k,
// 100k and 1M points: docs/performance.md records the numbers.
//   bench_planner --benchmark_filter=HullAndPlan
#include <fstream>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "bench_common.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/grasp_planner.hpp"

namespace {

// The thesis block or the hex nut, tilted as on the playfield, with ±0.5 mm noise (bench_common.hpp).
const grasp::PointCloud& Cloud(grasp::ThesisObject object, std::size_t n) {
  static std::map<std::pair<int, std::size_t>, grasp::PointCloud> cache;
  auto key = std::make_pair(static_cast<int>(object), n);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  grasp::PointCloud cloud = grasp::bench::TiltedThesisCloud(object, n);
  return cache.emplace(key, std::move(cloud)).first->second;
}

void Run(benchmark::State& state, grasp::ThesisObject object, bool include_hull) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const grasp::PointCloud& cloud = Cloud(object, n);
  const grasp::ConvexHull hull = grasp::ComputeConvexHull(cloud.points);
  std::size_t feasible = 0;
  for (auto _ : state) {
    if (include_hull) {
      const grasp::ConvexHull h = grasp::ComputeConvexHull(cloud.points);
      const grasp::PlanResult r = grasp::PlanGrasps(h);
      feasible = r.feasible;
    } else {
      const grasp::PlanResult r = grasp::PlanGrasps(hull);
      feasible = r.feasible;
    }
    benchmark::DoNotOptimize(feasible);
  }
  state.SetComplexityN(state.range(0));
  state.counters["facets"] = static_cast<double>(hull.facets.size());
  state.counters["feasible"] = static_cast<double>(feasible);
  state.counters["peak_rss_MiB"] = grasp::bench::PeakRssMiB();
}

void BM_HullAndPlan_Block(benchmark::State& s) { Run(s, grasp::ThesisObject::kRectangularBlock, true); }
void BM_Plan_Block(benchmark::State& s) { Run(s, grasp::ThesisObject::kRectangularBlock, false); }
void BM_HullAndPlan_HexNut(benchmark::State& s) { Run(s, grasp::ThesisObject::kHexNut, true); }
void BM_Plan_HexNut(benchmark::State& s) { Run(s, grasp::ThesisObject::kHexNut, false); }

#define GRASP_SIZES ->Arg(1000)->Arg(2700)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMicrosecond)->Complexity(benchmark::oN)
BENCHMARK(BM_HullAndPlan_Block) GRASP_SIZES;
BENCHMARK(BM_Plan_Block) GRASP_SIZES;
BENCHMARK(BM_HullAndPlan_HexNut) GRASP_SIZES;
BENCHMARK(BM_Plan_HexNut) GRASP_SIZES;

}  // namespace

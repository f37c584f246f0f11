// Simulated-workcell benchmarks (docs/performance.md; issue targets: drop and
// settle ≤ 0.5 s wall, one oracle trial ≤ 2 s wall). Each iteration is real
// work: a MuJoCo drop from a new seeded pose until the object is at rest, or a
// whole §8.5.3 trial (drop, oracle cloud, hull, plan, execute, hold).
#include <benchmark/benchmark.h>

#include <cstdint>

#include <filesystem>
#include <string>

#include "grasp/core/random.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/workcell/oracle_cloud.hpp"
#include "grasp/workcell/trial.hpp"

namespace grasp {
namespace {

SceneOptions Scene(bool playfield) {
  SceneOptions scene;
  scene.cell.table.surface = playfield ? TableSurface::kPlayfield : TableSurface::kFlatTable;
  return scene;
}

// Building the MuJoCo model from the generated MJCF (once per world).
void BM_BuildWorld(benchmark::State& state) {
  const SimObject object = MakeSimThesisObject(static_cast<ThesisObject>(state.range(0)));
  for (auto _ : state) {
    PhysicsWorld world(object, Scene(true));
    benchmark::DoNotOptimize(&world);
  }
  state.SetLabel(object.name);
}
BENCHMARK(BM_BuildWorld)->Arg(0)->Arg(4)->Unit(benchmark::kMillisecond);

// One drop by (8-1 … 8-4) and the settle; a new seed each iteration.
void BM_DropAndSettle(benchmark::State& state) {
  const SimObject object = MakeSimThesisObject(static_cast<ThesisObject>(state.range(0)));
  PhysicsWorld world(object, Scene(state.range(1) != 0));
  std::uint64_t seed = 1;
  double sim_time = 0.0;
  for (auto _ : state) {
    Rng rng(seed++);
    const DropResult drop = world.Drop(rng);
    sim_time += drop.sim_time_s;
    benchmark::DoNotOptimize(drop.X_WO);
  }
  state.counters["sim_s"] = benchmark::Counter(sim_time, benchmark::Counter::kAvgIterations);
  state.SetLabel(object.name + (state.range(1) != 0 ? " playfield" : " flat"));
}
BENCHMARK(BM_DropAndSettle)->Args({0, 1})->Args({0, 0})->Args({4, 1})->Unit(benchmark::kMillisecond);

// One oracle trial: drop, oracle cloud, hull, plan, execute (approach, close,
// lift, transit, 2 s hold). The world is reused, as `grasp sim trial` does.
void BM_OracleTrial(benchmark::State& state) {
  const SimObject object = MakeSimThesisObject(static_cast<ThesisObject>(state.range(0)));
  PhysicsWorld world(object, Scene(state.range(1) != 0));
  std::uint64_t seed = 1;
  int held = 0;
  for (auto _ : state) {
    const TrialRecord record = RunTrial(world, object, seed++);
    held += record.held ? 1 : 0;
    benchmark::DoNotOptimize(record.held);
  }
  state.counters["held"] = benchmark::Counter(held, benchmark::Counter::kAvgIterations);
  state.SetLabel(object.name + (state.range(1) != 0 ? " playfield" : " flat"));
}
BENCHMARK(BM_OracleTrial)->Args({0, 1})->Args({0, 0})->Args({4, 0})->Unit(benchmark::kMillisecond)->Iterations(10);

// The contact planner (PlanContactGrasps) on a 10k-point oracle cloud of a
// YCB object resting where seed 1 drops it on the flat table, 100 mm jaws,
// the hull built once outside the loop: range(0) = object (0 hammer, 1 bowl,
// 2 scissors, 3 pear), range(1) = 1: the whole planner (thesis stage first),
// 0: the cloud stage alone. Needs ../shared/objects/ycb beside the checkout.
const char* const kYcbBenchObjects[] = {"hammer", "bowl", "scissors", "pear"};

// The planners' input for one of kYcbBenchObjects: the hull above the 5 mm
// filter and the oracle normals of its points; false (and the state skipped)
// without the YCB folder.
bool YcbBenchHull(benchmark::State& state, const PlannerOptions& options, ConvexHull& hull, Eigen::Matrix3Xd& normals) {
  const std::filesystem::path ycb = std::filesystem::path(GRASP_SOURCE_DIR) / ".." / "shared" / "objects" / "ycb";
  if (!std::filesystem::exists(ycb / "masses.json")) {
    state.SkipWithError("no ../shared/objects/ycb beside the checkout");
    return false;
  }
  const SimObject object = LoadYcbObject(ycb, kYcbBenchObjects[state.range(0)]);
  PhysicsWorld world(object, Scene(false));
  Rng rng(1);
  const DropResult drop = world.Drop(rng);
  OracleCloudOptions cloud_options;
  cloud_options.num_points = 10000;
  const PointCloud cloud = OracleCloud(object, drop.X_WO, cloud_options, rng);
  const std::vector<int> kept = PointsAboveSupport(cloud.points, options);
  hull = ComputeConvexHull(SelectPoints(cloud.points, kept));
  normals = SelectPoints(cloud.normals, kept);
  return true;
}

PlannerOptions WideJaws() {
  PlannerOptions options;
  options.gripper.max_opening_m = 0.10;  // as docs/results.md's YCB runs
  return options;
}

void BM_ContactPlan10k(benchmark::State& state) {
  const PlannerOptions options = WideJaws();
  ConvexHull hull;
  Eigen::Matrix3Xd normals;
  if (!YcbBenchHull(state, options, hull, normals)) return;
  ContactPlannerOptions contact;
  contact.thesis_first = state.range(1) != 0;
  std::size_t grasps = 0;
  std::size_t candidates = 0;
  for (auto _ : state) {
    const PlanResult r = PlanContactGrasps(hull, options, contact, normals);
    grasps += r.grasps.size();
    candidates = r.candidates;
    benchmark::DoNotOptimize(r.feasible);
  }
  state.counters["points"] = static_cast<double>(hull.points.cols());
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["grasps"] = benchmark::Counter(static_cast<double>(grasps), benchmark::Counter::kAvgIterations);
  state.SetLabel(std::string(kYcbBenchObjects[state.range(0)]) +
                 (contact.thesis_first ? " thesis+contact" : " contact stage"));
}
BENCHMARK(BM_ContactPlan10k)->ArgsProduct({{0, 1, 2, 3}, {1, 0}})->Unit(benchmark::kMillisecond);

// The thesis planner on the same hulls, for the ratio.
void BM_ThesisPlan10k(benchmark::State& state) {
  const PlannerOptions options = WideJaws();
  ConvexHull hull;
  Eigen::Matrix3Xd normals;
  if (!YcbBenchHull(state, options, hull, normals)) return;
  for (auto _ : state) benchmark::DoNotOptimize(PlanGrasps(hull, options).feasible);
  state.SetLabel(kYcbBenchObjects[state.range(0)]);
}
BENCHMARK(BM_ThesisPlan10k)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace grasp

// Simulated-workcell benchmarks (docs/performance.md; issue targets: drop and
// settle ≤ 0.5 s wall, one oracle trial ≤ 2 s wall). Each iteration is real
// work: a MuJoCo drop from a new seeded pose until the object is at rest, or a
// whole §8.5.3 trial (drop, oracle cloud, hull, plan, execute, hold).
#include <benchmark/benchmark.h>

#include <cstdint>

#include "grasp/core/thesis_objects.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"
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

}  // namespace
}  // namespace grasp

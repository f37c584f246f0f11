// Hull + thesis planner from a cold start and in the steady state (issue 14):
// what `grasp plan` pays on its one call per process, and what a robot loop
// that embeds the planner pays on every call after the first.
//
//   bench_cold --benchmark_filter='Cold|Warm'
//
// BM_Cold runs this program again, as a new process, once per iteration: the
// child reads the cloud (untimed, as `grasp plan` times only the hull and the
// plan), then times the same work `grasp plan` times — the §6.4.5 height
// filter, the merged hull, PlanGrasps — on its first and only call, with
// the thread's CPU clock (as qconvex reports its "CPU seconds after input") and
// with steady_clock (as `grasp plan` reports it), and prints the seconds. The
// parent reports the CPU seconds as the iteration's time (manual timing: a
// shared machine's other load then counts less), the wall seconds as a
// counter; the process start-up itself is in neither.
// BM_Warm times the same work in a loop in this process.
//
// The clouds are those of bench_planner (the tilted block and the hex nut,
// ±0.5 mm noise, seed 42), written once as binary PLY to a temporary folder.
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "grasp/core/cloud_io.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "grasp/planner/planner_options.hpp"
#include "bench_common.hpp"

extern char** environ;

namespace {

constexpr const char* kChildFlag = "--cold-child";

// What `grasp plan` times (cmd_plan.cpp: timing_s.hull + timing_s.plan), with its default options.
struct Timed {
  double hull_s = 0.0;  // CPU seconds of this thread
  double plan_s = 0.0;
  double wall_s = 0.0;  // both, steady_clock
  std::size_t feasible = 0;
};
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
Timed HullAndPlan(const Eigen::Matrix3Xd& points) {
  const grasp::PlannerOptions options;
  const auto w0 = std::chrono::steady_clock::now();
  const double t0 = ThreadCpuSeconds();
  const std::vector<int> kept = grasp::PointsAboveSupport(points, options);
  const grasp::ConvexHull hull = grasp::ComputeConvexHull(grasp::SelectPoints(points, kept));
  const double t1 = ThreadCpuSeconds();
  const grasp::PlanResult result = grasp::PlanGrasps(hull, options);
  const double t2 = ThreadCpuSeconds();
  const auto w2 = std::chrono::steady_clock::now();
  return {t1 - t0, t2 - t1, std::chrono::duration<double>(w2 - w0).count(), result.feasible};
}

// The child: one cold call, and its minor page faults; prints "hull_s plan_s wall_s feasible faults".
int RunChild(const char* cloud_path) {
  const grasp::PointCloud cloud = grasp::ReadPointCloud(cloud_path);
  rusage before{};
  getrusage(RUSAGE_SELF, &before);
  const Timed t = HullAndPlan(cloud.points);
  rusage after{};
  getrusage(RUSAGE_SELF, &after);
  std::printf("%.9g %.9g %.9g %zu %ld\n", t.hull_s, t.plan_s, t.wall_s, t.feasible,
              after.ru_minflt - before.ru_minflt);
  return 0;
}

const char* kObjects[] = {"block", "hex_nut"};
const grasp::ThesisObject kThesisObjects[] = {grasp::ThesisObject::kRectangularBlock, grasp::ThesisObject::kHexNut};

// The cloud's file, written on first use (binary PLY: reading it is not timed either way).
std::string CloudFile(int object, std::size_t n) {
  static const std::filesystem::path folder = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "bench_cold.XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) std::abort();
    return std::filesystem::path(pattern);
  }();
  const std::filesystem::path path = folder / fmt::format("{}_{}.ply", kObjects[object], n);
  if (!std::filesystem::exists(path)) grasp::WritePointCloud(path, grasp::bench::TiltedThesisCloud(kThesisObjects[object], n), {.binary = true});
  return path.string();
}

std::string SelfPath() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

// Runs the child on `cloud` and parses its line; false (and an error on the state) if it failed.
bool RunCold(benchmark::State& state, const std::string& self, const std::string& cloud, Timed& t, long& faults) {
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) {
    state.SkipWithError("pipe failed");
    return false;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  std::vector<char*> argv = {const_cast<char*>(self.c_str()), const_cast<char*>(kChildFlag),
                             const_cast<char*>(cloud.c_str()), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, self.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fd[1]);
  std::string out;
  char buffer[256];
  for (ssize_t got; (got = read(pipe_fd[0], buffer, sizeof buffer)) > 0;) out.append(buffer, static_cast<std::size_t>(got));
  close(pipe_fd[0]);
  int status = 0;
  if (spawned != 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    state.SkipWithError("the child process failed");
    return false;
  }
  if (std::sscanf(out.c_str(), "%lf %lf %lf %zu %ld", &t.hull_s, &t.plan_s, &t.wall_s, &t.feasible, &faults) != 5) {
    state.SkipWithError(("unexpected child output: " + out).c_str());
    return false;
  }
  return true;
}

void BM_Cold(benchmark::State& state) {
  const int object = static_cast<int>(state.range(0));
  const auto n = static_cast<std::size_t>(state.range(1));
  const std::string cloud = CloudFile(object, n);
  const std::string self = SelfPath();
  double hull_sum = 0.0, plan_sum = 0.0, wall_sum = 0.0, fault_sum = 0.0;
  for (auto _ : state) {
    Timed t;
    long faults = 0;
    if (!RunCold(state, self, cloud, t, faults)) return;
    state.SetIterationTime(t.hull_s + t.plan_s);
    hull_sum += t.hull_s;
    plan_sum += t.plan_s;
    wall_sum += t.wall_s;
    fault_sum += static_cast<double>(faults);
  }
  const double k = static_cast<double>(state.iterations());
  state.counters["hull_ms"] = 1e3 * hull_sum / k;
  state.counters["plan_ms"] = 1e3 * plan_sum / k;
  state.counters["wall_ms"] = 1e3 * wall_sum / k;
  state.counters["page_faults"] = fault_sum / k;
  state.SetLabel(kObjects[object]);
}

void BM_Warm(benchmark::State& state) {
  const int object = static_cast<int>(state.range(0));
  const auto n = static_cast<std::size_t>(state.range(1));
  const grasp::PointCloud cloud = grasp::ReadPointCloud(CloudFile(object, n));
  double hull_sum = 0.0, plan_sum = 0.0;  // CPU
  rusage before{};
  getrusage(RUSAGE_SELF, &before);
  for (auto _ : state) {
    const Timed t = HullAndPlan(cloud.points);
    hull_sum += t.hull_s;
    plan_sum += t.plan_s;
    benchmark::DoNotOptimize(t.feasible);
  }
  rusage after{};
  getrusage(RUSAGE_SELF, &after);
  const double k = static_cast<double>(state.iterations());
  state.counters["hull_ms"] = 1e3 * hull_sum / k;
  state.counters["plan_ms"] = 1e3 * plan_sum / k;
  state.counters["page_faults"] = static_cast<double>(after.ru_minflt - before.ru_minflt) / k;
  state.SetLabel(kObjects[object]);
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (int object : {0, 1}) {
    for (long n : {1000L, 2700L, 10000L, 100000L, 1000000L}) b->Args({object, n});
  }
}

BENCHMARK(BM_Cold)->Apply(Sizes)->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(0.3);
BENCHMARK(BM_Warm)->Apply(Sizes)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], kChildFlag) == 0) return RunChild(argv[2]);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

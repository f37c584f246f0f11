// grasp plan CLOUD [--config FILE.yaml] [--top N] [--output FILE] [--planner thesis|antipodal|flat_face|contact]
// Point cloud → merged convex hull → ranked grasps, as one JSON object (docs/cli.md).
#include <map>
#include <utility>
#include <vector>

#include "cli_common.hpp"
#include "grasp/core/cloud_io.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/planner/grasp_planner.hpp"

namespace grasp::cli {
namespace {

struct PlanArgs {
  std::string cloud;
  std::string config;
  std::string output;
  std::string planner = "thesis";
  int top = 5;
  bool print_config = false;
};

int RunPlan(const PlanArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  if (args.cloud.empty() && !args.print_config) {
    throw InvalidArgumentError("plan: CLOUD is required: a .ply, .pcd or .xyz file (see --help)");
  }
  OutputFiles outputs;
  outputs.AddInput(args.cloud);
  outputs.AddInput(args.config);
  const std::string output = outputs.Add(args.output, "--output").string();
  PlanningConfig config = LoadPlanningConfig(args.config);
  if (args.print_config) {
    WriteOutput(output, PlanningConfigYaml(config));
    outputs.Commit();
    return kExitOk;
  }
  config.planner.max_grasps = args.top;
  double hull_s = 0.0;
  const PlanningHull planning = [&] {
    // The cloud is not needed once the hull is built, so its points are
    // moved in: filtered in place, they become the hull's points (one 24 MB
    // buffer at 1M points instead of the cloud, the filtered copy and the
    // hull's copy), and the rest of the cloud is freed before planning.
    PointCloud cloud = ReadPointCloud(args.cloud);
    const auto hull_start = std::chrono::steady_clock::now();
    // §6.4.5 filter, then the hull.
    PlanningHull built = ComputePlanningHull(args.cloud, std::move(cloud.points), config);
    hull_s = SecondsSince(hull_start);
    // Nothing below reads the filter's indices (4 MB at 1M points): freed
    // before planning, like the cloud.
    std::vector<int>().swap(built.kept);
    return built;
  }();
  const ConvexHull& hull = planning.hull;

  const PlannerKind kind = PlannerKindFromName(args.planner);
  const auto plan_start = std::chrono::steady_clock::now();
  const PlanResult result =
      PlanWith(kind, hull, config.planner, config.antipodal, config.flat_face, Eigen::Matrix3Xd(), config.contact);
  const ContactScoreWeights* contact_weights = kind == PlannerKind::kContact ? &config.contact.weights : nullptr;
  const double plan_s = SecondsSince(plan_start);

  nlohmann::json out;
  out["status"] = result.status == PlanStatus::kOk ? "ok" : "no_grasp";
  out["planner"] = args.planner;
  out["summary"] = result.Summary();
  out["grasps"] = nlohmann::json::array();
  for (const auto& g : result.grasps) out["grasps"].push_back(GraspJson(g, kind, contact_weights));
  out["classes"] = nlohmann::json::array();
  for (const auto& c : result.classes) {
    out["classes"].push_back({{"id", c.id},
                              {"normal", ToJson(c.normal)},
                              {"width_m", c.width_m},
                              {"count", c.count},
                              {"feasible", c.feasible},
                              {"best_grip_val", c.best_grip_val ? nlohmann::json(*c.best_grip_val) : nlohmann::json(nullptr)}});
  }
  nlohmann::json rejected = nlohmann::json::object();
  for (const Constraint c : PlannerConstraints(kind)) {
    rejected[ConstraintName(c)] = result.Rejected(c);
  }
  out["rejected"] = rejected;
  out["candidates"] = result.candidates;
  out["feasible"] = result.feasible;
  out["hull"] = HullSummaryJson(planning);
  out["timing_s"] = {{"hull", hull_s}, {"plan", plan_s}, {"total", SecondsSince(start)}};
  WriteOutput(output, out.dump(2));
  outputs.Commit();
  return kExitOk;
}

}  // namespace

Command PlanCommand() {
  return {"plan", "plan grasps for a point cloud (thesis ch. 6): prints one JSON object",
          [](CLI::App& sub) -> std::function<int()> {
            auto args = std::make_shared<PlanArgs>();
            sub.add_option("CLOUD", args->cloud,
                           "point cloud (.ply, .pcd, .xyz), metres, world frame: z up, table at z = 0 (required "
                           "unless --print-config)");
            sub.add_flag("--print-config", args->print_config,
                         "print the effective options (defaults + --config) as YAML and exit");
            sub.add_option("--config", args->config, "YAML options (groups hull, gripper, weights, planner, antipodal, flat_face, contact; docs/cli.md)");
            sub.add_option("--top", args->top, "how many of the best grasps to print")->check(CLI::Range(1, 1000000));
            sub.add_option("--output", args->output, "write the JSON here instead of stdout");
            sub.add_option("--planner", args->planner, "thesis (facet/opposite point, §6.4), antipodal or flat_face (Bone et al. 2008): the baselines; contact: "
                           "the thesis planner, then contacts on the cloud (curved, thin, non-convex objects)")
                ->check(CLI::IsMember(PlannerKindNames()));
            return [args] { return RunPlan(*args); };
          }};
}

}  // namespace grasp::cli

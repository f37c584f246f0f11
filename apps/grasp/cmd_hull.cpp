// grasp hull CLOUD [--config FILE.yaml] [--mesh OUT.ply|OUT.obj] [--output FILE]
// The merged convex hull of a cloud (thesis §6.2) as JSON, and optionally as a mesh.
#include <utility>

#include "cli_common.hpp"
#include "grasp/core/cloud_io.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"
#include "grasp/core/mesh.hpp"

namespace grasp::cli {
namespace {

struct HullArgs {
  std::string cloud;
  std::string config;
  std::string mesh;
  std::string output;
};

int RunHull(const HullArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  OutputFiles outputs;
  outputs.AddInput(args.cloud);
  outputs.AddInput(args.config);
  const std::string mesh_path = outputs.Add(args.mesh, "--mesh").string();
  const std::string output = outputs.Add(args.output, "--output").string();
  if (!args.mesh.empty()) MeshFormatFromPath(args.mesh);  // a bad extension fails before the work
  const PlanningConfig config = LoadPlanningConfig(args.config);
  const PlanningHull planning = [&] {
    PointCloud cloud = ReadPointCloud(args.cloud);  // not needed after: its points become the hull's
    return ComputePlanningHull(args.cloud, std::move(cloud.points), config);  // §6.4.5 filter, then the hull
  }();
  const ConvexHull& hull = planning.hull;
  const double hull_s = SecondsSince(start);

  nlohmann::json out = HullSummaryJson(planning);
  out["facet_list"] = nlohmann::json::array();
  for (const auto& f : hull.facets) {
    nlohmann::json vertices = nlohmann::json::array();
    for (const auto& v : f.vertices) vertices.push_back(ToJson(v));
    out["facet_list"].push_back({{"normal", ToJson(f.normal)},
                                 {"offset_m", f.offset},
                                 {"area_m2", f.area},
                                 {"centroid", ToJson(f.centroid)},
                                 {"vertices", vertices}});
  }
  if (!args.mesh.empty()) {
    TriangleMesh mesh;
    mesh.vertices = hull.points;
    mesh.triangles = hull.triangles;
    WriteMesh(mesh_path, mesh);
    out["mesh"] = args.mesh;
  }
  out["timing_s"] = {{"hull", hull_s}, {"total", SecondsSince(start)}};
  WriteOutput(output, out.dump(2));
  outputs.Commit();  // both outputs or neither
  return kExitOk;
}

}  // namespace

Command HullCommand() {
  return {"hull", "merged convex hull of a point cloud (thesis §6.2): prints one JSON object",
          [](CLI::App& sub) -> std::function<int()> {
            auto args = std::make_shared<HullArgs>();
            sub.add_option("CLOUD", args->cloud, "point cloud (.ply, .pcd, .xyz), metres")->required();
            sub.add_option("--config", args->config, "YAML options (group hull; planner.min_point_height_m for the 5 mm filter; docs/cli.md)");
            sub.add_option("--mesh", args->mesh, "also write the triangulated hull (.ply or .obj)");
            sub.add_option("--output", args->output, "write the JSON here instead of stdout");
            return [args] { return RunHull(*args); };
          }};
}

}  // namespace grasp::cli

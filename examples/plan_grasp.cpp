// Plan a grasp for a point cloud file with libgrasp: the whole pipeline of
// thesis ch. 6 in a few lines of user code.
//   plan_grasp CLOUD.ply
#include <cstdio>
#include <exception>

#include <grasp/core/cloud_io.hpp>
#include <grasp/hull/convex_hull.hpp>
#include <grasp/planner/grasp_planner.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: plan_grasp CLOUD.ply|.pcd|.xyz\n");
    return 2;
  }
  try {
    const grasp::PointCloud cloud = grasp::ReadPointCloud(argv[1]);       // metres, z up, table at z = 0
    const grasp::PlannerOptions options;                                    // thesis defaults (§6.4)
    const Eigen::Matrix3Xd above =                                          // 5 mm above the table (§6.4.5)
        grasp::SelectPoints(cloud.points, grasp::PointsAboveSupport(cloud.points, options));
    const grasp::ConvexHull hull = grasp::ComputeConvexHull(above);          // 2 mm facet merging (§6.2)
    const grasp::PlanResult plan = grasp::PlanGrasps(hull, options);
    if (plan.status != grasp::PlanStatus::kOk) {
      std::printf("%s\n", plan.Summary().c_str());
      return 0;
    }
    const grasp::PlannedGrasp& best = plan.grasps.front();
    const Eigen::Vector3d& tc = best.candidate.tip_centre;
    const Eigen::Vector3d& a = best.pose.approach;
    std::printf("grip_val %.4f  width %.1f mm\n", best.candidate.grip_val, 1e3 * best.candidate.width_m);
    std::printf("tip centre (%.1f, %.1f, %.1f) mm  approach (%.3f, %.3f, %.3f)\n", 1e3 * tc.x(), 1e3 * tc.y(),
                1e3 * tc.z(), a.x(), a.y(), a.z());
    std::printf("theta_y %.3f rad  theta_z %.3f rad\n", best.pose.theta_y, best.pose.theta_z);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plan_grasp: %s\n", e.what());
    return 2;
  }
}

// Model an unknown object from a capture folder and plan a grasp on the
// model: thesis ch. 5 then ch. 6, through the installed package.
//   model_and_plan CAPTURE_DIR
// (a capture folder: docs/formats.md; `grasp capture` makes one in the simulated cell)
#include <cstdio>
#include <exception>

#include <grasp/carving/capture_io.hpp>
#include <grasp/carving/model.hpp>
#include <grasp/hull/convex_hull.hpp>
#include <grasp/planner/grasp_planner.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: model_and_plan CAPTURE_DIR\n");
    return 2;
  }
  try {
    const grasp::Capture capture = grasp::LoadCapture(argv[1]);  // nine views, laser frames, calibrations
    const grasp::ModelResult model = grasp::BuildModel(capture);  // silhouettes, visual hull, laser (§5.2–5.3)
    if (!model.ok()) {
      std::printf("no model: %s\n", model.failure.c_str());
      return 0;
    }
    std::printf("model: %zu points, %.1f cm^3 of beams\n", model.cloud_W.size(), 1e6 * model.beams.Volume());
    const grasp::PlannerOptions options;  // thesis defaults (§6.4)
    const Eigen::Matrix3Xd above =        // 5 mm above the table (§6.4.5)
        grasp::SelectPoints(model.cloud_W.points, grasp::PointsAboveSupport(model.cloud_W.points, options));
    const grasp::PlanResult plan = grasp::PlanGrasps(grasp::ComputeConvexHull(above), options);
    if (plan.status != grasp::PlanStatus::kOk) {
      std::printf("%s\n", plan.Summary().c_str());
      return 0;
    }
    const grasp::PlannedGrasp& best = plan.grasps.front();
    const Eigen::Vector3d& tc = best.candidate.tip_centre;
    std::printf("grasp: grip_val %.4f  width %.1f mm  tip centre (%.1f, %.1f, %.1f) mm\n", best.candidate.grip_val,
                1e3 * best.candidate.width_m, 1e3 * tc.x(), 1e3 * tc.y(), 1e3 * tc.z());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "model_and_plan: %s\n", e.what());
    return 2;
  }
}

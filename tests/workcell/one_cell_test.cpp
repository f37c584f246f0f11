// One description of the cell (grasp/core/workcell_model.hpp): changing the
// jaw opening once, in the WorkcellModel, changes what the planner accepts,
// what the simulated jaws hold and how far the kinematic backend opens.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fmt/format.h>

#include "grasp/core/random.hpp"
#include "grasp/core/workcell_model.hpp"
#include "grasp/hardware/workcell.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "grasp/planner/planner_options.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/workcell/oracle_cloud.hpp"
#include "grasp/workcell/trial.hpp"

namespace grasp {
namespace {

// The thesis block lies flat: 85 × 57 × 40 mm. The thesis's 70 mm jaws fit only
// across its 57 mm faces; 95 mm jaws also fit across the 85 mm ones.
constexpr double kThesisOpening = 0.070;
constexpr double kWideOpening = 0.095;
constexpr double kLongSide = 0.085;

SceneOptions FlatCell(double max_opening_m) {
  SceneOptions scene;
  scene.cell.table.surface = TableSurface::kFlatTable;
  scene.cell.gripper.max_opening_m = max_opening_m;
  return scene;
}

Eigen::Isometry3d BlockOnTable() {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(-0.545, 0.0, 0.0);  // the drop region's centre, (8-1, 8-2)
  return X_WO;
}

// The widest grasp the planner returns for the block, planning with `options`.
double WidestPlannedGrasp(const PlannerOptions& options, PlannedGrasp* widest) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  Rng rng(3);
  const PointCloud cloud = OracleCloud(block, BlockOnTable(), {}, rng);
  PlannerOptions all = options;
  all.max_grasps = 100;
  // §6.4.5: the caller that knows the table cuts the cloud before the hull.
  const Eigen::Matrix3Xd above = SelectPoints(cloud.points, PointsAboveSupport(cloud.points, all));
  const PlanResult plan = PlanGrasps(ComputeConvexHull(above, HullOptions{}), all);
  double width = 0.0;
  for (const PlannedGrasp& grasp : plan.grasps) {
    if (grasp.candidate.width_m > width) {
      width = grasp.candidate.width_m;
      if (widest != nullptr) *widest = grasp;
    }
  }
  return width;
}

TEST(OneCell, ThePlannerPlansForTheCellsJaws) {
  const PlannerOptions thesis = PlannerOptionsFor(FlatCell(kThesisOpening).cell, {}, true);
  const PlannerOptions wide = PlannerOptionsFor(FlatCell(kWideOpening).cell, {}, true);
  EXPECT_EQ(wide.gripper.max_opening_m, kWideOpening);
  // Only the 57 mm pair with 70 mm jaws; the 85 mm pair too with 95 mm jaws (±2 mm: the sampled cloud's extent).
  EXPECT_NEAR(WidestPlannedGrasp(thesis, nullptr), 0.057, 0.002);
  EXPECT_NEAR(WidestPlannedGrasp(wide, nullptr), kLongSide, 0.002);
}

TEST(OneCell, TheSimulatedJawsAreTheCellsJaws) {
  PlannedGrasp across_long_side;
  ASSERT_NEAR(WidestPlannedGrasp(PlannerOptionsFor(FlatCell(kWideOpening).cell, {}, true), &across_long_side),
              kLongSide, 0.002);
  const GraspCommand command{across_long_side.pose.X_WG, across_long_side.pose.approach_point};
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  ExecutionOptions execution;
  execution.hold_time_s = 0.2;  // enough to see the block stay; the test is about the jaws, not the hold
  // 95 mm jaws straddle the 85 mm block and close on it…
  PhysicsWorld wide(block, FlatCell(kWideOpening));
  const ExecutionResult held = wide.ExecuteGrasp(BlockOnTable(), command, execution);
  EXPECT_TRUE(held.held) << ExecutionOutcomeName(held.reason);
  EXPECT_NEAR(held.jaw_opening_m, kLongSide, 0.003);  // closed on the block (contact penetration: ≤ 3 mm)
  // …the thesis's 70 mm jaws, sent the same command, land on the block's top and never close on the 85 mm
  // faces. (MuJoCo's joint limit is soft: pushed down onto the block's edges, the plates are forced up to ~4 mm
  // each past their 35 mm stroke and may end up squeezing the tipped block, at under 80 mm — docs/sim.md.)
  PhysicsWorld narrow(block, FlatCell(kThesisOpening));
  const ExecutionResult blocked = narrow.ExecuteGrasp(BlockOnTable(), command, execution);
  EXPECT_LT(blocked.jaw_opening_m, kLongSide - 0.005)
      << ExecutionOutcomeName(blocked.reason) << ", held " << blocked.held;
}

TEST(OneCell, ATrialPlansForTheWorldsJawsNotAStaleCopy) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  TrialOptions options;
  options.planner_options.gripper.max_opening_m = 0.030;  // stale: nothing of the block fits 30 mm
  PhysicsWorld world(block, FlatCell(kWideOpening));
  const TrialRecord record = RunTrial(world, block, 1, options);
  ASSERT_EQ(record.status, TrialStatus::kOk) << record.reason;
  ASSERT_TRUE(record.grasp.has_value());
  EXPECT_LE(record.grasp->candidate.width_m, kWideOpening);
}

TEST(OneCell, TheKinematicGripperOpensToTheCellsOpening) {
  for (const double opening : {kThesisOpening, kWideOpening}) {
    const std::string text = fmt::format(
        "cell:\n  gripper: {{max_opening_m: {}}}\nworkcell:\n  clock: manual\n  gripper: {{backend: kinematic}}\n",
        opening);
    const Workcell cell = LoadWorkcellString(text, "cell.yaml", ".", BuiltinBackends());
    EXPECT_EQ(cell.model.gripper.max_opening_m, opening);
    ASSERT_TRUE(cell.GetGripper().Close(10.0).IsOk());
    ASSERT_TRUE(cell.GetGripper().Open().IsOk());
    const GripperState state = cell.GetGripper().ReadState();
    ASSERT_TRUE(state.status.IsOk());
    EXPECT_EQ(state.width_m, opening);
  }
}

TEST(OneCell, BackendParametersCannotContradictTheCell) {
  const std::string text =
      "workcell:\n  clock: manual\n  gripper: {backend: kinematic, params: {max_width_m: 0.05}}\n";
  EXPECT_THAT([&] { (void)LoadWorkcellString(text, "cell.yaml", ".", BuiltinBackends()); },
              ::testing::ThrowsMessage<InvalidArgumentError>(::testing::HasSubstr("cell.gripper.max_opening_m")));
}

TEST(OneCell, TheCellFileNamesItsBadField) {
  const std::string text = "cell:\n  gripper: {max_opening_m: 0.05, min_opening_m: 0.06}\nworkcell: {}\n";
  EXPECT_THAT([&] { (void)LoadWorkcellString(text, "cell.yaml", ".", BuiltinBackends()); },
              ::testing::ThrowsMessage<InvalidArgumentError>(
                  ::testing::AllOf(::testing::HasSubstr("cell.yaml"), ::testing::HasSubstr("gripper.min_opening_m"))));
  const std::string renamed = "cell:\n  gripper: {max_separation_m: 0.05}\nworkcell: {}\n";
  EXPECT_THAT([&] { (void)LoadWorkcellString(renamed, "cell.yaml", ".", BuiltinBackends()); },
              ::testing::ThrowsMessage<InvalidArgumentError>(
                  ::testing::HasSubstr("max_separation_m: this key has moved to gripper.max_opening_m")));
}

}  // namespace
}  // namespace grasp

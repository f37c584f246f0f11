// Grasp evaluation in the simulated workcell (grasp/workcell/pose_evaluation.hpp,
// evaluation_experiments.hpp): the pose camera calibrated in the loop against
// the simulator's true camera, the held block's pose from its pose image
// against the physics' X_GO, a trial's record, and the experiments' tables.
#include "grasp/workcell/pose_evaluation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "grasp/core/error.hpp"
#include "grasp/sim/views.hpp"
#include "grasp/workcell/evaluation_experiments.hpp"
#include "grasp/workcell/trial.hpp"

namespace grasp {
namespace {

SceneOptions FlatScene() {
  SceneOptions scene;
  scene.cell.table.surface = TableSurface::kFlatTable;
  return scene;
}

TEST(PoseCameraCalibration, RecoversTheSimulatedPoseCamera) {
  const SceneOptions scene = FlatScene();
  const PoseCameraCalibration cal = CalibrateSimPoseCamera(scene);
  EXPECT_EQ(cal.dots, 25);  // the whole 5 × 5 grid
  EXPECT_LT(cal.errors.distorted_px.mean, 0.3);
  // The camera stands 0.70 m away: a millimetre there is 0.14 % of the distance.
  EXPECT_LT(cal.centre_error_m, 2e-3);
  EXPECT_LT(cal.rotation_error_rad, 3e-3);
  EXPECT_NEAR(cal.camera.f_m, SimPoseCamera().f_m, 0.5e-3);
}

TEST(HeldPose, ThePerfectBlocksPoseFromItsImageIsTheTrueOne) {
  const SceneOptions scene = FlatScene();
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  const PoseCameraCalibration cal = CalibrateSimPoseCamera(scene);
  const HeldObject held = PerfectBlockInJaws(scene.cell.gripper);
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const HeldPoseEvaluation e = EvaluateHeldPose(block, scene, held, cal, PoseEvaluationOptions{}, seed);
    ASSERT_TRUE(e.ok()) << e.reason;
    // An end face's two targets and the underside's five.
    EXPECT_EQ(e.targets_found.size(), 7u);
    EXPECT_TRUE(e.unknown_ids.empty());
    EXPECT_LT(e.translation_error_m, 1.5e-3) << seed;
    EXPECT_LT(e.rotation_error_rad, 0.01) << seed;
    EXPECT_LT(e.reprojection_rms_px, 0.5);
    // The arm's error moved the hand, and the estimate is measured against where the hand really was.
    EXPECT_GT((e.X_WG.translation() - e.X_WG_nominal.translation()).norm(), 0.0);
    EXPECT_TRUE(e.X_GO_true.isApprox(held.X_GO, 1e-12));
  }
  // Same seed, same estimate.
  const HeldPoseEvaluation a = EvaluateHeldPose(block, scene, held, cal, {}, 7);
  const HeldPoseEvaluation b = EvaluateHeldPose(block, scene, held, cal, {}, 7);
  EXPECT_TRUE(a.X_GO.isApprox(b.X_GO, 0.0));
}

TEST(HeldPose, AnObjectWithoutTargetsIsRefusedByName) {
  const SceneOptions scene = FlatScene();
  const SimObject cube = MakeSimThesisObject(ThesisObject::kCube);
  EXPECT_FALSE(SimObjectTargetModel(cube).has_value());
  PoseCameraCalibration cal;
  cal.camera = SimPoseCamera();
  EXPECT_THROW(EvaluateHeldPose(cube, scene, PerfectBlockInJaws(scene.cell.gripper), cal, {}, 1),
               InvalidArgumentError);
}

TEST(HeldPose, AHeldBlocksTrialRecordsItsPoseEstimate) {
  const SceneOptions scene = FlatScene();
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  TrialOptions options;
  options.pose_camera = std::make_shared<const PoseCameraCalibration>(CalibrateSimPoseCamera(scene));
  int held = 0, estimated = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const TrialRecord r = RunTrial(block, scene, seed, options);
    if (!r.held) {
      EXPECT_FALSE(r.pose_estimate.has_value());
      continue;
    }
    ++held;
    ASSERT_TRUE(r.pose_estimate.has_value());
    EXPECT_TRUE(r.pose_estimate->X_GO_true.isApprox(r.execution->X_GO, 1e-12));
    if (!r.pose_estimate->ok()) continue;
    ++estimated;
    EXPECT_LT(r.pose_estimate->translation_error_m, 3e-3) << seed;
    EXPECT_LT(r.pose_estimate->rotation_error_rad, 0.03) << seed;
  }
  EXPECT_GE(held, 3);
  EXPECT_GE(estimated, 3);
  // Off: no estimate.
  options.evaluate_pose = false;
  EXPECT_FALSE(RunTrial(block, scene, 1, options).pose_estimate.has_value());
}

TEST(EvaluationExperiments, TheStationarySpreadIsSmallerThanTheRobotsAndTheTablesCarryTheThesisValues) {
  const SceneOptions scene = FlatScene();
  EvaluationExperimentOptions options;
  options.images = 12;
  options.test = EvaluationTest::kStationary;
  const EvaluationExperiment still = RunEvaluationExperiment(scene, options);
  options.test = EvaluationTest::kRobot;
  const EvaluationExperiment robot = RunEvaluationExperiment(scene, options);
  ASSERT_EQ(still.poses, 12);
  ASSERT_EQ(robot.poses, 12);
  ASSERT_EQ(still.rows.size(), 6u);
  EXPECT_EQ(still.table, "Table 9-2");
  EXPECT_EQ(robot.table, "Table 9-3");
  EXPECT_DOUBLE_EQ(still.rows[2].thesis_stddev, 0.167);
  // The camera alone moves the depth estimate less than the camera and the arm together.
  EXPECT_LT(still.rows[2].stddev, robot.rows[2].stddev);
  EXPECT_GT(still.rows[2].stddev, 0.0);
  // Seven targets, X and Y each.
  EXPECT_EQ(still.centroid_rows.size(), 14u);
  for (const EvaluationRow& row : still.centroid_rows) EXPECT_LT(row.stddev, 0.5) << row.variable;
  const std::string table = EvaluationExperimentTable(still);
  EXPECT_THAT(table, ::testing::HasSubstr("| Z translation | mm |"));
  EXPECT_THAT(table, ::testing::HasSubstr("0.167"));
}

}  // namespace
}  // namespace grasp

namespace grasp {
namespace {

TEST(EvaluationExperiments, HeldBlockOffsetIsTheOffsetFromThePerfectPoseWithTheSymmetryFolded) {
  const GripperModel gripper;
  const Eigen::Isometry3d p = PerfectBlockInJaws(gripper).X_GO;
  const Eigen::Vector3d centre_O =
      SimObjectTargetModel(MakeSimThesisObject(ThesisObject::kRectangularBlock))->centre_O;
  // The perfect pose itself, and the block turned a half-turn about its own centre (the same block, §7.7): no offset.
  EXPECT_LT(HeldBlockOffset(p, gripper).translation_m.norm(), 1e-12);
  Eigen::Isometry3d half_turn = p;
  half_turn.linear() = p.linear() * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  half_turn.translation() = p * centre_O - half_turn.linear() * centre_O;  // about the centre
  const PoseOffset folded = HeldBlockOffset(half_turn, gripper);
  EXPECT_LT(folded.translation_m.norm(), 1e-12);
  EXPECT_LT(folded.rotation_angle_rad, 1e-9);
  // 3 mm along the perfect pose's own y and 0.05 rad about its z: read back in the perfect frame.
  Eigen::Isometry3d moved = p;
  moved.linear() = p.linear() * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  moved.translation() = p * centre_O + p.linear() * Eigen::Vector3d(0.0, 0.003, 0.0) - moved.linear() * centre_O;
  const PoseOffset off = HeldBlockOffset(moved, gripper);
  EXPECT_NEAR(off.translation_m.y(), 0.003, 1e-12);
  EXPECT_NEAR(off.translation_m.x(), 0.0, 1e-12);
  EXPECT_NEAR(off.angles_rad.z(), 0.05, 1e-12);
  // Table 9-4's rows of that one offset beside the thesis's.
  const std::vector<EvaluationRow> rows = GraspOffsetRows({off, off}, TableSurface::kFlatTable);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_NEAR(rows[1].mean, 3.0, 1e-9);  // mm
  EXPECT_NEAR(rows[1].stddev, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(rows[0].thesis_stddev, 0.571);
  EXPECT_STREQ(GraspOffsetTableName(TableSurface::kPlayfield), "Table 9-5");
}

}  // namespace
}  // namespace grasp

#include "grasp/core/workcell_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/geometry.hpp"

namespace grasp {
namespace {

TEST(Playfield, LayoutIsDeterministicAndCoversTheGrid) {
  const PlayfieldOptions options;
  const std::vector<PlayfieldBump> a = MakePlayfieldBumps(options);
  const std::vector<PlayfieldBump> b = MakePlayfieldBumps(options);
  // 0.32 m / 0.04 m + 1 = 9 columns, 0.44 / 0.04 + 1 = 12 rows.
  ASSERT_EQ(a.size(), 9u * 12u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].centre_W, b[i].centre_W);
    const double top = a[i].centre_W.z() + a[i].radius_m;
    EXPECT_GE(top, options.bump_height_min_m);
    EXPECT_LE(top, options.bump_height_max_m);
  }
  PlayfieldOptions other = options;
  other.layout_seed = options.layout_seed + 1;
  EXPECT_NE(MakePlayfieldBumps(other)[0].centre_W, a[0].centre_W);
}

TEST(Playfield, BadOptionsNameTheField) {
  PlayfieldOptions options;
  options.bump_height_max_m = 0.05;  // above the sphere's diameter
  EXPECT_TRUE(testing::ThrowsWithMessage<InvalidArgumentError>([&] { MakePlayfieldBumps(options); },
                                                               "bump_height_max_m = 0.05"));
  options = {};
  options.bump_pitch_m = -1.0;
  EXPECT_THROW(MakePlayfieldBumps(options), InvalidArgumentError);
}

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(WorkcellModel, DefaultIsTheThesisCell) {
  const WorkcellModel cell;
  EXPECT_EQ(cell.gripper.max_opening_m, 0.070);   // §10.2
  EXPECT_EQ(cell.gripper.jaw_depth_m, 0.060);     // §3.1
  EXPECT_EQ(cell.gripper.jaw_width_m, 0.102);     // §3.1
  EXPECT_EQ(cell.gripper.grip_force_n, 26.0);     // §3.1
  EXPECT_EQ(cell.mounts.laser_length_m, 0.155);   // (4-4)
  EXPECT_EQ(cell.table.surface, TableSurface::kPlayfield);
  EXPECT_NO_THROW(ValidateWorkcellModel(cell));
}

TEST(WorkcellModel, YamlSetsTheGroupsItNamesAndRoundTrips) {
  const WorkcellModel cell = WorkcellModelFromYaml(
      "gripper: {max_opening_m: 0.1, grip_force_n: 40}\ntable: {surface: flat}\nmounts: {laser_length_m: 0.16}\n"
      "playfield: {centre_x_m: -0.5}\npose_station: {pose_camera_distance_m: 0.7}\n",
      "cell.yaml");
  EXPECT_EQ(cell.gripper.max_opening_m, 0.1);
  EXPECT_EQ(cell.gripper.grip_force_n, 40.0);
  EXPECT_EQ(cell.gripper.jaw_depth_m, 0.060);  // left out: the default
  EXPECT_EQ(cell.table.surface, TableSurface::kFlatTable);
  EXPECT_EQ(cell.mounts.laser_length_m, 0.16);
  EXPECT_EQ(cell.table.playfield.centre_W.x(), -0.5);
  EXPECT_EQ(cell.pose_station.pose_camera_distance_m, 0.7);
  WorkcellModel copy = cell;
  const WorkcellModel back = WorkcellModelFromYaml(SaveOptionsYamlString(DescribeWorkcellModel(copy)), "saved.yaml");
  EXPECT_EQ(back.gripper.max_opening_m, 0.1);
  EXPECT_EQ(back.table.surface, TableSurface::kFlatTable);
  EXPECT_EQ(back.table.playfield.centre_W, cell.table.playfield.centre_W);
  EXPECT_EQ(back.pose_station.pose_position_W, cell.pose_station.pose_position_W);
}

TEST(WorkcellModel, BadValuesAndFormerKeysAreNamed) {
  EXPECT_THAT([] { (void)WorkcellModelFromYaml("gripper: {max_opening_m: .nan}\n", "cell.yaml"); },
              ThrowsMessage<InvalidArgumentError>(AllOf(HasSubstr("cell.yaml"), HasSubstr("gripper.max_opening_m"))));
  EXPECT_THAT([] { (void)WorkcellModelFromYaml("gripper: {min_opening_m: 0.08}\n", "cell.yaml"); },
              ThrowsMessage<InvalidArgumentError>(HasSubstr("must be below gripper.max_opening_m")));
  EXPECT_THAT([] { (void)WorkcellModelFromYaml("gripper: {finger_width_m: 0.01}\n", "cell.yaml"); },
              ThrowsMessage<InvalidArgumentError>(HasSubstr("has moved to gripper.jaw_thickness_m")));
  EXPECT_THAT([] { (void)WorkcellModelFromYaml("table: {surface: sand}\n", "cell.yaml"); },
              ThrowsMessage<InvalidArgumentError>(HasSubstr("table.surface")));
  EXPECT_THAT([] { (void)WorkcellModelFromYaml("playfield: {bump_height_max_m: 0.05}\n", "cell.yaml"); },
              ThrowsMessage<InvalidArgumentError>(AllOf(HasSubstr("cell.yaml"), HasSubstr("bump_height_max_m"))));
}

TEST(WorkcellModel, SurfaceNamesRoundTrip) {
  for (const TableSurface surface : {TableSurface::kPlayfield, TableSurface::kFlatTable}) {
    EXPECT_EQ(TableSurfaceFromName(TableSurfaceName(surface)), surface);
  }
  EXPECT_THAT([] { (void)TableSurfaceFromName("sand"); },
              ThrowsMessage<InvalidArgumentError>(HasSubstr("expected playfield or flat")));
}

TEST(WorkcellModel, MountsFollowTheirLengths) {
  MountModel mounts;
  mounts.laser_length_m = 0.2;
  mounts.gripper_length_m = 0.1;
  // (4-4): the laser origin lies L_l from the flange axis in the Z_r plane; (4-2): the tip L_g.
  EXPECT_NEAR(LaserInFlange(mounts).translation().head<2>().norm(), 0.2, 1e-15);
  EXPECT_NEAR(GripperInFlange(mounts).translation().head<2>().norm(), 0.1, 1e-15);
  EXPECT_TRUE(IsRigidTransform(LaserInFlange(mounts)));
  EXPECT_TRUE(IsRigidTransform(CameraInFlange(mounts)));
  EXPECT_TRUE(IsRigidTransform(RobotBaseInWorldPose()));
}

}  // namespace
}  // namespace grasp

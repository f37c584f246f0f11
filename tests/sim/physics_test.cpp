#include "grasp/sim/physics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "grasp/core/error.hpp"
#include "grasp/core/thesis_objects.hpp"

namespace grasp {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// "Flat": resting on a face within 1° (the contact solver leaves ~0.001°).
constexpr double kFlatTiltTol = 1.0 * kDeg;
// The lowest point of a flat-resting object is at the table within 1 mm
// (stiff contacts sink a light block by ~0.01 mm).
constexpr double kRestHeightTol = 0.001;
// "Tilted" on the playfield: more than 5° from any resting face.
constexpr double kTiltedThreshold = 5.0 * kDeg;
// At least this share of playfield drops end tilted (measured: 46 of 50 blocks).
constexpr double kMinTiltedShare = 0.75;
// A 26 N grip may let the object move in the gripper by at most 1 mm / 1°
// from the end of closing to the end of the hold (measured: ~0.1 mm).
constexpr double kMaxSlip = 0.001;
constexpr double kMaxSlipAngle = 1.0 * kDeg;
// Where the held object sits in G: within 2 mm of where it was grasped.
constexpr double kGraspPlacementTol = 0.002;

SceneOptions FlatTable() {
  SceneOptions scene;
  scene.surface = SimSurface::kFlatTable;
  return scene;
}

// An object at rest, flat, inside the (8-1, 8-2) region, turned 0.3 rad about z_w.
Eigen::Isometry3d FlatPose() {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WO.translation() = Eigen::Vector3d(-0.545, 0.01, 0.0);
  return X_WO;
}

// Straight down onto an upright object, closing along the object's y axis
// (the block's 57 mm span), tip centre at p_OT, approach point 0.1 m above.
GraspCommand TopGrasp(const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& p_OT) {
  GraspCommand grasp;
  Eigen::Vector3d x_G = X_WO.linear().col(1);
  x_G.z() = 0.0;  // horizontal, also for an object that rests a hair off level
  x_G.normalize();
  const Eigen::Vector3d z_G = -Eigen::Vector3d::UnitZ();
  grasp.X_WG.linear().col(0) = x_G;
  grasp.X_WG.linear().col(1) = z_G.cross(x_G);
  grasp.X_WG.linear().col(2) = z_G;
  grasp.X_WG.translation() = X_WO * p_OT;
  grasp.approach_point_W = grasp.X_WG.translation() - 0.1 * z_G;
  return grasp;
}

double LowestPointZ(const SimObject& object, const Eigen::Isometry3d& X_WO) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& piece : object.collision_pieces_O) {
    lowest = std::min(lowest, (X_WO.linear() * piece.vertices).row(2).minCoeff() + X_WO.translation().z());
  }
  return lowest;
}

TEST(Drop, DeterministicBitForBitForASeed) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  PhysicsWorld first(block, SceneOptions{});
  PhysicsWorld second(block, SceneOptions{});
  Rng rng_a(42), rng_b(42);
  const DropResult a = first.Drop(rng_a);
  const DropResult b = second.Drop(rng_b);
  Rng rng_c(42);
  const DropResult c = first.Drop(rng_c);  // the same world again, after a drop
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(a.X_WO.matrix().data()[i], b.X_WO.matrix().data()[i]) << i;
    EXPECT_EQ(a.X_WO.matrix().data()[i], c.X_WO.matrix().data()[i]) << i;
  }
  EXPECT_EQ(a.sim_time_s, b.sim_time_s);
  EXPECT_EQ(a.tilt_rad, c.tilt_rad);
  Rng rng_d(43);
  EXPECT_NE(first.Drop(rng_d).X_WO.translation(), a.X_WO.translation());
}

TEST(Drop, RestsFlatOnTheFlatTable) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  const std::vector<DropResult> drops = RunDrops(block, FlatTable(), 5, 4);
  for (const DropResult& d : drops) {
    EXPECT_TRUE(d.settled);
    EXPECT_LT(d.tilt_rad, kFlatTiltTol);
    EXPECT_NEAR(LowestPointZ(block, d.X_WO), 0.0, kRestHeightTol);
    // Inside the drop region give or take a bounce, i.e. over the playfield's place.
    EXPECT_NEAR(d.X_WO.translation().x(), -0.545, 0.15);
    EXPECT_NEAR(d.X_WO.translation().y(), 0.0, 0.2);
  }
}

TEST(Drop, PlayfieldLeavesMostBlocksTilted) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  const std::vector<double> tilts = RestingTilts(block, SceneOptions{}, 2026, 12);
  ASSERT_EQ(tilts.size(), 12u);
  const auto tilted = std::count_if(tilts.begin(), tilts.end(), [](double t) { return t > kTiltedThreshold; });
  EXPECT_GE(static_cast<double>(tilted), kMinTiltedShare * static_cast<double>(tilts.size()));
}

TEST(Drop, YcbObjectSettlesOnTheFlatTable) {
  const std::filesystem::path dir = std::filesystem::path(GRASP_SHARED_DIR) / "objects" / "ycb";
  if (!std::filesystem::exists(dir / "masses.json")) GTEST_SKIP() << "no YCB objects at " << dir;
  const SimObject can = LoadYcbObject(dir, "potted_meat_can");
  PhysicsWorld world(can, FlatTable());
  Rng rng(3);
  const DropResult d = world.Drop(rng);
  EXPECT_TRUE(d.settled);
  EXPECT_NEAR(LowestPointZ(can, d.X_WO), 0.0, kRestHeightTol);
}

TEST(Execute, TopGraspAcrossTheBlockHolds) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  PhysicsWorld world(block, FlatTable());
  const Eigen::Isometry3d X_WO = FlatPose();
  const ExecutionResult r = world.ExecuteGrasp(X_WO, TopGrasp(X_WO, {0.0, 0.0, 0.020}));
  EXPECT_TRUE(r.held);
  EXPECT_EQ(r.reason, ExecutionOutcome::kHeld) << ExecutionOutcomeName(r.reason);
  EXPECT_GT(r.lift_m, ExecutionOptions{}.lift_m);  // lifted, then carried up to the pose position
  EXPECT_LT(r.slip_m, kMaxSlip);
  EXPECT_LT(r.slip_angle_rad, kMaxSlipAngle);
  // Tip centre at the block centre: the object frame sits 20 mm further along z_G.
  EXPECT_NEAR((r.X_GO.translation() - Eigen::Vector3d(0.0, 0.0, 0.020)).norm(), 0.0, kGraspPlacementTol);
  EXPECT_NEAR(r.jaw_opening_m, 0.057, kGraspPlacementTol);
  EXPECT_TRUE(r.contacts.empty());
}

TEST(Execute, GraspsTheBlockWhereItSettled) {
  // Drop → settle → execute at the settled X_WO, as the experiment runs it.
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  PhysicsWorld world(block, FlatTable());
  Eigen::Isometry3d X_WO_release = FlatPose();
  X_WO_release.translation().z() = 0.05;
  const DropResult drop = world.DropFrom(X_WO_release);
  ASSERT_TRUE(drop.settled);
  ASSERT_LT(drop.z_axis_tilt_rad, kFlatTiltTol);  // upright: the top grasp applies
  const ExecutionResult r = world.ExecuteGrasp(drop.X_WO, TopGrasp(drop.X_WO, {0.0, 0.0, 0.020}));
  EXPECT_EQ(r.reason, ExecutionOutcome::kHeld) << ExecutionOutcomeName(r.reason);
  EXPECT_LT(r.slip_m, kMaxSlip);
}

TEST(Execute, TwentySixNewtonsHoldTheNut) {
  const SimObject nut = MakeSimThesisObject(ThesisObject::kHexNut);
  PhysicsWorld world(nut, FlatTable());
  const Eigen::Isometry3d X_WO = FlatPose();
  const ExecutionResult r = world.ExecuteGrasp(X_WO, TopGrasp(X_WO, {0.0, 0.0, 0.014}));
  EXPECT_EQ(r.reason, ExecutionOutcome::kHeld) << ExecutionOutcomeName(r.reason);
  EXPECT_LT(r.slip_m, kMaxSlip);
  EXPECT_LT(r.slip_angle_rad, kMaxSlipAngle);
  EXPECT_NEAR(r.jaw_opening_m, 0.055, kGraspPlacementTol);  // across flats
}

TEST(Execute, AWeakGripLetsTheNutSlip) {
  // 2 jaws × μ 1.0 × 1.5 N = 3 N of friction < 4.1 N of weight.
  SceneOptions scene = FlatTable();
  scene.gripper.grip_force_n = 1.5;
  PhysicsWorld world(MakeSimThesisObject(ThesisObject::kHexNut), scene);
  const Eigen::Isometry3d X_WO = FlatPose();
  ExecutionOptions slow_close;
  slow_close.close_time_s = 1.5;  // the damped jaws close at 1.5 N / 150 N·s/m = 1 cm/s
  const ExecutionResult r = world.ExecuteGrasp(X_WO, TopGrasp(X_WO, {0.0, 0.0, 0.014}), slow_close);
  EXPECT_FALSE(r.held);
  EXPECT_EQ(r.reason, ExecutionOutcome::kSlipped) << ExecutionOutcomeName(r.reason);
}

TEST(Execute, GraspBesideTheObjectFindsNothing) {
  PhysicsWorld world(MakeSimThesisObject(ThesisObject::kRectangularBlock), FlatTable());
  const Eigen::Isometry3d X_WO = FlatPose();
  // Jaw edge (51 mm from tc along y_G = x_O) 5 cm beyond the block's 42.5 mm half length.
  const ExecutionResult r = world.ExecuteGrasp(X_WO, TopGrasp(X_WO, {0.0425 + 0.051 + 0.05, 0.0, 0.020}));
  EXPECT_FALSE(r.held);
  EXPECT_EQ(r.reason, ExecutionOutcome::kNothingBetweenJaws) << ExecutionOutcomeName(r.reason);
}

TEST(Execute, TipCentreBelowTheTableHitsIt) {
  PhysicsWorld world(MakeSimThesisObject(ThesisObject::kRectangularBlock), FlatTable());
  const Eigen::Isometry3d X_WO = FlatPose();
  const ExecutionResult r = world.ExecuteGrasp(X_WO, TopGrasp(X_WO, {0.0, 0.0, -0.010}));
  EXPECT_FALSE(r.held);
  EXPECT_EQ(r.reason, ExecutionOutcome::kJawHitTable) << ExecutionOutcomeName(r.reason);
  ASSERT_FALSE(r.contacts.empty());
  EXPECT_EQ(r.contacts.front().phase, "approach");
  EXPECT_EQ(r.contacts.front().surface_geom, "table");
  EXPECT_GT(r.contacts.front().max_normal_force_n, ExecutionOptions{}.table_hit_force_n);
}

TEST(Options, BadValuesNameTheField) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  SceneOptions scene;
  scene.gripper.grip_force_n = -1.0;
  try {
    PhysicsWorld world(block, scene);
    FAIL() << "accepted a negative grip force";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("gripper.grip_force_n"), std::string::npos) << e.what();
  }
  SceneOptions bumps;
  bumps.playfield.bump_height_max_m = 0.1;
  EXPECT_THROW(PhysicsWorld(block, bumps), InvalidArgumentError);
  PhysicsWorld world(block, FlatTable());
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.linear()(0, 0) = 2.0;
  EXPECT_THROW(world.DropFrom(bad), InvalidArgumentError);
  EXPECT_THROW(RunDrops(block, FlatTable(), 1, -1), InvalidArgumentError);
}

TEST(Options, PlayfieldIsInTheModelOnlyWhenAsked) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  EXPECT_NE(PhysicsWorld(block, SceneOptions{}).Mjcf().find("bump_0"), std::string::npos);
  EXPECT_EQ(PhysicsWorld(block, FlatTable()).Mjcf().find("bump_0"), std::string::npos);
  EXPECT_NE(PhysicsWorld(block, FlatTable()).Mjcf().find("black_cloth"), std::string::npos);
}

}  // namespace
}  // namespace grasp

#include "grasp/sim/physics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/eigen_expect.hpp"
#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/mesh.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/core/random.hpp"
#include "grasp/sim/sim_object.hpp"

using grasp::testing::ExactlyEqual;
using grasp::testing::ThrowsWithMessage;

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
// "Most" playfield drops end tilted: more than half (measured on the 6–16 mm
// playfield: 131 of 200 blocks, 66 %; a 12-drop sample of that rate falls
// below a half with probability ~7 %; the seeded sample below has 11 of 12).
constexpr double kMinTiltedShare = 0.5;
// A 26 N grip may let the object move in the gripper by at most 1 mm / 1°
// from the end of closing to the end of the hold (measured: ~0.1 mm).
constexpr double kMaxSlip = 0.001;
constexpr double kMaxSlipAngle = 1.0 * kDeg;
// Where the held object sits in G: within 2 mm of where it was grasped.
constexpr double kGraspPlacementTol = 0.002;

SceneOptions FlatTable() {
  SceneOptions scene;
  scene.cell.table.surface = TableSurface::kFlatTable;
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
  ASSERT_TRUE(std::filesystem::exists(dir / "masses.json")) << "no YCB objects at " << dir << " (../shared beside the checkout)";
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
  scene.cell.gripper.grip_force_n = 1.5;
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

TEST(Execute, JawsCannotBeForcedPastTheirRange) {
  // The block turned 35° about the approach under jaws that close across it:
  // 57 cos 35° + 85 sin 35° = 95 mm of block between 70 mm jaws. The plates
  // come down on its top; they must not be pushed open past their 70 mm, and
  // the block is not held.
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  PhysicsWorld world(block, FlatTable());
  const Eigen::Isometry3d X_WO = FlatPose();
  Eigen::Isometry3d X_WO_turned = X_WO;
  X_WO_turned.linear() = X_WO.linear() * Eigen::AngleAxisd(35.0 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const ExecutionResult r = world.ExecuteGrasp(X_WO, TopGrasp(X_WO_turned, {0.0, 0.0, 0.020}));
  const double max_opening = SceneOptions{}.cell.gripper.max_opening_m;
  EXPECT_LE(r.jaw_opening_m, max_opening + 0.0005);
  EXPECT_FALSE(r.held) << ExecutionOutcomeName(r.reason) << ", jaws " << r.jaw_opening_m << " m apart";
}

TEST(Execute, AHeldVerdictNeedsTheJawsWithinTheirRange) {
  // The same grasp with a soft travel limit (0.1 s instead of two steps): the
  // block pushes the plates apart and is carried wedged between their edges.
  // That is not a grasp these jaws can make: jaws_forced_open, not held.
  SceneOptions scene = FlatTable();
  scene.jaws.jaw_limit_timeconst_s = 0.1;
  PhysicsWorld world(MakeSimThesisObject(ThesisObject::kRectangularBlock), scene);
  const Eigen::Isometry3d X_WO = FlatPose();
  Eigen::Isometry3d X_WO_turned = X_WO;
  X_WO_turned.linear() = X_WO.linear() * Eigen::AngleAxisd(35.0 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const ExecutionResult r = world.ExecuteGrasp(X_WO, TopGrasp(X_WO_turned, {0.0, 0.0, 0.020}));
  EXPECT_GT(r.jaw_opening_m, scene.cell.gripper.max_opening_m + 0.0005);
  EXPECT_FALSE(r.held);
  EXPECT_EQ(r.reason, ExecutionOutcome::kJawsForcedOpen) << ExecutionOutcomeName(r.reason);
}

// A tall, tapering, heavy object of our own (issue 13): a square frustum 62 mm
// across at the bottom, 50 mm at the top, 150 mm tall, 0.6 kg, standing.
SimObject TallTaperedObject() {
  TriangleMesh mesh = MakeBoxMesh(Eigen::AlignedBox3d(Eigen::Vector3d(-0.031, -0.031, 0.0),
                                                      Eigen::Vector3d(0.031, 0.031, 0.150)));
  for (Eigen::Index i = 0; i < mesh.vertices.cols(); ++i) {
    if (mesh.vertices(2, i) > 0.0) mesh.vertices.col(i).head<2>() *= 0.050 / 0.062;
  }
  return MakeSimObject("tall_tapered", mesh, {mesh}, 0.6);
}

TEST(Execute, TheArmStopsWhenTheHousingPressesOnATallObject) {
  // Grasped across its ~60 mm with the tips 5 mm above the table, as a planner
  // that checks the gripper against the table only grasps it: the plates are
  // 60 mm deep, so the housing comes down 85 mm into the object's top. An arm
  // that drove on regardless (housing_hit_force_n = 1 MN; before, no limit) would press
  // the object tens of millimetres into the table with kilonewtons (the soft
  // contact gives way) and lose it: the issue's object that "slid down through
  // the closed jaws". The arm stops instead (housing_hit_object), as a real
  // arm's protective stop would; with the tips raised until the housing clears
  // the top by 2 mm (as the contact planner raises the thesis planner's
  // grasps), the object is held where it was grasped.
  const SimObject object = TallTaperedObject();
  PhysicsWorld world(object, FlatTable());
  const Eigen::Isometry3d X_WO = FlatPose();
  const double depth = SceneOptions{}.cell.gripper.jaw_depth_m;
  const GraspCommand low = TopGrasp(X_WO, {0.0, 0.0, 0.005});
  ExecutionOptions drive_on;
  drive_on.housing_hit_force_n = 1e6;  // the most it takes: no stop
  const ExecutionResult pressed = world.ExecuteGrasp(X_WO, low, drive_on);
  EXPECT_FALSE(pressed.held);
  EXPECT_GT(pressed.housing_force_n, 1000.0);
  // X_GO's z is how far the object's origin (its bottom face's centre) lies
  // below the tips along z_G: 5 mm where it was grasped.
  EXPECT_GT(pressed.X_GO.translation().z() - 0.005, 0.030) << "pressed into the table";

  const ExecutionResult stopped = world.ExecuteGrasp(X_WO, low);
  EXPECT_FALSE(stopped.held);
  EXPECT_EQ(stopped.reason, ExecutionOutcome::kHousingHitObject) << ExecutionOutcomeName(stopped.reason);
  EXPECT_GT(stopped.housing_force_n, ExecutionOptions{}.housing_hit_force_n);
  EXPECT_LT(stopped.housing_force_n, 1000.0);

  const double clear_tip = 0.150 + 0.002 - depth;
  const ExecutionResult clear = world.ExecuteGrasp(X_WO, TopGrasp(X_WO, {0.0, 0.0, clear_tip}));
  EXPECT_EQ(clear.housing_force_n, 0.0);
  EXPECT_TRUE(clear.held) << ExecutionOutcomeName(clear.reason);
  EXPECT_LT(clear.slip_m, kMaxSlip);
  EXPECT_NEAR(clear.X_GO.translation().z(), clear_tip, kGraspPlacementTol);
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
  scene.cell.gripper.grip_force_n = -1.0;
  EXPECT_TRUE(
      ThrowsWithMessage<InvalidArgumentError>([&] { PhysicsWorld world(block, scene); }, "gripper.grip_force_n"));
  SceneOptions bumps;
  bumps.cell.table.playfield.bump_height_max_m = 0.1;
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

TEST(Repeatability, SameSeedSamePerturbationAndTheRequestedSpread) {
  GraspCommand command;
  command.X_WG.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  command.X_WG.translation() = Eigen::Vector3d(-0.55, 0.02, 0.03);
  command.approach_point_W = command.X_WG * Eigen::Vector3d(0, 0, -0.045);
  const RepeatabilityOptions options{0.001, 0.01};
  Rng a(9), b(9);
  const GraspCommand pa = PerturbGraspCommand(command, options, a);
  const GraspCommand pb = PerturbGraspCommand(command, options, b);
  EXPECT_TRUE(ExactlyEqual(pa.X_WG.matrix(), pb.X_WG.matrix()));
  EXPECT_TRUE(ExactlyEqual(pa.approach_point_W, pb.approach_point_W));
  EXPECT_FALSE(ExactlyEqual(pa.X_WG.matrix(), command.X_WG.matrix()));
  // The approach point moves rigidly with the tip frame.
  EXPECT_NEAR((pa.X_WG.inverse() * pa.approach_point_W - Eigen::Vector3d(0, 0, -0.045)).norm(), 0.0, 1e-12);

  // Sample standard deviations of 4000 draws per axis: within 5 % of the
  // requested ones (the standard error of a sample deviation is σ/sqrt(2n),
  // 1.1 %, so 5 % is more than 4 standard errors).
  constexpr int kDraws = 4000;
  constexpr double kSpreadTol = 0.05;
  Rng rng(2026);
  Eigen::Array3d sum_p2 = Eigen::Array3d::Zero(), sum_r2 = Eigen::Array3d::Zero();
  for (int i = 0; i < kDraws; ++i) {
    const GraspCommand p = PerturbGraspCommand(command, options, rng);
    const Eigen::Isometry3d delta = command.X_WG.inverse() * p.X_WG;
    const Eigen::AngleAxisd aa(delta.linear());
    sum_p2 += delta.translation().array().square();
    sum_r2 += (aa.angle() * aa.axis()).array().square();
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(std::sqrt(sum_p2[k] / kDraws), options.position_stddev_m, kSpreadTol * options.position_stddev_m);
    EXPECT_NEAR(std::sqrt(sum_r2[k] / kDraws), options.rotation_stddev_rad, kSpreadTol * options.rotation_stddev_rad);
  }
}

TEST(Repeatability, ZeroDrawsNothingAndBadValuesNameTheField) {
  GraspCommand command;
  command.approach_point_W = Eigen::Vector3d(0, 0, 0.05);
  Rng rng(3), untouched(3);
  const GraspCommand same = PerturbGraspCommand(command, {0.0, 0.0}, rng);
  EXPECT_TRUE(ExactlyEqual(same.X_WG.matrix(), command.X_WG.matrix()));
  EXPECT_EQ(rng.Uniform01(), untouched.Uniform01());  // no draw was made
  // The defaults are the thesis's sizes (Tables 9-2, 9-3 in quadrature).
  // The defaults are rounded (0.27 mm, 6.9 mrad): within 0.01 mm and 0.1 mrad of the quadrature.
  EXPECT_NEAR(RepeatabilityOptions{}.position_stddev_m, std::sqrt(0.318 * 0.318 - 0.167 * 0.167) * 1e-3, 1e-5);
  EXPECT_NEAR(RepeatabilityOptions{}.rotation_stddev_rad, std::sqrt(0.008 * 0.008 - 0.004 * 0.004), 1e-4);
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] {
        PerturbGraspCommand(command, {-1e-3, 0.0}, rng);
      },
      "repeatability.position_stddev_m"));
  EXPECT_THROW(PerturbGraspCommand(command, {0.0, NAN}, rng), InvalidArgumentError);
}

TEST(Tilts, SummaryCountsPercentilesAndHistogram) {
  std::vector<DropResult> drops(5);
  const double tilts[] = {0.0, 2.0, 10.0, 20.0, 60.0};
  for (int i = 0; i < 5; ++i) {
    drops[static_cast<std::size_t>(i)].tilt_rad = tilts[i] * kDeg;
    drops[static_cast<std::size_t>(i)].settled = i != 4;
  }
  const TiltDistribution d = SummarizeTilts(drops);
  EXPECT_EQ(d.drops, 5);
  EXPECT_EQ(d.settled, 4);
  EXPECT_EQ(d.tilted, 3);  // > 5°
  // Order statistics of exact degree inputs: rounding of the degree → radian conversion only.
  EXPECT_NEAR(d.min_rad, 0.0, 1e-12);
  EXPECT_NEAR(d.median_rad, 10.0 * kDeg, 1e-12);
  EXPECT_NEAR(d.p25_rad, 2.0 * kDeg, 1e-12);
  EXPECT_NEAR(d.p90_rad, (20.0 + 0.6 * 40.0) * kDeg, 1e-12);  // between the 4th and 5th order statistics
  EXPECT_NEAR(d.max_rad, 60.0 * kDeg, 1e-12);
  EXPECT_NEAR(d.mean_rad, 18.4 * kDeg, 1e-12);
  ASSERT_EQ(d.counts.size(), 10u);
  EXPECT_EQ(d.counts[0], 2);  // 0° and 2°
  EXPECT_EQ(d.counts[2], 1);  // 10°
  EXPECT_EQ(d.counts[4], 1);  // 20°
  EXPECT_EQ(d.counts[9], 1);  // 60°: the last bin takes everything above
  EXPECT_EQ(SummarizeTilts({}).drops, 0);
  EXPECT_THROW(SummarizeTilts(drops, 0.1, 0.0), InvalidArgumentError);
  EXPECT_THROW(SummarizeTilts(drops, 0.1, 0.1, 0), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp

namespace grasp {
namespace {

// MuJoCo 2.2.2 compiles a mesh in time quadratic in its vertices (a 10^6-
// triangle sphere took hours in `sim drop`): a piece above the limit reaches
// MuJoCo reduced to its own hull-relevant vertices, with the support function
// (what collision uses) within a fraction of a millimetre; below the limit
// the vertices are passed unchanged.
TEST(MujocoCollisionVertices, ReducesAHugePieceKeepingItsSupportFunction) {
  Rng rng(5);
  constexpr Eigen::Index kCount = 100000;
  constexpr double kRadius = 0.03;
  Eigen::Matrix3Xd sphere(3, kCount);
  for (Eigen::Index i = 0; i < kCount; ++i) sphere.col(i) = kRadius * rng.UnitVector();
  const Eigen::Matrix3Xd kept = internal::MujocoCollisionVertices(sphere, 20000);
  EXPECT_LE(kept.cols(), 20000);
  EXPECT_GE(kept.cols(), 5000);  // not thrown away wholesale
  // Every kept point is an input vertex (so the hull can only shrink).
  for (Eigen::Index k = 0; k < kept.cols(); k += 97) {
    // an input vertex kept unchanged: only the norm's rounding (ulps of the radius).
    EXPECT_NEAR(kept.col(k).norm(), kRadius, 1e-15);
  }
  // Support function: in any direction the kept hull reaches within 0.2 mm of the full one.
  double worst = 0.0;
  for (int d = 0; d < 300; ++d) {
    const Eigen::Vector3d dir = rng.UnitVector();
    const double full = (dir.transpose() * sphere).maxCoeff();
    const double reduced = (dir.transpose() * kept).maxCoeff();
    // 1e-15 m: the kept points are input points; rounding of the dot products only.
    EXPECT_LE(reduced, full + 1e-15);
    worst = std::max(worst, full - reduced);
  }
  EXPECT_LT(worst, 0.2e-3) << "support function lost " << worst * 1e3 << " mm";
}

TEST(MujocoCollisionVertices, LeavesANormalPieceExactlyAsGiven) {
  const SimObject cube = MakeSimThesisObject(ThesisObject::kCube);
  for (const TriangleMesh& piece : cube.collision_pieces_O) {
    const Eigen::Matrix3Xd passed = internal::MujocoCollisionVertices(piece.vertices);
    ASSERT_EQ(passed.cols(), piece.vertices.cols());
    EXPECT_TRUE(passed == piece.vertices);
  }
}

}  // namespace
}  // namespace grasp

#include "grasp/workcell/trial.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/eigen_expect.hpp"
#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/mesh.hpp"
#include "grasp/core/surface_sampling.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/sim/physics.hpp"
#include "grasp/sim/sim_object.hpp"
#include "grasp/workcell/oracle_cloud.hpp"
#include "grasp/workcell/trial.hpp"
#include "grasp/workcell/trial_geometry.hpp"
#include "test_objects.hpp"

using grasp::testing::ExactlyEqual;
using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

// Sampled points lie on the transformed triangles up to rounding. [m]
constexpr double kOnSurfaceTolM = 1e-9;

SceneOptions FlatScene() {
  SceneOptions scene;
  scene.cell.table.surface = TableSurface::kFlatTable;
  return scene;
}

TEST(BoxMesh, IsClosedAndOutward) {
  const TriangleMesh box = testing::BoxMesh({0.1, 0.2, 0.3});
  // 1e-12: a dozen triangles' terms of size ~0.01, rounding only.
  EXPECT_NEAR(SignedVolume(box), 0.006, 1e-12);
  EXPECT_NEAR(SurfaceArea(box), 2 * (0.02 + 0.03 + 0.06), 1e-12);
}

TEST(OracleCloud, LiesOnTheSettledSurfaceAboveTheTable) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  PhysicsWorld world(block, {});
  Rng drop_rng(3);
  const DropResult drop = world.Drop(drop_rng);
  Rng rng(5);
  const PointCloud cloud = OracleCloud(block, drop.X_WO, {}, rng);
  const TriangleMesh mesh_W = TransformMesh(drop.X_WO, block.visual_mesh_O);
  const auto expected = static_cast<double>(PointCountForDensity(SurfaceArea(block.visual_mesh_O), ThesisCloudDensityPerM2()));
  ASSERT_TRUE(cloud.has_normals());
  EXPECT_LE(static_cast<double>(cloud.size()), expected);
  EXPECT_GT(static_cast<double>(cloud.size()), 0.5 * expected);  // the block shows most of its surface
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    ASSERT_GT(cloud.points(2, i), 0.0) << "point " << i;
    ASSERT_LT(DistanceToMesh(mesh_W, cloud.points.col(i)), kOnSurfaceTolM) << "point " << i;
    // normalised in double: ulps of 1.
    ASSERT_NEAR(cloud.normals.col(i).norm(), 1.0, 1e-12);
  }
}

TEST(OracleCloud, CutsAtTheTable) {
  const SimObject cube = MakeSimObject("box", testing::BoxMesh({0.05, 0.05, 0.05}),
                                       {testing::BoxMesh({0.05, 0.05, 0.05})}, 0.1);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // centred on the table top: the lower half is below
  Rng rng(1);
  const PointCloud cloud = OracleCloud(cube, X_WO, {.num_points = 6000}, rng);
  // Top face (1/6) + upper halves of the sides (2/6): about 3000 points.
  EXPECT_GT(cloud.size(), 2700u);
  EXPECT_LT(cloud.size(), 3300u);
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) ASSERT_GT(cloud.points(2, i), 0.0);
}

TEST(OracleCloud, RejectsBadDensity) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  Rng rng(1);
  EXPECT_THROW(OracleCloud(block, Eigen::Isometry3d::Identity(), {.density_per_m2 = NAN}, rng), InvalidArgumentError);
}

TEST(OracleTrial, BlockOnTheFlatTableIsHeld) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  const TrialRecord record = RunTrial(block, FlatScene(), 1);
  EXPECT_EQ(record.seed, 1u);
  EXPECT_EQ(record.object, "block");
  EXPECT_EQ(record.surface, TableSurface::kFlatTable);
  EXPECT_EQ(record.status, TrialStatus::kOk) << record.plan_summary;
  EXPECT_TRUE(record.held) << record.reason;
  EXPECT_TRUE(record.reason.empty());
  ASSERT_TRUE(record.grasp.has_value());
  ASSERT_TRUE(record.execution.has_value());
  EXPECT_GT(record.execution->lift_m, 0.05);
  EXPECT_EQ(record.attempts, 1);
  EXPECT_GT(record.cloud_points, 0u);
  EXPECT_LE(record.alternatives.size(), 2u);
}

TEST(OracleTrial, SameSeedSameRecordBitForBit) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  PhysicsWorld world(block, {});
  const TrialRecord a = RunTrial(world, block, 11);
  const TrialRecord b = RunTrial(world, block, 11);
  const TrialRecord other = RunTrial(world, block, 12);
  EXPECT_TRUE(ExactlyEqual(a.drop.X_WO.matrix(), b.drop.X_WO.matrix()));
  EXPECT_FALSE(ExactlyEqual(a.drop.X_WO.matrix(), other.drop.X_WO.matrix()));
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.held, b.held);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.rejected, b.rejected);
  EXPECT_EQ(a.cloud_points, b.cloud_points);
  ASSERT_EQ(a.grasp.has_value(), b.grasp.has_value());
  if (a.grasp) {
    EXPECT_TRUE(ExactlyEqual(a.grasp->pose.X_WG.matrix(), b.grasp->pose.X_WG.matrix()));
    EXPECT_EQ(a.grasp->candidate.grip_val, b.grasp->candidate.grip_val);
    ASSERT_TRUE(a.execution && b.execution);
    EXPECT_TRUE(ExactlyEqual(a.execution->X_GO.matrix(), b.execution->X_GO.matrix()));
  }
}

TEST(OracleTrial, GeometryIsWhatThePlannerPlannedOnAndChangesNothing) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  PhysicsWorld world(block, {});
  TrialOptions options;
  options.max_tumbles = 2;
  for (const std::uint64_t seed : {std::uint64_t{7}, std::uint64_t{8}}) {
    TrialGeometry geometry;
    geometry.cloud_W.points = Eigen::Matrix3Xd::Zero(3, 5);  // overwritten, not appended to
    const TrialRecord with = RunTrial(world, block, seed, options, geometry);
    const TrialRecord without = RunTrial(world, block, seed, options);
    EXPECT_TRUE(ExactlyEqual(with.drop.X_WO.matrix(), without.drop.X_WO.matrix()));
    EXPECT_EQ(with.held, without.held);
    EXPECT_EQ(with.rejected, without.rejected);
    ASSERT_EQ(with.grasp.has_value(), without.grasp.has_value());
    ASSERT_TRUE(with.execution && without.execution);
    EXPECT_TRUE(ExactlyEqual(with.execution->X_GO.matrix(), without.execution->X_GO.matrix()));
    // The cloud and hull of the last attempt: the record's counts, and the grasp's facet and contacts on them.
    EXPECT_EQ(geometry.cloud_W.size(), with.cloud_points);
    EXPECT_EQ(geometry.hull.facets.size(), with.hull_facets);
    ASSERT_TRUE(with.grasp);
    const GraspCandidate& c = with.grasp->candidate;
    ASSERT_GE(c.facet, 0);
    ASSERT_LT(static_cast<std::size_t>(c.facet), geometry.hull.facets.size());
    const HullFacet& facet = geometry.hull.facets[static_cast<std::size_t>(c.facet)];
    EXPECT_NEAR((facet.normal - c.normal).norm(), 0.0, 1e-12);
    EXPECT_NEAR(facet.normal.dot(c.p_facet) + facet.offset, 0.0, 1e-9);
    ASSERT_GE(c.opposite_point, 0);
    EXPECT_TRUE(ExactlyEqual(geometry.hull.points.col(c.opposite_point).eval(), c.p_opposite));
  }
}

TEST(OracleTrial, DropAndObserveIsTheTrialsFirstAttempt) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  PhysicsWorld world(block, {});
  const OracleObservation observation = DropAndObserve(world, block, 4);
  const TrialRecord record = RunTrial(world, block, 4);
  EXPECT_TRUE(ExactlyEqual(observation.drop.X_WO.matrix(), record.drop.X_WO.matrix()));
  EXPECT_EQ(observation.cloud_W.size(), record.cloud_points);
}

TEST(OracleTrial, HundredMillimetreCubeIsTooWide) {
  const SimObject cube = MakeSimObject("cube100", testing::BoxMesh({0.1, 0.1, 0.1}),
                                       {testing::BoxMesh({0.1, 0.1, 0.1})}, 0.5);
  const TrialRecord record = RunTrial(cube, FlatScene(), 2);
  EXPECT_EQ(record.status, TrialStatus::kNoGrasp);
  EXPECT_EQ(record.reason, "too_wide") << record.plan_summary;
  EXPECT_FALSE(record.held);
  EXPECT_FALSE(record.grasp.has_value());
  EXPECT_FALSE(record.execution.has_value());
  EXPECT_GT(record.rejected[static_cast<std::size_t>(Constraint::kTooWide)], 0u);
}

TEST(OracleTrial, TumblingRedropsAndCountsAttempts) {
  const SimObject cube = MakeSimObject("cube100", testing::BoxMesh({0.1, 0.1, 0.1}),
                                       {testing::BoxMesh({0.1, 0.1, 0.1})}, 0.5);
  TrialOptions options;
  options.max_tumbles = 2;
  const TrialRecord record = RunTrial(cube, FlatScene(), 2, options);
  EXPECT_EQ(record.status, TrialStatus::kNoGrasp);  // no pose of it fits the 70 mm jaws
  EXPECT_EQ(record.attempts, 3);
}

TEST(OracleTrial, BadOptionsNameTheField) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  TrialOptions options;
  options.max_alternatives = -1;
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { RunTrial(block, FlatScene(), 1, options); },
                                                      "max_alternatives"));
  EXPECT_THROW(TrialPlannerFromName("random"), InvalidArgumentError);
  EXPECT_THROW(TableSurfaceFromName("sand"), InvalidArgumentError);
  EXPECT_EQ(TableSurfaceFromName(TableSurfaceName(TableSurface::kFlatTable)), TableSurface::kFlatTable);
}

bool TouchedABump(const TrialRecord& record) {
  if (!record.execution) return false;
  for (const auto& c : record.execution->contacts) {
    if (c.surface_geom.rfind("bump_", 0) == 0) return true;
  }
  return false;
}

// The property itself, on every seed of a range rather than on seeds picked
// from a results run: a planner that knows the playfield never sends the
// gripper onto a bump (the executed gripper touches no bump geom), on the very
// drops where the blind planner does. The range must hold at least one blind
// bump hit, or the test would show nothing (it fails then, saying so).
// Release ~0.4 s per trial, ~10x under ASan.
TEST(OracleTrial, KnowingThePlayfieldAvoidsTheBumps) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  PhysicsWorld world(block, SceneOptions{});
  TrialOptions naive;
  naive.planner_knows_support = false;
  int blind_hits = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const TrialRecord blind = RunTrial(world, block, seed, naive);
    EXPECT_FALSE(blind.planner_support);
    blind_hits += TouchedABump(blind) ? 1 : 0;

    const TrialRecord aware = RunTrial(world, block, seed);  // default: the planner knows the playfield
    EXPECT_TRUE(aware.planner_support);
    EXPECT_EQ(aware.surface, TableSurface::kPlayfield);
    // The same drop: only the planner's knowledge differs.
    EXPECT_TRUE(ExactlyEqual(aware.drop.X_WO.matrix(), blind.drop.X_WO.matrix())) << "seed " << seed;
    EXPECT_FALSE(TouchedABump(aware)) << "seed " << seed << ": " << aware.reason << ", " << aware.plan_summary;
    EXPECT_NE(aware.reason, "jaw_hit_table") << "seed " << seed;
  }
  EXPECT_GE(blind_hits, 1) << "no blind plan hit a bump in seeds 1-4: the test shows nothing; widen the range";
}

TEST(OracleTrial, RepeatabilityNoiseIsSeededAndOffByChoice) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  PhysicsWorld world(block, FlatScene());
  TrialOptions options;
  options.execution.hold_time_s = 0.0;  // the command is what matters here
  const TrialRecord a = RunTrial(world, block, 3, options);
  const TrialRecord b = RunTrial(world, block, 3, options);
  ASSERT_TRUE(a.grasp && a.X_WG_executed && b.X_WG_executed);
  EXPECT_TRUE(a.planner_support);  // the table plane, with the support collision's clearance
  // The same draws give the same error δ = X_WG⁻¹ X_WG_executed, bit for bit.
  EXPECT_TRUE(a.X_WG_executed->matrix() == b.X_WG_executed->matrix());
  const Eigen::Isometry3d delta = a.grasp->pose.X_WG.inverse() * *a.X_WG_executed;
  // Within 6 σ of the thesis sizes (a 6σ miss on one of 6 axes: p < 1e-8).
  EXPECT_GT(delta.translation().norm(), 0.0);
  EXPECT_LT(delta.translation().norm(), 6.0 * std::sqrt(3.0) * options.repeatability.position_stddev_m);
  EXPECT_LT(Eigen::AngleAxisd(delta.linear()).angle(),
            6.0 * std::sqrt(3.0) * options.repeatability.rotation_stddev_rad);
  options.repeatability = {0.0, 0.0};
  const TrialRecord exact = RunTrial(world, block, 3, options);
  ASSERT_TRUE(exact.X_WG_executed.has_value());
  EXPECT_TRUE(ExactlyEqual(*exact.X_WG_executed, exact.grasp->pose.X_WG));
  options.repeatability.rotation_stddev_rad = -1.0;
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { RunTrial(world, block, 3, options); },
                                                      "repeatability.rotation_stddev_rad"));
}

TEST(OracleTrial, PlayfieldSupportIsTheBumps) {
  const std::optional<SupportSurface> support = SupportSurfaceOf(TableModel{});
  const std::vector<PlayfieldBump> bumps = MakePlayfieldBumps(PlayfieldOptions{});
  ASSERT_EQ(support->spheres.size(), bumps.size());
  // The planner's height over two points against the bumps' own sphere tops, computed here.
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(-0.545, 0.0), Eigen::Vector2d(-0.53, 0.013)}) {
    double top = 0.0;
    for (const PlayfieldBump& b : bumps) {
      const double d2 = (p - b.centre_W.head<2>()).squaredNorm();
      if (d2 < b.radius_m * b.radius_m) top = std::max(top, b.centre_W.z() + std::sqrt(b.radius_m * b.radius_m - d2));
    }
    // 1e-15 m: the same sphere-cap formula, an ulp of 0.05 m is 7e-18.
    EXPECT_NEAR(SupportHeightAt(*support, p), top, 1e-15);
  }
  EXPECT_EQ(support->plane_z_m, 0.0);
  SceneOptions flat;
  flat.cell.table.surface = TableSurface::kFlatTable;
  EXPECT_TRUE(SupportSurfaceOf(flat.cell.table).spheres.empty());
  EXPECT_EQ(SupportSurfaceOf(flat.cell.table).plane_z_m, 0.0);
}

// Every field of two records that must be equal bit for bit (all but the timings).
void ExpectSameRecord(const TrialRecord& a, const TrialRecord& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_TRUE(a.drop.X_WO.matrix() == b.drop.X_WO.matrix());
  EXPECT_EQ(a.cloud_points, b.cloud_points);
  EXPECT_EQ(a.hull_facets, b.hull_facets);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.rejected, b.rejected);
  EXPECT_EQ(a.candidates, b.candidates);
  EXPECT_EQ(a.feasible, b.feasible);
  EXPECT_EQ(a.plan_summary, b.plan_summary);
  ASSERT_EQ(a.grasp.has_value(), b.grasp.has_value());
  if (a.grasp) {
    EXPECT_TRUE(a.grasp->pose.X_WG.matrix() == b.grasp->pose.X_WG.matrix())
        << "tip centre differs by " << (a.grasp->candidate.tip_centre - b.grasp->candidate.tip_centre).transpose();
    EXPECT_TRUE(a.grasp->candidate.tip_centre == b.grasp->candidate.tip_centre);
    EXPECT_EQ(a.grasp->candidate.grip_val, b.grasp->candidate.grip_val);
    EXPECT_EQ(a.grasp->candidate.facet_area_m2, b.grasp->candidate.facet_area_m2);
  }
  ASSERT_EQ(a.alternatives.size(), b.alternatives.size());
  for (std::size_t i = 0; i < a.alternatives.size(); ++i) {
    EXPECT_TRUE(a.alternatives[i].pose.X_WG.matrix() == b.alternatives[i].pose.X_WG.matrix()) << "alternative " << i;
  }
  ASSERT_EQ(a.X_WG_executed.has_value(), b.X_WG_executed.has_value());
  if (a.X_WG_executed) {
    EXPECT_TRUE(a.X_WG_executed->matrix() == b.X_WG_executed->matrix());
  }
  ASSERT_EQ(a.execution.has_value(), b.execution.has_value());
  if (a.execution) {
    EXPECT_EQ(a.execution->held, b.execution->held);
    EXPECT_TRUE(a.execution->X_GO.matrix() == b.execution->X_GO.matrix());
    EXPECT_EQ(a.execution->slip_m, b.execution->slip_m);
  }
}

// trial.hpp promises a record that depends on (object, scene, seed, options)
// only. Run the same trials twice with other work in between — trials of other
// objects on the other surface, hulls of other clouds, a churned heap — and in
// the other order the second time; every record must come back bit for bit.
// (The hull's output once depended on where CGAL's quickhull happened to
// allocate its vertices; see cgal_hull.cpp.)
TEST(OracleTrial, RecordDoesNotDependOnProcessHistory) {
  const SimObject block = MakeSimThesisObject(ThesisObject::kRectangularBlock);
  const SimObject cube = MakeSimObject("cube40", testing::BoxMesh({0.04, 0.04, 0.04}),
                                       {testing::BoxMesh({0.04, 0.04, 0.04})}, 0.1);
  TrialOptions antipodal;
  antipodal.planner = TrialPlanner::kAntipodal;
  antipodal.antipodal.samples = 300;  // enough to find a grasp on the block; keeps the test quick
  const TrialRecord flat_first = RunTrial(block, FlatScene(), 3);
  const TrialRecord playfield_first = RunTrial(block, SceneOptions{}, 5);
  const TrialRecord antipodal_first = RunTrial(block, FlatScene(), 7, antipodal);

  // Other work: other objects, scenes and seeds, other hulls, and a heap with
  // holes of many sizes (allocation addresses differ from the first runs).
  std::vector<std::vector<double>> churn;
  for (int i = 0; i < 200; ++i) churn.emplace_back(static_cast<std::size_t>(17 * i % 977 + 1), 1.0);
  for (std::size_t i = 0; i < churn.size(); i += 2) churn[i] = std::vector<double>();
  (void)RunTrial(cube, SceneOptions{}, 9);
  (void)RunTrial(cube, FlatScene(), 10, antipodal);
  Rng rng(99);
  const TriangleMesh cube_mesh = testing::BoxMesh({0.03, 0.05, 0.07});
  for (int i = 0; i < 3; ++i) {
    (void)ComputeConvexHull(SampleSurface(cube_mesh, {.num_points = static_cast<std::size_t>(500 + 300 * i)}, rng).points);
  }

  // Again, in the other order, each in a new world.
  const TrialRecord antipodal_again = RunTrial(block, FlatScene(), 7, antipodal);
  const TrialRecord playfield_again = RunTrial(block, SceneOptions{}, 5);
  const TrialRecord flat_again = RunTrial(block, FlatScene(), 3);
  ExpectSameRecord(flat_first, flat_again, "flat table, seed 3");
  ExpectSameRecord(playfield_first, playfield_again, "playfield, seed 5");
  ExpectSameRecord(antipodal_first, antipodal_again, "antipodal planner, seed 7");
  EXPECT_EQ(flat_first.status, TrialStatus::kOk) << "a record with a grasp compares more than one without";
}

TEST(TrialSummary, CountsOutcomesAndReasons) {
  TrialSummary summary;
  TrialRecord held;
  held.status = TrialStatus::kOk;
  held.held = true;
  TrialRecord slipped = held;
  slipped.held = false;
  slipped.reason = "slipped";
  TrialRecord hit = slipped;
  hit.reason = "jaw_hit_table";
  TrialRecord none;
  none.status = TrialStatus::kNoGrasp;
  none.reason = "too_wide";
  for (const auto* r : {&held, &held, &slipped, &hit, &none, &slipped}) summary.Add(*r);
  EXPECT_EQ(summary.trials, 6);
  EXPECT_EQ(summary.Line("block playfield"),
            "block playfield: 2/6 held, 1 no_grasp (1 too_wide), 3 failed (1 jaw_hit_table, 2 slipped)");
}

}  // namespace
}  // namespace grasp

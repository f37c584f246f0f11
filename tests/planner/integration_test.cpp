// The planner on real hulls (ComputeConvexHull) of sampled thesis objects and
// of the bundled clouds: the properties issue-level users rely on.
#include <algorithm>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "grasp/core/cloud_io.hpp"
#include "grasp/core/random.hpp"
#include "grasp/core/resting_pose.hpp"
#include "grasp/core/surface_sampling.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "test_shapes.hpp"

namespace grasp {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// ±0.5 mm noise on each face moves a measured width by up to ~1 mm; the 2 mm
// merging allowance can tilt a facet plane by up to ~2 mm over its span.
constexpr double kNoisyWidthTol = 0.0015;

PointCloud Sample(ThesisObject object, const Eigen::Isometry3d& X_WO, std::uint64_t seed, bool noisy) {
  const ObjectModel model = MakeThesisObject(object);
  Rng rng(seed);
  SurfaceSamplingOptions options;
  options.num_points = PointCountForDensity(SurfaceArea(model.mesh), ThesisCloudDensityPerM2());
  options.noise = noisy ? SurfaceNoise::kUniform : SurfaceNoise::kNone;
  return SampleSurface(TransformMesh(X_WO, model.mesh), options, rng);
}

PlanResult Plan(const Eigen::Matrix3Xd& points, const PlannerOptions& options = {}) {
  return PlanGrasps(testing::HullAboveTable(points, options), options);
}

bool NearAny(double w, std::initializer_list<double> widths, double tol) {
  return std::any_of(widths.begin(), widths.end(), [&](double x) { return std::abs(w - x) <= tol; });
}

TEST(PlannerOnClouds, BundledCloudsOfEveryThesisObjectAreGrasped) {
  // Expected widths of the classes that fit 70 mm jaws (docs/objects.md).
  struct Case {
    const char* file;
    std::initializer_list<double> widths;
  };
  const Case cases[] = {
      {"block_flat", {0.057}},           {"block_flat_noisy", {0.057}},
      {"block_tilted", {0.057, 0.040}},  {"block_tilted_noisy", {0.057, 0.040}},
      {"cube_flat", {0.0505}},           {"cube_tilted_noisy", {0.0505}},
      {"hex_nut_flat", {0.055}},         {"hex_nut_tilted_noisy", {0.055, 0.028}},
  };
  for (const auto& c : cases) {
    const std::string path = std::string(GRASP_SOURCE_DIR) + "/data/clouds/" + c.file + ".ply";
    const PlanResult r = Plan(ReadPointCloud(path).points);
    ASSERT_EQ(r.status, PlanStatus::kOk) << c.file << ": " << r.Summary();
    EXPECT_TRUE(NearAny(r.grasps.front().candidate.width_m, c.widths, kNoisyWidthTol))
        << c.file << ": width " << r.grasps.front().candidate.width_m;
  }
  for (const char* file : {"l_block_flat", "l_block_tilted_noisy", "t_block_flat", "t_block_tilted_noisy"}) {
    const std::string path = std::string(GRASP_SOURCE_DIR) + "/data/clouds/" + file + ".ply";
    const PlanResult r = Plan(ReadPointCloud(path).points);
    EXPECT_EQ(r.status, PlanStatus::kOk) << file << ": " << r.Summary();
  }
}

TEST(PlannerOnClouds, NoisyBlockStillYieldsA57Or40mmGrasp) {
  // Tilts up to 21°: beyond about 25° the 57 mm normals enter the modelling-
  // error band (55°–65° from z_w) and the 40 mm jaws would hit the table, so
  // the thesis would tumble the block instead (§6.4.6).
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const Eigen::Isometry3d X_WO = seed % 2 == 0
                                       ? RestingPoseFlat()
                                       : TiltedPose(MakeThesisObject(ThesisObject::kRectangularBlock).mesh,
                                                    (5.0 + 2.0 * seed) * kDeg, 5.0 * kDeg, 20.0 * seed * kDeg);
    const PlanResult r = Plan(Sample(ThesisObject::kRectangularBlock, X_WO, seed, true).points);
    ASSERT_EQ(r.status, PlanStatus::kOk) << "seed " << seed << ": " << r.Summary();
    EXPECT_TRUE(NearAny(r.grasps.front().candidate.width_m, {0.057, 0.040}, kNoisyWidthTol))
        << "seed " << seed << ": width " << r.grasps.front().candidate.width_m;
  }
}

TEST(PlannerOnClouds, ChosenGraspFollowsTranslationAndRotationAboutZ) {
  const ObjectModel block = MakeThesisObject(ThesisObject::kRectangularBlock);
  const Eigen::Matrix3Xd points =
      Sample(ThesisObject::kRectangularBlock, TiltedPose(block.mesh, 25 * kDeg, 10 * kDeg, 30 * kDeg), 7, true).points;
  const PlanResult base = Plan(points);
  ASSERT_EQ(base.status, PlanStatus::kOk);
  for (double yaw : {0.5, 1.7, -2.2}) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(0.12, 0.03, 0.0);
    const Eigen::Matrix3Xd moved = X * points;
    const PlanResult r = Plan(moved);
    ASSERT_EQ(r.status, PlanStatus::kOk);
    const auto& a = base.grasps.front().candidate;
    const auto& b = r.grasps.front().candidate;
    // The same facet/point pair, moved: the chosen contact geometry does not
    // depend on the frame. (The tip centre does for tilted facets: (6-44 … 6-46)
    // take the mid x/y extent in world axes.)
    // 1e-9: the moved cloud's coordinates are rounded after the rigid motion, and the hull's vertices with them.
    EXPECT_NEAR(a.width_m, b.width_m, 1e-9) << "yaw " << yaw;
    EXPECT_LT((X * a.p_opposite - b.p_opposite).norm(), 1e-9);
    EXPECT_LT((X.linear() * a.normal - b.normal).norm(), 1e-9);
    // The merged facet's polygon, and with it A_f and grip_val, can differ by a
    // sliver: rotating the cloud changes coordinates in their last bits, which
    // can move a vertex across the merging rules' thresholds (docs/hull.md).
    // Measured: up to 0.8 % of the facet area, 0.2 % of grip_val.
    EXPECT_NEAR(a.facet_area_m2, b.facet_area_m2, 0.01 * a.facet_area_m2);
    EXPECT_NEAR(a.grip_val, b.grip_val, 0.005 * a.grip_val);
    EXPECT_EQ(base.classes.size(), r.classes.size());
  }
}

TEST(PlannerOnClouds, ShufflingTheCloudChangesNothing) {
  const Eigen::Matrix3Xd points = Sample(ThesisObject::kCube, RestingPoseFlat(), 3, true).points;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(points.cols()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Eigen::Index>(i);
  std::mt19937 engine(11);  // any permutation will do
  std::shuffle(order.begin(), order.end(), engine);
  Eigen::Matrix3Xd shuffled(3, points.cols());
  for (std::size_t i = 0; i < order.size(); ++i) shuffled.col(static_cast<Eigen::Index>(i)) = points.col(order[i]);
  const PlanResult a = Plan(points);
  const PlanResult b = Plan(shuffled);
  ASSERT_EQ(a.status, PlanStatus::kOk);
  EXPECT_EQ(a.rejected, b.rejected);
  EXPECT_EQ(a.feasible, b.feasible);
  EXPECT_EQ(a.classes.size(), b.classes.size());
  // 1e-12: the same candidate scored twice, summed in another order at most.
  EXPECT_NEAR(a.grasps.front().candidate.grip_val, b.grasps.front().candidate.grip_val, 1e-12);
  // 1e-12 m: the same contact found twice, rounding only.
  EXPECT_LT((a.grasps.front().candidate.p_opposite - b.grasps.front().candidate.p_opposite).norm(), 1e-12);
}

TEST(PlannerOnClouds, NoisyBoxHasThreeClassesWhenAllWidthsFit) {
  // The cube 50.5 mm: three unique grasps (§8.3.1), with ±0.5 mm noise too.
  for (bool noisy : {false, true}) {
    const PlanResult r = Plan(Sample(ThesisObject::kCube, RestingPoseFlat(), 5, noisy).points);
    EXPECT_EQ(r.classes.size(), 3u) << (noisy ? "noisy" : "clean");
    int feasible = 0;
    for (const auto& c : r.classes) feasible += c.feasible;
    EXPECT_EQ(feasible, 2) << "lying flat, the vertical class is closed";
  }
  const PlanResult block = Plan(Sample(ThesisObject::kRectangularBlock, RestingPoseFlat(), 6, true).points);
  EXPECT_EQ(block.classes.size(), 2u);
}

TEST(PlannerOnClouds, SurfaceCentroidOptionUsesTheThesisCentre) {
  // The L block's surface centroid (6-13) and solid centre of mass differ, so d_com does.
  const Eigen::Matrix3Xd points = Sample(ThesisObject::kLBlock, RestingPoseFlat(), 9, false).points;
  const ConvexHull hull = testing::HullAboveTable(points);
  ASSERT_GT((hull.solid_centroid - hull.surface_centroid).norm(), 1e-4);
  PlannerOptions thesis;
  thesis.use_surface_centroid = true;
  thesis.max_grasps = 1;
  PlannerOptions solid;
  solid.max_grasps = 1;
  const PlanResult solid_result = PlanGrasps(hull, solid);
  const auto& a = solid_result.grasps.front().candidate;
  const PlannerOptions* both[] = {&solid, &thesis};
  for (const PlannerOptions* o : both) {
    const PlanResult plan = PlanGrasps(hull, *o);
    const auto& g = plan.grasps.front().candidate;
    const Eigen::Vector3d& centre = o->use_surface_centroid ? hull.surface_centroid : hull.solid_centroid;
    const Eigen::Vector3d dir = (g.p_opposite - g.p_facet).normalized();
    const Eigen::Vector3d r = centre - g.p_facet;
    // 1e-12 m: the same distance recomputed, ulps of 0.1 m.
    EXPECT_NEAR(g.d_com_m, (r - r.dot(dir) * dir).norm(), 1e-12);
  }
  EXPECT_GT(a.grip_val, 0.0);
}

TEST(PlannerOnClouds, QhullHullGivesTheSameBestWidth) {
  const Eigen::Matrix3Xd points = ReadPointCloud(std::string(GRASP_SOURCE_DIR) + "/data/clouds/block_tilted_noisy.ply").points;
  HullOptions qhull;
  qhull.backend = HullBackend::kQhull;
  const PlanResult a = PlanGrasps(testing::HullAboveTable(points));
  const PlanResult b = PlanGrasps(testing::HullAboveTable(points, {}, qhull));
  ASSERT_EQ(a.status, PlanStatus::kOk);
  ASSERT_EQ(b.status, PlanStatus::kOk) << b.Summary();
  EXPECT_NEAR(a.grasps.front().candidate.width_m, b.grasps.front().candidate.width_m, kNoisyWidthTol);
  EXPECT_EQ(a.classes.size(), b.classes.size());
}

}  // namespace
}  // namespace grasp

// Tests of the flat-face baseline after Bone et al. 2008 (PlanFlatFaceGrasps,
// thesis §2.2.1): which facet pairs count as nearly parallel, their common
// projected area (exact on hand-built facets), the width at the overlap's
// centroid, the ranking by common area and the shared pose constraints.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "test_shapes.hpp"

namespace grasp {
namespace {
using testing::BoxHull;
using testing::FlatPose;

constexpr double kDeg = std::numbers::pi / 180.0;

// A rectangle facet in the plane through `centre` with outward normal `n`:
// half-sizes `half_u`, `half_v` along the unit in-plane axes u, v (u × v = n).
HullFacet Rectangle(const Eigen::Vector3d& centre, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double half_u,
                    double half_v) {
  HullFacet f;
  f.normal = u.cross(v).normalized();
  for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    f.vertices.push_back(centre + a * half_u * u + b * half_v * v);
  }
  f.centroid = centre;
  f.offset = -f.normal.dot(centre);
  f.area = 4.0 * half_u * half_v;
  return f;
}

// A hull of just the given facets (the flat-face planner reads nothing else):
// their vertices as the points.
ConvexHull FacetsOnly(std::vector<HullFacet> facets) {
  ConvexHull hull;
  std::vector<Eigen::Vector3d> points;
  for (auto& f : facets) {
    for (const auto& v : f.vertices) {
      f.member_points.push_back(static_cast<int>(points.size()));
      points.push_back(v);
    }
    hull.area += f.area;
  }
  hull.points.resize(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) hull.points.col(static_cast<Eigen::Index>(i)) = points[i];
  hull.solid_centroid = hull.points.rowwise().mean();
  hull.surface_centroid = hull.solid_centroid;
  hull.facets = std::move(facets);
  return hull;
}

// Two 40 x 40 mm squares facing apart across y (50 mm), centred at z = 30 mm;
// the one at −y shifted by `shift` along x and tilted by `tilt` about z.
ConvexHull TwoSquares(double shift, double tilt = 0.0) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const HullFacet plus_y = Rectangle({0.0, 0.025, 0.03}, z, x, 0.02, 0.02);  // normal z × x = +y
  const Eigen::Matrix3d R = Eigen::AngleAxisd(tilt, z).toRotationMatrix();
  const HullFacet minus_y = Rectangle({shift, -0.025, 0.03}, R * x, z, 0.02, 0.02);  // normal x × z = −y
  return FacetsOnly({plus_y, minus_y});
}

TEST(FlatFacePlanner, TheBlockIsGraspedAcrossItsLongSidesOnly) {
  // The thesis block (85 x 57 x 40 mm) lying flat: of the three opposite
  // pairs the top/bottom one has a vertical axis, the 85 mm one is too wide
  // for the 70 mm jaws; the 85 x 40 mm sides are what is left.
  const ConvexHull hull = BoxHull({0.085, 0.057, 0.040}, FlatPose());
  const PlanResult r = PlanFlatFaceGrasps(hull);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.Summary();
  EXPECT_EQ(r.candidates, 15u);
  EXPECT_EQ(r.Rejected(Constraint::kNotParallel), 12u);
  EXPECT_EQ(r.Rejected(Constraint::kTooWide), 1u);
  EXPECT_EQ(r.Rejected(Constraint::kGraspAngle), 1u);
  EXPECT_EQ(r.feasible, 1u);
  ASSERT_EQ(r.grasps.size(), 1u);
  const GraspCandidate& g = r.grasps.front().candidate;
  EXPECT_NEAR(std::abs(g.normal.y()), 1.0, 1e-12);
  EXPECT_NEAR(g.width_m, 0.057, 1e-12);
  EXPECT_NEAR(g.facet_area_m2, 0.085 * 0.040, 1e-12);
  EXPECT_NEAR(g.grip_val, 0.085 * 0.040 / hull.area, 1e-12);
  EXPECT_TRUE(g.tip_centre.isApprox(Eigen::Vector3d(0.0, 0.0, 0.025), 1e-9)) << g.tip_centre.transpose();
  EXPECT_EQ(g.opposite_point, -1);
  // Classes: the pairs past the object's own constraints (the sides, the top/bottom).
  // The larger common area first: top/bottom (85 x 57 mm, 40 mm apart), left
  // out by the pose (vertical axis), then the sides.
  ASSERT_EQ(r.classes.size(), 2u);
  EXPECT_FALSE(r.classes[0].feasible);
  EXPECT_NEAR(r.classes[0].width_m, 0.040, 1e-12);
  EXPECT_TRUE(r.classes[1].feasible);
  EXPECT_NEAR(r.classes[1].width_m, 0.057, 1e-12);
  EXPECT_EQ(g.class_id, 1);
}

TEST(FlatFacePlanner, CommonAreaIsTheOverlapOfTheProjections) {
  // Shifted by 10 mm: the overlap is 30 x 40 mm, centred 5 mm along x.
  const PlanResult r = PlanFlatFaceGrasps(TwoSquares(0.010));
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.Summary();
  const GraspCandidate& g = r.grasps.front().candidate;
  EXPECT_NEAR(g.facet_area_m2, 0.030 * 0.040, 1e-12);
  EXPECT_NEAR(g.width_m, 0.050, 1e-12);
  EXPECT_TRUE(g.tip_centre.isApprox(Eigen::Vector3d(0.005, 0.0, 0.03), 1e-9)) << g.tip_centre.transpose();
  EXPECT_TRUE(g.p_facet.isApprox(Eigen::Vector3d(0.005, 0.025, 0.03), 1e-9)) << g.p_facet.transpose();
  EXPECT_TRUE(g.p_opposite.isApprox(Eigen::Vector3d(0.005, -0.025, 0.03), 1e-9)) << g.p_opposite.transpose();
  // The same overlap fails a threshold above it, and a shift past the width leaves none.
  FlatFaceOptions strict;
  strict.min_common_area_m2 = 0.0013;
  const PlanResult small = PlanFlatFaceGrasps(TwoSquares(0.010), {}, strict);
  EXPECT_EQ(small.status, PlanStatus::kNoGrasp);
  EXPECT_EQ(small.Rejected(Constraint::kCommonArea), 1u);
  const PlanResult apart = PlanFlatFaceGrasps(TwoSquares(0.045));
  EXPECT_EQ(apart.Rejected(Constraint::kCommonArea), 1u) << apart.Summary();
  EXPECT_TRUE(apart.classes.empty());
}

TEST(FlatFacePlanner, NearlyParallelMeansWithinTheTolerance) {
  // The −y square turned by 8° about z: within the default 10°; at 12° it is not.
  const PlanResult near = PlanFlatFaceGrasps(TwoSquares(0.0, 8.0 * kDeg));
  ASSERT_EQ(near.status, PlanStatus::kOk) << near.Summary();
  // The closing axis bisects the two normals: 4° off y_w.
  const Eigen::Vector3d& u = near.grasps.front().candidate.normal;
  EXPECT_NEAR(std::acos(std::abs(u.y())) / kDeg, 4.0, 1e-9);
  const PlanResult far = PlanFlatFaceGrasps(TwoSquares(0.0, 12.0 * kDeg));
  EXPECT_EQ(far.status, PlanStatus::kNoGrasp);
  EXPECT_EQ(far.Rejected(Constraint::kNotParallel), 1u);
  FlatFaceOptions loose;
  loose.parallel_tolerance_rad = 15.0 * kDeg;
  EXPECT_EQ(PlanFlatFaceGrasps(TwoSquares(0.0, 12.0 * kDeg), {}, loose).status, PlanStatus::kOk);
}

TEST(FlatFacePlanner, TheLargerCommonAreaComesFirst) {
  // 60 x 50 x 40 mm, turned 30° about z: the 60 x 40 sides (50 mm apart) beat
  // the 50 x 40 ends (60 mm apart); both fit the 70 mm jaws.
  const ConvexHull hull = BoxHull({0.060, 0.050, 0.040}, FlatPose(0.01, -0.02, 30.0 * kDeg));
  const PlanResult r = PlanFlatFaceGrasps(hull);
  ASSERT_EQ(r.grasps.size(), 2u) << r.Summary();
  EXPECT_NEAR(r.grasps[0].candidate.width_m, 0.050, 1e-9);
  EXPECT_NEAR(r.grasps[0].candidate.facet_area_m2, 0.060 * 0.040, 1e-9);
  EXPECT_NEAR(r.grasps[1].candidate.width_m, 0.060, 1e-9);
  EXPECT_GT(r.grasps[0].candidate.grip_val, r.grasps[1].candidate.grip_val);
  // The same inputs, the same result.
  const PlanResult again = PlanFlatFaceGrasps(hull);
  EXPECT_EQ(again.rejected, r.rejected);
  EXPECT_TRUE(again.grasps[0].pose.X_WG.matrix() == r.grasps[0].pose.X_WG.matrix());
  // The jaws' opening decides: at 55 mm only the sides fit.
  PlannerOptions narrow;
  narrow.gripper.max_opening_m = 0.055;
  const PlanResult n = PlanFlatFaceGrasps(hull, narrow);
  ASSERT_EQ(n.grasps.size(), 1u) << n.Summary();
  EXPECT_NEAR(n.grasps[0].candidate.width_m, 0.050, 1e-9);
  EXPECT_EQ(n.Rejected(Constraint::kTooWide), 1u);
}

TEST(FlatFacePlanner, ThePoseConstraintsAreTheThesisPlanners) {
  // The two squares lowered until their centre is 3 mm above the table: the
  // tip centre is below the 5 mm minimum tip height (§6.4.4.6).
  ConvexHull hull = TwoSquares(0.0);
  const Eigen::Vector3d down(0.0, 0.0, -0.027);
  for (auto& f : hull.facets) {
    for (auto& v : f.vertices) v += down;
    f.centroid += down;
    f.offset = -f.normal.dot(f.centroid);
  }
  hull.points.colwise() += down;
  hull.solid_centroid += down;
  hull.surface_centroid += down;
  const PlanResult low = PlanFlatFaceGrasps(hull);
  EXPECT_EQ(low.status, PlanStatus::kNoGrasp);
  EXPECT_EQ(low.Rejected(Constraint::kTableCollision) + low.Rejected(Constraint::kTipHeight), 1u) << low.Summary();
  ASSERT_EQ(low.classes.size(), 1u);
  EXPECT_FALSE(low.classes[0].feasible);  // a pose problem: tumbling could help
}

}  // namespace
}  // namespace grasp

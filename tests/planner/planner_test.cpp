// Tests of the thesis planner (§6.4) on hand-built box hulls with known answers.
#include "grasp/planner/grasp_planner.hpp"

#include <algorithm>
#include <numbers>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "grasp/core/error.hpp"
#include "test_shapes.hpp"

namespace grasp {
namespace {

using testing::BoxHull;
using testing::FlatPose;
constexpr double kPi = std::numbers::pi;
// Geometry here is exact up to floating-point rounding of sums of a few
// thousand terms at 0.1 m scale.
constexpr double kGeomTol = 1e-9;

const Eigen::Vector3d kBlock(0.085, 0.057, 0.040);  // thesis rectangular block (§8.2)

std::size_t Rejected(const PlanResult& r, Constraint c) { return r.rejected[static_cast<std::size_t>(c)]; }

TEST(Planner, FlatBlockIsGraspedAcrossIts57mmFaces) {
  const ConvexHull hull = BoxHull(kBlock, FlatPose());
  const PlanResult result = PlanGrasps(hull);
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.Summary();
  const auto& best = result.grasps.front().candidate;
  EXPECT_NEAR(best.width_m, 0.057, kGeomTol);
  EXPECT_NEAR(std::abs(best.normal.y()), 1.0, kGeomTol);
  // The best candidate squeezes through the centre of mass (d_com = 0 is reachable on the grid).
  EXPECT_NEAR(best.d_com_m, 0.0, 1e-3);
  EXPECT_NEAR(best.facet_area_m2, 0.085 * 0.040, kGeomTol);
  // Grasps come best first.
  for (std::size_t i = 1; i < result.grasps.size(); ++i) {
    EXPECT_GE(result.grasps[i - 1].candidate.grip_val, result.grasps[i].candidate.grip_val);
  }
}

TEST(Planner, BlockHasTwoClassesAndLyingFlatOnlyTheHorizontalOneIsOpen) {
  // 85 mm does not fit the 70 mm jaws: classes 57 mm (normals ±y) and 40 mm (±z).
  const PlanResult result = PlanGrasps(BoxHull(kBlock, FlatPose()));
  ASSERT_EQ(result.classes.size(), 2u);
  int feasible = 0;
  for (const auto& c : result.classes) {
    const bool horizontal = std::abs(c.normal.z()) < 1e-9;
    EXPECT_EQ(c.feasible, horizontal) << "class of width " << c.width_m;
    EXPECT_NEAR(c.width_m, horizontal ? 0.057 : 0.040, kGeomTol);
    EXPECT_GT(c.count, 0u);
    EXPECT_EQ(c.best_grip_val.has_value(), c.feasible);
    feasible += c.feasible;
  }
  EXPECT_EQ(feasible, 1);
  // The vertical class was closed by the grasp-angle window.
  EXPECT_GT(Rejected(result, Constraint::kGraspAngle), 0u);
}

TEST(Planner, BoxWhoseThreeWidthsFitHasExactlyThreeClasses) {
  const PlanResult cube = PlanGrasps(BoxHull(Eigen::Vector3d::Constant(0.0505), FlatPose()));
  EXPECT_EQ(cube.classes.size(), 3u);
  const PlanResult box = PlanGrasps(BoxHull(Eigen::Vector3d(0.030, 0.045, 0.060), FlatPose()));
  ASSERT_EQ(box.classes.size(), 3u);
  std::vector<double> widths;
  for (const auto& c : box.classes) widths.push_back(c.width_m);
  std::sort(widths.begin(), widths.end());
  EXPECT_NEAR(widths[0], 0.030, kGeomTol);
  EXPECT_NEAR(widths[1], 0.045, kGeomTol);
  EXPECT_NEAR(widths[2], 0.060, kGeomTol);
}

TEST(Planner, EveryFeasibleGraspPassesEveryConstraint) {
  PlannerOptions options;
  options.max_grasps = 100000;
  const ConvexHull hull = BoxHull(Eigen::Vector3d(0.05, 0.06, 0.045), FlatPose(0.01, 0.02, 0.3));
  const PlanResult result = PlanGrasps(hull, options);
  ASSERT_EQ(result.grasps.size(), result.feasible);
  std::size_t rejected = 0;
  for (auto r : result.rejected) rejected += r;
  EXPECT_EQ(result.feasible + rejected, result.candidates);
  for (const auto& g : result.grasps) {
    const auto& c = g.candidate;
    EXPECT_GE(c.width_m, options.gripper.min_opening_m);
    EXPECT_LE(c.width_m, options.gripper.max_opening_m);
    EXPECT_LE(c.dist_b_minus_dist_a_m, options.contact_band_m);
    EXPECT_GE(c.facet_area_m2, options.min_facet_area_m2);
    const double theta = std::acos(c.normal.z());
    EXPECT_GE(theta, options.grasp_angle_min_rad);
    EXPECT_LE(theta, kPi - options.grasp_angle_min_rad);
    EXPECT_GE(c.tip_centre.z(), options.min_tip_height_m);
    EXPECT_GE(c.class_id, 0);
  }
}

TEST(Planner, ResultFollowsTranslationAndRotationAboutZ) {
  const PlanResult base = PlanGrasps(BoxHull(kBlock, FlatPose()));
  for (double yaw : {0.4, 1.3, 2.9}) {
    const Eigen::Isometry3d X = FlatPose(0.03, 0.11, yaw);  // y > -50 mm: no laser-bracket fold
    const PlanResult moved = PlanGrasps(BoxHull(kBlock, X));
    ASSERT_EQ(moved.status, PlanStatus::kOk);
    const auto& a = base.grasps.front().candidate;
    const auto& b = moved.grasps.front().candidate;
    // A rigid motion of the cloud: the same grasp up to the rounding of the moved coordinates (kGeomTol-sized).
    EXPECT_NEAR(a.grip_val, b.grip_val, 1e-9);
    EXPECT_NEAR(a.width_m, b.width_m, 1e-9);
    EXPECT_NEAR((X.linear() * a.normal).dot(b.normal), 1.0, 1e-9);
    // The tip centre of a vertical facet moves with the object.
    const Eigen::Isometry3d X_moved_base = X * FlatPose().inverse();
    EXPECT_LT((X_moved_base * a.tip_centre - b.tip_centre).norm(), 1e-9) << "yaw " << yaw;
    EXPECT_EQ(base.classes.size(), moved.classes.size());
  }
}

TEST(Planner, ShufflingThePointsChangesNothing) {
  const ConvexHull hull = BoxHull(Eigen::Vector3d(0.05, 0.06, 0.045), FlatPose());
  ConvexHull shuffled = hull;
  std::vector<int> order(static_cast<std::size_t>(hull.points.cols()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::mt19937 engine(5);  // a fixed permutation; std::shuffle's output only needs to be a permutation
  std::shuffle(order.begin(), order.end(), engine);
  std::vector<int> new_index(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    shuffled.points.col(static_cast<Eigen::Index>(i)) = hull.points.col(order[i]);
    new_index[static_cast<std::size_t>(order[i])] = static_cast<int>(i);
  }
  for (auto& f : shuffled.facets) {
    for (int& m : f.member_points) m = new_index[static_cast<std::size_t>(m)];
  }
  for (int& v : shuffled.vertex_indices) v = new_index[static_cast<std::size_t>(v)];
  const PlanResult a = PlanGrasps(hull);
  const PlanResult b = PlanGrasps(shuffled);
  EXPECT_EQ(a.rejected, b.rejected);
  EXPECT_EQ(a.feasible, b.feasible);
  ASSERT_EQ(a.classes.size(), b.classes.size());
  // 1e-12: the same candidate scored twice, summed in another order at most.
  EXPECT_NEAR(a.grasps.front().candidate.grip_val, b.grasps.front().candidate.grip_val, 1e-12);
}

TEST(Planner, TheOrderAndRepeatsOfAFacetsMemberPointsChangeNothing) {
  // PlanGrasps visits the cloud in blocks of points, every facet per block, skipping
  // each facet's own points as it goes: a caller's hull may list them in any order,
  // and more than once. 1 mm spacing: ~9k points, so several blocks (and facets whose
  // members straddle the blocks' edges).
  const ConvexHull hull = BoxHull(kBlock, FlatPose(0.0, 0.0, 0.3), 0.001);
  ASSERT_GT(hull.points.cols(), 3 * 2048);
  ConvexHull scrambled = hull;
  std::mt19937 engine(11);
  for (auto& f : scrambled.facets) {
    const std::vector<int> members = f.member_points;
    f.member_points.insert(f.member_points.end(), members.begin(), members.begin() + members.size() / 3);
    std::shuffle(f.member_points.begin(), f.member_points.end(), engine);
  }
  PlannerOptions options;
  options.max_grasps = 1000;
  const PlanResult a = PlanGrasps(hull, options);
  const PlanResult b = PlanGrasps(scrambled, options);
  ASSERT_EQ(a.status, PlanStatus::kOk) << a.Summary();
  EXPECT_EQ(a.candidates, b.candidates);
  EXPECT_EQ(a.rejected, b.rejected);
  EXPECT_EQ(a.feasible, b.feasible);
  ASSERT_EQ(a.classes.size(), b.classes.size());
  for (std::size_t c = 0; c < a.classes.size(); ++c) {
    EXPECT_EQ(a.classes[c].facets, b.classes[c].facets);
    EXPECT_EQ(a.classes[c].count, b.classes[c].count);
    EXPECT_EQ(a.classes[c].width_m, b.classes[c].width_m);  // summed in the same order: bit for bit
  }
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (std::size_t g = 0; g < a.grasps.size(); ++g) {
    EXPECT_EQ(a.grasps[g].candidate.facet, b.grasps[g].candidate.facet);
    EXPECT_EQ(a.grasps[g].candidate.opposite_point, b.grasps[g].candidate.opposite_point);
    EXPECT_EQ(a.grasps[g].candidate.grip_val, b.grasps[g].candidate.grip_val);
  }
  // Every candidate is counted once: rejected or object-feasible; no member point is a candidate of its facet.
  std::size_t expected = 0;
  for (const auto& f : hull.facets) expected += static_cast<std::size_t>(hull.points.cols()) - f.member_points.size();
  EXPECT_EQ(a.candidates, expected);
  for (const auto& g : a.grasps) {
    const auto& members = hull.facets[static_cast<std::size_t>(g.candidate.facet)].member_points;
    EXPECT_EQ(std::count(members.begin(), members.end(), g.candidate.opposite_point), 0);
  }
}

TEST(Planner, PFacetIsTheProjectionAlongTheNormal) {
  // (6-19 … 6-31) on every returned candidate: p_facet on the plane, p_opposite − p_facet ∥ N.
  PlannerOptions options;
  options.max_grasps = 500;
  Eigen::Isometry3d X = FlatPose(0.0, 0.0, 0.7);
  X.linear() = X.linear() * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation().z() = 0.03;
  const ConvexHull hull = BoxHull(Eigen::Vector3d(0.05, 0.06, 0.045), X);
  const PlanResult result = PlanGrasps(hull, options);
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.Summary();
  for (const auto& g : result.grasps) {
    const auto& c = g.candidate;
    const auto& f = hull.facets[static_cast<std::size_t>(c.facet)];
    EXPECT_NEAR(f.normal.dot(c.p_facet) + f.offset, 0.0, kGeomTol);
    EXPECT_NEAR((c.p_opposite - c.p_facet).cross(f.normal).norm(), 0.0, kGeomTol);
    EXPECT_NEAR((c.p_opposite - c.p_facet).norm(), c.width_m, kGeomTol);
    // p_opposite is inside the object: behind the facet.
    EXPECT_LT(f.normal.dot(c.p_opposite) + f.offset, 0.0);
  }
}

TEST(Planner, DComIsTheDistanceFromTheCentreToTheGraspLine) {
  // (6-39 … 6-41) with the norm restored: compare with the point-to-line distance.
  PlannerOptions options;
  options.max_grasps = 200;
  const ConvexHull hull = BoxHull(kBlock, FlatPose());
  const PlanResult result = PlanGrasps(hull, options);
  double largest = 0.0;
  for (const auto& g : result.grasps) {
    const auto& c = g.candidate;
    const Eigen::Vector3d dir = (c.p_opposite - c.p_facet).normalized();
    const Eigen::Vector3d r = hull.solid_centroid - c.p_facet;
    EXPECT_NEAR(c.d_com_m, (r - r.dot(dir) * dir).norm(), kGeomTol);
    largest = std::max(largest, c.d_com_m);
  }
  EXPECT_GT(largest, 0.0);  // the list is not all through the centre
}

TEST(Planner, GripValIsTheWeightedSumOfItsTerms) {
  PlannerOptions options;
  options.weights = {3.0, 2.0, 0.5};
  options.max_grasps = 50;
  const ConvexHull hull = BoxHull(kBlock, FlatPose());
  const PlanResult result = PlanGrasps(hull, options);
  ASSERT_FALSE(result.grasps.empty());
  for (const auto& g : result.grasps) {
    const auto& c = g.candidate;
    // 1e-12: the same weighted sum of terms of size ≤ 1, recomputed.
    EXPECT_NEAR(c.grip_val, 3.0 * c.terms.area + 2.0 * c.terms.com + 0.5 * c.terms.centre, 1e-12);
    EXPECT_NEAR(c.terms.area, c.facet_area_m2 / hull.area, 1e-12);  // (6-43) A_f / A_ob
    EXPECT_GE(c.terms.com, 0.0);
    EXPECT_LE(c.terms.com, 1.0);
    EXPECT_GE(c.terms.centre, 0.0);
    EXPECT_LE(c.terms.centre, 1.0);
    const auto& f = hull.facets[static_cast<std::size_t>(c.facet)];
    EXPECT_NEAR(c.dist_centre_m, (f.centroid - c.p_facet).norm(), 1e-12);  // (6-42)
  }
}

TEST(Planner, TipCentreFollowsTheThesisConstruction) {
  // (6-44 … 6-47) for vertical facets: x, y at the middle of the facet's extent,
  // z at its lowest vertex, moved half the width into the object.
  const ConvexHull hull = BoxHull(kBlock, FlatPose());
  const PlanResult result = PlanGrasps(hull);
  const auto& c = result.grasps.front().candidate;
  const double y_face = c.normal.y() > 0 ? 0.0285 : -0.0285;
  EXPECT_NEAR(c.tip_centre.x(), 0.0, kGeomTol);
  EXPECT_NEAR(c.tip_centre.y(), y_face - 0.5 * c.width_m * c.normal.y(), kGeomTol);
  EXPECT_NEAR(c.tip_centre.y(), 0.0, kGeomTol);
  EXPECT_NEAR(c.tip_centre.z(), 0.005, kGeomTol);  // the facet's lowest vertex
}

TEST(Planner, MinimumTipHeightAndTableRejectLowGrasps) {
  // A block whose facets reach z = 0 (no height filter) puts tc at z = 0:
  // z_tc − d1 |n_z| > 0 (6-56) fails even for horizontal normals, so nothing survives.
  const PlanResult on_table = PlanGrasps(BoxHull(kBlock, FlatPose(0, 0, 0, 0.0)));
  EXPECT_EQ(on_table.status, PlanStatus::kNoGrasp);
  EXPECT_GT(Rejected(on_table, Constraint::kTableCollision), 0u);
  EXPECT_EQ(Rejected(on_table, Constraint::kTipHeight), 0u);  // the table check comes first
  // Raised to 3 mm the table check passes but the 5 mm tip height (§6.4.4.6) does not.
  const PlanResult low = PlanGrasps(BoxHull(kBlock, FlatPose(0, 0, 0, 0.003)));
  EXPECT_EQ(low.status, PlanStatus::kNoGrasp);
  EXPECT_GT(Rejected(low, Constraint::kTipHeight), 0u);
  EXPECT_THAT(low.Summary(), ::testing::HasSubstr("tip_height"));
  EXPECT_THAT(low.Summary(), ::testing::StartsWith("no grasp among"));
}

}  // namespace
}  // namespace grasp

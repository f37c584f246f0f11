// Execution geometry (§6.5): approach vector, gripper angles, approach point, X_WG.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "test_shapes.hpp"

namespace grasp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-12;  // a handful of double operations on unit vectors

TEST(GraspPose, ApproachVectorMatchesEquation6_63) {
  Rng rng(17);
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d n = rng.UnitVector();
    if (std::abs(n.z()) > 0.99) continue;
    const GraspPose pose = ComputeGraspPose(n, Eigen::Vector3d(0, 0, 0.02));
    // (6-63) a = (n_z n_x, n_z n_y, n_z² − 1), then normalised.
    const Eigen::Vector3d a(n.z() * n.x(), n.z() * n.y(), n.z() * n.z() - 1.0);
    EXPECT_NEAR((pose.approach - a.normalized()).norm(), 0.0, kTol);
    EXPECT_NEAR(pose.approach.norm(), 1.0, kTol);
    EXPECT_NEAR(pose.approach.dot(n), 0.0, kTol);  // a ⊥ n (6-58)
    EXPECT_LT(pose.approach.z(), 0.0);             // always from above
  }
}

TEST(GraspPose, HorizontalNormalApproachesStraightDown) {
  const GraspPose pose = ComputeGraspPose(Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0.1, 0.2, 0.03));
  EXPECT_NEAR((pose.approach - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, kTol);
  EXPECT_NEAR(pose.theta_y, 0.0, kTol);
  EXPECT_NEAR(pose.theta_z, kPi / 2, kTol);
  EXPECT_EQ(pose.theta_x, 0.0);
  // (6-69) with d_approach = 45 mm: 45 mm straight above the tip centre.
  EXPECT_NEAR((pose.approach_point - Eigen::Vector3d(0.1, 0.2, 0.075)).norm(), 0.0, kTol);
}

TEST(GraspPose, ThetaZIsFoldedIntoZeroToPi) {
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d n = rng.UnitVector();
    if (std::abs(n.z()) > 0.99) continue;
    const GraspPose pose = ComputeGraspPose(n, Eigen::Vector3d(0, 0.1, 0.02));
    EXPECT_GE(pose.theta_z, 0.0);
    EXPECT_LT(pose.theta_z, kPi);
    // The closing axis x_G is ±n: the fold only reverses the (symmetric) jaws.
    EXPECT_NEAR(std::abs(pose.X_WG.linear().col(0).dot(n)), 1.0, 1e-12);
  }
}

TEST(GraspPose, LaserBracketRuleShiftsTheWindowWhenYIsBelowMinus50mm) {
  const double lo = -13.0 * kPi / 36.0;
  // Azimuth 170°: folded to [0, π) it stays 170°; with the rule it becomes −10°.
  const Eigen::Vector3d n(std::cos(170.0 * kPi / 180), std::sin(170.0 * kPi / 180), 0.0);
  const GraspPose normal_side = ComputeGraspPose(n, Eigen::Vector3d(0, -0.049, 0.02));
  EXPECT_NEAR(normal_side.theta_z, 170.0 * kPi / 180, kTol);
  const GraspPose bracket_side = ComputeGraspPose(n, Eigen::Vector3d(0, -0.051, 0.02));
  EXPECT_NEAR(bracket_side.theta_z, -10.0 * kPi / 180, kTol);
  Rng rng(8);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d m = rng.UnitVector();
    if (std::abs(m.z()) > 0.99) continue;
    const GraspPose p = ComputeGraspPose(m, Eigen::Vector3d(0, -0.2, 0.02));
    EXPECT_GE(p.theta_z, lo);
    EXPECT_LT(p.theta_z, lo + kPi);
  }
}

TEST(GraspPose, AnglesReproduceTheRotation) {
  // R_WG = Rz(θz) Ry(θy) Rx(π), θx = 0: a user driving a robot by the angles gets X_WG.
  Rng rng(21);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d n = rng.UnitVector();
    if (std::abs(n.z()) > 0.99) continue;
    const GraspPose p = ComputeGraspPose(n, Eigen::Vector3d(0, 0, 0.05));
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(p.theta_z, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(p.theta_y, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    EXPECT_NEAR((R - p.X_WG.linear()).norm(), 0.0, 1e-12);
    // θy is the tilt of the approach from straight down.
    // 1e-9 rad: acos loses accuracy near a straight-down approach (its derivative is unbounded at 1).
    EXPECT_NEAR(std::abs(p.theta_y), std::acos(-p.approach.z()), 1e-9);
    EXPECT_NEAR(p.X_WG.linear().determinant(), 1.0, 1e-12);
  }
}

TEST(GraspPose, VerticalNormalIsRejected) {
  EXPECT_THROW(ComputeGraspPose(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero()), InvalidArgumentError);
}

TEST(GraspPose, GripperFramePutsTheJawOnTheFacetAndClosesAlongItsNormal) {
  // For every returned grasp on a tilted box: the jaw at tc ± (width/2) x_G
  // lies on the chosen facet's plane, and x_G is parallel to its normal.
  Eigen::Isometry3d X = testing::FlatPose(0.02, 0.04, 0.5);
  X.linear() = X.linear() * Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation().z() = 0.02;
  const ConvexHull hull = testing::BoxHull(Eigen::Vector3d(0.05, 0.06, 0.045), X);
  PlannerOptions options;
  options.max_grasps = 100;
  const PlanResult result = PlanGrasps(hull, options);
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.Summary();
  for (const auto& g : result.grasps) {
    const auto& c = g.candidate;
    const auto& f = hull.facets[static_cast<std::size_t>(c.facet)];
    const Eigen::Vector3d x_G = g.pose.X_WG.linear().col(0);
    EXPECT_NEAR(std::abs(x_G.dot(f.normal)), 1.0, 1e-12);
    // 1e-15 m: the translation is the tip centre copied; an ulp of 0.1 m is 1.4e-17.
    EXPECT_NEAR((g.pose.X_WG.translation() - c.tip_centre).norm(), 0.0, 1e-15);
    // The jaw on the facet's side: tc + (width / 2) N.
    const Eigen::Vector3d jaw = c.tip_centre + 0.5 * c.width_m * f.normal;
    EXPECT_NEAR(f.normal.dot(jaw) + f.offset, 0.0, 1e-12);
    // The other jaw reaches p_opposite's depth.
    const Eigen::Vector3d other = c.tip_centre - 0.5 * c.width_m * f.normal;
    EXPECT_NEAR(f.normal.dot(other) + f.offset, -c.width_m, 1e-12);
    // The approach point lies back along the approach vector, above the tip.
    EXPECT_GT(g.pose.approach_point.z(), c.tip_centre.z());
  }
}

}  // namespace
}  // namespace grasp

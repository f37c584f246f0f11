// The support surface and the support-collision constraint (docs/planner.md):
// analytic cases on hand-built box hulls, a brute-force check of the swept
// gripper volume, and the exact thesis behaviour without a support.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "test_shapes.hpp"

using grasp::testing::ThrownMessage;

namespace grasp {
namespace {

using testing::BoxHull;
using testing::FlatPose;
using ::testing::HasSubstr;

// Analytic raises are sums of a few millimetre values: exact to rounding.
constexpr double kGeometryTol = 1e-9;
// Brute-force sampling of the swept volume: a sampled point may lie exactly
// on the clearance boundary, so allow rounding below it.
constexpr double kSampleTol = 1e-9;

std::size_t Rejected(const PlanResult& r, Constraint c) { return r.rejected[static_cast<std::size_t>(c)]; }

// The 85 × 57 × 40 mm block lying flat, its bottom cut at 5 mm (§6.4.5): only
// the grasp across the 57 mm (closing axis ±y_w) fits the 70 mm jaws.
ConvexHull FlatBlock() { return BoxHull(Eigen::Vector3d(0.085, 0.057, 0.040), FlatPose()); }

SupportSurface PlaneOnly() { return SupportSurface{0.0, {}}; }

// A bump under the +y jaw plate (inner face at y = 35 mm when open, sweeping
// in to 28.5 mm), 30 mm along the plate from its middle, away from the jaw's
// outer edge and from the block's corners, so that neither the table
// collision nor the tip height sees it: only the plate's volume does.
SupportSurface PlaneAndBump() {
  return SupportSurface{0.0, {SupportSphere{Eigen::Vector3d(0.030, 0.035, 0.0), 0.008}}};
}

// Every grasp's swept gripper volume (both plates from open to the contacts,
// the housing, along the approach from the approach point) sampled on a grid
// keeps the clearance from every sphere and the plane.
void ExpectGripperClears(const PlanResult& plan, const PlannerOptions& options) {
  const auto& g = options.gripper;
  const SupportSurface& support = *options.support;
  const double c = options.support_clearance_m;
  const double outer = 0.5 * g.max_opening_m + g.jaw_thickness_m;
  const double back = options.approach_distance_m;
  for (const PlannedGrasp& planned : plan.grasps) {
    const Eigen::Isometry3d& X_WG = planned.pose.X_WG;
    const double hw = 0.5 * planned.candidate.width_m;
    struct Box {
      Eigen::Vector3d lo, hi;
    };
    const Box boxes[] = {{{hw, -g.jaw_width_m / 2, -g.jaw_depth_m - back}, {outer, g.jaw_width_m / 2, 0.0}},
                         {{-outer, -g.jaw_width_m / 2, -g.jaw_depth_m - back}, {-hw, g.jaw_width_m / 2, 0.0}},
                         {{-outer, -g.jaw_width_m / 2, -g.jaw_depth_m - g.housing_height_m - back},
                          {outer, g.jaw_width_m / 2, -g.jaw_depth_m}}};
    constexpr int kSteps = 12;
    for (const Box& b : boxes) {
      for (int i = 0; i <= kSteps; ++i) {
        for (int j = 0; j <= kSteps; ++j) {
          for (int k = 0; k <= kSteps; ++k) {
            const Eigen::Vector3d t(i, j, k);
            const Eigen::Vector3d q_G = b.lo + (b.hi - b.lo).cwiseProduct(t / kSteps);
            const Eigen::Vector3d p_W = X_WG * q_G;
            ASSERT_GE(p_W.z(), support.plane_z_m + c - kSampleTol);
            for (const SupportSphere& s : support.spheres) {
              ASSERT_GE((p_W - s.centre_W).norm(), s.radius_m + c - kSampleTol)
                  << "grasp across " << planned.candidate.width_m << " m, point " << p_W.transpose();
            }
          }
        }
      }
    }
  }
}

TEST(Support, HeightIsThePlaneOrTheHighestCap) {
  const SupportSurface s{
      0.002,
      {SupportSphere{Eigen::Vector3d(0, 0, -0.005), 0.015}, SupportSphere{Eigen::Vector3d(0.010, 0, 0.0), 0.005}}};
  EXPECT_NEAR(SupportHeightAt(s, {0.0, 0.0}), 0.010, kGeometryTol);
  EXPECT_NEAR(SupportHeightAt(s, {0.010, 0.0}), std::max(0.005, -0.005 + std::sqrt(0.015 * 0.015 - 1e-4)),
              kGeometryTol);
  EXPECT_NEAR(SupportHeightAt(s, {0.1, 0.1}), 0.002, kGeometryTol);
}

TEST(Support, WithoutASupportNothingChanges) {
  // The thesis planner's own result: no support_collision, no raise.
  const PlanResult plain = PlanGrasps(FlatBlock());
  ASSERT_EQ(plain.status, PlanStatus::kOk);
  EXPECT_EQ(Rejected(plain, Constraint::kSupportCollision), 0u);
  for (const auto& g : plain.grasps) EXPECT_EQ(g.candidate.support_raise_m, 0.0);
  // A support that nothing comes near gives the same grasps, bit for bit.
  PlannerOptions far;
  far.support = SupportSurface{-1.0, {SupportSphere{Eigen::Vector3d(5.0, 5.0, 0.0), 0.015}}};
  const PlanResult same = PlanGrasps(FlatBlock(), far);
  ASSERT_EQ(same.grasps.size(), plain.grasps.size());
  EXPECT_EQ(same.rejected, plain.rejected);
  for (std::size_t i = 0; i < plain.grasps.size(); ++i) {
    EXPECT_EQ(same.grasps[i].candidate.facet, plain.grasps[i].candidate.facet);
    EXPECT_EQ(same.grasps[i].candidate.opposite_point, plain.grasps[i].candidate.opposite_point);
    EXPECT_EQ(same.grasps[i].candidate.tip_centre, plain.grasps[i].candidate.tip_centre);
    EXPECT_EQ(same.grasps[i].pose.X_WG.matrix(), plain.grasps[i].pose.X_WG.matrix());
  }
}

TEST(Support, AJawOverABumpIsRejectedAndAcceptedWithoutIt) {
  PlannerOptions options;
  options.support_raise_tip = false;  // the constraint alone: reject, do not raise
  options.support = PlaneOnly();
  const PlanResult clear = PlanGrasps(FlatBlock(), options);
  ASSERT_EQ(clear.status, PlanStatus::kOk) << clear.Summary();
  EXPECT_EQ(Rejected(clear, Constraint::kSupportCollision), 0u);
  // 1 mm: the block's 57 mm side as measured on the hull of the sampled cloud.
  EXPECT_NEAR(clear.grasps.front().candidate.width_m, 0.057, 1e-3);

  options.support = PlaneAndBump();
  const PlanResult blocked = PlanGrasps(FlatBlock(), options);
  EXPECT_EQ(blocked.status, PlanStatus::kNoGrasp);
  // Exactly the candidates the bump-free support accepted are now rejected,
  // all of them by the new constraint (the table and tip checks pass).
  EXPECT_EQ(Rejected(blocked, Constraint::kSupportCollision), clear.feasible);
  EXPECT_EQ(Rejected(blocked, Constraint::kTableCollision), Rejected(clear, Constraint::kTableCollision));
  EXPECT_EQ(Rejected(blocked, Constraint::kTipHeight), Rejected(clear, Constraint::kTipHeight));
  EXPECT_THAT(blocked.Summary(), HasSubstr("support_collision"));
}

TEST(Support, RaisingTheTipClearsTheBumpByTheClearance) {
  PlannerOptions options;
  options.support = PlaneAndBump();
  const PlanResult plan = PlanGrasps(FlatBlock(), options);
  ASSERT_EQ(plan.status, PlanStatus::kOk) << plan.Summary();
  // Vertical approach, tc at 5 mm; the bump (radius 8 mm, centre on the
  // table) lies under the plate, so the plate tip must rise to 8 + 3 mm:
  // a raise of 11 − 5 = 6 mm.
  const double expected_raise = 0.008 + options.support_clearance_m - 0.005;
  for (const auto& g : plan.grasps) {
    EXPECT_NEAR(g.candidate.support_raise_m, expected_raise, kGeometryTol);
    EXPECT_NEAR(g.candidate.tip_centre.z(), 0.005 + expected_raise, kGeometryTol);
    EXPECT_NEAR((g.pose.X_WG.translation() - g.candidate.tip_centre).norm(), 0.0, kGeometryTol);
    // Both contacts at least the engagement inside the raised plates.
    for (const Eigen::Vector3d& p : {g.candidate.p_facet, g.candidate.p_opposite}) {
      EXPECT_LE((g.pose.X_WG.inverse() * p).z(), -options.support_min_engagement_m + kGeometryTol);
    }
  }
  ExpectGripperClears(plan, options);
  // Fewer candidates survive than without the bump: those whose contacts lie
  // too low for the raised plates count as support_collision.
  PlannerOptions plane = options;
  plane.support = PlaneOnly();
  const PlanResult free = PlanGrasps(FlatBlock(), plane);
  EXPECT_LT(plan.feasible, free.feasible);
  EXPECT_EQ(plan.feasible + Rejected(plan, Constraint::kSupportCollision), free.feasible);
}

TEST(Support, TableCollisionAndTipHeightUseTheLocalHeight) {
  // A raised flat playfield top at 12 mm (the thesis's "height of the
  // playfield", §6.4.6). The block cut 5 mm above it plans as on the table;
  // cut only 3 mm above it, its side facets are too low (§6.4.4.6).
  PlannerOptions options;
  options.support = SupportSurface{0.012, {}};
  const ConvexHull high = BoxHull(Eigen::Vector3d(0.085, 0.057, 0.040), FlatPose(0, 0, 0, 0.017));
  const ConvexHull low = BoxHull(Eigen::Vector3d(0.085, 0.057, 0.040), FlatPose(0, 0, 0, 0.015));
  EXPECT_EQ(PlanGrasps(high, options).status, PlanStatus::kOk);
  const PlanResult rejected = PlanGrasps(low, options);
  EXPECT_EQ(rejected.status, PlanStatus::kNoGrasp);
  EXPECT_GT(Rejected(rejected, Constraint::kTipHeight), 0u);
  EXPECT_EQ(PlanGrasps(low).status, PlanStatus::kOk);  // z_w = 0 only: 15 mm is high enough

  // A tilted closing axis: (6-56) with the plateau as the floor.
  Eigen::Isometry3d X = FlatPose(0, 0, 0, 0.030);
  X.linear() = Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const ConvexHull tilted = BoxHull(Eigen::Vector3d(0.085, 0.057, 0.040), X);
  options.support = SupportSurface{0.025, {}};
  const PlanResult on_plateau = PlanGrasps(tilted, options);
  EXPECT_GT(Rejected(on_plateau, Constraint::kTableCollision),
            Rejected(PlanGrasps(tilted), Constraint::kTableCollision));
}

TEST(Support, TiltedBlockOnBumpsClearsThemAll) {
  // A grid of bumps under a tilted block (a playfield): every returned grasp
  // keeps the clearance over its whole swept volume.
  SupportSurface support;
  for (int i = -4; i <= 4; ++i) {
    for (int j = -4; j <= 4; ++j) {
      const double h = 0.006 + 0.002 * ((i * 7 + j * 3 + 40) % 9);  // 6 … 22 mm
      support.spheres.push_back({Eigen::Vector3d(0.04 * i, 0.04 * j, h - 0.015), 0.015});
    }
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.003, -0.004, 0.024);  // lowest corner ~17 mm up, among the bump tops
  const ConvexHull hull = BoxHull(Eigen::Vector3d(0.085, 0.057, 0.040), X);
  PlannerOptions options;
  options.support = support;
  const PlanResult plan = PlanGrasps(hull, options);
  ASSERT_EQ(plan.status, PlanStatus::kOk) << plan.Summary();
  EXPECT_GT(Rejected(plan, Constraint::kSupportCollision), 0u);
  ExpectGripperClears(plan, options);
  const PlanResult antipodal = PlanAntipodalGrasps(hull, options);
  ASSERT_EQ(antipodal.status, PlanStatus::kOk) << antipodal.Summary();
  ExpectGripperClears(antipodal, options);
}

TEST(Support, BadSupportAndOptionsNameTheField) {
  PlannerOptions options;
  options.support = SupportSurface{
      0.0, {SupportSphere{Eigen::Vector3d::Zero(), 0.01}, SupportSphere{Eigen::Vector3d::Zero(), -0.01}}};
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([&] { PlanGrasps(FlatBlock(), options); }),
              HasSubstr("support.spheres[1].radius_m"));
  options.support = SupportSurface{std::nan(""), {}};
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([&] { PlanGrasps(FlatBlock(), options); }),
              HasSubstr("support.plane_z_m"));
  PlannerOptions clearance;
  clearance.support_clearance_m = -0.001;
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([&] { ValidatePlannerOptions(clearance); }),
              HasSubstr("planner.support_clearance_m"));
  PlannerOptions housing;
  housing.gripper.housing_height_m = -1.0;
  EXPECT_THAT(ThrownMessage<InvalidArgumentError>([&] { ValidatePlannerOptions(housing); }),
              HasSubstr("gripper.housing_height_m"));
}

}  // namespace
}  // namespace grasp

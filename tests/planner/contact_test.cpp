// Tests of the contact planner (PlanContactGrasps, docs/planner.md "The
// contact planner"): the thesis planner's answer kept where it has one; grasps
// on the cloud where the hull has none (a thin disc lying flat); and each of
// its geometric checks shown to decide — a plate that would pass through
// another part of the object, a plate over a bump, a width past the opening —
// by a case it rejects and the same case, the obstacle moved away, that it
// accepts.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "test_shapes.hpp"

namespace grasp {
namespace {
using testing::BoxHull;
using testing::FlatPose;
using testing::HullAboveTable;
using testing::ThrowsWithMessage;

constexpr double kPi = std::numbers::pi;

// Jaws opening to 100 mm, as for the YCB objects (docs/results.md).
PlannerOptions WideJaws() {
  PlannerOptions options;
  options.gripper.max_opening_m = 0.10;
  return options;
}

ContactPlannerOptions CloudOnly() {
  ContactPlannerOptions contact;
  contact.thesis_first = false;
  return contact;
}

// Surface points of the box [lo, hi] on a grid of about `spacing`.
void AddBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double spacing, std::vector<Eigen::Vector3d>& out) {
  Eigen::Vector3i steps;
  for (int a = 0; a < 3; ++a) steps[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / spacing)));
  for (int i = 0; i <= steps.x(); ++i) {
    for (int j = 0; j <= steps.y(); ++j) {
      for (int k = 0; k <= steps.z(); ++k) {
        if (!(i == 0 || i == steps.x() || j == 0 || j == steps.y() || k == 0 || k == steps.z())) continue;
        out.emplace_back(lo.x() + (hi.x() - lo.x()) * i / steps.x(), lo.y() + (hi.y() - lo.y()) * j / steps.y(),
                         lo.z() + (hi.z() - lo.z()) * k / steps.z());
      }
    }
  }
}

// A disc of radius r and thickness t lying flat on the table, centred at the origin.
void AddDisc(double r, double t, double spacing, std::vector<Eigen::Vector3d>& out) {
  const int rings = static_cast<int>(std::ceil(r / spacing));
  for (int ring = 0; ring <= rings; ++ring) {
    const double rr = r * ring / rings;
    const int around = std::max(1, static_cast<int>(std::ceil(2.0 * kPi * rr / spacing)));
    for (int k = 0; k < around; ++k) {
      const double a = 2.0 * kPi * k / around;
      out.emplace_back(rr * std::cos(a), rr * std::sin(a), 0.0);
      out.emplace_back(rr * std::cos(a), rr * std::sin(a), t);
    }
  }
  const int around = static_cast<int>(std::ceil(2.0 * kPi * r / spacing));
  const int layers = std::max(1, static_cast<int>(std::ceil(t / spacing)));
  for (int layer = 1; layer < layers; ++layer) {
    for (int k = 0; k < around; ++k) {
      const double a = 2.0 * kPi * k / around;
      out.emplace_back(r * std::cos(a), r * std::sin(a), t * layer / layers);
    }
  }
}

// A ball of radius r resting on the table (Fibonacci points).
void AddBall(double r, int count, std::vector<Eigen::Vector3d>& out) {
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / count;
    const double rho = std::sqrt(1.0 - z * z);
    out.emplace_back(r * rho * std::cos(golden * i), r * rho * std::sin(golden * i), r + r * z);
  }
}

Eigen::Matrix3Xd Matrix(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Matrix3Xd m(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) m.col(static_cast<Eigen::Index>(i)) = points[i];
  return m;
}

// Two walls 8 mm thick, 100 mm long (y), 60 mm tall, the second `gap` beyond
// the first along x: wall A spans x ∈ [−4, 4] mm.
ConvexHull TwoWalls(double gap) {
  std::vector<Eigen::Vector3d> points;
  AddBox({-0.004, -0.05, 0.0}, {0.004, 0.05, 0.06}, 0.003, points);
  AddBox({0.004 + gap, -0.05, 0.0}, {0.012 + gap, 0.05, 0.06}, 0.003, points);
  return HullAboveTable(Matrix(points), WideJaws());
}

// The gripper's plates at a planned grasp, as boxes in G (see SupportRaise):
// open position, from the approach point down to the tips.
double PlateDistanceToSphere(const PlannedGrasp& g, const GripperModel& gripper, double approach_distance,
                             const Eigen::Vector3d& centre_W, double radius) {
  const Eigen::Isometry3d& X_WG = g.pose.X_WG;
  const Eigen::Vector3d q = X_WG.inverse() * centre_W;
  const double h = 0.5 * gripper.max_opening_m;
  double nearest = std::numeric_limits<double>::infinity();
  for (const double side : {-1.0, 1.0}) {
    const Eigen::Vector3d lo(side > 0 ? h : -h - gripper.jaw_thickness_m, -0.5 * gripper.jaw_width_m,
                             -gripper.jaw_depth_m - approach_distance);
    const Eigen::Vector3d hi(side > 0 ? h + gripper.jaw_thickness_m : -h, 0.5 * gripper.jaw_width_m, 0.0);
    const Eigen::Vector3d d = (q.cwiseMax(lo).cwiseMin(hi) - q);
    nearest = std::min(nearest, d.norm() - radius);
  }
  return nearest;
}

TEST(ContactPlanner, KeepsTheThesisPlannersAnswerWhereItHasOne) {
  // The thesis block (85 × 57 × 40 mm) flat: the thesis stage decides, and the
  // grasp is PlanGrasps's, field for field (57 mm is far inside the margin).
  const ConvexHull block = BoxHull({0.085, 0.057, 0.040}, FlatPose(0.0, 0.0, 0.3));
  const PlanResult thesis = PlanGrasps(block);
  const PlanResult contact = PlanContactGrasps(block);
  ASSERT_EQ(thesis.status, PlanStatus::kOk);
  ASSERT_EQ(contact.status, PlanStatus::kOk);
  ASSERT_EQ(contact.grasps.size(), thesis.grasps.size());
  for (std::size_t i = 0; i < thesis.grasps.size(); ++i) {
    const GraspCandidate& a = thesis.grasps[i].candidate;
    const GraspCandidate& b = contact.grasps[i].candidate;
    EXPECT_EQ(b.facet, a.facet);
    EXPECT_EQ(b.opposite_point, a.opposite_point);
    EXPECT_EQ(b.grip_val, a.grip_val);
    EXPECT_EQ(b.class_id, a.class_id);
    EXPECT_EQ(b.tip_centre, a.tip_centre);
    EXPECT_EQ(b.housing_raise_m, 0.0);  // 40 mm tall: the housing is 20 mm above its top
    EXPECT_FALSE(b.contact.has_value());
  }
  EXPECT_EQ(contact.candidates, thesis.candidates);
  EXPECT_EQ(contact.feasible, thesis.feasible);
  EXPECT_EQ(contact.classes.size(), thesis.classes.size());
}

TEST(ContactPlanner, ThesisGraspsOnATallObjectAreRaisedUntilTheHousingClearsIt) {
  // A box 50 × 60 mm, 110 mm tall, standing: the thesis plans its tips near the
  // bottom (6-47) and checks the gripper against the table only, so with plates
  // 60 mm deep its housing would come down ~50 mm into the box's top (in the
  // simulator the box is pressed into the table and slides out on the lift).
  // The contact planner keeps the thesis's grasps, each raised along its
  // approach until the housing clears the top by clearance_m.
  const double bottom = 0.005;  // FlatPose's: the points of the bottom face kept
  const double top = bottom + 0.110;
  const ConvexHull tall = BoxHull({0.050, 0.060, 0.110}, FlatPose(0.0, 0.0, 0.4, bottom));
  const PlanResult thesis = PlanGrasps(tall);
  const PlanResult r = PlanContactGrasps(tall);
  ASSERT_EQ(thesis.status, PlanStatus::kOk);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.Summary();
  ASSERT_EQ(r.grasps.size(), thesis.grasps.size());
  const GripperModel gripper;
  const double clearance = ContactPlannerOptions{}.clearance_m;
  for (std::size_t i = 0; i < r.grasps.size(); ++i) {
    const GraspCandidate& a = thesis.grasps[i].candidate;
    const GraspCandidate& b = r.grasps[i].candidate;
    EXPECT_LT(a.tip_centre.z() + gripper.jaw_depth_m, top - 0.03);  // the thesis's housing inside the box
    EXPECT_FALSE(b.contact.has_value());  // still the thesis stage's grasp: the same facet, point and class
    EXPECT_EQ(b.facet, a.facet);
    EXPECT_EQ(b.opposite_point, a.opposite_point);
    EXPECT_EQ(b.class_id, a.class_id);
    EXPECT_GT(b.housing_raise_m, 0.03);
    // The approach is vertical (the faces are): the tips rise by the raise, the housing to the top + clearance.
    EXPECT_NEAR(b.tip_centre.z() - a.tip_centre.z(), b.housing_raise_m, 1e-9);
    EXPECT_NEAR(b.tip_centre.z() + gripper.jaw_depth_m, top + clearance, 1e-9);
    EXPECT_NEAR(r.grasps[i].pose.approach_point.z() - thesis.grasps[i].pose.approach_point.z(), b.housing_raise_m,
                1e-9);
    EXPECT_NEAR((b.tip_centre - a.tip_centre).head<2>().norm(), 0.0, 1e-9);
  }
}

TEST(ContactPlanner, GraspsAThinDiscLyingFlatByItsRim) {
  // An 80 mm disc, 12 mm thick: its hull offers the top and bottom (normals
  // vertical: grasp_angle) and, above the 5 mm filter, a rim too low for a
  // facet. The plates come down around it and close on the rim.
  std::vector<Eigen::Vector3d> points;
  AddDisc(0.040, 0.012, 0.002, points);
  const PlannerOptions options = WideJaws();
  const ConvexHull disc = HullAboveTable(Matrix(points), options);
  EXPECT_EQ(PlanGrasps(disc, options).status, PlanStatus::kNoGrasp);
  const PlanResult r = PlanContactGrasps(disc, options);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.Summary();
  const GraspCandidate& best = r.grasps.front().candidate;
  ASSERT_TRUE(best.contact.has_value());
  EXPECT_EQ(best.facet, -1);
  EXPECT_NEAR(best.width_m, 0.080, 0.004);
  EXPECT_GE(best.tip_centre.z(), options.min_tip_height_m - 1e-9);  // §6.4.4.6
  EXPECT_GE(best.contact->depth_m, ContactPlannerOptions{}.min_engagement_m);
  EXPECT_NEAR(std::abs(best.normal.z()), 0.0, 0.2);  // closing across the rim, nearly level
  // The candidates and the counts add up, with the thesis stage's included.
  std::size_t rejected = 0;
  for (const std::size_t c : r.rejected) rejected += c;
  EXPECT_EQ(rejected + r.feasible, r.candidates);
}

TEST(ContactPlanner, APlateThatWouldPassThroughAnotherPartIsRejected) {
  // Wall A alone (8 mm) is a grasp only if the inner plate, open 50 mm from
  // the grasp's centre, has room: with wall B 50 mm away it lands on B.
  const PlannerOptions options = WideJaws();
  const PlanResult near = PlanContactGrasps(TwoWalls(0.050), options, CloudOnly());
  ASSERT_EQ(near.status, PlanStatus::kOk) << near.Summary();
  EXPECT_GT(near.Rejected(Constraint::kObjectCollision), 0u);
  for (const PlannedGrasp& g : near.grasps) {
    EXPECT_GT(g.candidate.width_m, 0.060) << "a plate through wall B";  // only across both walls (66 mm)
  }
  // Wall B 120 mm away: out of the open plate's reach, and the single wall is grasped.
  const PlanResult far = PlanContactGrasps(TwoWalls(0.120), options, CloudOnly());
  ASSERT_EQ(far.status, PlanStatus::kOk) << far.Summary();
  EXPECT_NEAR(far.grasps.front().candidate.width_m, 0.008, 0.002);
}

TEST(ContactPlanner, APlateOverABumpIsRaisedOrRejected) {
  // A 40 × 40 × 30 mm box between two bumps (12 mm radius, 12 mm high) where
  // the open plates of a grasp along x come down (50 mm out).
  const ConvexHull box = BoxHull({0.040, 0.040, 0.030}, FlatPose(0.0, 0.0, 0.0, 0.0));
  PlannerOptions options = WideJaws();
  options.support = SupportSurface{};
  options.support->spheres = {{Eigen::Vector3d(0.056, 0.0, 0.0), 0.012}, {Eigen::Vector3d(-0.056, 0.0, 0.0), 0.012}};
  const PlanResult r = PlanContactGrasps(box, options, CloudOnly());
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.Summary();
  bool raised = false;
  for (const PlannedGrasp& g : r.grasps) {
    for (const SupportSphere& s : options.support->spheres) {
      EXPECT_GE(PlateDistanceToSphere(g, options.gripper, options.approach_distance_m, s.centre_W, s.radius_m),
                options.support_clearance_m - 1e-6);
    }
    raised = raised || g.candidate.support_raise_m > 0.0;
  }
  EXPECT_TRUE(raised || r.Rejected(Constraint::kSupportCollision) > 0) << r.Summary();
  // Without the bumps in the support the same grasps go through them.
  PlannerOptions blind = options;
  blind.support.reset();
  const PlanResult b = PlanContactGrasps(box, blind, CloudOnly());
  ASSERT_EQ(b.status, PlanStatus::kOk);
  double worst = std::numeric_limits<double>::infinity();
  for (const PlannedGrasp& g : b.grasps) {
    for (const SupportSphere& s : options.support->spheres) {
      worst = std::min(worst, PlateDistanceToSphere(g, options.gripper, options.approach_distance_m, s.centre_W,
                                                    s.radius_m));
    }
  }
  EXPECT_LT(worst, 0.0);
}

TEST(ContactPlanner, AWidthPastTheOpeningLessTheMarginIsTooWide) {
  // 93 × 93 mm across with 100 mm jaws: the cloud stage takes it with its
  // default 5 mm margin (at most 95 mm), not with a 10 mm one (90 mm).
  const ConvexHull box = BoxHull({0.093, 0.093, 0.030}, FlatPose());
  PlannerOptions options = WideJaws();
  const PlanResult fits = PlanContactGrasps(box, options, CloudOnly());
  ASSERT_EQ(fits.status, PlanStatus::kOk) << fits.Summary();
  EXPECT_NEAR(fits.grasps.front().candidate.width_m, 0.093, 0.001);
  ContactPlannerOptions tight = CloudOnly();
  tight.opening_margin_m = 0.010;
  const PlanResult refused = PlanContactGrasps(box, options, tight);
  EXPECT_EQ(refused.status, PlanStatus::kNoGrasp) << refused.Summary();
  EXPECT_GT(refused.Rejected(Constraint::kTooWide), 0u);
  // The thesis planner, and so the contact planner's first stage, plans up to
  // the full opening unless planner.opening_margin_m says otherwise.
  ContactPlannerOptions thesis_first_tight;
  thesis_first_tight.opening_margin_m = 0.010;
  const PlanResult thesis = PlanGrasps(box, options);
  const PlanResult first = PlanContactGrasps(box, options, thesis_first_tight);
  ASSERT_EQ(thesis.status, PlanStatus::kOk);
  ASSERT_EQ(first.status, PlanStatus::kOk);
  EXPECT_EQ(first.grasps.front().candidate.width_m, thesis.grasps.front().candidate.width_m);
  options.opening_margin_m = 0.010;
  const PlanResult margined = PlanGrasps(box, options);
  EXPECT_EQ(margined.status, PlanStatus::kNoGrasp) << margined.Summary();
  EXPECT_GT(margined.Rejected(Constraint::kTooWide), 0u);
}

TEST(ContactPlanner, PatchesTellAFaceFromAPoint) {
  // A ball touches each plate at a point, a box with a face: the patch term
  // (and the patch areas in the terms) says so.
  std::vector<Eigen::Vector3d> ball_points;
  AddBall(0.025, 3000, ball_points);
  const PlannerOptions options = WideJaws();
  const PlanResult ball = PlanContactGrasps(HullAboveTable(Matrix(ball_points), options), options, CloudOnly());
  const PlanResult box =
      PlanContactGrasps(BoxHull({0.050, 0.050, 0.050}, FlatPose(), 0.002), options, CloudOnly());
  ASSERT_EQ(ball.status, PlanStatus::kOk) << ball.Summary();
  ASSERT_EQ(box.status, PlanStatus::kOk) << box.Summary();
  const ContactTerms& b = *ball.grasps.front().candidate.contact;
  const ContactTerms& f = *box.grasps.front().candidate.contact;
  EXPECT_LT(b.patch, 0.5 * f.patch);
  // The 2 mm band of a 25 mm ball is a cap of 2π · 25 · 2 = 314 mm² (the estimate adds about a point spacing).
  EXPECT_LT(std::min(b.patch_area_m2[0], b.patch_area_m2[1]), 450e-6);
  EXPECT_GT(std::min(f.patch_area_m2[0], f.patch_area_m2[1]), 1000e-6);  // 50 mm of face, most of its height
  EXPECT_NEAR(ball.grasps.front().candidate.width_m, 0.050, 0.003);
  // grip_val is the weighted mean of the terms.
  const ContactScoreWeights w;
  const double mean =
      (w.com * b.com + w.alignment * b.alignment + w.patch * b.patch + w.depth * b.depth) /
      (w.com + w.alignment + w.patch + w.depth);
  EXPECT_NEAR(ball.grasps.front().candidate.grip_val, mean, 1e-12);
}

TEST(ContactPlanner, SameSeedSameResult) {
  std::vector<Eigen::Vector3d> points;
  AddDisc(0.030, 0.015, 0.002, points);
  const PlannerOptions options = WideJaws();
  const ConvexHull disc = HullAboveTable(Matrix(points), options);
  const PlanResult a = PlanContactGrasps(disc, options);
  const PlanResult b = PlanContactGrasps(disc, options);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (std::size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(a.grasps[i].candidate.tip_centre, b.grasps[i].candidate.tip_centre);
    EXPECT_EQ(a.grasps[i].candidate.grip_val, b.grasps[i].candidate.grip_val);
  }
  EXPECT_EQ(a.rejected, b.rejected);
  ContactPlannerOptions other;
  other.seed = 2;
  EXPECT_NE(PlanContactGrasps(disc, options, other).rejected, a.rejected);
}

TEST(ContactPlanner, BadOptionsNameTheField) {
  const ConvexHull block = BoxHull({0.085, 0.057, 0.040}, FlatPose());
  ContactPlannerOptions o;
  o.samples = 0;
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { PlanContactGrasps(block, {}, o); }, "contact.samples"));
  o = {};
  o.min_engagement_m = 0.02;
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { PlanContactGrasps(block, {}, o); }, "contact.min_engagement_m = 0.02 must not exceed"));
  o = {};
  o.opening_margin_m = 0.068;
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { PlanContactGrasps(block, {}, o); }, "contact.opening_margin_m = 0.068"));
  o = {};
  o.weights = {0.0, 0.0, 0.0, 0.0};
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { PlanContactGrasps(block, {}, o); }, "contact.weight_"));
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { PlanContactGrasps(block, {}, {}, Eigen::Matrix3Xd::Zero(3, 2)); }, "PlanContactGrasps: normals has 2 columns"));
}

}  // namespace
}  // namespace grasp

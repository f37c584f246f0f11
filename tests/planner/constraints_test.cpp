// Each reduction of §6.4.4 on its own, counted by name (§6.4.6).
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "test_shapes.hpp"

using grasp::testing::ThrowsWithMessage;

namespace grasp {
namespace {

using testing::BoxHull;
using testing::FlatPose;
using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;

std::size_t Rejected(const PlanResult& r, Constraint c) { return r.rejected[static_cast<std::size_t>(c)]; }

Eigen::Isometry3d Tilted(double roll, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0, 0, z);
  return X;
}

TEST(Constraints, NamesAreTheDocumentedOnes) {
  const char* expected[] = {
      "facet_area",  "too_narrow",           "too_wide",        "contact_band", "outside_facet",
      "grasp_angle", "modelling_error_band", "table_collision", "tip_height",   "support_collision",
      "no_second_contact", "friction_cone",  // the antipodal baseline's own
      "not_parallel", "common_area",         // the flat-face baseline's own
      "object_collision"};                   // the contact planner's own (a pose constraint)
  static_assert(std::size(expected) == kConstraintCount);
  for (std::size_t c = 0; c < kConstraintCount; ++c) {
    EXPECT_STREQ(ConstraintName(static_cast<Constraint>(c)), expected[c]);
    EXPECT_EQ(IsObjectConstraint(static_cast<Constraint>(c)), c <= 4 || (c >= 10 && c <= 13)) << expected[c];
  }
}

TEST(Constraints, SmallFacetsAreSkippedWhole) {
  // A 12 mm cube: every face is 144 mm² < 250 mm² (§6.4.4.2).
  const PlanResult r = PlanGrasps(BoxHull(Eigen::Vector3d::Constant(0.012), FlatPose(), 0.002));
  EXPECT_EQ(r.status, PlanStatus::kNoGrasp);
  EXPECT_EQ(Rejected(r, Constraint::kFacetArea), r.candidates);
  EXPECT_THAT(r.Summary(), HasSubstr("facet_area"));
}

TEST(Constraints, TooWideAndTooNarrow) {
  const PlanResult wide = PlanGrasps(BoxHull(Eigen::Vector3d::Constant(0.090), FlatPose()));
  EXPECT_EQ(wide.status, PlanStatus::kNoGrasp);
  EXPECT_GT(Rejected(wide, Constraint::kTooWide), 0u);
  EXPECT_TRUE(wide.classes.empty());

  PlannerOptions options;
  options.gripper.min_opening_m = 0.060;  // the block's 57 and 40 mm are now too small
  const PlanResult narrow = PlanGrasps(BoxHull(Eigen::Vector3d(0.085, 0.057, 0.040), FlatPose()), options);
  EXPECT_EQ(narrow.status, PlanStatus::kNoGrasp);
  EXPECT_GT(Rejected(narrow, Constraint::kTooNarrow), 0u);
  EXPECT_GT(Rejected(narrow, Constraint::kTooWide), 0u);  // the 85 mm direction
}

TEST(Constraints, ContactBandDropsPointsShortOfTheFarSide) {
  // Opposite points on the box's side faces lie between the two faces: all but
  // those within contact_band_m of the far face are dropped (Figure 6-34).
  PlannerOptions options;
  const PlanResult r = PlanGrasps(BoxHull(Eigen::Vector3d(0.05, 0.06, 0.045), FlatPose()), options);
  EXPECT_GT(Rejected(r, Constraint::kContactBand), 0u);
  options.contact_band_m = 1.0;  // a band as deep as the object keeps them
  const PlanResult wide_band = PlanGrasps(BoxHull(Eigen::Vector3d(0.05, 0.06, 0.045), FlatPose()), options);
  EXPECT_EQ(Rejected(wide_band, Constraint::kContactBand), 0u);
  EXPECT_GT(wide_band.feasible, r.feasible);
}

TEST(Constraints, OutsideFacetWhenTheProjectionMissesThePolygon) {
  // Shear a box: its top is offset from its bottom in x, so points of the top
  // face project outside the bottom facet near one end (6-32 … 6-38).
  ConvexHull hull = BoxHull(Eigen::Vector3d(0.06, 0.05, 0.04), FlatPose());
  const Eigen::Vector3d shift(0.02, 0.0, 0.0);
  std::vector<char> top(static_cast<std::size_t>(hull.points.cols()), 0);
  for (int m : hull.facets[5].member_points) top[static_cast<std::size_t>(m)] = 1;  // +z face
  for (Eigen::Index p = 0; p < hull.points.cols(); ++p) {
    if (top[static_cast<std::size_t>(p)]) hull.points.col(p) += shift;
  }
  for (auto& v : hull.facets[5].vertices) v += shift;
  hull.facets[5].centroid += shift;
  const PlanResult r = PlanGrasps(hull);
  EXPECT_GT(Rejected(r, Constraint::kOutsideFacet), 0u);
}

TEST(Constraints, InteriorTestChecksTheClosingEdgeToo) {
  // The thesis loops over the edges x = 1 … n − 1 (6-32); the closing edge
  // p_n → p_1 must be tested as well. BoxHull's ±y facets list their vertices
  // so that the closing edge is the bottom one (z = 5 mm). Push the bottom
  // face's points 1 mm lower without changing the facets: projected onto a ±y
  // facet they lie beyond that edge only, and no grasp may use them.
  ConvexHull hull = BoxHull(Eigen::Vector3d(0.06, 0.05, 0.04), FlatPose());
  for (int m : hull.facets[4].member_points) hull.points(2, m) -= 0.001;  // facet 4: the −z face
  PlannerOptions options;
  options.contact_band_m = 1.0;  // keep every depth, so only the interior test decides
  options.max_grasps = 1000000;
  const PlanResult r = PlanGrasps(hull, options);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  ASSERT_EQ(r.grasps.size(), r.feasible);
  for (const auto& g : r.grasps) EXPECT_GE(g.candidate.p_facet.z(), 0.005 - 1e-12);
  EXPECT_GT(Rejected(r, Constraint::kOutsideFacet), 0u);
}

TEST(Constraints, GraspAngleWindow) {
  // Lying flat, the 40 mm class has vertical normals: θ = 0 or π (6-49).
  const PlanResult flat = PlanGrasps(BoxHull(Eigen::Vector3d(0.085, 0.057, 0.040), FlatPose()));
  EXPECT_GT(Rejected(flat, Constraint::kGraspAngle), 0u);
  // Reading the thesis window as ±20° about the horizontal (70° cone) also
  // closes a block tilted by 30°.
  PlannerOptions strict;
  strict.grasp_angle_min_rad = 70.0 * kPi / 180;
  strict.error_band_beta_rad = 0.0;
  const PlanResult tilted = PlanGrasps(BoxHull(Eigen::Vector3d(0.085, 0.057, 0.040), Tilted(0.52, 0.03)), strict);
  EXPECT_EQ(tilted.status, PlanStatus::kNoGrasp);
  EXPECT_GT(Rejected(tilted, Constraint::kGraspAngle), 0u);
  EXPECT_EQ(Rejected(tilted, Constraint::kModellingErrorBand), 0u);
}

TEST(Constraints, VerticalNormalsAreNeverGraspableEvenWithoutAWindow) {
  // With no grasp-angle window at all, the top and bottom faces (n = ±z) still
  // have no approach from above: they are counted under grasp_angle.
  PlannerOptions options;
  options.grasp_angle_min_rad = 0.0;
  options.max_grasps = 1000000;
  const PlanResult r = PlanGrasps(BoxHull(Eigen::Vector3d(0.085, 0.057, 0.040), FlatPose()), options);
  EXPECT_GT(Rejected(r, Constraint::kGraspAngle), 0u);
  for (const auto& g : r.grasps) EXPECT_LT(std::abs(g.candidate.normal.z()), 0.5);
}

TEST(Constraints, ModellingErrorBandRemovesNormalsNear60Degrees) {
  // Tilted by 30° about x, the ±y normals lie 60° from z_w, inside (55°, 65°).
  const ConvexHull hull = BoxHull(Eigen::Vector3d(0.085, 0.057, 0.040), Tilted(30.0 * kPi / 180, 0.03));
  const PlanResult r = PlanGrasps(hull);
  EXPECT_GT(Rejected(r, Constraint::kModellingErrorBand), 0u);
  for (const auto& g : r.grasps) {
    const double gamma = std::acos(std::abs(g.candidate.normal.z()));
    EXPECT_THAT(gamma,
                ::testing::Not(::testing::AllOf(::testing::Gt(55.0 * kPi / 180), ::testing::Lt(65.0 * kPi / 180))));
  }
  PlannerOptions off;
  off.error_band_beta_rad = 0.0;
  EXPECT_EQ(Rejected(PlanGrasps(hull, off), Constraint::kModellingErrorBand), 0u);
}

TEST(Constraints, TableCollisionForTiltedJawsNearTheTable) {
  // Tilted 45° and resting low: the lower jaw's outer edge, d1 = 35 + 10 mm out
  // along a 45° axis, drops 31.8 mm below tc (6-50, 6-51).
  PlannerOptions options;
  options.error_band_beta_rad = 0.0;
  const ConvexHull low = BoxHull(Eigen::Vector3d(0.05, 0.05, 0.05), Tilted(kPi / 4, 0.006));
  const PlanResult r = PlanGrasps(low, options);
  EXPECT_GT(Rejected(r, Constraint::kTableCollision), 0u);
  const double d2 = (0.035 + 0.010) * std::sin(kPi / 4);
  for (const auto& g : r.grasps) EXPECT_GT(g.candidate.tip_centre.z(), d2 - 1e-12);
  options.check_table_collision = false;
  EXPECT_EQ(Rejected(PlanGrasps(low, options), Constraint::kTableCollision), 0u);
}

TEST(Constraints, OptionsAreValidatedByName) {
  PlannerOptions options;
  options.gripper.min_opening_m = 0.08;
  EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>(
      [&] { PlanGrasps(BoxHull(Eigen::Vector3d::Constant(0.05), FlatPose()), options); }, "gripper.min_opening_m"));
  options = {};
  options.min_facet_area_m2 = -1.0;
  EXPECT_THROW(ValidatePlannerOptions(options), InvalidArgumentError);
  options = {};
  options.weights.area = std::nan("");
  EXPECT_THROW(ValidatePlannerOptions(options), InvalidArgumentError);
}

TEST(Constraints, OptionsRoundTripThroughYaml) {
  PlannerOptions a;
  a.gripper.max_opening_m = 0.1;
  a.weights.com = 2.5;
  a.check_table_collision = false;
  const std::string yaml = SaveOptionsYamlString(DescribePlannerOptions(a));
  PlannerOptions b;
  LoadOptionsYamlString(yaml, "saved.yaml", DescribePlannerOptions(b));
  EXPECT_EQ(b.gripper.max_opening_m, 0.1);
  EXPECT_EQ(b.weights.com, 2.5);
  EXPECT_FALSE(b.check_table_collision);
  EXPECT_THROW(LoadOptionsYamlString("planner:\n  max_opening_m: 0.1\n", "x.yaml", DescribePlannerOptions(b)),
               InvalidArgumentError);  // max_opening_m belongs to "gripper"
}

}  // namespace
}  // namespace grasp

// The embedding contract of grasp::planner (grasp_planner.hpp): the planners
// check the hull they are given and throw one error type for one kind of bad
// input, PlanResult::Rejected, the per-planner constraint lists, the §6.4.5
// hull-input filter, concurrent calls, and the options example of
// grasp/core/options.hpp run verbatim.
#include <gtest/gtest.h>

#include <fstream>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "grasp/core/error.hpp"
#include "grasp/core/options.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "grasp/planner/planner_options.hpp"
#include "hull/hull_test_util.hpp"
#include "test_shapes.hpp"

namespace grasp {
namespace {

const Eigen::Vector3d kBlock(0.085, 0.057, 0.040);  // thesis rectangular block (§8.2)

// The block lying flat, its bottom at the 5 mm the hull-input filter leaves (§6.4.5).
ConvexHull Block() { return testing::BoxHull(kBlock, testing::FlatPose()); }

using Planner = std::function<PlanResult(const ConvexHull&)>;

std::vector<std::pair<std::string, Planner>> AllPlanners() {
  AntipodalOptions antipodal;
  antipodal.samples = 200;  // the contract, not the search, is under test
  return {{"thesis", [](const ConvexHull& hull) { return PlanGrasps(hull); }},
          {"antipodal", [antipodal](const ConvexHull& hull) { return PlanAntipodalGrasps(hull, {}, antipodal); }},
          {"flat_face", [](const ConvexHull& hull) { return PlanFlatFaceGrasps(hull); }}};
}

// Every planner throws InvalidArgumentError for the hull, and the message
// names `field`.
void ExpectBadHull(const ConvexHull& hull, const std::string& field) {
  for (const auto& [name, plan] : AllPlanners()) {
    try {
      (void)plan(hull);
      ADD_FAILURE() << name << ": expected InvalidArgumentError naming " << field;
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << name << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": threw another type for " << field << ": " << e.what();
    }
  }
}

TEST(PlannerContract, AGoodHullPlansWithEach) {
  for (const auto& [name, plan] : AllPlanners()) {
    const PlanResult result = plan(Block());
    EXPECT_EQ(result.status, PlanStatus::kOk) << name << ": " << result.Summary();
  }
}

TEST(PlannerContract, MemberIndexOutOfRange) {
  ConvexHull hull = Block();
  hull.facets[2].member_points.push_back(static_cast<int>(hull.points.cols()));
  ExpectBadHull(hull, "hull.facets[2].member_points[");
  hull = Block();
  hull.facets[0].member_points.front() = -1;
  ExpectBadHull(hull, "hull.facets[0].member_points[0] = -1");
}

TEST(PlannerContract, FacetAreaNegativeOrNotFinite) {
  ConvexHull hull = Block();
  hull.facets[1].area = -1e-6;
  ExpectBadHull(hull, "hull.facets[1].area = -1e-06");
  hull.facets[1].area = std::numeric_limits<double>::quiet_NaN();
  ExpectBadHull(hull, "hull.facets[1].area = nan");
  hull.facets[1].area = std::numeric_limits<double>::infinity();
  ExpectBadHull(hull, "hull.facets[1].area = inf");
}

TEST(PlannerContract, NormalNotUnit) {
  ConvexHull hull = Block();
  hull.facets[3].normal *= 2.0;
  ExpectBadHull(hull, "hull.facets[3].normal");
  hull = Block();
  hull.facets[3].normal.setZero();
  ExpectBadHull(hull, "has length 0: expected a unit vector");
  // Rounding of a computed normal (a few ulps) is fine.
  hull = Block();
  hull.facets[3].normal *= 1.0 + 4e-16;
  for (const auto& [name, plan] : AllPlanners()) EXPECT_NO_THROW((void)plan(hull)) << name;
}

TEST(PlannerContract, NonFinitePointsVerticesAndCentres) {
  ConvexHull hull = Block();
  hull.points(1, 17) = std::numeric_limits<double>::quiet_NaN();
  ExpectBadHull(hull, "hull.points column 17");
  hull = Block();
  hull.facets[4].vertices[1].x() = std::numeric_limits<double>::infinity();
  ExpectBadHull(hull, "hull.facets[4].vertices[1]");
  hull = Block();
  hull.facets[4].vertices.resize(2);
  ExpectBadHull(hull, "hull.facets[4].vertices has 2 vertices");
  hull = Block();
  hull.solid_centroid.z() = std::numeric_limits<double>::quiet_NaN();
  ExpectBadHull(hull, "hull.solid_centroid");
  hull = Block();
  hull.vertex_indices.push_back(1 << 20);
  ExpectBadHull(hull, "hull.vertex_indices[");
  hull = Block();
  hull.triangles.push_back({0, 1, -3});
  ExpectBadHull(hull, "][2] = -3");
}

TEST(PlannerContract, BadOptionsAreTheSameErrorTypeForEach) {
  PlannerOptions options;
  options.min_facet_area_m2 = -1.0;
  EXPECT_THROW((void)PlanGrasps(Block(), options), InvalidArgumentError);
  EXPECT_THROW((void)PlanAntipodalGrasps(Block(), options), InvalidArgumentError);
  EXPECT_THROW((void)PlanFlatFaceGrasps(Block(), options), InvalidArgumentError);
  options = PlannerOptions{};
  options.max_grasps = 0;
  EXPECT_THROW((void)PlanGrasps(Block(), options), InvalidArgumentError);
  EXPECT_THROW((void)PlanAntipodalGrasps(Block(), options), InvalidArgumentError);
  EXPECT_THROW((void)PlanFlatFaceGrasps(Block(), options), InvalidArgumentError);
  FlatFaceOptions flat_face;
  flat_face.parallel_tolerance_rad = 2.0;  // beyond π/2
  try {
    (void)PlanFlatFaceGrasps(Block(), {}, flat_face);
    ADD_FAILURE() << "expected InvalidArgumentError";
  } catch (const InvalidArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("flat_face.parallel_tolerance_rad = 2"), std::string::npos) << e.what();
  }
  flat_face = FlatFaceOptions{};
  flat_face.min_common_area_m2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)PlanFlatFaceGrasps(Block(), {}, flat_face), InvalidArgumentError);
}

TEST(PlannerContract, PlannerNamesRoundTripAndPlanWithDispatches) {
  for (const PlannerKind kind :
       {PlannerKind::kThesis, PlannerKind::kAntipodal, PlannerKind::kFlatFace, PlannerKind::kContact}) {
    EXPECT_EQ(PlannerKindFromName(PlannerKindName(kind)), kind);
  }
  EXPECT_EQ(PlannerKindNames(), (std::vector<std::string>{"thesis", "antipodal", "flat_face", "contact"}));
  try {
    (void)PlannerKindFromName("bone");
    ADD_FAILURE() << "expected InvalidArgumentError";
  } catch (const InvalidArgumentError& e) {
    EXPECT_STREQ(e.what(), "planner 'bone' is unknown; expected thesis, antipodal, flat_face or contact");
  }
  const ConvexHull hull = Block();
  EXPECT_EQ(PlanWith(PlannerKind::kThesis, hull, {}).candidates, PlanGrasps(hull).candidates);
  EXPECT_EQ(PlanWith(PlannerKind::kAntipodal, hull, {}).candidates, PlanAntipodalGrasps(hull).candidates);
  EXPECT_EQ(PlanWith(PlannerKind::kFlatFace, hull, {}).candidates, 15u);  // 6 facets: 6·5/2 pairs
  EXPECT_EQ(PlanWith(PlannerKind::kContact, hull, {}).candidates, PlanContactGrasps(hull).candidates);
  EXPECT_NE(PlanGrasps(hull).candidates, 15u);
}

TEST(PlannerContract, RejectedIsTheCountPerConstraint) {
  PlannerOptions options;
  options.min_facet_area_m2 = 0.003;  // the two 57 x 40 mm ends (2280 mm²) fail it
  const PlanResult result = PlanGrasps(Block(), options);
  std::size_t total = 0;
  for (std::size_t i = 0; i < kConstraintCount; ++i) {
    const auto c = static_cast<Constraint>(i);
    EXPECT_EQ(result.Rejected(c), result.rejected[i]) << ConstraintName(c);
    total += result.Rejected(c);
  }
  EXPECT_GT(result.Rejected(Constraint::kFacetArea), 0u);
  EXPECT_EQ(total + result.feasible, result.candidates);
}

TEST(PlannerContract, EachPlannerListsItsOwnConstraints) {
  const std::vector<Constraint> thesis = PlannerConstraints(PlannerKind::kThesis);
  const std::vector<Constraint> antipodal = PlannerConstraints(PlannerKind::kAntipodal);
  auto names = [](const std::vector<Constraint>& list) {
    std::string text;
    for (const Constraint c : list) text += std::string(text.empty() ? "" : " ") + ConstraintName(c);
    return text;
  };
  EXPECT_EQ(names(thesis),
            "facet_area too_narrow too_wide contact_band outside_facet grasp_angle modelling_error_band "
            "table_collision tip_height support_collision");
  EXPECT_EQ(names(antipodal),
            "too_narrow too_wide grasp_angle modelling_error_band table_collision tip_height support_collision "
            "no_second_contact friction_cone");
  EXPECT_EQ(names(PlannerConstraints(PlannerKind::kFlatFace)),
            "too_narrow too_wide grasp_angle modelling_error_band table_collision tip_height support_collision "
            "not_parallel common_area");
  EXPECT_EQ(names(PlannerConstraints(PlannerKind::kContact)),
            "facet_area too_narrow too_wide contact_band outside_facet grasp_angle modelling_error_band "
            "table_collision tip_height support_collision no_second_contact friction_cone object_collision");
  EXPECT_FALSE(IsObjectConstraint(Constraint::kObjectCollision));
  EXPECT_TRUE(IsObjectConstraint(Constraint::kNotParallel));
  EXPECT_TRUE(IsObjectConstraint(Constraint::kCommonArea));
  EXPECT_TRUE(IsObjectConstraint(Constraint::kNoSecondContact));
  EXPECT_TRUE(IsObjectConstraint(Constraint::kFrictionCone));
  EXPECT_FALSE(IsObjectConstraint(Constraint::kTipHeight));
}

TEST(PlannerContract, ConcurrentCallsGiveTheSerialResult) {
  const ConvexHull hull = Block();
  const PlanResult serial = PlanGrasps(hull);
  const PlanResult serial_antipodal = PlanAntipodalGrasps(hull);
  std::vector<PlanResult> results(4), antipodal_results(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < results.size(); ++t) {
    threads.emplace_back([&, t] {
      results[t] = PlanGrasps(hull);
      antipodal_results[t] = PlanAntipodalGrasps(hull);
    });
  }
  for (auto& thread : threads) thread.join();
  ASSERT_FALSE(serial.grasps.empty()) << serial.Summary();
  for (std::size_t t = 0; t < results.size(); ++t) {
    EXPECT_EQ(results[t].rejected, serial.rejected) << "thread " << t;
    ASSERT_EQ(results[t].grasps.size(), serial.grasps.size()) << "thread " << t;
    EXPECT_TRUE(results[t].grasps.front().pose.X_WG.matrix() == serial.grasps.front().pose.X_WG.matrix());
    EXPECT_EQ(antipodal_results[t].rejected, serial_antipodal.rejected) << "thread " << t;
    ASSERT_EQ(antipodal_results[t].grasps.size(), serial_antipodal.grasps.size()) << "thread " << t;
  }
}

TEST(HullInputFilter, KeepsThePointsAtLeastTheMinimumAboveTheSupport) {
  Eigen::Matrix3Xd points(3, 6);
  points << 0.0, 0.01, 0.02, 0.03, 0.10, 0.10,  //
      0.0, 0.0, 0.0, 0.0, 0.0, 0.0,             //
      0.0, 0.0049, 0.005, 0.03, 0.005, 0.02;
  PlannerOptions options;  // 5 mm above the table plane z_w = 0 (§6.4.5)
  ASSERT_EQ(options.min_point_height_m, 0.005);
  EXPECT_EQ(PointsAboveSupport(points, options), (std::vector<int>{2, 3, 4, 5}));  // exactly 5 mm is kept
  // A bump of radius 10 mm at x = 0.1 raises the support there to 10 mm.
  options.support = SupportSurface{0.0, {{Eigen::Vector3d(0.1, 0.0, 0.0), 0.010}}};
  EXPECT_EQ(PointsAboveSupport(points, options), (std::vector<int>{2, 3, 5}));
  options.support.reset();
  options.min_point_height_m = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(PointsAboveSupport(points, options).size(), 6u);
  options.min_point_height_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)PointsAboveSupport(points, options), InvalidArgumentError);
  const Eigen::Matrix3Xd kept = SelectPoints(points, {3, 5});
  EXPECT_TRUE(kept.col(0) == points.col(3) && kept.col(1) == points.col(5));
  EXPECT_THROW((void)SelectPoints(points, {6}), InvalidArgumentError);
}

TEST(HullInputFilter, HullIndicesIndexTheFilteredCloud) {
  // A box standing on the table: the hull of the filtered cloud has no facet
  // below 5 mm, and its member indices name columns of the filtered cloud.
  const ConvexHull box = testing::BoxHull(kBlock, Eigen::Isometry3d::Identity(), 0.002);
  const std::vector<int> kept = PointsAboveSupport(box.points, PlannerOptions{});
  ASSERT_LT(kept.size(), static_cast<std::size_t>(box.points.cols()));
  const Eigen::Matrix3Xd cloud = SelectPoints(box.points, kept);
  const ConvexHull hull = ComputeConvexHull(cloud);
  EXPECT_TRUE(hull.points == cloud);
  EXPECT_GE(hull.points.row(2).minCoeff(), 0.005);
  for (const HullFacet& facet : hull.facets) {
    for (const int m : facet.member_points) {
      ASSERT_LT(m, cloud.cols());
      // Within the 2 mm allowance (plus 1e-9 m of rounding slack) of its facet's plane.
      EXPECT_LE(std::abs(facet.normal.dot(cloud.col(m)) + facet.offset), 0.002 + 1e-9);
    }
  }
}

TEST(HullInputFilter, SelectingFromAMovedCloudGivesTheCopysResult) {
  Eigen::Matrix3Xd points(3, 6);
  for (int i = 0; i < 6; ++i) points.col(i) = Eigen::Vector3d(0.1 * i, 1.0 + i, -2.0 * i);
  const std::vector<std::vector<int>> selections = {
      {2, 3, 5}, {0, 1, 2, 3, 4, 5}, {1, 4}, {5}, {}, {5, 3}, {3, 3, 4}, {0, 5, 1}};
  for (const auto& indices : selections) {
    const Eigen::Matrix3Xd copied = SelectPoints(points, indices);
    Eigen::Matrix3Xd cloud = points;
    const Eigen::Matrix3Xd moved = SelectPoints(std::move(cloud), indices);
    ASSERT_EQ(moved.cols(), static_cast<Eigen::Index>(indices.size()));
    EXPECT_TRUE(moved == copied) << ::testing::PrintToString(indices);
    EXPECT_EQ(cloud.cols(), 0) << ::testing::PrintToString(indices);
  }
  // Out of range: the same error as the copy, and the cloud is left as given.
  for (const std::vector<int>& bad : {std::vector<int>{2, 6}, std::vector<int>{-1, 2}}) {
    Eigen::Matrix3Xd cloud = points;
    EXPECT_THROW((void)SelectPoints(std::move(cloud), bad), InvalidArgumentError);
    EXPECT_TRUE(cloud == points);
  }
}


TEST(HullInputFilter, AMovedCloudGivesTheSameHullAsACopiedOne) {
  // A box on a 2 mm grid, tilted 0.3 rad through the 5 mm plane: the filter
  // drops the points below it, scattered through the cloud's order.
  const Eigen::Isometry3d X_WO = testing::FlatPose() * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX());
  const ConvexHull box = testing::BoxHull(kBlock, X_WO, 0.002);
  const std::vector<int> kept = PointsAboveSupport(box.points, PlannerOptions{});
  ASSERT_LT(kept.size(), static_cast<std::size_t>(box.points.cols()));
  ASSERT_GT(kept.size(), 100u);
  for (const HullBackend backend : {HullBackend::kCgal, HullBackend::kQhull}) {
    SCOPED_TRACE(HullBackendName(backend));
    HullOptions options;
    options.backend = backend;
    const Eigen::Matrix3Xd filtered = SelectPoints(box.points, kept);
    const ConvexHull copied = ComputeConvexHull(filtered, options);  // the const& overload
    EXPECT_TRUE(copied.points == filtered);
    Eigen::Matrix3Xd cloud = box.points;
    const ConvexHull moved = ComputeConvexHull(SelectPoints(std::move(cloud), kept), options);
    EXPECT_EQ(cloud.cols(), 0);
    test::ExpectIdenticalHulls(moved, copied);
    Eigen::Matrix3Xd again = filtered;
    test::ExpectIdenticalHulls(ComputeConvexHull(std::move(again), options), copied);
    EXPECT_EQ(again.cols(), 0);
  }
}

TEST(HullInputFilter, AMovedFromOrRejectedCloudIsReportedNotUsed) {
  Eigen::Matrix3Xd tetrahedron(3, 4);
  tetrahedron << 0, 0.03, 0, 0,  //
      0, 0, 0.03, 0,             //
      0, 0, 0, 0.03;
  Eigen::Matrix3Xd points = tetrahedron;
  const ConvexHull hull = ComputeConvexHull(std::move(points));
  EXPECT_TRUE(hull.points == tetrahedron);
  EXPECT_EQ(hull.facets.size(), 4u);
  // The moved-from matrix is empty: given again, it is a cloud of 0 points.
  ASSERT_EQ(points.cols(), 0);
  try {
    (void)ComputeConvexHull(std::move(points));
    ADD_FAILURE() << "a moved-from cloud was accepted";
  } catch (const DegenerateInputError& e) {
    EXPECT_NE(std::string(e.what()).find("cloud has 0 points"), std::string::npos) << e.what();
  }
  // Invalid options and NaN are reported before the move: the points stay the caller's.
  HullOptions bad;
  bad.off_plane_allowance_m = -1.0;
  points = tetrahedron;
  EXPECT_THROW((void)ComputeConvexHull(std::move(points), bad), InvalidArgumentError);
  EXPECT_TRUE(points == tetrahedron);
  Eigen::Matrix3Xd with_nan = tetrahedron;
  with_nan(2, 3) = std::numeric_limits<double>::quiet_NaN();
  points = with_nan;
  EXPECT_THROW((void)ComputeConvexHull(std::move(points)), DegenerateInputError);
  ASSERT_EQ(points.cols(), 4);
  EXPECT_TRUE(std::isnan(points(2, 3)));
}

TEST(PlannerOptionsYaml, MovedKeysNameTheirNewPlace) {
  PlannerOptions planner;
  AntipodalOptions antipodal;
  std::vector<OptionGroup> groups = DescribePlannerOptions(planner);
  groups.push_back(DescribeAntipodalOptions(antipodal));
  const std::pair<const char*, const char*> moved[] = {
      {"planner:\n  friction_coefficient: 0.4\n", "planner.friction_coefficient: this key has moved to antipodal.friction_coefficient"},
      {"planner:\n  antipodal_samples: 10\n", "planner.antipodal_samples: this key has moved to antipodal.samples"},
      {"planner:\n  antipodal_seed: 3\n", "planner.antipodal_seed: this key has moved to antipodal.seed"},
  };
  for (const auto& [yaml, message] : moved) {
    try {
      LoadOptionsYamlString(yaml, "old.yaml", groups);
      ADD_FAILURE() << "expected InvalidArgumentError for " << yaml;
    } catch (const InvalidArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  LoadOptionsYamlString("antipodal:\n  friction_coefficient: 0.4\n  samples: 10\n  seed: 3\n"
                        "planner:\n  min_point_height_m: -.inf\n",
                        "new.yaml", groups);
  EXPECT_EQ(antipodal.friction_coefficient, 0.4);
  EXPECT_EQ(antipodal.samples, 10);
  EXPECT_EQ(antipodal.seed, 3);
  EXPECT_TRUE(std::isinf(planner.min_point_height_m) && planner.min_point_height_m < 0);
  const std::string saved = SaveOptionsYamlString(groups);
  EXPECT_EQ(saved.find("antipodal_samples"), std::string::npos) << "moved keys are not saved";
  EXPECT_NE(saved.find("min_point_height_m: -.inf"), std::string::npos) << saved;
}

// The example of grasp/core/options.hpp, verbatim (the test checks the header
// still shows exactly this text), loaded into the groups it names.
constexpr const char* kHeaderExample =
    "planner:\n"
    "  min_facet_area_m2: 250.0e-6\n"
    "gripper:\n"
    "  max_opening_m: 0.070\n"
    "hull:\n"
    "  off_plane_allowance_m: 0.002\n";

TEST(OptionsHeaderExample, IsVerbatimAndLoads) {
  std::ifstream header(std::string(GRASP_SOURCE_DIR) + "/include/grasp/core/options.hpp");
  ASSERT_TRUE(header) << "cannot read include/grasp/core/options.hpp";
  std::string example;
  bool inside = false;
  for (std::string line; std::getline(header, line);) {
    if (line.rfind("// File layout:", 0) == 0) {
      inside = true;
      continue;
    }
    if (!inside) continue;
    if (line == "//") {
      if (!example.empty()) break;  // the blank comment line after the example
      continue;
    }
    ASSERT_EQ(line.rfind("//   ", 0), 0u) << "unexpected line in the example: " << line;
    example += line.substr(5) + "\n";
  }
  EXPECT_EQ(example, kHeaderExample) << "the header's example changed: update it here too";

  HullOptions hull;
  PlannerOptions planner;
  planner.min_facet_area_m2 = 1.0;  // the example must set these
  planner.gripper.max_opening_m = 0.5;
  hull.off_plane_allowance_m = 0.5;
  std::vector<OptionGroup> groups = {DescribeHullOptions(hull)};
  for (auto& g : DescribePlannerOptions(planner)) groups.push_back(std::move(g));
  LoadOptionsYamlString(example, "options.hpp example", groups);
  EXPECT_EQ(planner.min_facet_area_m2, 250.0e-6);
  EXPECT_EQ(planner.gripper.max_opening_m, 0.070);
  EXPECT_EQ(hull.off_plane_allowance_m, 0.002);
}

}  // namespace
}  // namespace grasp

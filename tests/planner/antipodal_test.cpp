// Tests of the antipodal baseline planner (PlanAntipodalGrasps) on sampled
// clouds of the thesis objects (§8.2: the 85 x 57 x 40 mm block; a 64 mm
// tennis ball), through the real hull (ComputeConvexHull, §6.2).
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <numbers>
#include <numeric>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "grasp/hull/convex_hull.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "test_shapes.hpp"

namespace grasp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
const Eigen::Vector3d kBlock(0.085, 0.057, 0.040);  // thesis rectangular block (§8.2), lying flat
constexpr double kBallDiameter = 0.064;             // tennis ball
// Surface noise of the sampled clouds: ±0.3 mm uniform per coordinate, a
// laser-scan-like error inside the thesis's 2 mm modelling allowance.
constexpr double kNoise = 0.0003;
// Two opposite surfaces each off by up to kNoise·√3 and p2 up to a few mm off
// the closing line (adding well under 0.2 mm over 57 mm) keep a grasp's width
// within 1 mm of the true width.
constexpr double kWidthTol = 0.001;
// The best grasp's axis: its grip_val bounds its angle to both contact normals
// (the best use under 5% of the 26.6° cone, about 1.3°), and estimated normals
// on a noisy face of the 2.7k-point block are off by 1.3° on average (a few
// degrees at worst), so the axis is within 4° of horizontal.
constexpr double kAxisTol = 4.0 * kDeg;
constexpr int kThesisCloudSize = 2700;  // about the size of the thesis's point clouds

std::size_t Rejected(const PlanResult& r, Constraint c) { return r.rejected[static_cast<std::size_t>(c)]; }
std::size_t TotalRejected(const PlanResult& r) { return std::accumulate(r.rejected.begin(), r.rejected.end(), std::size_t{0}); }

// Uniform samples of the surface of the box [-sx/2, sx/2] x [-sy/2, sy/2] x
// [0, sz] lying on the table (faces chosen by area), each coordinate moved by
// up to ±noise. The bottom face lies on the table and is left out unless asked for.
Eigen::Matrix3Xd SampleBox(const Eigen::Vector3d& size, int count, double noise, std::uint64_t seed,
                           bool with_bottom = false) {
  Rng rng(seed);
  const double sx = size.x(), sy = size.y(), sz = size.z();
  // -x, +x, -y, +y, top, bottom
  const double areas[6] = {sy * sz, sy * sz, sx * sz, sx * sz, sx * sy, with_bottom ? sx * sy : 0.0};
  const double total = std::accumulate(std::begin(areas), std::end(areas), 0.0);
  Eigen::Matrix3Xd points(3, count);
  for (int i = 0; i < count; ++i) {
    double pick = rng.Uniform(0.0, total);
    int face = 0;
    while (face < 5 && pick >= areas[face]) pick -= areas[face++];
    const double u = rng.Uniform01(), v = rng.Uniform01();
    Eigen::Vector3d p;
    switch (face) {
      case 0: p = {-sx / 2, (u - 0.5) * sy, v * sz}; break;
      case 1: p = {sx / 2, (u - 0.5) * sy, v * sz}; break;
      case 2: p = {(u - 0.5) * sx, -sy / 2, v * sz}; break;
      case 3: p = {(u - 0.5) * sx, sy / 2, v * sz}; break;
      case 4: p = {(u - 0.5) * sx, (v - 0.5) * sy, sz}; break;
      default: p = {(u - 0.5) * sx, (v - 0.5) * sy, 0.0}; break;
    }
    for (int a = 0; a < 3; ++a) p[a] += rng.Uniform(-noise, noise);
    points.col(i) = p;
  }
  return points;
}

// Uniform samples of a sphere of the given diameter resting on the table.
Eigen::Matrix3Xd SampleBall(double diameter, int count, double noise, std::uint64_t seed) {
  Rng rng(seed);
  const Eigen::Vector3d centre(0.0, 0.0, diameter / 2);
  Eigen::Matrix3Xd points(3, count);
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d p = centre + diameter / 2 * rng.UnitVector();
    for (int a = 0; a < 3; ++a) p[a] += rng.Uniform(-noise, noise);
    points.col(i) = p;
  }
  return points;
}

// The box's side and top faces sampled on a regular grid at cell centres
// (no point on an edge), the ±y faces on the same (x, z) grid so that every
// +y point has an exactly opposite −y point.
Eigen::Matrix3Xd GridBox(const Eigen::Vector3d& size, double spacing) {
  const auto cells = [&](double length) { return static_cast<int>(std::round(length / spacing)); };
  const auto centre = [&](double length, int i) { return (i + 0.5) * length / cells(length) - length / 2; };
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < cells(size.x()); ++i) {
    for (int k = 0; k < cells(size.z()); ++k) {
      const double x = centre(size.x(), i), z = centre(size.z(), k) + size.z() / 2;
      points.emplace_back(x, -size.y() / 2, z);
      points.emplace_back(x, size.y() / 2, z);
    }
  }
  for (int j = 0; j < cells(size.y()); ++j) {
    for (int k = 0; k < cells(size.z()); ++k) {
      const double y = centre(size.y(), j), z = centre(size.z(), k) + size.z() / 2;
      points.emplace_back(-size.x() / 2, y, z);
      points.emplace_back(size.x() / 2, y, z);
    }
  }
  for (int i = 0; i < cells(size.x()); ++i) {
    for (int j = 0; j < cells(size.y()); ++j) points.emplace_back(centre(size.x(), i), centre(size.y(), j), size.z());
  }
  Eigen::Matrix3Xd cloud(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t p = 0; p < points.size(); ++p) cloud.col(static_cast<Eigen::Index>(p)) = points[p];
  return cloud;
}

// The exact outward normals of GridBox points (which lie exactly on their face).
Eigen::Matrix3Xd GridBoxNormals(const Eigen::Matrix3Xd& points, const Eigen::Vector3d& size) {
  Eigen::Matrix3Xd normals(3, points.cols());
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::Vector3d p = points.col(i);
    if (std::abs(p.y()) == size.y() / 2) {
      normals.col(i) = Eigen::Vector3d(0, p.y() > 0 ? 1 : -1, 0);
    } else if (std::abs(p.x()) == size.x() / 2) {
      normals.col(i) = Eigen::Vector3d(p.x() > 0 ? 1 : -1, 0, 0);
    } else {
      normals.col(i) = Eigen::Vector3d::UnitZ();
    }
  }
  return normals;
}

Eigen::Vector3d Axis(const GraspCandidate& g) { return (g.p_opposite - g.p_facet).normalized(); }

// Everything a returned antipodal grasp must satisfy, whatever the object.
void ExpectValidGrasps(const PlanResult& result, const PlannerOptions& options, const AntipodalOptions& antipodal = {}) {
  EXPECT_EQ(result.candidates, static_cast<std::size_t>(antipodal.samples));
  EXPECT_EQ(result.feasible + TotalRejected(result), result.candidates);
  EXPECT_TRUE(result.classes.empty());
  EXPECT_LE(result.grasps.size(), static_cast<std::size_t>(options.max_grasps));
  EXPECT_LE(result.grasps.size(), result.feasible);
  EXPECT_EQ(result.status == PlanStatus::kOk, !result.grasps.empty());
  const double cone = std::atan(antipodal.friction_coefficient);
  std::set<std::pair<std::vector<double>, std::vector<double>>> pairs;
  for (std::size_t i = 0; i < result.grasps.size(); ++i) {
    const auto& g = result.grasps[i].candidate;
    const auto& pose = result.grasps[i].pose;
    SCOPED_TRACE(::testing::Message() << "grasp " << i);
    if (i > 0) {
      EXPECT_GE(result.grasps[i - 1].candidate.grip_val, g.grip_val);
    }
    EXPECT_GE(g.grip_val, 0.0);
    EXPECT_LE(g.grip_val, 1.0);
    EXPECT_EQ(g.facet, -1);
    EXPECT_EQ(g.class_id, -1);
    EXPECT_EQ(g.facet_area_m2, 0.0);
    EXPECT_EQ(g.terms.area + g.terms.com + g.terms.centre, 0.0);
    EXPECT_GE(g.width_m, options.gripper.min_opening_m);
    EXPECT_LE(g.width_m, options.gripper.max_opening_m);
    // 1e-12: the same norm recomputed (ulps of 0.05 m) and a unit normal (ulps of 1).
    EXPECT_NEAR(g.width_m, (g.p_opposite - g.p_facet).norm(), 1e-12);
    EXPECT_NEAR(g.normal.norm(), 1.0, 1e-12);
    // Antipodal: the axis within the friction cone at p1 (about −n1).
    const Eigen::Vector3d axis = Axis(g);
    EXPECT_LE(std::acos(std::clamp(axis.dot(-g.normal), -1.0, 1.0)), cone + 1e-9);
    // 1e-12 m: the tip centre is the contacts' midpoint, recomputed (ulps of 0.1 m coordinates).
    EXPECT_LT((g.tip_centre - 0.5 * (g.p_facet + g.p_opposite)).norm(), 1e-12);
    EXPECT_GE(g.tip_centre.z(), options.min_tip_height_m);
    EXPECT_LT((pose.X_WG.translation() - g.tip_centre).norm(), 1e-12);
    EXPECT_NEAR(std::abs(pose.X_WG.linear().col(0).dot(g.normal)), 1.0, 1e-9);  // x_G along the closing axis
    // One grasp per contact pair, in either order.
    std::vector<double> a(g.p_facet.data(), g.p_facet.data() + 3), b(g.p_opposite.data(), g.p_opposite.data() + 3);
    if (b < a) std::swap(a, b);
    EXPECT_TRUE(pairs.emplace(a, b).second) << "duplicate contact pair";
  }
}

struct BlockFixture {
  ConvexHull hull = testing::HullAboveTable(SampleBox(kBlock, kThesisCloudSize, kNoise, 7));
};

TEST(Antipodal, BlockIsGraspedAcrossIts57mmFaces) {
  const BlockFixture block;
  PlannerOptions options;
  options.max_grasps = 200;
  const PlanResult result = PlanAntipodalGrasps(block.hull, options);
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.Summary();
  ExpectValidGrasps(result, options);
  const auto& best = result.grasps.front().candidate;
  EXPECT_NEAR(best.width_m, kBlock.y(), kWidthTol);
  EXPECT_LE(std::abs(std::asin(Axis(best).z())), kAxisTol);
  EXPECT_GE(std::abs(Axis(best).y()), std::cos(kAxisTol));
  EXPECT_GE(std::abs(best.normal.y()), std::cos(kAxisTol));
  // 85 mm does not fit the 70 mm jaws and the 40 mm grasp is vertical: every
  // feasible grasp squeezes the 57 mm faces.
  for (const auto& planned : result.grasps) {
    EXPECT_NEAR(planned.candidate.width_m, kBlock.y(), kWidthTol);
  }
  EXPECT_GT(Rejected(result, Constraint::kTooWide), 0u);  // across the 85 mm
  // Down from the top: the bottom is cut by the 5 mm filter (§6.4.5), so the line finds no second contact.
  EXPECT_GT(Rejected(result, Constraint::kNoSecondContact), 0u);
  // The thesis's own names are never counted by this planner.
  for (const Constraint c : {Constraint::kFacetArea, Constraint::kContactBand, Constraint::kOutsideFacet}) {
    EXPECT_EQ(result.Rejected(c), 0u) << ConstraintName(c);
  }
}

TEST(Antipodal, SameSeedSameResultOtherSeedStillValid) {
  const BlockFixture block;
  PlannerOptions options;
  const PlanResult a = PlanAntipodalGrasps(block.hull, options);
  const PlanResult b = PlanAntipodalGrasps(block.hull, options);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  EXPECT_EQ(a.rejected, b.rejected);
  EXPECT_EQ(a.feasible, b.feasible);
  for (std::size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(a.grasps[i].candidate.p_facet, b.grasps[i].candidate.p_facet);
    EXPECT_EQ(a.grasps[i].candidate.opposite_point, b.grasps[i].candidate.opposite_point);
    EXPECT_EQ(a.grasps[i].candidate.grip_val, b.grasps[i].candidate.grip_val);
    EXPECT_EQ(a.grasps[i].pose.X_WG.matrix(), b.grasps[i].pose.X_WG.matrix());
  }

  AntipodalOptions other_seed;
  other_seed.seed = 12345;
  const PlanResult c = PlanAntipodalGrasps(block.hull, options, other_seed);
  ASSERT_EQ(c.status, PlanStatus::kOk) << c.Summary();
  ExpectValidGrasps(c, options, other_seed);
  EXPECT_NEAR(c.grasps.front().candidate.width_m, kBlock.y(), kWidthTol);
  EXPECT_LE(std::abs(std::asin(Axis(c.grasps.front().candidate).z())), kAxisTol);
  // The seed drives the sampler: another seed draws other first contacts.
  EXPECT_TRUE(c.rejected != a.rejected || c.feasible != a.feasible ||
              c.grasps.front().candidate.p_facet != a.grasps.front().candidate.p_facet);
}

// Angles between the estimated normals n1 (returned as the grasps' normals at
// p1 = p_facet) and the true outward normals of the block's side faces, for
// the first contacts farther than `edge_margin` from the face's edges. Jaws
// wide enough for the 85 mm and a friction cone of 84° (μ = 10) let almost
// every side-face sample through.
std::vector<double> SideFaceNormalErrors(const Eigen::Matrix3Xd& cloud, double on_face, double edge_margin) {
  const ConvexHull hull = testing::HullAboveTable(cloud);
  PlannerOptions options;
  AntipodalOptions antipodal;
  antipodal.friction_coefficient = 10.0;
  options.gripper.max_opening_m = 0.1;
  options.max_grasps = 1000000;
  const PlanResult result = PlanAntipodalGrasps(hull, options, antipodal);
  EXPECT_EQ(result.status, PlanStatus::kOk) << result.Summary();
  std::vector<double> errors;
  for (const auto& planned : result.grasps) {
    const Eigen::Vector3d p = planned.candidate.p_facet;
    for (int axis = 0; axis < 2; ++axis) {  // the ±x and ±y faces
      const int other = 1 - axis;
      if (std::abs(std::abs(p[axis]) - kBlock[axis] / 2) > on_face) continue;
      if (std::abs(p[other]) > kBlock[other] / 2 - edge_margin || p.z() > kBlock.z() - edge_margin) continue;
      Eigen::Vector3d truth = Eigen::Vector3d::Zero();
      truth[axis] = p[axis] > 0 ? 1.0 : -1.0;
      errors.push_back(std::acos(std::clamp(planned.candidate.normal.dot(truth), -1.0, 1.0)));
    }
  }
  return errors;
}

TEST(Antipodal, EstimatedNormalsOnBoxFacesAreWithin5Degrees) {
  // Noise-free: farther from the edges than the k-NN patch (about 3.5 mm at
  // 10k points), a neighbourhood lies on one face and its plane is the face's.
  constexpr double kNormalTol = 5.0 * kDeg;
  const std::vector<double> errors = SideFaceNormalErrors(SampleBox(kBlock, 10000, 0.0, 3), 1e-12, 0.006);
  EXPECT_GT(errors.size(), 300u);  // the check is not empty
  for (double e : errors) EXPECT_LE(e, kNormalTol);
}

TEST(Antipodal, EstimatedNormalsAverageTheNoise) {
  // ±0.3 mm noise at thesis density: a 16-point patch (about 7 mm across)
  // averages it to about a degree; a wrong sign or an unfitted plane would be
  // tens of degrees. Points within the noise of a face plane, away from edges.
  constexpr double kMeanNormalTol = 2.0 * kDeg;
  const std::vector<double> errors =
      SideFaceNormalErrors(SampleBox(kBlock, kThesisCloudSize, kNoise, 7), kNoise, 0.010);
  ASSERT_GT(errors.size(), 200u);
  EXPECT_LE(std::accumulate(errors.begin(), errors.end(), 0.0) / static_cast<double>(errors.size()), kMeanNormalTol);
}

TEST(Antipodal, GivenNormalsAreUsed) {
  const ConvexHull hull = testing::HullAboveTable(GridBox(kBlock, 0.0025));
  const Eigen::Matrix3Xd normals = GridBoxNormals(hull.points, kBlock);
  PlannerOptions options;
  options.max_grasps = 1000000;  // all of them: the same pair from both ends must appear once
  const PlanResult given = PlanAntipodalGrasps(hull, options, {}, normals);
  ASSERT_EQ(given.status, PlanStatus::kOk) << given.Summary();
  ExpectValidGrasps(given, options);
  for (const auto& planned : given.grasps) {
    // n1 is the given normal, exactly: a ±y face normal (estimated ones carry rounding).
    EXPECT_EQ(planned.candidate.normal, Eigen::Vector3d(0, planned.candidate.normal.y() > 0 ? 1 : -1, 0));
    // On the grid every +y point has its exact opposite: the exit is on the line.
    EXPECT_EQ(planned.candidate.grip_val, 1.0);
    // 1e-12 m: grid points exactly opposite; rounding of the distance only.
    EXPECT_NEAR(planned.candidate.width_m, kBlock.y(), 1e-12);
  }

  // Given normals are normalised: scaled ones plan the same.
  const PlanResult scaled = PlanAntipodalGrasps(hull, options, {}, 2.5 * normals);
  EXPECT_EQ(scaled.rejected, given.rejected);
  ASSERT_EQ(scaled.grasps.size(), given.grasps.size());
  for (std::size_t i = 0; i < given.grasps.size(); ++i) {
    EXPECT_EQ(scaled.grasps[i].candidate.p_facet, given.grasps[i].candidate.p_facet);
  }

  // Inward normals cast every closing line out of the object: no second contact anywhere.
  const PlanResult inward = PlanAntipodalGrasps(hull, options, {}, -normals);
  EXPECT_EQ(inward.status, PlanStatus::kNoGrasp);
  EXPECT_EQ(Rejected(inward, Constraint::kNoSecondContact), inward.candidates);

  // A normal matrix that does not match the cloud is a bad argument, not a silent fallback.
  EXPECT_THROW(PlanAntipodalGrasps(hull, options, {}, normals.leftCols(normals.cols() - 1)), InvalidArgumentError);
  Eigen::Matrix3Xd broken = normals;
  broken.col(3).setZero();
  EXPECT_THROW(PlanAntipodalGrasps(hull, options, {}, broken), InvalidArgumentError);
}

TEST(Antipodal, TennisBallIsGraspedThroughItsCentre) {
  const ConvexHull hull = testing::HullAboveTable(SampleBall(kBallDiameter, kThesisCloudSize, kNoise, 11));
  PlannerOptions options;
  const PlanResult result = PlanAntipodalGrasps(hull, options);
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.Summary();
  ExpectValidGrasps(result, options);
  // On a sphere the chord through p1 at angle θ from the inward normal passes
  // the centre at R sin θ. The returned grasps use under 5% of the cone
  // (θ ≤ 1.3° from n1) and n1 is within about 2° of the radius: R sin 3.3° =
  // 1.8 mm; the solid centroid sits 0.5 mm above the sphere's centre (the
  // hull is cut at 5 mm, §6.4.5).
  constexpr double kBestCentreTol = 0.002;
  constexpr double kCentreTol = 0.003;
  EXPECT_LE(result.grasps.front().candidate.d_com_m, kBestCentreTol);
  for (const auto& planned : result.grasps) {
    EXPECT_NEAR(planned.candidate.width_m, kBallDiameter, kWidthTol);
    EXPECT_LE(planned.candidate.d_com_m, kCentreTol);
  }
}

TEST(Antipodal, ObjectWiderThanTheGripperHasNoGrasp) {
  const ConvexHull hull = testing::HullAboveTable(SampleBox({0.100, 0.090, 0.040}, kThesisCloudSize, kNoise, 5));
  const PlannerOptions options;
  const PlanResult result = PlanAntipodalGrasps(hull, options);
  EXPECT_EQ(result.status, PlanStatus::kNoGrasp);
  EXPECT_TRUE(result.grasps.empty());
  EXPECT_EQ(result.feasible, 0u);
  EXPECT_GT(Rejected(result, Constraint::kTooWide), 0u);
  EXPECT_NE(result.Summary().find("too_wide"), std::string::npos) << result.Summary();
  ExpectValidGrasps(result, options);
}

TEST(Antipodal, FrictionlessContactsFindNothingOnANoisyBlock) {
  // μ = 0 (Figure 6-11): the cone is a single ray, so only an axis exactly along
  // both normals holds; noise makes that a measure-zero event.
  const BlockFixture block;
  PlannerOptions options;
  const PlanResult with_friction = PlanAntipodalGrasps(block.hull, options);
  AntipodalOptions no_friction;
  no_friction.friction_coefficient = 0.0;
  const PlanResult frictionless = PlanAntipodalGrasps(block.hull, options, no_friction);
  EXPECT_EQ(frictionless.status, PlanStatus::kNoGrasp);
  EXPECT_EQ(frictionless.feasible, 0u);
  // μ only enters the cone test: the same samples fail the earlier constraints,
  // and every sample that reached the cone test now fails it.
  for (Constraint c : {Constraint::kTooNarrow, Constraint::kTooWide, Constraint::kNoSecondContact}) {
    EXPECT_EQ(Rejected(frictionless, c), Rejected(with_friction, c)) << ConstraintName(c);
  }
  const std::size_t reached_cone_test = with_friction.candidates - Rejected(with_friction, Constraint::kTooNarrow) -
                                        Rejected(with_friction, Constraint::kTooWide) -
                                        Rejected(with_friction, Constraint::kNoSecondContact);
  EXPECT_GT(reached_cone_test, 0u);
  EXPECT_EQ(Rejected(frictionless, Constraint::kFrictionCone), reached_cone_test);
  EXPECT_EQ(frictionless.Rejected(Constraint::kOutsideFacet), 0u);  // its own name, not the thesis's
}

TEST(Antipodal, FrictionlessContactsKeepOnlyExactlyAlignedPairs) {
  // With exact normals on the grid block, the ±y pairs are exactly aligned
  // (axis ∥ n1 ∥ −n2, no rounding): they hold even without friction.
  const ConvexHull hull = testing::HullAboveTable(GridBox(kBlock, 0.0025));
  PlannerOptions options;
  AntipodalOptions no_friction;
  no_friction.friction_coefficient = 0.0;
  options.max_grasps = 1000;
  const PlanResult result = PlanAntipodalGrasps(hull, options, no_friction, GridBoxNormals(hull.points, kBlock));
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.Summary();
  ExpectValidGrasps(result, options, no_friction);
  for (const auto& planned : result.grasps) {
    const auto& g = planned.candidate;
    EXPECT_EQ((g.p_opposite - g.p_facet).cross(g.normal).norm(), 0.0);
    EXPECT_EQ(g.grip_val, 1.0);
  }
}

TEST(Antipodal, PoseConstraintsApplyAsInTheThesisPlanner) {
  // With the bottom face kept (no height filter), the vertical lines from the
  // top exit through the bottom: antipodal, but inside the no-grasp cone about
  // z_w (6-48, 6-49). A raised tip height (§6.4.4.6) then removes the low ones
  // of the horizontal grasps.
  const ConvexHull hull = ComputeConvexHull(SampleBox(kBlock, kThesisCloudSize, kNoise, 7, true));  // every point
  PlannerOptions options;
  options.max_grasps = 1000000;
  options.min_tip_height_m = 0.020;  // the block's mid-height
  const PlanResult result = PlanAntipodalGrasps(hull, options);
  ASSERT_EQ(result.status, PlanStatus::kOk) << result.Summary();
  ExpectValidGrasps(result, options);
  EXPECT_GT(Rejected(result, Constraint::kGraspAngle), 0u);
  EXPECT_GT(Rejected(result, Constraint::kTipHeight), 0u);
  for (const auto& planned : result.grasps) {
    EXPECT_GE(std::acos(std::abs(planned.candidate.normal.z())), options.grasp_angle_min_rad);
    EXPECT_GE(planned.candidate.tip_centre.z(), options.min_tip_height_m);
  }
}

TEST(Antipodal, InvalidOptionsThrow) {
  const BlockFixture block;
  PlannerOptions options;
  AntipodalOptions antipodal;
  antipodal.friction_coefficient = -0.1;
  EXPECT_THROW(PlanAntipodalGrasps(block.hull, options, antipodal), InvalidArgumentError);
  antipodal = AntipodalOptions{};
  antipodal.samples = 0;
  EXPECT_TRUE(testing::ThrowsWithMessage<InvalidArgumentError>([&] { (void)PlanAntipodalGrasps(block.hull, options, antipodal); },
                                                      "antipodal.samples = 0"));
  options.gripper.min_opening_m = options.gripper.max_opening_m;
  EXPECT_THROW(PlanAntipodalGrasps(block.hull, options), InvalidArgumentError);
  EXPECT_THROW(PlanAntipodalGrasps(ConvexHull{}, PlannerOptions{}), InvalidArgumentError);
}

}  // namespace
}  // namespace grasp

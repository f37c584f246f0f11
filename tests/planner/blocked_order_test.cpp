// PlanGrasps visits the cloud in blocks of 2,048 points, every CGF per block,
// and sorts the candidates into their grasp classes as it goes; the classes'
// order, their width sums and best grip values are defined by a scan CGF by
// CGF (each CGF's candidates in the points' order), the thesis's loop. These
// tests compare PlanGrasps with that scan, written out plainly here, bit for
// bit, on hulls with many points (several blocks) and facets.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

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

// The object tilted on the table, its surface sampled with ±0.5 mm noise.
ConvexHull NoisyHull(ThesisObject object, std::size_t n, double roll, double pitch, double yaw) {
  const ObjectModel model = MakeThesisObject(object);
  const Eigen::Isometry3d X_WO = TiltedPose(model.mesh, roll, pitch, yaw);
  Rng rng(7);
  SurfaceSamplingOptions sampling;
  sampling.num_points = n;
  sampling.noise = SurfaceNoise::kUniform;
  return testing::HullAboveTable(SampleSurface(TransformMesh(X_WO, model.mesh), sampling, rng).points);
}

// The hull with its points in another order: new point i is old point order[i].
ConvexHull Reordered(const ConvexHull& hull, const std::vector<int>& order) {
  ConvexHull reordered = hull;
  std::vector<int> new_index(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    reordered.points.col(static_cast<Eigen::Index>(i)) = hull.points.col(order[i]);
    new_index[static_cast<std::size_t>(order[i])] = static_cast<int>(i);
  }
  for (auto& f : reordered.facets) {
    for (int& m : f.member_points) m = new_index[static_cast<std::size_t>(m)];
    std::sort(f.member_points.begin(), f.member_points.end());
  }
  for (int& v : reordered.vertex_indices) v = new_index[static_cast<std::size_t>(v)];
  return reordered;
}

// Equal, or both NaN.
bool Same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

struct ReferenceClass {
  std::array<int, 2> facets;
  std::size_t count = 0;
  double width_sum = 0.0;
  double best_any = -std::numeric_limits<double>::infinity();
  std::optional<double> best_feasible;
};

struct ReferenceGrasp {
  int facet;
  int point;
  double grip_val;
};

// The classes and the best grasps as a scan CGF by CGF makes them. Which
// candidates pass the pose constraints is taken from `planned` (all its
// feasible grasps): those constraints are the same per candidate in any order
// and are tested elsewhere.
void ExpectScanFacetByFacet(const ConvexHull& hull, const PlannerOptions& options, const PlanResult& planned) {
  ASSERT_EQ(planned.grasps.size(), planned.feasible) << "the test needs every feasible grasp";
  std::set<std::pair<int, int>> feasible;
  for (const auto& g : planned.grasps) feasible.insert({g.candidate.facet, g.candidate.opposite_point});
  const Eigen::Vector3d com = hull.centre(options.use_surface_centroid ? CentreOfMass::kSurface : CentreOfMass::kSolid);
  const double widest = options.gripper.max_opening_m - options.opening_margin_m;

  // The object's constraints, CGF by CGF.
  std::vector<std::pair<int, int>> candidates;  // (CGF, opposite point)
  std::vector<double> dist_centre_max(hull.facets.size(), 0.0);
  double d_com_max = 0.0;
  for (std::size_t i = 0; i < hull.facets.size(); ++i) {
    const HullFacet& f = hull.facets[i];
    if (f.area < options.min_facet_area_m2) continue;
    for (const auto& v : f.vertices) dist_centre_max[i] = std::max(dist_centre_max[i], (v - f.centroid).norm());
    const std::set<int> members(f.member_points.begin(), f.member_points.end());
    double dist_b = 0.0;
    for (Eigen::Index j = 0; j < hull.points.cols(); ++j) {
      dist_b = std::max(dist_b, std::abs(f.normal.dot(hull.points.col(j)) + f.offset));
    }
    for (int j = 0; j < static_cast<int>(hull.points.cols()); ++j) {
      if (members.count(j) > 0) continue;
      const Eigen::Vector3d p = hull.points.col(j);
      const double signed_distance = f.normal.dot(p) + f.offset;
      const Eigen::Vector3d p_facet = p - f.normal * signed_distance;
      const double width = std::abs(signed_distance);
      if (width < options.gripper.min_opening_m || width > widest || dist_b - options.contact_band_m > widest ||
          dist_b - width > options.contact_band_m) {
        continue;
      }
      bool inside = true;
      for (std::size_t x = 0; x < f.vertices.size(); ++x) {
        const Eigen::Vector3d edge = f.vertices[(x + 1) % f.vertices.size()] - f.vertices[x];
        if (f.normal.cross(edge).dot(p_facet - f.vertices[x]) <= 0.0) inside = false;
      }
      if (!inside) continue;
      candidates.push_back({static_cast<int>(i), j});
      d_com_max = std::max(d_com_max, (com - p_facet).cross(com - p).norm() / width);
    }
  }

  // The classes and the feasible grasps, in the same order.
  std::vector<ReferenceClass> classes;
  std::vector<ReferenceGrasp> grasps;
  std::vector<std::size_t> class_of_grasp;
  const double tolerance = std::max(options.contact_band_m, 1e-6);
  for (const auto& [i, j] : candidates) {
    const HullFacet& f = hull.facets[static_cast<std::size_t>(i)];
    const Eigen::Vector3d p = hull.points.col(j);
    const Eigen::Vector3d p_facet = p - f.normal * (f.normal.dot(p) + f.offset);
    const double width = std::abs(f.normal.dot(p) + f.offset);
    const double d_com = (com - p_facet).cross(com - p).norm() / width;
    const double dist_centre = (f.centroid - p_facet).norm();
    const double t_area = f.area / hull.area;
    const double t_com = d_com_max > 0.0 ? 1.0 - d_com / d_com_max : 1.0;
    const double t_centre = dist_centre_max[static_cast<std::size_t>(i)] > 0.0
                                ? 1.0 - dist_centre / dist_centre_max[static_cast<std::size_t>(i)]
                                : 1.0;
    const auto& w = options.weights;
    const double grip_val = w.area * t_area + w.com * t_com + w.centre * t_centre;
    // The opposite contact facet, as documented for GraspClass.
    int close = -1, near = -1;
    double close_dot = 0.0, near_distance = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < hull.facets.size(); ++k) {
      const HullFacet& o = hull.facets[k];
      const double dot = o.normal.dot(f.normal);
      if (dot >= -0.5 || o.area < options.min_facet_area_m2) continue;
      const double distance = std::abs(o.normal.dot(p) + o.offset);
      if (distance <= tolerance && (close < 0 || dot < close_dot)) {
        close = static_cast<int>(k);
        close_dot = dot;
      }
      if (distance < near_distance) {
        near = static_cast<int>(k);
        near_distance = distance;
      }
    }
    const int opposite = close >= 0 ? close : near;
    std::array<int, 2> pair = {i, opposite};
    if (opposite >= 0) {
      const double a_i = f.area, a_o = hull.facets[static_cast<std::size_t>(opposite)].area;
      if (a_o > a_i || (a_o == a_i && opposite < i)) std::swap(pair[0], pair[1]);
    }
    auto it = std::find_if(classes.begin(), classes.end(), [&](const ReferenceClass& c) { return c.facets == pair; });
    if (it == classes.end()) {
      classes.emplace_back().facets = pair;
      it = classes.end() - 1;
    }
    ++it->count;
    it->width_sum += width;
    it->best_any = std::max(it->best_any, grip_val);
    if (feasible.count({i, j}) > 0) {
      grasps.push_back({i, j, grip_val});
      class_of_grasp.push_back(static_cast<std::size_t>(it - classes.begin()));
      it->best_feasible = std::max(it->best_feasible.value_or(grip_val), grip_val);
    }
  }
  ASSERT_EQ(grasps.size(), planned.feasible);

  std::vector<std::size_t> order(classes.size());
  for (std::size_t c = 0; c < order.size(); ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return classes[a].best_any > classes[b].best_any; });
  std::vector<int> id(classes.size());
  ASSERT_EQ(planned.classes.size(), classes.size());
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const ReferenceClass& c = classes[order[rank]];
    const GraspClass& got = planned.classes[rank];
    id[order[rank]] = static_cast<int>(rank);
    EXPECT_EQ(got.facets, c.facets) << "class " << rank;
    EXPECT_EQ(got.count, c.count) << "class " << rank;
    EXPECT_EQ(got.width_m, c.width_sum / static_cast<double>(c.count)) << "class " << rank;  // the same bits
    EXPECT_EQ(got.best_grip_val.has_value(), c.best_feasible.has_value()) << "class " << rank;
    if (got.best_grip_val && c.best_feasible) {
      EXPECT_TRUE(Same(*got.best_grip_val, *c.best_feasible))
          << "class " << rank << ": " << *got.best_grip_val << " " << *c.best_feasible;
    }
  }

  // (6-57) as PlanGrasps selects, on the grasps in the scan's order (which
  // matters only if a NaN grip_val breaks the comparison's strict order).
  std::vector<std::size_t> by_grip(grasps.size());
  for (std::size_t g = 0; g < by_grip.size(); ++g) by_grip[g] = g;
  std::partial_sort(by_grip.begin(), by_grip.end(), by_grip.end(), [&](std::size_t a, std::size_t b) {
    const ReferenceGrasp& x = grasps[a];
    const ReferenceGrasp& y = grasps[b];
    if (x.grip_val != y.grip_val) return x.grip_val > y.grip_val;
    return std::make_pair(x.facet, x.point) < std::make_pair(y.facet, y.point);
  });
  for (std::size_t r = 0; r < by_grip.size(); ++r) {
    const ReferenceGrasp& want = grasps[by_grip[r]];
    const GraspCandidate& got = planned.grasps[r].candidate;
    ASSERT_EQ(std::make_pair(got.facet, got.opposite_point), std::make_pair(want.facet, want.point)) << "grasp " << r;
    EXPECT_TRUE(Same(got.grip_val, want.grip_val)) << "grasp " << r << ": " << got.grip_val << " " << want.grip_val;
    EXPECT_EQ(got.class_id, id[class_of_grasp[by_grip[r]]]) << "grasp " << r;
  }
}

TEST(PlannerBlocks, ClassesAndGraspsAreThoseOfAScanFacetByFacet) {
  PlannerOptions options;
  options.max_grasps = 1000000;
  // The hex nut: 8 facets of about 800 … 1,900 mm², classes made of two CGFs'
  // candidates each, 20k points (10 blocks).
  const ConvexHull nut = NoisyHull(ThesisObject::kHexNut, 20000, 25 * kDeg, 10 * kDeg, 30 * kDeg);
  ASSERT_GT(nut.points.cols(), 4 * 2048);
  const PlanResult a = PlanGrasps(nut, options);
  ASSERT_GE(a.classes.size(), 3u);
  ASSERT_GT(a.feasible, 1000u);
  ExpectScanFacetByFacet(nut, options, a);

  // More CGFs and classes: every facet above 50 mm² is a CGF, no grasp-angle
  // window, and the L block's facets (more of them, some non-parallel pairs).
  options.min_facet_area_m2 = 50e-6;
  options.grasp_angle_min_rad = 0.0;
  ExpectScanFacetByFacet(nut, options, PlanGrasps(nut, options));
  const ConvexHull l_block = NoisyHull(ThesisObject::kLBlock, 30000, 15 * kDeg, 35 * kDeg, 70 * kDeg);
  const PlanResult l = PlanGrasps(l_block, options);
  ASSERT_GE(l.classes.size(), 3u);
  ExpectScanFacetByFacet(l_block, options, l);
}

TEST(PlannerBlocks, TiedClassesKeepTheOrderOfTheScan) {
  // An upright cube on an exact grid: its x and y pairs are mirror images, and
  // their best candidates (the faces' centres) score exactly alike. Ties keep
  // the order of the classes' first candidates in the scan: the x pair (CGF 0,
  // -x) first, although the points of the y faces come first here, so that
  // the blocks meet a y-pair candidate (CGF 2, -y) before any x-pair one.
  const ConvexHull grid = testing::BoxHull(Eigen::Vector3d(0.04, 0.04, 0.04), testing::FlatPose(), 0.001);
  std::vector<int> order;
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < static_cast<int>(grid.points.cols()); ++i) {
      const bool on_y_face = std::abs(std::abs(grid.points(1, i)) - 0.02) < 1e-9;
      if (on_y_face == (pass == 0)) order.push_back(i);
    }
  }
  const ConvexHull cube = Reordered(grid, order);
  ASSERT_GT(cube.points.cols(), 4 * 2048);
  PlannerOptions options;
  options.max_grasps = 1000000;
  const PlanResult r = PlanGrasps(cube, options);
  ASSERT_GE(r.classes.size(), 2u);
  // Ties in grip_val between the two pairs are what is tested.
  ASSERT_TRUE(r.classes[0].best_grip_val.has_value());
  ASSERT_EQ(r.classes[0].best_grip_val, r.classes[1].best_grip_val);
  EXPECT_EQ(r.classes[0].facets[0] / 2, 0) << "the x pair first";
  ExpectScanFacetByFacet(cube, options, r);
}

TEST(PlannerBlocks, ShuffledPointsGiveTheScanOfTheirOwnOrder) {
  // The blocks follow the point indices; a shuffled cloud interleaves every
  // facet's candidates across all the blocks.
  const ConvexHull hull = NoisyHull(ThesisObject::kHexNut, 12000, 5 * kDeg, 40 * kDeg, 10 * kDeg);
  std::vector<int> order(static_cast<std::size_t>(hull.points.cols()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::reverse(order.begin(), order.end());
  for (std::size_t i = 0; i + 3 < order.size(); i += 7) std::swap(order[i], order[i + 3]);
  const ConvexHull shuffled = Reordered(hull, order);
  PlannerOptions options;
  options.max_grasps = 1000000;
  options.grasp_angle_min_rad = 0.0;
  ExpectScanFacetByFacet(shuffled, options, PlanGrasps(shuffled, options));
}

TEST(PlannerBlocks, ANaNGripValGivesTheScansResultToo) {
  // Points exactly on the -x face's plane that are not its members:
  // with gripper.min_opening_m = 0 and a contact band wider than the cube it
  // each is a candidate of width 0, d_com 0 / 0 and grip_val NaN, which breaks
  // (6-57)'s order and the classes' max: the result is still the scan's.
  // It is point 0, the first candidate of CGF 0 (the start of its class's
  // best_grip_val, which stays NaN), and the last: the end of the grasps' order.
  ConvexHull grid = testing::BoxHull(Eigen::Vector3d(0.04, 0.04, 0.04), testing::FlatPose(), 0.001);
  const Eigen::Index n = grid.points.cols();
  grid.points.conservativeResize(3, n + 2);
  grid.points.col(n) = Eigen::Vector3d(-0.02, 0.0013, 0.0217);
  grid.points.col(n + 1) = Eigen::Vector3d(-0.02, -0.0047, 0.0121);
  std::vector<int> order = {static_cast<int>(n)};
  for (int i = 0; i <= static_cast<int>(n); ++i) order.push_back(i == static_cast<int>(n) ? i + 1 : i);
  const ConvexHull cube = Reordered(grid, order);
  ASSERT_EQ(cube.facets[0].normal, Eigen::Vector3d(-1, 0, 0));
  for (const Eigen::Index p : {Eigen::Index{0}, n + 1}) {
    ASSERT_EQ(cube.facets[0].normal.dot(cube.points.col(p)) + cube.facets[0].offset, 0.0);
  }
  PlannerOptions options;
  options.max_grasps = 1000000;
  options.gripper.min_opening_m = 0.0;
  options.contact_band_m = 0.05;
  const PlanResult r = PlanGrasps(cube, options);
  ASSERT_TRUE(std::any_of(r.grasps.begin(), r.grasps.end(),
                          [](const PlannedGrasp& g) { return std::isnan(g.candidate.grip_val); }));
  ASSERT_TRUE(std::any_of(r.classes.begin(), r.classes.end(), [](const GraspClass& c) {
    return c.best_grip_val && std::isnan(*c.best_grip_val);
  }));
  ExpectScanFacetByFacet(cube, options, r);
}

}  // namespace
}  // namespace grasp

// The antipodal baseline grasp planner, see grasp_planner.hpp.
//
// This is the sampler most parallel-jaw peers use (Dex-Net's antipodal
// sampler, GPD-style candidate generation), set up so that its results can be
// read side by side with the thesis planner's (§6.4): the same result type,
// the same pose constraints (§6.4.4.3 … 6), the same execution geometry (§6.5)
// and, where a thesis constraint means the same (the jaw separation), the same
// constraint name; its own tests have their own names.
//
//  1. Normals. Given normals (one per column of hull.points) are normalised and
//     used as they are. Otherwise each needed normal is estimated, lazily (only
//     at sampled first contacts and their second contacts), as the direction of
//     least variance (PCA) of its kNormalNeighbours = 16 nearest cloud points
//     (at least every point within 2 mm on dense clouds, kMinPatchRadius),
//     found in a uniform voxel hash grid (normal_estimation.hpp and
//     point_grid.hpp: exact k-nearest neighbours by ring search; building the
//     grid is O(N) expected). A PCA normal has no sign;
//     it is oriented outward by the hull facet the point belongs to, else by
//     the solid centroid (see OrientOutward for why).
//  2. Sampling. antipodal.samples first contacts p1 are drawn
//     uniformly, with replacement, from the cloud by grasp::Rng seeded with
//     antipodal.seed. The closing line runs from p1 along −n1 into the
//     object; the cloud points within the tube radius (0.6 × the median k-NN
//     radius, kTubeRadiusFactor) of it are the surface it crosses, and the
//     farthest of them is where it leaves the object: the second jaw closes
//     from outside and meets that surface first. The second contact p2 is
//     picked from that exit cluster (TubeSearch, point_grid.hpp).
//  3. Antipodality (§6.3.1, Figure 6-9): with hard-finger contacts a jaw force
//     along the grasp axis p2 − p1 holds without slip when it lies inside both
//     friction cones of half-angle α = atan μ: angle(p2 − p1, −n1) ≤ α and
//     angle(p2 − p1, n2) ≤ α. The quality is the share of the cone left unused,
//     grip_val = 1 − max(angle1, angle2) / α, in [0, 1]. With μ = 0 (Figure
//     6-11, frictionless) only exactly aligned pairs pass, and they get 1.
//  4. Constraints, counted per sample (see the header): no_second_contact =
//     the line finds no second contact, too_narrow / too_wide = the jaw
//     separation, friction_cone = outside a friction cone; then the thesis's
//     pose constraints on the closing axis n1 and tip centre tc.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <unordered_set>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "normal_estimation.hpp"
#include "point_grid.hpp"
#include "pose_constraints.hpp"

namespace grasp {
namespace {
using internal::Exit;
using internal::GripperRotation;
using internal::NormalField;
using internal::TubeSearch;
using internal::VoxelGrid;
using internal::NormalRejection;
using internal::SupportRaise;
using internal::TipRejection;

// Tube radius of the closing line, as a multiple of the cloud's k-NN radius
// (the median distance from a sampled p1 to its kNormalNeighbours-th
// neighbour). On a surface sampled at spacing s that radius is about
// s·sqrt(k/π) = 2.3 s, so the tube is about 1.4 s wide and a disc of it holds
// about 6 points of the surface it crosses: enough that the exit is found on
// a sparse cloud, narrow enough that p2 lies close to the line (the axis error
// is at most atan(r / width), about 4° on the 2.7k-point block, 0.3° at 100k).
// Derived from the data rather than fixed (1.5 mm would miss the exit of a
// 2.7k-point cloud about half the time and gather hundreds of points at 1M).
constexpr double kTubeRadiusFactor = 0.6;

// A closing axis this close to vertical has no approach from above
// (ComputeGraspPose); reachable only with grasp_angle_min_rad = 0.
constexpr double kVerticalAxisTolerance = 1e-9;

// Angle between two non-zero vectors, accurate near 0 and π (exactly 0 for
// exactly parallel vectors, which the μ = 0 case relies on).
double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

PlanResult PlanAntipodalGrasps(const ConvexHull& hull, const PlannerOptions& options,
                               const AntipodalOptions& antipodal, const Eigen::Matrix3Xd& normals) {
  ValidatePlannerOptions(options);
  ValidateAntipodalOptions(antipodal);
  ValidateHullForPlanning(hull, "PlanAntipodalGrasps");
  const Eigen::Matrix3Xd& points = hull.points;
  const Eigen::Index n = points.cols();
  if (n < 2) {
    throw InvalidArgumentError(fmt::format(
        "PlanAntipodalGrasps: the hull has {} cloud points; two contacts need at least 2", n));
  }
  internal::CheckGivenNormals(normals, n, "PlanAntipodalGrasps");
  const auto& gripper = options.gripper;
  const Eigen::Vector3d& com = hull.centre(options.use_surface_centroid ? CentreOfMass::kSurface
                                                                        : CentreOfMass::kSolid);
  // Friction-cone half-angle α = atan μ (§6.3.1, Figure 6-9).
  const double cone = std::atan(antipodal.friction_coefficient);

  // ---- samples: first contacts, uniform with replacement ----
  Rng rng(static_cast<std::uint64_t>(antipodal.seed));
  std::vector<int> samples(static_cast<std::size_t>(antipodal.samples));
  for (int& s : samples) s = static_cast<int>(rng.UniformInt(0, n - 1));
  // A point drawn twice gives the same outcome: evaluate each distinct p1 once
  // and count it as often as it was drawn.
  std::sort(samples.begin(), samples.end());
  std::vector<std::pair<int, std::size_t>> distinct;  // (p1, times drawn)
  for (int s : samples) {
    if (!distinct.empty() && distinct.back().first == s) {
      ++distinct.back().second;
    } else {
      distinct.emplace_back(s, 1);
    }
  }

  // ---- voxel grid, normals, tube radius ----
  // Voxel edge ≈ the k-NN radius of a surface with the hull's area sampled by
  // these points (spacing sqrt(A/N)), but at least the patch floor, so that a
  // normal's search reads about one ring of cells; the search is exact
  // whatever the edge, this only sets its cost.
  const VoxelGrid grid(points, internal::NormalGridVoxel(hull));
  NormalField field(hull, normals, grid);
  std::vector<double> radii;
  radii.reserve(distinct.size());
  for (const auto& [p1, count] : distinct) radii.push_back(field.At(p1).knn_radius);
  const auto median = radii.begin() + static_cast<std::ptrdiff_t>(radii.size() / 2);
  std::nth_element(radii.begin(), median, radii.end());
  const double tube_radius = kTubeRadiusFactor * *median;
  TubeSearch tube(points, grid, tube_radius, options.contact_band_m);

  PlanResult result;
  result.candidates = samples.size();
  struct Feasible {
    int p1;
    int p2;
    double grip_val;
    double band_depth;  // t_far − t(p2) [m]
    double raise;       // support_raise_m [m]
  };
  std::vector<Feasible> feasible;
  for (const auto& [p1_index, draws] : distinct) {
    const auto count = [&result, times = draws](Constraint c) { result.rejected[static_cast<std::size_t>(c)] += times; };
    const Eigen::Vector3d p1 = points.col(p1_index);
    const Eigen::Vector3d n1 = field.At(p1_index).normal;
    const Exit exit = tube.Find(p1_index, -n1);
    // No cloud surface where the closing line should leave the object: the
    // second jaw would find nothing to squeeze.
    if (!exit.found) {
      count(Constraint::kNoSecondContact);
      continue;
    }
    const Eigen::Vector3d p2 = points.col(exit.point);
    const Eigen::Vector3d axis = p2 - p1;
    const double width = axis.norm();
    if (width < gripper.min_opening_m) {  // §6.4.4.1a
      count(Constraint::kTooNarrow);
      continue;
    }
    // §6.4.4.1b: the jaws must open past the farthest point on the line too.
    const double widest = gripper.max_opening_m - options.opening_margin_m;
    if (width > widest || exit.t_far > widest) {
      count(Constraint::kTooWide);
      continue;
    }
    // Antipodal test (§6.3.1): the grasp axis inside both friction cones.
    const Eigen::Vector3d n2 = field.At(exit.point).normal;
    const double angle = std::max(AngleBetween(axis, -n1), AngleBetween(axis, n2));
    if (angle > cone) {
      count(Constraint::kFrictionCone);
      continue;
    }
    // Pose constraints (§6.4.4.3 … 6) on the closing axis n1 and tc, as in
    // PlanGrasps. An exactly vertical n1 (possible only with a zero grasp-angle
    // window) has no approach from above and counts as grasp_angle.
    Eigen::Vector3d tip_centre = 0.5 * (p1 + p2);
    std::optional<Constraint> why;
    if (!(std::sqrt(std::max(0.0, 1.0 - n1.z() * n1.z())) > kVerticalAxisTolerance)) why = Constraint::kGraspAngle;
    if (!why) why = NormalRejection(n1, options);
    double raise = 0.0;
    if (!why) {
      bool clears = true;
      if (options.support) {
        const Eigen::Matrix3d R_WG = GripperRotation(n1);
        const std::optional<double> up = SupportRaise(R_WG, tip_centre, width, p1, p2, options);
        clears = up.has_value();
        raise = up.value_or(0.0);
        tip_centre -= raise * R_WG.col(2);
      }
      why = TipRejection(n1, tip_centre, tip_centre, options);
      if (!why && !clears) why = Constraint::kSupportCollision;
    }
    if (why) {
      count(*why);
      continue;
    }
    result.feasible += draws;
    feasible.push_back({p1_index, exit.point, cone > 0.0 ? 1.0 - angle / cone : 1.0, exit.t_far - exit.t_point, raise});
  }

  // ---- selection: best grip_val first; ties by p1, then p2 ----
  std::sort(feasible.begin(), feasible.end(), [](const Feasible& a, const Feasible& b) {
    if (a.grip_val != b.grip_val) return a.grip_val > b.grip_val;
    if (a.p1 != b.p1) return a.p1 < b.p1;
    return a.p2 < b.p2;
  });
  // One grasp per contact pair: (a, b) and (b, a) squeeze the same line with
  // the same angles (so the same grip_val); the first in the order above stays.
  std::unordered_set<std::uint64_t> kept_pairs;
  for (const auto& f : feasible) {
    if (result.grasps.size() >= static_cast<std::size_t>(options.max_grasps)) break;
    if (!kept_pairs.insert(internal::UnorderedPairKey(f.p1, f.p2)).second) continue;
    PlannedGrasp planned;
    GraspCandidate& g = planned.candidate;
    g.facet = -1;  // no facet: p1 is a cloud point
    g.opposite_point = f.p2;
    g.normal = field.At(f.p1).normal;  // the closing axis, outward at p1
    g.p_facet = points.col(f.p1);
    g.p_opposite = points.col(f.p2);
    const Eigen::Vector3d axis = g.p_opposite - g.p_facet;
    g.width_m = axis.norm();
    // The contact-band measure's counterpart: how far p2 lies inside the
    // farthest tube point, the one the closing jaw meets first.
    g.dist_b_minus_dist_a_m = f.band_depth;
    g.facet_area_m2 = 0.0;
    // Distance of the centre of mass from the grasp line (cf. 6-39 … 6-41).
    g.d_com_m = (com - g.p_facet).cross(axis).norm() / g.width_m;
    g.dist_centre_m = 0.0;
    g.terms = GripTerms{0.0, 0.0, 0.0};  // the weighted terms of (6-43) belong to the thesis planner
    g.grip_val = f.grip_val;
    g.support_raise_m = f.raise;
    g.tip_centre = 0.5 * (g.p_facet + g.p_opposite);
    if (options.support) g.tip_centre -= f.raise * GripperRotation(g.normal).col(2);
    g.class_id = -1;  // grasp classes (§8.1) are pairs of hull facets: a thesis-planner concept
    planned.pose = ComputeGraspPose(g.normal, g.tip_centre, options);
    result.grasps.push_back(std::move(planned));
  }
  result.status = result.grasps.empty() ? PlanStatus::kNoGrasp : PlanStatus::kOk;
  return result;
}

}  // namespace grasp

// The support surface under the object and the support-collision constraint
// (see grasp/planner/planner_options.hpp and pose_constraints.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "grasp/core/error.hpp"
#include "pose_constraints.hpp"

namespace grasp {

double SupportHeightAt(const SupportSurface& support, const Eigen::Vector2d& p_W) {
  double z = support.plane_z_m;
  for (const SupportSphere& s : support.spheres) {
    const double d2 = (p_W - s.centre_W.head<2>()).squaredNorm();
    const double r2 = s.radius_m * s.radius_m;
    if (d2 < r2) z = std::max(z, s.centre_W.z() + std::sqrt(r2 - d2));
  }
  return z;
}

namespace internal {
namespace {

// An axis-aligned box in the gripper frame G: [lo, hi] per axis. [m]
struct BoxG {
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;
};

// Distance of x to the interval [lo, hi] (0 inside).
double IntervalDistance(double x, double lo, double hi) { return x < lo ? lo - x : (x > hi ? x - hi : 0.0); }

}  // namespace

Eigen::Matrix3d GripperRotation(const Eigen::Vector3d& n_in) {
  const Eigen::Vector3d n = n_in.normalized();
  const double horizontal = std::sqrt(std::max(0.0, 1.0 - n.z() * n.z()));
  GRASP_CHECK(horizontal > 1e-12, "GripperRotation needs a closing axis that is not vertical");
  const Eigen::Vector3d a(n.z() * n.x(), n.z() * n.y(), n.z() * n.z() - 1.0);  // (6-63), times horizontal
  Eigen::Matrix3d R;
  R.col(0) = n;
  R.col(2) = a / horizontal;
  R.col(1) = R.col(2).cross(R.col(0));
  return R;
}

std::optional<double> SupportRaise(const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& tc, double width,
                                   const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b,
                                   const PlannerOptions& options) {
  GRASP_CHECK(options.support.has_value(), "SupportRaise needs a support");
  const SupportSurface& support = *options.support;
  const GripperModel& g = options.gripper;
  const double clearance = options.support_clearance_m;

  // The raise allowed by the engagement: a contact at z_G = z moves to z + Δ
  // when tc goes back by Δ; it must stay at z_G <= −engagement (inside the
  // plates, which span z_G ∈ [−jaw_depth, 0]).
  double max_raise = 0.0;
  if (options.support_raise_tip) {
    const double z_a = R_WG.col(2).dot(p_a - tc);
    const double z_b = R_WG.col(2).dot(p_b - tc);
    max_raise = std::max(0.0, -options.support_min_engagement_m - std::max(z_a, z_b));
  }

  // The gripper volume in G at Δ = 0. Each plate sweeps along x_G from the
  // open position (inner face at max_opening/2) in to its contact at
  // width/2 (closing), and along z_G from the approach point (−approach
  // distance) to tc; the housing spans the open jaws above them.
  const double hw = std::min(0.5 * width, 0.5 * g.max_opening_m);
  const double outer = 0.5 * g.max_opening_m + g.jaw_thickness_m;
  const double w2 = 0.5 * g.jaw_width_m;
  const double back = options.approach_distance_m;
  const std::array<BoxG, 3> boxes = {{
      {{hw, -w2, -g.jaw_depth_m - back}, {outer, w2, 0.0}},
      {{-outer, -w2, -g.jaw_depth_m - back}, {-hw, w2, 0.0}},
      {{-outer, -w2, -g.jaw_depth_m - g.housing_height_m - back}, {outer, w2, -g.jaw_depth_m}},
  }};

  // Forbidden open intervals of Δ. Raising by Δ moves the gripper by −Δ z_G,
  // i.e. an obstacle by +Δ along z_G in G.
  std::vector<std::pair<double, double>> forbidden;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // The plane: the lowest corner of any box, at z_w = z_low − Δ a_z.
  const double a_z = R_WG(2, 2);
  double z_low = kInf;
  for (const BoxG& b : boxes) {
    double z = tc.z();
    for (int k = 0; k < 3; ++k) z += std::min(R_WG(2, k) * b.lo[k], R_WG(2, k) * b.hi[k]);
    z_low = std::min(z_low, z);
  }
  const double plane_gap = support.plane_z_m + clearance - z_low;  // how far the lowest corner must rise
  if (plane_gap > 0.0) {
    if (!(a_z < -1e-12)) return std::nullopt;  // raising does not lift the gripper
    forbidden.emplace_back(-kInf, plane_gap / -a_z);
  }
  // The spheres: a box [lo, hi] and a sphere of radius r at q(Δ) = q0 + Δ e_z
  // in G come within the clearance iff, with d_xy the distance of (q_x, q_y)
  // to the box's x–y rectangle and s = sqrt((r + c)² − d_xy²), q_z lies in
  // (lo_z − s, hi_z + s): Δ in (lo_z − s − q0_z, hi_z + s − q0_z).
  // A bounding sphere of the whole sweep (raise included) culls far spheres.
  Eigen::Vector3d sweep_lo(-outer, -w2, -g.jaw_depth_m - g.housing_height_m - back - max_raise);
  Eigen::Vector3d sweep_hi(outer, w2, 0.0);
  const Eigen::Vector3d centre_W = tc + R_WG * (0.5 * (sweep_lo + sweep_hi));
  const double bound = 0.5 * (sweep_hi - sweep_lo).norm() + clearance;
  for (const SupportSphere& s : support.spheres) {
    const double reach = bound + s.radius_m;
    if ((s.centre_W - centre_W).squaredNorm() >= reach * reach) continue;
    const Eigen::Vector3d q0 = R_WG.transpose() * (s.centre_W - tc);
    const double rr = s.radius_m + clearance;
    for (const BoxG& b : boxes) {
      const double dx = IntervalDistance(q0.x(), b.lo.x(), b.hi.x());
      const double dy = IntervalDistance(q0.y(), b.lo.y(), b.hi.y());
      const double dxy2 = dx * dx + dy * dy;
      if (dxy2 >= rr * rr) continue;
      const double sz = std::sqrt(rr * rr - dxy2);
      forbidden.emplace_back(b.lo.z() - sz - q0.z(), b.hi.z() + sz - q0.z());
    }
  }
  // The smallest Δ >= 0 in no open interval: sweep the intervals by their
  // lower ends; one that contains the current Δ pushes it to its upper end.
  std::sort(forbidden.begin(), forbidden.end());
  double raise = 0.0;
  for (const auto& [lo, hi] : forbidden) {
    if (lo >= raise) break;
    if (hi > raise) raise = hi;
  }
  if (raise > max_raise) return std::nullopt;
  return raise;
}

}  // namespace internal
}  // namespace grasp

// The contact planner, see grasp_planner.hpp and docs/planner.md ("The
// contact planner"): the thesis planner first; when it finds nothing, grasps
// on the cloud itself, each checked against the jaws' real volume.
//
// Geometry, in the gripper frame G of a candidate (x_G closing axis, z_G the
// approach, origin at the tip centre tc; h = max_opening / 2):
//  - the closing box between the open plates, x ∈ [−h, h], |y| ≤ jaw_width/2,
//    z ∈ [−jaw_depth + clearance, 0]: the cloud points in it are what the
//    plates squeeze; each plate first meets the point farthest out on its side;
//  - each plate's open column, |x| ∈ [h − c, h + thickness + c] (c =
//    clearance), swept along the approach from the approach point down to the
//    tip: any cloud point in it short of the tips is hit on the way down;
//  - the housing, the full width of the open jaws above the plates, swept the
//    same way: any point in it is hit.
// A candidate is one frame orientation (from a sampled contact p1 and its
// normal) and two positions: along x_G (the plates centred on their two
// contacts, as the synchronised jaws close) and along z_G (the tip depth s:
// as deep as engagement_m past p1, but no deeper than the housing, the open
// columns, the support and the minimum tip height allow).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_set>
#include <vector>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "grasp/core/random.hpp"
#include "grasp/planner/grasp_planner.hpp"
#include "normal_estimation.hpp"
#include "point_grid.hpp"
#include "pose_constraints.hpp"
#include "slab_cloud.hpp"

namespace grasp {
namespace {
using internal::GripperRotation;
using internal::NormalField;
using internal::NormalRejection;
using internal::SlabCloud;
using internal::SupportRaise;

// Centring along x_G stops when the contacts' midpoint moves by less than this. [m]
constexpr double kCentred = 5e-4;
// At most this many centring steps; a pair that is still not centred is refused
// (the jaws would push the object sideways before the second plate touched).
constexpr int kMaxCentring = 4;
// Draws per requested sample at most (draws whose normal fails the window).
constexpr int kDrawFactor = 8;
// Ranges of bins are widened by this, so that a point on a range's edge is
// visited whatever the rounding of the bin's arithmetic. [m]
constexpr double kSlack = 1e-9;
// The edge of the SlabCloud's cells, in mean point spacings over the surface: nominally 36 surface
// points a cell (the four YCB clouds of docs/performance.md: 102 to 244 cells of 34 to 74 points).
// Smaller cells skip more of the cloud outside a candidate's slab but each costs a bounds test; 4 and
// 8 spacings measured within a few per cent of 6 on the bowl, 2.5 slower.
constexpr double kCellSpacings = 6.0;
// A contact's normal comes from a PCA of its neighbours; its sign does not
// matter for a flat plate (the plate lies outside the cloud by construction),
// so the alignment uses |n · x_G|.

struct Frame {
  Eigen::Matrix3d R_WG;       // x_G = n1, z_G = approach (6-63)
  Eigen::Vector3d origin_W;   // p1
};

// The two first contacts of the plates at (x_c, s).
struct Contacts {
  int left = -1, right = -1;          // cloud indices
  double x_left = 0.0, x_right = 0.0; // in the p1 frame
};

class Candidate {
 public:
  Candidate(const SlabCloud& cloud, const GripperModel& g, const ContactPlannerOptions& o)
      : cloud_(cloud),
        h_(0.5 * g.max_opening_m),
        t_(g.jaw_thickness_m),
        w2_(0.5 * g.jaw_width_m),
        depth_(g.jaw_depth_m),
        c_(o.clearance_m) {}

  // Whether q lies in the closing box of the plates centred at x_c with their tips at s.
  bool InClosingBox(const SlabCloud::Point& q, double x_c, double s) const {
    return std::abs(q.y) <= w2_ && q.z <= s && q.z >= s - depth_ + c_ && std::abs(q.x - x_c) <= h_;
  }

  // The first contacts in the closing box of the plates centred at x_c with their tips at s: its
  // lowest and highest x (the lower cloud index on a tie; points of equal x share a bin, and the
  // first bin on either side that holds one holds the extreme).
  Contacts Close(double x_c, double s) const {
    Contacts k;
    const std::size_t first = cloud_.BinOf(x_c - h_ - kSlack);
    const std::size_t last = cloud_.BinOf(x_c + h_ + kSlack);
    for (std::size_t b = first; b <= last && k.left < 0; ++b) {
      for (std::size_t i = cloud_.begin(b); i < cloud_.end(b); ++i) {
        const SlabCloud::Point& q = cloud_.point(i);
        if (InClosingBox(q, x_c, s) && (k.left < 0 || q.x < k.x_left || (q.x == k.x_left && q.index < k.left))) {
          k.x_left = q.x;
          k.left = q.index;
        }
      }
    }
    for (std::size_t b = last + 1; b-- > first && k.right < 0;) {
      for (std::size_t i = cloud_.begin(b); i < cloud_.end(b); ++i) {
        const SlabCloud::Point& q = cloud_.point(i);
        if (InClosingBox(q, x_c, s) && (k.right < 0 || q.x > k.x_right || (q.x == k.x_right && q.index < k.right))) {
          k.x_right = q.x;
          k.right = q.index;
        }
      }
    }
    return k;
  }

  // The deepest tip position s that the object itself allows with the plates
  // centred at x_c: the housing stays c above every point under it, and (with
  // `columns`) every point in a plate's open column lies more than c beyond the tips.
  double DeepestClear(double x_c, bool columns = true) const {
    double s = std::numeric_limits<double>::infinity();
    const double outer = h_ + t_ + c_;
    const double column = columns ? h_ - c_ : std::numeric_limits<double>::infinity();
    const std::size_t first = cloud_.BinOf(x_c - outer - kSlack);
    const std::size_t last = cloud_.BinOf(x_c + outer + kSlack);
    for (std::size_t b = first; b <= last; ++b) {
      if (cloud_.begin(b) == cloud_.end(b)) continue;
      // |x − x_c| is monotone in x on either side of x_c: a bin on one side has its bounds at its ends.
      if (cloud_.lo_x(b) >= x_c || cloud_.hi_x(b) <= x_c) {
        const double a = std::abs(cloud_.lo_x(b) - x_c);
        const double e = std::abs(cloud_.hi_x(b) - x_c);
        const double near = std::min(a, e);
        const double far = std::max(a, e);
        if (near > outer) continue;
        if (far <= outer && (near >= column || far < column)) {  // every point of the bin alike
          s = std::min(s, cloud_.min_z(b) + depth_ - c_);
          if (near >= column) s = std::min(s, cloud_.min_z(b) - c_);
          continue;
        }
      }
      for (std::size_t i = cloud_.begin(b); i < cloud_.end(b); ++i) {
        const SlabCloud::Point& q = cloud_.point(i);
        const double dx = std::abs(q.x - x_c);
        if (dx > outer) continue;
        s = std::min(s, q.z + depth_ - c_);          // housing: q_z − s ≥ −depth + c
        if (dx >= column) s = std::min(s, q.z - c_);  // open column: q_z − s > c
      }
    }
    return s;
  }

  // The lowest x of the points at depths [s − jaw_depth + c, s], |y| ≤ jaw_width/2 and x in [x_min,
  // x_max]; `fallback` when there is none.
  double LowestX(double s, double x_min, double x_max, double fallback) const {
    const std::size_t last = cloud_.BinOf(x_max + kSlack);
    for (std::size_t b = cloud_.BinOf(x_min - kSlack); b <= last; ++b) {
      double x = std::numeric_limits<double>::infinity();
      for (std::size_t i = cloud_.begin(b); i < cloud_.end(b); ++i) {
        const SlabCloud::Point& q = cloud_.point(i);
        if (q.z > s || q.z < s - depth_ + c_ || std::abs(q.y) > w2_ || q.x < x_min || q.x > x_max) continue;
        x = std::min(x, q.x);
      }
      if (x < std::numeric_limits<double>::infinity()) return x;
    }
    return fallback;
  }

  // Points within `band` of a contact along x_G (its patch) and their extent.
  struct Patch {
    std::size_t count = 0;
    std::size_t interior = 0;  // of them, at least `band` inside the plate's tip and side edges
    double y_lo = 0.0, y_hi = 0.0, z_lo = 0.0, z_hi = 0.0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    int nearest = -1;  // the cloud index of the patch point nearest its centroid: the contact
  };
  Patch PatchOf(double x_c, double s, double x_contact, double band, bool left) const {
    // The patch's points, in the cloud's order (the centroid's sum then does not depend on the bins).
    members_.clear();
    const std::size_t first = left ? cloud_.BinOf(x_c - h_ - kSlack) : cloud_.BinOf(x_contact - band - kSlack);
    const std::size_t last = left ? cloud_.BinOf(x_contact + band + kSlack) : cloud_.BinOf(x_c + h_ + kSlack);
    for (std::size_t b = first; b <= last; ++b) {
      for (std::size_t i = cloud_.begin(b); i < cloud_.end(b); ++i) {
        const SlabCloud::Point& q = cloud_.point(i);
        if (!InClosingBox(q, x_c, s)) continue;
        if (left ? q.x > x_contact + band : q.x < x_contact - band) continue;
        members_.push_back(i);
      }
    }
    std::sort(members_.begin(), members_.end(),
              [this](std::size_t a, std::size_t b) { return cloud_.point(a).index < cloud_.point(b).index; });
    Patch p;
    p.y_lo = p.z_lo = std::numeric_limits<double>::infinity();
    p.y_hi = p.z_hi = -std::numeric_limits<double>::infinity();
    for (const std::size_t i : members_) {
      const SlabCloud::Point& q = cloud_.point(i);
      ++p.count;
      if (s - q.z >= band && w2_ - std::abs(q.y) >= band) ++p.interior;
      p.centroid += Eigen::Vector3d(q.x, q.y, q.z);
      p.y_lo = std::min(p.y_lo, q.y);
      p.y_hi = std::max(p.y_hi, q.y);
      p.z_lo = std::min(p.z_lo, q.z);
      p.z_hi = std::max(p.z_hi, q.z);
    }
    if (p.count == 0) return p;
    p.centroid /= static_cast<double>(p.count);
    // The contact point: the patch point nearest the centroid, not whichever of a flat face's tied
    // extremes came first (often a point on the face's edge, with an edge's blended normal).
    double best = std::numeric_limits<double>::infinity();
    for (const std::size_t i : members_) {
      const SlabCloud::Point& q = cloud_.point(i);
      const double d = (Eigen::Vector3d(q.x, q.y, q.z) - p.centroid).squaredNorm();
      if (d < best) {
        best = d;
        p.nearest = q.index;
      }
    }
    return p;
  }

 private:
  const SlabCloud& cloud_;
  double h_, t_, w2_, depth_, c_;
  mutable std::vector<std::size_t> members_;
};

double UnsignedAngle(const Eigen::Vector3d& n, const Eigen::Vector3d& axis) {
  return std::atan2(n.cross(axis).norm(), std::abs(n.dot(axis)));
}

struct Feasible {
  int right;  // cloud index of the +x_G contact (p_facet)
  int left;   // cloud index of the −x_G contact (p_opposite)
  Eigen::Matrix3d R_WG;
  Eigen::Vector3d tip_W;
  double width;
  double raise;
  double d_com;
  ContactTerms terms;
  double grip_val;
};

// The thesis stage's grasps against the housing. The thesis checks the gripper
// against the table only; on an object taller than the plates are deep, the
// housing would come down on its top (a real arm would press the object into
// the table or stop on its force limit, as the simulated one does:
// housing_hit_object). Each grasp's tips go back along the approach until the
// housing clears every cloud point by clearance_m; a grasp whose contacts then
// lie less than min_engagement_m inside the plates is dropped (counted as
// object_collision instead of feasible). At most `keep` grasps are kept, in
// their order. The plates' open columns are not checked here: they would
// refuse the thesis's grasps at the limit of the opening, which the thesis
// planner makes on its own objects.
// `slab_cloud` is the plan's, made here if there are grasps to check (its cells cost a pass over the cloud).
void ClearThesisHousing(PlanResult& thesis, const Eigen::Matrix3Xd& points, const PlannerOptions& options,
                        const ContactPlannerOptions& contact, std::size_t keep, double cell_m,
                        std::optional<SlabCloud>& slab_cloud) {
  if (thesis.grasps.empty()) {
    thesis.status = PlanStatus::kNoGrasp;
    return;
  }
  const GripperModel& g = options.gripper;
  if (!slab_cloud) slab_cloud.emplace(points, cell_m);
  SlabCloud& cloud = *slab_cloud;
  const Candidate candidate(cloud, g, contact);
  std::vector<PlannedGrasp> kept;
  for (PlannedGrasp& planned : thesis.grasps) {
    if (kept.size() >= keep) break;
    GraspCandidate& c = planned.candidate;
    const Eigen::Matrix3d R_WG = planned.pose.X_WG.linear();
    cloud.Build(R_WG, c.tip_centre, 0.5 * g.jaw_width_m + contact.clearance_m, 0.0);
    const double s = candidate.DeepestClear(0.0, /*columns=*/false);
    if (s < 0.0) {
      const Contacts k = candidate.Close(0.0, s);
      bool engaged = k.left >= 0 && k.left != k.right;
      if (engaged) {
        const Candidate::Patch right = candidate.PatchOf(0.0, s, k.x_right, contact.patch_band_m, false);
        const Candidate::Patch left = candidate.PatchOf(0.0, s, k.x_left, contact.patch_band_m, true);
        engaged = std::min(s - right.z_lo, s - left.z_lo) >= contact.min_engagement_m;
      }
      if (!engaged) {  // a feasible thesis candidate no longer
        --thesis.feasible;
        ++thesis.rejected[static_cast<std::size_t>(Constraint::kObjectCollision)];
        continue;
      }
      c.housing_raise_m = -s;
      c.tip_centre += s * R_WG.col(2);
      planned.pose = ComputeGraspPose(c.normal, c.tip_centre, options);
    }
    kept.push_back(std::move(planned));
  }
  thesis.grasps = std::move(kept);
  if (thesis.grasps.empty()) thesis.status = PlanStatus::kNoGrasp;
}

}  // namespace

PlanResult PlanContactGrasps(const ConvexHull& hull, const PlannerOptions& options, const ContactPlannerOptions& contact,
                             const Eigen::Matrix3Xd& normals) {
  ValidatePlannerOptions(options);
  ValidateContactPlannerOptions(contact);
  ValidateHullForPlanning(hull, "PlanContactGrasps");
  const Eigen::Matrix3Xd& points = hull.points;
  const Eigen::Index n = points.cols();
  if (n < 2) {
    throw InvalidArgumentError(
        fmt::format("PlanContactGrasps: the hull has {} cloud points; two contacts need at least 2", n));
  }
  internal::CheckGivenNormals(normals, n, "PlanContactGrasps");

  if (!(options.gripper.max_opening_m - contact.opening_margin_m > options.gripper.min_opening_m)) {
    throw InvalidArgumentError(fmt::format(
        "contact.opening_margin_m = {}: gripper.max_opening_m - it must stay above gripper.min_opening_m = {}",
        contact.opening_margin_m, options.gripper.min_opening_m));
  }

  // The mean spacing of the points over the object's surface.
  const Eigen::Vector3d lo = points.rowwise().minCoeff();
  const Eigen::Vector3d hi = points.rowwise().maxCoeff();
  const double spacing = std::sqrt((hull.area > 0.0 ? hull.area : (hi - lo).squaredNorm()) / static_cast<double>(n));
  // The SlabCloud's cells, kCellSpacings of it on a side.
  const double cell_m = kCellSpacings * spacing;

  std::optional<SlabCloud> slab_cloud;  // the cloud in cells, for either stage; made once, when first needed

  // ---- stage 1: the thesis planner, its grasps clear of the object by the housing ----
  PlanResult thesis;
  if (contact.thesis_first) {
    // Every thesis grasp in rank order, so that those the housing check drops leave room for the next.
    PlannerOptions all = options;
    all.max_grasps = 1000000;  // the most ValidatePlannerOptions takes
    thesis = PlanGrasps(hull, all);
    ClearThesisHousing(thesis, points, options, contact, static_cast<std::size_t>(options.max_grasps), cell_m,
                       slab_cloud);
    if (thesis.status == PlanStatus::kOk && !thesis.grasps.empty()) return thesis;
  }

  // ---- stage 2: contacts on the cloud ----
  const GripperModel& g = options.gripper;
  const double h = 0.5 * g.max_opening_m;
  const double widest = g.max_opening_m - std::max(options.opening_margin_m, contact.opening_margin_m);
  const double cone = std::atan(contact.friction_coefficient);
  const Eigen::Vector3d& com =
      hull.centre(options.use_surface_centroid ? CentreOfMass::kSurface : CentreOfMass::kSolid);
  // Gravity's lever arm about a grasp whose contacts' middle is `mid` (ContactTerms::com_arm_m).
  auto com_arm = [&com](const Eigen::Vector3d& mid) { return std::hypot(com.x() - mid.x(), com.y() - mid.y()); };
  const double d_ref = std::max(0.5 * (hi - lo).norm(), 1e-9);
  const internal::VoxelGrid grid(points, internal::NormalGridVoxel(hull));
  NormalField field(hull, normals, grid);

  // The support the gripper must clear: the caller's, or the table plane of the thesis.
  PlannerOptions clear = options;
  if (!clear.support) clear.support = SupportSurface{};
  clear.support_raise_tip = true;
  clear.support_min_engagement_m = 0.0;  // engagement is checked below, on the contacts found after the raise
  const Constraint support_reason = options.support ? Constraint::kSupportCollision : Constraint::kTableCollision;

  PlanResult result = thesis;  // the thesis stage's counts and classes (empty without it)
  result.status = PlanStatus::kNoGrasp;
  result.grasps.clear();
  result.feasible = 0;
  auto reject = [&result](Constraint c) { ++result.rejected[static_cast<std::size_t>(c)]; };

  Rng rng(static_cast<std::uint64_t>(contact.seed));
  std::vector<Feasible> feasible;
  if (!slab_cloud) slab_cloud.emplace(points, cell_m);
  SlabCloud& local = *slab_cloud;
  const double slab = 0.5 * g.jaw_width_m + contact.clearance_m;
  const double far_back = 1.0;  // [m] a contact this far back along the approach does not bound the raise
  int accepted = 0;
  const long long max_draws = static_cast<long long>(kDrawFactor) * contact.samples;
  for (long long draw = 0; draw < max_draws && accepted < contact.samples &&
                          result.feasible < static_cast<std::size_t>(contact.max_feasible);
       ++draw) {
    ++result.candidates;
    const int p1 = static_cast<int>(rng.UniformInt(0, n - 1));
    const Eigen::Vector3d n1 = field.At(p1).normal;
    if (const std::optional<Constraint> why = NormalRejection(n1, options)) {
      reject(*why);
      continue;
    }
    ++accepted;
    // A normal within level_snap_rad of horizontal closes level, the approach
    // straight down: the sturdiest grasp of an object on a table, and the one
    // a thin rim's blurred normal was meant to give.
    Eigen::Vector3d axis = n1;
    const double horizontal = std::hypot(n1.x(), n1.y());
    if (std::abs(std::atan2(n1.z(), horizontal)) <= contact.level_snap_rad) {
      axis = Eigen::Vector3d(n1.x(), n1.y(), 0.0) / horizontal;
    }
    Frame frame{GripperRotation(axis), points.col(p1)};
    const Eigen::Vector3d x_G = frame.R_WG.col(0);
    const Eigen::Vector3d z_G = frame.R_WG.col(2);
    // Only the slab the jaws span across, and nothing past the deepest tips (the approach stops there).
    local.Build(frame.R_WG, frame.origin_W, slab, contact.engagement_m);
    const Candidate candidate(local, g, contact);
    auto tip_W = [&](double x_c, double s) -> Eigen::Vector3d { return frame.origin_W + x_c * x_G + s * z_G; };

    // The deepest admissible tip depth s at x_c, and which limit set it.
    struct Depth {
      double s;
      // What stopped it short of the target, when something did; nothing: the
      // contacts themselves are too shallow (counted as no_second_contact).
      std::optional<Constraint> limit;
      double raise;
    };
    double width_guess = 0.0;  // the support sweep of the closing plates: conservative until contacts are known
    auto depth_at = [&](double x_c) -> std::optional<Depth> {
      Depth d{contact.engagement_m, std::nullopt, 0.0};
      const double object_s = candidate.DeepestClear(x_c);
      if (object_s < d.s) {
        d.s = object_s;
        d.limit = Constraint::kObjectCollision;
      }
      // Support and table: raise the tips back along the approach until the swept gripper clears.
      const Eigen::Vector3d tc = tip_W(x_c, d.s);
      const std::optional<double> raise = SupportRaise(frame.R_WG, tc, width_guess, tc - far_back * z_G,
                                                       tc - far_back * z_G, clear);
      if (!raise) return std::nullopt;
      if (*raise > 0.0) {
        d.s -= *raise;
        d.limit = support_reason;
        d.raise = *raise;
      }
      // The minimum tip height (§6.4.4.6) over the local support.
      const Eigen::Vector3d tc2 = tip_W(x_c, d.s);
      const double floor = SupportHeightAt(*clear.support, tc2.head<2>());
      const double short_by = options.min_tip_height_m - (tc2.z() - floor);
      if (short_by > 0.0) {
        d.s -= short_by / -z_G.z();  // z_G.z() < 0: the approach goes down
        d.limit = Constraint::kTipHeight;
      }
      return d;
    };

    // Centre the plates on their contacts.
    // Start centred on the object's extent behind p1 at the aimed depth when the
    // jaws span it (else p1 a margin inside the +x plate's open position, clear
    // of its column): a start off-centre puts the far side in the other plate's column.
    double x_c = -(h - std::max(g.max_opening_m - widest, 2.0 * contact.clearance_m));
    bool wider_than_jaws = false;  // the object behind p1, at the aimed depth, is wider than the jaws close on
    {
      const double x_far = candidate.LowestX(contact.engagement_m, -2.0 * h, 0.0, 0.0);
      wider_than_jaws = -x_far > widest;
      if (!wider_than_jaws) x_c = 0.5 * x_far;
    }
    // Where the object stopped the plates short because it is wider than the jaws there, that is the reason.
    auto limit_reason = [&](const std::optional<Constraint>& limit) {
      const Constraint c = limit.value_or(Constraint::kNoSecondContact);
      return c == Constraint::kObjectCollision && wider_than_jaws ? Constraint::kTooWide : c;
    };
    std::optional<Depth> depth;
    Contacts k;
    bool centred = false;
    for (int step = 0; step < kMaxCentring; ++step) {
      depth = depth_at(x_c);
      if (!depth) break;
      k = candidate.Close(x_c, depth->s);
      if (k.left < 0 || k.left == k.right) break;
      width_guess = k.x_right - k.x_left;
      // Wider than the jaws close on here: moving the plates only moves the box's edges.
      if (width_guess > widest) break;
      const double mid = 0.5 * (k.x_left + k.x_right);
      if (std::abs(mid - x_c) < kCentred) {
        centred = true;
        break;
      }
      x_c = mid;
    }
    if (!depth) {
      reject(support_reason);
      continue;
    }
    if (k.left < 0 || k.left == k.right) {
      // Nothing (or one point) between the plates: where the object stopped them short of p1 (a flare
      // above it, another part), that is the reason; otherwise there is no second contact.
      reject(limit_reason(depth->limit));
      continue;
    }
    const double width = k.x_right - k.x_left;
    if (width > widest) {
      reject(Constraint::kTooWide);
      continue;
    }
    if (!centred) {  // still moving after kMaxCentring steps: no pair the jaws close on together
      reject(Constraint::kNoSecondContact);
      continue;
    }
    if (width < g.min_opening_m) {
      reject(Constraint::kTooNarrow);
      continue;
    }
    // Engagement: both patches reach min_engagement_m up the plates from the tips.
    const Candidate::Patch right = candidate.PatchOf(x_c, depth->s, k.x_right, contact.patch_band_m, false);
    const Candidate::Patch left = candidate.PatchOf(x_c, depth->s, k.x_left, contact.patch_band_m, true);
    const double engaged = std::min(depth->s - right.z_lo, depth->s - left.z_lo);
    if (engaged < contact.min_engagement_m) {
      reject(limit_reason(depth->limit));
      continue;
    }
    // Friction. A patch that touches the plate's face away from its edges
    // pushes along the plate's normal x_G, whatever the object's surface does
    // there (a vertex, an edge or a face against a flat plate). A patch only
    // at the plate's tip or side edges is the plate's edge against the
    // object's surface: the push is along that surface's normal, and it must
    // lie within the friction cone of the closing axis (or the object is
    // squeezed out, as a pear from under jaws that reach below its equator).
    auto contact_angle = [&](const Candidate::Patch& patch, int extreme) {
      if (contact.plate_face_contacts && patch.interior > 0) return 0.0;
      return UnsignedAngle(field.At(extreme).normal, x_G);
    };
    const double angle = std::max(contact_angle(right, right.nearest), contact_angle(left, left.nearest));
    if (angle > cone) {
      reject(Constraint::kFrictionCone);
      continue;
    }
    // The score (ContactScoreWeights).
    Feasible f;
    f.right = right.nearest;
    f.left = left.nearest;
    f.R_WG = frame.R_WG;
    f.tip_W = tip_W(x_c, depth->s);
    f.width = width;
    f.raise = depth->raise;
    const Eigen::Vector3d c_right = frame.origin_W + frame.R_WG * right.centroid;
    f.d_com = (com - c_right).cross(x_G).norm();
    // Gravity's torque about the grasp: its arm is the centre of mass's horizontal offset from the
    // middle of the two patches, whatever the closing axis (an offset along x_G turns the object
    // about y_G, rolling a handle between the plates; one along y_G twists it about x_G).
    const Eigen::Vector3d c_left = frame.origin_W + frame.R_WG * left.centroid;
    const double arm = com_arm(0.5 * (c_right + c_left));
    auto area = [spacing](const Candidate::Patch& p) {
      const double box = (p.y_hi - p.y_lo + spacing) * (p.z_hi - p.z_lo + spacing);
      return std::min(box, static_cast<double>(p.count) * spacing * spacing);
    };
    ContactTerms& t = f.terms;
    t.patch_area_m2[0] = area(right);
    t.patch_area_m2[1] = area(left);
    t.depth_m = engaged;
    t.com_arm_m = arm;
    t.com = std::max(0.0, 1.0 - arm / d_ref);
    t.alignment = cone > 0.0 ? 1.0 - angle / cone : 1.0;
    t.patch = std::min(1.0, std::min(t.patch_area_m2[0], t.patch_area_m2[1]) / contact.reference_patch_m2);
    t.depth = contact.engagement_m > 0.0 ? std::min(1.0, engaged / contact.engagement_m) : 1.0;
    const ContactScoreWeights& w = contact.weights;
    f.grip_val = (w.com * t.com + w.alignment * t.alignment + w.patch * t.patch + w.depth * t.depth) /
                 (w.com + w.alignment + w.patch + w.depth);
    ++result.feasible;
    feasible.push_back(f);
  }

  // ---- selection: best grip_val first; ties by the contact indices ----
  std::sort(feasible.begin(), feasible.end(), [](const Feasible& a, const Feasible& b) {
    if (a.grip_val != b.grip_val) return a.grip_val > b.grip_val;
    if (a.right != b.right) return a.right < b.right;
    return a.left < b.left;
  });
  std::unordered_set<std::uint64_t> kept_pairs;
  for (const Feasible& f : feasible) {
    if (result.grasps.size() >= static_cast<std::size_t>(options.max_grasps)) break;
    if (!kept_pairs.insert(internal::UnorderedPairKey(f.right, f.left)).second) continue;
    PlannedGrasp planned;
    GraspCandidate& c = planned.candidate;
    c.facet = -1;
    c.opposite_point = f.left;
    c.normal = f.R_WG.col(0);
    c.p_facet = points.col(f.right);
    c.p_opposite = points.col(f.left);
    c.width_m = f.width;
    c.dist_b_minus_dist_a_m = 0.0;
    c.facet_area_m2 = 0.0;
    c.d_com_m = f.d_com;
    c.dist_centre_m = 0.0;
    c.terms = GripTerms{0.0, 0.0, 0.0};
    c.grip_val = f.grip_val;
    c.tip_centre = f.tip_W;
    c.support_raise_m = f.raise;
    c.class_id = -1;
    c.contact = f.terms;
    planned.pose = ComputeGraspPose(c.normal, c.tip_centre, options);
    result.grasps.push_back(std::move(planned));
  }
  result.status = result.grasps.empty() ? PlanStatus::kNoGrasp : PlanStatus::kOk;
  return result;
}

}  // namespace grasp

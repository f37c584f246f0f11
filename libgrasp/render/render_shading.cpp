// The ray caster's shading (render_engine.hpp): what a hit looks like — its albedo with the ring-barcode and
// dot-grid decals pre-filtered over the sample's footprint, the point lights' irradiance and shadows, the laser
// stripe's irradiance (renderer.hpp's shading model).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "render_engine.hpp"

namespace grasp::internal {
namespace {

/// Φ(x), the standard normal CDF.
double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

/// φ(x), the standard normal density.
double NormalPdf(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi); }

/// How a sample's footprint spreads across an edge (or the laser plane) whose unit normal in the surface is g: the
/// sample's square of side `step` [px] maps to the parallelogram spanned by dp_dx·step and dp_dy·step, whose
/// projection on g is the sum of two uniform spreads of widths a and b. The wider is kept exactly (a box, which
/// tiles: neighbouring pixels' boxes sum to one, so a thin stripe's energy is kept whatever its phase), the
/// narrower as a Gaussian of the same variance, b²/12.
struct Spread {
  double box_m = 0.0;    ///< width of the box [m]
  double sigma_m = 0.0;  ///< standard deviation of the Gaussian [m]
};

Spread FootprintSpread(const Eigen::Vector3d& g, const Eigen::Vector3d& dp_dx, const Eigen::Vector3d& dp_dy,
                       double step) {
  const double a = std::min(std::abs(g.dot(dp_dx)) * step, kMaxFootprintM);
  const double b = std::min(std::abs(g.dot(dp_dy)) * step, kMaxFootprintM);
  return {std::max(a, b), std::max(std::min(a, b) / std::sqrt(12.0), 1e-12)};
}

/// How far from an edge the footprint still straddles it. [m]
double Reach(const Spread& f) { return 0.5 * f.box_m + kFilterSigmas * f.sigma_m; }

/// The fraction of the footprint inside an edge at signed distance d (positive inside): the step convolved with
/// the box and the Gaussian, (σ/A) [F((d + A/2)/σ) − F((d − A/2)/σ)] with F(x) = x Φ(x) + φ(x).
double EdgeCoverage(double d, const Spread& f) {
  if (d >= Reach(f)) return 1.0;
  if (d <= -Reach(f)) return 0.0;
  const double A = f.box_m, sigma = f.sigma_m;
  if (A < 1e-3 * sigma) return NormalCdf(d / sigma);  // no box: the Gaussian's CDF
  const auto F = [](double x) { return x * NormalCdf(x) + NormalPdf(x); };
  return std::clamp(sigma / A * (F((d + 0.5 * A) / sigma) - F((d - 0.5 * A) / sigma)), 0.0, 1.0);
}

/// The mean over the footprint centred at s of a unit-peak Gaussian profile exp(−s²/(2 σ_p²)): with
/// σ_e² = σ_p² + σ², (σ_p √(2π) / A) [Φ((s + A/2)/σ_e) − Φ((s − A/2)/σ_e)] — energy-preserving for any footprint.
double ProfileAverage(double s, double sigma_p, const Spread& f) {
  const double se = std::sqrt(sigma_p * sigma_p + f.sigma_m * f.sigma_m);
  if (f.box_m < 1e-3 * se) return sigma_p / se * std::exp(-0.5 * s * s / (se * se));
  const double half = 0.5 * f.box_m;
  return sigma_p * std::sqrt(2.0 * std::numbers::pi) / f.box_m *
         (NormalCdf((s + half) / se) - NormalCdf((s - half) / se));
}

}  // namespace

// ---------------------------------------------------------------------------
// Surface colour (decals pre-filtered over the footprint)

Rgb RenderEngine::Albedo(const LaneState& lane, const Eigen::Vector3d& D, double step) const {
  const SurfaceHit& h = lane.hit;
  switch (h.kind) {
    case Kind::kNone:
      return Rgb::Zero();
    case Kind::kTable:
      return scene.table_albedo;
    case Kind::kSphere:
      return scene.spheres[static_cast<std::size_t>(h.index)].albedo;
    case Kind::kCard:
      return CardAlbedo(lane, D, step);
    case Kind::kMesh:
      return MeshAlbedo(lane, step);
  }
  return Rgb::Zero();
}

Rgb RenderEngine::MeshAlbedo(const LaneState& lane, double step) const {
  const std::size_t i = static_cast<std::size_t>(lane.hit.index);
  const RenderMesh& rm = scene.meshes[i];
  const MeshData& md = meshes[i];
  const std::size_t t = static_cast<std::size_t>(lane.hit.triangle);
  Rgb albedo = rm.albedo;
  for (std::uint32_t k = md.target_begin[t]; k < md.target_begin[t + 1]; ++k) {
    const RingTarget& target = rm.targets[md.target_index[k]];
    const Eigen::Vector3d p_M = md.R_WM.transpose() * (lane.hit.p_W - md.p_WM);
    Eigen::Vector3d v = p_M - target.centre_M;
    v -= v.dot(target.normal_M) * target.normal_M;  // in the target's plane
    const double r = v.norm();
    // The radial direction (any in-plane direction at the very centre, where only ring 0's edge is near).
    const Eigen::Vector3d g_M = r > 0.0 ? Eigen::Vector3d(v / r) : target.normal_M.unitOrthogonal();
    const Spread spread = FootprintSpread(md.R_WM * g_M, lane.dp_dx, lane.dp_dy, step);
    if (r > target.outer_radius_m + Reach(spread)) continue;
    // (7-10): ring i spans [i, i + 1) · width and is painted when bit i of the id is set.
    const double width = target.outer_radius_m / target.rings;
    double alpha = 0.0;
    for (int ring = 0; ring < target.rings; ++ring) {
      if (!RingIsPainted(target, ring)) continue;
      const double inside_outer = EdgeCoverage((ring + 1) * width - r, spread);
      const double inside_inner = ring == 0 ? 0.0 : EdgeCoverage(ring * width - r, spread);
      alpha += inside_outer - inside_inner;
    }
    alpha = std::clamp(alpha, 0.0, 1.0);
    albedo = (1.0 - alpha) * albedo + alpha * target.colour;
  }
  return albedo;
}

Rgb RenderEngine::CardAlbedo(const LaneState& lane, const Eigen::Vector3d& D, double step) const {
  const std::size_t i = static_cast<std::size_t>(lane.hit.index);
  const DotGridCard& card = scene.cards[i];
  const CardData& cd = cards[i];
  if (cd.R_WT.col(2).dot(D) >= 0.0) return card.card_albedo;  // seen from behind: no dots there
  const DotGridOptions& g = card.grid;
  const Eigen::Vector3d p_T = cd.R_WT.transpose() * (lane.hit.p_W - cd.p_WT);
  // The nearest dot centre (dots are further apart than their diameter: one dot at a time).
  const int c = std::clamp(static_cast<int>(std::lround((p_T.x() - g.origin_x_m) / g.spacing_m)), 0, g.cols - 1);
  const int r = std::clamp(static_cast<int>(std::lround((p_T.y() - g.origin_y_m) / g.spacing_m)), 0, g.rows - 1);
  const Eigen::Vector2d v(p_T.x() - (g.origin_x_m + c * g.spacing_m), p_T.y() - (g.origin_y_m + r * g.spacing_m));
  const double rho = v.norm();
  const Eigen::Vector2d g_T = rho > 0.0 ? Eigen::Vector2d(v / rho) : Eigen::Vector2d::UnitX();
  const Spread spread = FootprintSpread(cd.R_WT * Eigen::Vector3d(g_T.x(), g_T.y(), 0.0), lane.dp_dx, lane.dp_dy, step);
  const double alpha = EdgeCoverage(0.5 * g.dot_diameter_m - rho, spread);
  return (1.0 - alpha) * card.card_albedo + alpha * card.dot_albedo;
}

// ---------------------------------------------------------------------------
// Lights, shadows and the laser

/// The laser's irradiance at a lane's point before the shadow test (0 outside the fan or the profile's reach).
double RenderEngine::LaserIrradiance(const Frame& frame, const LaneState& lane) const {
  const LaserFrame& L = frame.laser;
  const Eigen::Vector3d v = lane.hit.p_W - L.emitter_W;
  const double s = L.normal_W.dot(v);  // signed distance to the plane
  if (!(std::abs(s) < kLaserReachM)) return 0.0;
  // The profile averaged over the footprint (ProfileAverage): the stripe keeps its energy and centre at any
  // footprint, so a 1 mm line seen at a grazing angle does not alias away at one sample per pixel.
  const Spread spread = FootprintSpread(L.normal_W, lane.dp_dx, lane.dp_dy, frame.step);
  const double sigma_p = std::sqrt(L.sigma2_m2);
  if (std::abs(s) > 0.5 * spread.box_m + kFilterSigmas * std::hypot(sigma_p, spread.sigma_m)) return 0.0;
  const Eigen::Vector3d v_L = L.R_LW * v;
  const double xy_norm = std::hypot(v_L.x(), v_L.y());
  if (xy_norm == 0.0 || !(L.direction_xy.dot(v_L.head<2>()) >= L.cos_half_angle * xy_norm)) return 0.0;  // fan
  const double d = v.norm();
  const double cosine = -lane.facing_n_W.dot(v) / d;
  if (!(cosine > 0.0)) return 0.0;
  return L.sheet->intensity * cosine / d * ProfileAverage(s, sigma_p, spread);
}

/// Whether shading the hit uses its footprint: on a card, near the laser plane, or on a triangle with ring targets.
bool RenderEngine::NeedsFootprint(const Frame& frame, const SurfaceHit& h) const {
  if (h.kind == Kind::kCard) return true;
  if (frame.laser.sheet != nullptr &&
      std::abs(frame.laser.normal_W.dot(h.p_W - frame.laser.emitter_W)) < kLaserReachM) {
    return true;
  }
  if (h.kind != Kind::kMesh) return false;
  const MeshData& md = meshes[static_cast<std::size_t>(h.index)];
  return md.target_begin[static_cast<std::size_t>(h.triangle)] !=
         md.target_begin[static_cast<std::size_t>(h.triangle) + 1];
}

/// Primary hits, footprints, albedos and point-light irradiance of `count` samples at pixels (x0 + k, y) + offset.
/// `lit` is scratch space of kPacket × lights flags.
void RenderEngine::ShadePacket(const Frame& frame, int x0, int y, int count, double ox, double oy, int phase,
                               std::array<LaneState, kPacket>& lanes, char* lit) const {
  const CameraRays& rays = *frame.rays;
  const Eigen::Vector3d& o = rays.origin_W;
  std::array<Eigen::Vector3d, kPacket> D;
  D.fill(Eigen::Vector3d::Zero());  // lanes beyond count stay defined
  std::array<double, kPacket> norms{};
  std::array<SurfaceHit, kPacket> hits;
  for (int k = 0; k < count; ++k) {
    D[static_cast<std::size_t>(k)] = rays.Direction(x0 + k + ox, y + oy);
    norms[static_cast<std::size_t>(k)] = D[static_cast<std::size_t>(k)].norm();
  }
  Trace(o, D.data(), norms.data(), count, hits.data());
  const std::size_t nl = frame.lights.size();
  std::array<Eigen::Vector3d, kPacket> starts;
  for (int k = 0; k < count; ++k) {
    const std::size_t s = static_cast<std::size_t>(k);
    LaneState& lane = lanes[s];
    lane.hit = hits[s];
    lane.irradiance.setZero();
    if (lane.hit.kind == Kind::kNone) continue;
    const Eigen::Vector3d& n = lane.hit.n_W;
    const double n_dot_D = n.dot(D[s]);
    lane.facing_n_W = n_dot_D < 0.0 ? n : Eigen::Vector3d(-n);
    // Ray differentials (Igehy 1999): dp/dx = t (dD/dx − D (n·dD/dx)/(n·D)) on the hit's tangent plane — only
    // where a filter needs the footprint (the laser, the dots, the rings).
    lane.dp_dx = lane.dp_dy = Eigen::Vector3d::Zero();
    if (NeedsFootprint(frame, lane.hit)) {
      Eigen::Vector3d dD_dx, dD_dy;
      rays.Derivatives(x0 + k + ox, y + oy, &dD_dx, &dD_dy);
      if (n_dot_D != 0.0) {
        lane.dp_dx = lane.hit.t * (dD_dx - D[s] * (n.dot(dD_dx) / n_dot_D));
        lane.dp_dy = lane.hit.t * (dD_dy - D[s] * (n.dot(dD_dy) / n_dot_D));
      } else {
        lane.dp_dx = lane.dp_dy = Eigen::Vector3d::Constant(kMaxFootprintM);
      }
    }
    lane.albedo = Albedo(lane, D[s], frame.step);
    starts[s] = lane.hit.p_W + kShadowBiasM * lane.facing_n_W;
    char* lane_lit = lit + s * nl;
    for (std::size_t l = 0; l < nl; ++l) {
      lane_lit[l] = lane.facing_n_W.dot(frame.lights[l].position_W - starts[s]) > 0.0;
    }
  }
  if (frame.options->shadows && nl > 0) ShadowPacket(frame, count, phase, lanes, starts, lit);
  for (int k = 0; k < count; ++k) {
    const std::size_t s = static_cast<std::size_t>(k);
    LaneState& lane = lanes[s];
    if (lane.hit.kind == Kind::kNone) continue;
    const char* lane_lit = lit + s * nl;
    for (std::size_t l = 0; l < nl; ++l) {
      if (lane_lit[l] == 0) continue;
      const Eigen::Vector3d to_light = frame.lights[l].position_W - starts[s];
      const double d2 = to_light.squaredNorm();
      lane.irradiance +=
          (lane.facing_n_W.dot(to_light) / (d2 * std::sqrt(d2))) * frame.lights[l].intensity;  // I cos / d²
    }
  }
}

/// Shadow tests of a packet's lanes: lit[k · lights + l] (non-zero on entry where light l faces lane k's point)
/// becomes 0 where something blocks the segment. The lights are a bundle around their centroid (frame), every
/// segment from a point to a light within rho (light_rho_m) of the central segment to the centroid, so spheres
/// and meshes farther than that from the central segment are culled — the ring light's LEDs are 3 cm apart. The
/// sphere candidates near the packet's bundles are gathered once per packet (neighbouring pixels' bundles
/// overlap), culled per lane, then tested exactly per light; a long or crowded packet goes segment by segment
/// (SegmentOccluded).
///
/// Interleaved shadows (frame.interleaved_shadows, docs/render.md): lane k traces light (k + phase) mod lights only
/// (its bundle is that segment: rho 0), and takes every other light's visibility from the two lanes around it that
/// traced that light if both are on its run (consecutive lanes on the same surface) and agree, or from the one that
/// is (at the packet's ends); it traces its own segment where they disagree or neither is on its run.
void RenderEngine::ShadowPacket(const Frame& frame, int count, int phase, const std::array<LaneState, kPacket>& lanes,
                                const std::array<Eigen::Vector3d, kPacket>& starts, char* lit) const {
  const std::size_t nl = frame.lights.size();
  const bool interleaved = frame.interleaved_shadows;
  // Lane k's own light under interleaved shadows: its bundle is that one segment (rho 0).
  const auto own_light = [&](int k) { return static_cast<std::size_t>((k + phase) % static_cast<int>(nl)); };
  const double rho = interleaved ? 0.0 : frame.light_rho_m;
  std::array<Eigen::Vector3d, kPacket> d, inv_d;
  std::array<double, kPacket> inv_dd{}, delta{};
  std::array<bool, kPacket> active{};  // has a light to test (interleaved: its own light)
  Eigen::AlignedBox2d box;
  for (int k = 0; k < count; ++k) {
    const std::size_t s = static_cast<std::size_t>(k);
    if (lanes[s].hit.kind == Kind::kNone) continue;
    const char* lane_lit = lit + s * nl;
    active[s] =
        interleaved ? lane_lit[own_light(k)] != 0 : std::any_of(lane_lit, lane_lit + nl, [](char c) { return c != 0; });
    if (!active[s]) continue;
    d[s] = (interleaved ? frame.lights[own_light(k)].position_W : frame.light_centroid) - starts[s];
    inv_d[s] = Reciprocal(d[s]);
    inv_dd[s] = 1.0 / d[s].squaredNorm();
    if (scene.spheres.empty()) continue;
    double t0 = 0.0, t1 = 1.0;
    if (!ClipToSlab(starts[s].z(), inv_d[s].z(), grid.z_min - rho, grid.z_max + rho, &t0, &t1)) continue;
    // A segment's point at parameter t is within t·rho of the central one, and its part in the sphere region has
    // t ≤ t1 (from the rho-widened region): the bundle is within delta = t1·rho of the central segment there.
    delta[s] = t1 * rho;
    const Eigen::Vector2d a = (starts[s] + t0 * d[s]).head<2>(), b = (starts[s] + t1 * d[s]).head<2>();
    box.extend(a.cwiseMin(b) - Eigen::Vector2d::Constant(delta[s]));
    box.extend(a.cwiseMax(b) + Eigen::Vector2d::Constant(delta[s]));
  }
  std::array<std::uint32_t, kMaxShadowCandidates> candidates;  // only [0, num) is read
  int num = 0;
  bool segment_by_segment = false;  // a long or crowded bundle: through the DDA (SegmentOccluded)
  if (!box.isEmpty()) {
    bool overflow = false;
    const bool gathered = ForSpheresReaching(box.min(), box.max(), [&](std::uint32_t i) {
      if (num == kMaxShadowCandidates) {
        overflow = true;
      } else {
        candidates[static_cast<std::size_t>(num++)] = i;
      }
    });
    segment_by_segment = !gathered || overflow;
  }

  // The occluders near lane s's bundle (the spheres and meshes the culling keeps), then the exact test of a segment
  // from its point against them.
  std::array<std::uint32_t, kMaxShadowCandidates> near_spheres;  // only [0, num_spheres) is read
  std::array<std::uint32_t, 8> near_meshes{};
  int num_spheres = 0, num_meshes = 0;
  bool many_meshes = false;
  const auto gather_near = [&](std::size_t s) {
    const Eigen::Vector3d& from = starts[s];
    const SurfaceHit& own = lanes[s].hit;
    num_spheres = num_meshes = 0;
    many_meshes = false;
    for (int j = 0; j < num; ++j) {
      const std::uint32_t i = candidates[static_cast<std::size_t>(j)];
      if (own.kind == Kind::kSphere && own.index == static_cast<int>(i)) continue;  // convex: no self-shadow
      const RenderSphere& sp = scene.spheres[i];
      const double reach = sp.radius_m + delta[s];
      if (SegmentDistance2(from, d[s], inv_dd[s], sp.centre_W) > reach * reach) continue;
      near_spheres[static_cast<std::size_t>(num_spheres++)] = i;
    }
    for (std::size_t i = 0; i < meshes.size() && !many_meshes; ++i) {
      const MeshData& md = meshes[i];
      if (md.scene == nullptr || (own.kind == Kind::kMesh && own.index == static_cast<int>(i) && md.convex)) continue;
      Eigen::AlignedBox3d widened = md.box_W;
      widened.min().array() -= rho;
      widened.max().array() += rho;
      double t0 = 0.0, t1 = 1.0;
      if (!ClipToBox(from, inv_d[s], widened, &t0, &t1)) continue;
      if (num_meshes == static_cast<int>(near_meshes.size())) {
        many_meshes = true;
      } else {
        near_meshes[static_cast<std::size_t>(num_meshes++)] = static_cast<std::uint32_t>(i);
      }
    }
  };
  const auto near_blocks = [&](std::size_t s, const Eigen::Vector3d& to) {
    const Eigen::Vector3d& from = starts[s];
    const SurfaceHit& own = lanes[s].hit;
    if (segment_by_segment || many_meshes) return SegmentOccluded(from, to, own);
    const Eigen::Vector3d dl = to - from;
    bool blocked = TableBlocks(from, to) || SegmentMeetsSpheres(from, dl, own, near_spheres.data(), num_spheres) ||
                   CardsBlock(from, to, own);
    for (int m = 0; m < num_meshes && !blocked; ++m) {
      blocked = MeshBlocks(near_meshes[static_cast<std::size_t>(m)], from, dl);
    }
    return blocked;
  };

  if (!interleaved) {
    for (int k = 0; k < count; ++k) {
      const std::size_t s = static_cast<std::size_t>(k);
      if (!active[s]) continue;
      if (!segment_by_segment) gather_near(s);
      char* lane_lit = lit + s * nl;
      for (std::size_t l = 0; l < nl; ++l) {
        if (lane_lit[l] != 0) lane_lit[l] = !near_blocks(s, frame.lights[l].position_W);
      }
    }
    return;
  }

  // Interleaved: each lane traces its own light ...
  std::array<std::size_t, kPacket> own{};
  std::array<bool, kPacket> visible{};
  bool all_visible = true;
  for (int k = 0; k < count; ++k) {
    const std::size_t s = static_cast<std::size_t>(k);
    own[s] = static_cast<std::size_t>((k + phase) % static_cast<int>(nl));
    if (!active[s]) continue;
    if (!segment_by_segment) gather_near(s);
    visible[s] = !near_blocks(s, frame.lights[own[s]].position_W);
    all_visible = all_visible && visible[s];
  }
  // ... and borrows the others' from the lanes of its run (consecutive lanes on the same surface: the same
  // primitive, facing normals within kShadowShareMinCos, points within kShadowShareMaxDistanceM) that traced them.
  std::array<int, kPacket> run{};
  bool one_run = true;
  for (int k = 1; k < count; ++k) {
    const std::size_t a = static_cast<std::size_t>(k - 1), b = static_cast<std::size_t>(k);
    const SurfaceHit& ha = lanes[a].hit;
    const SurfaceHit& hb = lanes[b].hit;
    const bool same = hb.kind != Kind::kNone && ha.kind == hb.kind && ha.index == hb.index &&
                      lanes[a].facing_n_W.dot(lanes[b].facing_n_W) >= kShadowShareMinCos &&
                      (starts[a] - starts[b]).squaredNorm() <= kShadowShareMaxDistanceM * kShadowShareMaxDistanceM;
    run[b] = same ? run[a] : run[a] + 1;
    one_run = one_run && same;
  }
  // The common case: one surface, every lane traced its light and saw it — every light is visible everywhere (the
  // flags stay as they are).
  const bool all_active = std::all_of(active.begin(), active.begin() + count, [](bool a) { return a; });
  if (all_visible && one_run && all_active && count >= static_cast<int>(nl)) return;
  const int num_lights = static_cast<int>(nl);
  for (int k = 0; k < count; ++k) {
    const std::size_t s = static_cast<std::size_t>(k);
    if (lanes[s].hit.kind == Kind::kNone) continue;
    char* lane_lit = lit + s * nl;
    for (std::size_t l = 0; l < nl; ++l) {
      if (lane_lit[l] == 0) continue;
      if (l == own[s]) {
        lane_lit[l] = visible[s];
        continue;
      }
      // The lanes that traced light l are j ≡ l − phase (mod lights). The two around this lane, if in its run, lend
      // their visibility if they agree, the one in its run if only one is (at the packet's ends); if they disagree,
      // a shadow edge of light l lies between them, and a lane with neither (a depth step, an edge) traces its own
      // segment too, outside its bundle.
      const int left = k - ((k - static_cast<int>(l) + phase) % num_lights + num_lights) % num_lights;  // < k
      const int right = left + num_lights;
      const auto lends = [&](int j) {
        return j >= 0 && j < count && active[static_cast<std::size_t>(j)] && run[static_cast<std::size_t>(j)] == run[s];
      };
      const bool from_left = lends(left), from_right = lends(right);
      if (from_left &&
          (!from_right || visible[static_cast<std::size_t>(left)] == visible[static_cast<std::size_t>(right)])) {
        lane_lit[l] = visible[static_cast<std::size_t>(left)];
      } else if (from_right && !from_left) {
        lane_lit[l] = visible[static_cast<std::size_t>(right)];
      } else {
        lane_lit[l] = !SegmentOccluded(starts[s], frame.lights[l].position_W, lanes[s].hit);
      }
    }
  }
}

}  // namespace grasp::internal

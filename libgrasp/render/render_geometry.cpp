// The ray caster's geometry (render_engine.hpp): the scene turned into ray-castable primitives — Embree BVHs for
// the meshes, the sphere grid, the cards — and the nearest-hit and any-hit (shadow, laser) queries on them.
#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "grasp/core/error.hpp"
#include "render_engine.hpp"
#include "render_internal.hpp"

namespace grasp::internal {
namespace {

/// ⌊x⌋ for |x| < 2³¹ without a libm call (std::floor is one without SSE4.1, and this is the inner loop).
int FloorToInt(double x) {
  const int i = static_cast<int>(x);  // truncates towards zero
  return i - (x < static_cast<double>(i));
}

void CheckEmbree(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  GRASP_CHECK(error == RTC_ERROR_NONE, fmt::format("Embree error {} in {}", static_cast<int>(error), what));
}

}  // namespace

RenderEngine::RenderEngine(RenderScene s) : scene(std::move(s)) {
  ValidateRenderScene(scene);
  device = rtcNewDevice(nullptr);
  GRASP_CHECK(device != nullptr, "rtcNewDevice failed");
  BuildMeshes();
  BuildSphereGrid();
  BuildCards();
  CheckEmbree(device, "building the scene");
}

RenderEngine::~RenderEngine() {
  for (MeshData& m : meshes) {
    if (m.scene != nullptr) rtcReleaseScene(m.scene);
  }
  if (device != nullptr) rtcReleaseDevice(device);
}

// ---------------------------------------------------------------------------
// Building

void RenderEngine::BuildMeshes() {
  meshes.resize(scene.meshes.size());
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    const RenderMesh& rm = scene.meshes[i];
    MeshData& md = meshes[i];
    md.R_WM = rm.X_WM.linear();
    md.p_WM = rm.X_WM.translation();
    const TriangleMesh& m = rm.mesh_M;
    const std::size_t nt = m.num_triangles();
    md.normals_M.resize(nt);
    md.offsets_M.resize(nt);
    md.target_begin.assign(nt + 1, 0);
    for (std::size_t t = 0; t < nt; ++t) {
      md.normals_M[t] = TriangleNormal(m, t);
      md.offsets_M[t] = md.normals_M[t].dot(m.vertices.col(m.triangles[t][0]));
      for (std::size_t j = 0; j < rm.targets.size(); ++j) {
        if (internal::RingTargetFitsFace(rm.targets[j], m.vertices.col(m.triangles[t][0]), md.normals_M[t])) {
          md.target_index.push_back(static_cast<std::uint32_t>(j));
        }
      }
      md.target_begin[t + 1] = static_cast<std::uint32_t>(md.target_index.size());
    }
    md.convex = IsConvex(m, md);
    if (md.convex) md.planes_M = DistinctPlanes(md);
    UpdateMeshBox(i);
    if (m.empty()) continue;
    md.scene = rtcNewScene(device);
    rtcSetSceneFlags(md.scene, RTC_SCENE_FLAG_ROBUST);  // watertight: no cracks between a mesh's triangles
    rtcSetSceneBuildQuality(md.scene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), m.num_vertices()));
    for (std::size_t v = 0; v < m.num_vertices(); ++v) {
      for (int c = 0; c < 3; ++c) {
        vertices[3 * v + static_cast<std::size_t>(c)] = static_cast<float>(m.vertices(c, static_cast<Eigen::Index>(v)));
      }
    }
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
    for (std::size_t t = 0; t < nt; ++t) {
      for (std::size_t c = 0; c < 3; ++c) indices[3 * t + c] = static_cast<unsigned>(m.triangles[t][c]);
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(md.scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(md.scene);
  }
}

/// A closed, outward-oriented mesh with every vertex within kConvexToleranceM behind every face plane: a convex
/// solid (an open surface is not: the inside of a cup shadows itself). Checked up to kMaxConvexityWork
/// vertex–face pairs; larger meshes count as non-convex, which costs only shadow rays.
bool RenderEngine::IsConvex(const TriangleMesh& m, const MeshData& md) {
  constexpr double kConvexToleranceM = 1e-9;  // far below any shadow a camera could see
  constexpr double kMaxConvexityWork = 4e6;   // vertex–face pairs: a few ms
  if (m.empty() || static_cast<double>(m.num_triangles()) * static_cast<double>(m.num_vertices()) > kMaxConvexityWork ||
      !AnalyzeEdges(m).closed_and_oriented()) {
    return false;
  }
  for (std::size_t t = 0; t < m.num_triangles(); ++t) {
    if (md.normals_M[t].isZero()) continue;  // a degenerate triangle has no plane
    for (Eigen::Index v = 0; v < m.vertices.cols(); ++v) {
      if (md.normals_M[t].dot(m.vertices.col(v)) > md.offsets_M[t] + kConvexToleranceM) return false;
    }
  }
  return true;
}

/// The distinct face planes of a convex mesh, or none if there are more than kMaxAnalyticPlanes.
std::vector<Eigen::Vector4d> RenderEngine::DistinctPlanes(const MeshData& md) {
  constexpr std::size_t kMaxAnalyticPlanes = 32;  // a box has 6, the thesis cube 6; beyond this Embree is faster
  constexpr double kSamePlane = 1e-12;            // normals and offsets computed in double from the same vertices
  std::vector<Eigen::Vector4d> planes;
  for (std::size_t t = 0; t < md.normals_M.size(); ++t) {
    if (md.normals_M[t].isZero()) continue;
    const Eigen::Vector4d p(md.normals_M[t].x(), md.normals_M[t].y(), md.normals_M[t].z(), md.offsets_M[t]);
    const bool seen = std::any_of(planes.begin(), planes.end(), [&](const Eigen::Vector4d& q) {
      return (q - p).cwiseAbs().maxCoeff() <= kSamePlane;
    });
    if (seen) continue;
    if (planes.size() == kMaxAnalyticPlanes) return {};
    planes.push_back(p);
  }
  return planes;
}

void RenderEngine::UpdateMeshBox(std::size_t i) {
  MeshData& md = meshes[i];
  md.box_W.setEmpty();
  const Eigen::Matrix3Xd& v = scene.meshes[i].mesh_M.vertices;
  for (Eigen::Index k = 0; k < v.cols(); ++k) md.box_W.extend(md.R_WM * v.col(k) + md.p_WM);
  constexpr double kBoxPadM = 1e-6;  // covers Embree's float copy of the vertices
  if (!md.box_W.isEmpty()) {
    md.box_W.min().array() -= kBoxPadM;
    md.box_W.max().array() += kBoxPadM;
  }
}

void RenderEngine::BuildSphereGrid() {
  if (scene.spheres.empty()) return;
  SphereGrid& g = grid;
  Eigen::AlignedBox2d xy;
  double r_max = 0.0;
  g.z_min = std::numeric_limits<double>::infinity();
  g.z_max = -std::numeric_limits<double>::infinity();
  for (const RenderSphere& sp : scene.spheres) {
    xy.extend(sp.centre_W.head<2>() - Eigen::Vector2d::Constant(sp.radius_m));
    xy.extend(sp.centre_W.head<2>() + Eigen::Vector2d::Constant(sp.radius_m));
    r_max = std::max(r_max, sp.radius_m);
    g.z_min = std::min(g.z_min, sp.centre_W.z() - sp.radius_m);
    g.z_max = std::max(g.z_max, sp.centre_W.z() + sp.radius_m);
  }
  // Cells of two radii (a sphere covers at most 4 cells), at most kMaxCellsPerSide per side.
  constexpr int kMaxCellsPerSide = 512;
  g.cell_m = std::max({2.0 * r_max, xy.sizes().x() / kMaxCellsPerSide, xy.sizes().y() / kMaxCellsPerSide});
  g.inv_cell_per_m = 1.0 / g.cell_m;
  g.min_xy = xy.min();
  g.nx = std::max(1, static_cast<int>(std::ceil(xy.sizes().x() / g.cell_m)));
  g.ny = std::max(1, static_cast<int>(std::ceil(xy.sizes().y() / g.cell_m)));
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny));
  for (std::size_t i = 0; i < scene.spheres.size(); ++i) {
    const RenderSphere& sp = scene.spheres[i];
    const auto [x0, y0] = Cell(sp.centre_W.head<2>() - Eigen::Vector2d::Constant(sp.radius_m));
    const auto [x1, y1] = Cell(sp.centre_W.head<2>() + Eigen::Vector2d::Constant(sp.radius_m));
    for (int cy = y0; cy <= y1; ++cy) {
      for (int cx = x0; cx <= x1; ++cx) {
        cells[static_cast<std::size_t>(cy * g.nx + cx)].push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
  g.cell_begin.assign(1, 0);
  for (const auto& c : cells) {
    g.cell_items.insert(g.cell_items.end(), c.begin(), c.end());
    g.cell_begin.push_back(static_cast<std::uint32_t>(g.cell_items.size()));
  }
  g.r_max_m = r_max;
  std::vector<std::vector<std::uint32_t>> centres(cells.size());
  for (std::size_t i = 0; i < scene.spheres.size(); ++i) {
    const auto [cx, cy] = Cell(scene.spheres[i].centre_W.head<2>());
    centres[static_cast<std::size_t>(cy * g.nx + cx)].push_back(static_cast<std::uint32_t>(i));
  }
  g.centre_begin.assign(1, 0);
  for (const auto& c : centres) {
    g.centre_items.insert(g.centre_items.end(), c.begin(), c.end());
    g.centre_begin.push_back(static_cast<std::uint32_t>(g.centre_items.size()));
  }
}

/// The grid cell of a point, clamped to the grid.
std::pair<int, int> RenderEngine::Cell(const Eigen::Vector2d& p) const {
  // Clamped in double first, so that far-away points cannot overflow the int conversion.
  const double fx = std::clamp((p.x() - grid.min_xy.x()) * grid.inv_cell_per_m, -1.0, static_cast<double>(grid.nx));
  const double fy = std::clamp((p.y() - grid.min_xy.y()) * grid.inv_cell_per_m, -1.0, static_cast<double>(grid.ny));
  return {std::clamp(FloorToInt(fx), 0, grid.nx - 1), std::clamp(FloorToInt(fy), 0, grid.ny - 1)};
}

void RenderEngine::BuildCards() {
  cards.resize(scene.cards.size());
  for (std::size_t i = 0; i < scene.cards.size(); ++i) {
    const DotGridCard& card = scene.cards[i];
    const DotGridOptions& g = card.grid;
    CardData& cd = cards[i];
    cd.R_WT = card.X_WT.linear();
    cd.p_WT = card.X_WT.translation();
    cd.x0 = g.origin_x_m - card.margin_m;
    cd.x1 = g.origin_x_m + (g.cols - 1) * g.spacing_m + card.margin_m;
    cd.y0 = g.origin_y_m - card.margin_m;
    cd.y1 = g.origin_y_m + (g.rows - 1) * g.spacing_m + card.margin_m;
  }
}

// ---------------------------------------------------------------------------
// Nearest hits

/// The table: t where o + t D meets z_w = 0 inside the rectangle, or +inf.
double RenderEngine::TableT(const Eigen::Vector3d& o, const Eigen::Vector3d& D) const {
  if (!scene.table || !(o.z() * D.z() < 0.0)) return std::numeric_limits<double>::infinity();
  const double t = -o.z() / D.z();
  const double x = o.x() + t * D.x(), y = o.y() + t * D.y();
  if (x < scene.table_min_xy_m.x() || x > scene.table_max_xy_m.x() || y < scene.table_min_xy_m.y() ||
      y > scene.table_max_xy_m.y()) {
    return std::numeric_limits<double>::infinity();
  }
  return t;
}

/// Clips [*t0, *t1] of o + t D to the region where spheres are: their height range and the grid's x–y extent.
bool RenderEngine::ClipToSphereRegion(const Eigen::Vector3d& o, const Eigen::Vector3d& inv_D, double* t0,
                                      double* t1) const {
  const SphereGrid& g = grid;
  return ClipToSlab(o.z(), inv_D.z(), g.z_min, g.z_max, t0, t1) &&
         ClipToSlab(o.x(), inv_D.x(), g.min_xy.x(), g.min_xy.x() + g.nx * g.cell_m, t0, t1) &&
         ClipToSlab(o.y(), inv_D.y(), g.min_xy.y(), g.min_xy.y() + g.ny * g.cell_m, t0, t1);
}

/// The cells of an x–y box, clamped to the grid: (x0, y0, x1, y1).
std::array<int, 4> RenderEngine::CellBox(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const {
  const auto [x0, y0] = Cell(lo);
  const auto [x1, y1] = Cell(hi);
  return {x0, y0, x1, y1};
}

/// The nearer root of |o + t D − c|² = r² if the ray starts outside the sphere, else +inf.
double RenderEngine::SphereEntry(const Eigen::Vector3d& o, const Eigen::Vector3d& D, const RenderSphere& sp) {
  const Eigen::Vector3d oc = o - sp.centre_W;
  const double A = D.squaredNorm(), B = oc.dot(D), C = oc.squaredNorm() - sp.radius_m * sp.radius_m;
  const double discriminant = B * B - A * C;
  if (C <= 0.0 || discriminant < 0.0) return std::numeric_limits<double>::infinity();
  return (-B - std::sqrt(discriminant)) / A;  // C > 0: both roots have the sign of −B
}

/// Updates h with the nearest sphere along o + t D before it: the spheres binned under the x–y box of the ray's
/// part in the sphere region (or, for a long part, the cells walked in order by the DDA).
void RenderEngine::NearestSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& D, const Eigen::Vector3d& inv_D,
                                 double D_norm, SurfaceHit* h) const {
  double t0 = 0.0, t1 = TieLimit(*h, D_norm);
  if (!ClipToSphereRegion(o, inv_D, &t0, &t1)) return;
  const auto test = [&](std::uint32_t i) {
    const double t = SphereEntry(o, D, scene.spheres[i]);
    if (t > 0.0 && t < TieLimit(*h, D_norm)) {
      h->kind = Kind::kSphere;
      h->index = static_cast<int>(i);
      h->t = t;
    }
  };
  const Eigen::Vector2d a = (o + t0 * D).head<2>(), b = (o + t1 * D).head<2>();
  if (ForSpheresReaching(a.cwiseMin(b), a.cwiseMax(b), test)) return;
  WalkSphereCells(o, D, inv_D, t0, t1, [&](std::uint32_t first, std::uint32_t last, double t_exit) {
    for (std::uint32_t j = first; j < last; ++j) test(grid.cell_items[j]);
    return h->kind != Kind::kSphere || h->t > t_exit;  // a hit in this cell is the nearest
  });
}

/// The nearest surface along o + t D (t > 0) for `count` rays from one origin; D_norm[k] = |D[k]|.
void RenderEngine::Trace(const Eigen::Vector3d& o, const Eigen::Vector3d* D, const double* D_norm, int count,
                         SurfaceHit* hits) const {
  GRASP_CHECK(count <= kPacket, "Trace takes at most one packet of rays");
  std::array<Eigen::Vector3d, kPacket> inv_D;
  for (int k = 0; k < count; ++k) {
    inv_D[static_cast<std::size_t>(k)] = Reciprocal(D[k]);
    SurfaceHit& h = hits[k];
    h = SurfaceHit{};
    const double t_table = TableT(o, D[k]);
    if (std::isfinite(t_table)) {
      h.kind = Kind::kTable;
      h.t = t_table;
    }
    for (std::size_t i = 0; i < cards.size(); ++i) {
      const CardData& cd = cards[i];
      const Eigen::Vector3d n = cd.R_WT.col(2);
      const double denominator = n.dot(D[k]);
      if (denominator == 0.0) continue;
      const double t = n.dot(cd.p_WT - o) / denominator;
      if (!(t > 0.0 && t < TieLimit(h, D_norm[k]))) continue;
      const Eigen::Vector3d q_T = cd.R_WT.transpose() * (o + t * D[k] - cd.p_WT);
      if (q_T.x() < cd.x0 || q_T.x() > cd.x1 || q_T.y() < cd.y0 || q_T.y() > cd.y1) continue;
      h.kind = Kind::kCard;
      h.index = static_cast<int>(i);
      h.t = t;
    }
  }
  if (!scene.spheres.empty()) TraceSpheres(o, D, inv_D.data(), D_norm, count, hits);
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    if (meshes[i].scene != nullptr) TraceMesh(i, o, D, inv_D.data(), D_norm, count, hits);
  }
  for (int k = 0; k < count; ++k) FinishHit(o, D[k], &hits[k]);
}

/// The spheres' part of Trace: the candidates reaching the packet's parts in the sphere region are gathered once
/// (neighbouring pixels' rays are close), then every ray is tested against them; a long or crowded packet goes
/// ray by ray (NearestSphere).
void RenderEngine::TraceSpheres(const Eigen::Vector3d& o, const Eigen::Vector3d* D, const Eigen::Vector3d* inv_D,
                                const double* D_norm, int count, SurfaceHit* hits) const {
  std::array<bool, kPacket> inside{};
  Eigen::AlignedBox2d box;
  for (int k = 0; k < count; ++k) {
    double t0 = 0.0, t1 = TieLimit(hits[k], D_norm[k]);
    inside[static_cast<std::size_t>(k)] = ClipToSphereRegion(o, inv_D[k], &t0, &t1);
    if (!inside[static_cast<std::size_t>(k)]) continue;
    box.extend((o + t0 * D[k]).head<2>());
    box.extend((o + t1 * D[k]).head<2>());
  }
  if (box.isEmpty()) return;
  std::array<std::uint32_t, kMaxShadowCandidates> candidates;  // only [0, num) is read
  int num = 0;
  bool overflow = false;
  const bool gathered = ForSpheresReaching(box.min(), box.max(), [&](std::uint32_t i) {
    if (num == kMaxShadowCandidates) {
      overflow = true;
    } else {
      candidates[static_cast<std::size_t>(num++)] = i;
    }
  });
  for (int k = 0; k < count; ++k) {
    if (!inside[static_cast<std::size_t>(k)]) continue;
    SurfaceHit& h = hits[k];
    if (!gathered || overflow) {
      NearestSphere(o, D[k], inv_D[k], D_norm[k], &h);
      continue;
    }
    for (int j = 0; j < num; ++j) {
      const std::uint32_t i = candidates[static_cast<std::size_t>(j)];
      const double t = SphereEntry(o, D[k], scene.spheres[i]);
      if (t > 0.0 && t < TieLimit(h, D_norm[k])) {
        h.kind = Kind::kSphere;
        h.index = static_cast<int>(i);
        h.t = t;
      }
    }
  }
}

/// Embree for mesh i, in packets, for the rays that meet its bounding box before their current hit.
void RenderEngine::TraceMesh(std::size_t i, const Eigen::Vector3d& o, const Eigen::Vector3d* D,
                             const Eigen::Vector3d* inv_D, const double* D_norm, int count, SurfaceHit* hits) const {
  const MeshData& md = meshes[i];
  const Eigen::Matrix3d R_MW = md.R_WM.transpose();
  const Eigen::Vector3d o_M = R_MW * (o - md.p_WM);
  for (int k0 = 0; k0 < count; k0 += kPacket) {
    alignas(32) std::array<int, kPacket> valid{};
    std::array<double, kPacket> limit{}, t_exit{};
    bool any = false;
    for (int j = 0; j < kPacket && k0 + j < count; ++j) {
      const int k = k0 + j;
      const std::size_t s = static_cast<std::size_t>(j);
      limit[s] = TieLimit(hits[k], D_norm[k]);
      double t0 = 0.0;
      t_exit[s] = limit[s];
      if (!ClipToBox(o, inv_D[k], md.box_W, &t0, &t_exit[s])) continue;
      valid[s] = -1;
      any = true;
    }
    if (!any) continue;  // no ray of the packet comes near the mesh
    alignas(32) RTCRayHit8 rh;
    for (int j = 0; j < kPacket; ++j) {
      const std::size_t s = static_cast<std::size_t>(j);
      // Inactive lanes still hold well-defined numbers for Embree's SIMD code.
      Eigen::Vector3d u_M = Eigen::Vector3d::UnitZ();
      float tfar = 0.0f;
      if (valid[s] != 0) {
        const int k = k0 + j;
        u_M = R_MW * D[k] / D_norm[k];
        tfar = std::isfinite(t_exit[s]) ? static_cast<float>(t_exit[s] * D_norm[k])
                                        : std::numeric_limits<float>::infinity();
      }
      rh.ray.org_x[j] = static_cast<float>(o_M.x());
      rh.ray.org_y[j] = static_cast<float>(o_M.y());
      rh.ray.org_z[j] = static_cast<float>(o_M.z());
      rh.ray.dir_x[j] = static_cast<float>(u_M.x());
      rh.ray.dir_y[j] = static_cast<float>(u_M.y());
      rh.ray.dir_z[j] = static_cast<float>(u_M.z());
      rh.ray.tnear[j] = 0.0f;
      rh.ray.tfar[j] = tfar;
      rh.ray.time[j] = 0.0f;
      rh.ray.mask[j] = 0xFFFFFFFFu;
      rh.ray.id[j] = static_cast<unsigned>(j);
      rh.ray.flags[j] = 0;
      rh.hit.geomID[j] = rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect8(valid.data(), md.scene, &context, &rh);
    for (int j = 0; j < kPacket && k0 + j < count; ++j) {
      if (valid[static_cast<std::size_t>(j)] == 0 || rh.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID) continue;
      const int k = k0 + j;
      const unsigned prim = rh.hit.primID[j];
      // Refine Embree's float distance on the triangle's plane, in double, in M.
      const double t_embree = static_cast<double>(rh.ray.tfar[j]) / D_norm[k];
      const Eigen::Vector3d& n_M = md.normals_M[prim];
      const double denominator = n_M.dot(R_MW * D[k]);
      double t = denominator != 0.0 ? (md.offsets_M[prim] - n_M.dot(o_M)) / denominator : t_embree;
      if (!(std::abs(t - t_embree) <= kRefineRelativeTolerance * t_embree)) t = t_embree;  // grazing
      if (!(t < limit[static_cast<std::size_t>(j)])) continue;
      SurfaceHit& h = hits[k];
      h.kind = Kind::kMesh;
      h.index = static_cast<int>(i);
      h.triangle = static_cast<int>(prim);
      h.t = t;
    }
  }
}

/// The hit point and outward normal of a resolved hit.
void RenderEngine::FinishHit(const Eigen::Vector3d& o, const Eigen::Vector3d& D, SurfaceHit* h) const {
  h->p_W = o + h->t * D;
  switch (h->kind) {
    case Kind::kNone:
      return;
    case Kind::kTable:
      h->p_W.z() = 0.0;
      h->n_W = Eigen::Vector3d::UnitZ();
      return;
    case Kind::kSphere: {
      const RenderSphere& sp = scene.spheres[static_cast<std::size_t>(h->index)];
      h->n_W = (h->p_W - sp.centre_W) / sp.radius_m;
      return;
    }
    case Kind::kCard:
      h->n_W = cards[static_cast<std::size_t>(h->index)].R_WT.col(2);
      return;
    case Kind::kMesh: {
      const MeshData& md = meshes[static_cast<std::size_t>(h->index)];
      h->n_W = md.R_WM * md.normals_M[static_cast<std::size_t>(h->triangle)];
      return;
    }
  }
}

std::int32_t RenderEngine::Label(const SurfaceHit& h) const {
  switch (h.kind) {
    case Kind::kNone:
      return kLabelNone;
    case Kind::kTable:
      return kLabelTable;
    case Kind::kMesh:
      return MeshLabel(static_cast<std::size_t>(h.index));
    case Kind::kSphere:
      return SphereLabel(scene, static_cast<std::size_t>(h.index));
    case Kind::kCard:
      return CardLabel(scene, static_cast<std::size_t>(h.index));
  }
  return kLabelNone;
}

// ---------------------------------------------------------------------------
// Any hit (shadows, the laser)

/// Whether the segment crosses the table top strictly between its ends.
bool RenderEngine::TableBlocks(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  if (!scene.table || !(from.z() * to.z() < 0.0)) return false;
  const double t = from.z() / (from.z() - to.z());
  const double x = from.x() + t * (to.x() - from.x()), y = from.y() + t * (to.y() - from.y());
  return x >= scene.table_min_xy_m.x() && x <= scene.table_max_xy_m.x() && y >= scene.table_min_xy_m.y() &&
         y <= scene.table_max_xy_m.y();
}

/// Whether anything blocks the segment from `from` (just off the surface `own` that the primary ray hit) to `to`.
/// A plane (card, table) and a convex solid (sphere, convex mesh) cannot shadow a point on itself that faces the
/// light, so `own` is skipped for those.
bool RenderEngine::SegmentOccluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                   const SurfaceHit& own) const {
  if (TableBlocks(from, to)) return true;
  const Eigen::Vector3d d = to - from;
  const Eigen::Vector3d inv_d = Reciprocal(d);
  if (!scene.spheres.empty()) {
    bool blocked = false;
    WalkSphereCells(from, d, inv_d, 0.0, 1.0, [&](std::uint32_t first, std::uint32_t last, double) {
      for (std::uint32_t j = first; j < last && !blocked; ++j) {
        const std::uint32_t i = grid.cell_items[j];
        if (own.kind == Kind::kSphere && own.index == static_cast<int>(i)) continue;
        const RenderSphere& sp = scene.spheres[i];
        const Eigen::Vector3d oc = from - sp.centre_W;
        const double C = oc.squaredNorm() - sp.radius_m * sp.radius_m;
        if (C <= 0.0) {
          blocked = true;  // starts inside another sphere: buried
          break;
        }
        const double t = SphereEntry(from, d, sp);
        blocked = t > 0.0 && t < 1.0;
      }
      return !blocked;
    });
    if (blocked) return true;
  }
  return OccludedByCardsOrMeshes(from, to, own);
}

/// The cards' and meshes' part of SegmentOccluded.
bool RenderEngine::OccludedByCardsOrMeshes(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                           const SurfaceHit& own) const {
  if (CardsBlock(from, to, own)) return true;
  const Eigen::Vector3d d = to - from;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const MeshData& md = meshes[i];
    if (md.scene == nullptr || (own.kind == Kind::kMesh && own.index == static_cast<int>(i) && md.convex)) continue;
    if (MeshBlocks(i, from, d)) return true;
  }
  return false;
}

/// Whether a card other than own crosses the segment.
bool RenderEngine::CardsBlock(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const SurfaceHit& own) const {
  for (std::size_t i = 0; i < cards.size(); ++i) {
    if (own.kind == Kind::kCard && own.index == static_cast<int>(i)) continue;  // a plane cannot shadow itself
    const CardData& cd = cards[i];
    const Eigen::Vector3d n = cd.R_WT.col(2);
    const double s0 = n.dot(from - cd.p_WT), s1 = n.dot(to - cd.p_WT);
    if (!(s0 * s1 < 0.0)) continue;
    const Eigen::Vector3d q_T = cd.R_WT.transpose() * (from + (s0 / (s0 - s1)) * (to - from) - cd.p_WT);
    if (q_T.x() >= cd.x0 && q_T.x() <= cd.x1 && q_T.y() >= cd.y0 && q_T.y() <= cd.y1) return true;
  }
  return false;
}

/// Whether mesh i meets the segment from + t d, t in [0, 1]: its box, then Embree in M.
bool RenderEngine::MeshBlocks(std::size_t i, const Eigen::Vector3d& from, const Eigen::Vector3d& d) const {
  const MeshData& md = meshes[i];
  double t0 = 0.0, t1 = 1.0;
  if (!ClipToBox(from, Reciprocal(d), md.box_W, &t0, &t1)) return false;
  const Eigen::Vector3d o_M = md.R_WM.transpose() * (from - md.p_WM);
  const Eigen::Vector3d d_M = md.R_WM.transpose() * d;
  if (!md.planes_M.empty()) {
    // A convex solid is the intersection of its faces' half-spaces n · p ≤ offset: clip the segment by each.
    for (const Eigen::Vector4d& plane : md.planes_M) {
      const Eigen::Vector3d n = plane.head<3>();
      const double along = n.dot(d_M), room = plane.w() - n.dot(o_M);
      if (along > 0.0) {
        t1 = std::min(t1, room / along);
      } else if (along < 0.0) {
        t0 = std::max(t0, room / along);
      } else if (room < 0.0) {
        return false;  // parallel to the face and outside it
      }
      if (t0 >= t1) return false;
    }
    return true;
  }
  RTCRay ray;
  ray.org_x = static_cast<float>(o_M.x());
  ray.org_y = static_cast<float>(o_M.y());
  ray.org_z = static_cast<float>(o_M.z());
  ray.dir_x = static_cast<float>(d_M.x());
  ray.dir_y = static_cast<float>(d_M.y());
  ray.dir_z = static_cast<float>(d_M.z());
  ray.tnear = 0.0f;
  ray.tfar = 1.0f;  // the segment
  ray.time = 0.0f;
  ray.mask = 0xFFFFFFFFu;
  ray.id = 0;
  ray.flags = 0;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1(md.scene, &context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar = −inf when occluded
}

/// Whether a segment from `from` to `to` meets a sphere other than own (the any-hit test of the candidates).
bool RenderEngine::SegmentMeetsSpheres(const Eigen::Vector3d& from, const Eigen::Vector3d& d, const SurfaceHit& own,
                                       const std::uint32_t* candidates, int count) const {
  for (int j = 0; j < count; ++j) {
    const std::uint32_t i = candidates[j];
    if (own.kind == Kind::kSphere && own.index == static_cast<int>(i)) continue;
    const RenderSphere& sp = scene.spheres[i];
    if ((from - sp.centre_W).squaredNorm() <= sp.radius_m * sp.radius_m) return true;  // buried in another sphere
    const double t = SphereEntry(from, d, sp);
    if (t > 0.0 && t < 1.0) return true;
  }
  return false;
}

}  // namespace grasp::internal

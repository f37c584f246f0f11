#pragma once
// The ray caster behind grasp::Renderer (not installed; docs/render.md explains the choices and records the
// measured speed). Its parts are in three sources:
//  - render_geometry.cpp: the scene as ray-castable geometry and the intersection tests — the table (a plane), the
//    dot-grid cards (rectangles) and the spheres (binned on an x–y grid) analytically in double precision, the
//    triangle meshes through Embree 3 (one BVH per mesh in its own frame M), nearest-hit and any-hit (shadow,
//    laser) queries;
//  - render_shading.cpp: what a hit looks like — albedo with the ring-barcode and dot decals pre-filtered over the
//    footprint, point-light irradiance and shadows, the laser stripe's irradiance;
//  - renderer.cpp: the frame driver — grasp::Renderer's public functions, rows over threads, supersampling,
//    pixel noise and quantisation, labels and single rays.
// Embree appears only in this header and those three sources (docs/architecture.md).
//
// Visibility is exact where it can be and Embree where it must be: sphere candidates are gathered once per packet of
// rays, or walked with a 2-D DDA for long rays; a mesh is queried in packets of kPacket rays in M, only by the rays
// that meet its world bounding box, and Embree's float hit is then refined on the triangle's plane in double. A mesh
// pose is therefore just a transform: SetMeshPose rebuilds nothing. Shadow and laser rays use the same primitives as
// any-hit segment tests; a convex mesh (every vertex behind every face) cannot shadow itself, and one of few faces is
// clipped analytically, so the ring light costs few Embree queries. Everything after the hit — normals, decals, the
// laser, the footprints of the ray differentials — is double precision. Rows are spread over threads; each row is
// computed by one thread in one piece, so images do not depend on the thread count.
#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "grasp/camera/tsai_model.hpp"
#include "grasp/render/render_scene.hpp"
#include "grasp/render/renderer.hpp"

namespace grasp::internal {

// ---------------------------------------------------------------------------
// Constants (docs/render.md says why each is what it is)

/// Rays per Embree packet (rtcIntersect8: AVX2 width; 8 consecutive pixels of a row are coherent).
inline constexpr int kPacket = 8;
/// Shadow and laser rays start this far off the surface, along the normal facing the viewer: well above the float
/// rounding of Embree's hit test at workcell coordinates (~1e-7 m), well below anything a camera resolves. [m]
inline constexpr double kShadowBiasM = 1e-5;
/// A hit up to this far behind the table plane still beats the table, so that objects lying on the table (a card at
/// z_w = 0, a mesh's bottom face) win over the coplanar table despite rounding. [m]
inline constexpr double kTableTieM = 2e-5;
/// A refined (double) mesh hit distance replaces Embree's float one only if they agree within this fraction. []
inline constexpr double kRefineRelativeTolerance = 1e-4;
/// Filters (laser profile, dot and ring edges) are evaluated only within this many standard deviations. []
inline constexpr double kFilterSigmas = 6.0;
/// A laser contribution below this many grey levels is not worth its shadow ray. [grey levels]
inline constexpr double kLaserNegligibleGreyLevels = 1e-3;
/// The laser is evaluated only this close to its plane: the profile is nil beyond 6 σ (2.5 mm for a 1 mm line)
/// plus half a footprint, and footprints this wide occur only at grazing silhouettes. [m]
inline constexpr double kLaserReachM = 0.02;
/// Footprints wider than this (grazing rays at silhouettes) are clamped. [m]
inline constexpr double kMaxFootprintM = 1.0;
/// Sphere cells gathered directly from a segment's bounding box (beyond this the 2-D DDA walks them). [cells]
inline constexpr int kMaxBoxCells = 16;
/// Sphere candidates gathered for one packet (more fall back to ray-by-ray tests). [count]
inline constexpr int kMaxShadowCandidates = 64;
/// Interleaved shadows (RenderOptions::interleaved_shadow_radius_m): a pixel takes a light's visibility from another
/// pixel of its packet only if both hit the same primitive with facing normals within 10° (cos 10° = 0.985) and
/// their shadow-ray origins are at most 5 mm apart — 3 px of the packet are 1.1 mm at 0.3 m and ~3 mm on the table
/// at a grazing 60°; beyond that the two points are on different parts of the surface (a depth step, a fold). [] / [m]
inline constexpr double kShadowShareMinCos = 0.985;
inline constexpr double kShadowShareMaxDistanceM = 5e-3;
/// Rows per task of the row scheduler. [rows]
inline constexpr int kRowsPerTask = 2;

// ---------------------------------------------------------------------------
// Rays and hits

/// The camera's rays: for a pixel, the unnormalised direction D_W = R_WC (X_u, Y_u, f) of TsaiCamera::PixelRay
/// (4-22, 4-23, then 4-10 … 4-14, then 4-8, 4-9 inverted) and its derivatives along X_f and Y_f (the ray
/// differentials of the footprints). Undistortion is closed form in Tsai's model (X_u = X_d (1 + κ1 r_d²)): a
/// direction costs a few multiplications, less than reading a cached one, so nothing is cached (docs/render.md).
struct CameraRays {
  explicit CameraRays(const TsaiCamera& camera)
      : camera_(camera),
        R_WC(camera.R_CW.transpose()),
        origin_W(-camera.R_CW.transpose() * camera.T_CW),
        a_(camera.sensor.EffectiveDxM() / camera.sx),
        b_(camera.sensor.dy_m),
        kappa_(camera.kappa1_per_m2),
        f_(camera.f_m) {}

  /// D_W of pixel (x, y), through the same templates as PixelRay.
  Eigen::Vector3d Direction(double x_px, double y_px) const {
    const Eigen::Vector2d p_d = PixelToDistortedSensor<double>(Eigen::Vector2d(x_px, y_px), camera_.sx, camera_.cx_px,
                                                               camera_.cy_px, camera_.sensor);  // (4-22, 4-23)
    const Eigen::Vector2d p_u = DistortedToUndistortedSensor<double>(p_d, kappa_);              // (4-10 … 4-14)
    return R_WC * Eigen::Vector3d(p_u.x(), p_u.y(), f_);
  }

  /// dD_W/dX_f and dD_W/dY_f at pixel (x, y), from X_u = X_d (1 + κ1 r²), X_d = a (X_f − C_x), Y_d = b (Y_f − C_y).
  void Derivatives(double x_px, double y_px, Eigen::Vector3d* dD_dx, Eigen::Vector3d* dD_dy) const {
    const Eigen::Vector2d p_d = PixelToDistortedSensor<double>(Eigen::Vector2d(x_px, y_px), camera_.sx, camera_.cx_px,
                                                               camera_.cy_px, camera_.sensor);
    const double xd = p_d.x(), yd = p_d.y(), r2 = xd * xd + yd * yd;
    const double cross = 2.0 * kappa_ * xd * yd;
    *dD_dx = R_WC * Eigen::Vector3d(a_ * (1.0 + kappa_ * (r2 + 2.0 * xd * xd)), a_ * cross, 0.0);
    *dD_dy = R_WC * Eigen::Vector3d(b_ * cross, b_ * (1.0 + kappa_ * (r2 + 2.0 * yd * yd)), 0.0);
  }

  const TsaiCamera& camera_;
  Eigen::Matrix3d R_WC;
  Eigen::Vector3d origin_W;
  double a_, b_, kappa_, f_;
};

enum class Kind { kNone, kTable, kMesh, kSphere, kCard };

/// A hit: t along the (unnormalised) direction D, p_W = o + t D, outward unit normal.
struct SurfaceHit {
  Kind kind = Kind::kNone;
  int index = -1;     ///< mesh, sphere or card index
  int triangle = -1;  ///< mesh triangle
  double t = std::numeric_limits<double>::infinity();
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();
};

/// How far a new hit may lie behind the current best and still win: kTableTieM behind the table (objects lying on
/// it), nothing behind anything else. [units of t]
inline double TieLimit(const SurfaceHit& best, double D_norm) {
  return best.kind == Kind::kTable ? best.t + kTableTieM / D_norm : best.t;
}

struct MeshData {
  RTCScene scene = nullptr;  ///< in the mesh frame M; null for an empty mesh
  Eigen::Matrix3d R_WM = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WM = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> normals_M;   ///< unit outward normal of each triangle
  std::vector<double> offsets_M;            ///< n · a of each triangle (its plane n · p = offset)
  std::vector<std::uint32_t> target_begin;  ///< CSR: targets of triangle t are target_index[begin[t] … begin[t+1])
  std::vector<std::uint32_t> target_index;
  Eigen::AlignedBox3d box_W;  ///< world bounding box of the vertices at the current pose (padded)
  bool convex = false;        ///< every vertex behind every face plane: the mesh cannot shadow itself
  /// For a convex mesh of few faces, its distinct face planes (n_M, offset): shadow segments are clipped against
  /// them in double precision instead of asking Embree.
  std::vector<Eigen::Vector4d> planes_M;
};

struct CardData {
  Eigen::Matrix3d R_WT = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;  ///< the card's rectangle in T [m]
};

/// The spheres binned on a grid in x–y (cells of two radii), for the analytic nearest- and any-hit tests.
struct SphereGrid {
  double cell_m = 1.0;
  double inv_cell_per_m = 1.0;
  Eigen::Vector2d min_xy = Eigen::Vector2d::Zero();
  int nx = 0, ny = 0;
  double z_min = 0.0, z_max = 0.0;          ///< the spheres' lowest bottom and highest top [m]
  double r_max_m = 0.0;                     ///< the largest radius [m]
  std::vector<std::uint32_t> cell_begin;    ///< CSR over cells, x fastest: every sphere in every cell it overlaps (DDA)
  std::vector<std::uint32_t> cell_items;    ///< sphere indices
  std::vector<std::uint32_t> centre_begin;  ///< CSR over cells: every sphere once, in its centre's cell (box queries)
  std::vector<std::uint32_t> centre_items;
};

/// Clips the parameter range [*t0, *t1] of o + t D to the slab lo ≤ coordinate ≤ hi, given inv_d = 1/d (±inf for
/// d = 0); false if the range becomes empty. Reciprocals, not divisions: this runs several times per ray.
inline bool ClipToSlab(double o, double inv_d, double lo, double hi, double* t0, double* t1) {
  if (std::isinf(inv_d)) return o >= lo && o <= hi;
  double ta = (lo - o) * inv_d, tb = (hi - o) * inv_d;
  if (ta > tb) std::swap(ta, tb);
  *t0 = std::max(*t0, ta);
  *t1 = std::min(*t1, tb);
  return *t0 <= *t1;
}

/// Clips [*t0, *t1] of o + t D (inv_D its componentwise reciprocal) to the box; false if empty.
inline bool ClipToBox(const Eigen::Vector3d& o, const Eigen::Vector3d& inv_D, const Eigen::AlignedBox3d& box,
                      double* t0, double* t1) {
  for (int a = 0; a < 3; ++a) {
    if (!ClipToSlab(o[a], inv_D[a], box.min()[a], box.max()[a], t0, t1)) return false;
  }
  return true;
}

inline Eigen::Vector3d Reciprocal(const Eigen::Vector3d& D) {
  return D.cwiseInverse();
}  // 1/0 = ±inf, as ClipToSlab wants

/// Squared distance from c to the segment from + t d, t in [0, 1]; inv_dd = 1 / (d · d).
inline double SegmentDistance2(const Eigen::Vector3d& from, const Eigen::Vector3d& d, double inv_dd,
                               const Eigen::Vector3d& c) {
  const Eigen::Vector3d v = c - from;
  const double t = std::clamp(v.dot(d) * inv_dd, 0.0, 1.0);
  return (v - t * d).squaredNorm();
}

/// Per-frame laser quantities in the world frame.
struct LaserFrame {
  const LaserSheet* sheet = nullptr;
  Eigen::Vector3d emitter_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  ///< z_L: the plane's normal
  Eigen::Matrix3d R_LW = Eigen::Matrix3d::Identity();
  Eigen::Vector2d direction_xy = Eigen::Vector2d::UnitX();
  double cos_half_angle = 0.0;
  double sigma2_m2 = 0.0;  ///< variance of the Gaussian profile, σ = FWHM / (2 √(2 ln 2))
};

/// One sample of a packet after its primary hit.
struct LaneState {
  SurfaceHit hit;
  Eigen::Vector3d facing_n_W = Eigen::Vector3d::UnitZ();  ///< the outward normal turned towards the viewer
  Eigen::Vector3d dp_dx = Eigen::Vector3d::Zero();        ///< footprint: dp/dX_f, dp/dY_f (per pixel) [m/px]
  Eigen::Vector3d dp_dy = Eigen::Vector3d::Zero();
  Rgb albedo = Rgb::Zero();
  Rgb irradiance = Rgb::Zero();
};

/// One frame's fixed quantities: the camera's rays, the lights, the laser, the options and the sampling grid.
struct Frame {
  const CameraRays* rays;
  std::span<const PointLight> lights;
  LaserFrame laser;
  const RenderOptions* options;
  int samples;  ///< per axis
  double step;  ///< sample spacing [px]
  int width, height;
  std::uint64_t noise_seed;
  Eigen::Vector3d light_centroid = Eigen::Vector3d::Zero();  ///< mean light position (the shadow bundle's axis)
  double light_rho_m = 0.0;                                  ///< largest light distance from it [m]
  /// One shadow ray per sample, the other lights' visibility borrowed within the packet
  /// (RenderOptions::interleaved_shadow_radius_m).
  bool interleaved_shadows = false;
};

/// The scene as the ray caster holds it, and every query on it. Renderer::Impl is this (renderer.cpp).
struct RenderEngine {
  RenderScene scene;
  RTCDevice device = nullptr;
  std::vector<MeshData> meshes;
  std::vector<CardData> cards;
  SphereGrid grid;

  /// Validates the scene (ValidateRenderScene) and builds the meshes' BVHs, the sphere grid and the cards.
  explicit RenderEngine(RenderScene s);
  ~RenderEngine();
  RenderEngine(const RenderEngine&) = delete;
  RenderEngine& operator=(const RenderEngine&) = delete;

  // ---- building (render_geometry.cpp)

  void BuildMeshes();
  static bool IsConvex(const TriangleMesh& m, const MeshData& md);
  static std::vector<Eigen::Vector4d> DistinctPlanes(const MeshData& md);
  /// Recomputes meshes[i].box_W from its vertices at its current pose.
  void UpdateMeshBox(std::size_t i);
  void BuildSphereGrid();
  std::pair<int, int> Cell(const Eigen::Vector2d& p) const;
  void BuildCards();

  // ---- nearest hits (render_geometry.cpp)

  double TableT(const Eigen::Vector3d& o, const Eigen::Vector3d& D) const;
  bool ClipToSphereRegion(const Eigen::Vector3d& o, const Eigen::Vector3d& inv_D, double* t0, double* t1) const;
  std::array<int, 4> CellBox(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const;

  /// Calls visit(sphere index) for every sphere whose x–y disc meets the box [lo, hi] (found through the cells of
  /// their centres under the box widened by the largest radius), unless that is more than kMaxBoxCells cells: then
  /// returns false without visiting any.
  template <typename Visit>
  bool ForSpheresReaching(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const Visit& visit) const {
    const Eigen::Vector2d r = Eigen::Vector2d::Constant(grid.r_max_m);
    const auto [x0, y0, x1, y1] = CellBox(lo - r, hi + r);
    if ((x1 - x0 + 1) * (y1 - y0 + 1) > kMaxBoxCells) return false;
    for (int cy = y0; cy <= y1; ++cy) {
      for (int cx = x0; cx <= x1; ++cx) {
        const std::size_t cell = static_cast<std::size_t>(cy * grid.nx + cx);
        for (std::uint32_t j = grid.centre_begin[cell]; j < grid.centre_begin[cell + 1]; ++j) {
          // Only the spheres whose x–y disc really meets the box (cells are coarse; this test is cheap).
          const std::uint32_t i = grid.centre_items[j];
          const RenderSphere& sp = scene.spheres[i];
          const Eigen::Vector2d c = sp.centre_W.head<2>();
          if ((c.cwiseMax(lo).cwiseMin(hi) - c).squaredNorm() <= sp.radius_m * sp.radius_m) visit(i);
        }
      }
    }
    return true;
  }

  /// Walks the grid cells under o + t D, t in [t0, t1], in order (2-D DDA, Amanatides & Woo 1987), calling
  /// visit(first, last, t_exit) with the cell's sphere index range; visit returns false to stop.
  template <typename Visit>
  void WalkSphereCells(const Eigen::Vector3d& o, const Eigen::Vector3d& D, const Eigen::Vector3d& inv_D, double t0,
                       double t1, const Visit& visit) const {
    const SphereGrid& g = grid;
    if (!ClipToSphereRegion(o, inv_D, &t0, &t1)) return;
    auto [cx, cy] = Cell((o + t0 * D).head<2>());
    const int step_x = D.x() > 0.0 ? 1 : -1, step_y = D.y() > 0.0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    const double delta_x = D.x() != 0.0 ? g.cell_m * std::abs(inv_D.x()) : inf;
    const double delta_y = D.y() != 0.0 ? g.cell_m * std::abs(inv_D.y()) : inf;
    double next_x = D.x() != 0.0 ? (g.min_xy.x() + (cx + (step_x > 0)) * g.cell_m - o.x()) * inv_D.x() : inf;
    double next_y = D.y() != 0.0 ? (g.min_xy.y() + (cy + (step_y > 0)) * g.cell_m - o.y()) * inv_D.y() : inf;
    for (;;) {
      const std::size_t cell = static_cast<std::size_t>(cy * g.nx + cx);
      const double t_exit = std::min({next_x, next_y, t1});
      if (!visit(g.cell_begin[cell], g.cell_begin[cell + 1], t_exit) || t_exit >= t1) return;
      if (next_x < next_y) {
        cx += step_x;
        next_x += delta_x;
      } else {
        cy += step_y;
        next_y += delta_y;
      }
      if (cx < 0 || cx >= g.nx || cy < 0 || cy >= g.ny) return;
    }
  }
  static double SphereEntry(const Eigen::Vector3d& o, const Eigen::Vector3d& D, const RenderSphere& sp);
  void NearestSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& D, const Eigen::Vector3d& inv_D, double D_norm,
                     SurfaceHit* h) const;
  /// The nearest surface along o + t D (t > 0) for `count` ≤ kPacket rays from one origin; D_norm[k] = |D[k]|.
  void Trace(const Eigen::Vector3d& o, const Eigen::Vector3d* D, const double* D_norm, int count,
             SurfaceHit* hits) const;
  void TraceSpheres(const Eigen::Vector3d& o, const Eigen::Vector3d* D, const Eigen::Vector3d* inv_D,
                    const double* D_norm, int count, SurfaceHit* hits) const;
  void TraceMesh(std::size_t i, const Eigen::Vector3d& o, const Eigen::Vector3d* D, const Eigen::Vector3d* inv_D,
                 const double* D_norm, int count, SurfaceHit* hits) const;
  void FinishHit(const Eigen::Vector3d& o, const Eigen::Vector3d& D, SurfaceHit* h) const;
  /// The label (render_scene.hpp) of a hit.
  std::int32_t Label(const SurfaceHit& h) const;

  // ---- any hit: shadows, the laser (render_geometry.cpp)

  bool TableBlocks(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;
  /// Whether anything blocks the segment from `from` (just off the surface `own` the primary ray hit) to `to`.
  bool SegmentOccluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const SurfaceHit& own) const;
  bool OccludedByCardsOrMeshes(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const SurfaceHit& own) const;
  bool CardsBlock(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const SurfaceHit& own) const;
  bool MeshBlocks(std::size_t i, const Eigen::Vector3d& from, const Eigen::Vector3d& d) const;
  bool SegmentMeetsSpheres(const Eigen::Vector3d& from, const Eigen::Vector3d& d, const SurfaceHit& own,
                           const std::uint32_t* candidates, int count) const;

  // ---- shading: surface colour, lights, shadows, the laser (render_shading.cpp)

  Rgb Albedo(const LaneState& lane, const Eigen::Vector3d& D, double step) const;
  Rgb MeshAlbedo(const LaneState& lane, double step) const;
  Rgb CardAlbedo(const LaneState& lane, const Eigen::Vector3d& D, double step) const;
  /// The laser's irradiance at a lane's point before the shadow test (0 outside the fan or the profile's reach).
  double LaserIrradiance(const Frame& frame, const LaneState& lane) const;
  bool NeedsFootprint(const Frame& frame, const SurfaceHit& h) const;
  /// Primary hits, footprints, albedos and point-light irradiance of `count` samples at pixels (x0 + k, y) + offset.
  /// `phase` (row + sample index) picks each lane's light under interleaved shadows.
  void ShadePacket(const Frame& frame, int x0, int y, int count, double ox, double oy, int phase,
                   std::array<LaneState, kPacket>& lanes, char* lit) const;
  void ShadowPacket(const Frame& frame, int count, int phase, const std::array<LaneState, kPacket>& lanes,
                    const std::array<Eigen::Vector3d, kPacket>& starts, char* lit) const;

  // ---- the frame driver (renderer.cpp)

  /// One row of the image (3 bytes per pixel), its samples, the laser term, noise and quantisation.
  void RenderRow(const Frame& frame, int y, std::uint8_t* out) const;
  /// One row of labels, the centre ray of each pixel.
  void LabelRow(const CameraRays& rays, int y, int width, std::int32_t* out) const;
};

}  // namespace grasp::internal

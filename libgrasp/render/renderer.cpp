// The ray caster behind grasp::Renderer (docs/render.md explains the choices and records the measured speed).
//
// Visibility is exact where it can be and Embree where it must be: the table (a plane), the dot-grid cards
// (rectangles) and the spheres (binned on an x–y grid; candidates gathered once per packet of rays, or walked with a
// 2-D DDA for long rays) are intersected analytically in double precision; the triangle meshes go to Embree 3 (one
// BVH per mesh in its own frame M, queried in packets of kPacket rays in M, only by the rays that meet the mesh's
// world bounding box), and Embree's float hit is then refined on the triangle's plane in double. A mesh pose is
// therefore just a transform: SetMeshPose rebuilds nothing. Shadow and laser rays use the same primitives as any-hit
// segment tests; a convex mesh (every vertex behind every face) cannot shadow itself, and one of few faces is clipped
// analytically, so the ring light costs few Embree queries. Everything after the hit — normals, decals, the laser,
// the footprints of the ray differentials — is double precision. Rows are spread over threads; each row is computed
// by one thread in one piece, so images do not depend on the thread count.
#include "grasp/render/renderer.hpp"

#include <embree3/rtcore.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <thread>
#include <utility>

#include "grasp/camera/tsai_model.hpp"
#include "grasp/core/error.hpp"
#include "render_internal.hpp"

namespace grasp {
namespace {

// ---------------------------------------------------------------------------
// Constants (docs/render.md says why each is what it is)

/// Rays per Embree packet (rtcIntersect8: AVX2 width; 8 consecutive pixels of a row are coherent).
constexpr int kPacket = 8;
/// Shadow and laser rays start this far off the surface, along the normal facing the viewer: well above the float
/// rounding of Embree's hit test at workcell coordinates (~1e-7 m), well below anything a camera resolves. [m]
constexpr double kShadowBiasM = 1e-5;
/// A hit up to this far behind the table plane still beats the table, so that objects lying on the table (a card at
/// z_w = 0, a mesh's bottom face) win over the coplanar table despite rounding. [m]
constexpr double kTableTieM = 2e-5;
/// A refined (double) mesh hit distance replaces Embree's float one only if they agree within this fraction. []
constexpr double kRefineRelativeTolerance = 1e-4;
/// Filters (laser profile, dot and ring edges) are evaluated only within this many standard deviations. []
constexpr double kFilterSigmas = 6.0;
/// A laser contribution below this many grey levels is not worth its shadow ray. [grey levels]
constexpr double kLaserNegligibleGreyLevels = 1e-3;
/// The laser is evaluated only this close to its plane: the profile is nil beyond 6 σ (2.5 mm for a 1 mm line)
/// plus half a footprint, and footprints this wide occur only at grazing silhouettes. [m]
constexpr double kLaserReachM = 0.02;
/// Footprints wider than this (grazing rays at silhouettes) are clamped. [m]
constexpr double kMaxFootprintM = 1.0;
/// Sphere cells gathered directly from a segment's bounding box (beyond this the 2-D DDA walks them). [cells]
constexpr int kMaxBoxCells = 16;
/// Sphere candidates gathered for one packet (more fall back to ray-by-ray tests). [count]
constexpr int kMaxShadowCandidates = 64;
/// Rows per task of the row scheduler. [rows]
constexpr int kRowsPerTask = 2;

// ---------------------------------------------------------------------------
// Small maths

/// ⌊x⌋ for |x| < 2³¹ without a libm call (std::floor is one without SSE4.1, and this is the inner loop).
int FloorToInt(double x) {
  const int i = static_cast<int>(x);  // truncates towards zero
  return i - (x < static_cast<double>(i));
}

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

/// SplitMix64 (Steele, Lea, Flood 2014): the per-row noise streams.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t Next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in (0, 1), never 0 (for the logarithm of Box–Muller).
  double Uniform() { return (static_cast<double>(Next() >> 11) + 0.5) * 0x1.0p-53; }
};

/// Runs body(row) for every row on `threads` threads (0 = hardware concurrency). Each row is done by one thread in
/// one piece, so the result does not depend on the number of threads.
template <typename Body>
void ParallelRows(int rows, int threads, const Body& body) {
  int n = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  n = std::min(n, (rows + kRowsPerTask - 1) / kRowsPerTask);
  if (n <= 1) {
    for (int r = 0; r < rows; ++r) body(r);
    return;
  }
  std::atomic<int> next{0};
  const auto worker = [&] {
    for (;;) {
      const int first = next.fetch_add(kRowsPerTask);
      if (first >= rows) return;
      for (int r = first; r < std::min(rows, first + kRowsPerTask); ++r) body(r);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n - 1));
  for (int i = 0; i + 1 < n; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

void CheckCamera(const TsaiCamera& camera) {
  ValidateTsaiCamera(camera);
  if (camera.sensor.width_px <= 0 || camera.sensor.height_px <= 0) {
    throw InvalidArgumentError(
        fmt::format("camera.sensor.width_px × height_px = {} × {}: expected a positive image size to render",
                    camera.sensor.width_px, camera.sensor.height_px));
  }
}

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
double TieLimit(const SurfaceHit& best, double D_norm) {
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
bool ClipToSlab(double o, double inv_d, double lo, double hi, double* t0, double* t1) {
  if (std::isinf(inv_d)) return o >= lo && o <= hi;
  double ta = (lo - o) * inv_d, tb = (hi - o) * inv_d;
  if (ta > tb) std::swap(ta, tb);
  *t0 = std::max(*t0, ta);
  *t1 = std::min(*t1, tb);
  return *t0 <= *t1;
}

/// Clips [*t0, *t1] of o + t D (inv_D its componentwise reciprocal) to the box; false if empty.
bool ClipToBox(const Eigen::Vector3d& o, const Eigen::Vector3d& inv_D, const Eigen::AlignedBox3d& box, double* t0,
               double* t1) {
  for (int a = 0; a < 3; ++a) {
    if (!ClipToSlab(o[a], inv_D[a], box.min()[a], box.max()[a], t0, t1)) return false;
  }
  return true;
}

Eigen::Vector3d Reciprocal(const Eigen::Vector3d& D) { return D.cwiseInverse(); }  // 1/0 = ±inf, as ClipToSlab wants

/// Squared distance from c to the segment from + t d, t in [0, 1]; inv_dd = 1 / (d · d).
double SegmentDistance2(const Eigen::Vector3d& from, const Eigen::Vector3d& d, double inv_dd,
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

void CheckEmbree(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  GRASP_CHECK(error == RTC_ERROR_NONE, fmt::format("Embree error {} in {}", static_cast<int>(error), what));
}

}  // namespace

// ---------------------------------------------------------------------------

struct Renderer::Impl {
  RenderScene scene;
  RTCDevice device = nullptr;
  std::vector<MeshData> meshes;
  std::vector<CardData> cards;
  SphereGrid grid;

  explicit Impl(RenderScene s) : scene(std::move(s)) {
    ValidateRenderScene(scene);
    device = rtcNewDevice(nullptr);
    GRASP_CHECK(device != nullptr, "rtcNewDevice failed");
    BuildMeshes();
    BuildSphereGrid();
    BuildCards();
    CheckEmbree(device, "building the scene");
  }

  ~Impl() {
    for (MeshData& m : meshes) {
      if (m.scene != nullptr) rtcReleaseScene(m.scene);
    }
    if (device != nullptr) rtcReleaseDevice(device);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // ---- building

  void BuildMeshes() {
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
      auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
          geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.num_vertices()));
      for (std::size_t v = 0; v < m.num_vertices(); ++v) {
        for (int c = 0; c < 3; ++c) {
          vertices[3 * v + static_cast<std::size_t>(c)] =
              static_cast<float>(m.vertices(c, static_cast<Eigen::Index>(v)));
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
  static bool IsConvex(const TriangleMesh& m, const MeshData& md) {
    constexpr double kConvexToleranceM = 1e-9;  // far below any shadow a camera could see
    constexpr double kMaxConvexityWork = 4e6;   // vertex–face pairs: a few ms
    if (m.empty() ||
        static_cast<double>(m.num_triangles()) * static_cast<double>(m.num_vertices()) > kMaxConvexityWork ||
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
  static std::vector<Eigen::Vector4d> DistinctPlanes(const MeshData& md) {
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

  void UpdateMeshBox(std::size_t i) {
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

  void BuildSphereGrid() {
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
  std::pair<int, int> Cell(const Eigen::Vector2d& p) const {
    // Clamped in double first, so that far-away points cannot overflow the int conversion.
    const double fx = std::clamp((p.x() - grid.min_xy.x()) * grid.inv_cell_per_m, -1.0, static_cast<double>(grid.nx));
    const double fy = std::clamp((p.y() - grid.min_xy.y()) * grid.inv_cell_per_m, -1.0, static_cast<double>(grid.ny));
    return {std::clamp(FloorToInt(fx), 0, grid.nx - 1), std::clamp(FloorToInt(fy), 0, grid.ny - 1)};
  }

  void BuildCards() {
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

  // ---- nearest hits

  /// The table: t where o + t D meets z_w = 0 inside the rectangle, or +inf.
  double TableT(const Eigen::Vector3d& o, const Eigen::Vector3d& D) const {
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
  bool ClipToSphereRegion(const Eigen::Vector3d& o, const Eigen::Vector3d& inv_D, double* t0, double* t1) const {
    const SphereGrid& g = grid;
    return ClipToSlab(o.z(), inv_D.z(), g.z_min, g.z_max, t0, t1) &&
           ClipToSlab(o.x(), inv_D.x(), g.min_xy.x(), g.min_xy.x() + g.nx * g.cell_m, t0, t1) &&
           ClipToSlab(o.y(), inv_D.y(), g.min_xy.y(), g.min_xy.y() + g.ny * g.cell_m, t0, t1);
  }

  /// The cells of an x–y box, clamped to the grid: (x0, y0, x1, y1).
  std::array<int, 4> CellBox(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const {
    const auto [x0, y0] = Cell(lo);
    const auto [x1, y1] = Cell(hi);
    return {x0, y0, x1, y1};
  }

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

  /// The nearer root of |o + t D − c|² = r² if the ray starts outside the sphere, else +inf.
  static double SphereEntry(const Eigen::Vector3d& o, const Eigen::Vector3d& D, const RenderSphere& sp) {
    const Eigen::Vector3d oc = o - sp.centre_W;
    const double A = D.squaredNorm(), B = oc.dot(D), C = oc.squaredNorm() - sp.radius_m * sp.radius_m;
    const double discriminant = B * B - A * C;
    if (C <= 0.0 || discriminant < 0.0) return std::numeric_limits<double>::infinity();
    return (-B - std::sqrt(discriminant)) / A;  // C > 0: both roots have the sign of −B
  }

  /// Updates h with the nearest sphere along o + t D before it: the spheres binned under the x–y box of the ray's
  /// part in the sphere region (or, for a long part, the cells walked in order by the DDA).
  void NearestSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& D, const Eigen::Vector3d& inv_D, double D_norm,
                     SurfaceHit* h) const {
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
  void Trace(const Eigen::Vector3d& o, const Eigen::Vector3d* D, const double* D_norm, int count,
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
  void TraceSpheres(const Eigen::Vector3d& o, const Eigen::Vector3d* D, const Eigen::Vector3d* inv_D,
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
  void TraceMesh(std::size_t i, const Eigen::Vector3d& o, const Eigen::Vector3d* D, const Eigen::Vector3d* inv_D,
                 const double* D_norm, int count, SurfaceHit* hits) const {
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
  void FinishHit(const Eigen::Vector3d& o, const Eigen::Vector3d& D, SurfaceHit* h) const {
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

  std::int32_t Label(const SurfaceHit& h) const {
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

  // ---- any hit (shadows, the laser)

  /// Whether the segment crosses the table top strictly between its ends.
  bool TableBlocks(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
    if (!scene.table || !(from.z() * to.z() < 0.0)) return false;
    const double t = from.z() / (from.z() - to.z());
    const double x = from.x() + t * (to.x() - from.x()), y = from.y() + t * (to.y() - from.y());
    return x >= scene.table_min_xy_m.x() && x <= scene.table_max_xy_m.x() && y >= scene.table_min_xy_m.y() &&
           y <= scene.table_max_xy_m.y();
  }

  /// Whether anything blocks the segment from `from` (just off the surface `own` that the primary ray hit) to `to`.
  /// A plane (card, table) and a convex solid (sphere, convex mesh) cannot shadow a point on itself that faces the
  /// light, so `own` is skipped for those.
  bool SegmentOccluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const SurfaceHit& own) const {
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
  bool OccludedByCardsOrMeshes(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const SurfaceHit& own) const {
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
  bool CardsBlock(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const SurfaceHit& own) const {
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
  bool MeshBlocks(std::size_t i, const Eigen::Vector3d& from, const Eigen::Vector3d& d) const {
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
  bool SegmentMeetsSpheres(const Eigen::Vector3d& from, const Eigen::Vector3d& d, const SurfaceHit& own,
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

  // ---- surface colour (decals pre-filtered over the footprint)

  Rgb Albedo(const LaneState& lane, const Eigen::Vector3d& D, double step) const {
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

  Rgb MeshAlbedo(const LaneState& lane, double step) const {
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

  Rgb CardAlbedo(const LaneState& lane, const Eigen::Vector3d& D, double step) const {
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
    const Spread spread =
        FootprintSpread(cd.R_WT * Eigen::Vector3d(g_T.x(), g_T.y(), 0.0), lane.dp_dx, lane.dp_dy, step);
    const double alpha = EdgeCoverage(0.5 * g.dot_diameter_m - rho, spread);
    return (1.0 - alpha) * card.card_albedo + alpha * card.dot_albedo;
  }

  // ---- rendering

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
  };

  /// The laser's irradiance at a lane's point before the shadow test (0 outside the fan or the profile's reach).
  double LaserIrradiance(const Frame& frame, const LaneState& lane) const {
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
  bool NeedsFootprint(const Frame& frame, const SurfaceHit& h) const {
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
  void ShadePacket(const Frame& frame, int x0, int y, int count, double ox, double oy,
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
    if (frame.options->shadows && nl > 0) ShadowPacket(frame, count, lanes, starts, lit);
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
  void ShadowPacket(const Frame& frame, int count, const std::array<LaneState, kPacket>& lanes,
                    const std::array<Eigen::Vector3d, kPacket>& starts, char* lit) const {
    const std::size_t nl = frame.lights.size();
    const double rho = frame.light_rho_m;
    std::array<Eigen::Vector3d, kPacket> d, inv_d;
    std::array<double, kPacket> inv_dd{}, delta{};
    std::array<bool, kPacket> active{};
    Eigen::AlignedBox2d box;
    for (int k = 0; k < count; ++k) {
      const std::size_t s = static_cast<std::size_t>(k);
      if (lanes[s].hit.kind == Kind::kNone) continue;
      const char* lane_lit = lit + s * nl;
      active[s] = std::any_of(lane_lit, lane_lit + nl, [](char c) { return c != 0; });
      if (!active[s]) continue;
      d[s] = frame.light_centroid - starts[s];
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
    if (!box.isEmpty()) {
      bool overflow = false;
      const bool gathered = ForSpheresReaching(box.min(), box.max(), [&](std::uint32_t i) {
        if (num == kMaxShadowCandidates) {
          overflow = true;
        } else {
          candidates[static_cast<std::size_t>(num++)] = i;
        }
      });
      if (!gathered || overflow) {  // a long or crowded bundle: segment by segment, through the DDA
        for (int k = 0; k < count; ++k) {
          const std::size_t s = static_cast<std::size_t>(k);
          char* lane_lit = lit + s * nl;
          for (std::size_t l = 0; l < nl && active[s]; ++l) {
            if (lane_lit[l] != 0) lane_lit[l] = !SegmentOccluded(starts[s], frame.lights[l].position_W, lanes[s].hit);
          }
        }
        return;
      }
    }
    for (int k = 0; k < count; ++k) {
      const std::size_t s = static_cast<std::size_t>(k);
      if (!active[s]) continue;
      const Eigen::Vector3d& from = starts[s];
      const SurfaceHit& own = lanes[s].hit;
      std::array<std::uint32_t, kMaxShadowCandidates> near_spheres;  // only [0, num_spheres) is read
      int num_spheres = 0;
      for (int j = 0; j < num; ++j) {
        const std::uint32_t i = candidates[static_cast<std::size_t>(j)];
        if (own.kind == Kind::kSphere && own.index == static_cast<int>(i)) continue;  // convex: no self-shadow
        const RenderSphere& sp = scene.spheres[i];
        const double reach = sp.radius_m + delta[s];
        if (SegmentDistance2(from, d[s], inv_dd[s], sp.centre_W) > reach * reach) continue;
        near_spheres[static_cast<std::size_t>(num_spheres++)] = i;
      }
      std::array<std::uint32_t, 8> near_meshes{};
      int num_meshes = 0;
      bool many_meshes = false;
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
      char* lane_lit = lit + s * nl;
      for (std::size_t l = 0; l < nl; ++l) {
        if (lane_lit[l] == 0) continue;
        const Eigen::Vector3d& to = frame.lights[l].position_W;
        if (many_meshes) {
          lane_lit[l] = !SegmentOccluded(from, to, own);
          continue;
        }
        const Eigen::Vector3d dl = to - from;
        bool blocked = TableBlocks(from, to) || SegmentMeetsSpheres(from, dl, own, near_spheres.data(), num_spheres) ||
                       CardsBlock(from, to, own);
        for (int m = 0; m < num_meshes && !blocked; ++m) {
          blocked = MeshBlocks(near_meshes[static_cast<std::size_t>(m)], from, dl);
        }
        lane_lit[l] = !blocked;
      }
    }
  }

  void RenderRow(const Frame& frame, int y, std::uint8_t* out) const {
    const RenderOptions& options = *frame.options;
    const int n = frame.samples;
    const double weight = 1.0 / (n * n);
    const double scale = 255.0 * options.exposure;
    std::vector<Rgb> row(static_cast<std::size_t>(frame.width), Rgb::Zero());
    std::array<LaneState, kPacket> lanes;
    std::vector<char> lit(static_cast<std::size_t>(kPacket) * frame.lights.size());
    for (int x0 = 0; x0 < frame.width; x0 += kPacket) {
      const int count = std::min(kPacket, frame.width - x0);
      for (int sy = 0; sy < n; ++sy) {
        for (int sx = 0; sx < n; ++sx) {
          // A regular n × n grid of sample centres inside the pixel [x − ½, x + ½) × [y − ½, y + ½).
          const double ox = (sx + 0.5) * frame.step - 0.5, oy = (sy + 0.5) * frame.step - 0.5;
          ShadePacket(frame, x0, y, count, ox, oy, lanes, lit.data());
          for (int k = 0; k < count; ++k) {
            const LaneState& lane = lanes[static_cast<std::size_t>(k)];
            Rgb value;
            if (lane.hit.kind == Kind::kNone) {
              value = scene.background;
            } else {
              value = lane.albedo.cwiseProduct(lane.irradiance + Rgb::Constant(options.ambient));
              if (frame.laser.sheet != nullptr) {
                const LaserSheet& sheet = *frame.laser.sheet;
                const double e = LaserIrradiance(frame, lane);
                const Rgb reflect = lane.albedo.cwiseMax(Rgb::Constant(sheet.albedo_floor)).cwiseProduct(sheet.colour);
                if (e * reflect.maxCoeff() * scale > kLaserNegligibleGreyLevels &&
                    !SegmentOccluded(lane.hit.p_W + kShadowBiasM * lane.facing_n_W, frame.laser.emitter_W, lane.hit)) {
                  value += e * reflect;
                }
              }
            }
            row[static_cast<std::size_t>(x0 + k)] += weight * value;
          }
        }
      }
    }
    // Quantisation, with the row's own noise stream.
    SplitMix64 noise{frame.noise_seed ^ (0xD1B54A32D192ED03ULL * static_cast<std::uint64_t>(y + 1))};
    double spare = 0.0;
    bool have_spare = false;
    const auto normal = [&] {
      if (have_spare) {
        have_spare = false;
        return spare;
      }
      // Box–Muller, both outputs used.
      const double radius = std::sqrt(-2.0 * std::log(noise.Uniform()));
      const double angle = 2.0 * std::numbers::pi * noise.Uniform();
      spare = radius * std::sin(angle);
      have_spare = true;
      return radius * std::cos(angle);
    };
    const double sigma = options.pixel_noise_stddev;
    for (int x = 0; x < frame.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        double q = scale * row[static_cast<std::size_t>(x)][c];
        if (sigma > 0.0) q += sigma * normal();
        // Round half up; q is clamped first, so the truncation of a non-negative value is the floor.
        out[3 * x + c] = static_cast<std::uint8_t>(std::clamp(q, 0.0, 255.0) + 0.5);
      }
    }
  }

  void LabelRow(const CameraRays& rays, int y, int width, std::int32_t* out) const {
    std::array<Eigen::Vector3d, kPacket> D;
    D.fill(Eigen::Vector3d::Zero());  // lanes beyond count stay defined
    std::array<double, kPacket> norms{};
    std::array<SurfaceHit, kPacket> hits;
    for (int x0 = 0; x0 < width; x0 += kPacket) {
      const int count = std::min(kPacket, width - x0);
      for (int k = 0; k < count; ++k) {
        D[static_cast<std::size_t>(k)] = rays.Direction(x0 + k, y);
        norms[static_cast<std::size_t>(k)] = D[static_cast<std::size_t>(k)].norm();
      }
      Trace(rays.origin_W, D.data(), norms.data(), count, hits.data());
      for (int k = 0; k < count; ++k) out[x0 + k] = Label(hits[static_cast<std::size_t>(k)]);
    }
  }
};

// ---------------------------------------------------------------------------

Renderer::Renderer(RenderScene scene) : impl_(std::make_unique<Impl>(std::move(scene))) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

const RenderScene& Renderer::Scene() const { return impl_->scene; }

void Renderer::SetMeshPose(std::size_t index, const Eigen::Isometry3d& X_WM) {
  Impl& impl = *impl_;
  if (index >= impl.scene.meshes.size()) {
    throw InvalidArgumentError(
        fmt::format("SetMeshPose: index {} is out of range: the scene has {} meshes", index, impl.scene.meshes.size()));
  }
  internal::CheckPose(X_WM,
                      fmt::format("SetMeshPose X_WM of scene.meshes[{}] '{}'", index, impl.scene.meshes[index].name));
  impl.scene.meshes[index].X_WM = X_WM;
  impl.meshes[index].R_WM = X_WM.linear();
  impl.meshes[index].p_WM = X_WM.translation();
  impl.UpdateMeshBox(index);  // the BVH lives in M: nothing else changes
}

Image Renderer::Render(const TsaiCamera& camera, std::span<const PointLight> lights, const LaserSheet* laser,
                       const RenderOptions& options, Rng* rng) const {
  CheckCamera(camera);
  ValidateRenderOptions(options);
  if (options.pixel_noise_stddev > 0.0 && rng == nullptr) {
    throw InvalidArgumentError(
        fmt::format("options.pixel_noise_stddev = {}: noise needs an Rng (rng is null)", options.pixel_noise_stddev));
  }
  for (std::size_t i = 0; i < lights.size(); ++i) {
    internal::CheckFiniteVector(lights[i].position_W, fmt::format("lights[{}].position_W", i));
    if (!lights[i].intensity.allFinite() || (lights[i].intensity.array() < 0.0).any()) {
      throw InvalidArgumentError(fmt::format("lights[{}].intensity = ({}, {}, {}): expected finite values >= 0", i,
                                             lights[i].intensity.x(), lights[i].intensity.y(),
                                             lights[i].intensity.z()));
    }
  }
  const CameraRays rays(camera);
  Impl::Frame frame{&rays,
                    lights,
                    {},
                    &options,
                    options.samples_per_axis,
                    1.0 / options.samples_per_axis,
                    camera.sensor.width_px,
                    camera.sensor.height_px,
                    0};
  if (laser != nullptr) {
    ValidateLaserSheet(*laser);
    LaserFrame& L = frame.laser;
    L.sheet = laser;
    L.emitter_W = laser->X_WL * Eigen::Vector3d(0.0, 0.0, laser->offset_m);
    L.normal_W = laser->X_WL.linear().col(2);
    L.R_LW = laser->X_WL.linear().transpose();
    L.direction_xy = laser->direction_L.head<2>().normalized();
    L.cos_half_angle = std::cos(laser->fan_half_angle_rad);
    const double sigma = laser->line_width_m / (2.0 * std::sqrt(2.0 * std::numbers::ln2));  // FWHM = 2√(2 ln 2) σ
    L.sigma2_m2 = sigma * sigma;
  }
  for (const PointLight& light : lights) frame.light_centroid += light.position_W / static_cast<double>(lights.size());
  for (const PointLight& light : lights) {
    frame.light_rho_m = std::max(frame.light_rho_m, (light.position_W - frame.light_centroid).norm());
  }
  if (options.pixel_noise_stddev > 0.0) frame.noise_seed = rng->NextU64();  // one draw per frame

  Image image;
  image.width = frame.width;
  image.height = frame.height;
  image.channels = 3;
  image.data.assign(static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height) * 3, 0);
  ParallelRows(frame.height, options.threads, [&](int y) {
    impl_->RenderRow(frame, y,
                     image.data.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(frame.width) * 3);
  });
  return image;
}

std::vector<std::int32_t> Renderer::Labels(const TsaiCamera& camera, int threads) const {
  CheckCamera(camera);
  if (threads < 0) {
    throw InvalidArgumentError(fmt::format("Labels threads = {}: expected >= 0 (0 = hardware concurrency)", threads));
  }
  const CameraRays rays(camera);
  const int width = camera.sensor.width_px, height = camera.sensor.height_px;
  std::vector<std::int32_t> labels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), kLabelNone);
  ParallelRows(height, threads, [&](int y) {
    impl_->LabelRow(rays, y, width, labels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width));
  });
  return labels;
}

std::optional<Renderer::Hit> Renderer::CastRay(const Ray& ray) const {
  if (!ray.origin_W.allFinite() || !ray.direction_W.allFinite() || !(ray.direction_W.norm() > 0.0)) {
    throw InvalidArgumentError(fmt::format(
        "CastRay: ray origin ({}, {}, {}), direction ({}, {}, {}): expected finite values and a non-zero direction",
        ray.origin_W.x(), ray.origin_W.y(), ray.origin_W.z(), ray.direction_W.x(), ray.direction_W.y(),
        ray.direction_W.z()));
  }
  const Eigen::Vector3d D = ray.direction_W.normalized();
  const double norm = 1.0;
  SurfaceHit h;
  impl_->Trace(ray.origin_W, &D, &norm, 1, &h);
  if (h.kind == Kind::kNone) return std::nullopt;
  Hit hit;
  hit.distance_m = h.t;
  hit.p_W = h.p_W;
  hit.normal_W = h.n_W;
  hit.label = impl_->Label(h);
  hit.triangle = h.triangle;
  return hit;
}

}  // namespace grasp

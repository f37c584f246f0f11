#pragma once
// Triangle meshes: geometry, checks and file I/O.
//
// A TriangleMesh is a vertex matrix (3 x V, metres) and a list of triangles
// indexing it. Closed meshes are oriented outward: the vertices of each
// triangle run counter-clockwise seen from outside, so (b - a) x (c - a)
// points out of the solid. The thesis objects (grasp/core/thesis_objects.hpp)
// are built this way; the simulated workcell renders and collides with them,
// and grasp/core/surface_sampling.hpp turns them into point clouds like the
// thesis models of ch. 5 and §6.2.
//
// Geometry uses the divergence theorem: the volume is the sum of the signed
// volumes of the tetrahedra (r, a, b, c) for a reference point r, positive for
// an outward-oriented closed mesh; the solid's centroid is the volume-weighted
// mean of the tetrahedra's centroids. These hold for non-convex closed meshes
// (the L and T blocks, the hexagonal nut with its bore) as well.
//
// Files (chosen by extension, case-insensitive; docs/formats.md has details):
//  - .obj  "v x y z" and "f i j k ..." lines (i, i/t, i//n, i/t/n; negative
//          indices count back from the last vertex); polygons are
//          fan-triangulated; other statements (vt, vn, g, o, s, usemtl, ...)
//          are ignored.
//  - .stl  binary or ascii; vertices with identical coordinates are merged so
//          that the mesh is connected.
//  - .ply  a "vertex" element (x y z float or double) and a "face" element
//          with a list property vertex_indices; polygons fan-triangulated.
// Readers throw FileError with the path first; writers throw
// InvalidArgumentError / DegenerateInputError for a malformed mesh.
//
//   grasp::TriangleMesh mesh_O = grasp::ReadMesh("nut.obj");
//   grasp::TriangleMesh mesh_W = grasp::TransformMesh(X_WO, mesh_O);
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace grasp {

struct TriangleMesh {
  /// Vertex positions, one per column, in the frame named by the holder. [m]
  Eigen::Matrix3Xd vertices;
  /// Vertex indices of each triangle, counter-clockwise seen from outside.
  std::vector<std::array<int, 3>> triangles;

  [[nodiscard]] std::size_t num_vertices() const { return static_cast<std::size_t>(vertices.cols()); }
  [[nodiscard]] std::size_t num_triangles() const { return triangles.size(); }
  [[nodiscard]] bool empty() const { return triangles.empty(); }
};

/// Throws InvalidArgumentError naming `what` and the triangle if an index is
/// out of range, DegenerateInputError if a vertex is NaN or infinite.
void CheckMesh(const TriangleMesh& mesh, const std::string& what);

/// Area of triangle t. [m²]
double TriangleArea(const TriangleMesh& mesh, std::size_t t);
/// Unit normal of triangle t by the right-hand rule; zero for a degenerate triangle.
Eigen::Vector3d TriangleNormal(const TriangleMesh& mesh, std::size_t t);

/// Total area of the triangles. [m²]
double SurfaceArea(const TriangleMesh& mesh);
/// Signed enclosed volume by the divergence theorem: positive for a closed,
/// outward-oriented mesh, negative if it is inside out. [m³]
double SignedVolume(const TriangleMesh& mesh);
/// Centroid of the uniform solid the closed mesh encloses (tetrahedral
/// decomposition). Throws DegenerateInputError if the volume is zero. [m]
Eigen::Vector3d SolidCentroid(const TriangleMesh& mesh);
/// Area-weighted centroid of the surface (what thesis (6-13)/(6-14) compute
/// for a hull). Throws DegenerateInputError if the area is zero. [m]
Eigen::Vector3d SurfaceCentroid(const TriangleMesh& mesh);
/// Axis-aligned bounding box of the vertices (empty box for no vertices). [m]
Eigen::AlignedBox3d BoundingBox(const TriangleMesh& mesh);

/// The closed box `box` (min to max corner, axis-aligned in the mesh's frame):
/// 8 vertices, 12 triangles counter-clockwise seen from outside. Throws
/// InvalidArgumentError for an empty box or non-finite corners; a flat box
/// (an extent of zero) is allowed and has zero volume. [m]
TriangleMesh MakeBoxMesh(const Eigen::AlignedBox3d& box);

/// The mesh with every vertex mapped by X_AB: mesh_B given in frame B becomes
/// mesh_A in frame A. Rigid, so orientation and volume are kept.
TriangleMesh TransformMesh(const Eigen::Isometry3d& X_AB, const TriangleMesh& mesh_B);

/// Edge statistics. A closed, consistently oriented (watertight) mesh has
/// every edge used by exactly two triangles, once in each direction.
struct MeshEdgeReport {
  std::size_t edges = 0;                 ///< distinct undirected edges
  std::size_t boundary_edges = 0;        ///< used by one triangle only
  std::size_t non_manifold_edges = 0;    ///< used by three or more triangles
  std::size_t misoriented_edges = 0;     ///< used by two triangles in the same direction
  std::size_t degenerate_triangles = 0;  ///< a vertex index repeated within a triangle

  [[nodiscard]] bool closed_and_oriented() const {
    return edges > 0 && boundary_edges == 0 && non_manifold_edges == 0 && misoriented_edges == 0 &&
           degenerate_triangles == 0;
  }
};
MeshEdgeReport AnalyzeEdges(const TriangleMesh& mesh);

/// The mesh with every triangle reversed, (a, b, c) -> (a, c, b): inside out.
TriangleMesh FlipTriangles(TriangleMesh mesh);

/// A mesh accepted as the surface of a solid (docs/formats.md, "Meshes for
/// the simulator and the renderer").
struct ClosedSolid {
  /// The surface, oriented outward (positive SignedVolume).
  TriangleMesh mesh;
  /// The input was consistently oriented inward (negative volume): every
  /// triangle was reversed.
  bool flipped = false;
  /// Triangles with a repeated vertex index (zero area, no edges) that were removed.
  std::size_t removed_degenerate_triangles = 0;
};

/// The rule for meshes the simulator and the renderer treat as solids:
///  - closed and edge-manifold: every edge shared by exactly two triangles
///    (AnalyzeEdges: no boundary and no non-manifold edges);
///  - consistently oriented: each edge used once in each direction;
///  - enclosing a volume: |SignedVolume| >= kMinRelativeSolidVolume × L³,
///    L the largest extent of the bounding box (below that it is zero up to
///    rounding, or a flat sheet);
///  - a consistently oriented mesh with negative volume (inside out) is
///    turned outward (`flipped`); triangles with a repeated vertex index are
///    dropped.
/// Throws DegenerateInputError starting with `what` (e.g. the file) and
/// giving the count of bad edges; InvalidArgumentError / DegenerateInputError
/// from CheckMesh for bad indices or non-finite vertices.
ClosedSolid RequireClosedSolid(const TriangleMesh& mesh, const std::string& what);
/// Relative volume floor of RequireClosedSolid. [-]
inline constexpr double kMinRelativeSolidVolume = 1e-6;

/// The point of triangle (a, b, c) closest to p (also for degenerate triangles).
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c);
/// Distance from p to the nearest triangle, by brute force over all
/// triangles (for tests and small meshes). [m]
double DistanceToMesh(const TriangleMesh& mesh, const Eigen::Vector3d& p);

enum class MeshFormat { kObj, kStl, kPly };

/// Format from the extension; throws FileError for an unknown extension.
MeshFormat MeshFormatFromPath(const std::filesystem::path& path);

/// Reads a triangle mesh; the format comes from the extension.
TriangleMesh ReadMesh(const std::filesystem::path& path);

struct MeshWriteOptions {
  /// PLY: binary_little_endian float64 instead of ascii; STL: binary (float32)
  /// instead of ascii. OBJ is always text. Text holds 17 significant digits.
  bool binary = false;
};

/// Writes the mesh (.obj, .stl or .ply by extension). Throws
/// InvalidArgumentError for a mesh without triangles or with bad indices,
/// DegenerateInputError for non-finite vertices, FileError if the file cannot
/// be written.
void WriteMesh(const std::filesystem::path& path, const TriangleMesh& mesh, const MeshWriteOptions& options = {});

}  // namespace grasp

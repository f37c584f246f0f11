#include "grasp/core/mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>

#include "grasp/core/error.hpp"
#include "grasp/core/point_cloud.hpp"

namespace grasp {
namespace {

Eigen::Vector3d Vertex(const TriangleMesh& mesh, int index) { return mesh.vertices.col(index); }

// The bounding-box centre: tetrahedra fanned from it have small arms, so the
// sums of volumes and moments lose fewer digits than with the origin.
Eigen::Vector3d ReferencePoint(const TriangleMesh& mesh) {
  if (mesh.vertices.cols() == 0) return Eigen::Vector3d::Zero();
  return 0.5 * (mesh.vertices.rowwise().minCoeff() + mesh.vertices.rowwise().maxCoeff());
}

}  // namespace

void CheckMesh(const TriangleMesh& mesh, const std::string& what) {
  const auto n = static_cast<long long>(mesh.vertices.cols());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (const int v : mesh.triangles[t]) {
      if (v < 0 || v >= n) {
        throw InvalidArgumentError(fmt::format("{}: triangle {} uses vertex {}; expected 0 to {}", what, t, v, n - 1));
      }
    }
  }
  CheckFinite(mesh.vertices, what);
}

double TriangleArea(const TriangleMesh& mesh, std::size_t t) {
  const auto& tri = mesh.triangles[t];
  const Eigen::Vector3d a = Vertex(mesh, tri[0]);
  return 0.5 * (Vertex(mesh, tri[1]) - a).cross(Vertex(mesh, tri[2]) - a).norm();
}

Eigen::Vector3d TriangleNormal(const TriangleMesh& mesh, std::size_t t) {
  const auto& tri = mesh.triangles[t];
  const Eigen::Vector3d a = Vertex(mesh, tri[0]);
  const Eigen::Vector3d n = (Vertex(mesh, tri[1]) - a).cross(Vertex(mesh, tri[2]) - a);
  const double length = n.norm();
  return length > 0.0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
}

double SurfaceArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) area += TriangleArea(mesh, t);
  return area;
}

double SignedVolume(const TriangleMesh& mesh) {
  const Eigen::Vector3d r = ReferencePoint(mesh);
  double six_volume = 0.0;
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3d a = Vertex(mesh, tri[0]) - r;
    const Eigen::Vector3d b = Vertex(mesh, tri[1]) - r;
    const Eigen::Vector3d c = Vertex(mesh, tri[2]) - r;
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

Eigen::Vector3d SolidCentroid(const TriangleMesh& mesh) {
  const Eigen::Vector3d r = ReferencePoint(mesh);
  double six_volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // sum of 6 V_i * (a + b + c) (relative to r)
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3d a = Vertex(mesh, tri[0]) - r;
    const Eigen::Vector3d b = Vertex(mesh, tri[1]) - r;
    const Eigen::Vector3d c = Vertex(mesh, tri[2]) - r;
    const double v6 = a.dot(b.cross(c));
    six_volume += v6;
    moment += v6 * (a + b + c);
  }
  if (!(std::abs(six_volume) > 0.0)) {
    throw DegenerateInputError(fmt::format(
        "SolidCentroid: mesh of {} triangles encloses zero volume; expected a closed mesh", mesh.triangles.size()));
  }
  // Each tetrahedron (r, a, b, c) has its centroid at r + (a + b + c) / 4.
  return r + moment / (4.0 * six_volume);
}

Eigen::Vector3d SurfaceCentroid(const TriangleMesh& mesh) {
  double area = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const double a = TriangleArea(mesh, t);
    area += a;
    moment += a * (Vertex(mesh, tri[0]) + Vertex(mesh, tri[1]) + Vertex(mesh, tri[2])) / 3.0;
  }
  if (!(area > 0.0)) {
    throw DegenerateInputError(
        fmt::format("SurfaceCentroid: mesh of {} triangles has zero area", mesh.triangles.size()));
  }
  return moment / area;
}

Eigen::AlignedBox3d BoundingBox(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;  // empty
  for (Eigen::Index i = 0; i < mesh.vertices.cols(); ++i) box.extend(Eigen::Vector3d(mesh.vertices.col(i)));
  return box;
}

TriangleMesh MakeBoxMesh(const Eigen::AlignedBox3d& box) {
  const Eigen::Vector3d lo = box.min(), hi = box.max();
  if (!lo.allFinite() || !hi.allFinite() || (lo.array() > hi.array()).any()) {
    throw InvalidArgumentError(fmt::format("MakeBoxMesh: box from ({}, {}, {}) to ({}, {}, {}) m: expected finite "
                                           "corners with min <= max",
                                           lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()));
  }
  TriangleMesh mesh;
  mesh.vertices.resize(3, 8);
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.col(i) = Eigen::Vector3d((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  }
  // Faces −x, +x, −y, +y, −z, +z as quads (a, b, c, d) counter-clockwise from outside.
  constexpr int kQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : kQuads) {
    mesh.triangles.push_back({q[0], q[1], q[2]});
    mesh.triangles.push_back({q[0], q[2], q[3]});
  }
  return mesh;
}

TriangleMesh TransformMesh(const Eigen::Isometry3d& X_AB, const TriangleMesh& mesh_B) {
  TriangleMesh mesh_A;
  mesh_A.vertices = (X_AB.linear() * mesh_B.vertices).colwise() + X_AB.translation();
  mesh_A.triangles = mesh_B.triangles;
  return mesh_A;
}

MeshEdgeReport AnalyzeEdges(const TriangleMesh& mesh) {
  struct Uses {
    int forward = 0;   // directed low -> high index
    int backward = 0;  // directed high -> low index
  };
  std::unordered_map<std::uint64_t, Uses> edges;
  edges.reserve(mesh.triangles.size() * 2);
  MeshEdgeReport report;
  for (const auto& tri : mesh.triangles) {
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
      ++report.degenerate_triangles;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int from = tri[static_cast<std::size_t>(k)];
      const int to = tri[static_cast<std::size_t>((k + 1) % 3)];
      const auto low = static_cast<std::uint32_t>(std::min(from, to));
      const auto high = static_cast<std::uint32_t>(std::max(from, to));
      Uses& uses = edges[(static_cast<std::uint64_t>(low) << 32) | high];
      (from < to ? uses.forward : uses.backward) += 1;
    }
  }
  report.edges = edges.size();
  for (const auto& [key, uses] : edges) {
    const int total = uses.forward + uses.backward;
    if (total == 1) {
      ++report.boundary_edges;
    } else if (total > 2) {
      ++report.non_manifold_edges;
    } else if (uses.forward != 1) {
      ++report.misoriented_edges;
    }
  }
  return report;
}

TriangleMesh FlipTriangles(TriangleMesh mesh) {
  for (auto& tri : mesh.triangles) std::swap(tri[1], tri[2]);
  return mesh;
}

ClosedSolid RequireClosedSolid(const TriangleMesh& mesh, const std::string& what) {
  CheckMesh(mesh, what);
  ClosedSolid out;
  out.mesh.vertices = mesh.vertices;
  out.mesh.triangles.reserve(mesh.triangles.size());
  for (const auto& tri : mesh.triangles) {
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
      ++out.removed_degenerate_triangles;
    } else {
      out.mesh.triangles.push_back(tri);
    }
  }
  if (out.mesh.triangles.size() < 4) {
    throw DegenerateInputError(fmt::format("{}: {} triangles; a closed surface needs at least 4", what,
                                           out.mesh.triangles.size()));
  }
  const MeshEdgeReport edges = AnalyzeEdges(out.mesh);
  if (edges.boundary_edges > 0 || edges.non_manifold_edges > 0) {
    throw DegenerateInputError(fmt::format(
        "{}: not a closed, edge-manifold mesh: {} of {} edges are bad ({} on the boundary, used by one triangle; "
        "{} used by three or more); every edge must be shared by exactly two triangles",
        what, edges.boundary_edges + edges.non_manifold_edges, edges.edges, edges.boundary_edges,
        edges.non_manifold_edges));
  }
  if (edges.misoriented_edges > 0) {
    throw DegenerateInputError(fmt::format(
        "{}: triangles are not consistently oriented: {} of {} edges are used twice in the same direction; every "
        "edge must be used once in each direction",
        what, edges.misoriented_edges, edges.edges));
  }
  const Eigen::AlignedBox3d box = BoundingBox(out.mesh);
  const double extent = box.sizes().maxCoeff();
  const double volume = SignedVolume(out.mesh);
  if (!(std::abs(volume) >= kMinRelativeSolidVolume * extent * extent * extent && extent > 0.0)) {
    throw DegenerateInputError(fmt::format(
        "{}: encloses no volume ({:.3g} m^3 for a largest extent of {:.3g} m; need at least {:g} x extent^3)", what,
        volume, extent, kMinRelativeSolidVolume));
  }
  if (volume < 0.0) {
    out.mesh = FlipTriangles(std::move(out.mesh));
    out.flipped = true;
  }
  return out;
}

Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) {
  const auto closest_on_segment = [&p](const Eigen::Vector3d& s, const Eigen::Vector3d& e) -> Eigen::Vector3d {
    const Eigen::Vector3d d = e - s;
    const double length_sq = d.squaredNorm();
    if (length_sq == 0.0) return s;
    const double t = std::clamp((p - s).dot(d) / length_sq, 0.0, 1.0);
    return s + t * d;
  };
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  if (ab.cross(ac).squaredNorm() == 0.0) {
    // Degenerate (collinear or coincident): the nearest of the three edges.
    const Eigen::Vector3d candidates[] = {closest_on_segment(a, b), closest_on_segment(b, c), closest_on_segment(c, a)};
    return *std::min_element(std::begin(candidates), std::end(candidates),
                             [&p](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
                               return (u - p).squaredNorm() < (v - p).squaredNorm();
                             });
  }
  // Voronoi-region walk (Ericson, Real-Time Collision Detection, §5.1.5).
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

double DistanceToMesh(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& tri : mesh.triangles) {
    const Eigen::Vector3d q =
        ClosestPointOnTriangle(p, Vertex(mesh, tri[0]), Vertex(mesh, tri[1]), Vertex(mesh, tri[2]));
    best = std::min(best, (q - p).squaredNorm());
  }
  return std::sqrt(best);
}

}  // namespace grasp

#include "grasp/sim/sim_object.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include <utility>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "grasp/core/error.hpp"

namespace grasp {
namespace {

// A triangle lies on the convex hull of the pieces when no vertex is more than
// this outside its plane (scan noise in YCB pieces is below it). [m]
constexpr double kSupportPlaneTol = 1e-4;
// Triangles smaller than this give no reliable normal. [m²]
constexpr double kMinSupportArea = 1e-8;
// Two support normals closer than this are one. [rad-ish, 1 - cos]
constexpr double kSameNormalTol = 1e-9;

// A k-d tree over points with an axis-aligned box per node. AnyAbove(n, t)
// answers "is n·p > t for some point p?" by pruning every node whose box lies
// wholly at or below the plane (max over a box of n·p = n·centre + Σ|n_i|·half_i),
// visiting the child with the higher bound first: near-logarithmic per query
// for points on or inside a convex surface.
class PointTree {
 public:
  explicit PointTree(const std::vector<const TriangleMesh*>& meshes) {
    for (const TriangleMesh* m : meshes) {
      for (Eigen::Index i = 0; i < m->vertices.cols(); ++i) points_.emplace_back(m->vertices.col(i));
    }
    if (!points_.empty()) Build(0, static_cast<int>(points_.size()));
  }

  bool AnyAbove(const Eigen::Vector3d& n, double threshold) const {
    if (nodes_.empty()) return false;
    const Eigen::Vector3d abs_n = n.cwiseAbs();
    // The bound is rounded; never prune a node unless it is clearly below. [m]
    const double margin = 1e-9;
    auto bound = [&](const Node& node) { return n.dot(node.centre) + abs_n.dot(node.half); };
    std::vector<int> stack{0};
    while (!stack.empty()) {
      const Node& node = nodes_[static_cast<std::size_t>(stack.back())];
      stack.pop_back();
      if (bound(node) < threshold - margin) continue;
      if (node.left < 0) {
        for (int i = node.begin; i < node.end; ++i) {
          if (n.dot(points_[static_cast<std::size_t>(i)]) > threshold) return true;
        }
        continue;
      }
      const Node& left = nodes_[static_cast<std::size_t>(node.left)];
      const Node& right = nodes_[static_cast<std::size_t>(node.right)];
      // Push the lower bound first so that the higher one is searched first.
      if (bound(left) > bound(right)) {
        stack.push_back(node.right);
        stack.push_back(node.left);
      } else {
        stack.push_back(node.left);
        stack.push_back(node.right);
      }
    }
    return false;
  }

 private:
  struct Node {
    Eigen::Vector3d centre, half;
    int begin = 0, end = 0;
    int left = -1, right = -1;
  };
  static constexpr int kLeafSize = 16;

  int Build(int begin, int end) {
    Eigen::Vector3d lo = points_[static_cast<std::size_t>(begin)], hi = lo;
    for (int i = begin + 1; i < end; ++i) {
      lo = lo.cwiseMin(points_[static_cast<std::size_t>(i)]);
      hi = hi.cwiseMax(points_[static_cast<std::size_t>(i)]);
    }
    const int index = static_cast<int>(nodes_.size());
    nodes_.push_back({0.5 * (lo + hi), 0.5 * (hi - lo), begin, end, -1, -1});
    if (end - begin <= kLeafSize) return index;
    Eigen::Index axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int mid = begin + (end - begin) / 2;
    std::nth_element(points_.begin() + begin, points_.begin() + mid, points_.begin() + end,
                     [axis](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a[axis] < b[axis]; });
    const int left = Build(begin, mid);
    const int right = Build(mid, end);
    nodes_[static_cast<std::size_t>(index)].left = left;
    nodes_[static_cast<std::size_t>(index)].right = right;
    return index;
  }

  std::vector<Eigen::Vector3d> points_;
  std::vector<Node> nodes_;
};

// The distinct unit normals seen so far, in order of first appearance, with a
// hash grid of cell kCell over their coordinates: two normals within
// kSameNormalTol (1 − m·n < 1e-9, i.e. |m − n| < 4.5e-5) lie in the same or
// neighbouring cells.
class NormalSet {
 public:
  bool Contains(const Eigen::Vector3d& n) const {
    const std::array<long long, 3> c = Cell(n);
    for (long long dx = -1; dx <= 1; ++dx) {
      for (long long dy = -1; dy <= 1; ++dy) {
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(Key({c[0] + dx, c[1] + dy, c[2] + dz}));
          if (it == cells_.end()) continue;
          for (const std::size_t k : it->second) {
            if (1.0 - normals_[k].dot(n) < kSameNormalTol) return true;
          }
        }
      }
    }
    return false;
  }
  void Add(const Eigen::Vector3d& n) {
    cells_[Key(Cell(n))].push_back(normals_.size());
    normals_.push_back(n);
  }
  std::vector<Eigen::Vector3d> Take() { return std::move(normals_); }

 private:
  static constexpr double kCell = 1e-4;
  static std::array<long long, 3> Cell(const Eigen::Vector3d& n) {
    return {static_cast<long long>(std::floor(n.x() / kCell)), static_cast<long long>(std::floor(n.y() / kCell)),
            static_cast<long long>(std::floor(n.z() / kCell))};
  }
  static std::uint64_t Key(const std::array<long long, 3>& c) {
    // |n_i| <= 1, so a cell index is within ±10001: 16 bits each suffice.
    auto part = [](long long v) { return static_cast<std::uint64_t>(v + 32768) & 0xffffu; };
    return (part(c[0]) << 32) | (part(c[1]) << 16) | part(c[2]);
  }
  std::vector<Eigen::Vector3d> normals_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

// The outward normals of the triangles whose plane has every vertex of every
// piece on its inner side (within kSupportPlaneTol), first occurrences only.
// Same result as testing every triangle against every vertex, in
// O((T + V) log V) for convex-ish objects instead of O(T × V).
std::vector<Eigen::Vector3d> SupportNormals(const std::vector<TriangleMesh>& pieces) {
  std::vector<const TriangleMesh*> meshes;
  for (const auto& p : pieces) meshes.push_back(&p);
  const PointTree tree(meshes);
  NormalSet normals;
  for (const auto& piece : pieces) {
    for (std::size_t t = 0; t < piece.num_triangles(); ++t) {
      if (TriangleArea(piece, t) < kMinSupportArea) continue;
      const Eigen::Vector3d n = TriangleNormal(piece, t);
      if (normals.Contains(n)) continue;  // known: the plane test could add nothing
      const double offset = n.dot(piece.vertices.col(piece.triangles[t][0]));
      if (tree.AnyAbove(n, offset + kSupportPlaneTol)) continue;
      normals.Add(n);
    }
  }
  return normals.Take();
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(fmt::format("{}: cannot open", path.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Mass of `name` in a flat JSON object {"name": number, ...}.
double ReadYcbMass(const std::filesystem::path& path, const std::string& name) {
  const std::string text = ReadText(path);
  const std::string key = "\"" + name + "\"";
  const std::size_t at = text.find(key);
  if (at == std::string::npos) throw FileError(fmt::format("{}: no entry \"{}\"", path.string(), name));
  const std::size_t colon = text.find(':', at + key.size());
  if (colon == std::string::npos) throw FileError(fmt::format("{}: entry \"{}\" has no value", path.string(), name));
  try {
    std::size_t used = 0;
    const double mass = std::stod(text.substr(colon + 1), &used);
    if (used == 0) throw std::invalid_argument("empty");
    return mass;
  } catch (const std::exception&) {
    throw FileError(fmt::format("{}: entry \"{}\" is not a number", path.string(), name));
  }
}

// The pos="x y z" of the first collision geom of an MJCF body file.
Eigen::Vector3d ReadYcbGeomOffset(const std::filesystem::path& path) {
  const std::string text = ReadText(path);
  const std::size_t geom = text.find("_collision_geom_0");
  if (geom == std::string::npos) throw FileError(fmt::format("{}: no collision geom", path.string()));
  const std::size_t end = text.find('>', geom);
  const std::size_t pos = text.find(" pos=\"", geom);
  if (pos == std::string::npos || pos > end) return Eigen::Vector3d::Zero();
  std::istringstream in(text.substr(pos + 6));
  Eigen::Vector3d p;
  if (!(in >> p.x() >> p.y() >> p.z())) {
    throw FileError(fmt::format("{}: collision geom pos is not three numbers", path.string()));
  }
  return p;
}

}  // namespace

namespace {

// Checks what the simulator needs of an object before anything is computed
// from it (sim_object.hpp, "Valid objects"); `label` starts every message.
void ValidateObjectInput(const std::string& label, const TriangleMesh& visual_mesh_O,
                         const std::vector<TriangleMesh>& pieces, double mass_kg) {
  if (!(std::isfinite(mass_kg) && mass_kg >= kMinSimObjectMassKg && mass_kg <= kMaxSimObjectMassKg)) {
    throw InvalidArgumentError(fmt::format("{}: mass_kg = {}; must be in [{}, {}] kg", label, mass_kg,
                                           kMinSimObjectMassKg, kMaxSimObjectMassKg));
  }
  if (pieces.empty()) throw InvalidArgumentError(fmt::format("{}: no collision pieces", label));
  CheckMesh(visual_mesh_O, label + ": visual mesh");
  Eigen::AlignedBox3d box;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const std::string what = fmt::format("{}: collision piece {}", label, k);
    CheckMesh(pieces[k], what);
    if (pieces[k].empty()) throw InvalidArgumentError(fmt::format("{} has no triangles", what));
    box.extend(BoundingBox(pieces[k]));
  }
  const double extent = box.sizes().maxCoeff();
  if (!(extent >= kMinSimObjectExtentM && extent <= kMaxSimObjectExtentM)) {
    throw InvalidArgumentError(fmt::format(
        "{}: largest bounding-box extent {:.4g} m; must be in [{}, {}] m (the object's size, in metres)", label,
        extent, kMinSimObjectExtentM, kMaxSimObjectExtentM));
  }
  const double reach = std::max(box.min().cwiseAbs().maxCoeff(), box.max().cwiseAbs().maxCoeff());
  if (!(reach <= kMaxSimObjectReachM)) {
    throw InvalidArgumentError(fmt::format(
        "{}: the geometry reaches {:.4g} m from the object frame's origin; must be within {} m", label, reach,
        kMaxSimObjectReachM));
  }
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const double volume = SignedVolume(pieces[k]);
    const double piece_extent = BoundingBox(pieces[k]).sizes().maxCoeff();
    if (!(volume >= kMinSimPieceVolumeM3)) {
      throw InvalidArgumentError(fmt::format(
          "{}: collision piece {} encloses {:.3g} m^3 (largest extent {:.3g} m); each piece must be a closed, "
          "outward mesh of at least {} m^3",
          label, k, volume, piece_extent, kMinSimPieceVolumeM3));
    }
  }
}

// The principal moments must be positive and not too unequal: MuJoCo needs a
// positive definite inertia, and a needle (smallest moment below 1e-6 of the
// largest) has no stable rotation about its axis at 1 ms steps.
void ValidateInertia(const std::string& label, const MassProperties& mass) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(mass.I_Cm_O, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d moments = solver.eigenvalues();  // ascending
  if (!(moments.allFinite() && moments[0] > 0.0 && moments[0] >= kMinSimInertiaRatio * moments[2])) {
    throw InvalidArgumentError(fmt::format(
        "{}: principal moments of inertia {:.3g}, {:.3g}, {:.3g} kg m^2; the smallest must be positive and at "
        "least {} of the largest (the object is too thin for the simulator)",
        label, moments[0], moments[1], moments[2], kMinSimInertiaRatio));
  }
}

SimObject BuildSimObject(const std::string& label, std::string name, TriangleMesh visual_mesh_O,
                         std::vector<TriangleMesh> collision_pieces_O, double mass_kg) {
  ValidateObjectInput(label, visual_mesh_O, collision_pieces_O, mass_kg);
  SimObject out;
  out.name = std::move(name);
  try {
    out.mass = ComputeMassProperties(collision_pieces_O, mass_kg);
  } catch (const InvalidArgumentError& e) {
    throw InvalidArgumentError(fmt::format("{}: {}", label, e.what()));
  }
  ValidateInertia(label, out.mass);
  out.support_normals_O = SupportNormals(collision_pieces_O);
  out.visual_mesh_O = std::move(visual_mesh_O);
  out.collision_pieces_O = std::move(collision_pieces_O);
  return out;
}

}  // namespace

SimObject MakeSimObject(std::string name, TriangleMesh visual_mesh_O, std::vector<TriangleMesh> collision_pieces_O,
                        double mass_kg) {
  const std::string label = fmt::format("object '{}'", name);
  return BuildSimObject(label, std::move(name), std::move(visual_mesh_O), std::move(collision_pieces_O), mass_kg);
}

SimObject MakeSimThesisObject(ThesisObject object) {
  ObjectModel model = MakeThesisObject(object);
  return MakeSimObject(model.name, std::move(model.mesh), std::move(model.convex_pieces), model.mass_kg);
}

SimObject LoadSimObjectFromMesh(const std::filesystem::path& mesh_path, double mass_kg,
                                const std::vector<std::filesystem::path>& piece_paths) {
  // The mesh is the object's surface: closed and oriented (docs/formats.md,
  // "Meshes for the simulator and the renderer"), turned outward if inside out.
  std::vector<std::string> notes;
  auto solid = [&notes](const std::filesystem::path& path) {
    ClosedSolid s = RequireClosedSolid(ReadMesh(path), path.string());
    if (s.flipped) {
      notes.push_back(fmt::format("{}: the triangles faced inward; all {} were reversed", path.string(),
                                  s.mesh.num_triangles()));
    }
    if (s.removed_degenerate_triangles > 0) {
      notes.push_back(fmt::format("{}: {} triangles with a repeated vertex were removed", path.string(),
                                  s.removed_degenerate_triangles));
    }
    return std::move(s.mesh);
  };
  TriangleMesh mesh = solid(mesh_path);
  std::vector<TriangleMesh> pieces;
  for (const auto& p : piece_paths) pieces.push_back(solid(p));
  if (pieces.empty()) pieces.push_back(mesh);
  SimObject out = BuildSimObject(mesh_path.string(), mesh_path.stem().string(), std::move(mesh), std::move(pieces),
                                 mass_kg);
  out.notes = std::move(notes);
  return out;
}

SimObject LoadYcbObject(const std::filesystem::path& ycb_dir, const std::string& name) {
  const double mass = ReadYcbMass(ycb_dir / "masses.json", name);
  const Eigen::Vector3d p_OM = ReadYcbGeomOffset(ycb_dir / (name + ".xml"));
  Eigen::Isometry3d X_OM = Eigen::Isometry3d::Identity();
  X_OM.translation() = p_OM;
  std::vector<TriangleMesh> pieces;
  for (int i = 0;; ++i) {
    const std::filesystem::path piece = ycb_dir / name / fmt::format("textured_coacd_{}.stl", i);
    if (!std::filesystem::exists(piece)) break;
    pieces.push_back(TransformMesh(X_OM, ReadMesh(piece)));
  }
  if (pieces.empty()) {
    throw FileError(fmt::format("{}: no textured_coacd_0.stl", (ycb_dir / name).string()));
  }
  TriangleMesh visual = TransformMesh(X_OM, ReadMesh(ycb_dir / name / "textured.obj"));
  return MakeSimObject(name, std::move(visual), std::move(pieces), mass);
}

}  // namespace grasp

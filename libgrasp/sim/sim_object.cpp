#include "grasp/sim/sim_object.hpp"

#include <cctype>
#include <fstream>
#include <sstream>
#include <utility>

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

std::vector<Eigen::Vector3d> SupportNormals(const std::vector<TriangleMesh>& pieces) {
  std::size_t total = 0;
  for (const auto& p : pieces) total += p.num_vertices();
  Eigen::Matrix3Xd all(3, static_cast<Eigen::Index>(total));
  Eigen::Index col = 0;
  for (const auto& p : pieces) {
    all.middleCols(col, p.vertices.cols()) = p.vertices;
    col += p.vertices.cols();
  }
  std::vector<Eigen::Vector3d> normals;
  for (const auto& piece : pieces) {
    for (std::size_t t = 0; t < piece.num_triangles(); ++t) {
      if (TriangleArea(piece, t) < kMinSupportArea) continue;
      const Eigen::Vector3d n = TriangleNormal(piece, t);
      const double offset = n.dot(piece.vertices.col(piece.triangles[t][0]));
      if ((n.transpose() * all).maxCoeff() - offset > kSupportPlaneTol) continue;
      bool known = false;
      for (const auto& m : normals) {
        if (1.0 - m.dot(n) < kSameNormalTol) {
          known = true;
          break;
        }
      }
      if (!known) normals.push_back(n);
    }
  }
  return normals;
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

SimObject MakeSimObject(std::string name, TriangleMesh visual_mesh_O, std::vector<TriangleMesh> collision_pieces_O,
                        double mass_kg) {
  SimObject out;
  out.name = std::move(name);
  out.mass = ComputeMassProperties(collision_pieces_O, mass_kg);
  out.support_normals_O = SupportNormals(collision_pieces_O);
  out.visual_mesh_O = std::move(visual_mesh_O);
  out.collision_pieces_O = std::move(collision_pieces_O);
  return out;
}

SimObject MakeSimThesisObject(ThesisObject object) {
  ObjectModel model = MakeThesisObject(object);
  return MakeSimObject(model.name, std::move(model.mesh), std::move(model.convex_pieces), model.mass_kg);
}

SimObject LoadSimObjectFromMesh(const std::filesystem::path& mesh_path, double mass_kg,
                                const std::vector<std::filesystem::path>& piece_paths) {
  TriangleMesh mesh = ReadMesh(mesh_path);
  std::vector<TriangleMesh> pieces;
  for (const auto& p : piece_paths) pieces.push_back(ReadMesh(p));
  if (pieces.empty()) pieces.push_back(mesh);
  return MakeSimObject(mesh_path.stem().string(), std::move(mesh), std::move(pieces), mass_kg);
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

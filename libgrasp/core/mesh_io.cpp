// ReadMesh / WriteMesh of grasp/core/mesh.hpp: OBJ, STL (binary and ascii), PLY.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string_view>
#include <unordered_map>

#include "grasp/core/error.hpp"
#include "grasp/core/mesh.hpp"
#include "io_util.hpp"
#include "ply_format.hpp"

namespace grasp {
namespace {

using internal::FormatDouble;
using internal::LineCursor;
using internal::ParseDouble;
using internal::ParseInt64;
using internal::Quote;
using internal::SplitTokens;
using internal::Trim;

// Vertex and triangle counts above this are rejected: indices are int.
constexpr std::int64_t kMaxMeshItems = std::numeric_limits<int>::max();

// ---------------------------------------------------------------- OBJ

TriangleMesh ReadObj(const std::string& path, std::string_view bytes) {
  std::vector<double> coordinates;
  TriangleMesh mesh;
  LineCursor cursor(bytes);
  std::string_view line;
  std::vector<int> polygon;
  while (cursor.Next(line)) {
    const int n = cursor.line_number();
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    const auto tokens = SplitTokens(line);
    if (tokens.empty()) continue;
    if (tokens[0] == "v") {
      if (tokens.size() < 4) {
        throw FileError(
            fmt::format("{}: line {}: vertex has {} coordinates; expected 'v x y z'", path, n, tokens.size() - 1));
      }
      for (std::size_t k = 1; k <= 3; ++k) {
        double value = 0.0;
        if (!ParseDouble(tokens[k], value)) {
          throw FileError(fmt::format("{}: line {}: vertex coordinate {} is not a number", path, n, Quote(tokens[k])));
        }
        if (!std::isfinite(value)) {
          throw FileError(fmt::format("{}: line {}: vertex coordinate {}; expected a finite number", path, n, value));
        }
        coordinates.push_back(value);
      }
      if (static_cast<std::int64_t>(coordinates.size() / 3) > kMaxMeshItems) {
        throw FileError(fmt::format("{}: line {}: more than {} vertices", path, n, kMaxMeshItems));
      }
    } else if (tokens[0] == "f") {
      if (tokens.size() < 4) {
        throw FileError(
            fmt::format("{}: line {}: face has {} vertices; expected at least 3", path, n, tokens.size() - 1));
      }
      const auto vertex_count = static_cast<std::int64_t>(coordinates.size() / 3);
      polygon.clear();
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        // "v", "v/vt", "v//vn" or "v/vt/vn": only the position index matters here.
        const std::string_view reference = tokens[k].substr(0, tokens[k].find('/'));
        std::int64_t index = 0;
        if (!ParseInt64(reference, index) || index == 0) {
          throw FileError(
              fmt::format("{}: line {}: face vertex {} is not a non-zero integer index", path, n, Quote(tokens[k])));
        }
        const std::int64_t resolved = index > 0 ? index - 1 : vertex_count + index;  // -1 is the last vertex so far
        if (resolved < 0 || resolved >= vertex_count) {
          throw FileError(
              fmt::format("{}: line {}: face vertex index {} is out of range; {} vertices are defined "
                          "above this line",
                          path, n, index, vertex_count));
        }
        polygon.push_back(static_cast<int>(resolved));
      }
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
        mesh.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
    }
    // vt, vn, vp, g, o, s, l, p, usemtl, mtllib, ...: not geometry of the triangle mesh.
  }
  if (mesh.triangles.empty()) {
    throw FileError(fmt::format("{}: OBJ has no faces ('f' lines); expected a triangle mesh", path));
  }
  mesh.vertices =
      Eigen::Map<const Eigen::Matrix3Xd>(coordinates.data(), 3, static_cast<Eigen::Index>(coordinates.size() / 3));
  return mesh;
}

std::string FormatObj(const TriangleMesh& mesh) {
  std::string out = fmt::format("# libgrasp triangle mesh: {} vertices, {} triangles, metres\n", mesh.vertices.cols(),
                                mesh.triangles.size());
  for (Eigen::Index i = 0; i < mesh.vertices.cols(); ++i) {
    out += "v " + FormatDouble(mesh.vertices(0, i)) + ' ' + FormatDouble(mesh.vertices(1, i)) + ' ' +
           FormatDouble(mesh.vertices(2, i)) + '\n';
  }
  for (const auto& t : mesh.triangles) out += fmt::format("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
  return out;
}

// ---------------------------------------------------------------- STL

// Merges vertices with bit-identical coordinates, which is how STL's
// triangle soup shares corners.
class VertexWelder {
 public:
  int Add(const Eigen::Vector3d& p) {
    Key key{};
    for (int k = 0; k < 3; ++k) {
      const double v = p[k] + 0.0;  // -0.0 and +0.0 are the same corner
      std::memcpy(&key[static_cast<std::size_t>(k)], &v, sizeof(double));
    }
    const auto [it, inserted] = index_.try_emplace(key, static_cast<int>(coordinates_.size() / 3));
    if (inserted) coordinates_.insert(coordinates_.end(), {p.x() + 0.0, p.y() + 0.0, p.z() + 0.0});
    return it->second;
  }
  Eigen::Matrix3Xd Vertices() const {
    return Eigen::Map<const Eigen::Matrix3Xd>(coordinates_.data(), 3,
                                              static_cast<Eigen::Index>(coordinates_.size() / 3));
  }

 private:
  using Key = std::array<std::uint64_t, 3>;
  struct KeyHash {
    std::size_t operator()(const Key& key) const {
      std::uint64_t h = 1469598103934665603ull;
      for (const std::uint64_t word : key) h = (h ^ word) * 1099511628211ull;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  std::unordered_map<Key, int, KeyHash> index_;
  std::vector<double> coordinates_;
};

constexpr std::size_t kStlHeaderBytes = 84;  // 80-byte header + uint32 triangle count
constexpr std::size_t kStlFacetBytes = 50;   // normal, 3 vertices (12 float32), uint16 attribute

TriangleMesh ReadBinaryStl(const std::string& path, std::string_view bytes, std::uint32_t count) {
  VertexWelder welder;
  TriangleMesh mesh;
  mesh.triangles.reserve(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* facet = bytes.data() + kStlHeaderBytes + static_cast<std::size_t>(t) * kStlFacetBytes;
    std::array<int, 3> triangle{};
    for (int v = 0; v < 3; ++v) {
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) {
        p[k] = internal::LoadScalar<float>(facet + 12 + 12 * v + 4 * k, false);
      }
      if (!p.allFinite()) {
        throw FileError(fmt::format("{}: binary STL triangle {} vertex {} is ({}, {}, {}); expected finite numbers",
                                    path, t, v, p.x(), p.y(), p.z()));
      }
      triangle[static_cast<std::size_t>(v)] = welder.Add(p);
    }
    mesh.triangles.push_back(triangle);
  }
  mesh.vertices = welder.Vertices();
  return mesh;
}

TriangleMesh ReadAsciiStl(const std::string& path, std::string_view bytes) {
  VertexWelder welder;
  TriangleMesh mesh;
  LineCursor cursor(bytes);
  std::string_view line;
  enum class State { kOutside, kInSolid, kInFacet, kInLoop, kLoopDone };
  State state = State::kOutside;
  std::array<int, 3> triangle{};
  int vertices_in_loop = 0;
  const auto unexpected = [&](std::string_view token, const char* expected) {
    return FileError(fmt::format("{}: line {}: unexpected {} in ascii STL; expected {}", path, cursor.line_number(),
                                 Quote(token), expected));
  };
  while (cursor.Next(line)) {
    const auto tokens = SplitTokens(Trim(line));
    if (tokens.empty()) continue;
    const std::string_view keyword = tokens[0];
    switch (state) {
      case State::kOutside:
        if (keyword != "solid") throw unexpected(keyword, "'solid'");
        state = State::kInSolid;
        break;
      case State::kInSolid:
        if (keyword == "endsolid") {
          state = State::kOutside;
        } else if (keyword == "facet") {
          if (tokens.size() != 5 || tokens[1] != "normal") throw unexpected(keyword, "'facet normal nx ny nz'");
          vertices_in_loop = 0;
          state = State::kInFacet;
        } else {
          throw unexpected(keyword, "'facet' or 'endsolid'");
        }
        break;
      case State::kInFacet:
        if (keyword != "outer" || tokens.size() != 2 || tokens[1] != "loop") throw unexpected(keyword, "'outer loop'");
        state = State::kInLoop;
        break;
      case State::kInLoop:
        if (keyword == "vertex") {
          if (tokens.size() != 4) throw unexpected(keyword, "'vertex x y z'");
          if (vertices_in_loop == 3) {
            throw FileError(fmt::format("{}: line {}: facet has more than 3 vertices; expected triangles", path,
                                        cursor.line_number()));
          }
          Eigen::Vector3d p;
          for (int k = 0; k < 3; ++k) {
            if (!ParseDouble(tokens[static_cast<std::size_t>(k + 1)], p[k]) || !std::isfinite(p[k])) {
              throw FileError(fmt::format("{}: line {}: vertex coordinate {}; expected a finite number", path,
                                          cursor.line_number(), Quote(tokens[static_cast<std::size_t>(k + 1)])));
            }
          }
          triangle[static_cast<std::size_t>(vertices_in_loop++)] = welder.Add(p);
        } else if (keyword == "endloop") {
          if (vertices_in_loop != 3) {
            throw FileError(fmt::format("{}: line {}: facet has {} vertices; expected 3", path, cursor.line_number(),
                                        vertices_in_loop));
          }
          state = State::kLoopDone;
        } else {
          throw unexpected(keyword, "'vertex' or 'endloop'");
        }
        break;
      case State::kLoopDone:
        if (keyword != "endfacet") throw unexpected(keyword, "'endfacet'");
        mesh.triangles.push_back(triangle);
        if (static_cast<std::int64_t>(mesh.triangles.size()) > kMaxMeshItems) {
          throw FileError(fmt::format("{}: more than {} triangles", path, kMaxMeshItems));
        }
        state = State::kInSolid;
        break;
    }
  }
  if (state != State::kOutside) {
    throw FileError(
        fmt::format("{}: ascii STL ends after line {} without 'endsolid' (truncated?)", path, cursor.line_number()));
  }
  if (mesh.triangles.empty()) throw FileError(fmt::format("{}: STL has no triangles", path));
  mesh.vertices = welder.Vertices();
  return mesh;
}

TriangleMesh ReadStl(const std::string& path, std::string_view bytes) {
  // A binary STL's size is fixed by its triangle count; check that first,
  // since some binary files also begin with the word "solid".
  std::uint32_t count = 0;
  if (bytes.size() >= kStlHeaderBytes) {
    count = internal::LoadScalar<std::uint32_t>(bytes.data() + 80, false);
    if (bytes.size() == kStlHeaderBytes + static_cast<std::size_t>(count) * kStlFacetBytes) {
      if (count == 0) throw FileError(fmt::format("{}: binary STL has no triangles", path));
      return ReadBinaryStl(path, bytes, count);
    }
  }
  const std::string_view start = Trim(bytes.substr(0, std::min<std::size_t>(bytes.size(), 64)));
  if (start.substr(0, 5) == "solid") {
    // Text must be printable; a binary file with a "solid" header and a wrong size lands here too.
    const bool text = std::all_of(bytes.begin(), bytes.end(), [](char c) {
      const auto u = static_cast<unsigned char>(c);
      return u == '\n' || u == '\r' || u == '\t' || (u >= 0x20 && u < 0x7f);
    });
    if (text) return ReadAsciiStl(path, bytes);
  }
  if (bytes.size() < kStlHeaderBytes) {
    throw FileError(
        fmt::format("{}: {} bytes is too short for a binary STL (84-byte header) and the file does not "
                    "start with 'solid'",
                    path, bytes.size()));
  }
  throw FileError(
      fmt::format("{}: binary STL header declares {} triangles ({} bytes) but the file has {} bytes "
                  "(truncated or not an STL file)",
                  path, count, kStlHeaderBytes + static_cast<std::size_t>(count) * kStlFacetBytes, bytes.size()));
}

std::string FormatStl(const TriangleMesh& mesh, bool binary, const std::string& what) {
  if (binary) {
    // The header must not begin with "solid", or readers may take the file for ascii.
    std::string out = "libgrasp binary STL, metres";
    out.resize(80, ' ');
    if (mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max()) {
      throw InvalidArgumentError(fmt::format("{}: {} triangles do not fit a binary STL", what, mesh.triangles.size()));
    }
    internal::AppendScalar<std::uint32_t>(out, static_cast<std::uint32_t>(mesh.triangles.size()), false);
    out.reserve(out.size() + mesh.triangles.size() * kStlFacetBytes);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Eigen::Vector3d normal = TriangleNormal(mesh, t);
      for (int k = 0; k < 3; ++k) internal::AppendScalar<float>(out, static_cast<float>(normal[k]), false);
      for (const int v : mesh.triangles[t]) {
        for (int k = 0; k < 3; ++k) {
          internal::AppendScalar<float>(out, internal::NarrowToFloat(mesh.vertices(k, v), what), false);
        }
      }
      internal::AppendScalar<std::uint16_t>(out, 0, false);
    }
    return out;
  }
  std::string out = "solid libgrasp\n";
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3d normal = TriangleNormal(mesh, t);
    out += "  facet normal " + FormatDouble(normal.x()) + ' ' + FormatDouble(normal.y()) + ' ' +
           FormatDouble(normal.z()) + "\n    outer loop\n";
    for (const int v : mesh.triangles[t]) {
      out += "      vertex " + FormatDouble(mesh.vertices(0, v)) + ' ' + FormatDouble(mesh.vertices(1, v)) + ' ' +
             FormatDouble(mesh.vertices(2, v)) + '\n';
    }
    out += "    endloop\n  endfacet\n";
  }
  out += "endsolid libgrasp\n";
  return out;
}

}  // namespace

MeshFormat MeshFormatFromPath(const std::filesystem::path& path) {
  const std::string extension = internal::LowercaseExtension(path);
  if (extension == ".obj") return MeshFormat::kObj;
  if (extension == ".stl") return MeshFormat::kStl;
  if (extension == ".ply") return MeshFormat::kPly;
  throw FileError(
      fmt::format("{}: unknown mesh file extension {}; expected .obj, .stl or .ply", path.string(), Quote(extension)));
}

TriangleMesh ReadMesh(const std::filesystem::path& path) {
  const MeshFormat format = MeshFormatFromPath(path);
  const std::string name = path.string();
  FileReadLimits limits;
  limits.text = format == MeshFormat::kObj;  // STL may be binary; PLY's magic is checked by its reader
  if (format == MeshFormat::kPly) {
    limits.check_head = [&name](std::string_view head) {
      if (internal::Trim(internal::FirstLine(head)) != "ply") {
        throw FileError(fmt::format("{}: not a PLY file: the first line is not 'ply'", name));
      }
    };
  }
  const std::string bytes = internal::ReadFileBytes(path, "mesh", limits);
  switch (format) {
    case MeshFormat::kObj:
      return ReadObj(name, bytes);
    case MeshFormat::kStl:
      return ReadStl(name, bytes);
    case MeshFormat::kPly: {
      internal::PlyContents contents = internal::ParsePly(name, bytes, /*read_faces=*/true);
      if (contents.triangles.empty())
        throw FileError(fmt::format("{}: PLY has no faces; expected a triangle mesh", name));
      TriangleMesh mesh;
      mesh.vertices = std::move(contents.points);
      mesh.triangles = std::move(contents.triangles);
      return mesh;
    }
  }
  throw FileError(fmt::format("{}: unknown mesh format", name));
}

void WriteMesh(const std::filesystem::path& path, const TriangleMesh& mesh, const MeshWriteOptions& options) {
  const MeshFormat format = MeshFormatFromPath(path);
  const std::string what = path.string();
  if (mesh.triangles.empty()) {
    throw InvalidArgumentError(fmt::format("{}: mesh has no triangles; readers would reject the file", what));
  }
  CheckMesh(mesh, what);
  std::string bytes;
  switch (format) {
    case MeshFormat::kObj:
      bytes = FormatObj(mesh);
      break;
    case MeshFormat::kStl:
      bytes = FormatStl(mesh, options.binary, what);
      break;
    case MeshFormat::kPly: {
      internal::PlyWriteRequest request;
      request.encoding = options.binary ? internal::PlyEncoding::kBinaryLittleEndian : internal::PlyEncoding::kAscii;
      request.comments = {"libgrasp triangle mesh, metres"};
      bytes = internal::FormatPly(request, mesh.vertices, nullptr, &mesh.triangles, what);
      break;
    }
  }
  internal::WriteFileBytes(path, bytes, "mesh");
}

}  // namespace grasp

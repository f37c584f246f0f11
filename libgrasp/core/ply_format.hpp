#pragma once
// Private PLY reader and writer shared by the point-cloud and mesh I/O of
// grasp::core. Not installed; docs/formats.md describes what it accepts.
#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace grasp::internal {

class ByteStream;

struct PlyContents {
  /// x, y, z of the "vertex" element, one point per column.
  Eigen::Matrix3Xd points;
  /// nx, ny, nz when the vertex element has all three, else 0 columns.
  Eigen::Matrix3Xd normals;
  /// The "face" element's polygons fan-triangulated (only when faces were requested).
  std::vector<std::array<int, 3>> triangles;
};

/// Parses a whole PLY file held in `bytes`. `path` starts every error message
/// (FileError). With `read_faces` the file must have a "face" element with a
/// list property vertex_indices (or vertex_index) of integer type.
PlyContents ParsePly(const std::string& path, std::string_view bytes, bool read_faces);
/// The same, reading the file as it goes (io_util.hpp): the file is never held whole.
PlyContents ParsePly(const std::string& path, ByteStream& stream, bool read_faces);

enum class PlyEncoding { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyWriteRequest {
  PlyEncoding encoding = PlyEncoding::kAscii;
  /// float32 ("float") coordinates instead of float64 ("double").
  bool single_precision = false;
  /// Free-text "comment" header lines (no line breaks).
  std::vector<std::string> comments;
};

/// The bytes of a PLY file with a vertex element (x y z [nx ny nz]) and, when
/// `triangles` is non-null, a face element "property list uchar int
/// vertex_indices". `what` names the destination in argument errors.
std::string FormatPly(const PlyWriteRequest& request, const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd* normals,
                      const std::vector<std::array<int, 3>>* triangles, const std::string& what);

}  // namespace grasp::internal

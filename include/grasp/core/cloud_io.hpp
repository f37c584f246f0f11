#pragma once
// Reading and writing point clouds: PLY, PCD and XYZ text.
//
// Formats (chosen by file extension, case-insensitive):
//  - .ply  ascii, binary_little_endian (and binary_big_endian) with an element
//          "vertex" whose x/y/z are float or double; nx/ny/nz are read as
//          normals when present; other properties and elements are skipped.
//  - .pcd  as PCL writes them: DATA ascii or binary (not binary_compressed),
//          fields x y z of type F size 4 or 8, COUNT 1; other fields skipped.
//          Points whose x, y or z is NaN (PCL's "invalid" points of organised
//          clouds) are dropped; ReadPointCloudDetailed says how many.
//  - .xyz  text, one point per line "x y z" (further columns ignored),
//          '#' starts a comment, blank lines allowed.
// docs/formats.md lists exactly what each reader accepts and each writer
// produces. Units: whatever the file holds; libgrasp files are in metres.
// Every failure throws grasp::FileError whose message starts with the path and
// says what was expected ("cloud.ply: line 9: vertex 3 has 2 values; property
// 'z' is missing"). A NaN or infinite coordinate in PLY or XYZ is an error
// naming the vertex or line.
// Memory: a regular file is parsed as it is read, through a window of about
// 1 MiB, into the cloud's matrices sized once from the declared count (never
// more than the file could hold), so reading needs the cloud plus about 1 MiB,
// not the file's bytes as well; a pipe or device is read whole first.
//
//   grasp::PointCloud cloud = grasp::ReadPointCloud("scan.pcd");
//   grasp::WritePointCloud("scan.ply", cloud, {.binary = true});
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "grasp/core/point_cloud.hpp"

namespace grasp {

enum class CloudFormat { kPly, kPcd, kXyz };

/// Format from the extension; throws FileError for an unknown extension.
CloudFormat CloudFormatFromPath(const std::filesystem::path& path);

/// Reads a cloud; the format comes from the extension.
PointCloud ReadPointCloud(const std::filesystem::path& path);

struct CloudReadResult {
  PointCloud cloud;
  CloudFormat format = CloudFormat::kPly;
  /// Points the file declares (PLY vertex count, PCD POINTS, XYZ data lines).
  std::size_t declared_points = 0;
  /// PCD points dropped because x, y or z was NaN; always 0 for PLY and XYZ.
  std::size_t dropped_nan_points = 0;
};

/// ReadPointCloud with a report of what was read and dropped.
CloudReadResult ReadPointCloudDetailed(const std::filesystem::path& path);

struct CloudWriteOptions {
  /// Write binary (little-endian PLY, binary PCD) instead of ascii. XYZ is always text.
  bool binary = false;
  /// Write the normals when the cloud has them (PLY nx ny nz, PCD normal_x
  /// normal_y normal_z). XYZ never holds normals.
  bool write_normals = true;
  /// PLY and PCD: store float32 ("float", "F 4") instead of float64. Text then
  /// holds the shortest digits that read back as the same float. XYZ ignores it.
  bool single_precision = false;
  /// Binary PLY only: binary_big_endian instead of binary_little_endian.
  bool big_endian = false;
  /// Free-text lines for the header: PLY "comment" lines, PCD and XYZ '#'
  /// lines. Must not contain line breaks.
  std::vector<std::string> comments = {};
};

/// Writes a cloud; the format comes from the extension. Doubles are written
/// with full precision (17 significant digits in text, float64 in binary).
/// Throws DegenerateInputError for NaN/Inf coordinates, InvalidArgumentError
/// for a normals matrix whose size does not match, FileError if the file
/// cannot be written.
void WritePointCloud(const std::filesystem::path& path, const PointCloud& cloud, const CloudWriteOptions& options = {});

}  // namespace grasp

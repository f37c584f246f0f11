#pragma once
// Reading and writing point clouds: PLY, PCD and XYZ text.
//
// Formats (chosen by file extension, case-insensitive):
//  - .ply  ascii, binary_little_endian (and binary_big_endian) with an element
//          "vertex" whose x/y/z are float or double; nx/ny/nz are read as
//          normals when present; other properties and elements are skipped.
//  - .pcd  as PCL writes them: DATA ascii or binary (not binary_compressed),
//          fields x y z of type F size 4 or 8, COUNT 1; other fields skipped.
//  - .xyz  text, one point per line "x y z" (further columns ignored),
//          '#' starts a comment, blank lines allowed.
// Units: whatever the file holds; libgrasp files are in metres.
// Every failure throws grasp::FileError whose message starts with the path and
// says what was expected ("cloud.ply: line 9: vertex 3 has 2 values, expected 3").
#include <filesystem>
#include <string>

#include "grasp/core/point_cloud.hpp"

namespace grasp {

enum class CloudFormat { kPly, kPcd, kXyz };

/// Format from the extension; throws FileError for an unknown extension.
CloudFormat CloudFormatFromPath(const std::filesystem::path& path);

/// Reads a cloud; the format comes from the extension.
PointCloud ReadPointCloud(const std::filesystem::path& path);

struct CloudWriteOptions {
  /// Write binary (little-endian PLY, binary PCD) instead of ascii. XYZ is always text.
  bool binary = false;
  /// Write the normals when the cloud has them.
  bool write_normals = true;
};

/// Writes a cloud; the format comes from the extension. Doubles are written
/// with full precision (17 significant digits in text, float64 in binary).
void WritePointCloud(const std::filesystem::path& path, const PointCloud& cloud,
                     const CloudWriteOptions& options = {});

}  // namespace grasp

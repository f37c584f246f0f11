#include "grasp/core/cloud_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>

#include "grasp/core/error.hpp"
#include "io_util.hpp"
#include "ply_format.hpp"

namespace grasp {
namespace {

using internal::FormatDouble;
using internal::FormatFloat;
using internal::LineCursor;
using internal::ParseDouble;
using internal::ParseFloat;
using internal::ParseInt64;
using internal::Quote;
using internal::SplitTokens;
using internal::Trim;

// PCD point counts above this are rejected (Eigen columns and our indices are
// int-sized in practice; no real scan comes near it).
constexpr std::int64_t kMaxPcdPoints = std::numeric_limits<int>::max();

PointCloud ToCloud(std::vector<double>& coordinates, std::vector<double>& normals) {
  PointCloud cloud;
  const auto n = static_cast<Eigen::Index>(coordinates.size() / 3);
  cloud.points = Eigen::Map<const Eigen::Matrix3Xd>(coordinates.data(), 3, n);
  if (!normals.empty()) cloud.normals = Eigen::Map<const Eigen::Matrix3Xd>(normals.data(), 3, n);
  return cloud;
}

// ---------------------------------------------------------------- PLY

CloudReadResult ReadPly(const std::string& path, std::string_view bytes) {
  internal::PlyContents contents = internal::ParsePly(path, bytes, /*read_faces=*/false);
  CloudReadResult result;
  result.format = CloudFormat::kPly;
  result.cloud.points = std::move(contents.points);
  result.cloud.normals = std::move(contents.normals);
  result.declared_points = result.cloud.size();
  return result;
}

// ---------------------------------------------------------------- PCD

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
  std::size_t byte_offset = 0;   // within one binary point
  std::size_t token_offset = 0;  // within one ascii line
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::int64_t points = 0;
  bool binary = false;
  std::size_t point_bytes = 0;
  std::size_t point_tokens = 0;
  std::size_t body_offset = 0;
  int body_first_line = 0;
};

constexpr std::string_view kPcdKeywords[] = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                             "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};

PcdHeader ParsePcdHeader(const std::string& path, std::string_view bytes) {
  LineCursor cursor(bytes);
  std::string_view line;
  std::vector<std::string_view> fields, sizes, types, counts;
  std::optional<std::int64_t> width, height, points;
  std::optional<std::string_view> data;
  bool any_keyword = false;
  while (!data && cursor.Next(line)) {
    const int n = cursor.line_number();
    const std::string_view trimmed = Trim(line);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    auto tokens = SplitTokens(trimmed);
    const std::string_view keyword = tokens[0];
    if (std::find(std::begin(kPcdKeywords), std::end(kPcdKeywords), keyword) == std::end(kPcdKeywords)) {
      if (!any_keyword) {
        throw FileError(
            fmt::format("{}: line {}: not a PCD file: expected a header line such as 'VERSION 0.7' or "
                        "'FIELDS x y z', found {}",
                        path, n, Quote(trimmed)));
      }
      throw FileError(
          fmt::format("{}: line {}: unknown PCD header keyword {}; expected VERSION, FIELDS, SIZE, TYPE, "
                      "COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS or DATA",
                      path, n, Quote(keyword)));
    }
    any_keyword = true;
    tokens.erase(tokens.begin());
    if (keyword == "FIELDS") {
      fields = tokens;
    } else if (keyword == "SIZE") {
      sizes = tokens;
    } else if (keyword == "TYPE") {
      types = tokens;
    } else if (keyword == "COUNT") {
      counts = tokens;
    } else if (keyword == "WIDTH" || keyword == "HEIGHT" || keyword == "POINTS") {
      std::int64_t value = 0;
      if (tokens.size() != 1 || !ParseInt64(tokens[0], value) || value < 0 || value > kMaxPcdPoints) {
        throw FileError(fmt::format("{}: line {}: {} must be one integer from 0 to {}, found {}", path, n, keyword,
                                    kMaxPcdPoints, Quote(trimmed)));
      }
      (keyword == "WIDTH" ? width : keyword == "HEIGHT" ? height : points) = value;
    } else if (keyword == "VIEWPOINT") {
      double value = 0.0;
      if (tokens.size() != 7 ||
          !std::all_of(tokens.begin(), tokens.end(), [&](std::string_view t) { return ParseDouble(t, value); })) {
        throw FileError(fmt::format("{}: line {}: VIEWPOINT must be 7 numbers (tx ty tz qw qx qy qz), found {}", path,
                                    n, Quote(trimmed)));
      }
    } else if (keyword == "DATA") {
      if (tokens.size() != 1) {
        throw FileError(
            fmt::format("{}: line {}: expected 'DATA ascii' or 'DATA binary', found {}", path, n, Quote(trimmed)));
      }
      data = tokens[0];
    }
    // VERSION: any version PCL writes (0.5 ... 0.7) has this layout; the value is not needed.
  }
  if (!data) throw FileError(fmt::format("{}: PCD header has no DATA line", path));
  const int data_line = cursor.line_number();
  if (*data == "binary_compressed") {
    throw FileError(
        fmt::format("{}: line {}: DATA binary_compressed is not supported; expected DATA ascii or DATA "
                    "binary (convert with PCL's pcl_convert_pcd_ascii_binary <in> <out> 1)",
                    path, data_line));
  }
  if (*data != "ascii" && *data != "binary") {
    throw FileError(
        fmt::format("{}: line {}: unknown DATA kind {}; expected ascii or binary", path, data_line, Quote(*data)));
  }
  if (fields.empty()) throw FileError(fmt::format("{}: PCD header has no FIELDS line", path));
  if (sizes.empty()) throw FileError(fmt::format("{}: PCD header has no SIZE line", path));
  if (types.empty()) throw FileError(fmt::format("{}: PCD header has no TYPE line", path));
  if (!width) throw FileError(fmt::format("{}: PCD header has no WIDTH line", path));
  const std::size_t n_fields = fields.size();
  const auto check_length = [&](const std::vector<std::string_view>& list, const char* name) {
    if (list.size() != n_fields) {
      throw FileError(fmt::format("{}: {} has {} entries for {} FIELDS; expected one per field", path, name,
                                  list.size(), n_fields));
    }
  };
  check_length(sizes, "SIZE");
  check_length(types, "TYPE");
  if (!counts.empty()) check_length(counts, "COUNT");

  PcdHeader header;
  header.binary = *data == "binary";
  const std::int64_t rows = height.value_or(1);
  if (*width != 0 && rows > kMaxPcdPoints / *width) {
    throw FileError(
        fmt::format("{}: WIDTH {} x HEIGHT {} is too many points (at most {})", path, *width, rows, kMaxPcdPoints));
  }
  header.points = points.value_or(*width * rows);
  if (header.points != *width * rows) {
    throw FileError(
        fmt::format("{}: POINTS {} does not match WIDTH {} x HEIGHT {}", path, header.points, *width, rows));
  }
  for (std::size_t i = 0; i < n_fields; ++i) {
    PcdField field;
    field.name = std::string(fields[i]);
    std::int64_t size = 0;
    std::int64_t count = 1;
    if (!ParseInt64(sizes[i], size) || (size != 1 && size != 2 && size != 4 && size != 8)) {
      throw FileError(
          fmt::format("{}: field '{}' has SIZE {}; expected 1, 2, 4 or 8", path, field.name, Quote(sizes[i])));
    }
    if (types[i].size() != 1 || std::string_view("FIU").find(types[i][0]) == std::string_view::npos) {
      throw FileError(fmt::format("{}: field '{}' has TYPE {}; expected F, I or U", path, field.name, Quote(types[i])));
    }
    if (!counts.empty() && (!ParseInt64(counts[i], count) || count < 1 || count > 1'000'000)) {
      throw FileError(
          fmt::format("{}: field '{}' has COUNT {}; expected a positive integer", path, field.name, Quote(counts[i])));
    }
    field.size = static_cast<int>(size);
    field.type = types[i][0];
    field.count = static_cast<int>(count);
    if (field.type == 'F' && field.size != 4 && field.size != 8) {
      throw FileError(
          fmt::format("{}: field '{}' is TYPE F SIZE {}; expected SIZE 4 or 8 for F", path, field.name, field.size));
    }
    field.byte_offset = header.point_bytes;
    field.token_offset = header.point_tokens;
    header.point_bytes += static_cast<std::size_t>(field.size) * static_cast<std::size_t>(field.count);
    header.point_tokens += static_cast<std::size_t>(field.count);
    header.fields.push_back(std::move(field));
  }
  header.body_offset = cursor.offset();
  header.body_first_line = data_line + 1;
  return header;
}

// Index of the named field, checked to be a single float or double; -1 if absent.
int FindFloatField(const std::string& path, const PcdHeader& header, std::string_view name) {
  for (std::size_t i = 0; i < header.fields.size(); ++i) {
    const PcdField& f = header.fields[i];
    if (f.name != name) continue;
    if (f.type != 'F' || f.count != 1) {
      throw FileError(fmt::format("{}: field '{}' is TYPE {} SIZE {} COUNT {}; expected TYPE F, SIZE 4 or 8, COUNT 1",
                                  path, name, f.type, f.size, f.count));
    }
    return static_cast<int>(i);
  }
  return -1;
}

CloudReadResult ReadPcd(const std::string& path, std::string_view bytes) {
  const PcdHeader header = ParsePcdHeader(path, bytes);
  std::array<int, 3> xyz{};
  const char* names[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    xyz[static_cast<std::size_t>(k)] = FindFloatField(path, header, names[k]);
    if (xyz[static_cast<std::size_t>(k)] < 0) {
      throw FileError(fmt::format("{}: PCD has no field '{}'; expected fields x y z (TYPE F)", path, names[k]));
    }
  }
  const std::array<int, 3> normal = {FindFloatField(path, header, "normal_x"), FindFloatField(path, header, "normal_y"),
                                     FindFloatField(path, header, "normal_z")};
  const auto normals_found = std::count_if(normal.begin(), normal.end(), [](int i) { return i >= 0; });
  if (normals_found != 0 && normals_found != 3) {
    throw FileError(
        fmt::format("{}: PCD has only some of normal_x, normal_y, normal_z; expected all three or none", path));
  }
  const bool has_normals = normals_found == 3;

  CloudReadResult result;
  result.format = CloudFormat::kPcd;
  result.declared_points = static_cast<std::size_t>(header.points);
  std::vector<double> coordinates;
  std::vector<double> normals;
  const std::size_t body_bytes = bytes.size() - header.body_offset;
  const auto reserve = static_cast<std::size_t>(std::min<std::int64_t>(header.points, body_bytes / 6 + 1));
  coordinates.reserve(3 * reserve);
  if (has_normals) normals.reserve(3 * reserve);

  // Adds point i from its six candidate values; where = "line 12: " or "".
  const auto add_point = [&](std::int64_t i, const std::array<double, 3>& p, const std::array<double, 3>& nrm,
                             const std::string& where) {
    if (std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2])) {
      ++result.dropped_nan_points;  // PCL's marker of an invalid point in an organised cloud
      return;
    }
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[static_cast<std::size_t>(k)])) {
        throw FileError(fmt::format("{}: {}point {} has {} = {}; expected a finite number (NaN marks a dropped point)",
                                    path, where, i, names[k], p[static_cast<std::size_t>(k)]));
      }
    }
    coordinates.insert(coordinates.end(), p.begin(), p.end());
    if (has_normals) {
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(nrm[static_cast<std::size_t>(k)])) {
          throw FileError(
              fmt::format("{}: {}point {} has a valid position but normal_{} = {}; expected a finite "
                          "normal",
                          path, where, i, names[k], nrm[static_cast<std::size_t>(k)]));
        }
      }
      normals.insert(normals.end(), nrm.begin(), nrm.end());
    }
  };

  if (header.binary) {
    if (header.point_bytes > 0 && static_cast<std::size_t>(header.points) > body_bytes / header.point_bytes) {
      throw FileError(
          fmt::format("{}: binary PCD body is truncated: POINTS {} of {} bytes need {} bytes but only {} "
                      "follow the header",
                      path, header.points, header.point_bytes,
                      static_cast<std::size_t>(header.points) * header.point_bytes, body_bytes));
    }
    const auto value = [&](const char* point, int field) {
      const PcdField& f = header.fields[static_cast<std::size_t>(field)];
      // PCL writes binary PCD in the host's byte order, little-endian on every platform it supports.
      return f.size == 4 ? static_cast<double>(internal::LoadScalar<float>(point + f.byte_offset, false))
                         : internal::LoadScalar<double>(point + f.byte_offset, false);
    };
    for (std::int64_t i = 0; i < header.points; ++i) {
      const char* point = bytes.data() + header.body_offset + static_cast<std::size_t>(i) * header.point_bytes;
      std::array<double, 3> p{}, nrm{};
      for (std::size_t k = 0; k < 3; ++k) {
        p[k] = value(point, xyz[k]);
        if (has_normals) nrm[k] = value(point, normal[k]);
      }
      add_point(i, p, nrm, "");
    }
  } else {
    LineCursor cursor(bytes, header.body_offset, header.body_first_line);
    std::string_view line;
    for (std::int64_t i = 0; i < header.points; ++i) {
      bool found = false;
      while (cursor.Next(line)) {
        if (!Trim(line).empty()) {
          found = true;
          break;
        }
      }
      if (!found) {
        throw FileError(
            fmt::format("{}: ascii PCD data ends after line {} with {} of the {} points the header declares", path,
                        cursor.line_number(), i, header.points));
      }
      const int n = cursor.line_number();
      const auto tokens = SplitTokens(line);
      if (tokens.size() != header.point_tokens) {
        throw FileError(fmt::format("{}: line {}: point {} has {} values; expected {} (one per FIELDS entry and COUNT)",
                                    path, n, i, tokens.size(), header.point_tokens));
      }
      const auto value = [&](int field) {
        const PcdField& f = header.fields[static_cast<std::size_t>(field)];
        const std::string_view token = tokens[f.token_offset];
        double v = 0.0;
        float single = 0.0f;
        const bool ok = f.size == 4 ? ParseFloat(token, single) : ParseDouble(token, v);
        if (!ok) {
          throw FileError(fmt::format("{}: line {}: point {} field '{}' is {}; expected a number", path, n, i, f.name,
                                      Quote(token)));
        }
        return f.size == 4 ? static_cast<double>(single) : v;
      };
      std::array<double, 3> p{}, nrm{};
      for (std::size_t k = 0; k < 3; ++k) {
        p[k] = value(xyz[k]);
        if (has_normals) nrm[k] = value(normal[k]);
      }
      add_point(i, p, nrm, fmt::format("line {}: ", n));
    }
  }
  result.cloud = ToCloud(coordinates, normals);
  return result;
}

// ---------------------------------------------------------------- XYZ

CloudReadResult ReadXyz(const std::string& path, std::string_view bytes) {
  CloudReadResult result;
  result.format = CloudFormat::kXyz;
  std::vector<double> coordinates;
  std::vector<double> no_normals;
  LineCursor cursor(bytes);
  std::string_view line;
  bool first_line = true;
  while (cursor.Next(line)) {
    const int n = cursor.line_number();
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    if (Trim(line).empty()) {
      first_line = false;
      continue;
    }
    const auto tokens = SplitTokens(line, /*commas=*/true);
    std::array<double, 3> p{};
    for (std::size_t k = 0; k < 3; ++k) {
      if (k >= tokens.size()) {
        throw FileError(fmt::format("{}: line {}: point has {} value{}; expected at least 3 (x y z)", path, n,
                                    tokens.size(), tokens.size() == 1 ? "" : "s"));
      }
      if (!ParseDouble(tokens[k], p[k])) {
        throw FileError(fmt::format("{}: line {}: {} is {}; expected a number{}", path, n, "xyz"[k], Quote(tokens[k]),
                                    first_line ? " (is this an XYZ text file?)" : ""));
      }
      if (!std::isfinite(p[k])) {
        throw FileError(fmt::format("{}: line {}: {} = {}; expected a finite coordinate", path, n, "xyz"[k], p[k]));
      }
    }
    first_line = false;
    coordinates.insert(coordinates.end(), p.begin(), p.end());
  }
  result.cloud = ToCloud(coordinates, no_normals);
  result.declared_points = result.cloud.size();
  return result;
}

// ---------------------------------------------------------------- writers

void CheckComments(const std::filesystem::path& path, const std::vector<std::string>& comments) {
  for (const auto& comment : comments) {
    if (comment.find_first_of("\r\n") != std::string::npos) {
      throw InvalidArgumentError(
          fmt::format("{}: header comment {} contains a line break", path.string(), Quote(comment)));
    }
  }
}

std::string FormatPcd(const std::filesystem::path& path, const PointCloud& cloud, bool normals,
                      const CloudWriteOptions& options) {
  const std::string what = path.string();
  const int values = normals ? 6 : 3;
  const int size = options.single_precision ? 4 : 8;
  std::string out = "# .PCD v0.7 - Point Cloud Data file format\n";
  for (const auto& comment : options.comments) out += "# " + comment + "\n";
  out += "VERSION 0.7\n";
  out += normals ? "FIELDS x y z normal_x normal_y normal_z\n" : "FIELDS x y z\n";
  std::string sizes = "SIZE", types = "TYPE", counts = "COUNT";
  for (int k = 0; k < values; ++k) {
    sizes += fmt::format(" {}", size);
    types += " F";
    counts += " 1";
  }
  out += sizes + "\n" + types + "\n" + counts + "\n";
  out += fmt::format("WIDTH {}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {}\n", cloud.size(), cloud.size());
  out += options.binary ? "DATA binary\n" : "DATA ascii\n";
  const auto value = [&](Eigen::Index i, int k) { return k < 3 ? cloud.points(k, i) : cloud.normals(k - 3, i); };
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    for (int k = 0; k < values; ++k) {
      if (options.binary) {
        // Little-endian, as PCL writes (and reads) binary PCD on every platform it supports.
        if (options.single_precision) {
          internal::AppendScalar<float>(out, internal::NarrowToFloat(value(i, k), what), false);
        } else {
          internal::AppendScalar<double>(out, value(i, k), false);
        }
      } else {
        if (k > 0) out += ' ';
        out += options.single_precision ? FormatFloat(internal::NarrowToFloat(value(i, k), what))
                                        : FormatDouble(value(i, k));
      }
    }
    if (!options.binary) out += '\n';
  }
  return out;
}

std::string FormatXyz(const PointCloud& cloud, const CloudWriteOptions& options) {
  std::string out;
  for (const auto& comment : options.comments) out += "# " + comment + "\n";
  out += fmt::format("# x y z, {} points\n", cloud.size());
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    out += FormatDouble(cloud.points(0, i)) + ' ' + FormatDouble(cloud.points(1, i)) + ' ' +
           FormatDouble(cloud.points(2, i)) + '\n';
  }
  return out;
}

}  // namespace

CloudFormat CloudFormatFromPath(const std::filesystem::path& path) {
  const std::string extension = internal::LowercaseExtension(path);
  if (extension == ".ply") return CloudFormat::kPly;
  if (extension == ".pcd") return CloudFormat::kPcd;
  if (extension == ".xyz") return CloudFormat::kXyz;
  throw FileError(fmt::format("{}: unknown point-cloud file extension {}; expected .ply, .pcd or .xyz", path.string(),
                              Quote(extension)));
}

CloudReadResult ReadPointCloudDetailed(const std::filesystem::path& path) {
  const CloudFormat format = CloudFormatFromPath(path);
  const std::string name = path.string();
  // The magic line (PLY) or text (PCD header, XYZ) is checked before the rest is read.
  FileReadLimits limits;
  limits.text = format == CloudFormat::kXyz;
  if (format == CloudFormat::kPly) {
    limits.check_head = [&name](std::string_view head) {
      if (internal::Trim(internal::FirstLine(head)) != "ply") {
        throw FileError(fmt::format("{}: not a PLY file: the first line is not 'ply'", name));
      }
    };
  } else if (format == CloudFormat::kPcd) {
    limits.check_head = [&name](std::string_view head) {
      const std::string_view first = head.substr(0, head.find('\n'));
      if (first.find('\0') != std::string_view::npos || (!first.empty() && first.front() != '#' &&
                                                          first.rfind("VERSION", 0) != 0 && first.rfind("FIELDS", 0) != 0)) {
        throw FileError(fmt::format("{}: not a PCD file: it does not start with a '# .PCD' comment or VERSION", name));
      }
    };
  }
  const std::string bytes = internal::ReadFileBytes(path, "point-cloud", limits);
  switch (format) {
    case CloudFormat::kPly:
      return ReadPly(name, bytes);
    case CloudFormat::kPcd:
      return ReadPcd(name, bytes);
    case CloudFormat::kXyz:
      return ReadXyz(name, bytes);
  }
  throw FileError(fmt::format("{}: unknown point-cloud format", name));
}

PointCloud ReadPointCloud(const std::filesystem::path& path) { return ReadPointCloudDetailed(path).cloud; }

void WritePointCloud(const std::filesystem::path& path, const PointCloud& cloud, const CloudWriteOptions& options) {
  const CloudFormat format = CloudFormatFromPath(path);
  const std::string what = path.string();
  if (cloud.normals.cols() != 0 && cloud.normals.cols() != cloud.points.cols()) {
    throw InvalidArgumentError(fmt::format("{}: cloud has {} normals for {} points; expected none or one per point",
                                           what, cloud.normals.cols(), cloud.points.cols()));
  }
  CheckFinite(cloud.points, what);
  CheckComments(path, options.comments);
  const bool normals = options.write_normals && cloud.has_normals();
  if (normals) CheckFinite(cloud.normals, what + " (normals)");
  std::string bytes;
  switch (format) {
    case CloudFormat::kPly: {
      internal::PlyWriteRequest request;
      request.encoding = !options.binary      ? internal::PlyEncoding::kAscii
                         : options.big_endian ? internal::PlyEncoding::kBinaryBigEndian
                                              : internal::PlyEncoding::kBinaryLittleEndian;
      request.single_precision = options.single_precision;
      request.comments = options.comments;
      bytes = internal::FormatPly(request, cloud.points, normals ? &cloud.normals : nullptr, nullptr, what);
      break;
    }
    case CloudFormat::kPcd:
      bytes = FormatPcd(path, cloud, normals, options);
      break;
    case CloudFormat::kXyz:
      bytes = FormatXyz(cloud, options);
      break;
  }
  internal::WriteFileBytes(path, bytes, "point-cloud");
}

}  // namespace grasp

#include "grasp/core/cloud_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>

#include "grasp/core/error.hpp"
#include "io_util.hpp"
#include "ply_format.hpp"

namespace grasp {
namespace {

using internal::ByteStream;
using internal::FormatDouble;
using internal::FormatFloat;
using internal::ParseDouble;
using internal::ParseFloat;
using internal::ParseInt64;
using internal::Quote;
using internal::SplitTokens;
using internal::TokenCursor;
using internal::Trim;

// PCD point counts above this are rejected (Eigen columns and our indices are
// int-sized in practice; no real scan comes near it).
constexpr std::int64_t kMaxPcdPoints = std::numeric_limits<int>::max();

// "line 12: " for a value read from a text line, "" (line 0) for binary.
std::string Where(int line) { return line > 0 ? fmt::format("line {}: ", line) : std::string(); }

// The columns of a cloud filled one point at a time: allocated once for the
// count a file declares (at most what its body could hold), grown only when a
// file has more, shrunk in place at the end.
class CloudBuilder {
 public:
  CloudBuilder(Eigen::Index capacity, bool normals) : normals_(normals) { Reserve(capacity); }
  void Add(const double* p, const double* n) {
    if (size_ == cloud_.points.cols()) Reserve(std::max<Eigen::Index>(4096, 2 * size_));
    cloud_.points.col(size_) << p[0], p[1], p[2];
    if (normals_) cloud_.normals.col(size_) << n[0], n[1], n[2];
    ++size_;
  }
  PointCloud Finish() {
    Reserve(size_);
    return std::move(cloud_);
  }

 private:
  void Reserve(Eigen::Index columns) {
    if (cloud_.points.cols() != columns) cloud_.points.conservativeResize(3, columns);
    if (normals_ && cloud_.normals.cols() != columns) cloud_.normals.conservativeResize(3, columns);
  }
  PointCloud cloud_;
  Eigen::Index size_ = 0;
  bool normals_;
};

// ---------------------------------------------------------------- PLY

CloudReadResult ReadPly(const std::string& path, ByteStream& stream) {
  internal::PlyContents contents = internal::ParsePly(path, stream, /*read_faces=*/false);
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
};

constexpr std::string_view kPcdKeywords[] = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                             "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};

PcdHeader ParsePcdHeader(const std::string& path, ByteStream& stream) {
  std::string_view line;
  // Copies: a line's bytes last only until the next line is read.
  std::vector<std::string> fields, sizes, types, counts;
  std::optional<std::int64_t> width, height, points;
  std::optional<std::string> data;
  bool any_keyword = false;
  const auto copy = [](const std::vector<std::string_view>& tokens) {
    return std::vector<std::string>(tokens.begin(), tokens.end());
  };
  while (!data && stream.NextLine(line)) {
    const int n = stream.line_number();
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
      fields = copy(tokens);
    } else if (keyword == "SIZE") {
      sizes = copy(tokens);
    } else if (keyword == "TYPE") {
      types = copy(tokens);
    } else if (keyword == "COUNT") {
      counts = copy(tokens);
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
      data = std::string(tokens[0]);
    }
    // VERSION: any version PCL writes (0.5 ... 0.7) has this layout; the value is not needed.
  }
  if (!data) throw FileError(fmt::format("{}: PCD header has no DATA line", path));
  const int data_line = stream.line_number();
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
  const auto check_length = [&](const std::vector<std::string>& list, const char* name) {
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

CloudReadResult ReadPcd(const std::string& path, ByteStream& stream) {
  const PcdHeader header = ParsePcdHeader(path, stream);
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
  const std::uint64_t body_bytes = stream.remaining_estimate();
  // No more columns than the body could hold: a binary point takes point_bytes,
  // a text point at least one character and a separator per value.
  const std::uint64_t min_point_bytes =
      std::max<std::uint64_t>(1, header.binary ? header.point_bytes : 2 * header.point_tokens);
  CloudBuilder builder(static_cast<Eigen::Index>(std::min<std::uint64_t>(static_cast<std::uint64_t>(header.points),
                                                                         body_bytes / min_point_bytes + 1)),
                       has_normals);

  // Adds point i from its six candidate values; line 0 for binary.
  const auto add_point = [&](std::int64_t i, const std::array<double, 3>& p, const std::array<double, 3>& nrm,
                             int line) {
    if (std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2])) {
      ++result.dropped_nan_points;  // PCL's marker of an invalid point in an organised cloud
      return;
    }
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[static_cast<std::size_t>(k)])) {
        throw FileError(fmt::format("{}: {}point {} has {} = {}; expected a finite number (NaN marks a dropped point)",
                                    path, Where(line), i, names[k], p[static_cast<std::size_t>(k)]));
      }
    }
    if (has_normals) {
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(nrm[static_cast<std::size_t>(k)])) {
          throw FileError(
              fmt::format("{}: {}point {} has a valid position but normal_{} = {}; expected a finite "
                          "normal",
                          path, Where(line), i, names[k], nrm[static_cast<std::size_t>(k)]));
        }
      }
    }
    builder.Add(p.data(), nrm.data());
  };

  if (header.binary) {
    if (header.point_bytes > 0 && static_cast<std::uint64_t>(header.points) > body_bytes / header.point_bytes) {
      throw FileError(
          fmt::format("{}: binary PCD body is truncated: POINTS {} of {} bytes need {} bytes but only {} "
                      "follow the header",
                      path, header.points, header.point_bytes,
                      static_cast<std::uint64_t>(header.points) * header.point_bytes, body_bytes));
    }
    const auto value = [&](const char* point, int field) {
      const PcdField& f = header.fields[static_cast<std::size_t>(field)];
      // PCL writes binary PCD in the host's byte order, little-endian on every platform it supports.
      return f.size == 4 ? static_cast<double>(internal::LoadScalar<float>(point + f.byte_offset, false))
                         : internal::LoadScalar<double>(point + f.byte_offset, false);
    };
    // Whole points in blocks of about 1 MiB.
    const std::size_t stride = std::max<std::size_t>(header.point_bytes, 1);
    const std::size_t block_points = std::max<std::size_t>(1, (std::size_t{1} << 20) / stride);
    for (std::int64_t i = 0; i < header.points;) {
      const auto points = static_cast<std::size_t>(std::min<std::int64_t>(header.points - i, block_points));
      const std::string_view window = stream.Peek(points * header.point_bytes);
      if (window.size() < points * header.point_bytes) {  // the file shrank after it was opened
        throw FileError(fmt::format("{}: binary PCD body is truncated: point {} of {} runs past the end of the file",
                                    path, i + static_cast<std::int64_t>(window.size() / stride), header.points));
      }
      const char* point = window.data();
      for (std::size_t j = 0; j < points; ++j, ++i, point += header.point_bytes) {
        std::array<double, 3> p{}, nrm{};
        for (std::size_t k = 0; k < 3; ++k) {
          p[k] = value(point, xyz[k]);
          if (has_normals) nrm[k] = value(point, normal[k]);
        }
        add_point(i, p, nrm, 0);
      }
      stream.Consume(points * header.point_bytes);
    }
  } else {
    // Which of the six values (x y z, normal_x normal_y normal_z) each token of a line is, or -1.
    // (At most six (token, slot) pairs: the header's token count sizes nothing, however large it claims.)
    std::array<std::pair<std::size_t, int>, 6> wanted{};
    std::size_t num_wanted = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      wanted[num_wanted++] = {header.fields[static_cast<std::size_t>(xyz[k])].token_offset, static_cast<int>(k)};
      if (has_normals) {
        wanted[num_wanted++] = {header.fields[static_cast<std::size_t>(normal[k])].token_offset, static_cast<int>(3 + k)};
      }
    }
    std::string_view line;
    for (std::int64_t i = 0; i < header.points; ++i) {
      bool found = false;
      while (stream.NextLine(line)) {
        if (!Trim(line).empty()) {
          found = true;
          break;
        }
      }
      if (!found) {
        throw FileError(
            fmt::format("{}: ascii PCD data ends after line {} with {} of the {} points the header declares", path,
                        stream.line_number(), i, header.points));
      }
      const int n = stream.line_number();
      // One pass over the line: the wanted values parsed where they stand; the
      // errors then in the old order (the count first, then x, normal_x, y, …).
      std::array<double, 6> values{};
      std::array<std::string_view, 6> bad_tokens{};
      std::array<bool, 6> parsed{};
      TokenCursor tokens(line);
      std::string_view token;
      std::size_t count = 0;
      while (!tokens.AtEnd()) {
        int slot = -1;
        for (std::size_t w = 0; w < num_wanted; ++w) {
          if (wanted[w].first == count) slot = wanted[w].second;
        }
        if (slot < 0) {
          tokens.Next(token);
        } else {
          const auto s = static_cast<std::size_t>(slot);
          const PcdField& f = header.fields[static_cast<std::size_t>(s < 3 ? xyz[s] : normal[s - 3])];
          if (f.size == 4) {
            float single = 0.0f;
            parsed[s] = tokens.NextNumber(single, token);
            values[s] = single;
          } else {
            parsed[s] = tokens.NextNumber(values[s], token);
          }
          bad_tokens[s] = token;
        }
        ++count;
      }
      if (count != header.point_tokens) {
        throw FileError(fmt::format("{}: line {}: point {} has {} values; expected {} (one per FIELDS entry and COUNT)",
                                    path, n, i, count, header.point_tokens));
      }
      const auto value = [&](int field, std::size_t slot) {
        if (!parsed[slot]) {
          throw FileError(fmt::format("{}: line {}: point {} field '{}' is {}; expected a number", path, n, i,
                                      header.fields[static_cast<std::size_t>(field)].name, Quote(bad_tokens[slot])));
        }
        return values[slot];
      };
      std::array<double, 3> p{}, nrm{};
      for (std::size_t k = 0; k < 3; ++k) {
        p[k] = value(xyz[k], k);
        if (has_normals) nrm[k] = value(normal[k], 3 + k);
      }
      add_point(i, p, nrm, n);
    }
  }
  result.cloud = builder.Finish();
  return result;
}

// ---------------------------------------------------------------- XYZ

CloudReadResult ReadXyz(const std::string& path, ByteStream& stream) {
  CloudReadResult result;
  result.format = CloudFormat::kXyz;
  // No count is declared: a first guess of ~40 bytes a line, grown by doubling.
  CloudBuilder builder(static_cast<Eigen::Index>(std::min<std::uint64_t>(stream.remaining_estimate() / 40 + 1, 1 << 20)),
                       /*normals=*/false);
  std::string_view line;
  bool first_line = true;
  while (stream.NextLine(line)) {
    const int n = stream.line_number();
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    if (Trim(line).empty()) {
      first_line = false;
      continue;
    }
    TokenCursor tokens(line, /*commas=*/true);
    std::array<double, 3> p{};
    for (std::size_t k = 0; k < 3; ++k) {
      std::string_view token;
      if (tokens.AtEnd()) {
        throw FileError(fmt::format("{}: line {}: point has {} value{}; expected at least 3 (x y z)", path, n, k,
                                    k == 1 ? "" : "s"));
      }
      if (!tokens.NextNumber(p[k], token)) {
        throw FileError(fmt::format("{}: line {}: {} is {}; expected a number{}", path, n, "xyz"[k], Quote(token),
                                    first_line ? " (is this an XYZ text file?)" : ""));
      }
      if (!std::isfinite(p[k])) {
        throw FileError(fmt::format("{}: line {}: {} = {}; expected a finite coordinate", path, n, "xyz"[k], p[k]));
      }
    }
    first_line = false;
    builder.Add(p.data(), nullptr);
  }
  result.cloud = builder.Finish();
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
  // Read as it is parsed, a chunk at a time: the file's bytes are never held whole.
  ByteStream stream(path, "point-cloud", limits);
  switch (format) {
    case CloudFormat::kPly:
      return ReadPly(name, stream);
    case CloudFormat::kPcd:
      return ReadPcd(name, stream);
    case CloudFormat::kXyz:
      return ReadXyz(name, stream);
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

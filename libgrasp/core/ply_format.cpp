#include "ply_format.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "grasp/core/error.hpp"
#include "grasp/core/point_cloud.hpp"
#include "io_util.hpp"

namespace grasp::internal {
namespace {

// Element counts above this are rejected: indices are int, and no real cloud
// or mesh comes near 2^31 items.
constexpr std::int64_t kMaxElementCount = std::numeric_limits<int>::max();

enum class PlyType { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

struct TypeName {
  const char* classic;  // PLY 1.0 name
  const char* sized;    // the alias with a size
  PlyType type;
  int size;
};

constexpr TypeName kTypeNames[] = {
    {"char", "int8", PlyType::kInt8, 1},        {"uchar", "uint8", PlyType::kUInt8, 1},
    {"short", "int16", PlyType::kInt16, 2},     {"ushort", "uint16", PlyType::kUInt16, 2},
    {"int", "int32", PlyType::kInt32, 4},       {"uint", "uint32", PlyType::kUInt32, 4},
    {"float", "float32", PlyType::kFloat32, 4}, {"double", "float64", PlyType::kFloat64, 8},
};

std::optional<PlyType> TypeFromName(std::string_view name) {
  for (const auto& entry : kTypeNames) {
    if (name == entry.classic || name == entry.sized) return entry.type;
  }
  return std::nullopt;
}

int TypeSize(PlyType type) {
  for (const auto& entry : kTypeNames) {
    if (entry.type == type) return entry.size;
  }
  return 0;
}

const char* NameOf(PlyType type) {
  for (const auto& entry : kTypeNames) {
    if (entry.type == type) return entry.classic;
  }
  return "?";
}

bool IsFloating(PlyType type) { return type == PlyType::kFloat32 || type == PlyType::kFloat64; }

struct Property {
  std::string name;
  PlyType type = PlyType::kFloat32;  // the item type for a list
  bool is_list = false;
  PlyType count_type = PlyType::kUInt8;
  int line = 0;
};

struct Element {
  std::string name;
  std::int64_t count = 0;
  std::vector<Property> properties;
  int line = 0;

  [[nodiscard]] bool AllScalar() const {
    return std::none_of(properties.begin(), properties.end(), [](const Property& p) { return p.is_list; });
  }
  [[nodiscard]] std::int64_t ScalarStride() const {
    std::int64_t stride = 0;
    for (const auto& p : properties) stride += TypeSize(p.type);
    return stride;
  }
  [[nodiscard]] int Find(std::string_view property_name) const {
    for (std::size_t i = 0; i < properties.size(); ++i) {
      if (properties[i].name == property_name) return static_cast<int>(i);
    }
    return -1;
  }
};

struct Header {
  PlyEncoding encoding = PlyEncoding::kAscii;
  std::vector<Element> elements;
};

Header ParseHeader(const std::string& path, ByteStream& stream) {
  std::string_view line;
  stream.NextLine(line);
  if (Trim(line) != "ply") {
    throw FileError(
        fmt::format("{}: line 1: not a PLY file: expected the magic line 'ply', found {}", path, Quote(line)));
  }
  Header header;
  bool have_format = false;
  bool have_end = false;
  while (stream.NextLine(line)) {
    const int n = stream.line_number();
    const auto tokens = SplitTokens(line);
    if (tokens.empty()) continue;
    const std::string_view keyword = tokens[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      have_end = true;
      break;
    }
    if (keyword == "format") {
      if (tokens.size() != 3) {
        throw FileError(fmt::format("{}: line {}: expected 'format <encoding> 1.0', found {}", path, n, Quote(line)));
      }
      if (tokens[1] == "ascii") {
        header.encoding = PlyEncoding::kAscii;
      } else if (tokens[1] == "binary_little_endian") {
        header.encoding = PlyEncoding::kBinaryLittleEndian;
      } else if (tokens[1] == "binary_big_endian") {
        header.encoding = PlyEncoding::kBinaryBigEndian;
      } else {
        throw FileError(fmt::format(
            "{}: line {}: unsupported PLY format {}; expected ascii, binary_little_endian or binary_big_endian", path,
            n, Quote(tokens[1])));
      }
      have_format = true;
    } else if (keyword == "element") {
      std::int64_t count = 0;
      if (tokens.size() != 3 || !ParseInt64(tokens[2], count)) {
        throw FileError(fmt::format("{}: line {}: expected 'element <name> <count>', found {}", path, n, Quote(line)));
      }
      if (count < 0 || count > kMaxElementCount) {
        throw FileError(fmt::format("{}: line {}: element '{}' count {} is out of range; expected 0 to {}", path, n,
                                    tokens[1], count, kMaxElementCount));
      }
      header.elements.push_back(Element{std::string(tokens[1]), count, {}, n});
    } else if (keyword == "property") {
      if (header.elements.empty()) {
        throw FileError(fmt::format("{}: line {}: 'property' before any 'element' line", path, n));
      }
      Property property;
      property.line = n;
      if (tokens.size() >= 2 && tokens[1] == "list") {
        if (tokens.size() != 5) {
          throw FileError(fmt::format("{}: line {}: expected 'property list <count type> <item type> <name>', found {}",
                                      path, n, Quote(line)));
        }
        const auto count_type = TypeFromName(tokens[2]);
        const auto item_type = TypeFromName(tokens[3]);
        if (!count_type || IsFloating(*count_type)) {
          throw FileError(
              fmt::format("{}: line {}: list count type {} is not an integer PLY type", path, n, Quote(tokens[2])));
        }
        if (!item_type) {
          throw FileError(
              fmt::format("{}: line {}: unknown PLY type {}; expected char, uchar, short, ushort, int, "
                          "uint, float, double (or int8 ... float64)",
                          path, n, Quote(tokens[3])));
        }
        property.is_list = true;
        property.count_type = *count_type;
        property.type = *item_type;
        property.name = std::string(tokens[4]);
      } else {
        if (tokens.size() != 3) {
          throw FileError(
              fmt::format("{}: line {}: expected 'property <type> <name>', found {}", path, n, Quote(line)));
        }
        const auto type = TypeFromName(tokens[1]);
        if (!type) {
          throw FileError(
              fmt::format("{}: line {}: unknown PLY type {}; expected char, uchar, short, ushort, int, "
                          "uint, float, double (or int8 ... float64)",
                          path, n, Quote(tokens[1])));
        }
        property.type = *type;
        property.name = std::string(tokens[2]);
      }
      Element& element = header.elements.back();
      if (element.Find(property.name) >= 0) {
        throw FileError(fmt::format("{}: line {}: element '{}' declares property '{}' twice", path, n, element.name,
                                    property.name));
      }
      element.properties.push_back(std::move(property));
    } else {
      throw FileError(
          fmt::format("{}: line {}: unknown PLY header keyword {}; expected format, element, property, "
                      "comment, obj_info or end_header",
                      path, n, Quote(keyword)));
    }
  }
  if (!have_end) throw FileError(fmt::format("{}: PLY header has no 'end_header' line", path));
  if (!have_format) throw FileError(fmt::format("{}: PLY header has no 'format' line", path));
  return header;
}

// Where the values the caller wants sit in the vertex and face elements.
struct Layout {
  int vertex_element = -1;
  int face_element = -1;
  std::array<int, 3> xyz = {-1, -1, -1};
  std::array<int, 3> normal = {-1, -1, -1};
  int face_indices = -1;
};

Layout FindLayout(const std::string& path, const Header& header, bool read_faces) {
  Layout layout;
  for (std::size_t i = 0; i < header.elements.size(); ++i) {
    if (header.elements[i].name == "vertex" && layout.vertex_element < 0) layout.vertex_element = static_cast<int>(i);
    if (header.elements[i].name == "face" && layout.face_element < 0) layout.face_element = static_cast<int>(i);
  }
  if (layout.vertex_element < 0) {
    throw FileError(fmt::format("{}: PLY header declares no 'vertex' element", path));
  }
  const Element& vertex = header.elements[static_cast<std::size_t>(layout.vertex_element)];
  const auto require_coordinate = [&](const char* name, bool required) {
    const int index = vertex.Find(name);
    if (index < 0) {
      if (required) {
        throw FileError(
            fmt::format("{}: line {}: element 'vertex' has no property '{}'; expected float or double "
                        "properties x, y and z",
                        path, vertex.line, name));
      }
      return index;
    }
    const Property& p = vertex.properties[static_cast<std::size_t>(index)];
    if (p.is_list || !IsFloating(p.type)) {
      throw FileError(fmt::format("{}: line {}: vertex property '{}' is {}{}; expected float or double", path, p.line,
                                  name, p.is_list ? "a list of " : "", NameOf(p.type)));
    }
    return index;
  };
  layout.xyz = {require_coordinate("x", true), require_coordinate("y", true), require_coordinate("z", true)};
  layout.normal = {require_coordinate("nx", false), require_coordinate("ny", false), require_coordinate("nz", false)};
  const int normals_found =
      static_cast<int>(std::count_if(layout.normal.begin(), layout.normal.end(), [](int i) { return i >= 0; }));
  if (normals_found != 0 && normals_found != 3) {
    throw FileError(fmt::format("{}: line {}: element 'vertex' has only some of nx, ny, nz; expected all three or none",
                                path, vertex.line));
  }
  if (read_faces) {
    if (layout.face_element < 0) {
      throw FileError(fmt::format("{}: PLY header declares no 'face' element; expected a triangle mesh", path));
    }
    const Element& face = header.elements[static_cast<std::size_t>(layout.face_element)];
    layout.face_indices = face.Find("vertex_indices");
    if (layout.face_indices < 0) layout.face_indices = face.Find("vertex_index");
    if (layout.face_indices < 0) {
      throw FileError(
          fmt::format("{}: line {}: element 'face' has no list property 'vertex_indices'", path, face.line));
    }
    const Property& p = face.properties[static_cast<std::size_t>(layout.face_indices)];
    if (!p.is_list || IsFloating(p.type)) {
      throw FileError(
          fmt::format("{}: line {}: face property '{}' must be a list of an integer type", path, p.line, p.name));
    }
  }
  return layout;
}

double DecodeBinary(const char* data, PlyType type, bool big_endian) {
  switch (type) {
    case PlyType::kInt8:
      return LoadScalar<std::int8_t>(data, big_endian);
    case PlyType::kUInt8:
      return LoadScalar<std::uint8_t>(data, big_endian);
    case PlyType::kInt16:
      return LoadScalar<std::int16_t>(data, big_endian);
    case PlyType::kUInt16:
      return LoadScalar<std::uint16_t>(data, big_endian);
    case PlyType::kInt32:
      return LoadScalar<std::int32_t>(data, big_endian);
    case PlyType::kUInt32:
      return LoadScalar<std::uint32_t>(data, big_endian);
    case PlyType::kFloat32:
      return LoadScalar<float>(data, big_endian);
    case PlyType::kFloat64:
      return LoadScalar<double>(data, big_endian);
  }
  return 0.0;
}

bool InRange(std::int64_t value, PlyType type) {
  switch (type) {
    case PlyType::kInt8:
      return value >= -128 && value <= 127;
    case PlyType::kUInt8:
      return value >= 0 && value <= 255;
    case PlyType::kInt16:
      return value >= -32768 && value <= 32767;
    case PlyType::kUInt16:
      return value >= 0 && value <= 65535;
    case PlyType::kInt32:
      return value >= std::numeric_limits<std::int32_t>::min() && value <= std::numeric_limits<std::int32_t>::max();
    case PlyType::kUInt32:
      return value >= 0 && value <= std::numeric_limits<std::uint32_t>::max();
    default:
      return true;
  }
}

// Parses one ascii token as a value of the declared type: floats as float so
// that a float property reads back exactly what a float writer meant.
bool ParseAsciiValue(std::string_view token, PlyType type, double& value) {
  if (type == PlyType::kFloat32) {
    float f = 0.0f;
    if (!ParseFloat(token, f)) return false;
    value = f;
    return true;
  }
  if (type == PlyType::kFloat64) return ParseDouble(token, value);
  std::int64_t i = 0;
  if (!ParseInt64(token, i) || !InRange(i, type)) return false;
  value = static_cast<double>(i);
  return true;
}

// "line 12: " for a value read from a text line, "" (line 0) for binary.
std::string Where(int line) { return line > 0 ? fmt::format("line {}: ", line) : std::string(); }

// The next token of a text line as a value of the declared type, in one pass
// (TokenCursor::NextNumber); the same values and failures as ParseAsciiValue.
bool NextAsciiValue(TokenCursor& tokens, PlyType type, double& value, std::string_view& token) {
  if (type == PlyType::kFloat64) return tokens.NextNumber(value, token);
  if (type == PlyType::kFloat32) {
    float f = 0.0f;
    if (!tokens.NextNumber(f, token)) return false;
    value = f;
    return true;
  }
  std::int64_t i = 0;
  if (!tokens.NextNumber(i, token) || !InRange(i, type)) return false;
  value = static_cast<double>(i);
  return true;
}

// Collects the wanted values while the body is walked element by element:
// the points and normals go straight into their 3 x N matrices.
class Collector {
 public:
  // `min_vertex_bytes`: the fewest bytes one vertex can take in the body, so
  // that a header that lies about its count makes us allocate no more than
  // the body could hold.
  Collector(const std::string& path, const Header& header, const Layout& layout, bool read_faces,
            std::uint64_t body_bytes, std::uint64_t min_vertex_bytes)
      : path_(path), layout_(layout), read_faces_(read_faces) {
    const auto& vertex = header.elements[static_cast<std::size_t>(layout.vertex_element)];
    vertex_count_ = vertex.count;
    const std::uint64_t bound = body_bytes / std::max<std::uint64_t>(min_vertex_bytes, 1) + 1;
    Reserve(static_cast<Eigen::Index>(std::min<std::uint64_t>(static_cast<std::uint64_t>(vertex.count), bound)));
  }

  [[nodiscard]] bool IsWanted(int element) const {
    return element == layout_.vertex_element || (read_faces_ && element == layout_.face_element);
  }
  [[nodiscard]] bool DoneAfter(int element) const {
    const int last = read_faces_ ? std::max(layout_.vertex_element, layout_.face_element) : layout_.vertex_element;
    return element >= last;
  }
  [[nodiscard]] bool has_normals() const { return layout_.normal[0] >= 0; }

  // One finished vertex: its position p and normal n (ignored without
  // normals). `line`: the text line it came from, 0 for binary.
  void AddVertex(std::int64_t index, const double* p, const double* n, int line) {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k])) {
        throw FileError(fmt::format("{}: {}vertex {} has {} = {}; expected finite coordinates", path_, Where(line),
                                    index, "xyz"[k], p[k]));
      }
    }
    if (has_normals()) {
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(n[k])) {
          throw FileError(fmt::format("{}: {}vertex {} has n{} = {}; expected a finite normal", path_, Where(line),
                                      index, "xyz"[k], n[k]));
        }
      }
    }
    if (size_ == points_.cols()) Reserve(std::max<Eigen::Index>(1024, 2 * size_));  // only when the file grew
    points_.col(size_) << p[0], p[1], p[2];
    if (has_normals()) normals_.col(size_) << n[0], n[1], n[2];
    ++size_;
  }

  // One vertex from the values of all the vertex element's properties.
  void AddVertex(std::int64_t index, const std::vector<double>& values, int line) {
    std::array<double, 3> p{}, n{};
    for (std::size_t k = 0; k < 3; ++k) {
      p[k] = values[static_cast<std::size_t>(layout_.xyz[k])];
      if (has_normals()) n[k] = values[static_cast<std::size_t>(layout_.normal[k])];
    }
    AddVertex(index, p.data(), n.data(), line);
  }

  void AddFace(std::int64_t index, const std::vector<std::int64_t>& polygon, int line) {
    if (polygon.size() < 3) {
      throw FileError(fmt::format("{}: {}face {} has {} vertex indices; expected at least 3", path_, Where(line), index,
                                  polygon.size()));
    }
    for (const std::int64_t v : polygon) {
      if (v < 0 || v >= vertex_count_) {
        throw FileError(fmt::format("{}: {}face {} uses vertex index {}; expected 0 to {}", path_, Where(line), index,
                                    v, vertex_count_ - 1));
      }
    }
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
      triangles_.push_back(
          {static_cast<int>(polygon[0]), static_cast<int>(polygon[k]), static_cast<int>(polygon[k + 1])});
    }
  }

  PlyContents Finish() {
    PlyContents contents;
    // Shrinking in place (realloc) when fewer vertices came than were allocated for.
    if (points_.cols() != size_) points_.conservativeResize(3, size_);
    contents.points = std::move(points_);
    if (has_normals()) {
      if (normals_.cols() != size_) normals_.conservativeResize(3, size_);
      contents.normals = std::move(normals_);
    }
    contents.triangles = std::move(triangles_);
    return contents;
  }

  [[nodiscard]] int face_index_property() const { return layout_.face_indices; }
  [[nodiscard]] int face_element() const { return layout_.face_element; }
  [[nodiscard]] int vertex_element() const { return layout_.vertex_element; }

 private:
  void Reserve(Eigen::Index columns) {
    points_.conservativeResize(3, columns);
    if (has_normals()) normals_.conservativeResize(3, columns);
  }

  const std::string& path_;
  const Layout& layout_;
  bool read_faces_;
  std::int64_t vertex_count_ = 0;
  Eigen::Index size_ = 0;
  Eigen::Matrix3Xd points_;
  Eigen::Matrix3Xd normals_;
  std::vector<std::array<int, 3>> triangles_;
};

// The fewest body bytes one item of `element` takes: binary, its scalars and
// list counts; text, one character and a separator per scalar or list count.
std::uint64_t MinItemBytes(const Element& element, bool binary) {
  std::uint64_t bytes = 0;
  for (const Property& p : element.properties) {
    bytes += binary ? static_cast<std::uint64_t>(TypeSize(p.is_list ? p.count_type : p.type)) : 2;
  }
  return bytes;
}

// Where one scalar of an all-scalar element sits in its binary record.
struct BinaryField {
  std::size_t offset = 0;
  PlyType type = PlyType::kFloat32;
};

// The vertex element without list properties, in blocks of whole records:
// the coordinates (and normals) decoded at their offsets, nothing else.
void ReadScalarVertices(const std::string& path, ByteStream& stream, const Element& element, bool big_endian,
                        Collector& collector, const Layout& layout) {
  const auto stride = static_cast<std::size_t>(element.ScalarStride());
  std::array<BinaryField, 6> fields{};
  std::size_t offset = 0;
  for (std::size_t k = 0; k < element.properties.size(); ++k) {
    for (std::size_t c = 0; c < 3; ++c) {
      if (layout.xyz[c] == static_cast<int>(k)) fields[c] = {offset, element.properties[k].type};
      if (layout.normal[c] == static_cast<int>(k)) fields[3 + c] = {offset, element.properties[k].type};
    }
    offset += static_cast<std::size_t>(TypeSize(element.properties[k].type));
  }
  const std::size_t values = collector.has_normals() ? 6 : 3;
  const std::size_t block_items = std::max<std::size_t>(1, (std::size_t{1} << 20) / std::max<std::size_t>(stride, 1));
  std::array<double, 6> v{};
  for (std::int64_t item = 0; item < element.count;) {
    const std::size_t items = static_cast<std::size_t>(std::min<std::int64_t>(element.count - item, block_items));
    const std::string_view window = stream.Peek(items * stride);
    if (window.size() < items * stride) {  // the file shrank after it was opened
      throw FileError(
          fmt::format("{}: binary PLY body is truncated: element '{}' item {} of {} runs past the end of "
                      "the file ({} bytes)",
                      path, element.name, item + static_cast<std::int64_t>(window.size() / stride), element.count,
                      stream.size()));
    }
    const char* record = window.data();
    for (std::size_t i = 0; i < items; ++i, ++item, record += stride) {
      for (std::size_t k = 0; k < values; ++k) v[k] = DecodeBinary(record + fields[k].offset, fields[k].type, big_endian);
      collector.AddVertex(item, v.data(), v.data() + 3, 0);
    }
    stream.Consume(items * stride);
  }
}

void ReadBinaryBody(const std::string& path, ByteStream& stream, const Header& header, const Layout& layout,
                    Collector& collector) {
  const bool big_endian = header.encoding == PlyEncoding::kBinaryBigEndian;
  const auto truncated = [&](const Element& element, std::int64_t item) {
    return FileError(
        fmt::format("{}: binary PLY body is truncated: element '{}' item {} of {} runs past the end of "
                    "the file ({} bytes)",
                    path, element.name, item, element.count, stream.size()));
  };
  // `size` bytes at the front of the stream, or nullptr when the file ends first.
  const auto take = [&](std::size_t size) -> const char* {
    const std::string_view window = stream.Peek(size);
    if (window.size() < size) return nullptr;
    stream.Consume(size);
    return window.data();
  };
  std::vector<double> values;
  std::vector<std::int64_t> polygon;
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const Element& element = header.elements[e];
    const int element_index = static_cast<int>(e);
    const bool wanted = collector.IsWanted(element_index);
    if (element.AllScalar()) {
      const auto stride = static_cast<std::uint64_t>(element.ScalarStride());
      const std::uint64_t remaining = stream.remaining_estimate();
      if (stride > 0 && static_cast<std::uint64_t>(element.count) > remaining / stride) {
        throw FileError(fmt::format(
            "{}: binary PLY body is truncated: element '{}' declares {} items of {} bytes "
            "({} bytes) but only {} bytes follow the header",
            path, element.name, element.count, stride, static_cast<std::uint64_t>(element.count) * stride, remaining));
      }
      if (!wanted) {
        const std::uint64_t bytes = static_cast<std::uint64_t>(element.count) * stride;
        const std::uint64_t skipped = stream.Skip(bytes);
        if (skipped < bytes) throw truncated(element, static_cast<std::int64_t>(skipped / stride));
        continue;
      }
      if (element_index == collector.vertex_element()) {
        ReadScalarVertices(path, stream, element, big_endian, collector, layout);
        if (collector.DoneAfter(element_index)) return;
        continue;
      }
    }
    values.assign(element.properties.size(), 0.0);
    for (std::int64_t item = 0; item < element.count; ++item) {
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const Property& p = element.properties[k];
        if (!p.is_list) {
          const char* data = take(static_cast<std::size_t>(TypeSize(p.type)));
          if (data == nullptr) throw truncated(element, item);
          if (wanted) values[k] = DecodeBinary(data, p.type, big_endian);
          continue;
        }
        const char* count_data = take(static_cast<std::size_t>(TypeSize(p.count_type)));
        if (count_data == nullptr) throw truncated(element, item);
        const double count_value = DecodeBinary(count_data, p.count_type, big_endian);
        if (count_value < 0) {
          throw FileError(fmt::format("{}: element '{}' item {}: list '{}' has negative length {}", path, element.name,
                                      item, p.name, count_value));
        }
        const auto item_size = static_cast<std::size_t>(TypeSize(p.type));
        // A count the rest of the file cannot hold is a truncated body (and must not size a read).
        if (count_value * static_cast<double>(item_size) > static_cast<double>(stream.remaining_estimate())) {
          throw truncated(element, item);
        }
        const auto count = static_cast<std::size_t>(count_value);
        const char* list = take(count * item_size);
        if (list == nullptr) throw truncated(element, item);
        if (wanted && element_index == collector.face_element() &&
            static_cast<int>(k) == collector.face_index_property()) {
          polygon.resize(count);
          for (std::size_t j = 0; j < count; ++j) {
            polygon[j] = static_cast<std::int64_t>(DecodeBinary(list + j * item_size, p.type, big_endian));
          }
        }
      }
      if (!wanted) continue;
      if (element_index == collector.vertex_element()) {
        collector.AddVertex(item, values, 0);
      } else {
        collector.AddFace(item, polygon, 0);
      }
    }
    if (collector.DoneAfter(element_index)) return;
  }
}

// The number of tokens of a line, for error messages.
std::size_t CountTokens(std::string_view line) { return SplitTokens(line).size(); }

void ReadAsciiBody(const std::string& path, ByteStream& stream, const Header& header, Collector& collector) {
  std::vector<double> values;
  std::vector<std::int64_t> polygon;
  std::string_view line;
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const Element& element = header.elements[e];
    const int element_index = static_cast<int>(e);
    const bool wanted = collector.IsWanted(element_index);
    // An element without properties has nothing on its lines; like the binary
    // reader, consume nothing for it (skipping "lines" would eat the next element's).
    if (element.properties.empty()) continue;
    values.assign(element.properties.size(), 0.0);
    for (std::int64_t item = 0; item < element.count; ++item) {
      bool found = false;
      while (stream.NextLine(line)) {
        if (!Trim(line).empty()) {
          found = true;
          break;
        }
      }
      if (!found) {
        throw FileError(
            fmt::format("{}: ascii PLY body ends after line {}: element '{}' has {} of the {} items the "
                        "header declares",
                        path, stream.line_number(), element.name, item, element.count));
      }
      if (!wanted) continue;  // one item per line; the content of unwanted elements is not needed
      const int n = stream.line_number();
      TokenCursor tokens(line);
      std::size_t t = 0;  // tokens taken
      std::string_view token;
      const auto next_token = [&](const Property& p) {
        if (!tokens.Next(token)) {
          throw FileError(fmt::format("{}: line {}: {} {} has {} values; property '{}' is missing", path, n,
                                      element.name, item, CountTokens(line), p.name));
        }
        ++t;
        return token;
      };
      const auto bad_value = [&](const Property& p, std::string_view bad, PlyType type) {
        return FileError(fmt::format(
            "{}: line {}: {} {} property '{}' is {}; expected a{} {} value", path, n, element.name, item, p.name,
            Quote(bad), type == PlyType::kInt8 || type == PlyType::kInt16 || type == PlyType::kInt32 ? "n" : "",
            NameOf(type)));
      };
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const Property& p = element.properties[k];
        if (!p.is_list) {
          if (tokens.AtEnd()) next_token(p);  // throws: the value is missing
          ++t;
          if (!NextAsciiValue(tokens, p.type, values[k], token)) throw bad_value(p, token, p.type);
          continue;
        }
        const std::string_view count_token = next_token(p);
        double count_value = 0.0;
        if (!ParseAsciiValue(count_token, p.count_type, count_value) || count_value < 0) {
          throw bad_value(p, count_token, p.count_type);
        }
        const auto count = static_cast<std::size_t>(count_value);
        const std::size_t more = CountTokens(line) - t;
        if (count > more) {
          throw FileError(fmt::format("{}: line {}: {} {} list '{}' declares {} values but the line has {} more", path,
                                      n, element.name, item, p.name, count, more));
        }
        const bool is_face_list =
            element_index == collector.face_element() && static_cast<int>(k) == collector.face_index_property();
        if (is_face_list) polygon.resize(count);
        for (std::size_t j = 0; j < count; ++j) {
          tokens.Next(token);
          ++t;
          double value = 0.0;
          if (!ParseAsciiValue(token, p.type, value)) throw bad_value(p, token, p.type);
          if (is_face_list) polygon[j] = static_cast<std::int64_t>(value);
        }
      }
      if (!tokens.AtEnd()) {
        throw FileError(fmt::format("{}: line {}: {} {} has {} values; the header declares {}", path, n, element.name,
                                    item, CountTokens(line), t));
      }
      if (element_index == collector.vertex_element()) {
        collector.AddVertex(item, values, n);
      } else {
        collector.AddFace(item, polygon, n);
      }
    }
    if (collector.DoneAfter(element_index)) return;
  }
}
}  // namespace

PlyContents ParsePly(const std::string& path, ByteStream& stream, bool read_faces) {
  const Header header = ParseHeader(path, stream);
  const Layout layout = FindLayout(path, header, read_faces);
  const bool binary = header.encoding != PlyEncoding::kAscii;
  const Element& vertex = header.elements[static_cast<std::size_t>(layout.vertex_element)];
  Collector collector(path, header, layout, read_faces, stream.remaining_estimate(), MinItemBytes(vertex, binary));
  if (binary) {
    ReadBinaryBody(path, stream, header, layout, collector);
  } else {
    ReadAsciiBody(path, stream, header, collector);
  }
  return collector.Finish();
}

PlyContents ParsePly(const std::string& path, std::string_view bytes, bool read_faces) {
  ByteStream stream(bytes);
  return ParsePly(path, stream, read_faces);
}

std::string FormatPly(const PlyWriteRequest& request, const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd* normals,
                      const std::vector<std::array<int, 3>>* triangles, const std::string& what) {
  CheckFinite(points, what);
  if (normals != nullptr) {
    if (normals->cols() != points.cols()) {
      throw InvalidArgumentError(fmt::format("{}: {} normals for {} points; expected one normal per point", what,
                                             normals->cols(), points.cols()));
    }
    CheckFinite(*normals, what + " (normals)");
  }
  if (triangles != nullptr) {
    for (std::size_t t = 0; t < triangles->size(); ++t) {
      for (const int v : (*triangles)[t]) {
        if (v < 0 || v >= points.cols()) {
          throw InvalidArgumentError(
              fmt::format("{}: triangle {} uses vertex {}; expected 0 to {}", what, t, v, points.cols() - 1));
        }
      }
    }
  }
  for (const auto& comment : request.comments) {
    if (comment.find_first_of("\r\n") != std::string::npos) {
      throw InvalidArgumentError(fmt::format("{}: PLY comment {} contains a line break", what, Quote(comment)));
    }
  }

  const char* format = request.encoding == PlyEncoding::kAscii                ? "ascii"
                       : request.encoding == PlyEncoding::kBinaryLittleEndian ? "binary_little_endian"
                                                                              : "binary_big_endian";
  const char* type = request.single_precision ? "float" : "double";
  std::string out = fmt::format("ply\nformat {} 1.0\n", format);
  for (const auto& comment : request.comments) out += "comment " + comment + "\n";
  out += fmt::format("element vertex {}\n", points.cols());
  for (const char* name : {"x", "y", "z"}) out += fmt::format("property {} {}\n", type, name);
  if (normals != nullptr) {
    for (const char* name : {"nx", "ny", "nz"}) out += fmt::format("property {} {}\n", type, name);
  }
  if (triangles != nullptr) {
    out += fmt::format("element face {}\nproperty list uchar int vertex_indices\n", triangles->size());
  }
  out += "end_header\n";

  const int values_per_vertex = normals != nullptr ? 6 : 3;
  const auto value = [&](Eigen::Index i, int k) { return k < 3 ? points(k, i) : (*normals)(k - 3, i); };
  if (request.encoding == PlyEncoding::kAscii) {
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      for (int k = 0; k < values_per_vertex; ++k) {
        if (k > 0) out += ' ';
        out += request.single_precision ? FormatFloat(NarrowToFloat(value(i, k), what)) : FormatDouble(value(i, k));
      }
      out += '\n';
    }
    if (triangles != nullptr) {
      for (const auto& t : *triangles) out += fmt::format("3 {} {} {}\n", t[0], t[1], t[2]);
    }
    return out;
  }
  const bool big_endian = request.encoding == PlyEncoding::kBinaryBigEndian;
  out.reserve(out.size() + static_cast<std::size_t>(points.cols()) * values_per_vertex * 8 +
              (triangles != nullptr ? triangles->size() * 13 : 0));
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    for (int k = 0; k < values_per_vertex; ++k) {
      if (request.single_precision) {
        AppendScalar<float>(out, NarrowToFloat(value(i, k), what), big_endian);
      } else {
        AppendScalar<double>(out, value(i, k), big_endian);
      }
    }
  }
  if (triangles != nullptr) {
    for (const auto& t : *triangles) {
      AppendScalar<std::uint8_t>(out, 3, big_endian);
      for (const int v : t) AppendScalar<std::int32_t>(out, v, big_endian);
    }
  }
  return out;
}

}  // namespace grasp::internal

#pragma once
// Private helpers shared by the file readers and writers of grasp::core
// (cloud_io.cpp, mesh_io.cpp, ply_format.cpp): whole-file reading and writing
// with path-first error messages, a line cursor that counts lines, strict
// number parsing and endian-aware binary scalars. Not installed.
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "grasp/core/file_io.hpp"

namespace grasp::internal {

/// grasp::ReadFileBytes (grasp/core/file_io.hpp): size limit, head check,
/// FileError "<path>: …".
std::string ReadFileBytes(const std::filesystem::path& path, const char* what, const FileReadLimits& limits = {});

/// grasp::WriteFileAtomically: temporary, fsync, rename; FileError naming the path.
void WriteFileBytes(const std::filesystem::path& path, std::string_view bytes, const char* what);

/// Iterates over the lines of a buffer from a byte offset, with 1-based line
/// numbers; a trailing '\r' is removed from each line (Windows line ends).
class LineCursor {
 public:
  explicit LineCursor(std::string_view text, std::size_t offset = 0, int first_line_number = 1)
      : text_(text), offset_(offset), next_line_number_(first_line_number) {}

  /// The next line without its terminator; false at the end of the buffer.
  bool Next(std::string_view& line);
  /// Number of the line last returned by Next.
  [[nodiscard]] int line_number() const { return next_line_number_ - 1; }
  /// Byte offset of the first byte after the last returned line's terminator.
  [[nodiscard]] std::size_t offset() const { return offset_; }

 private:
  std::string_view text_;
  std::size_t offset_;
  int next_line_number_;
};

/// Splits on spaces and tabs (and on commas when `commas` is true).
std::vector<std::string_view> SplitTokens(std::string_view line, bool commas = false);

/// The text up to the first '\n' (without a '\r' before it).
std::string_view FirstLine(std::string_view text);

/// Removes leading and trailing spaces and tabs.
std::string_view Trim(std::string_view text);

std::string Lowercase(std::string_view text);

/// A token shortened and made printable for an error message.
std::string Quote(std::string_view token);

/// Whole-token number parsing (std::from_chars, so exact and locale-free); a
/// leading '+' is accepted; "nan" and "inf" parse (callers decide). False when
/// the token is not entirely a number or is out of range.
bool ParseDouble(std::string_view token, double& value);
bool ParseFloat(std::string_view token, float& value);
bool ParseInt64(std::string_view token, std::int64_t& value);

/// Formats a double with 17 significant digits, enough to identify it exactly.
std::string FormatDouble(double value);
/// Formats a float with the shortest digits that read back as the same float.
std::string FormatFloat(float value);

/// Throws InvalidArgumentError naming `what` when |value| exceeds the float
/// range (converting it would be undefined behaviour).
float NarrowToFloat(double value, const std::string& what);

template <typename T>
T LoadScalar(const char* data, bool big_endian) {
  std::array<char, sizeof(T)> bytes;
  std::memcpy(bytes.data(), data, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  T value;
  std::memcpy(&value, bytes.data(), sizeof(T));
  return value;
}

template <typename T>
void AppendScalar(std::string& out, T value, bool big_endian) {
  std::array<char, sizeof(T)> bytes;
  std::memcpy(bytes.data(), &value, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  out.append(bytes.data(), bytes.size());
}

/// Lowercased extension of the path including the dot (".ply"), or "".
std::string LowercaseExtension(const std::filesystem::path& path);

}  // namespace grasp::internal

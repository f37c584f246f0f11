#pragma once
// Private helpers shared by the file readers and writers of grasp::core
// (cloud_io.cpp, mesh_io.cpp, ply_format.cpp): whole-file reading and writing
// with path-first error messages, a stream that reads a file front to back in
// chunks (the cloud readers: the file is never held whole), a line cursor that
// counts lines, strict number parsing and endian-aware binary scalars. Not
// installed.
#include <array>
#include <bit>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "grasp/core/file_io.hpp"

namespace grasp::internal {

/// grasp::ReadFileBytes (grasp/core/file_io.hpp): size limit, head check,
/// FileError "<path>: …".
std::string ReadFileBytes(const std::filesystem::path& path, const char* what, const FileReadLimits& limits = {});

/// grasp::WriteFileAtomically: temporary, fsync, rename; FileError naming the path.
void WriteFileBytes(const std::filesystem::path& path, std::string_view bytes, const char* what);

/// A file read front to back through a window of at most a few MiB (plus the
/// longest line or record asked for), or bytes already in memory, with the
/// same rules as grasp::ReadFileBytes: the size limit before reading, the head
/// (first 64 KiB) checked before anything else is read, the same FileError
/// messages. A pipe or device is read whole first (its size is unknown).
/// Views returned by Peek and NextLine stay valid until the next call that
/// takes bytes (Peek, NextLine, Skip).
class ByteStream {
 public:
  /// Over `bytes` (not copied: they must outlive the stream).
  explicit ByteStream(std::string_view bytes);
  /// Opens and checks `path`; `what` names the kind of file ("point-cloud").
  ByteStream(const std::filesystem::path& path, const char* what, const FileReadLimits& limits);
  ~ByteStream();
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;

  /// The unconsumed bytes, at least `n` of them unless fewer remain.
  std::string_view Peek(std::size_t n);
  /// Drops `n` bytes of the window (n <= the last Peek's size).
  void Consume(std::size_t n) {
    begin_ += n;
    offset_ += n;
  }
  /// Skips up to `n` bytes; returns how many there were.
  std::uint64_t Skip(std::uint64_t n);
  /// The next line without its terminator (and a '\r' before it); false at the end.
  bool NextLine(std::string_view& line);
  /// Number of the line last returned by NextLine (1-based).
  [[nodiscard]] int line_number() const { return line_number_; }
  /// Bytes consumed so far (by lines, Consume and Skip).
  [[nodiscard]] std::uint64_t offset() const { return offset_; }
  /// Bytes after offset() by the file's size when it was opened (a regular
  /// file that changes while it is read may hold more or fewer).
  [[nodiscard]] std::uint64_t remaining_estimate() const { return size_ > offset_ ? size_ - offset_ : 0; }
  /// Bytes the source held, once Peek or NextLine has met its end.
  [[nodiscard]] std::uint64_t size() const { return size_; }

 private:
  // Reads and checks the head of a file stream, then sizes its window (the constructor's second half).
  void ReadHead(bool regular, const FileReadLimits& limits);
  // Reads more into the window; false at the end of the file.
  bool Fill(std::size_t want);
  [[nodiscard]] const char* data() const { return memory_.data() != nullptr ? memory_.data() : buffer_.data(); }

  std::string_view memory_;  // the bytes of an in-memory stream
  std::string buffer_;       // the window of a file stream
  std::size_t begin_ = 0;    // window: [begin_, end_) of data()
  std::size_t end_ = 0;
  std::uint64_t offset_ = 0;  // bytes consumed
  std::uint64_t size_ = 0;    // the file's size at open (updated at the end)
  std::uint64_t read_ = 0;    // bytes read from the file
  std::uint64_t max_bytes_ = 0;
  int fd_ = -1;
  bool at_end_ = true;
  int line_number_ = 0;
  std::string name_;
  const char* what_ = "";
};

/// Walks the tokens of one line, split like SplitTokens, without allocating.
class TokenCursor {
 public:
  explicit TokenCursor(std::string_view line, bool commas = false) : line_(line), commas_(commas) {}
  /// The next token; false when the line has no more.
  bool Next(std::string_view& token) {
    std::size_t i = position_;
    while (i < line_.size() && IsSeparator(line_[i])) ++i;
    if (i == line_.size()) {
      position_ = i;
      return false;
    }
    const std::size_t start = i;
    while (i < line_.size() && !IsSeparator(line_[i])) ++i;
    token = line_.substr(start, i - start);
    position_ = i;
    return true;
  }
  /// Parses the next token as a T in one pass (std::from_chars finds where the
  /// number ends; a leading '+' is accepted, as in ParseDouble): true with
  /// `token` the number's text, or false with `token` the whole token when it
  /// is not entirely a T or is out of range — exactly ParseDouble,
  /// ParseFloat and ParseInt64 on the token. Call only when a token is left
  /// (not AtEnd()).
  template <typename T>
  bool NextNumber(T& value, std::string_view& token) {
    std::size_t i = position_;
    while (i < line_.size() && IsSeparator(line_[i])) ++i;
    const char* begin = line_.data() + i;
    const char* end = line_.data() + line_.size();
    const char* digits = begin;
    bool ok = true;
    if (digits != end && *digits == '+') {
      ++digits;
      ok = digits != end && *digits != '+' && *digits != '-' && !IsSeparator(*digits);
    }
    if (ok) {
      std::from_chars_result result{};
      if constexpr (std::is_floating_point_v<T>) {
        result = std::from_chars(digits, end, value, std::chars_format::general);
      } else {
        result = std::from_chars(digits, end, value);
      }
      ok = result.ec == std::errc() && (result.ptr == end || IsSeparator(*result.ptr));
      if (ok) {
        token = std::string_view(begin, static_cast<std::size_t>(result.ptr - begin));
        position_ = static_cast<std::size_t>(result.ptr - line_.data());
        return true;
      }
    }
    const char* stop = begin;
    while (stop != end && !IsSeparator(*stop)) ++stop;
    token = std::string_view(begin, static_cast<std::size_t>(stop - begin));
    position_ = static_cast<std::size_t>(stop - line_.data());
    return false;
  }
  /// True when only separators are left.
  [[nodiscard]] bool AtEnd() const {
    for (std::size_t i = position_; i < line_.size(); ++i) {
      if (!IsSeparator(line_[i])) return false;
    }
    return true;
  }

 private:
  [[nodiscard]] bool IsSeparator(char c) const { return c == ' ' || c == '\t' || (commas_ && c == ','); }
  std::string_view line_;
  std::size_t position_ = 0;
  bool commas_;
};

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

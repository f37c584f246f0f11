#include "io_util.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"

namespace grasp::internal {

std::string ReadFileBytes(const std::filesystem::path& path, const char* what, const FileReadLimits& limits) {
  return grasp::ReadFileBytes(path, what, limits);
}

void WriteFileBytes(const std::filesystem::path& path, std::string_view bytes, const char* what) {
  WriteFileAtomically(path, bytes, what);
}

bool LineCursor::Next(std::string_view& line) {
  if (offset_ >= text_.size()) return false;
  const std::size_t end = text_.find('\n', offset_);
  const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
  line = text_.substr(offset_, stop - offset_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  offset_ = end == std::string_view::npos ? text_.size() : end + 1;
  ++next_line_number_;
  return true;
}

std::vector<std::string_view> SplitTokens(std::string_view line, bool commas) {
  std::vector<std::string_view> tokens;
  const auto is_separator = [commas](char c) { return c == ' ' || c == '\t' || (commas && c == ','); };
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_separator(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

std::string_view FirstLine(std::string_view text) {
  std::string_view line = text.substr(0, text.find('\n'));
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

std::string_view Trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

std::string Lowercase(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

std::string Quote(std::string_view token) { return QuoteForMessage(token); }

namespace {
// Strips one leading '+' (from_chars rejects it); "+-1" stays invalid.
std::string_view StripPlus(std::string_view token, bool& ok) {
  ok = true;
  if (!token.empty() && token.front() == '+') {
    token.remove_prefix(1);
    if (token.empty() || token.front() == '-' || token.front() == '+') ok = false;
  }
  if (token.empty()) ok = false;
  return token;
}

template <typename T>
bool ParseFloating(std::string_view token, T& value) {
  bool ok = false;
  token = StripPlus(token, ok);
  if (!ok) return false;
  const char* last = token.data() + token.size();
  const auto result = std::from_chars(token.data(), last, value, std::chars_format::general);
  return result.ec == std::errc() && result.ptr == last;
}
}  // namespace

bool ParseDouble(std::string_view token, double& value) { return ParseFloating(token, value); }
bool ParseFloat(std::string_view token, float& value) { return ParseFloating(token, value); }

bool ParseInt64(std::string_view token, std::int64_t& value) {
  bool ok = false;
  token = StripPlus(token, ok);
  if (!ok) return false;
  const char* last = token.data() + token.size();
  const auto result = std::from_chars(token.data(), last, value);
  return result.ec == std::errc() && result.ptr == last;
}

std::string FormatDouble(double value) { return fmt::format("{:.17g}", value); }

std::string FormatFloat(float value) { return fmt::format("{}", value); }

float NarrowToFloat(double value, const std::string& what) {
  if (std::isfinite(value) && std::abs(value) > static_cast<double>(std::numeric_limits<float>::max())) {
    throw InvalidArgumentError(
        fmt::format("{}: value {} does not fit in a float32; write double precision instead", what, value));
  }
  return static_cast<float>(value);
}

std::string LowercaseExtension(const std::filesystem::path& path) { return Lowercase(path.extension().string()); }

}  // namespace grasp::internal

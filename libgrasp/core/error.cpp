#include "grasp/core/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace grasp {

std::string QuoteForMessage(std::string_view text) {
  constexpr std::size_t kMaxShown = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < kMaxShown; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (text.size() > kMaxShown) out += "...";
  return out + "'";
}

void RethrowWithContext(const Error& error, const std::string& context) {
  const std::string message = error.what();
  const bool named = context.empty() || message.rfind(context, 0) == 0;  // already names it
  const std::string text = named ? message : context + ": " + message;
  if (dynamic_cast<const FileError*>(&error) != nullptr) throw FileError(text);
  if (dynamic_cast<const DegenerateInputError*>(&error) != nullptr) throw DegenerateInputError(text);
  if (dynamic_cast<const InvalidArgumentError*>(&error) != nullptr) throw InvalidArgumentError(text);
  throw Error(text);
}

}  // namespace grasp

namespace grasp::internal {

void AbortOnFailedCheck(const char* condition, const char* file, int line,
                        const std::string& message) {
  std::fprintf(stderr, "libgrasp internal error: %s:%d: check '%s' failed: %s\n", file, line,
               condition, message.c_str());
  std::abort();
}

}  // namespace grasp::internal

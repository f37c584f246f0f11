#pragma once
// Errors of libgrasp.
//
// libgrasp reports problems in three tiers (docs/architecture.md):
//  1. bad arguments and bad input files throw a subclass of grasp::Error whose
//     message names the offending file, field or value and what was expected;
//  2. broken internal invariants abort loudly (GRASP_CHECK below);
//  3. expected outcomes ("no grasp: 17 candidates too wide") are values in a
//     result struct, never exceptions.
#include <stdexcept>
#include <string>
#include <string_view>

namespace grasp {

/// Base of every exception libgrasp throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A function argument or options field is out of range or malformed.
class InvalidArgumentError : public Error {
 public:
  using Error::Error;
};

/// A file could not be opened, read, parsed or written. The message starts
/// with the file's path.
class FileError : public Error {
 public:
  using Error::Error;
};

/// Geometric input that no algorithm can handle: too few points, all points
/// collinear or coplanar, NaN/Inf coordinates.
class DegenerateInputError : public Error {
 public:
  using Error::Error;
};

/// A user's text for an error message: at most 40 characters (then "..."),
/// non-printable bytes as '?', in single quotes — so a 10 MB value in a
/// config never floods the one-line error.
std::string QuoteForMessage(std::string_view text);

/// Throws a copy of `error`, of the same class, whose message starts with
/// "<context>: " (unless it already does): a caller that knows the file or the
/// option adds it to an error from a function that does not, e.g. the cloud's
/// path to a degenerate-hull error.
[[noreturn]] void RethrowWithContext(const Error& error, const std::string& context);

/// Runs `f`; a grasp::Error it throws gets `context` (RethrowWithContext).
template <typename F>
decltype(auto) WithErrorContext(const std::string& context, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    RethrowWithContext(e, context);
  }
}

namespace internal {
[[noreturn]] void AbortOnFailedCheck(const char* condition, const char* file, int line,
                                     const std::string& message);
}  // namespace internal

}  // namespace grasp

/// Internal invariant check, active in every build type: prints the condition,
/// the location and the message, then aborts. Not for user input: throw a
/// grasp::Error for that.
#define GRASP_CHECK(condition, message)                                              \
  do {                                                                               \
    if (!(condition)) {                                                              \
      ::grasp::internal::AbortOnFailedCheck(#condition, __FILE__, __LINE__, (message)); \
    }                                                                                \
  } while (false)

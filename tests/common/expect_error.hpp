#pragma once
// The one way the test suites check "this call throws this grasp::Error class
// with this message": docs/architecture.md's error rule (bad input throws a
// grasp::Error subclass whose one-line message names the value and what was
// expected) is what every suite asserts, so every suite asserts it alike. On
// failure the assertion prints what actually happened: no exception, another
// exception class (with its message), or the message that lacks the text.
//
//   EXPECT_TRUE(ThrowsWithMessage<InvalidArgumentError>([&] { f(x); }, "x.width_m", "expected"));
//   EXPECT_THAT(ThrownMessage<FileError>([&] { Read(p); }), HasSubstr(p.string()));
#include <gtest/gtest.h>

#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>

#include "grasp/core/error.hpp"

namespace grasp::testing {

namespace internal {

/// Runs `f`; returns true and the message when it throws an E, otherwise false
/// and a description of what happened instead.
template <typename E, typename F>
bool RunForError(F&& f, std::string* message) {
  try {
    f();
  } catch (const E& e) {
    *message = e.what();
    return true;
  } catch (const std::exception& e) {
    *message = std::string("threw ") + typeid(e).name() + " instead of " + typeid(E).name() + ": " + e.what();
    return false;
  } catch (...) {
    *message = std::string("threw a non-std::exception instead of ") + typeid(E).name();
    return false;
  }
  *message = std::string("no exception; expected ") + typeid(E).name();
  return false;
}

template <typename E, typename F, typename... Texts>
::testing::AssertionResult ThrowsWith(bool one_line, F&& f, const Texts&... texts) {
  std::string message;
  if (!RunForError<E>(f, &message)) return ::testing::AssertionFailure() << message;
  for (const std::string_view text : {std::string_view(texts)...}) {
    if (message.find(text) == std::string::npos) {
      return ::testing::AssertionFailure() << "the message \"" << message << "\" does not contain \"" << text << "\"";
    }
  }
  if (one_line && message.find('\n') != std::string::npos) {
    return ::testing::AssertionFailure() << "the message is not one line: \"" << message << "\"";
  }
  return ::testing::AssertionSuccess() << message;
}

}  // namespace internal

/// Success when `f()` throws an E (or a subclass) whose message contains every
/// one of `texts`; otherwise a failure saying what happened instead.
template <typename E, typename F, typename... Texts>
::testing::AssertionResult ThrowsWithMessage(F&& f, const Texts&... texts) {
  return internal::ThrowsWith<E>(false, f, texts...);
}

/// ThrowsWithMessage, and the message is also one line (no '\n').
template <typename E, typename F, typename... Texts>
::testing::AssertionResult ThrowsWithOneLineMessage(F&& f, const Texts&... texts) {
  return internal::ThrowsWith<E>(true, f, texts...);
}

/// The message of the E that `f()` throws; when it throws none, a description
/// of what happened ("no exception; expected ...", "threw ... instead of ..."),
/// so that a matcher on the result fails and prints it.
template <typename E = Error, typename F>
std::string ThrownMessage(F&& f) {
  std::string message;
  if (!internal::RunForError<E>(f, &message)) return "(" + message + ")";
  return message;
}

}  // namespace grasp::testing

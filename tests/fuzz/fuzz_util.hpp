#pragma once
// Shared pieces of the fuzz targets (docs/fuzzing.md).
//
// Contract of every target: the reader returns normally or throws a
// grasp::Error subclass (the one-line error the CLI prints, exit 2). Anything
// else — another exception, a crash, a sanitizer report, a GRASP_CHECK abort,
// a hang or a runaway allocation — is a bug: the exception escapes
// LLVMFuzzerTestOneInput, std::terminate aborts, and libFuzzer (or the replay
// runner) reports the input.
#include <signal.h>
#include <unistd.h>

#include <cerrno>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "grasp/core/error.hpp"

namespace grasp::fuzz {

/// A folder of this process only, created on first use and removed at a
/// normal exit: under $GRASP_FUZZ_TMPDIR when set (scripts/fuzz.sh sets it, so
/// that a crashed run leaves nothing behind either), else /dev/shm when it
/// exists, else $TMPDIR or /tmp.
inline const std::filesystem::path& ProcessTempDir() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    const char* chosen = std::getenv("GRASP_FUZZ_TMPDIR");
    std::filesystem::path base = (chosen != nullptr && *chosen != '\0') ? chosen : "/dev/shm";
    if (!std::filesystem::is_directory(base, ec) || access(base.c_str(), W_OK) != 0) {
      const char* tmp = std::getenv("TMPDIR");
      base = (tmp != nullptr && *tmp != '\0') ? std::filesystem::path(tmp) : std::filesystem::path("/tmp");
    }
    // Folders of earlier processes that crashed (no atexit then) are removed.
    for (const auto& entry : std::filesystem::directory_iterator(base, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("grasp-fuzz-", 0) != 0) continue;
      const long pid = std::strtol(name.c_str() + 11, nullptr, 10);
      if (pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
        std::error_code ignored;
        std::filesystem::remove_all(entry.path(), ignored);
      }
    }
    std::filesystem::path d = base / ("grasp-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] { std::error_code ignored; std::filesystem::remove_all(ProcessTempDir(), ignored); });
    return d;
  }();
  return dir;
}

/// Writes the input to "<ProcessTempDir>/input<extension>" (replacing the last
/// one) and returns its path: the readers under test take paths.
inline std::filesystem::path WriteInputFile(const std::uint8_t* data, std::size_t size, std::string_view extension) {
  std::filesystem::path path = ProcessTempDir() / ("input" + std::string(extension));
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    std::perror(path.c_str());
    std::abort();
  }
  if (size > 0 && std::fwrite(data, 1, size, f) != size) {
    std::perror(path.c_str());
    std::abort();
  }
  std::fclose(f);
  return path;
}

inline std::string AsText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `body`; a grasp::Error is the accepted way to refuse an input. Any
/// other exception propagates (and aborts the fuzzer: a finding).
template <typename Body>
int Guarded(Body&& body) {
  try {
    body();
  } catch (const grasp::Error&) {
    // The promised one-line error: fine.
  }
  return 0;
}

/// An invariant of a successful read; a violation is a finding.
inline void Require(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
    std::abort();
  }
}

}  // namespace grasp::fuzz

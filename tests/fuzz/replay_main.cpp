// The replay runner of the fuzz targets in normal builds (g++, Release or
// ASan/UBSan): feeds every file of the folders (or files) given to the same
// LLVMFuzzerTestOneInput that libFuzzer drives (docs/fuzzing.md).
//
//   fuzz_cloud_ply tests/fuzz/corpus/cloud_ply tests/fuzz/regressions/cloud_ply
//
// A folder that does not exist counts as empty (a target may have no
// regressions yet), but at least one input must be found. An exception that
// escapes the target (not a grasp::Error: those the target accepts) fails the
// run naming the input, as does an input that takes longer than 10 s.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <typeinfo>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path arg(argv[i]);
    std::error_code ec;
    if (std::filesystem::is_directory(arg, ec)) {
      for (const auto& entry : std::filesystem::directory_iterator(arg)) {
        if (entry.is_regular_file()) inputs.push_back(entry.path());
      }
    } else if (std::filesystem::is_regular_file(arg, ec)) {
      inputs.push_back(arg);
    } else {
      std::printf("%s: no such folder (no inputs)\n", argv[i]);
    }
  }
  std::sort(inputs.begin(), inputs.end());
  if (inputs.empty()) {
    std::fprintf(stderr, "no inputs found in the folders given\n");
    return 1;
  }
  int failures = 0;
  for (const auto& path : inputs) {
    std::ifstream in(path, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::printf("%s (%zu bytes)\n", path.c_str(), bytes.size());
    std::fflush(stdout);
    const auto start = std::chrono::steady_clock::now();
    try {
      (void)LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: FAILED: uncaught %s: %s\n", path.c_str(), typeid(e).name(), e.what());
      ++failures;
      continue;
    } catch (...) {
      std::fprintf(stderr, "%s: FAILED: uncaught non-std exception\n", path.c_str());
      ++failures;
      continue;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (seconds > 10.0) {
      std::fprintf(stderr, "%s: FAILED: took %.1f s (limit 10 s)\n", path.c_str(), seconds);
      ++failures;
    }
  }
  std::printf("%zu inputs, %d failed\n", inputs.size(), failures);
  return failures == 0 ? 0 : 1;
}

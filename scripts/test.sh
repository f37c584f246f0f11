#!/usr/bin/env bash
# The same set-up as scripts/run.sh, then the whole test suite through ctest.
#   scripts/test.sh              Release build in build/release
#   scripts/test.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer build in build/asan
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=build/asan
  scripts/setup.sh "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRASP_SANITIZE=ON -DGRASP_BUILD_BENCHMARKS=OFF
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  build_dir=build/release
  scripts/setup.sh "$build_dir" -DCMAKE_BUILD_TYPE=Release
fi
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)"

#!/usr/bin/env bash
# Coverage-guided fuzzing of every reader (docs/fuzzing.md): installs what is
# missing, builds the libFuzzer targets of tests/fuzz/ with clang (ASan +
# UBSan) in build/fuzz, runs each for SECONDS_PER_TARGET seconds on a copy of
# its corpus and regressions, and fails if any input crashes, leaks, trips a
# sanitizer, takes more than 10 s or needs more than 2 GB.
#   scripts/fuzz.sh [SECONDS_PER_TARGET]     (default 20; CI runs 15)
#   FUZZ_TARGETS="cloud_ply mesh_stl" scripts/fuzz.sh 600   only these targets
# Targets run side by side, one per core. Crashing inputs are kept in
# build/fuzz/crashes/<target>/; the repository's corpus is never written.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "fuzz: SECONDS_PER_TARGET must be a whole number of seconds >= 1, not '$seconds'" >&2
  exit 2
fi

# Debian 12 packages: the compiler and libFuzzer, and what the fuzzed
# libraries (core, hull, planner, hardware, camera) build against.
packages=(
  clang-14 libfuzzer-14-dev cmake ninja-build ccache
  libeigen3-dev libopencv-dev libcgal-dev libqhull-dev nlohmann-json3-dev libyaml-cpp-dev libfmt-dev
)
scripts/install_missing.sh fuzz "${packages[@]}"

build_dir=build/fuzz
mkdir -p "$build_dir"
export CCACHE_BASEDIR="$PWD"
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build_dir" -G Ninja -DGRASP_FUZZ=ON -DBUILD_SHARED_LIBS=OFF \
  -DCMAKE_BUILD_TYPE=Release > "$build_dir.configure.log" 2>&1 || { cat "$build_dir.configure.log" >&2; exit 1; }
cmake --build "$build_dir" -j "$(nproc)"

mapfile -t targets < <(if [ -n "${FUZZ_TARGETS:-}" ]; then tr ' ' '\n' <<<"$FUZZ_TARGETS" | sed '/^$/d';
                       else cat "$build_dir/tests/fuzz/targets.txt"; fi)
run_dir="$PWD/$build_dir/run"        # corpora copies, logs: replaced on every run
crash_root="$PWD/$build_dir/crashes" # crashing inputs: kept
rm -rf "$run_dir"
mkdir -p "$run_dir" "$crash_root"
# The targets' input files: in memory when /dev/shm is there; removed at the end.
tmp_base=/dev/shm
[ -d "$tmp_base" ] && [ -w "$tmp_base" ] || tmp_base="$run_dir"
GRASP_FUZZ_TMPDIR=$(mktemp -d "$tmp_base/grasp-fuzz.XXXXXX")
export GRASP_FUZZ_TMPDIR
trap 'rm -rf "$GRASP_FUZZ_TMPDIR"' EXIT
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

run_one() {
  local t=$1 exe="$build_dir/tests/fuzz/fuzz_$1"
  local corpus="$run_dir/$t/corpus" artifacts="$crash_root/$t"
  [ -x "$exe" ] || { echo "no fuzz target $t ($exe)" > "$run_dir/$t.log"; echo 1 > "$run_dir/$t.rc"; return; }
  mkdir -p "$corpus" "$artifacts"
  for src in tests/fuzz/corpus/"$t" tests/fuzz/regressions/"$t"; do
    if [ -d "$src" ]; then cp -p "$src"/* "$corpus"/ 2>/dev/null || true; fi
  done
  local rc=0
  "$exe" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" > "$run_dir/$t.log" 2>&1 || rc=$?
  echo "$rc" > "$run_dir/$t.rc"
}

jobs_max=$(nproc)
start=$(date +%s)
echo "fuzz: ${#targets[@]} targets, ${seconds} s each, $jobs_max at a time"
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n || true; done
  run_one "$t" &
done
wait

failed=0
passed_count=0
failed_count=0
for t in "${targets[@]}"; do
  rc=$(cat "$run_dir/$t.rc" 2>/dev/null || echo 1)
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$run_dir/$t.log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -o 'cov: [0-9]*' "$run_dir/$t.log" | tail -1 | grep -o '[0-9]*' || echo "?")
  if [ "$rc" = 0 ]; then
    printf 'fuzz: %-18s ok      %8s runs, coverage %s\n' "$t" "$runs" "$cov"
    passed_count=$((passed_count + 1))
  else
    failed=1
    failed_count=$((failed_count + 1))
    printf 'fuzz: %-18s FAILED  (exit %s)\n' "$t" "$rc"
    grep -E 'ERROR: |SUMMARY: |runtime error|terminate called|fuzz invariant|what\(\)' "$run_dir/$t.log" | head -8 | sed 's/^/    /'
    grep -o "Test unit written to .*" "$run_dir/$t.log" | sed 's/^/    /' || true
    echo "    full log: $run_dir/$t.log"
  fi
done
echo "fuzz: done in $(( $(date +%s) - start )) s"
echo "fuzz: $passed_count passed, $failed_count failed"
if [ "$failed" -ne 0 ]; then
  echo "fuzz: crashing inputs are in $crash_root/<target>/; docs/fuzzing.md says how to turn one into a regression" >&2
  exit 1
fi

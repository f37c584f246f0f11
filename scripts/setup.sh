#!/usr/bin/env bash
# Shared set-up of the README's commands: installs the Debian packages that are
# missing (nothing when all are there), then configures and builds libgrasp.
#   scripts/setup.sh BUILD_DIR [extra cmake arguments...]
set -euo pipefail
cd "$(dirname "$0")/.."

# The verified Debian 12 dependency line (../shared/design/DEPENDENCIES.md), plus the
# OpenCV sample images the camera tests compare against, ccache, what `grasp
# report` draws with (gnuplot-nox, libjs-three) and the headless browser its
# test opens the page in (chromium), and the one-node Slurm that tests/slurm/ starts (scripts/slurm/local_cluster.sh runs
# its own daemons; the system's slurmctld and slurmd do not start without an
# /etc/slurm/slurm.conf, and the system munged, where systemd starts it, is not used).
packages=(
  g++ cmake ninja-build libgl-dev libopengl-dev
  libeigen3-dev libopencv-dev libcgal-dev libqhull-dev libmujoco-dev libembree-dev libtbb-dev
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev libfmt-dev libspdlog-dev
  libtinyobjloader-dev libgtest-dev libgmock-dev libbenchmark-dev
  opencv-doc ccache
  gnuplot-nox libjs-three chromium
  slurmctld slurmd slurm-client munge
)
scripts/install_missing.sh setup "${packages[@]}"

build_dir=$1
shift
# Paths relative to the checkout in ccache's keys: a fresh clone elsewhere (CI) reuses the cache.
export CCACHE_BASEDIR="$PWD"
cmake -S . -B "$build_dir" -G Ninja "$@" > "$build_dir.configure.log" 2>&1 || {
  cat "$build_dir.configure.log" >&2; exit 1; }
cmake --build "$build_dir" -j "$(nproc)"

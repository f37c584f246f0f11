#!/usr/bin/env bash
# The main job: set up (install missing packages, build Release), then plan a
# grasp for the bundled cloud of the thesis's rectangular block (85 x 57 x 40 mm,
# tilted, with ±0.5 mm noise) and print the plan as JSON.
#   scripts/run.sh [CLOUD]
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build
scripts/setup.sh build/release -DCMAKE_BUILD_TYPE=Release
cloud=${1:-data/clouds/block_tilted_noisy.ply}
exec build/release/apps/grasp/grasp plan "$cloud" --top 1

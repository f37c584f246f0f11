#!/usr/bin/env bash
# The main job: set up (install missing packages, build Release), then run the
# thesis procedure (§8.5.3) in the simulated workcell: five seeded drops of the
# rectangular block onto the playfield, each captured by the simulated camera
# and laser and modelled from those images alone (ch. 5, the vision model), planned
# and executed, one JSON line per trial and a summary line at the end.
#   scripts/run.sh           the simulated workcell
#   scripts/run.sh CLOUD     plan a grasp for a cloud file instead (e.g. the
#                            bundled data/clouds/block_tilted_noisy.ply)
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build
scripts/setup.sh build/release -DCMAKE_BUILD_TYPE=Release
if [ $# -ge 1 ]; then
  exec build/release/apps/grasp/grasp plan "$1" --top 1
fi
exec build/release/apps/grasp/grasp sim trial --object block --seeds 1..5 --model vision

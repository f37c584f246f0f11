#!/usr/bin/env bash
# The main job: set up (install missing packages, build Release), then run a
# short experiment of the thesis's kind (§8.5.3, data/experiments/quick.yaml)
# in the simulated workcell: every thesis object dropped twice onto the
# playfield, each drop captured by the simulated camera and laser and modelled
# from those images alone (ch. 5, the vision model), planned, executed, and
# the held block's pose measured (ch. 7); a progress line, then the table,
# then the report (`grasp report`: one HTML page with the thesis's tables
# beside ours, figures and a 3-D view of the first trial), whose path it
# prints. The records (one JSON line per trial) are in the run folder it names;
# `grasp experiment data/experiments/table_9_6.yaml --output DIR` is the whole
# of Table 9-6 (docs/experiments.md).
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
run=build/runs/quick-$(date +%Y%m%d-%H%M%S)
mkdir -p build/runs
build/release/apps/grasp/grasp experiment data/experiments/quick.yaml --output "$run"
build/release/apps/grasp/grasp report "$run" --output "$run-report" > /dev/null
echo "records: $run/trials.jsonl (re-run any trial alone with its \"rerun\" command)"
echo "report:  $run-report/index.html (open it in a browser; it needs no network)"

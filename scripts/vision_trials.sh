#!/usr/bin/env bash
# The vision-model experiment of docs/results.md ("Vision model"): trials of
# the thesis objects (and the YCB objects) planned on the ch. 5 model, one
# JSONL file per object and surface in OUT_DIR, then the tables.
#   scripts/vision_trials.sh OUT_DIR [TRIALS] [OBJECTS...]
# Defaults: 100 trials, the five thesis objects, the playfield, tumbling up to
# 3 re-drops (§6.4.6). SURFACE=flat, TUMBLES=0, GRASP=path, JAWS=0.10 (widest
# jaw opening [m]), SEEDS=A..B (instead of 1..TRIALS; the file gets a _A-B suffix) override.
# Reproducible by seed: the same command gives the same records (timings aside).
set -euo pipefail
out=${1:?usage: scripts/vision_trials.sh OUT_DIR [TRIALS] [OBJECTS...]}
trials=${2:-100}
shift $(( $# >= 2 ? 2 : $# ))
objects=("$@")
[ ${#objects[@]} -gt 0 ] || objects=(block cube l_block t_block hex_nut)
surface=${SURFACE:-playfield}
tumbles=${TUMBLES:-3}
grasp=${GRASP:-build/release/apps/grasp/grasp}
seeds=${SEEDS:-1..$trials}
suffix=${SEEDS:+_${SEEDS/../-}}
jaws=()
[ -z "${JAWS:-}" ] || jaws=(--gripper-max-opening-m "$JAWS")
mkdir -p "$out"
for object in "${objects[@]}"; do
  name=${object//:/_}
  "$grasp" sim trial --object "$object" --surface "$surface" --seeds "$seeds" --model vision \
    --max-tumbles "$tumbles" "${jaws[@]}" --output "$out/${name}_${surface}${suffix}.jsonl" --quiet
done

#!/usr/bin/env bash
# One shard of a `grasp experiment` per Slurm array task (docs/experiments.md
# "On a Slurm cluster"). Array task K (1-based) runs
#   grasp experiment EXPERIMENT --output RUN_ROOT/shard-K --shard K/SHARDS
# Submitted by scripts/slurm/submit.sh; by hand:
#   sbatch --array=1-SHARDS scripts/slurm/experiment_array.sbatch EXPERIMENT RUN_ROOT SHARDS
# SHARDS is given, not read from SLURM_ARRAY_TASK_COUNT, so that re-submitting a
# few tasks (--array=3,7) still runs shards K/SHARDS. A task started again on
# its folder resumes it: the trials recorded are kept, the rest run (its log
# says "resuming ..."; no --quiet, which would hide that, and a batch job has
# no terminal for the progress line anyway).
# The grasp binary: $GRASP if set, else `grasp` on PATH.
#SBATCH --job-name=grasp-experiment
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ $# -ne 3 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "usage: sbatch --array=1-SHARDS $0 EXPERIMENT RUN_ROOT SHARDS" >&2
  exit 2
fi
experiment=$1
run_root=$2
shards=$3
shard=$SLURM_ARRAY_TASK_ID
grasp=${GRASP:-grasp}
echo "grasp-experiment: shard $shard/$shards of $experiment into $run_root/shard-$shard on $(hostname -s)" >&2
exec "$grasp" experiment "$experiment" --output "$run_root/shard-$shard" --shard "$shard/$shards"

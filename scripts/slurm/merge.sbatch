#!/usr/bin/env bash
# The merge step after the shards' array job (scripts/slurm/submit.sh submits it
# with --dependency=afterok:ARRAY_JOB): merges RUN_ROOT/shard-1 ... shard-SHARDS
# into RUN_ROOT/merged (which `grasp experiment merge` writes whole or not at all).
#   sbatch scripts/slurm/merge.sbatch RUN_ROOT SHARDS
# The grasp binary: $GRASP if set, else `grasp` on PATH.
#SBATCH --job-name=grasp-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: sbatch $0 RUN_ROOT SHARDS" >&2
  exit 2
fi
run_root=$1
shards=$2
grasp=${GRASP:-grasp}
inputs=()
for ((k = 1; k <= shards; k++)); do inputs+=("$run_root/shard-$k"); done
exec "$grasp" experiment merge "${inputs[@]}" --output "$run_root/merged"

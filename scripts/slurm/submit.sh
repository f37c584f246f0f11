#!/usr/bin/env bash
# Submits a `grasp experiment` to Slurm as SHARDS shards, one array task each,
# and a merge job that runs when every shard has succeeded
# (docs/experiments.md "On a Slurm cluster"):
#   scripts/slurm/submit.sh [--wait] EXPERIMENT.yaml RUN_ROOT SHARDS [sbatch options...]
# Array task K runs `grasp experiment EXPERIMENT.yaml --output RUN_ROOT/shard-K --shard K/SHARDS`;
# the merge job (--dependency=afterok) runs
# `grasp experiment merge RUN_ROOT/shard-1 ... RUN_ROOT/shard-SHARDS --output RUN_ROOT/merged`.
# Slurm's output goes to RUN_ROOT/logs/. The sbatch options (--partition,
# --time, --account, ...) are given to both jobs.
# Submitting the same command again resumes: each shard keeps its trials and
# runs the rest. A RUN_ROOT/merged that exists is never overwritten (refused).
# --wait: wait for the merge job and exit 0 only when it completed.
# The grasp binary: $GRASP if set, else `grasp` on PATH; the jobs run that same
# file (its absolute path is passed on in GRASP).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)

fail() {
  echo "submit.sh: $*" >&2
  exit 2
}
usage() {
  echo "usage: $0 [--wait] EXPERIMENT.yaml RUN_ROOT SHARDS [sbatch options...]" >&2
  exit 2
}

wait_for_merge=false
if [ "${1:-}" = "--wait" ]; then
  wait_for_merge=true
  shift
fi
[ $# -ge 3 ] || usage
experiment=$1
run_root=$2
shards=$3
shift 3
sbatch_options=("$@")

[ -e "$experiment" ] || fail "$experiment: no such file"
if [ ! -f "$experiment" ] || [ ! -r "$experiment" ]; then fail "$experiment: not a readable file"; fi
if [[ ! "$shards" =~ ^[1-9][0-9]{0,5}$ ]]; then
  fail "SHARDS = '$shards': expected a whole number in [1, 999999]"
fi
[ ! -e "$run_root" ] || [ -d "$run_root" ] || fail "$run_root: exists and is not a folder"
if [ -e "$run_root/merged" ] || [ -L "$run_root/merged" ]; then
  fail "$run_root/merged exists: the run is merged already (move it away to merge again; it is never overwritten)"
fi
command -v sbatch >/dev/null || fail "sbatch not found: is this a Slurm submit host?"
grasp=${GRASP:-grasp}
if [[ "$grasp" != */* ]]; then
  grasp=$(command -v "$grasp") || fail "${GRASP:-grasp} not found on PATH: set GRASP to the grasp binary"
fi
if [ ! -f "$grasp" ] || [ ! -x "$grasp" ]; then fail "GRASP = '$grasp': not an executable file"; fi

experiment=$(realpath "$experiment")
mkdir -p "$run_root/logs"
run_root=$(realpath "$run_root")
GRASP=$(realpath "$grasp")
export GRASP

array_out=$(sbatch --parsable --array="1-$shards" --output="$run_root/logs/shard-%a.%A.out" \
  "${sbatch_options[@]}" "$here/experiment_array.sbatch" "$experiment" "$run_root" "$shards")
array_job=${array_out%%;*}
[[ "$array_job" =~ ^[0-9]+$ ]] || fail "sbatch gave no job id for the array: '$array_out'"
# kill-on-invalid-dep: a failed shard cancels the merge instead of leaving it pending for ever.
merge_out=$(sbatch --parsable --dependency="afterok:$array_job" --kill-on-invalid-dep=yes \
  --output="$run_root/logs/merge.%j.out" "${sbatch_options[@]}" "$here/merge.sbatch" "$run_root" "$shards") ||
  fail "the merge job was not submitted (sbatch's error above); array job $array_job runs the shards:" \
    "merge them after it with: sbatch $here/merge.sbatch $run_root $shards"
merge_job=${merge_out%%;*}
[[ "$merge_job" =~ ^[0-9]+$ ]] || fail "sbatch gave no job id for the merge: '$merge_out'"
echo "submit.sh: array job $array_job (shards 1-$shards into $run_root/shard-K), merge job $merge_job" \
  "(into $run_root/merged once every shard succeeded); logs in $run_root/logs"

$wait_for_merge || exit 0
# No accounting needed: scontrol knows a finished job for MinJobAge (300 s by
# default); a minute of scontrol failing in a row ends the wait.
state=""
failures=0
while :; do
  state=$(scontrol show job -o "$merge_job" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2) || state=""
  case "$state" in
    "") failures=$((failures + 1)); [ "$failures" -lt 30 ] || break ;;
    PENDING | RUNNING | CONFIGURING | COMPLETING | SUSPENDED | REQUEUED | RESIZING | SIGNALING | STAGE_OUT) failures=0 ;;
    *) break ;;
  esac
  sleep 2
done
if [ "$state" = "COMPLETED" ] && [ -d "$run_root/merged" ]; then
  echo "submit.sh: merge job $merge_job completed: $run_root/merged"
  exit 0
fi
echo "submit.sh: merge job $merge_job ended ${state:-in an unknown state} without $run_root/merged;" \
  "see $run_root/logs/ (a failed shard cancels the merge)" >&2
exit 1
